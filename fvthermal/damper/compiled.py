"""A compiled (numba) evaluation of the damper's convection coefficients at one time: the hot path of the resolved
solvers' per-step signal (docs/model.md §8).

:meth:`fvthermal.damper.signal.DamperSignal.combine` at one time spends most of its time in the ~150 numpy calls of
:meth:`~fvthermal.damper.signal.DamperSignal.context` and :meth:`fvthermal.damper.heat.ConvectionClasses.h` on a
handful of numbers each. :class:`CompiledH` computes the same h [W/m² K] of every convection path in one numba call:
the same correlations (docs/model.md §7) with the same constants — oil properties (Walther or Vogel viscosity, linear
density, Watson–Nelson c_p, linear k: :class:`correlations.OilProperties`), Sutherland air and nitrogen
(:mod:`correlations.properties`), the fitted power laws, Sparrow–Geiger's disc, McAdams' horizontal plates and
Popiel–Churchill's vertical cylinder, and for ``heat_transfer.correlations = "regime"`` (the ``recommended`` preset)
the regime-aware internal blend (:func:`correlations.nusselt_internal_regime`: Baehr–Stephan laminar entry,
Gnielinski's developing tube, their blend) and disc (:func:`correlations.nusselt_disc_regime`). The numpy functions
stay the reference (the oracle of tests/unit/damper/test_compiled_signal.py and test_compiled_explicit.py: equal to
1e-12 relative) and the fallback.

Covered: the built-in methods ``internal``, ``disc``, ``free_air``, ``free_gas``, ``tube_ext``, ``rod_ext``, ``gap``
and ``tube_mixed`` (Churchill–Usagi of the forced law on the tube or stroke length and Popiel–Churchill, docs/model.md
§7.1), with either preset's correlations (``paper`` or ``regime``), a fan's Churchill–Bernstein cross-flow, and the
conduction or ``oil_film`` gas gap (Nusselt's falling film, :func:`fvthermal.damper.methods.gap.film_h`): the
``recommended`` preset included, or Raithby–Hollands' k_eff/k. Anything else (a user-registered method, another oil
model, numba absent) is evaluated by numpy; :func:`plan` returns None and ``DamperSignal.compiled_reason`` says why.

:func:`explicit_block` is the whole explicit Euler step of a damper network, signal included, for blocks of steps
(:mod:`fvthermal.explicit_numba`; :func:`explicit_runner`).
"""

from __future__ import annotations

import hashlib
import math
import os

import numpy as np

from correlations.disc import SIBULKIN_DISC_CONSTANT
from correlations.enclosure import RAITHBY_HOLLANDS_RA_CONDUCTION
from correlations.free.vertical import POPIEL_CHURCHILL_RA_FLOOR
from correlations.internal.regime import RE_LAMINAR_LIMIT, RE_TURBULENT_ONSET
from correlations.properties.constants import (BTU_PER_LB_F, GAS_CONSTANT_AIR_DRY, GAS_CONSTANT_NITROGEN,
                                               STANDARD_ATMOSPHERE, T_15C, T_20C)

from .. import explicit_numba as _xn
from .. import _jit as _jit_module
from .._jit import jit_cached, nb as _nb, numba_available
from .methods.base import G_EARTH
from .methods.gap import FILM_NU

__all__ = ["CompiledH", "CompiledTail", "ExplicitRunner", "explicit_runner", "numba_available", "plan", "plan_tail",
           "STAMP_NAME", "deps_stamp", "drop_stale_cache"]

_jit = jit_cached

_COVERED = ("internal", "disc", "free_air", "free_gas", "tube_ext", "rod_ext", "gap", "tube_mixed")


# the constants the kernels read (frozen into them at compile time)
g, ra_floor, film_nu, rh_conduction = G_EARTH, POPIEL_CHURCHILL_RA_FLOOR, FILM_NU, RAITHBY_HOLLANDS_RA_CONDUCTION
sibulkin, re_lam, re_turb, tiny = SIBULKIN_DISC_CONSTANT, RE_LAMINAR_LIMIT, RE_TURBULENT_ONSET, float(np.finfo(np.float64).tiny)
btu, r_air, r_n2, p_std, t15, t20 = BTU_PER_LB_F, GAS_CONSTANT_AIR_DRY, GAS_CONSTANT_NITROGEN, STANDARD_ATMOSPHERE, T_15C, T_20C


@_jit
def suth(T, x0, T0, S):
    return x0 * (T / T0) ** 1.5 * (T0 + S) / (T + S)


@_jit
def suth_p(p15, T, x0, T0, S):
    """:func:`suth` with its power ``(T / T0) ** 1.5`` given (shared by the two laws at one T0): the same bits."""
    return x0 * p15 * (T0 + S) / (T + S)


@_jit
def plate(Ra, unstable):
    if unstable:
        return 0.54 * Ra ** 0.25 if Ra <= 1.0e7 else 0.15 * Ra ** (1.0 / 3.0)
    return 0.27 * Ra ** 0.25


@_jit
def popiel(Ra, Pr, L, D):
    term = 0.825 + 0.387 * Ra ** (1.0 / 6.0) / (1.0 + (0.492 / Pr) ** (9.0 / 16.0)) ** (8.0 / 27.0)
    nu_plate = term * term
    B = 0.0571322 + 0.20305 * Pr ** -0.43
    C = 0.9165 - 0.0043 * math.sqrt(Pr) + 0.01333 * math.log(Pr) + 0.0004809 / Pr
    Gr = max(Ra, ra_floor) / Pr
    return nu_plate * (1.0 + B * (math.sqrt(32.0) * Gr ** -0.25 * L / D) ** C)


@_jit
def churchill_bernstein(Re, Pr):
    """correlations.nusselt_cylinder_churchill_bernstein (check=False), one value: a fan's cross-flow."""
    lam = 0.62 * math.sqrt(Re) * Pr ** (1.0 / 3.0) / (1.0 + (0.4 / Pr) ** (2.0 / 3.0)) ** 0.25
    return 0.3 + lam * (1.0 + (Re / 282000.0) ** 0.625) ** 0.8


@_jit
def churchill_usagi(nu_f, nu_n, n):
    """correlations.nusselt_combined_churchill_usagi (check=False), one value: hi (1 + (lo/hi)^n)^(1/n)."""
    hi, lo = max(nu_f, nu_n), min(nu_f, nu_n)
    ratio = lo / hi if hi > 0 else 0.0
    return hi * (1.0 + ratio ** n) ** (1.0 / n)


