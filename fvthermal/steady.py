"""The steady state of a compiled network: :func:`solve_steady`, sparse Newton on ``dE/dt = 0`` for time-independent
loads, globalised by a backtracking line search.

Imported from :mod:`fvthermal.solvers` as well (re-exported there, with the other solvers).
"""

from __future__ import annotations

import numpy as np

from .coefficient_sources import CoefficientSource
from .errors import SolverError
from .linalg import LinearSolver
from .stepping import _as_system, _initial

__all__ = ["solve_steady"]


def solve_steady(
    system,
    T_guess=None,
    *,
    t: float = 0.0,
    tol: float = 1e-9,
    max_iter: int = 50,
    source: CoefficientSource | None = None,
) -> tuple:
    """Steady state ``dE/dt(t, T) = 0`` by sparse Newton with coefficients re-evaluated each iteration.

    Each Newton step is globalised by a backtracking line search on the
    residual (full step first): a linear network with static coefficients is
    solved by its one full step (returned after one iteration); a nonlinear one (radiation, coefficients
    that depend on T) takes full steps once close. Returns ``(T, info)`` with
    ``info = {"iterations", "residual_W", "factorizations", "backtracks"}``.
    A network without a boundary has no steady state and is refused. Raises
    :class:`SolverError` if Newton does not converge. Loads must be
    time-independent (or evaluated at the fixed ``t``). ``source``: the coefficients (default: the network's own;
    the periodic steady state passes its period means, :mod:`fvthermal.coefficient_sources`).
    """
    system = _as_system(system)
    if system.nb == 0:
        raise SolverError(f"steady state: network {system.title!r} has no boundary (an adiabatic system); it has no steady "
                          "state under a net input and its Jacobian is singular: integrate it in time instead")
    coef_fn = source.at if source is not None else system.coefficients
    exact_linear = (source is None or source.own) and system.linear_in_T and system.all_static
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
        # a linear network with coefficients that depend on neither T nor t: the full Newton step solves the linear
        # system exactly (to the round-off of one LU solve); no confirming iteration is needed
        if big * lam <= tol or (exact_linear and lam == 1.0):
            return T, {"iterations": it, "residual_W": float(np.max(np.abs(dE))), "factorizations": lin.factorizations,
                       "backtracks": backtracks}
    raise SolverError(f"steady state: Newton did not converge in {max_iter} iterations (last correction {big:.3g} K)")
