"""How much of a run each convection path spent outside its correlation's validity range (docs/model.md §7).

For a set of saved states (rows of the solution) the excitation is sampled over one period (or a window of a
recorded signal) and each path's dimensionless groups are evaluated as the damper's signal does; the fraction of
the samples at which the correlation that *sets* h is outside its published range is averaged over the rows.
Ranges are the ``correlations`` package's data (:func:`correlations.fraction_outside_validity`). Paths whose law
has no range (the fitted external law, pure conduction across the gas gap) are not listed.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .heat import G_EARTH

__all__ = ["validity_fractions", "worst"]


def _masked(a, mask):
    return np.ma.masked_array(np.broadcast_to(a, mask.shape), mask=~mask)


def _fractions(classes, ctx):
    """{path index: fraction} at one state over the K samples of ``ctx``."""
    out = {}
    av = np.abs(ctx.v)
    for cls, p in classes.arr.items():
        idx = p["path"]
        if cls == "internal":
            ci = p["u_chamber"]
            nu, Pr = ctx.oil_nu[ci], ctx.oil_Pr[ci]
            Re = (p["u_vfac"] * av * p["u_D"] / nu)[:, p["u_inv"]]
            Pr = np.broadcast_to(Pr[p["u_inv"]], Re.shape)
            if ctx.correlations == "regime":
                f = cr.fraction_outside_validity("nusselt_internal_regime", axis=0, Re=Re, Pr=Pr)
            else:  # only where Colburn's form beats the laminar floor does it set h
                sets = ctx.C_int * Re ** ctx.m_int * Pr ** (1 / 3) > p["u_floor"][p["u_inv"]]
                f_c = cr.fraction_outside_validity("nusselt_turbulent_colburn", axis=0, Re=_masked(Re, sets), Pr=_masked(Pr, sets))
                lam_out = (~sets) & (Re > 2300.0)  # the fully developed laminar floor beyond laminar flow
                f = np.ma.filled(f_c, 0.0) * sets.mean(axis=0) + lam_out.mean(axis=0)
        elif cls == "disc":
            ci = p["chamber"]
            Re = p["vfac"] * av * p["D"] / ctx.oil_nu[ci]
            name = "nusselt_disc_regime" if ctx.correlations == "regime" else "nusselt_disc_in_uniform_stream"
            f = cr.fraction_outside_validity(name, axis=0, Re=Re)
        elif cls in ("free_air", "free_gas"):
            Tw = ctx.T[p["wall"]]
            if cls == "free_air":
                Tf = 0.5 * (Tw + ctx.T_amb)
                nu, Pr, Tref, beta = cr.air_kinematic_viscosity(Tf, check=False), cr.air_prandtl(Tf, check=False), ctx.T_amb, 1 / Tf
            else:
                nu, Pr, Tref, beta = ctx.gas_nu, ctx.gas_Pr, ctx.T_gas, 1 / ctx.T_gas
            Ra = G_EARTH * beta * np.abs(Tw - Tref) * p["L"] ** 3 / nu**2 * Pr
            f = cr.fraction_outside_validity("nusselt_horizontal_plate", axis=0, **cr.horizontal_plate_groups(
                np.atleast_2d(Ra), p["up"], Tw > Tref))
        else:
            continue
        for j, i in enumerate(np.atleast_1d(idx)):
            out[int(i)] = float(np.ravel(f)[j] if np.size(f) > 1 else np.ravel(f)[0])
    return out


def validity_fractions(model, solution, rows: int = 12, samples: int = 256) -> dict:
    """{path name: fraction of the run outside its correlation's range}, averaged over ``rows`` saved states."""
    c = model.compiler
    sig = c.signal
    T_all = np.asarray(solution.T)
    t_all = np.asarray(solution.t)
    ok = np.isfinite(t_all)
    if not ok.any() or not c.conv:
        return {}
    picks = np.unique(np.linspace(0, int(ok.sum()) - 1, min(rows, int(ok.sum()))).round().astype(int))
    period = getattr(model.excitation, "period", None) or 15.0
    acc = {}
    for r in picks:
        t0 = float(t_all[ok][r]) if np.isfinite(t_all[ok][r]) else 0.0
        ts = t0 + (np.arange(samples) + 0.5) * period / samples
        lo, hi = getattr(model.excitation, "t_range", lambda: (-np.inf, np.inf))()
        ts = np.clip(ts, lo, hi)
        v = np.asarray(model.excitation.v(ts), dtype=float)[:, None]
        ctx = sig.context(samples, v, T_all[ok][r])
        for i, f in _fractions(c.classes, ctx).items():
            acc.setdefault(i, []).append(f)
    return {c.conv[i][0]: float(np.mean(v)) for i, v in sorted(acc.items())}


def worst(fractions: dict, n: int = 5) -> list:
    """The ``n`` paths with the largest fraction outside range (fraction > 0), largest first."""
    return sorted(((k, v) for k, v in fractions.items() if v > 0), key=lambda kv: -kv[1])[:n]