@_jit
def baehr_stephan(Re, Pr, L, D):
    """correlations.nusselt_laminar_entry_baehr_stephan (check=False), one value."""
    Gz = max(D / L * Re * Pr, tiny)
    num = 3.657 / math.tanh(2.264 * Gz ** (-1.0 / 3.0) + 1.7 * Gz ** (-2.0 / 3.0))
    num = num + 0.0499 * Gz * math.tanh(1.0 / Gz)
    return num / math.tanh(2.432 * Pr ** (1.0 / 6.0) * Gz ** (-1.0 / 6.0))


@_jit
def gnielinski_developing(Re, Pr, D_L):
    """correlations.internal.regime._gnielinski_developing, one value."""
    f8 = (0.790 * math.log(Re) - 1.64) ** -2 / 8.0
    nu = f8 * (Re - 1000.0) * Pr / (1.0 + 12.7 * math.sqrt(f8) * (Pr ** (2.0 / 3.0) - 1.0))
    return nu * (1.0 + D_L ** (2.0 / 3.0))


@_jit
def internal_regime(Re, Pr, L, D, Nu_fd):
    """correlations.nusselt_internal_regime (no free-convection floor, check=False), one value: laminar developing
    (Baehr-Stephan, floored by Nu_fd) up to Re = 2300, Gnielinski's developing turbulent tube from 10^4, their linear
    blend between (docs/model.md §7)."""
    D_L = D / L
    if Re <= re_lam:
        return max(Nu_fd, baehr_stephan(min(Re, re_lam), Pr, L, D))
    if Re >= re_turb:
        return gnielinski_developing(max(Re, re_turb), Pr, D_L)
    gamma = min(max((Re - re_lam) / (re_turb - re_lam), 0.0), 1.0)
    return (1.0 - gamma) * max(Nu_fd, baehr_stephan(re_lam, Pr, L, D)) + gamma * gnielinski_developing(re_turb, Pr, D_L)


