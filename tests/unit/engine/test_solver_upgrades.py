"""Issue 13 engine items: explicit stability at every step, steady Newton iterations, cached time-only parts,
the cheap Jacobian diagonal, reused factorisations."""

import numpy as np
import pytest

import fvthermal as fv


# ---------------------------------------------------------------- explicit Euler refuses a step that turns unstable
def growing_coefficient_network(t_jump=5.0):
    """C = 10 J/K cooled by G(t): 1 W/K until t_jump, then 100 W/K (limit 10 s, then 0.1 s)."""
    net = fv.Network("growing")
    net.extend([fv.Solid("body", C=10.0), fv.Solid("shield", C=1e4), fv.Boundary("amb", T=300.0),
                fv.Conduction("g", "body", "amb", G=lambda t, T: 1.0 if t < t_jump else 100.0),
                fv.Conduction("s", "shield", "amb", G=1.0), fv.Source("q", "body", Q=5.0)])
    return net


def test_explicit_step_that_turns_unstable_mid_run_is_refused_with_the_volume_named():
    with pytest.raises(fv.StabilityError, match=r"stability limit 0\.1 s set by volume 'body' at t = 5 s"):
        fv.solve_explicit(growing_coefficient_network(), (0.0, 20.0), 300.0, 0.5)
    # the same run is accepted while the coefficient stays small (the refusal is not from the start)
    sol = fv.solve_explicit(growing_coefficient_network(t_jump=1e9), (0.0, 20.0), 300.0, 0.5)
    assert np.all(np.isfinite(sol.T))


def test_jacobian_diagonal_is_the_diagonal_of_the_jacobian():
    net = fv.Network("mixed")
    net.extend([fv.Solid("s", C=10.0), fv.Liquid("l1", mass0=0.2, c0=1900.0, c1=3.0), fv.Liquid("l2", mass0=0.3, c0=1900.0, c1=3.0),
                fv.Gas("g", mass=1e-3, cv=743.0, R=296.8, volume=1e-4, volume_rate=lambda t, T: 1e-5),
                fv.Boundary("amb", T=300.0),
                fv.Conduction("k", "s", "amb", G=2.0), fv.Convection("h", "l1", "s", h=100.0, area=0.01),
                fv.Radiation("r", "s", "amb", area=0.05, exchange_factor=0.8), fv.Advection("a", "l1", "l2", mdot=-0.01),
                fv.Conduction("lg", "l2", "g", G=0.5), fv.Conduction("ga", "g", "amb", G=0.1)])
    s = net.compile()
    T = np.array([330.0, 310.0, 320.0, 305.0])
    coefs = s.coefficients(0.0, T)
    Tx = s.extended(0.0, T)
    np.testing.assert_allclose(s.jacobian_diagonal_sum(coefs, Tx), np.abs(s.jacobian(coefs, Tx).diagonal()), rtol=1e-13)


# ---------------------------------------------------------------- solve_steady: one Newton iteration on a linear network
def rod(n=50, G=3.0, C=1.0):
    net = fv.Network("rod")
    for i in range(n):
        net.add(fv.Solid(f"v{i}", C=C))
    net.add(fv.Boundary("cold", T=300.0))
    net.add(fv.Conduction("end", "v0", "cold", G=G))
    for i in range(n - 1):
        net.add(fv.Conduction(f"k{i}", f"v{i}", f"v{i + 1}", G=G))
    net.add(fv.Source("tip", f"v{n - 1}", Q=100.0))
    return net


def test_steady_newton_converges_in_one_iteration_on_a_linear_network():
    n, G, Q = 50, 3.0, 100.0
    T, info = fv.solve_steady(rod(n, G), 293.15)  # the answer is ~1960 K away from the guess at the tip
    exact = 300.0 + Q / G * np.arange(1, n + 1)  # every link carries Q
    np.testing.assert_allclose(T, exact, rtol=1e-12)
    assert info["iterations"] == 1 and info["backtracks"] == 0 and info["factorizations"] == 1
    assert info["residual_W"] < 1e-9 * Q


def test_steady_newton_with_radiation_still_converges():
    net = fv.Network("radiating")
    net.extend([fv.Solid("plate", C=1.0), fv.Boundary("sky", T=250.0),
                fv.Radiation("r", "plate", "sky", area=1.0, exchange_factor=0.9), fv.Source("sun", "plate", Q=800.0)])
    T, info = fv.solve_steady(net, 260.0)
    assert T[0] == pytest.approx((250.0**4 + 800.0 / (0.9 * fv.SIGMA)) ** 0.25, rel=1e-10)
    assert info["iterations"] <= 10


