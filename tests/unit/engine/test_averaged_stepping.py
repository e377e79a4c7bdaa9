"""The BDF2 stepping of the period-averaged network (fvthermal.solvers.solve_implicit with a period-mean source,
docs/model.md §8 "Stepping the averaged network").

* Newton starts from the quadratic extrapolation of the last three states: the method stays second order in the
  step and its ledger closes to round-off;
* the converged state's ledger takes the boundaries' heats from the boundary paths alone
  (:meth:`~fvthermal.compiled.CompiledNetwork.boundary_heat_rates`): the same heats as the whole path set, the same
  run as with the path rates kept;
* a refined damper below 2000 volumes factorises by the bordered solve at every step: the same physics as reused
  SuperLU factors; the bordered solve with its couplings as sparse blocks (long chains) equals SuperLU.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import fvthermal as fv
import fvthermal.linalg as la
from fvthermal import periodic as per
from fvthermal import solvers
from fvthermal.linalg import LinearSolver

from .test_bordered_solve import _matrix, hub_network


def _heated_pair():
    """Two solids and a room; h(t, T) = 20 |sin 2 pi t| (1 + 1e-2 (T_a - 300))^3 (averages that depend on T), a
    pulsing heater, a radiating lid (a rate nonlinear in T)."""

    def drive(t, T):
        t = np.asarray(t, float)
        f = (1.0 + 1e-2 * (np.asarray(T, float)[0] - 300.0)) ** 3
        return np.stack([20.0 * np.abs(np.sin(2 * np.pi * t)) * f, 30.0 * (1.0 + 0.5 * np.cos(2 * np.pi * t))], -1)

    g = fv.SignalGroup("drive", drive, 2, vectorized_time=True)
    net = fv.Network("heated pair")
    net.extend([fv.Solid("a", C=50.0), fv.Solid("b", C=80.0), fv.Boundary("amb", T=300.0),
                fv.Convection("h", "a", "b", h=g[0], area=0.1), fv.Source("q", "a", Q=g[1]),
                fv.Conduction("k", "b", "amb", G=1.0), fv.Radiation("lid", "a", "amb", area=0.05, exchange_factor=0.9)])
    return net.compile()


def _run(s, dt, span=60.0, **kw):
    te = np.linspace(0.0, span, 7)
    opts = dict(samples=64, dt=dt, dt_max=dt, max_dT=1e3, reaverage_dT=0.0, extrapolate=None)
    opts.update(kw)
    return per.solve_periodic_averaged(s, 1.0, (0.0, span), 300.0, te, **opts)


def test_averaged_bdf2_is_second_order_from_the_extrapolated_start():
    s = _heated_pair()
    ref = _run(s, 0.25 / 16)
    errs = [float(np.max(np.abs(_run(s, dt).T - ref.T))) for dt in (2.0, 1.0, 0.5)]
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert errs[0] > 1e-4  # the steps are long enough to show their error
    np.testing.assert_allclose(order, 2.0, atol=0.25)


def test_averaged_run_closes_its_ledger_with_two_evaluations_per_step():
    s = _heated_pair()
    sol = _run(s, 0.5, save_heat_rates=False)
    assert abs(sol.ledger.residual) <= 1e-10
    assert sol.ledger.input_J > 0
    st = sol.stats
    # one evaluation at the extrapolated state; the correction by the step's exact Jacobian is confirmed by its Taylor
    # remainder (the radiating lid's path only), not a second evaluation (the first steps may take a third)
    assert st.rhs_evaluations <= st.steps + 6
    assert st.extra["remainder_evaluations"] >= st.steps - 3
    assert st.extra["boundary_evaluations"] == st.steps


@pytest.mark.parametrize("kind", ["conduction", "convection", "radiation", "advection"])
def test_template_remainder_is_the_difference_past_first_order(kind):
    from fvthermal.symbolic import TEMPLATES

    t = TEMPLATES[kind]
    rng = np.random.default_rng(7)
    n = 50
    Ta, Tb = rng.uniform(280.0, 420.0, n), rng.uniform(280.0, 420.0, n)
    coefs = {"conduction": (rng.uniform(0.1, 5.0, n),), "convection": (rng.uniform(5, 500, n), rng.uniform(1e-3, 0.1, n)),
             "radiation": (rng.uniform(0.1, 1.0, n), rng.uniform(1e-3, 0.1, n)),
             "advection": (rng.uniform(0, 0.1, n), rng.uniform(0, 0.1, n), 1800.0, 3.6, 293.15)}[kind]
    for scale in (1.0, 1e-3):
        da, db = rng.uniform(-2, 2, n) * scale, rng.uniform(-2, 2, n) * scale
        ga, gb = t.dq(coefs, Ta, Tb)
        direct = t.q(coefs, Ta + da, Tb + db) - t.q(coefs, Ta, Tb) - ga * da - gb * db
        r = t.remainder(coefs, Ta, Tb, da, db)
        assert r.shape == (n,)
        if kind in ("conduction", "convection"):
            assert t.linear and not np.any(r)
        else:
            assert not t.linear
            # second order: its size scales as the square of the change (the direct difference loses digits there)
            q = np.abs(t.q(coefs, Ta, Tb))
            np.testing.assert_allclose(r, direct, rtol=1e-6, atol=1e-13 * np.max(q))
            assert np.max(np.abs(r)) > 0


def test_rate_remainder_is_the_rates_past_their_jacobian(reference_damper_system):
    s = reference_damper_system
    rng = np.random.default_rng(5)
    T = rng.uniform(300.0, 360.0, s.n)
    c = s.coefficients_mean(per.period_samples(1.0 / 1.5, 64), T)
    Tx = s.extended(0.0, T)
    dT = rng.uniform(-1.0, 1.0, s.n)
    J = s.jacobian(c, Tx)
    direct = s.energy_rate(c, s.extended(0.0, T + dT))[0] - s.energy_rate(c, Tx)[0] - J @ dT
    r = s.rate_remainder(c, Tx, dT)
    scale = np.max(np.abs(s.energy_rate(c, Tx)[0]))
    tol = 1e-9 * scale  # the direct difference's round-off
    assert np.max(np.abs(r)) > 100 * tol  # the oil's quadratic u(T) carried by its streams
    np.testing.assert_allclose(r, direct, rtol=0, atol=tol)


def test_boundary_heat_rates_are_the_path_rates_sum():
    for s in (hub_network(40), _heated_pair()):
        T = np.linspace(300.0, 340.0, s.n)
        Tx = s.extended(0.0, T)
        c = s.coefficients(0.0, T)
        Q = s.energy_rate(c, Tx)[1]
        np.testing.assert_allclose(s.boundary_heat_rates(c, Tx), s.boundary_rates(Q), rtol=1e-13, atol=1e-12)


def test_boundary_heat_rates_with_the_ripple_correction(reference_damper_system):
    s = reference_damper_system
    ts = per.period_samples(1.0 / 1.5, 64)
    T = np.full(s.n, 330.0)
    c = s.coefficients_mean(ts, T)
    c.dQ, c.dgas = np.linspace(-1.0, 1.0, s.n_exchange), np.zeros(len(s.gas_idx))
    Tx = s.extended(0.0, T)
    Q = s.energy_rate(c, Tx)[1]
    np.testing.assert_allclose(s.boundary_heat_rates(c, Tx), s.boundary_rates(Q), rtol=1e-13, atol=1e-12)


@pytest.fixture(scope="module")
def reference_damper_system():
    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model

    return build_model(load_config()).compile()


def test_averaged_run_without_path_rates_is_the_run_with_them(reference_damper_system):
    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model
    from fvthermal.damper.run import periodic_options

    model = build_model(load_config())
    P = float(model.excitation.period)
    kw = dict(periodic_options(model.config, P), mean_start=False)
    te = np.linspace(0.0, 900.0, 16)
    runs = [per.solve_periodic_averaged(reference_damper_system, P, (0.0, 900.0), model.T_initial, te,
                                        save_heat_rates=keep, **kw) for keep in (True, False)]
    np.testing.assert_allclose(runs[1].T, runs[0].T, rtol=0, atol=1e-9)
    for r in runs:
        assert abs(r.ledger.residual) <= 1e-9
    assert runs[1].stats.rhs_evaluations < runs[0].stats.rhs_evaluations


def test_refined_damper_factorises_by_the_border_at_every_step(monkeypatch):
    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model
    from fvthermal.damper.run import periodic_options

    model = build_model(load_config().with_overrides(**{"subdivision.rod": 400}))
    s = model.compile()
    assert 200 < s.n < la.BORDERED_MIN_N and la.bordered_plan(s) is not None
    P = float(model.excitation.period)
    kw = dict(periodic_options(model.config, P), mean_start=False)
    te = np.linspace(0.0, 900.0, 16)
    own = per.solve_periodic_averaged(s, P, (0.0, 900.0), model.T_initial, te, save_heat_rates=False, **kw)
    assert own.stats.factorizations == own.stats.steps + own.stats.rejected  # a fresh factorisation per step
    monkeypatch.setattr(solvers, "bordered_plan", lambda system: None)  # reused SuperLU factors, the step hold
    reused = per.solve_periodic_averaged(s, P, (0.0, 900.0), model.T_initial, te, save_heat_rates=False, **kw)
    assert reused.stats.factorizations < reused.stats.steps
    for r in (own, reused):
        assert abs(r.ledger.residual) <= 1e-9
    # two step sequences of the same averaged network, each within its error tolerance (0.02 K a step)
    assert np.max(np.abs(own.T - reused.T)) < 0.1


def test_bordered_solve_with_sparse_couplings_equals_superlu(monkeypatch):
    monkeypatch.setattr(la, "BORDERED_MIN_N", 0)
    monkeypatch.setattr(la, "DENSE_COUPLINGS", 0)  # the long chain's blocks: sparse, of a fixed structure
    s = hub_network(200)
    Ad, A = _matrix(s)
    lin = LinearSolver()
    lin.factor_pattern(s, Ad)
    assert lin._border is not None and not isinstance(lin._border[3], np.ndarray)
    dense = LinearSolver(bordered_min_n=0)
    monkeypatch.setattr(la, "DENSE_COUPLINGS", 10**9)
    dense.factor_pattern(s, Ad)
    assert isinstance(dense._border[3], np.ndarray)
    b = np.random.default_rng(3).standard_normal(s.n) * 100.0
    xr = spla.splu(A, permc_spec="COLAMD").solve(b)
    for x in (lin.solve(b), dense.solve(b)):
        assert np.max(np.abs(x - xr)) <= 1e-9 * np.max(np.abs(xr))