@_jit
def h_paper(T, v, out, oil, idx_ch, gas, idx_gas, T_amb, consts, scale,
            i_path, i_ch, i_D, i_vfac, i_floor, i_inv, i_L,
            d_path, d_D, d_vfac, d_ch, d_up, d_fluid, d_wall,
            fa_path, fa_L, fa_up,
            fg_path, fg_L, fg_up, fg_wall,
            te_path, te_L, te_D,
            re_path, re_L, re_D,
            gp_path, gp_D, gp_lnr,
            amb_walls, air_pos, air_L3, work,
            tm_path, tm_L, tm_D, tm_Lf, gp_film, gp_fch, gp_Lc, gp_Di, gp_Do, gp_wall):
    # oil properties per chamber (correlations.OilProperties, check=False)
    walther, vA, vB, vC, rho15, alpha, sg, k20, kslope = (oil[0], oil[1], oil[2], oil[3], oil[4], oil[5], oil[6],
                                                          oil[7], oil[8])
    nch = idx_ch.shape[0]
    nw = amb_walls.shape[0]
    nu_i = i_D.shape[0]
    # scratch (work, 4 nch + 5 nw + nu_i): per chamber nu, k, Pr, beta; per ambient wall T, nu, k, Pr, g/T_f |dT|; hu
    o_nu, o_k, o_Pr, o_beta = work[:nch], work[nch:2 * nch], work[2 * nch:3 * nch], work[3 * nch:4 * nch]
    w0 = 4 * nch
    a_Tw, a_nu, a_k = work[w0:w0 + nw], work[w0 + nw:w0 + 2 * nw], work[w0 + 2 * nw:w0 + 3 * nw]
    a_Pr, a_a = work[w0 + 3 * nw:w0 + 4 * nw], work[w0 + 4 * nw:w0 + 5 * nw]
    hu = work[w0 + 5 * nw:w0 + 5 * nw + nu_i]
    for i in range(nch):
        Tc = T[idx_ch[i]]
        if walther > 0.0:
            nu = (10.0 ** (10.0 ** (vA - vB * math.log10(Tc))) - 0.7) * 1.0e-6
        else:
            nu = math.exp(vA + vB / ((Tc - 273.15) - vC)) * 1.0e-6
        k = k20 - kslope * (Tc - t20)
        rho = rho15 * (1.0 - alpha * (Tc - t15))
        cp = (0.388 + 0.00045 * (1.8 * (Tc - 273.15) + 32.0)) * btu / math.sqrt(sg)
        o_nu[i] = nu
        o_k[i] = k
        o_Pr[i] = rho * nu * cp / k
        o_beta[i] = alpha / (1.0 - alpha * (Tc - t15))
    # the gas at its temperature and mean-volume pressure (gas: has, nitrogen, R, m, V0)
    g_nu = g_k = g_Pr = Tg = 0.0
    if gas[0] > 0.0:
        Tg = T[idx_gas]
        p = gas[3] * gas[2] * Tg / gas[4]
        if gas[1] > 0.0:
            p15 = (Tg / 273.15) ** 1.5
            mu = suth_p(p15, Tg, 1.663e-5, 273.15, 107.0)
            rho = p / (r_n2 * Tg)
            g_k = suth_p(p15, Tg, 0.0242, 273.15, 150.0)
            cp = 1040.0
        else:
            p15 = (Tg / 273.15) ** 1.5
            mu = suth_p(p15, Tg, 1.716e-5, 273.15, 110.4)
            rho = p / (r_air * Tg)
            g_k = suth_p(p15, Tg, 0.0241, 273.15, 194.0)
            cp = 1005.0 + 0.1 * (Tg - 300.0)
        g_nu = mu / rho
        g_Pr = mu * cp / g_k
    # the ambient air's film at every wall facing it
    for i in range(nw):
        Tw = T[amb_walls[i]]
        Tf = 0.5 * (Tw + T_amb)
        p15 = (Tf / 273.15) ** 1.5
        mu = suth_p(p15, Tf, 1.716e-5, 273.15, 110.4)
        k = suth_p(p15, Tf, 0.0241, 273.15, 194.0)
        a_Tw[i] = Tw
        a_nu[i] = mu / (p_std / (r_air * Tf))
        a_k[i] = k
        a_Pr[i] = mu * (1005.0 + 0.1 * (Tf - 300.0)) / k
        a_a[i] = g / Tf * abs(Tw - T_amb)
    av = abs(v)
    C_int, m_int, C_ext, m_ext = consts[0], consts[1], consts[2], consts[3]
    regime = consts[4] > 0.0
    fan, n_mixed, oil_film, film_Re, rh = consts[5], consts[6], consts[7] > 0.0, consts[8], consts[9] > 0.0
    # internal: the fitted power law with its laminar floor (paper), or the regime-aware blend (recommended), per
    # distinct parameter set
    for u in range(nu_i):
        ci = i_ch[u]
        Re = i_vfac[u] * av * i_D[u] / o_nu[ci]
        if regime:
            Nu = internal_regime(Re, o_Pr[ci], i_L[u], i_D[u], i_floor[u])
        else:
            Nu = max(C_int * Re ** m_int * o_Pr[ci] ** (1.0 / 3.0), i_floor[u])
        hu[u] = scale[0] * Nu * o_k[ci] / i_D[u]
    for j in range(i_path.shape[0]):
        out[i_path[j]] = hu[i_inv[j]]
    # disc: Sparrow-Geiger floored by the horizontal plate (L = D/4)
    for j in range(d_path.shape[0]):
        ci = d_ch[j]
        dT = T[d_wall[j]] - T[d_fluid[j]]
        D = d_D[j]
        L = D / 4
        Ra = g * o_beta[ci] * abs(dT) * L ** 3 / o_nu[ci] ** 2 * o_Pr[ci]
        Nf = plate(Ra, d_up[j] == (dT > 0))
        Re = d_vfac[j] * av * D / o_nu[ci]
        if regime:  # correlations.nusselt_disc_regime: max(laminar stagnation flow, Sparrow-Geiger)
            sq = math.sqrt(Re)
            Nu = max(sibulkin * sq * o_Pr[ci] ** 0.4, 1.05 * sq * o_Pr[ci] ** 0.36)
        else:
            Nu = 1.05 * math.sqrt(Re) * o_Pr[ci] ** 0.36
        out[d_path[j]] = scale[1] * max(Nu * o_k[ci] / D, Nf * o_k[ci] / (D / 4))
    s = 0  # the air slots: free_air, tube_ext, rod_ext one after the other (ConvectionClasses.air)
    for j in range(fa_path.shape[0]):
        w = air_pos[s]
        Ra = a_a[w] * air_L3[s] / a_nu[w] ** 2 * a_Pr[w]
        out[fa_path[j]] = scale[3] * (plate(Ra, fa_up[j] == (a_Tw[w] > T_amb)) * a_k[w] / fa_L[j])
        s += 1
    for j in range(fg_path.shape[0]):
        Tw = T[fg_wall[j]]
        Ra = g / Tg * abs(Tw - Tg) * fg_L[j] ** 3 / g_nu ** 2 * g_Pr
        out[fg_path[j]] = scale[3] * plate(Ra, fg_up[j] == (Tw > Tg)) * g_k / fg_L[j]
    for j in range(te_path.shape[0]):
        w = air_pos[s]
        Ra = a_a[w] * air_L3[s] / a_nu[w] ** 2 * a_Pr[w]
        L, D = te_L[j], te_D[j]
        Nf = popiel(max(Ra, 1e-6), a_Pr[w], L, D)
        Re = av * L / a_nu[w]
        hf = C_ext * Re ** m_ext * a_Pr[w] ** (1.0 / 3.0) * a_k[w] / L
        if fan > 0.0:  # TubeExt.forced: the fan's cross-flow where larger
            hf = max(hf, churchill_bernstein(fan * D / a_nu[w], a_Pr[w]) * a_k[w] / D)
        out[te_path[j]] = scale[2] * max(hf, Nf * a_k[w] / L)
        s += 1
    for j in range(re_path.shape[0]):
        w = air_pos[s]
        Ra = a_a[w] * air_L3[s] / a_nu[w] ** 2 * a_Pr[w]
        Nf = popiel(max(Ra, 1e-6), a_Pr[w], re_L[j], re_D[j])
        hr = Nf * a_k[w] / re_L[j]
        if fan > 0.0:
            D = re_D[j]
            hr = max(hr, churchill_bernstein(fan * D / a_nu[w], a_Pr[w]) * a_k[w] / D)
        out[re_path[j]] = scale[3] * hr
        s += 1
    for j in range(tm_path.shape[0]):  # tube_mixed: the forced law on L_f and free convection, Churchill-Usagi
        w = air_pos[s]
        Ra = a_a[w] * air_L3[s] / a_nu[w] ** 2 * a_Pr[w]
        L, D, Lf = tm_L[j], tm_D[j], tm_Lf[j]
        Nf = popiel(max(Ra, 1e-6), a_Pr[w], L, D)
        Re = av * Lf / a_nu[w]
        hf = C_ext * Re ** m_ext * a_Pr[w] ** (1.0 / 3.0) * a_k[w] / Lf
        if fan > 0.0:
            hf = max(hf, churchill_bernstein(fan * D / a_nu[w], a_Pr[w]) * a_k[w] / D)
        hn = Nf * a_k[w] / L
        Nu = churchill_usagi(hf * Lf / a_k[w], hn * Lf / a_k[w], n_mixed)
        out[tm_path[j]] = scale[2] * Nu * a_k[w] / Lf
        s += 1
    for j in range(gp_path.shape[0]):
        if oil_film and gp_film[j] > 0.0:  # methods.gap.film_h: Nusselt's laminar falling oil film
            ci = gp_fch[j]
            delta = (3.0 * o_nu[ci] ** 2 * film_Re / (4.0 * g)) ** (1.0 / 3.0)
            out[gp_path[j]] = scale[4] * (film_nu * o_k[ci] / delta)
        else:
            ratio = 1.0  # pure conduction across the narrow gap
            if rh:  # Raithby-Hollands k_eff/k (correlations.conductivity_ratio_concentric_annulus_raithby_hollands)
                Tw = T[gp_wall[j]]
                Ra = max(g / Tg * abs(Tw - Tg) * 2 * gp_Lc[j] ** 3 / g_nu ** 2 * g_Pr, 1e-9)
                Di, Do = gp_Di[j], gp_Do[j]
                Ra_c = math.log(Do / Di) ** 4 * Ra / ((0.5 * (Do - Di)) ** 3 * (Di ** -0.6 + Do ** -0.6) ** 5)
                ratio = 1.0 if Ra_c < rh_conduction else max(0.386 * (g_Pr / (0.861 + g_Pr)) ** 0.25 * Ra_c ** 0.25, 1.0)
            out[gp_path[j]] = scale[4] * (2 * g_k * ratio / (gp_D[j] * gp_lnr[j]))


@_jit
def oil_nu(vis, T):
    if vis[0] > 0.0:
        return (10.0 ** (10.0 ** (vis[1] - vis[2] * math.log10(T))) - 0.7) * 1.0e-6
    return math.exp(vis[1] + vis[2] / ((T - 273.15) - vis[3])) * 1.0e-6


