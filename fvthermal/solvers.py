"""Solvers of a compiled network; each returns a :class:`~fvthermal.solution.Solution`.

* :func:`solve_explicit` — explicit Euler, coefficients lagged one step: the
  method of Ramos et al. (2005) §4 (dt = 0.01 s), kept as the reference.
* :func:`solve_implicit` — backward Euler or variable-step BDF2 on the sparse
  system, coefficients lagged (evaluated at the new time with the old
  temperatures) or Newton-iterated; modified Newton reuses the sparse LU
  factorisation while it still converges fast, and refactors only when the
  matrix has moved; step control by the largest temperature change per step.
* :func:`solve_steady` — sparse Newton on ``dE/dt = 0`` for time-independent loads.
* :func:`solve_ivp_reference` — :func:`scipy.integrate.solve_ivp` (BDF/Radau)
  with the sparse Jacobian pattern, an independent cross-check.

The periodic (cycle-averaged) solver lives in :mod:`fvthermal.periodic`.

Energy bookkeeping: every method advances the cumulative boundary heats and
source inputs with the same linear formula it applies to the stored energies,
so the ledger closes to the Newton tolerance (round-off for explicit Euler).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from .compiled import CompiledNetwork
from .errors import SolverError, StabilityError
from .solution import EnergyLedger, Solution, SolverStats

__all__ = ["solve_explicit", "solve_implicit", "solve_steady", "solve_ivp_reference", "LinearSolver", "explicit_stable_step"]


def _as_system(system) -> CompiledNetwork:
    if isinstance(system, CompiledNetwork):
        return system
    return system.compile()


def _initial(system: CompiledNetwork, T0) -> np.ndarray:
    T = np.broadcast_to(np.asarray(T0, dtype=float), (system.n,)).copy()
    if not np.all(np.isfinite(T)) or np.any(T <= 0):
        i = int(np.flatnonzero(~np.isfinite(T) | (T <= 0))[0])
        raise SolverError(f"initial temperature of {system.names[i]!r} = {float(T[i])!r} K, allowed: finite > 0 K")
    return T


def _check_finite(system, T, t):
    if not np.all(np.isfinite(T)):
        i = int(np.flatnonzero(~np.isfinite(T))[0])
        raise SolverError(f"non-finite temperature in volume {system.names[i]!r} at t = {t:.6g} s; no result written")


class _Recorder:
    """Collects states at the output times by linear interpolation between steps."""

    def __init__(self, system, t_eval, save_heat_rates: bool):
        self.t_eval = np.asarray(t_eval, dtype=float)
        self.k = 0
        nt = len(self.t_eval)
        self.T = np.empty((nt, system.n))
        self.M = np.empty((nt, system.n))
        self.save_q = save_heat_rates
        self.Q = np.empty((nt, system.n_exchange)) if save_heat_rates else None
        self.S = np.empty((nt, len(system.source_names)))
        self.prev = None

    def push(self, t, T, M, Q, S):
        if self.prev is None:
            self.prev = (t, T.copy(), M.copy(), None if Q is None else Q.copy(), S.copy())
            while self.k < len(self.t_eval) and self.t_eval[self.k] <= t + 1e-12:
                self._store(self.prev, self.prev, 0.0)
            return
        t0 = self.prev[0]
        cur = (t, T, M, Q, S)
        while self.k < len(self.t_eval) and self.t_eval[self.k] <= t + 1e-9 * max(1.0, abs(t)):
            w = 1.0 if t == t0 else min(1.0, max(0.0, (self.t_eval[self.k] - t0) / (t - t0)))
            self._store(self.prev, cur, w)
        self.prev = (t, T.copy(), M.copy(), None if Q is None else Q.copy(), S.copy())

    def _store(self, p, c, w):
        k = self.k
        self.T[k] = (1 - w) * p[1] + w * c[1]
        self.M[k] = (1 - w) * p[2] + w * c[2]
        if self.save_q and p[3] is not None and c[3] is not None:
            self.Q[k] = (1 - w) * p[3] + w * c[3]
        self.S[k] = (1 - w) * p[4] + w * c[4]
        self.k += 1

    def done(self):
        if self.k < len(self.t_eval):
            raise SolverError(f"solver stopped before the output time {self.t_eval[self.k]:.6g} s")


def _default_t_eval(t_span, n=201):
    return np.linspace(t_span[0], t_span[1], n)


def _path_list(system):
    out = []
    for k in ("conduction", "convection", "radiation", "advection"):
        out += system.path_names[k]
    return out


def _make_solution(system, rec, ledger_parts, stats, M_end, T_end, E0, M0, meta=None):
    src_J, bnd_J = ledger_parts
    stored = system.energy(M_end, T_end) - E0
    ledger = EnergyLedger.close(
        {n: float(v) for n, v in zip(system.source_names + [f"{g}.work" for g in system.gas_names], src_J)},
        {n: float(v) for n, v in zip(system.names, stored)},
        {n: float(v) for n, v in zip(system.boundary_names, bnd_J)},
    )
    return Solution(
        t=rec.t_eval.copy(),
        T=rec.T,
        names=list(system.names),
        M=rec.M,
        path_names=_path_list(system),
        Q=rec.Q,
        source_names=list(system.source_names),
        source_Q=rec.S,
        ledger=ledger,
        stats=stats,
        boundary_names=list(system.boundary_names),
        meta=meta or {},
    )


class _Progress:
    def __init__(self, callback, t_end):
        self.cb = callback
        self.t_end = t_end
        self.last = time.perf_counter()

    def __call__(self, t, force=False):
        if self.cb is None:
            return
        now = time.perf_counter()
        if force or now - self.last > 0.25:
            self.last = now
            self.cb(t, self.t_end)


def explicit_stable_step(system: CompiledNetwork, t: float, T, M=None) -> tuple:
    """The explicit-Euler stability limit ``min_i M_i c_i / |J_ii|`` [s] and the volume that sets it.

    For a network of linear paths this is the classic diagonal bound
    (C / sum G); with temperature-dependent coefficients it is evaluated at
    the state given.
    """
    M = system.M0 if M is None else M
    coefs = system.coefficients(t, T)
    Tx = system.extended(t, T)
    diag = system.jacobian_diagonal_sum(coefs, Tx)
    cap = M * system.specific_heat(T)
    with np.errstate(divide="ignore"):
        lim = np.where((diag > 0) & ~system.junction, cap / np.where(diag > 0, diag, 1), np.inf)
    i = int(np.argmin(lim))
    return float(lim[i]), system.names[i]


# ---------------------------------------------------------------- explicit Euler
def solve_explicit(
    system,
    t_span,
    T0,
    dt: float,
    t_eval=None,
    *,
    check_stability_every: int = 1,
    save_heat_rates: bool = True,
    progress: Callable | None = None,
    name: str = "explicit",
    _path: Literal["kernel", "reference"] = "kernel",
) -> Solution:
    """Explicit Euler with coefficients lagged one step (Ramos et al. 2005, §4).

    ``E^{n+1} = E^n + dt dE/dt(t_n, T^n)``, ``M^{n+1} = M^n + dt dM/dt``,
    ``T^{n+1} = u^{-1}(E^{n+1}/M^{n+1})``. The stability limit (see
    :func:`explicit_stable_step`) is checked at every step by default
    (``check_stability_every``; it costs one derivative pass over the paths,
    not a Jacobian): a step beyond it, also one that becomes unstable mid-run
    because a coefficient grew, raises :class:`~fvthermal.errors.StabilityError`
    naming the volume and the time, before the step is taken.

    Advection paths that carry ``transferred`` (the antiderivative of their
    mass flow) move exactly ``m(t_{n+1}) - m(t_n)`` per step, so the liquid
    masses follow it to round-off at any step (issue 11).
    """
    system = _as_system(system)
    if system.junction.any():
        raise SolverError("explicit Euler needs every volume to store heat; this network has junctions "
                          f"({', '.join(np.array(system.names)[system.junction])}): use solve_implicit")
    t0, t1 = map(float, t_span)
    if not (dt > 0 and np.isfinite(dt)):
        raise SolverError(f"explicit: dt={dt!r} s, allowed: finite > 0")
    if not t1 > t0:
        raise SolverError(f"explicit: t_span={t_span!r}, allowed: t_end > t_start")
    T = _initial(system, T0)
    M = system.M0.copy()
    E0 = system.energy(M, T)
    E = E0.copy()
    t_eval = _default_t_eval((t0, t1)) if t_eval is None else np.asarray(t_eval, float)
    rec = _Recorder(system, t_eval, save_heat_rates)
    nsteps = int(np.ceil((t1 - t0) / dt - 1e-9))
    src_J = np.zeros(len(system.source_names) + len(system.gas_names))
    bnd_J = np.zeros(system.nb)
    stats = SolverStats(name)
    prog = _Progress(progress, t1)
    wall0 = time.perf_counter()
    t = t0
    gas_idx = system.gas_idx
    has_src, has_gas, has_liq = len(system.source_vol) > 0, len(gas_idx) > 0, system.liquid.any()
    if _affine_static(system):
        lim, who = explicit_stable_step(system, t0, T, M)
        if min(dt, t1 - t0) > lim:
            raise StabilityError(
                f"explicit step dt = {dt:.4g} s exceeds the stability limit {lim:.4g} s set by volume {who!r}; "
                f"allowed: dt <= {lim:.4g} s (or use an implicit solver)"
            )
        T, M, E = _explicit_affine_loop(system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog)
        stats.rhs_evaluations = stats.steps + 1
        stats.wall_s = time.perf_counter() - wall0
        stats.extra.update(dt=dt, path="affine")
        rec.done()
        prog(t1, force=True)
        return _make_solution(system, rec, (src_J, bnd_J), stats, M, T, E0, system.M0)
    if _path == "kernel" and check_stability_every == 1:
        T, M, E = _explicit_kernel_loop(system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog)
        stats.rhs_evaluations = stats.steps + 1
        stats.wall_s = time.perf_counter() - wall0
        stats.extra.update(dt=dt, path="kernel")
        rec.done()
        prog(t1, force=True)
        return _make_solution(system, rec, (src_J, bnd_J), stats, M, T, E0, system.M0)
    has_m = system.has_transferred
    m_cur = system.transferred(t0, T) if has_m else None
    not_junction = ~system.junction
    for n in range(nsteps + 1):
        coefs = system.coefficients(t, T)
        h = min(dt, t1 - t)
        if has_m and n < nsteps:
            t_next = t0 + (n + 1) * dt if n + 1 < nsteps else t1
            m_next = system.transferred(t_next, T)
            coefs = system.with_mdot(coefs, (m_next - m_cur) / h)
            m_cur = m_next
        Tx = system.extended(t, T)
        dE, Q = system.energy_rate(coefs, Tx)
        src_now = coefs.source
        rec.push(t, T, M, Q, src_now)
        if n == nsteps:
            break
        if check_stability_every and n % check_stability_every == 0:
            diag = system.jacobian_diagonal_sum(coefs, Tx)
            cap = M * system.specific_heat(T)
            over = h * diag - cap
            if np.any(over[not_junction] > 0):
                i = int(np.argmax(np.where(not_junction, h * diag / np.where(cap > 0, cap, 1e-300), -np.inf)))
                lim = float(cap[i] / diag[i])
                raise StabilityError(
                    f"explicit step dt = {h:.4g} s exceeds the stability limit {lim:.4g} s set by volume {system.names[i]!r} "
                    f"at t = {t:.6g} s (step {n}); allowed: dt <= {lim:.4g} s (or use an implicit solver)"
                )
        E = E + h * dE
        if has_liq:
            M = M + h * system.mass_rate(coefs)
        if has_src:
            src_J[: len(src_now)] += h * src_now
        if has_gas:
            src_J[len(src_now):] += h * system.gas_work(coefs, T)
        if system.nb:
            bnd_J += h * system.boundary_rates(Q)
        T = system.temperature_from_energy(E, M)
        t = t0 + (n + 1) * dt if n + 1 < nsteps else t1
        stats.steps += 1
        if n % 1000 == 0:
            _check_finite(system, T, t)
            prog(t)
    _check_finite(system, T, t)
    stats.rhs_evaluations = stats.steps + 1
    stats.wall_s = time.perf_counter() - wall0
    stats.extra["dt"] = dt
    rec.done()
    prog(t1, force=True)
    return _make_solution(system, rec, (src_J, bnd_J), stats, M, T, E0, system.M0)


def _explicit_kernel_loop(system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog):
    """The explicit Euler step of :func:`solve_explicit` with everything that does not depend on T or t prepared once.

    Per step: one call per signal group (through the coefficient arrays' shared
    cache), the path rates from the templates' lambdified expressions on
    whole arrays, one (dense, for small networks) incidence product for the
    energy rates, the boundary heats and the stability diagonal, one cheap
    validity check of the coefficients, and the closed-form inverse of u(T).
    The state is recorded only at the steps around output times. Same
    arithmetic as the reference loop (``_path="reference"``), tested equal.
    """
    import math

    from .symbolic import TEMPLATES

    n = system.n
    small = n * max(1, system.n_exchange) <= 40000
    D = system.D.toarray() if small else system.D
    Db = system.Db.toarray() if (small and system.nb) else system.Db
    S = system.S.toarray() if small else system.S
    Dm = system.Dm.toarray() if small else system.Dm
    DDb = np.vstack([D, Db]) if (small and system.nb) else None  # one product gives dE/dt and the boundary heats
    dop = system._diag_op
    kinds = [k for k in ("conduction", "convection", "radiation", "advection") if len(system.a[k])]
    q_of = {k: TEMPLATES[k]._q for k in kinds}
    da_of = {k: TEMPLATES[k]._da for k in kinds}
    db_of = {k: TEMPLATES[k]._db for k in kinds}
    sl = {k: system.kind_slices[k] for k in kinds}
    ends = {k: (system.a[k], system.b[k]) for k in kinds}
    coef = {k: system._coef[k] for k in kinds}
    dyn_nonneg = [(k, j) for k in kinds for j, c in enumerate(coef[k]) if not c.static and c.field != "mdot"]
    has_adv = "advection" in kinds
    adv_c0, adv_c1, adv_Tr = system._adv_u
    src_arr, gasV, gasVd = system._src, system._gasV, system._gasVd
    gas_idx = system.gas_idx
    has_gas, has_src = len(gas_idx) > 0, len(system.source_names) > 0
    gm, gR = system._gas_m, system._gas_R
    nsrc = len(system.source_names)
    has_liq = bool(system.liquid.any()) and has_adv
    has_m = system.has_transferred
    where_m = system.adv_transferred
    tc = system.time_cache
    c0, c1, Tr = system.c0, system.c1, system.Tr
    quad = bool(np.any(c1))
    bT = system.boundary_T(t0) if system._const_bT else None
    nE = system.n_exchange
    Q = np.empty(nE)
    dd = np.empty(2 * nE)
    # conduction and convection (contiguous at the front) are linear: Q = g (T_a - T_b), g = G or h A (their templates)
    n_cc = len(system.a["conduction"]) + len(system.a["convection"])
    A_cc, B_cc = system.A_all[:n_cc], system.B_all[:n_cc]
    lin_kinds = [k for k in ("conduction", "convection") if k in kinds]
    other_kinds = [k for k in kinds if k not in lin_kinds]
    t_out = rec.t_eval
    n_out = len(t_out)
    k_out = rec.k
    m_cur = system.transferred(t0, T) if has_m else None
    t = t0
    names = system.names
    for step in range(nsteps + 1):
        cache = {"_time": tc}
        vals = {k: tuple(c(t, T, cache) for c in coef[k]) for k in kinds}
        src = src_arr(t, T, cache) if has_src else src_arr.const
        # cheap validity check; the detailed one (naming the path) only when something is wrong
        bad = False
        if dyn_nonneg:
            v = vals[dyn_nonneg[0][0]][dyn_nonneg[0][1]] if len(dyn_nonneg) == 1 else \
                np.concatenate([vals[k][j] for k, j in dyn_nonneg])
            if not (v.min() >= 0.0 and math.isfinite(float(v.sum()))):
                bad = True
        if has_src and not math.isfinite(float(src.sum())):
            bad = True
        if has_gas:
            V, Vd = gasV(t, T, cache), gasVd(t, T, cache)
            if not (V.min() > 0.0 and math.isfinite(float(V.sum() + Vd.sum()))):
                bad = True
        if has_adv:
            mdot = vals["advection"][0]
            if not math.isfinite(float(np.sum(mdot))):
                bad = True
        if bad:
            system.coefficients(t, T)  # raises the named error
        last = step == nsteps
        h = 0.0 if last else (dt if step + 1 < nsteps else t1 - (t0 + step * dt))
        t_new = t1 if step + 1 >= nsteps else t0 + (step + 1) * dt
        Tx = np.concatenate([T, bT if bT is not None else system.boundary_T(t)]) if system.nb else T
        if n_cc:
            parts = []
            for k in lin_kinds:
                v = vals[k]
                parts.append(v[0] if k == "conduction" else v[0] * v[1])
            g_cc = parts[0] if len(parts) == 1 else np.concatenate(parts)
            Q[:n_cc] = g_cc * (Tx[A_cc] - Tx[B_cc])
            dd[:n_cc] = g_cc
            dd[nE:nE + n_cc] = -g_cc
        for k in other_kinds:
            a, b = ends[k]
            Ta_, Tb_ = Tx[a], Tx[b]
            if k == "advection":
                if has_m and not last:
                    m_next = system.transferred(t_new, T)
                    mstep = (m_next - m_cur) / h
                    m_cur = m_next
                    mdot = np.where(where_m, mstep, mdot)
                    g = np.maximum(np.maximum(vals[k][0], 0.0) + np.maximum(-vals[k][0], 0.0), np.abs(mdot))
                    mp = np.where(where_m, 0.5 * (g + mdot), np.maximum(mdot, 0.0))
                    mn = np.where(where_m, np.maximum(0.5 * (g - mdot), 0.0), np.maximum(-mdot, 0.0))
                else:
                    mp, mn = np.maximum(mdot, 0.0), np.maximum(-mdot, 0.0)
                cf = (mp, mn, adv_c0, adv_c1, adv_Tr)
            else:
                cf = vals[k]
            s_ = sl[k]
            Q[s_] = q_of[k](*cf, Ta_, Tb_)
            dd[s_] = da_of[k](*cf, Ta_, Tb_)
            dd[nE + s_.start:nE + s_.stop] = db_of[k](*cf, Ta_, Tb_)
        if DDb is not None:
            both = DDb @ Q
            dE, qb = both[:n], both[n:]
        else:
            dE = D @ Q
            qb = None
        if has_src:
            dE = dE + S @ src
        if has_gas:
            wg = -gm * gR * Vd / V
            gw = wg * T[gas_idx]
            dE[gas_idx] += gw
        if k_out < n_out and t_out[k_out] <= (t_new if not last else t) + 1e-9 * max(1.0, abs(t_new)):
            rec.push(t, T, M, Q.copy(), src)
            k_out = rec.k
        if last:
            break
        diag = np.abs(dop @ dd) if nE else np.zeros(n)
        if has_gas:
            diag = np.abs((dop @ dd if nE else np.zeros(n)) + np.bincount(gas_idx, weights=wg, minlength=n))
        cap = M * (c0 + c1 * (T - Tr)) if quad else M * c0
        if np.any(h * diag > cap):
            i = int(np.argmax(h * diag / np.where(cap > 0, cap, 1e-300)))
            lim = float(cap[i] / diag[i])
            raise StabilityError(
                f"explicit step dt = {h:.4g} s exceeds the stability limit {lim:.4g} s set by volume {names[i]!r} "
                f"at t = {t:.6g} s (step {step}); allowed: dt <= {lim:.4g} s (or use an implicit solver)"
            )
        E = E + h * dE
        if has_liq:
            M = M + h * (Dm @ mdot)
        if has_src:
            src_J[:nsrc] += h * src
        if has_gas:
            src_J[nsrc:] += h * gw
        if system.nb:
            bnd_J += h * (qb if qb is not None else Db @ Q)
        e = E / M
        if quad:
            disc = c0 * c0 + 2.0 * c1 * e
            if disc.min() < 0:
                system.temperature_from_energy(E, M)  # raises, naming the volume
            T = Tr + 2.0 * e / (c0 + np.sqrt(disc))
        else:
            T = Tr + e / c0
        t = t_new
        stats.steps += 1
        if step % 1000 == 0:
            _check_finite(system, T, t)
            prog(t)
    _check_finite(system, T, t)
    return T, M, E


def _affine_static(system) -> bool:
    """Whether every rate is a fixed affine function of the temperatures (the explicit fast path applies)."""
    return (system.all_static and not system.junction.any() and len(system.a["radiation"]) == 0
            and not np.any(system._adv_u[1]) and system._const_bT)


def _affine_operator(system):
    """``dE/dt = L @ Tx + s``, ``Q = P @ Tx + q0`` for a network whose coefficients do not change."""
    coefs = system.coefficients(0.0, np.full(system.n, 300.0))
    nx = system.n + system.nb
    zero = np.zeros(nx)
    q0 = system.path_rates(coefs, zero)
    da = np.empty(system.n_exchange)
    db = np.empty(system.n_exchange)
    from .symbolic import TEMPLATES

    for k in ("conduction", "convection", "radiation", "advection"):
        sl = system.kind_slices[k]
        if sl.start == sl.stop:
            continue
        a_, b_ = TEMPLATES[k].dq(coefs.exchange[k], zero[system.a[k]], zero[system.b[k]])
        da[sl], db[sl] = a_, b_
    rows = np.arange(system.n_exchange)
    P = sps.csr_matrix((np.concatenate([da, db]), (np.concatenate([rows, rows]), np.concatenate([system.A_all, system.B_all]))),
                       shape=(system.n_exchange, nx))
    L = (system.D @ P).tolil()
    s0 = system.D @ q0
    if len(system.source_vol):
        s0 = s0 + system.S @ coefs.source
    if len(system.gas_idx):
        m, R, V, Vd = coefs.gas
        for j, g in enumerate(system.gas_idx):
            L[g, g] += -m[j] * R[j] * Vd[j] / V[j]
    L = L.tocsr()
    Lb = (system.Db @ P).tocsr()
    sb = system.Db @ q0
    gas_w = np.zeros((len(system.gas_idx), nx))
    if len(system.gas_idx):
        m, R, V, Vd = coefs.gas
        gas_w[np.arange(len(system.gas_idx)), system.gas_idx] = -m * R * Vd / V
    return coefs, P.tocsr(), q0, L, s0, Lb, sb, gas_w, system.mass_rate(coefs)


def _explicit_affine_loop(system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog):
    """Explicit Euler on ``dE/dt = L Tx + s``: a few vector operations per step (dense below 200 volumes)."""
    coefs, P, q0, L, s0, Lb, sb, gas_w, dM = _affine_operator(system)
    n = system.n
    dense = n <= 200
    if dense:
        L, Lb = L.toarray(), Lb.toarray()
    Tx = np.concatenate([T, system.boundary_T(t0)])
    c0, c1, Tr = system.c0, system.c1, system.Tr
    quad = bool(np.any(c1))
    src = coefs.source
    nsrc = len(src)
    has_liq = bool(np.any(dM))
    t_out = rec.t_eval
    k_out = 0
    rec.push(t0, T, M, P @ Tx + q0, src)
    prev = None
    for step in range(nsteps):
        h = dt if step + 1 < nsteps else t1 - (t0 + step * dt)
        dE = L @ Tx + s0
        E = E + h * dE
        if system.nb:
            bnd_J += h * (Lb @ Tx + sb)
        if len(gas_w):
            src_J[nsrc:] += h * (gas_w @ Tx)
        if has_liq:
            M = M + h * dM
            e = E / M
        else:
            e = E / M
        Tn = Tr + (2.0 * e / (c0 + np.sqrt(c0 * c0 + 2.0 * c1 * e)) if quad else e / c0)
        t_new = t0 + (step + 1) * dt if step + 1 < nsteps else t1
        while k_out < len(t_out) and t_out[k_out] <= t_new + 1e-9 * max(1.0, abs(t_new)):
            if prev is None or prev[0] != t_new - h:
                rec.push(t_new - h, Tx[:n], M - (h * dM if has_liq else 0.0), P @ Tx + q0, src)
            Tx_new = np.concatenate([Tn, Tx[n:]])
            rec.push(t_new, Tn, M, P @ Tx_new + q0, src)
            prev = (t_new,)
            k_out = rec.k
            break
        Tx[:n] = Tn
        if step % 4096 == 0:
            _check_finite(system, Tn, t_new)
            prog(t_new)
    src_J[:nsrc] += src * (t1 - t0)
    stats.steps = nsteps
    T = Tx[:n].copy()
    _check_finite(system, T, t1)
    return T, M, E


# ---------------------------------------------------------------- linear algebra
class LinearSolver:
    """Sparse LU with reuse: solves ``A x = b`` by the factorisation of an earlier matrix.

    :meth:`factor` factorises (``splu``, COLAMD ordering). Newton iterations
    then solve with the stored factors even after the matrix has moved a
    little (a modified Newton / defect correction); the caller refactors when
    the contraction rate says the stored factors no longer serve.
    """

    def __init__(self):
        self.lu = None
        self.factorizations = 0
        self._dense = None

    def factor(self, A: sps.csc_matrix):
        self.factorizations += 1
        if A.shape[0] <= 64:
            import scipy.linalg as sla

            self._dense = sla.lu_factor(A.toarray(), check_finite=False)
            self.lu = None
        else:
            self._dense = None
            try:
                self.lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
            except RuntimeError as exc:
                raise SolverError(f"sparse LU failed ({exc}): the system matrix is singular") from None

    def factor_pattern(self, system: CompiledNetwork, data: np.ndarray):
        """Factorise the matrix given by its values in the system's fixed Jacobian pattern.

        Banded networks (a chain numbered along itself: ``system.band`` small)
        go to LAPACK's banded LU (``gbtrf``, O(n b^2)), small ones to dense LU,
        the rest to ``splu``; no sparse matrix arithmetic is done.
        """
        n = system.n
        kl, ku = system.band
        if n > 64 and kl + ku <= 8:
            from scipy.linalg import lapack

            self.factorizations += 1
            ab = np.zeros((2 * kl + ku + 1, n))
            ab.flat[system._band_flat] = data
            lu, piv, info = lapack.dgbtrf(ab, kl, ku)
            if info != 0:
                raise SolverError(f"banded LU failed (info = {info}): the system matrix is singular")
            self._band = (lu, piv, kl, ku)
            self._dense = None
            self.lu = None
            return
        self._band = None
        self.factor(sps.csc_matrix((data, system._pat_indices, system._pat_indptr), shape=(n, n)))

    def solve(self, b):
        if getattr(self, "_band", None) is not None:
            from scipy.linalg import lapack

            lu, piv, kl, ku = self._band
            x, info = lapack.dgbtrs(lu, kl, ku, b, piv)
            return x
        if self._dense is not None:
            import scipy.linalg as sla

            return sla.lu_solve(self._dense, b, check_finite=False)
        return self.lu.solve(b)

    @property
    def ready(self):
        return self.lu is not None or self._dense is not None or getattr(self, "_band", None) is not None


# ---------------------------------------------------------------- implicit
@dataclass
class _Hist:
    E: np.ndarray
    M: np.ndarray
    L: np.ndarray  # cumulative ledger (sources+gas work, boundaries)


def _ledger_rates(system, coefs, Q, T):
    parts = [coefs.source]
    if len(system.gas_idx):
        parts.append(system.gas_work(coefs, T))
    parts.append(system.boundary_rates(Q) if system.nb else np.zeros(0))
    return np.concatenate(parts)


def solve_implicit(
    system,
    t_span,
    T0,
    dt: float,
    t_eval=None,
    *,
    method: Literal["backward_euler", "bdf2"] = "bdf2",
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
    _coef_fn=None,
    _masses=None,
    _coef_interval=None,
    _transfer=None,
    _M_start=None,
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
    where factorising costs more than a few extra iterations); otherwise the
    matrix is refactorised at every step whose coefficients changed. The
    factorisations of the last few (step, coefficients) pairs are kept, and
    adaptive steps are taken from a ladder of sizes (powers of 2^(1/4) times
    the first step), so that a run whose step settles, or alternates, reuses
    its factors instead of refactorising at every step.

    Advection paths that carry ``transferred`` move exactly the mass the
    antiderivative gives over each step (BDF2: its BDF derivative), so the
    liquid masses equal ``M0 + D m(t)`` to round-off at any step (issue 11).
    """
    system = _as_system(system)
    if method not in ("backward_euler", "bdf2"):
        raise SolverError(f"implicit: method={method!r}, allowed: 'backward_euler', 'bdf2'")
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
    adaptive = max_dT is not None or error_tol_K is not None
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
    has_liquid = bool(system.liquid.any())
    exact_matrix = False
    if reuse_lu is None:
        reuse_lu = system.n > 200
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
        coefs = coef_fn(tn, T_lag) if _coef_interval is None else _coef_interval(t, tn, T_lag)
        if transfer is not None:
            m_new = transfer(tn, T_lag)
            if method == "bdf2" and prev is not None:
                mdot_step = (m_new - a_cur * m_cur + a_prev * m_prev) / bh
            else:
                mdot_step = (m_new - m_cur) / bh
            coefs = system.with_mdot(coefs, mdot_step, where=transfer_where)
        Mn = M if fixed_mass else histM + bh * system.mass_rate(coefs)
        if np.any(Mn[system.liquid] <= 0):
            i = int(np.flatnonzero(system.liquid & (Mn <= 0))[0])
            raise SolverError(f"liquid {system.names[i]!r} would empty (mass {Mn[i]:.3g} kg) at t = {tn:.6g} s")
        bT = system.boundary_T(tn)
        Tk = T.copy()
        converged = False
        last_norm = None
        need_refactor = False
        for it in range(max_newton):
            Tx = np.concatenate([Tk, bT]) if system.nb else Tk
            if coefficients == "newton" and it > 0:
                coefs = coef_fn(tn, Tk)
            dE, Q = system.energy_rate(coefs, Tx)
            stats.rhs_evaluations += 1
            F = Mn * (system.c0 * (Tk - system.Tr) + 0.5 * system.c1 * (Tk - system.Tr) ** 2) - histE - bh * dE
            if it == 0:
                # factors for this step size and these coefficients: reuse the cached ones when the matrix is the same
                # (static or unchanged averaged coefficients), or, with reuse_lu, while Newton still contracts fast
                loose = reuse_lu or coefs.static
                ckey = (h, beta) if loose else (h, beta, id(coefs))
                entry = lus.pop(ckey, None)
                if entry is not None and not loose and entry[1] is not coefs:
                    entry = None
                fresh = entry is None
                if fresh:
                    entry = (LinearSolver(), coefs)
                while len(lus) >= max(1, _lu_cache):
                    lus.pop(next(iter(lus)))
                lus[ckey] = entry
                lin = entry[0]
            if it == 0:  # this step's matrix exactly: factorised now, or cached for static coefficients and constant masses
                exact_matrix = fresh or (coefs.static and not has_liquid)
            if fresh or need_refactor:
                Ad = -bh * system.jacobian_data(coefs, Tx)
                Ad[system._j_diagpos] += Mn * system.specific_heat(Tk)
                lin.factor_pattern(system, Ad)
                nfact[0] += 1
                fresh = False
            delta = -lin.solve(F)
            norm = float(np.max(np.abs(delta))) if len(delta) else 0.0
            need_refactor = last_norm is not None and norm > 0.1 * last_norm
            last_norm = norm
            Tk = Tk + delta
            stats.newton_iterations += 1
            if not np.all(np.isfinite(Tk)):
                break
            # a linear network solved with this step's exact matrix (factorised for it now, with lagged coefficients):
            # the first correction is the solution to round-off, no confirming iteration is needed
            exact = linear and exact_matrix and it == 0 and coefficients == "lagged"
            if norm <= newton_tol or exact:
                # evaluate rates at the converged state for the ledger and output
                Tx = np.concatenate([Tk, bT]) if system.nb else Tk
                if coefficients == "newton":
                    coefs = coef_fn(tn, Tk)
                dE, Q = system.energy_rate(coefs, Tx)
                stats.rhs_evaluations += 1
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
        dTmax = float(np.max(np.abs(Tk - T)))
        if max_dT is not None and dTmax > 1.5 * max_dT and h > dt_min * 1.0001:
            stats.rejected += 1
            h = max(h * max(0.2, 0.9 * max_dT / dTmax), dt_min)
            continue
        err_ratio = None
        if error_tol_K is not None:
            pts = hist_T[-3:] if method == "bdf2" else hist_T[-2:]
            need = 3 if method == "bdf2" else 2
            if len(pts) >= need:
                # Lagrange extrapolation of the previous states to tn
                Tp = np.zeros_like(Tk)
                for i, (ti, Ti) in enumerate(pts):
                    li = 1.0
                    for j, (tj, _) in enumerate(pts):
                        if j != i:
                            li *= (tn - tj) / (ti - tj)
                    Tp = Tp + li * Ti
                const = 2.0 / 11.0 if method == "bdf2" else 0.5
                err_ratio = const * float(np.max(np.abs(Tk - Tp))) / error_tol_K
                if err_ratio > 1.0 and h > dt_min * 1.0001:
                    stats.rejected += 1
                    h = max(h * max(0.2, 0.9 * err_ratio ** (-1.0 / need)), dt_min)
                    continue
        Lr = _ledger_rates(system, coefs, Q, Tk)
        new = _Hist(system.energy(Mn, Tk), Mn.copy(), histL + bh * Lr)
        prev, cur = cur, new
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
            if error_tol_K is not None and err_ratio is not None:
                p1 = 3 if method == "bdf2" else 2
                grow = min(grow, max(0.2, 0.9 * max(err_ratio, 1e-12) ** (-1.0 / p1)))
            h = min(dt_max, max(dt_min, h * grow))
            if method == "bdf2" and h_prev and h / h_prev > 2.0:
                h = 2.0 * h_prev
        else:
            h = min(dt, 4.0 * h)  # back to the requested step after a retry
    _check_finite(system, T, t)
    stats.factorizations = nfact[0]
    stats.wall_s = time.perf_counter() - wall0
    rec.done()
    prog(t1, force=True)
    ns = len(system.source_names) + len(system.gas_names)
    return _make_solution(system, rec, (cur.L[:ns], cur.L[ns:]), stats, M, T, E0, system.M0)


