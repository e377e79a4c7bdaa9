"""ESDIRK4(3)6L[2]SA for linear static networks (fvthermal.esdirk) and the tridiagonal LU path (issue 13).

* the Butcher table satisfies the order conditions of order 4 (embedded: 3), and is stiffly accurate;
* observed order 4 with fixed steps on the three-volume chain against the matrix exponential, and order 4 with a
  time-dependent boundary temperature against a tightly solved reference;
* the step control meets its tolerance on a fine rod chain, the ledger closes, and networks that are not linear
  with static coefficients are refused;
* the tridiagonal LU (pttrf / gttrf) solves as the sparse LU does.
"""

import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

import fvthermal as fv
from fvthermal.esdirk import ESDIRK4, linear_static_reason
from fvthermal.solvers import LinearSolver
from tests.verification.test_time_order import CAPS, T_CHAIN0, TB, chain_exact, chain_network


def test_butcher_table_order_conditions():
    A, b, bh, c = ESDIRK4["A"], ESDIRK4["b"], ESDIRK4["bhat"], ESDIRK4["c"]
    assert np.allclose(np.diag(A)[1:], ESDIRK4["gamma"]) and A[0, 0] == 0.0
    assert np.array_equal(b, A[-1]) and c[-1] == pytest.approx(1.0)  # stiffly accurate
    for w, p in ((b, 4), (bh, 3)):
        conds = [(w.sum(), 1.0), (w @ c, 1 / 2), (w @ c**2, 1 / 3), (w @ A @ c, 1 / 6)]
        if p >= 4:
            conds += [(w @ c**3, 1 / 4), (w @ (c * (A @ c)), 1 / 8), (w @ A @ c**2, 1 / 12), (w @ A @ A @ c, 1 / 24)]
        for got, want in conds:
            assert got == pytest.approx(want, abs=1e-12)
    # the embedded solution is of order 3 only (else it would estimate nothing)
    assert abs(bh @ c**3 - 1 / 4) > 1e-4


def _rates(errors, dts):
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:]), np.polyfit(np.log(dts), np.log(errors), 1)[0]


def test_observed_order_4_on_chain():
    t_eval = np.arange(0.0, 400.0 + 1e-9, 40.0)
    exact = chain_exact(t_eval)
    dts = 40.0 / 2.0 ** np.arange(4)
    errors = [np.max(np.abs(fv.solve_implicit(chain_network(), (0.0, 400.0), T_CHAIN0, dt, t_eval, method="esdirk4").T - exact))
              for dt in dts]
    pairwise, fitted = _rates(errors, dts)
    assert np.all((pairwise > 3.6) & (pairwise < 4.6)), pairwise
    assert 3.7 < fitted < 4.4, fitted


def _rod(N, bT=293.15, k=50.0, q=2.0):
    net = fv.Network("rod")
    dx = 1.0 / N
    for i in range(N):
        net.add(fv.Solid(f"n{i}", C=3.8e6 * 1e-4 * dx))
    net.add(fv.Boundary("amb", bT))
    for i in range(N - 1):
        net.add(fv.Conduction(f"k{i}", f"n{i}", f"n{i + 1}", G=k * 1e-4 / dx))
    for i in range(N):
        net.add(fv.Convection(f"h{i}", f"n{i}", "amb", h=10.0, area=0.01 * dx))
    net.add(fv.Source("heater", "n0", Q=q))
    return net


def test_observed_order_4_with_time_dependent_boundary():
    """Stage times matter here: a boundary evaluated at the wrong stage time would cost orders."""
    net = _rod(5, bT=lambda t: 293.15 + 20.0 * np.sin(2 * np.pi * t / 2000.0))
    t_eval = np.linspace(0.0, 2000.0, 11)
    ref = fv.solve_implicit(net, (0.0, 2000.0), 293.15, 1.0, t_eval, method="esdirk4")
    dts = 200.0 / 2.0 ** np.arange(4)
    errors = [np.max(np.abs(fv.solve_implicit(net, (0.0, 2000.0), 293.15, dt, t_eval, method="esdirk4").T - ref.T)) for dt in dts]
    pairwise, fitted = _rates(errors, dts)
    assert np.all(pairwise > 3.5), pairwise
    assert 3.6 < fitted < 4.5, fitted
    assert ref.ledger.residual < 1e-9