@_jit
def table(s, vv, f):
    n = vv.shape[0]
    if s > vv[n - 1]:
        return f[n - 1] + (f[n - 1] - f[n - 2]) / (vv[n - 1] - vv[n - 2]) * (s - vv[n - 1])
    j = 0
    while j < n - 2 and s >= vv[j + 1]:
        j += 1
    return (f[j + 1] - f[j]) / (vv[j + 1] - vv[j]) * (s - vv[j]) + f[j]


@_jit
def tail(x, v, T, delta, out, idx_ch, up, down, rates, mean, rho_p, oil, pw, coef0, coef1, p_up, p_down,
         vv, reb, com, fade, gas, kin, o_src, o_gas, n_fric):
    """[mdot | sources | gas V, dV/dt] at one time (DamperSignal.tail)."""
    nl = idx_ch.shape[0]
    ns = rates.shape[0]
    if ns:
        if mean > 0:
            Tm = 0.0
            for i in range(nl):
                Tm += T[idx_ch[i]]
            rho_m = rho_p[0] * (1.0 - rho_p[1] * (Tm / nl - t15))
        for i in range(ns):
            if mean > 0:
                rho = rho_m
            else:
                Tu = T[idx_ch[up[i]]] if v >= 0 else T[idx_ch[down[i]]]
                rho = rho_p[0] * (1.0 - rho_p[1] * (Tu - t15))
            out[i] = rho * rates[i] * v
    for i in range(o_src, o_gas):
        out[i] = 0.0
    sgn = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
    if pw[0] > 0:  # has_power: pw = (has, friction of the force, friction deposited, includes_gas, gas_force_area)
        reb_ = v >= 0
        Tu = T[idx_ch[p_up]] if reb_ else T[idx_ch[p_down]]
        s = abs(v)
        F = table(s, vv, reb) if reb_ else -table(s, vv, com)
        if fade[0] == 1.0:
            F = F * ((1 - fade[1]) + fade[1] * (oil_nu(oil, Tu) / fade[3]) ** fade[2])
        elif fade[0] == 2.0:
            F = F * max(1 - fade[4] * (Tu - fade[5]), 0.05)
        if pw[1]:
            F = F + pw[1] * sgn
        if pw[3] > 0:
            V = gas[0] * (gas[1] + gas[2] * x)
            F = F + (gas[3] * gas[4] * T[int(gas[5])] / V - 101325.0) * pw[4]
        F_h = F - pw[2] * sgn if pw[2] else F
        P = max(F_h * v, 0.0)
        cf = coef0 if reb_ else coef1
        for i in range(nl):
            out[o_src + i] = cf[i] * P
        if kin[0] > 0:
            ik = int(kin[1])
            ek = (-kin[2] if reb_ else kin[2]) * abs(out[ik]) * 0.5 * (kin[3] * v) ** 2
            out[o_src + up[ik]] += ek
            out[o_src + down[ik]] -= ek
        if pw[2]:
            pf = pw[2] * abs(v) / n_fric
            for i in range(o_src + nl, o_gas):
                out[i] = pf
    else:
        for i in range(nl):
            out[o_src + i] = 0.0
    if gas[6] > 0:  # a gas space: its volume (less the expanded oil's) and dV/dt
        Vg = gas[0] * (gas[1] + gas[2] * x)
        if gas[7] > 0:
            Vg = Vg - gas[0] * delta
        out[o_gas] = Vg
        out[o_gas + 1] = gas[8] * v





@_jit
def masses(x, v, T, x0, out, idx_ch, up, down, rates, mean, rho_p):
    """The masses the streams have moved since t = 0 at one time (DamperSignal.masses): rho rate (x - x0)."""
    nl = idx_ch.shape[0]
    Tm = 0.0
    for i in range(nl):
        Tm += T[idx_ch[i]]
    for i in range(rates.shape[0]):
        Tu = Tm / nl if mean > 0 else (T[idx_ch[up[i]]] if v >= 0 else T[idx_ch[down[i]]])
        out[i] = rho_p[0] * (1.0 - rho_p[1] * (Tu - t15)) * rates[i] * (x - x0)


def _entry(disp, args):
    """The compiled entry of dispatcher ``disp`` for exactly the types of ``args`` (compiled here if needed): calling
    it skips numba's per-call type dispatch (some 40 arguments: the larger part of a call's cost). Its callers pass
    arguments of those same types only (checked: :func:`_is_vec`)."""
    tys = tuple(_nb.typeof(a) for a in args)
    disp(*args)
    cres = disp.overloads.get(tys)
    return cres.entry_point if cres is not None else disp


def _is_vec(a):
    """Whether ``a`` is a 1-D C-contiguous float64 array (the type the entries were compiled for)."""
    return type(a) is np.ndarray and a.dtype == np.float64 and a.ndim == 1 and a.flags.c_contiguous


def _kernel():
    return h_paper, tail, masses


def plan(sig):
    """(CompiledH, None) if the compiled kernel covers signal ``sig``'s configuration, else (None, the reason)."""
    if _nb is None:
        return None, "numba is not installed"
    from correlations.properties.oil import OilProperties

    from .methods import get_method
    from .methods.disc import Disc
    from .methods.free_air import FreeAir
    from .methods.free_gas import FreeGas
    from .methods.gap import Gap
    from .methods.internal import Internal
    from .methods.rod_ext import RodExt
    from .methods.tube_ext import TubeExt
    from .methods.tube_mixed import TubeMixed

    rec = sig.rec
    cl = rec.classes
    builtin = {"internal": Internal, "disc": Disc, "free_air": FreeAir, "free_gas": FreeGas, "tube_ext": TubeExt,
               "rod_ext": RodExt, "gap": Gap, "tube_mixed": TubeMixed}
    for c in cl.arr:
        if c not in _COVERED:
            return None, f"convection method {c!r} has no compiled form"
        if type(get_method(c)) is not builtin[c] or type(cl.method[c]) is not builtin[c]:
            return None, f"convection method {c!r} is a user-registered replacement"
    k = sig.consts
    if k.get("correlations", "paper") not in ("paper", "regime"):
        return None, f"heat_transfer.correlations = {k.get('correlations')!r} (only 'paper' and 'regime' are compiled)"
    if "gap" in cl.arr and k.get("gap_model", "conduction") not in ("conduction", "oil_film", "raithby_hollands"):
        return None, f"heat_transfer.gas_gap = {k.get('gap_model')!r} has no compiled form"
    if "tube_mixed" in cl.arr and k.get("ext_length", "tube") not in ("tube", "stroke"):
        return None, f"heat_transfer.external_length = {k.get('ext_length')!r} is not compiled"
    oil = rec.oil
    if type(oil) is not OilProperties or oil.viscosity_model not in ("walther", "vogel"):
        return None, f"oil model {type(oil).__name__} / {getattr(oil, 'viscosity_model', None)!r} is not compiled"
    if rec.gas is not None and rec.gas_props[0] not in ("N2", "air"):
        return None, f"gas species {rec.gas_props[0]!r} is not compiled"
    groups = {c: cl.method[c].group for c in cl.arr}
    if any(groups[c] != g for c, g in (("internal", "internal"), ("disc", "disc"), ("free_air", "free"),
                                        ("free_gas", "free"), ("tube_ext", "external"), ("rod_ext", "free"),
                                        ("gap", "gas_gap"), ("tube_mixed", "external")) if c in groups):
        return None, "a method's scale group differs from the built-in one"
    air = [c for c in cl.arr if cl.method[c].faces_air]
    if air != [c for c in ("free_air", "tube_ext", "rod_ext", "tube_mixed") if c in cl.arr]:
        return None, f"air-facing classes in an unexpected order {air}"
    return CompiledH(sig), None