# ---------------------------------------------------------------- time-only parts cached per sample grid
class Counting:
    def __init__(self):
        self.calls = 0

    def time_part(self, t):
        self.calls += 1
        t = np.asarray(t, float)
        return np.stack([np.abs(np.sin(2 * np.pi * t)), 1.0 + 0.5 * np.cos(2 * np.pi * t)], -1)

    @staticmethod
    def combine(tp, T):
        T = np.asarray(T, float)
        return np.stack([20.0 * tp[..., 0] * (1.0 + 1e-3 * (T[0] - 300.0)), 30.0 * tp[..., 1]], -1)

    def func(self, t, T):
        t = np.asarray(t, float)
        tp = np.stack([np.abs(np.sin(2 * np.pi * t)), 1.0 + 0.5 * np.cos(2 * np.pi * t)], -1)
        return self.combine(tp, T)


def split_network(split: bool, counter: Counting):
    g = fv.SignalGroup("drive", counter.func, 2, vectorized_time=True,
                       time_part=counter.time_part if split else None, combine=counter.combine if split else None)
    net = fv.Network("split")
    net.extend([fv.Solid("a", C=50.0), fv.Solid("b", C=80.0), fv.Boundary("amb", T=300.0),
                fv.Convection("h", "a", "b", h=g[0], area=0.1), fv.Source("q", "a", Q=g[1]), fv.Conduction("k", "b", "amb", G=1.0)])
    return net.compile()


def test_cached_time_parts_reproduce_the_uncached_averages_and_are_computed_once_per_grid():
    c_split, c_plain = Counting(), Counting()
    s, p = split_network(True, c_split), split_network(False, c_plain)
    ts = fv.periodic.period_samples(1.0, 512)
    for Ta in (300.0, 320.0, 350.0):
        T = np.array([Ta, 310.0])
        a, b = s.coefficients_mean(ts, T), p.coefficients_mean(ts, T)
        np.testing.assert_allclose(a.exchange["convection"][0], b.exchange["convection"][0], rtol=1e-12)
        np.testing.assert_allclose(a.source, b.source, rtol=1e-12)
    assert c_split.calls == 1  # three averagings at three temperatures, one time-only evaluation
    sp = fv.solve_periodic_averaged(s, 1.0, (0.0, 600.0), 300.0, samples=512, reaverage_dT=0.01)
    pp = fv.solve_periodic_averaged(p, 1.0, (0.0, 600.0), 300.0, samples=512, reaverage_dT=0.01)
    np.testing.assert_allclose(sp.T, pp.T, rtol=0, atol=1e-10)
    # one time-only evaluation per sample grid: the full rule's (above) and the coarse rule's of the averager
    assert c_split.calls == 2 and sp.stats.extra["averagings"] > 3


def test_split_group_needs_both_parts():
    with pytest.raises(fv.NetworkError, match="time_part and combine must be given together"):
        fv.SignalGroup("half", lambda t, T: np.zeros(1), 1, time_part=lambda t: t)


# ---------------------------------------------------------------- measured re-averaging threshold
def test_measured_reaveraging_threshold_meets_its_tolerance():
    c = Counting()
    s = split_network(False, c)
    tight = fv.solve_periodic_averaged(s, 1.0, (0.0, 2000.0), 300.0, samples=256, reaverage_dT=0.0)
    loose = fv.solve_periodic_averaged(s, 1.0, (0.0, 2000.0), 300.0, samples=256, reaverage_dT=5.0, reaverage_rtol=1e-3)
    fixed = fv.solve_periodic_averaged(s, 1.0, (0.0, 2000.0), 300.0, samples=256, reaverage_dT=5.0, extrapolate=None)  # held
    err_loose = np.max(np.abs(loose.T - tight.T))
    err_fixed = np.max(np.abs(fixed.T - tight.T))
    assert loose.stats.extra["averagings"] < tight.stats.extra["averagings"]
    assert err_loose < 0.5 * err_fixed  # the measured threshold tightens where the coefficients move
    assert all(0.05 <= x <= 5.0 for x in loose.stats.extra["reaverage_dT_used_K"])


# ---------------------------------------------------------------- reused factorisations give the same answer
def test_factorisation_cache_does_not_change_the_result():
    s = rod(300).compile()
    a = fv.solve_implicit(s, (0.0, 200.0), 300.0, 1.0, max_dT=0.5, _lu_cache=1)
    b = fv.solve_implicit(s, (0.0, 200.0), 300.0, 1.0, max_dT=0.5)
    np.testing.assert_allclose(a.T, b.T, rtol=0, atol=1e-8)
    assert b.stats.factorizations <= a.stats.factorizations