def test_error_control_on_fine_rod_and_ledger():
    net = _rod(200)
    t_eval = np.linspace(0.0, 3000.0, 31)
    tight = fv.solve_implicit(net, (0.0, 3000.0), 293.15, 0.05, t_eval, method="esdirk4", error_tol_K=1e-8)
    errs = []
    for tol in (1e-2, 1e-4):
        sol = fv.solve_implicit(net, (0.0, 3000.0), 293.15, 1.0, t_eval, method="esdirk4", error_tol_K=tol)
        errs.append(np.max(np.abs(sol.T - tight.T)))
        assert sol.ledger.residual < 1e-10
        # the factors are reused while the step is kept (the output times inside steps, each a step of its own
        # from the step's start, factorise apart: counted in output_factorizations)
        assert sol.stats.factorizations - sol.stats.extra.get("output_factorizations", 0) < sol.stats.steps
    assert errs[1] < errs[0] < 0.05
    # the same network by BDF2 at a tight tolerance agrees
    b = fv.solve_implicit(net, (0.0, 3000.0), 293.15, 0.1, t_eval, method="bdf2", error_tol_K=1e-6)
    assert np.max(np.abs(b.T - tight.T)) < 2e-3


def test_refuses_networks_that_are_not_linear_static():
    rad = chain_network()
    rad.add(fv.Radiation("v2-amb-rad", "v2", "amb", area=0.1, exchange_factor=0.5))
    assert "not linear" in linear_static_reason(rad.compile())
    net2 = fv.Network("varying")
    net2.add(fv.Solid("a", C=100.0))
    net2.add(fv.Boundary("amb", TB))
    net2.add(fv.Conduction("a-amb", "a", "amb", G=lambda t, T: 1.0 + 0.01 * t))
    assert linear_static_reason(net2.compile()) is not None
    with pytest.raises(fv.SolverError, match="esdirk4.*static"):
        fv.solve_implicit(net2, (0.0, 10.0), 300.0, 1.0, method="esdirk4")
    with pytest.raises(fv.SolverError, match="max_dT"):
        fv.solve_implicit(_rod(4), (0.0, 10.0), 300.0, 1.0, method="esdirk4", max_dT=1.0)


@pytest.mark.parametrize("symmetric", [True, False])
def test_tridiagonal_lu_matches_sparse_lu(symmetric):
    """A chain (tridiagonal pattern): pttrf when symmetric positive definite, gttrf otherwise."""
    s = _rod(80).compile()
    assert s.band == (1, 1)
    T = np.full(s.n, 300.0)
    coefs = s.coefficients(0.0, T)
    Ad = -5.0 * s.jacobian_data(coefs, s.extended(0.0, T))
    Ad[s._j_diagpos] += s.M0 * s.c0
    if not symmetric:  # scale the entries above the diagonal (an upwind-like asymmetry)
        cols = np.repeat(np.arange(s.n), np.diff(s._pat_indptr))
        Ad[s._pat_indices < cols] *= 1.5
    lin = LinearSolver()
    lin.factor_pattern(s, Ad)
    assert lin._tri[0] == ("pt" if symmetric else "gt")
    A = sps.csc_matrix((Ad, s._pat_indices, s._pat_indptr), shape=(s.n, s.n))
    rhs = np.random.default_rng(1).normal(size=s.n)
    np.testing.assert_allclose(lin.solve(rhs), spla.spsolve(A, rhs), rtol=1e-12, atol=1e-12)