class _LengthCtx:
    """What :meth:`TubeMixed._length` reads (``ext_length``): the forced law's length is fixed per path."""

    def __init__(self, ext_length):
        self.ext_length = ext_length


class CompiledH:
    """h of every convection path of a signal's classes at one time, by one numba call (see the module text)."""

    def __init__(self, sig):
        rec, cl = sig.rec, sig.rec.classes
        oil = rec.oil
        if oil.viscosity_model == "walther":
            vis = (1.0, float(oil.walther_A), float(oil.walther_B), 0.0)
        else:
            vis = (0.0, float(oil.vogel_a), float(oil.vogel_b), float(oil.vogel_c))
        self.oil = np.array([*vis, oil.rho15, oil.alpha, oil.specific_gravity, oil.conductivity_20C,
                             oil.conductivity_slope], dtype=float)
        self.idx_ch = np.asarray(sig.idx_ch, dtype=np.int64)
        if rec.gas is not None:
            species, R, cv, m_gas = rec.gas_props
            self.gas = np.array([1.0, 1.0 if species == "N2" else 0.0, R, m_gas, sig.V_gas0], dtype=float)
            self.idx_gas = int(sig.idx_gas)
        else:
            self.gas, self.idx_gas = np.zeros(5), 0
        self.T_amb = float(rec.T_amb)
        k = sig.consts
        self.consts = np.array([k.get("C_int", 0.0), k.get("m_int", 0.0), k.get("C_ext", 0.0), k.get("m_ext", 0.0),
                                1.0 if k.get("correlations", "paper") == "regime" else 0.0, float(k.get("fan", 0.0)),
                                float(k.get("n_mixed", 3.0)), 1.0 if k.get("gap_model") == "oil_film" else 0.0,
                                float(k.get("film_Re", 4.0)),
                                1.0 if k.get("gap_model") == "raithby_hollands" else 0.0], dtype=float)
        sc = sig.scale
        self.scale = np.array([sc["internal"], sc["disc"], sc["external"], sc["free"], sc["gas_gap"]], dtype=float)
        zi, zf, zb = np.zeros(0, np.int64), np.zeros(0), np.zeros(0, np.bool_)

        def col(c, key, kind):
            p = cl.arr.get(c)
            if p is None:
                return {"i": zi, "f": zf, "b": zb}[kind]
            a = np.asarray(p[key])
            return np.ascontiguousarray(a, dtype={"i": np.int64, "f": np.float64, "b": np.bool_}[kind])

        self.args = (
            col("internal", "path", "i"), col("internal", "u_chamber", "i"), col("internal", "u_D", "f"),
            col("internal", "u_vfac", "f"), col("internal", "u_floor", "f"), col("internal", "u_inv", "i"),
            col("internal", "u_L", "f"),
            col("disc", "path", "i"), col("disc", "D", "f"), col("disc", "vfac", "f"), col("disc", "chamber", "i"),
            col("disc", "up", "b"), col("disc", "fluid", "i"), col("disc", "wall", "i"),
            col("free_air", "path", "i"), col("free_air", "L", "f"), col("free_air", "up", "b"),
            col("free_gas", "path", "i"), col("free_gas", "L", "f"), col("free_gas", "up", "b"), col("free_gas", "wall", "i"),
            col("tube_ext", "path", "i"), col("tube_ext", "L", "f"), col("tube_ext", "D", "f"),
            col("rod_ext", "path", "i"), col("rod_ext", "L", "f"), col("rod_ext", "D", "f"),
            col("gap", "path", "i"), col("gap", "D", "f"), col("gap", "lnr", "f"),
            np.ascontiguousarray(cl.amb_walls, dtype=np.int64),
            np.ascontiguousarray(cl.air_pos if cl.air_pos is not None else zi, dtype=np.int64),
            np.ascontiguousarray(cl.air_L3 if cl.air_L3 is not None else zf, dtype=np.float64),
        )
        nch, nw, nu_i = len(self.idx_ch), len(self.args[-3]), len(self.args[2])
        self.args += (np.zeros(4 * nch + 5 * nw + nu_i),)  # the kernel's scratch
        tm = cl.arr.get("tube_mixed")
        if tm is not None:  # TubeMixed._length: the forced law's length, fixed per path
            Lf = cl.method["tube_mixed"]._length(_LengthCtx(k.get("ext_length", "tube")), tm)
            Lf = np.array(np.broadcast_to(Lf, tm["L"].shape), dtype=np.float64)  # a writable copy: one numba type
        else:
            Lf = zf
        gp = cl.arr.get("gap")
        film = col("gap", "film", "f") if gp is not None and "film" in gp else np.zeros(len(self.args[27]))
        ngp = len(self.args[27])
        fch = (np.array(np.broadcast_to(np.maximum(np.asarray(gp["film_chamber"], dtype=np.int64), 0), (ngp,)),
                        dtype=np.int64) if gp is not None and "film_chamber" in gp else np.zeros(ngp, np.int64))

        def gcol(key, kind):  # a gap column as a writable (ngp,) array (readonly arrays are another numba type)
            if gp is None:
                return {"i": zi, "f": zf}[kind]
            return np.array(np.broadcast_to(np.asarray(gp[key]), (ngp,)), dtype={"i": np.int64, "f": np.float64}[kind])

        self.args += (col("tube_mixed", "path", "i"), col("tube_mixed", "L", "f"), col("tube_mixed", "D", "f"), Lf,
                      np.array(np.broadcast_to(film, (ngp,)), dtype=np.float64), fch,
                      gcol("Lc", "f"), gcol("D_i", "f"), gcol("D_o", "f"), gcol("wall", "i"))
        self.n = cl.n
        self.kernel = _kernel()[0]
        self.rest = (self.oil, self.idx_ch, self.gas, self.idx_gas, self.T_amb, self.consts, self.scale, *self.args)
        T0 = np.full(int(max(sig.idx_ch.max(initial=0), cl.amb_walls.max(initial=0), self.idx_gas,
                             *[int(np.max(a, initial=0)) for a in self.args if a.dtype == np.int64])) + 1, 300.0)
        self.fast = _entry(self.kernel, (T0, 0.0, np.zeros(self.n), *self.rest))

    def __call__(self, v, T, out=None):
        """h [W/m² K] of every path, (n,), at speed ``v`` [m/s] and temperatures ``T`` [K]."""
        if out is None:
            out = np.zeros(self.n)
        (self.fast if _is_vec(T) and _is_vec(out) else self.kernel)(T, float(v), out, *self.rest)
        return out


