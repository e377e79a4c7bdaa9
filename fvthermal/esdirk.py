"""A fourth-order L-stable ESDIRK for networks that are linear with static coefficients (docs/model.md §8).

A network whose coefficients depend on neither time nor temperature, with
constant specific heats (no radiation, ``c1 = 0``) and constant masses, obeys
the linear system ``C dT/dt = A T + r(t)`` (``C`` the heat capacities, ``A``
the Jacobian, ``r`` the rates at ``T = 0``: sources, gas work, boundaries).
:func:`solve_linear_esdirk` integrates it with ESDIRK4(3)6L[2]SA of Kennedy &
Carpenter (*Additive Runge–Kutta schemes for convection–diffusion–reaction
equations*, Appl. Numer. Math. 44, 2003, table of ARK4(3)6L[2]SA, implicit
part): six stages, the first explicit, the other five implicit with the same
diagonal ``gamma = 1/4``, so that every stage solves with one LU factorisation
of ``C - gamma h A``; stiffly accurate (the step's result is the last stage)
and L-stable, so the fast modes of a fine chain are damped as by backward
Euler. The embedded third-order solution gives the local error estimate
``h |sum (b_i - bhat_i) F_i| / C`` [K] that controls the step against
``error_tol_K``; steps are taken from a ladder (powers of 2^(1/4) times the
first step) and kept while the estimate allows, so the factorisations are
reused (Hairer & Wanner, *Solving ODEs II*, §IV.8, the standard controller).
Output times are interpolated by cubic Hermite polynomials from the states
and rates at both ends of a step (fourth-order accurate, as the method).

Energy bookkeeping: the stored energy changes by ``h sum b_i F_i`` and the
ledger (sources, gas work, boundary heats) by ``h sum b_i L(Z_i)``; the
ledger rates are affine in the temperatures and ``sum b_i = 1``, so that sum
is ``L(sum b_i Z_i)`` for constant boundary temperatures, and the ledger
closes to the round-off of the linear solves.
"""

from __future__ import annotations

import time

import numpy as np

from .errors import SolverError
from .linalg import LinearSolver
from .solution import SolverStats
from .stepping import _Progress, _Recorder, _check_finite, _default_t_eval, _initial, _ledger_rates, _make_solution

__all__ = ["solve_linear_esdirk", "ESDIRK4", "linear_static_reason"]

# ESDIRK4(3)6L[2]SA (Kennedy & Carpenter 2003): A (lower triangular, diagonal 1/4), b = last row, bhat embedded
_G = 0.25
ESDIRK4 = {
    "A": np.array([
        [0, 0, 0, 0, 0, 0],
        [_G, _G, 0, 0, 0, 0],
        [8611 / 62500, -1743 / 31250, _G, 0, 0, 0],
        [5012029 / 34652500, -654441 / 2922500, 174375 / 388108, _G, 0, 0],
        [15267082809 / 155376265600, -71443401 / 120774400, 730878875 / 902184768, 2285395 / 8070912, _G, 0],
        [82889 / 524892, 0, 15625 / 83664, 69875 / 102672, -2260 / 8211, _G],
    ]),
    "bhat": np.array([4586570599 / 29645900160, 0, 178811875 / 945068544, 814220225 / 1159782912,
                      -3700637 / 11593932, 61727 / 225920]),
    "gamma": _G,
    "order": 4,
    "embedded_order": 3,
}
ESDIRK4["b"] = ESDIRK4["A"][-1].copy()
ESDIRK4["c"] = ESDIRK4["A"].sum(axis=1)


def linear_static_reason(system) -> str | None:
    """Why ``system`` is not a linear network with static coefficients and constant masses (None if it is)."""
    if not system.linear_in_T:
        return "its rates are not linear in T (radiation, or a temperature-dependent specific heat c1 != 0)"
    if not system.all_static:
        return "its coefficients depend on time or temperature"
    if system.junction.any():
        return "it has junctions (volumes without heat capacity)"
    if system.liquid.any():
        coefs = system.coefficients(0.0, system.Tr.copy())
        if np.any(system.mass_rate(coefs) != 0):
            return "its liquid masses change"
    return None