# ---------------------------------------------------------------- steady state
def solve_steady(
    system,
    T_guess=None,
    *,
    t: float = 0.0,
    tol: float = 1e-9,
    max_iter: int = 50,
    _coef_fn=None,
) -> tuple:
    """Steady state ``dE/dt(t, T) = 0`` by sparse Newton with coefficients re-evaluated each iteration.

    Each Newton step is globalised by a backtracking line search on the
    residual (full step first): a linear network converges in one step, the
    second iteration only confirms it; a nonlinear one (radiation, coefficients
    that depend on T) takes full steps once close. Returns ``(T, info)`` with
    ``info = {"iterations", "residual_W", "factorizations", "backtracks"}``.
    A network without a boundary has no steady state and is refused. Raises
    :class:`SolverError` if Newton does not converge. Loads must be
    time-independent (or evaluated at the fixed ``t``).
    """
    system = _as_system(system)
    if system.nb == 0:
        raise SolverError(f"steady state: network {system.title!r} has no boundary (an adiabatic system); it has no steady "
                          "state under a net input and its Jacobian is singular: integrate it in time instead")
    coef_fn = _coef_fn or system.coefficients
    T = _initial(system, 293.15 if T_guess is None else T_guess)
    bT = system.boundary_T(t)
    lin = LinearSolver()

    def residual(Tv):
        coefs_ = coef_fn(t, Tv)
        Tx_ = np.concatenate([Tv, bT]) if system.nb else Tv
        return coefs_, Tx_, system.energy_rate(coefs_, Tx_)[0]

    coefs, Tx, dE = residual(T)
    big = np.inf
    backtracks = 0
    for it in range(1, max_iter + 1):
        J = system.jacobian(coefs, Tx)
        lin.factor(J.tocsc())
        delta = -lin.solve(dE)
        if not np.all(np.isfinite(delta)):
            raise SolverError("steady state: Newton produced non-finite temperatures (singular Jacobian?)")
        big = float(np.max(np.abs(delta)))
        if big <= tol:
            return T, {"iterations": it, "residual_W": float(np.max(np.abs(dE))), "factorizations": lin.factorizations,
                       "backtracks": backtracks}
        # backtracking line search on the residual norm (Armijo; full Newton step first, so a linear network
        # converges in one step and the next iteration only confirms it)
        f0 = float(np.dot(dE, dE))
        lam = 1.0
        while True:
            Tn = T + lam * delta
            if np.all(Tn > 0):
                try:
                    c_n, Tx_n, dE_n = residual(Tn)
                except SolverError:
                    c_n = None
                if c_n is not None and np.all(np.isfinite(dE_n)) and float(np.dot(dE_n, dE_n)) <= (1.0 - 1e-4 * lam) * f0:
                    break
            lam *= 0.5
            backtracks += 1
            if lam < 1e-6:
                if np.all(Tn > 0) and c_n is not None:
                    break  # accept the tiny step: the iteration count limit decides
                raise SolverError("steady state: Newton left the physical range (T <= 0 K) and the line search could not recover")
        T, coefs, Tx, dE = Tn, c_n, Tx_n, dE_n
        if big * lam <= tol:
            return T, {"iterations": it, "residual_W": float(np.max(np.abs(dE))), "factorizations": lin.factorizations,
                       "backtracks": backtracks}
    raise SolverError(f"steady state: Newton did not converge in {max_iter} iterations (last correction {big:.3g} K)")