def plan_tail(sig):
    """(CompiledTail, None) if the compiled kernel covers the entries after the areas (:meth:`DamperSignal.tail`:
    streams, deposited power, friction, gas volume) of signal ``sig``, else (None, the reason)."""
    if _nb is None:
        return None, "numba is not installed"
    from correlations.properties.oil import OilProperties

    rec = sig.rec
    oil = rec.oil
    if type(oil) is not OilProperties or oil.viscosity_model not in ("walther", "vogel"):
        return None, f"oil model {type(oil).__name__} is not compiled"
    if sig.stream_density not in ("mean", "upstream"):
        return None, f"dissipation.stream_density = {sig.stream_density!r} is not compiled"
    if sig.has_power:
        f = rec.force
        if len(f.tables) != 1:
            return None, "a force model with several temperature tables is not compiled"
        if f.fade not in ("viscosity", "linear", "none"):
            return None, f"force.fade = {f.fade!r} is not compiled"
        if f.fade == "viscosity":
            Ts = np.array([260.0, 320.0, 410.0])
            if not np.array_equal(np.asarray(f.nu(Ts), dtype=float), oil.kinematic_viscosity(Ts, check=False)):
                return None, "the force fade's viscosity is not the oil's"
        if np.shape(sig.coef) != (2, len(sig.idx_ch)):
            return None, "the deposit rule's shape is not compiled"
        if sig.includes_gas and rec.gas is None:
            return None, "the gas force without a gas space"
    return CompiledTail(sig), None


class CompiledTail:
    """:meth:`DamperSignal.tail` at one time, by one numba call (a prescribed force is left to numpy)."""

    def __init__(self, sig):
        rec = sig.rec
        oil = rec.oil
        if oil.viscosity_model == "walther":
            self.vis = np.array([1.0, float(oil.walther_A), float(oil.walther_B), 0.0])
        else:
            self.vis = np.array([0.0, float(oil.vogel_a), float(oil.vogel_b), float(oil.vogel_c)])
        self.idx_ch = np.asarray(sig.idx_ch, dtype=np.int64)
        self.up = np.asarray(sig.up, dtype=np.int64).reshape(-1)
        self.down = np.asarray(sig.down, dtype=np.int64).reshape(-1)
        self.rates = np.asarray(sig.rates, dtype=float).reshape(-1)
        self.mean = 1 if sig.stream_density == "mean" else 0
        self.rho_p = np.array([oil.rho15, oil.alpha], dtype=float)
        nl = len(self.idx_ch)
        gas = rec.gas
        exp_gas = gas is not None and rec.expansion is not None and rec.expansion["gas"] == gas.name
        if gas is not None:
            species, R, cv, m_gas = rec.gas_props
            self.gas = np.array([gas.area, gas.hi[0] - gas.lo[0], gas.hi[1] - gas.lo[1], m_gas, R, float(sig.idx_gas),
                                 1.0, 1.0 if exp_gas else 0.0, gas.dV_dx], dtype=float)
        else:
            self.gas = np.zeros(9)
        self.exp_gas = exp_gas
        f = rec.force
        fr = float(f.friction) if rec.friction_targets else 0.0
        self.pw = np.array([1.0 if sig.has_power else 0.0, float(f.friction) if sig.has_power else 0.0, fr,
                            1.0 if sig.includes_gas else 0.0, float(sig.gas_force_area or 0.0)])
        if sig.has_power:
            self.coef0 = np.ascontiguousarray(sig.coef[0], dtype=float)
            self.coef1 = np.ascontiguousarray(sig.coef[1], dtype=float)
            self.p_up, self.p_down = int(sig.p_up), int(sig.p_down)
            self.vv, self.reb, self.com = (np.ascontiguousarray(a, dtype=float) for a in (f._v[0], f._reb[0], f._com[0]))
            kind = {"none": 0.0, "viscosity": 1.0, "linear": 2.0}[f.fade]
            self.fade = np.array([kind, f.w, f.m, getattr(f, "_nu_ref", 1.0), f.a, f.T_ref], dtype=float)
        else:
            self.coef0 = self.coef1 = np.zeros(nl)
            self.p_up = self.p_down = 0
            self.vv = self.reb = self.com = np.zeros(2)
            self.fade = np.zeros(6)
        self.kin = np.zeros(4) if sig.kin is None else np.array([1.0, *map(float, sig.kin)])
        self.o_src, self.o_gas = sig.off_src - sig.off_mdot, sig.off_gas - sig.off_mdot
        self.n_fric = max(1, len(rec.friction_targets))
        self.kernel = _kernel()[1]
        self.rest = (self.idx_ch, self.up, self.down, self.rates, self.mean, self.rho_p, self.vis, self.pw, self.coef0,
                     self.coef1, self.p_up, self.p_down, self.vv, self.reb, self.com, self.fade, self.gas, self.kin,
                     self.o_src, self.o_gas, self.n_fric)
        T0 = np.full(sig.rec.classes.n + int(max(self.idx_ch.max(initial=0), self.gas[5])) + 1, 300.0)
        self.fast = _entry(self.kernel, (0.0, 0.0, T0, 0.0, np.zeros(sig.size - sig.off_mdot), *self.rest))
        self.x0 = float(sig.rec.x0)
        self.m_rest = self.rest[:6]
        self.m_fast = _entry(_kernel()[2], (0.0, 0.0, T0, self.x0, np.zeros(len(self.rates)), *self.m_rest))

    def masses(self, x, v, T):
        """The streams' moved masses [kg] at one time, (n_streams,) (:meth:`DamperSignal.masses`)."""
        out = np.empty(len(self.rates))
        (self.m_fast if _is_vec(T) else _kernel()[2])(float(x), float(v), T, self.x0, out, *self.m_rest)
        return out

    def __call__(self, x, v, T, delta, out):
        """Fill ``out`` (the signal's entries from ``off_mdot`` on, (size - off_mdot,)) at extension ``x``, speed ``v``;
        False where the expanded oil fills the gas space (numpy then raises the error)."""
        (self.fast if _is_vec(T) and _is_vec(out) else self.kernel)(float(x), float(v), T, float(delta), out, *self.rest)
        return not (self.exp_gas and out[self.o_gas] <= 0)


