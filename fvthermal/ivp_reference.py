"""An independent cross-check of the engine's own solvers: :func:`solve_ivp_reference` integrates a compiled network
with :func:`scipy.integrate.solve_ivp` (BDF/Radau/LSODA) and the sparse Jacobian pattern; not a fast path.

Imported from :mod:`fvthermal.solvers` as well (re-exported there, with the other solvers).
"""

from __future__ import annotations

import time
from typing import Literal

import numpy as np
import scipy.sparse as sps

from .errors import SolverError
from .solution import Solution, SolverStats
from .stepping import _Recorder, _as_system, _check_finite, _default_t_eval, _initial, _ledger_rates, _make_solution

__all__ = ["solve_ivp_reference"]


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
