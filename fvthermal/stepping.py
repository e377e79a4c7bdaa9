"""What every time-stepper shares: input checks, the recorder of outputs, the solution assembly, progress."""

from __future__ import annotations

import time
import numpy as np

from .compiled import CompiledNetwork
from .errors import SolverError
from .solution import EnergyLedger, Solution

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
        k0 = k1 = self.k
        lim = t + 1e-9 * max(1.0, abs(t))
        while k1 < len(self.t_eval) and self.t_eval[k1] <= lim:
            k1 += 1
        if k1 - k0 == 1:
            w = 1.0 if t == t0 else min(1.0, max(0.0, (self.t_eval[k0] - t0) / (t - t0)))
            self._store(self.prev, cur, w)
        elif k1 > k0:  # several output times in the step: the same interpolation, all at once (the same numbers)
            w = np.ones(k1 - k0) if t == t0 else np.minimum(1.0, np.maximum(0.0, (self.t_eval[k0:k1] - t0) / (t - t0)))
            self._store(self.prev, cur, w[:, None])
        self.prev = (t, T.copy(), M.copy(), None if Q is None else Q.copy(), S.copy())

    def interior(self, t0, t1):
        """The output times not yet recorded that fall strictly inside the step (t0, t1): those a step's end
        points cannot give by interpolation to the method's order; the stepper computes them by a step of its own
        method from t0 (:meth:`store_exact`)."""
        out = []
        k = self.k
        tol = 1e-9 * max(1.0, abs(t1))
        while k < len(self.t_eval) and self.t_eval[k] < t1 - tol:
            if self.t_eval[k] > t0:
                out.append(float(self.t_eval[k]))
            k += 1
        return out

    def store_exact(self, T, M, Q, S):
        """Record the next output time's state as computed there (not interpolated)."""
        self._store((None, T, M, Q, S), (None, T, M, Q, S), 1.0)

    def _store(self, p, c, w):
        """Record ``(1 - w) p + w c`` at the next output time (``w`` a number), or at the next ``len(w)`` ones (``w``
        a column of weights)."""
        k = self.k
        kk = k + (len(w) if isinstance(w, np.ndarray) else 1)
        sl = slice(k, kk) if isinstance(w, np.ndarray) else k
        self.T[sl] = (1 - w) * p[1] + w * c[1]
        self.M[sl] = (1 - w) * p[2] + w * c[2]
        if self.save_q and p[3] is not None and c[3] is not None:
            self.Q[sl] = (1 - w) * p[3] + w * c[3]
        self.S[sl] = (1 - w) * p[4] + w * c[4]
        self.k = kk

    def done(self):
        if self.k < len(self.t_eval):
            raise SolverError(f"solver stopped before the output time {self.t_eval[self.k]:.6g} s")


def _ledger_rates(system, coefs, Q, T, Qb=None):
    """The rates of the ledger's entries: source powers, gas work, boundary heats (the order of the ledger); the
    boundary heats from the path rates ``Q``, or given (``Qb``: :meth:`~fvthermal.compiled.CompiledNetwork.boundary_heat_rates`)."""
    parts = [coefs.source]
    if len(system.gas_idx):
        parts.append(system.gas_work(coefs, T))
    if Qb is not None:
        parts.append(Qb)
    else:
        parts.append(system.boundary_rates(Q) if system.nb else np.zeros(0))
    return np.concatenate(parts)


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