class _HermiteRecorder(_Recorder):
    """The recorder with cubic Hermite interpolation of the temperatures (states and rates at both ends of a step)."""

    def push_step(self, t0, T0, D0, t1, T1, D1, M, Q, S):
        if self.prev is None:
            self.push(t0, T0, M, Q, S)
        h = t1 - t0
        k0 = self.k
        k1 = int(np.searchsorted(self.t_eval, t1 + 1e-9 * max(1.0, abs(t1)), side="right"))
        if k1 > k0:
            s = np.clip((self.t_eval[k0:k1] - t0) / h, 0.0, 1.0)[:, None]
            dT = T1 - T0
            c1, c3 = h * D0, h * (D0 + D1) - 2.0 * dT  # p(s) = T0 + s c1 + s^2 c2 + s^3 c3 (cubic Hermite)
            c2 = dT - c1 - c3
            self.T[k0:k1] = T0 + s * (c1 + s * (c2 + s * c3))
            self.M[k0:k1] = M
            if self.save_q and Q is not None and self.prev[3] is not None:
                self.Q[k0:k1] = (1 - s) * self.prev[3] + s * Q
            self.S[k0:k1] = S
            self.k = k1
        self.prev = (t1, T1, M, None if Q is None else Q.copy(), S)


def solve_linear_esdirk(system, t_span, T0, dt, t_eval=None, *, error_tol_K=None, dt_min=None, dt_max=None,
                        save_heat_rates=True, progress=None, name=None, _lu_cache: int = 8):
    """Integrate a linear network with static coefficients by ESDIRK4(3)6L[2]SA (module docstring).

    ``dt`` is the step (without ``error_tol_K``) or the first step; with ``error_tol_K`` [K] the step adapts so that
    the embedded estimate of the local error stays below it in every volume (bounded by ``dt_min``, ``dt_max``).
    """
    why = linear_static_reason(system)
    if why is not None:
        raise SolverError(f"implicit: method='esdirk4' needs a linear network with static coefficients; "
                          f"{system.title!r} is not: {why}. Use method='bdf2'")
    t0, t1 = map(float, t_span)
    tab = ESDIRK4
    Atab, b, c, g = tab["A"], tab["b"], tab["c"], tab["gamma"]
    db = b - tab["bhat"]
    ns_ = len(b)
    T = _initial(system, T0)
    M = system.M0.copy()
    C = M * system.c0
    t_eval = _default_t_eval((t0, t1)) if t_eval is None else np.asarray(t_eval, float)
    rec = _HermiteRecorder(system, t_eval, save_heat_rates)
    stats = SolverStats(name or "implicit-esdirk4")
    prog = _Progress(progress, t1)
    wall0 = time.perf_counter()
    coefs = system.coefficients(t0, T)
    const_b = system._const_bT or not system.nb
    Tx = system.extended(t0, T)
    Jd = system.jacobian_data(coefs, Tx)  # exact: the rates are linear in T
    A = system.jacobian(coefs, Tx).tocsr()

    def r_of(t):  # the rates at T = 0 (affine part), at time t
        return system.energy_rate(coefs, system.extended(t, np.zeros(system.n)))[0]

    r_const = r_of(t0) if const_b else None

    def ledger(Tv, t):
        Txv = system.extended(t, Tv)
        return _ledger_rates(system, coefs, system.path_rates(coefs, Txv), Tv)

    nL = len(system.source_names) + len(system.gas_names) + system.nb
    L = np.zeros(nL)
    E0 = system.energy(M, T)
    F = A @ T + (r_const if const_b else r_of(t0))
    stats.rhs_evaluations += 1
    Q0 = system.path_rates(coefs, Tx) if save_heat_rates else None
    rec.push(t0, T, M, Q0, coefs.source)
    adaptive = error_tol_K is not None
    if adaptive and not (np.isfinite(error_tol_K) and error_tol_K > 0):
        raise SolverError(f"implicit: error_tol_K={error_tol_K!r} K, allowed: finite > 0")
    dt_min = dt_min if dt_min is not None else min(dt, t1 - t0) * 1e-6
    dt_max = dt_max if dt_max is not None else (t1 - t0)
    lus: dict = {}
    t = t0
    h = min(dt, t1 - t0)
    hold = 0
    Y = np.zeros(system.n)
    invC = 1.0 / C
    Z = np.empty((ns_, system.n))
    Fs = np.empty((ns_, system.n))
    def stages(hq, Z, Fs, output=False):
        """The six stages of a step of length hq from (t, T, F) into Z, Fs (factors cached by step length)."""
        lin = lus.pop(hq, None)
        if lin is None:
            lin = LinearSolver()
            Ad = -(g * hq) * Jd
            Ad[system._j_diagpos] += C
            lin.factor_pattern(system, Ad)
            stats.factorizations += 1
            if output:
                stats.extra["output_factorizations"] = stats.extra.get("output_factorizations", 0) + 1
            while len(lus) >= _lu_cache:
                lus.pop(next(iter(lus)))
        lus[hq] = lin
        CT = C * T
        Z[0], Fs[0] = T, F
        gh = g * hq
        ghr = gh * r_const if const_b else None
        for i in range(1, ns_):
            expl = CT + hq * (Atab[i, :i] @ Fs[:i])  # C Z_i = expl + gamma h F_i,  F_i = A Z_i + r(t_i)
            Z[i] = lin.solve(expl + (ghr if const_b else gh * r_of(t + c[i] * hq)))
            Fs[i] = (C * Z[i] - expl) * (1.0 / gh)
        stats.newton_iterations += ns_ - 1

    Zs, Fss = np.empty_like(Z), np.empty_like(Fs)
    assert abs(c[1] - 0.5) < 1e-15  # the second stage sits at the step's midpoint (c_2 = 2 gamma)

    def hermite_ok(h, T0_, D0, T1_, D1, Zmid, err_ratio):
        """Whether the cubic Hermite interpolant is trusted inside this step: at the midpoint it agrees with the
        second stage (an independent second-order value there) to the step's error tolerance, or, with a fixed step,
        to 1e-3 of the step's change. Where fast modes decay within the step the interpolant's end slopes are far
        off and it fails this by orders of magnitude."""
        mid = 0.5 * (T0_ + T1_) + 0.125 * h * (D0 - D1)
        dev = float(np.max(np.abs(mid - Zmid)))
        if error_tol_K is not None:
            return dev <= error_tol_K
        return dev <= 1e-3 * max(float(np.max(np.abs(T1_ - T0_))), 1e-12)
    while t < t1 - 1e-12 * max(1.0, abs(t1)):
        hq = dt * 2.0 ** (np.floor(4.0 * np.log2(h / dt) + 1e-9) / 4.0) if adaptive else h
        hq = min(hq, t1 - t)
        if t1 - (t + hq) < 1e-9 * hq:
            hq = t1 - t
        stages(hq, Z, Fs)
        Tn = Z[-1]
        if not np.all(np.isfinite(Tn)):
            raise SolverError(f"esdirk4: non-finite temperatures at t = {t + hq:.6g} s (dt = {hq:.3g} s)")
        err_ratio = None
        if adaptive:
            err_ratio = hq * float(np.max(np.abs(db @ Fs) * invC)) / error_tol_K
            if err_ratio > 1.0 and hq > dt_min * 1.0001:
                stats.rejected += 1
                h = max(hq * max(0.2, 0.9 * err_ratio ** -0.25), dt_min)
                hold = 0
                continue
        # ledger: h sum b_i L(Z_i); affine in Z with sum b_i = 1, so one evaluation at sum b_i Z_i (constant boundaries)
        if const_b:
            Y += hq * (b @ Z)  # the time integral of T; the ledger is affine in it (evaluated once, at the end)
        else:
            L = L + hq * sum(b[i] * ledger(Z[i], t + c[i] * hq) for i in range(ns_) if b[i] != 0.0)
        Fn = Fs[-1].copy()
        tn = t + hq
        inside = rec.interior(t, tn)
        if inside and hermite_ok(hq, T, F * invC, Tn, Fn * invC, Z[1], err_ratio):
            inside = []  # the cubic Hermite interpolant of the recorder serves (push_step below)
        for ts in inside:
            # an output time inside the step where the interpolant is not trusted: a step of the method from t to it,
            # fourth order as the step ends are (a cubic Hermite interpolant overshoots by orders of magnitude where
            # fast modes decay within the step)
            stages(ts - t, Zs, Fss, output=True)
            Qs = system.path_rates(coefs, system.extended(ts, Zs[-1])) if save_heat_rates else None
            rec.store_exact(Zs[-1].copy(), M, Qs, coefs.source)
            stats.extra["output_steps"] = stats.extra.get("output_steps", 0) + 1
        Qn = system.path_rates(coefs, system.extended(tn, Tn)) if save_heat_rates else None
        rec.push_step(t, T, F * invC, tn, Tn, Fn * invC, M, Qn, coefs.source)
        T, F, t = Tn.copy(), Fn, tn
        stats.steps += 1
        prog(t)
        if adaptive:
            grow = min(2.0, max(0.2, 0.9 * max(err_ratio, 1e-12) ** -0.25))
            hold += 1
            if grow >= 0.9 and (hold < 2 or grow < 1.25):
                grow = 1.0  # keep the step and its factors while the estimate allows
            h_new = min(dt_max, max(dt_min, hq * grow))
            if h_new != hq:
                hold = 0
            h = h_new
    if const_b:  # sum_n h_n L(Zbar_n) = L(Y) - L(0) + (t1 - t0) L(0), L affine
        L0 = ledger(np.zeros(system.n), t0)
        L = ledger(Y, t0) - L0 + (t - t0) * L0
    _check_finite(system, T, t)
    stats.wall_s = time.perf_counter() - wall0
    rec.done()
    prog(t1, force=True)
    ns = len(system.source_names) + len(system.gas_names)
    return _make_solution(system, rec, (L[:ns], L[ns:]), stats, M, T, E0, system.M0)