# ---------------------------------------------------------------- the whole explicit step (fvthermal.explicit_numba)
@_jit
def _signal(x, v, T, Vl, s, off, var, var_T, rows, rho, h_rest, t_rest):
    """The damper signal at one time into ``s`` (:meth:`DamperSignal.combine`): the moving overlaps at extension
    ``x``, the free-surface shift from the liquid volumes ``Vl`` and the oil's density, the overlaps that move with
    it, h (:func:`h_paper`) and the tail (:func:`tail`). False where the expanded oil fills the gas space."""
    off_A, off_mdot, nc, expansion, o_gas, exp_gas = off[0], off[1], off[2], off[3], off[4], off[5]
    s_lo, s_hi, s1, a0, a1, b0, b1, mult, sh_lo, sh_hi, sh_s = rows
    for q in range(var.shape[0]):  # the moving overlaps (DamperSignal.overlaps_rows at delta = 0)
        i = var[q]
        sx = s1[i] * x + 0.0 * sh_s[i]
        lo = max(s_lo[i] + sx, a0[i] + a1[i] * x + 0.0 * sh_lo[i])
        hi = min(s_hi[i] + sx, b0[i] + b1[i] * x + 0.0 * sh_hi[i])
        s[off_A + i] = max(hi - lo, 0.0) * mult[i]
    delta = 0.0
    if expansion:
        idx_ch = t_rest[0]
        rho15, alpha, rho0, area = rho[0], rho[1], rho[2], rho[3]
        dV = 0.0
        for i in range(Vl.shape[0]):
            dV = dV + Vl[i] * (rho0 / (rho15 * (1.0 - alpha * (T[idx_ch[i]] - t15))) - 1.0)
        delta = dV / area
        for q in range(var_T.shape[0]):
            i = var_T[q]
            sx = s1[i] * x + delta * sh_s[i]
            lo = max(s_lo[i] + sx, a0[i] + a1[i] * x + delta * sh_lo[i])
            hi = min(s_hi[i] + sx, b0[i] + b1[i] * x + delta * sh_hi[i])
            s[off_A + i] = max(hi - lo, 0.0) * mult[i]
    if nc:
        h_paper(T, v, s[:nc], *h_rest)
    out = s[off_mdot:]
    tail(x, v, T, delta, out, *t_rest)
    return not (exp_gas and out[o_gas] <= 0)


@_jit
def explicit_block(k, k1, kb, nsteps, pending, skip, ts, h_last, dt, rec_st, first, st, bTs, eng_fix, adv_fix, W,
                   xs, vs, Vls, s, off, var, var_T, rows, rho, dst, idx, dst_t, idx_t, const_t, mout, x0, has_tr,
                   h_rest, t_rest, m_rest):
    """Explicit Euler steps k .. k1 - 1 of the damper network, the signal included (:func:`_signal`, the moved masses
    :func:`masses`, the engine's :func:`fvthermal.explicit_numba.eval_step` and ``advance``); row j of the time-only
    arrays is the time of step kb + j. The outputs are recorded on the way (:func:`fvthermal.explicit_numba.record`
    into the recorder's arrays ``rec_st``). Returns (status, the step it stopped at) (fvthermal.explicit_numba)."""
    z, T, Tx, Tg, r, m_cur, m_next, acc, M, cap, e = st
    Wp, Wi, Wd = W
    kr, fr, t_eval = rec_st[0], rec_st[1], rec_st[2]
    IX = eng_fix[0]
    thr = t_eval[kr[0]] if kr[0] < t_eval.shape[0] else np.inf
    for kk in range(k, k1):
        j = kk - kb
        last = kk == nsteps
        h = 0.0 if last else (dt if kk + 1 < nsteps else h_last)
        if not (pending and kk == k):
            if not _signal(xs[j], vs[j], T, Vls[j], s, off, var, var_T, rows, rho, h_rest, t_rest):
                return 5, kk
            for i in range(dst.shape[0]):
                z[dst[i]] = s[idx[i]]
            if has_tr and not last:
                masses(xs[j + 1], vs[j + 1], T, x0, mout, *m_rest)
                for i in range(const_t.shape[0]):
                    m_next[i] = const_t[i]
                for i in range(dst_t.shape[0]):
                    m_next[dst_t[i]] = mout[idx_t[i]]
            status = _xn.eval_step(z, T, Tx, Tg, r, m_cur, m_next, h, last, first and kk == k, bTs[j], *eng_fix,
                                   Wp, Wi, Wd)
            if status:
                return status, kk
            tn = ts[j] if last else ts[j + 1]
            if thr <= tn + 1e-9 * max(1.0, abs(tn)):  # the numpy loop's push (an output time within this step)
                thr = _xn.record(ts[j], kr, fr, t_eval, rec_st[3], rec_st[4], rec_st[5], rec_st[6], rec_st[7],
                                 rec_st[8], rec_st[9], rec_st[10], rec_st[11], z, T, M, IX)
        if last:
            return 6, kk + 1
        status = _xn.advance(r, acc, M, T, cap, e, skip and kk == k, *adv_fix)
        if status:
            return status, kk
    return 6, k1