# ---------------------------------------------------------------- the explicit kernel is the reference loop, faster
def test_explicit_kernel_equals_the_reference_loop():
    w = 2 * np.pi * 4.0
    g = fv.SignalGroup("s", lambda t, T: np.stack([np.asarray(5.0 + 2.0 * np.sin(w * np.asarray(t))),
                                                     np.asarray(0.01 * np.cos(w * np.asarray(t))),
                                                     np.asarray(30.0 * (1 + np.sin(w * np.asarray(t)) ** 2))], -1), 3,
                       vectorized_time=True)
    gm = fv.SignalGroup("m", lambda t, T: (0.01 / w * np.sin(w * np.asarray(t)))[..., None], 1, vectorized_time=True)
    net = fv.Network("all kinds")
    net.extend([fv.Solid("s", C=200.0), fv.Liquid("l1", mass0=0.2, c0=1900.0, c1=3.0), fv.Liquid("l2", mass0=0.3, c0=1900.0, c1=3.0),
                fv.Gas("gas", mass=1e-3, cv=743.0, R=296.8, volume=lambda t, T: 1e-4 * (1 + 0.1 * np.sin(w * t)),
                       volume_rate=lambda t, T: 1e-5 * w * np.cos(w * t)),
                fv.Boundary("amb", T=300.0),
                fv.Conduction("k", "s", "amb", G=2.0), fv.Convection("h", "l1", "s", h=g[0], area=0.5),
                fv.Radiation("r", "s", "amb", area=0.05, exchange_factor=0.8),
                fv.Advection("a", "l1", "l2", mdot=g[1], transferred=gm[0]),
                fv.Conduction("lg", "l2", "gas", G=0.5), fv.Conduction("ga", "gas", "amb", G=0.1), fv.Source("q", "l1", Q=g[2])])
    t_eval = np.linspace(0.0, 30.0, 16)
    a = fv.solve_explicit(net, (0.0, 30.0), 310.0, 0.01, t_eval)
    b = fv.solve_explicit(net, (0.0, 30.0), 310.0, 0.01, t_eval, _path="reference")
    assert a.stats.extra["path"] == "kernel"
    np.testing.assert_allclose(a.T, b.T, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.M, b.M, rtol=1e-13)
    np.testing.assert_allclose(a.Q, b.Q, rtol=1e-9, atol=1e-10)
    assert a.ledger.boundaries_J["amb"] == pytest.approx(b.ledger.boundaries_J["amb"], rel=1e-10)
    assert abs(a.ledger.residual) < 1e-12


# ---------------------------------------------------------------- banded LU and local-error step control
def test_banded_factorisation_solves_like_a_sparse_direct_solve():
    import scipy.sparse as sps
    import scipy.sparse.linalg as spla

    s = rod(200).compile()
    assert s.band == (1, 1)  # the chain numbered along itself is tridiagonal
    T = np.linspace(300.0, 400.0, s.n)
    data = -3.7 * s.jacobian_data(s.coefficients(0.0, T), s.extended(0.0, T))
    data[s._j_diagpos] += 1.0 + np.arange(s.n)
    lin = fv.solvers.LinearSolver()
    lin.factor_pattern(s, data)
    assert lin._band is not None
    b = np.sin(np.arange(s.n))
    A = sps.csc_matrix((data, s._pat_indices, s._pat_indptr), shape=(s.n, s.n))
    np.testing.assert_allclose(lin.solve(b), spla.spsolve(A, b), rtol=1e-12, atol=1e-14)


def test_local_error_control_converges_at_second_order():
    s = rod(40, G=0.5, C=20.0).compile()
    t_eval = np.linspace(0.0, 2000.0, 21)
    ref = fv.solve_implicit(s, (0.0, 2000.0), 300.0, 0.05, t_eval)  # fixed small steps
    errs, steps = [], []
    for tol in (1e-2, 1e-4):
        sol = fv.solve_implicit(s, (0.0, 2000.0), 300.0, 1.0, t_eval, error_tol_K=tol)
        errs.append(np.max(np.abs(sol.T - ref.T)))
        steps.append(sol.stats.steps)
        assert abs(sol.ledger.residual) < 1e-9
    assert errs[1] < errs[0] / 10  # a hundredfold tighter tolerance: > tenfold smaller error
    assert steps[0] < 200  # and the loose one takes large steps (2000 s span)
    with pytest.raises(fv.SolverError, match=r"error_tol_K=0.0 K, allowed: finite > 0"):
        fv.solve_implicit(s, (0.0, 10.0), 300.0, 1.0, error_tol_K=0.0)
