"""Solvers of a compiled network; each returns a :class:`~fvthermal.solution.Solution`.

* :func:`solve_explicit` — explicit Euler, coefficients lagged one step: the
  method of Ramos et al. (2005) §4 (dt = 0.01 s), kept as the reference.
* :func:`solve_implicit` — backward Euler or variable-step BDF2 on the sparse
  system, coefficients lagged (evaluated at the new time with the old
  temperatures) or Newton-iterated; modified Newton reuses the sparse LU
  factorisation while it still converges fast, and refactors only when the
  matrix has moved; step control by the largest temperature change per step
  or by a local-error estimate (``error_tol_K``); ``method="esdirk4"``: the
  fourth-order ESDIRK of :mod:`fvthermal.esdirk` for linear networks with
  static coefficients. Chains (tridiagonal Jacobians) are factorised by
  LAPACK's tridiagonal LU (LDL^T when symmetric positive definite).
* :func:`solve_steady` — sparse Newton on ``dE/dt = 0`` for time-independent loads.
* :func:`solve_ivp_reference` — :func:`scipy.integrate.solve_ivp` (BDF/Radau)
  with the sparse Jacobian pattern, an independent cross-check.

The periodic (cycle-averaged) solver lives in :mod:`fvthermal.periodic`; :func:`solve_steady` in
:mod:`fvthermal.steady` and :func:`solve_ivp_reference` in :mod:`fvthermal.ivp_reference` (both imported from here).

Energy bookkeeping: every method advances the cumulative boundary heats and
source inputs with the same linear formula it applies to the stored energies,
so the ledger closes to the Newton tolerance (round-off for explicit Euler).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np

from .errors import SolverError
from .solution import Solution, SolverStats
from .stepping import _Progress, _Recorder, _as_system, _check_finite, _default_t_eval, _initial, _ledger_rates, _make_solution  # noqa: F401
from .explicit import explicit_stable_step, solve_explicit  # noqa: F401  (re-exported)
from .linalg import BORDERED_MIN_N, LinearSolver, bordered_plan  # noqa: F401  (LinearSolver re-exported)
from .coefficient_sources import CoefficientSource, LaggedSource
from .steady import solve_steady  # noqa: F401  (re-exported)
from .ivp_reference import solve_ivp_reference  # noqa: F401  (re-exported)

__all__ = ["solve_explicit", "solve_implicit", "solve_steady", "solve_ivp_reference", "LinearSolver", "explicit_stable_step"]


# ---------------------------------------------------------------- implicit
def newton_residual(system, M, T, histE, bh, dE, curved=None) -> np.ndarray:
    """The implicit step's energy balance ``M u(T) - histE - bh dE/dt`` [J], the Newton residual of every volume.

    ``u(T) = c0 (T - T_ref) + c1/2 (T - T_ref)^2`` (u = ∫c dT, docs/model.md §5); ``curved``: the volumes with ``c1 != 0`` (default:
    found here), the only ones that need the square. The same rounding as the expression written out, in fewer
    passes over the arrays (at 10^5 volumes a third of a tridiagonal solve instead of two thirds).
    """
    if curved is None:
        curved = np.flatnonzero(system.c1)
    d = T - system.Tr
    F = system.c0 * d
    if len(curved):
        dc = d[curved]
        F[curved] += 0.5 * system.c1[curved] * dc ** 2
    F *= M
    F -= histE
    np.multiply(bh, dE, out=d)
    F -= d
    return F


def _extrapolate(pts, tn) -> np.ndarray:
    """The Lagrange polynomial through the states ``pts`` = [(t_i, T_i)], evaluated at ``tn`` [K]."""
    Tp = None
    for i, (ti, Ti) in enumerate(pts):
        li = 1.0
        for j, (tj, _) in enumerate(pts):
            if j != i:
                li *= (tn - tj) / (ti - tj)
        Tp = li * Ti if Tp is None else Tp + li * Ti
    return Tp


@dataclass
class _Hist:
    E: np.ndarray
    M: np.ndarray
    L: np.ndarray  # cumulative ledger (sources+gas work, boundaries)


def solve_implicit(
    system,
    t_span,
    T0,
    dt: float,
    t_eval=None,
    *,
    method: Literal["backward_euler", "bdf2", "esdirk4"] = "bdf2",
    coefficients: Literal["lagged", "newton"] = "lagged",
    max_dT: float | None = None,
    error_tol_K: float | None = None,
    dt_min: float | None = None,
    dt_max: float | None = None,
    newton_tol: float = 1e-9,
    max_newton: int = 12,
    save_heat_rates: bool = True,
    progress: Callable | None = None,
    name: str | None = None,
    reuse_lu: bool | None = None,
    source: CoefficientSource | None = None,
    _lu_cache: int = 6,
) -> Solution:
    """Backward Euler or variable-step BDF2 with sparse modified Newton.

    Each step solves ``a0 E(T^{n+1}) + history = beta dt dE/dt(t^{n+1}, T^{n+1})``
    for the new temperatures with coefficients ``lagged`` (evaluated once per
    step at the new time and the old temperatures: the paper's lagging,
    implicit in the temperatures) or re-evaluated each ``newton`` iteration.
    The temperature nonlinearities that remain (u(T) of the oil, radiation)
    are iterated to ``newton_tol`` [K], so the ledger closes.

    With ``max_dT`` [K] the step adapts so that no temperature changes by
    more than ``max_dT`` per step (``dt`` is then the first step, bounded by
    ``dt_min`` and ``dt_max``); without it the step is ``dt`` throughout (a
    step whose Newton iteration fails is retried at a quarter, then the step
    returns to ``dt``).

    With ``error_tol_K`` [K] the step is controlled by an estimate of the
    local truncation error instead (or as well, with ``max_dT``): the
    difference between the new temperatures and their quadratic extrapolation
    from the three previous steps, times the BDF2/predictor error-constant
    ratio 2/11 (backward Euler: linear extrapolation, times 1/2), must stay
    below ``error_tol_K`` in every volume; a step above it is rejected, and
    the next step is ``h (0.9 tol / err)^(1/(p+1))``, at most doubled.

    ``reuse_lu`` keeps the LU factors across steps while the modified Newton
    iteration still contracts fast (default: for networks above 200 volumes,
    where factorising costs more than a few extra iterations, except a
    period-mean source's chain with a few dense couplings below 2000 volumes,
    which factorises each step by the bordered solve); otherwise the
    matrix is refactorised at every step whose coefficients changed. The
    factorisations of the last few (step, coefficients) pairs are kept, and
    adaptive steps are taken from a ladder of sizes (powers of 2^(1/4) times
    the first step), so that a run whose step settles, or alternates, reuses
    its factors instead of refactorising at every step.

    Advection paths that carry ``transferred`` move exactly the mass the
    antiderivative gives over each step (BDF2: its BDF derivative), so the
    liquid masses equal ``M0 + D m(t)`` to round-off at any step (docs/model.md §4).

    With a source of its own coefficients (the period means, docs/model.md §8) each step's Newton iteration starts
    from the quadratic extrapolation of the last three states (off by the local error only: one correction and a
    confirming residual a step; after a correction by the step's exact Jacobian that residual is the Taylor remainder
    past first order, :meth:`~fvthermal.compiled.CompiledNetwork.rate_remainder` on the paths not linear in T and the
    quadratic u(T), not a second rate evaluation), and, when the history keeps no path rates, the converged state's ledger takes the
    boundaries' heats from the boundary paths alone (:meth:`~fvthermal.compiled.CompiledNetwork.boundary_heat_rates`).

    ``source`` supplies the coefficients (:mod:`fvthermal.coefficient_sources`): the network's own, lagged
    (default, :class:`~fvthermal.coefficient_sources.LaggedSource`), or the period or window means of the
    averaged solvers, with the masses and stream transfers they fix.

    Output times inside a step are a step of the method from the step's start (off the trajectory), not an
    interpolation, with the network's own coefficients; with an averaging source (whose steps are bounded by
    ``max_dT``) they are interpolated linearly.
    """
    system = _as_system(system)
    src = source if source is not None else LaggedSource(system)
    _coef_fn = None if src.own else src.at
    _coef_interval = src.mean if src.averaged else None
    _masses = src.masses
    _transfer = src.transfer
    _M_start = src.start_masses
    if method not in ("backward_euler", "bdf2", "esdirk4"):
        raise SolverError(f"implicit: method={method!r}, allowed: 'backward_euler', 'bdf2', 'esdirk4'")
    if method == "esdirk4":
        if max_dT is not None or _coef_fn is not None or _coef_interval is not None or _masses is not None or _transfer is not None:
            raise SolverError("implicit: method='esdirk4' takes error_tol_K (or a fixed dt) on the network's own static "
                              "coefficients; max_dT and averaged coefficients need method='bdf2'")
        if not (dt > 0 and np.isfinite(dt)):
            raise SolverError(f"implicit: dt={dt!r} s, allowed: finite > 0")
        from .esdirk import solve_linear_esdirk

        return solve_linear_esdirk(system, t_span, T0, dt, t_eval, error_tol_K=error_tol_K, dt_min=dt_min, dt_max=dt_max,
                                   save_heat_rates=save_heat_rates, progress=progress, name=name)
    if coefficients not in ("lagged", "newton"):
        raise SolverError(f"implicit: coefficients={coefficients!r}, allowed: 'lagged', 'newton'")
    t0, t1 = map(float, t_span)
    if not (dt > 0 and np.isfinite(dt)):
        raise SolverError(f"implicit: dt={dt!r} s, allowed: finite > 0")
    if not t1 > t0:
        raise SolverError(f"implicit: t_span={t_span!r}, allowed: t_end > t_start")
    if max_dT is not None and not max_dT > 0:
        raise SolverError(f"implicit: max_dT={max_dT!r} K, allowed: > 0")
    if error_tol_K is not None and not (np.isfinite(error_tol_K) and error_tol_K > 0):
        raise SolverError(f"implicit: error_tol_K={error_tol_K!r} K, allowed: finite > 0")
    coef_fn = _coef_fn or system.coefficients
    T = _initial(system, T0)
    M = system.M0.copy() if _masses is None else np.asarray(_masses, float).copy()
    if _M_start is not None:
        M = np.asarray(_M_start, float).copy()
    fixed_mass = _masses is not None
    E0 = system.energy(M, T)
    t_eval = _default_t_eval((t0, t1)) if t_eval is None else np.asarray(t_eval, float)
    adaptive = max_dT is not None or error_tol_K is not None
    rec = _Recorder(system, t_eval, save_heat_rates)
    stats = SolverStats(name or f"implicit-{method}")
    lus: dict = {}  # (h, beta, id(coefs)) -> LinearSolver, least recently used first
    nfact = [0]
    prog = _Progress(progress, t1)
    wall0 = time.perf_counter()
    nL = len(system.source_names) + len(system.gas_names) + system.nb
    transfer = _transfer if _transfer is not None else (system.transferred if (system.has_transferred and not fixed_mass) else None)
    # a caller's transfer function (windowed averaging) gives every stream's mass; the network's own only those that carry it
    transfer_where = np.ones(len(system.a["advection"]), bool) if _transfer is not None else None
    m_cur = transfer(t0, T) if transfer is not None else None
    m_prev = None
    ladder = dt if adaptive else None  # adaptive steps are dt * 2^(k/4)
    hist_T = []  # (t, T) of the last accepted states, for the error estimate's predictor
    coefs = coef_fn(t0, T) if _coef_interval is None else _coef_interval(t0, t0 + min(dt, t1 - t0), T)
    Tx = system.extended(t0, T)
    dE, Q = system.energy_rate(coefs, Tx)
    rec.push(t0, T, M, Q, coefs.source)
    cur = _Hist(system.energy(M, T), M.copy(), np.zeros(nL))
    prev = None
    h_prev = None
    t = t0
    h = min(dt, t1 - t0)
    dt_min = dt_min if dt_min is not None else min(dt, (t1 - t0)) * 1e-6
    dt_max = dt_max if dt_max is not None else (t1 - t0)
    T_prev = None
    linear = system.linear_in_T
    curved = np.flatnonzero(system.c1)  # the volumes whose u(T) is not linear
    has_liquid = bool(system.liquid.any())
    exact_matrix = False
    lin_kw = {}
    if reuse_lu is None:
        reuse_lu = system.n > 200
        if reuse_lu and _coef_fn is not None and system.n < BORDERED_MIN_N and bordered_plan(system) is not None:
            # a period-mean source on a chain with a few dense couplings (the refined damper below 2000 volumes): its
            # bordered factorisation costs about half SuperLU's, little more than the two or three extra modified-
            # Newton iterations a reused one takes, so every step gets its own (two iterations: the reference damper
            # at 1014 volumes, 116 evaluations in 57 steps against 268 in 63 with reused SuperLU factors)
            reuse_lu = False
            lin_kw = {"bordered_min_n": 0}
    # a network whose coefficients depend on neither t nor T: evaluated once, and the rates of the last converged
    # state serve as the next step's first residual (same coefficients, same temperatures, same boundary values)
    static_net = _coef_fn is None and _coef_interval is None and transfer is None and system.all_static
    last_eval = None  # (coefs, boundary temperatures, dE, Q) of the last accepted state
    hold = 0  # accepted steps since the step last changed (error control: keep h for p + 1 steps, as scipy's BDF)

    # output times inside a step: a step of the method to each (the plain stepper); the averaged solvers (their own
    # coefficient hooks) interpolate linearly: their steps are bounded by max_dT and an extra step there would cost an
    # averaging and a factorisation per output time (1e5 volumes: as much as the run itself)
    exact_outputs = _coef_fn is None and _coef_interval is None and _transfer is None and _masses is None

    def _output_step(ts, step_coefs):
        """The state at the output time ``ts`` inside the step that starts at ``t``: one step of the method from
        the accepted state (its history, lagging and mass transfer as a regular step; averaged coefficients: the
        step's own mean), off the trajectory. None if its Newton iteration fails (then the output is interpolated)."""
        hs = ts - t
        if method == "bdf2" and prev is not None:
            ws = hs / h_prev
            a_c, a_p, be = (1 + ws) ** 2 / (1 + 2 * ws), ws * ws / (1 + 2 * ws), (1 + ws) / (1 + 2 * ws)
            hE, hM = a_c * cur.E - a_p * prev.E, a_c * cur.M - a_p * prev.M
        else:
            a_c, a_p, be = 1.0, 0.0, 1.0
            hE, hM = cur.E, cur.M
        bhs = be * hs
        T_lag_s = T + (hs / h_prev) * (T - T_prev) if (method == "bdf2" and T_prev is not None) else T
        if _coef_interval is not None or (static_net and step_coefs.static):
            cs = step_coefs
        else:
            cs = coef_fn(ts, T_lag_s)
        if transfer is not None:
            m_s = transfer(ts, T_lag_s)
            md = (m_s - a_c * m_cur + a_p * m_prev) / bhs if (method == "bdf2" and prev is not None) else (m_s - m_cur) / bhs
            cs = system.with_mdot(cs, md, where=transfer_where)
        Ms = M if (fixed_mass or not has_liquid) else hM + bhs * system.mass_rate(cs)
        if has_liquid and np.any(Ms[system.liquid] <= 0):
            return None
        bTs = system.boundary_T(ts)
        Ts = T.copy()
        ls = LinearSolver()
        last = None
        refac = True
        for it_s in range(max_newton):
            Txs = np.concatenate([Ts, bTs]) if system.nb else Ts
            if coefficients == "newton" and it_s > 0:
                cs = coef_fn(ts, Ts)
            dEs, Qs = system.energy_rate(cs, Txs)
            Fs = newton_residual(system, Ms, Ts, hE, bhs, dEs, curved)
            if refac:
                Ad = -bhs * system.jacobian_data(cs, Txs)
                Ad[system._j_diagpos] += Ms * system.specific_heat(Ts)
                ls.factor_pattern(system, Ad)
                nfact[0] += 1
                stats.extra["output_factorizations"] = stats.extra.get("output_factorizations", 0) + 1
            d = -ls.solve(Fs)
            nrm = float(np.max(np.abs(d))) if len(d) else 0.0
            refac = last is not None and nrm > 0.1 * last
            last = nrm
            Ts = Ts + d
            stats.newton_iterations += 1
            if not np.all(np.isfinite(Ts)):
                return None
            if nrm <= newton_tol or (linear and it_s == 0 and coefficients == "lagged"):
                Txs = np.concatenate([Ts, bTs]) if system.nb else Ts
                if coefficients == "newton":
                    cs = coef_fn(ts, Ts)
                Qs = system.energy_rate(cs, Txs)[1]
                stats.extra["output_steps"] = stats.extra.get("output_steps", 0) + 1
                return Ts, Ms, Qs, cs.source
        return None

    while t < t1 - 1e-12 * max(1.0, abs(t1)):
        if ladder is not None and h > 0:
            h = ladder * 2.0 ** (np.floor(4.0 * np.log2(h / ladder) + 1e-9) / 4.0)
        h = min(h, t1 - t)
        if t1 - (t + h) < 1e-9 * h:
            h = t1 - t
        tn = t + h
        if method == "bdf2" and prev is not None:
            w = h / h_prev
            a_cur = (1 + w) ** 2 / (1 + 2 * w)
            a_prev = w * w / (1 + 2 * w)
            beta = (1 + w) / (1 + 2 * w)
            histE = a_cur * cur.E - a_prev * prev.E
            histM = a_cur * cur.M - a_prev * prev.M
            histL = a_cur * cur.L - a_prev * prev.L
        else:
            beta = 1.0
            histE, histM, histL = cur.E, cur.M, cur.L
        bh = beta * h
        # lag the coefficients at the extrapolated temperature: keeps BDF2 second order (lagging at T^n makes it first order)
        T_lag = T + (h / h_prev) * (T - T_prev) if (method == "bdf2" and T_prev is not None) else T
        if not (static_net and coefs.static):
            coefs = coef_fn(tn, T_lag) if _coef_interval is None else _coef_interval(t, tn, T_lag)
        if transfer is not None:
            m_new = transfer(tn, T_lag)
            if method == "bdf2" and prev is not None:
                mdot_step = (m_new - a_cur * m_cur + a_prev * m_prev) / bh
            else:
                mdot_step = (m_new - m_cur) / bh
            coefs = system.with_mdot(coefs, mdot_step, where=transfer_where)
        Mn = M if (fixed_mass or not has_liquid) else histM + bh * system.mass_rate(coefs)
        if has_liquid and (not fixed_mass or stats.steps == 0) and np.any(Mn[system.liquid] <= 0):  # fixed: checked once
            i = int(np.flatnonzero(system.liquid & (Mn <= 0))[0])
            raise SolverError(f"liquid {system.names[i]!r} would empty (mass {Mn[i]:.3g} kg) at t = {tn:.6g} s")
        bT = system.boundary_T(tn)
        # a source of its own coefficients (the period means): Newton starts from the extrapolated state, whose
        # distance to the solution is the step's local error rather than its whole change
        T_pred = None
        if _coef_fn is not None and method == "bdf2" and len(hist_T) >= 3:
            # quadratic through the last three states: off by BDF2's local error only (and the error estimate's predictor)
            Tk = T_pred = _extrapolate(hist_T[-3:], tn)
        else:
            Tk = T_lag.copy() if (_coef_fn is not None and T_lag is not T) else T.copy()
        converged = False
        last_norm = None
        need_refactor = False
        taylor = None  # the correction of a first step by this step's exact Jacobian (a period-mean source)
        for it in range(max_newton):
            if taylor is not None:
                # that correction leaves as residual only the Taylor remainder past first order (the quadratic u(T) of
                # the oil, the nonlinear paths), evaluated on those few paths instead of the whole rate set
                d_0, taylor = taylor, None
                F = bh * system.rate_remainder(coefs, Tx, d_0)
                if len(curved):
                    F[curved] -= (0.5 * Mn[curved] * system.c1[curved]) * d_0[curved] ** 2
                np.negative(F, out=F)
                stats.extra["remainder_evaluations"] = stats.extra.get("remainder_evaluations", 0) + 1
                Tx = None
            else:
                Tx = np.concatenate([Tk, bT]) if system.nb else Tk
                if coefficients == "newton" and it > 0:
                    coefs = coef_fn(tn, Tk)
                if it == 0 and last_eval is not None and last_eval[0] is coefs and last_eval[1] is bT:
                    dE, Q = last_eval[2], last_eval[3]  # the rates of the state this step starts from, already evaluated
                else:
                    dE, Q = system.energy_rate(coefs, Tx)
                    stats.rhs_evaluations += 1
                F = newton_residual(system, Mn, Tk, histE, bh, dE, curved)
            if it == 0:
                # factors for this step size and these coefficients: reuse the cached ones when the matrix is the same
                # (static or unchanged averaged coefficients), or, with reuse_lu, while Newton still contracts fast
                loose = reuse_lu or coefs.static
                ckey = (h, beta) if loose else (h, beta, id(coefs))
                entry = lus.pop(ckey, None)
                if entry is not None and not loose and entry[1] is not coefs:
                    entry = None
                borrowed = False
                if entry is None and reuse_lu and _coef_fn is not None and lus:
                    # a period-mean source: the factors of a step within 25 % of this one serve modified Newton (a
                    # factorisation of a refined damper costs some 50 of its iterations); refactorised if they do not
                    near = min(lus, key=lambda k: abs(np.log(h * beta / (k[0] * k[1]))))
                    if abs(np.log(h * beta / (near[0] * near[1]))) <= np.log(1.25):
                        entry, borrowed = lus[near], True
                fresh = entry is None
                if fresh:
                    entry = (LinearSolver(**lin_kw), coefs)
                while len(lus) >= max(1, _lu_cache):
                    lus.pop(next(iter(lus)))
                lus[ckey] = entry
                lin = entry[0]
            if it == 0:  # this step's matrix exactly: factorised now, or cached for static coefficients and constant masses
                exact_matrix = fresh or (coefs.static and not has_liquid)
            exact_here = False
            if fresh or need_refactor:
                if Tx is None:
                    Tx = np.concatenate([Tk, bT]) if system.nb else Tk
                Ad = -bh * system.jacobian_data(coefs, Tx)
                Ad[system._j_diagpos] += Mn * system.specific_heat(Tk)
                lin.factor_pattern(system, Ad)
                nfact[0] += 1
                fresh = False
                exact_here = True
            delta = -lin.solve(F)
            if exact_here and _coef_fn is not None and coefficients == "lagged":
                taylor = delta
            norm = float(np.abs(delta).max()) if len(delta) else 0.0
            need_refactor = last_norm is not None and norm > (0.3 if borrowed else 0.1) * last_norm
            if need_refactor:
                borrowed = False
            last_norm = norm
            Tk = Tk + delta
            stats.newton_iterations += 1
            if not (np.isfinite(norm) if _coef_fn is not None else np.all(np.isfinite(Tk))):  # a NaN or inf in delta
                break
            # a linear network solved with this step's exact matrix (factorised for it now, with lagged coefficients):
            # the first correction is the solution to round-off, no confirming iteration is needed
            exact = linear and exact_matrix and it == 0 and coefficients == "lagged"
            if norm <= newton_tol or exact:
                # evaluate rates at the converged state for the ledger and output
                Tx = np.concatenate([Tk, bT]) if system.nb else Tk
                if coefficients == "newton":
                    coefs = coef_fn(tn, Tk)
                if _coef_fn is not None and not save_heat_rates:
                    # a period-mean source whose history keeps no path rates: the ledger needs only the boundaries'
                    # heats at the converged state (dE is not used again: the next step has its own coefficients)
                    Q = None
                    Qb = system.boundary_heat_rates(coefs, Tx)
                    stats.extra["boundary_evaluations"] = stats.extra.get("boundary_evaluations", 0) + 1
                else:
                    dE, Q = system.energy_rate(coefs, Tx)
                    Qb = None
                    stats.rhs_evaluations += 1
                conv_eval = (coefs, bT, dE, Q) if static_net else None
                converged = True
                break
        if not converged:
            if h > dt_min * 1.0001:
                stats.rejected += 1
                h = max(h / 4, dt_min)
                lus.clear()
                continue
            raise SolverError(
                f"Newton did not converge at t = {tn:.6g} s (dt = {h:.3g} s, last correction {last_norm!r} K); no result written"
            )
        dTmax = float(np.abs(Tk - T).max())
        if max_dT is not None and dTmax > 1.5 * max_dT and h > dt_min * 1.0001:
            stats.rejected += 1
            h = max(h * max(0.2, 0.9 * max_dT / dTmax), dt_min)
            continue
        err_ratio = None
        if error_tol_K is not None:
            pts = hist_T[-3:] if method == "bdf2" else hist_T[-2:]
            need = 3 if method == "bdf2" else 2
            if len(pts) >= need:
                # Lagrange extrapolation of the previous states to tn (Newton's start when it was one: the same)
                Tp = T_pred if T_pred is not None else _extrapolate(pts, tn)
                const = 2.0 / 11.0 if method == "bdf2" else 0.5
                err_ratio = const * float(np.abs(Tk - Tp).max()) / error_tol_K
                if err_ratio > 1.0 and h > dt_min * 1.0001:
                    stats.rejected += 1
                    h = max(h * max(0.2, 0.9 * err_ratio ** (-1.0 / need)), dt_min)
                    continue
        for ts in (rec.interior(t, tn) if exact_outputs else ()):
            # an output time inside the step: a step of the same method from t to it (not an interpolation,
            # which is off by far more than the method's error where the solution bends within a step)
            out = _output_step(ts, coefs)
            if out is not None:
                rec.store_exact(*out)
        Lr = _ledger_rates(system, coefs, Q, Tk, Qb)
        new = _Hist(system.energy(Mn, Tk), Mn.copy(), histL + bh * Lr)
        prev, cur = cur, new
        last_eval = conv_eval
        if transfer is not None:
            m_prev, m_cur = m_cur, m_new
        T_prev = T
        h_prev = h
        if not hist_T:
            hist_T.append((t, T))
        T, M, t = Tk, Mn, tn
        hist_T.append((t, T))
        if len(hist_T) > 3:
            hist_T.pop(0)
        stats.steps += 1
        rec.push(t, T, M, Q, coefs.source)
        prog(t)
        if adaptive:
            grow = 2.0
            if max_dT is not None:
                grow = min(grow, max(0.2, 0.9 * max_dT / max(dTmax, 1e-300)))
            if error_tol_K is not None:
                p1 = 3 if method == "bdf2" else 2
                if err_ratio is None:
                    grow = 1.0  # no estimate yet (the first steps): keep the first step until there is one
                else:
                    grow = min(grow, max(0.2, 0.9 * max(err_ratio, 1e-12) ** (-1.0 / p1)))
                hold += 1
                # keep h (and its LU factors) for p + 1 steps after a change, and while the estimate asks for a
                # change of less than about a quarter; shrink at once when it asks for more than a tenth less
                # (a period-mean source refactorises at every step whose averages moved, so it has no factors to keep)
                if grow >= 0.9 and (hold < p1 or grow < 1.25) and (_coef_fn is None or reuse_lu):
                    grow = 1.0
            h_old = h
            h = min(dt_max, max(dt_min, h * grow))
            if method == "bdf2" and h_prev and h / h_prev > 2.0:
                h = 2.0 * h_prev
            if h != h_old:
                hold = 0
        else:
            h = min(dt, 4.0 * h)  # back to the requested step after a retry
    _check_finite(system, T, t)
    stats.factorizations = nfact[0]
    stats.wall_s = time.perf_counter() - wall0
    rec.done()
    prog(t1, force=True)
    ns = len(system.source_names) + len(system.gas_names)
    return _make_solution(system, rec, (cur.L[:ns], cur.L[ns:]), stats, M, T, E0, system.M0)