class ExplicitRunner:
    """Blocks of explicit Euler steps of a damper network in one numba call each (:func:`explicit_block`), for
    :func:`fvthermal.explicit_numba.compiled_loop`; built by :func:`explicit_runner`."""

    def __init__(self, sig, h, t, main, transferred, const_t):
        self.sig = sig
        (g, dst, idx), = main
        self.dst = np.ascontiguousarray(dst, dtype=np.int64)
        self.idx = np.ascontiguousarray(np.arange(sig.size) if idx is None else idx, dtype=np.int64)
        if transferred:
            (gt, dst_t, idx_t), = transferred
            self.dst_t = np.ascontiguousarray(dst_t, dtype=np.int64)
            self.idx_t = np.ascontiguousarray(np.arange(gt.size) if idx_t is None else idx_t, dtype=np.int64)
        else:
            self.dst_t = self.idx_t = np.zeros(0, np.int64)
        self.const_t = np.ascontiguousarray(const_t, dtype=float)
        self.has_tr = bool(transferred)
        rec = sig.rec
        self.s = np.zeros(sig.size)
        self.s[sig.off_A:sig.off_mdot] = sig.const_val
        self.var = np.ascontiguousarray(sig.var, dtype=np.int64)
        self.var_T = np.ascontiguousarray(sig.var_T, dtype=np.int64)
        expansion = rec.expansion is not None
        self.off = np.array([sig.off_A, sig.off_mdot, rec.n_conv, int(expansion), t.o_gas, int(t.exp_gas)], dtype=np.int64)
        self.rows = tuple(np.ascontiguousarray(a, dtype=float) for a in (sig.s_lo, sig.s_hi, sig.s1, sig.a0, sig.a1,
                                                                       sig.b0, sig.b1, sig.mult, sig.sh_lo, sig.sh_hi,
                                                                       sig.sh_s))
        self.rho = np.array([rec.oil.rho15, rec.oil.alpha, sig.rho0 if expansion else 0.0,
                             rec.expansion["area"] if expansion else 1.0], dtype=float)
        self.h_rest, self.t_rest, self.m_rest = h.rest, t.rest, t.m_rest
        self.mout = np.zeros(len(t.rates))
        self.x0 = float(rec.x0)
        self.liquids = rec.liquids if expansion else ()
        self._ts = self._tp = None

    def __call__(self, k, k1, kb, nsteps, pending, skip, ts, h_last, dt, rec_st, first, st, bTs, eng_fix, adv_fix, W):
        if ts is not self._ts:  # a new block of times: the kinematics, as arrays (DamperSignal.kinematics)
            x, v, F_given = self.sig.kinematics(ts)
            if F_given is not None:  # pragma: no cover - refused by explicit_runner
                raise RuntimeError("a prescribed force has no compiled explicit step")
            xs = np.ascontiguousarray(x[:, 0])
            Vls = np.ascontiguousarray(np.stack([f.volume(xs) for f in self.liquids], axis=1) if self.liquids
                                       else np.zeros((len(xs), 0)))
            self._ts, self._tp = ts, (xs, np.ascontiguousarray(v[:, 0]), Vls)
        xs, vs, Vls = self._tp
        status, j = explicit_block(k, k1, kb, nsteps, pending, skip, ts, h_last, dt, rec_st, first, st, bTs, eng_fix,
                                   adv_fix, W, xs, vs, Vls, self.s, self.off, self.var, self.var_T, self.rows,
                                   self.rho, self.dst, self.idx, self.dst_t, self.idx_t, self.const_t, self.mout,
                                   self.x0, self.has_tr, self.h_rest, self.t_rest, self.m_rest)
        return int(status), int(j)


def explicit_runner(sig, main, transferred, const_main, const_t):
    """An :class:`ExplicitRunner` for signal ``sig``'s groups ``main`` (the coefficients) and ``transferred`` (the
    moved masses), or (None, the reason) where the compiled step does not cover them."""
    if _nb is None:
        return None, "numba is not installed"
    if len(main) != 1 or main[0][0].combine != sig.combine or len(transferred) > 1 \
            or (transferred and transferred[0][0].func != sig.masses):
        return None, "the network's signal groups are not this damper's two"
    if not sig._keep:
        return None, "an excitation filled while it is solved"
    if getattr(sig.rec.ex, "has_force", False):
        return None, "a prescribed force"
    h, why_h = plan(sig)
    t, why_t = plan_tail(sig)
    if h is None or t is None:
        return None, "; ".join(w for w in (why_h, why_t) if w)
    return ExplicitRunner(sig, h, t, main, transferred, const_t), None


# ---------------------------------------------------------------- the disk cache's dependencies
#: The file beside numba's cache files of this module that records :func:`deps_stamp` of the cached code.
STAMP_NAME = "compiled.deps-stamp"


def deps_stamp() -> str:
    """A hash of what this module's cached kernels inline from elsewhere: the source of
    :mod:`fvthermal.explicit_numba` (``explicit_block`` calls its ``eval_step`` and ``advance``) and of :mod:`fvthermal._jit` (the njit options), the constants frozen in
    at compile time (from :mod:`correlations` and the methods) and numba's version. numba's ``cache=True`` checks only
    each function's own file (its time stamp and size), so an edit of one of these would otherwise leave the old
    compiled code in the cache."""
    h = hashlib.sha256()
    for path in (_xn.__file__, _jit_module.__file__):  # the engine's kernels, and the njit options they compile with
        with open(path, "rb") as f:
            h.update(f.read())
    h.update(repr((g, ra_floor, film_nu, rh_conduction, sibulkin, re_lam, re_turb, tiny, btu, r_air, r_n2, p_std, t15, t20)).encode())
    h.update(str(getattr(_nb, "__version__", "")).encode())
    return h.hexdigest()


def drop_stale_cache(cache_dir, stamp, prefix="compiled.") -> bool:
    """Remove numba's cache files of this module (``prefix*.nbi``, ``prefix*.nbc``) in ``cache_dir`` unless the stamp
    file there records ``stamp``, and record it. True if files were dropped (or no stamp was there). An absent or
    read-only directory is left alone: False (numba then compiles, or uses its other cache locations)."""
    path = os.path.join(cache_dir, STAMP_NAME)
    try:
        with open(path) as f:
            if f.read() == stamp:
                return False
    except OSError:  # no stamp yet (or unreadable): the cache's provenance is unknown
        pass
    try:
        for name in os.listdir(cache_dir):
            if name.startswith(prefix) and name.endswith((".nbi", ".nbc")):
                os.remove(os.path.join(cache_dir, name))
        tmp = f"{path}.{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(stamp)
        os.replace(tmp, path)
    except OSError:  # absent or read-only
        return False
    return True


def _check_cache():
    """At import: drop this module's cache files where :func:`deps_stamp` changed (before any kernel loads them)."""
    cache = getattr(explicit_block, "_cache", None)
    cache_dir = getattr(cache, "cache_path", None)
    if cache_dir:
        drop_stale_cache(cache_dir, deps_stamp())


if _nb is not None:
    _check_cache()