# ---------------------------------------------------------------- solve_ivp cross-check
def solve_ivp_reference(
    system,
    t_span,
    T0,
    t_eval=None,
    *,
    method: Literal["BDF", "Radau", "LSODA"] = "BDF",
    rtol: float = 1e-6,
    atol: float = 1e-6,
    max_step: float = np.inf,
    save_heat_rates: bool = True,
    name: str | None = None,
) -> Solution:
    """Integrate with :func:`scipy.integrate.solve_ivp` and the sparse Jacobian pattern.

    The state is the temperatures, the liquid masses and the cumulative
    ledger integrals (so the ledger of this independent path is computed by
    the same integrator). An independent cross-check of the engine's own
    solvers, not a fast path.
    """
    from scipy.integrate import solve_ivp

    system = _as_system(system)
    if system.junction.any():
        raise SolverError("solve_ivp needs every volume to store heat; this network has junctions")
    n = system.n
    T = _initial(system, T0)
    M0 = system.M0.copy()
    liq = np.flatnonzero(system.liquid)
    nl = len(liq)
    ns = len(system.source_names) + len(system.gas_names)
    nL = ns + system.nb
    t_eval = _default_t_eval(t_span) if t_eval is None else np.asarray(t_eval, float)
    stats = SolverStats(name or f"solve_ivp-{method}")

    def unpack(y):
        Tv = y[:n]
        M = M0.copy()
        M[liq] = y[n:n + nl]
        return Tv, M

    def rhs(t, y):
        Tv, M = unpack(y)
        coefs = system.coefficients(t, Tv)
        Tx = system.extended(t, Tv)
        dE, Q = system.energy_rate(coefs, Tx)
        dM = system.mass_rate(coefs)
        d = Tv - system.Tr
        u = system.c0 * d + 0.5 * system.c1 * d * d
        dT = (dE - u * dM) / (M * system.specific_heat(Tv))
        return np.concatenate([dT, dM[liq], _ledger_rates(system, coefs, Q, Tv)])

    # sparsity: T block from the Jacobian pattern, T rows on own mass, ledger rows dense on T
    pat = sps.csc_matrix((np.ones(len(system._pat_indices)), system._pat_indices, system._pat_indptr), shape=(n, n))
    N = n + nl + nL
    blocks = sps.lil_matrix((N, N))
    blocks[:n, :n] = pat
    for j, i in enumerate(liq):
        blocks[i, n + j] = 1
        blocks[n + j, :n] = pat[i, :]  # mass flow may depend on temperatures through density
    if nL:
        blocks[n + nl:, :n] = 1
    y0 = np.concatenate([T, M0[liq], np.zeros(nL)])
    wall0 = time.perf_counter()
    res = solve_ivp(rhs, t_span, y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
                    jac_sparsity=blocks.tocsc() if method != "LSODA" else None, max_step=max_step)
    stats.wall_s = time.perf_counter() - wall0
    if not res.success:
        raise SolverError(f"solve_ivp ({method}) failed: {res.message}")
    stats.steps = int(res.t.size if t_eval is None else getattr(res, "nfev", 0))
    stats.rhs_evaluations = int(res.nfev)
    stats.factorizations = int(res.nlu)
    stats.extra["njev"] = int(res.njev)
    Y = res.y.T
    Ts = Y[:, :n]
    _check_finite(system, Ts[-1], t_span[1])
    Ms = np.tile(M0, (len(res.t), 1))
    Ms[:, liq] = Y[:, n:n + nl]
    rec = _Recorder(system, t_eval, save_heat_rates)
    for k, tk in enumerate(res.t):
        coefs = system.coefficients(tk, Ts[k])
        Q = system.path_rates(coefs, system.extended(tk, Ts[k])) if save_heat_rates else None
        rec.push(tk, Ts[k], Ms[k], Q, coefs.source)
    rec.done()
    L = Y[-1, n + nl:]
    E0 = system.energy(M0, T)
    return _make_solution(system, rec, (L[:ns], L[ns:]), stats, Ms[-1], Ts[-1], E0, M0)
