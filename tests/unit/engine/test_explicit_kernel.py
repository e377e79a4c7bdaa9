"""The explicit Euler kernel (issue 13): equal to the reference loop on every feature it folds into its one product,
exact stream masses, the stability limit at every step (also from a stream and at the exact limit), named errors."""

import numpy as np
import pytest

import fvthermal as fv

W4 = 2 * np.pi * 4.0


def every_feature(partial_last_step=False):
    """Solids, liquids (c1 != 0), a gas with a moving piston, radiation, a time-varying boundary, a scalar callable,
    one stream that carries its moved mass and one that does not, sources from a group."""
    g = fv.SignalGroup("s", lambda t, T: np.array([5.0 + 2.0 * np.sin(W4 * t), 0.01 * np.cos(W4 * t), 30.0 * (1 + np.sin(W4 * t) ** 2),
                                                   0.004 * (1.0 + 0.5 * np.sin(3.0 * t)), 1e-4 * (1 + 0.1 * np.sin(W4 * t)),
                                                   1e-5 * W4 * np.cos(W4 * t), 0.02 + 1e-4 * (T[0] - 300.0)]), 7)
    gm = fv.SignalGroup("m", lambda t, T: np.array([0.01 / W4 * np.sin(W4 * t)]), 1)
    net = fv.Network("every feature")
    net.extend([fv.Solid("s", C=200.0), fv.Solid("s2", C=80.0),
                fv.Liquid("l1", mass0=0.2, c0=1900.0, c1=3.0), fv.Liquid("l2", mass0=0.3, c0=1900.0, c1=3.0),
                fv.Liquid("l3", mass0=0.25, c0=1900.0, c1=3.0),
                fv.Gas("gas", mass=1e-3, cv=743.0, R=296.8, volume=g[4], volume_rate=g[5]),
                fv.Boundary("amb", T=lambda t: 300.0 + 5.0 * np.sin(0.5 * t)), fv.Boundary("road", T=290.0),
                fv.Conduction("k", "s", "amb", G=2.0), fv.Conduction("k2", "s2", "road", G=lambda t, T: 1.0 + 0.5 * np.cos(t)),
                fv.Conduction("ss", "s", "s2", G=g[6]),
                fv.Convection("h", "l1", "s", h=g[0], area=0.5), fv.Convection("h3", "l3", "s2", h=40.0, area=g[3]),
                fv.Radiation("r", "s", "amb", area=0.05, exchange_factor=0.8),
                fv.Advection("a", "l1", "l2", mdot=g[1], transferred=gm[0]),
                fv.Advection("b", "l2", "l3", mdot=g[1]), fv.Advection("b_back", "l3", "l2", mdot=g[1]),
                fv.Conduction("lg", "l2", "gas", G=0.5), fv.Conduction("ga", "gas", "amb", G=0.1),
                fv.Source("q", "l1", Q=g[2]), fv.Source("q2", "s2", Q=3.0)])
    return net


@pytest.mark.parametrize("end", [20.0, 20.004])  # a whole number of steps, and a short last step
def test_kernel_equals_the_reference_loop_on_every_feature(end):
    t_eval = np.linspace(0.0, end, 9)
    a = fv.solve_explicit(every_feature(), (0.0, end), 310.0, 0.01, t_eval)
    b = fv.solve_explicit(every_feature(), (0.0, end), 310.0, 0.01, t_eval, _path="reference")
    assert a.stats.extra["path"] == "kernel" and a.stats.steps == b.stats.steps
    np.testing.assert_allclose(a.T, b.T, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.M, b.M, rtol=1e-13)
    np.testing.assert_allclose(a.Q, b.Q, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(a.source_Q, b.source_Q, rtol=1e-12)
    for part in ("sources_J", "boundaries_J", "stored_by_volume_J"):
        x, y = getattr(a.ledger, part), getattr(b.ledger, part)
        assert x.keys() == y.keys()
        for k in x:
            assert x[k] == pytest.approx(y[k], rel=1e-9, abs=1e-9), (part, k)
    assert abs(a.ledger.residual) < 1e-12


def test_kernel_moves_exactly_the_transferred_mass_at_an_aliasing_step():
    """dt = 0.0549 s against a 4 Hz stroke: the sampled flow aliases, the moved mass m(t) - m(0) does not."""
    dt = 0.0549
    t_eval = dt * np.arange(0, 201, 20)
    sol = fv.solve_explicit(every_feature(), (0.0, t_eval[-1]), 310.0, dt, t_eval)
    moved = 0.01 / W4 * np.sin(W4 * t_eval)
    np.testing.assert_allclose(sol.M[:, sol.names.index("l1")], 0.2 - moved, rtol=0, atol=1e-15)
    # the other streams (b there and back) move no net mass: l2 gains exactly what l1 lost
    np.testing.assert_allclose(sol.M[:, sol.names.index("l2")] + sol.M[:, sol.names.index("l3")], 0.55 + moved, rtol=0, atol=1e-15)


def stream_network(jump_t=1.0, after=1.0):
    """A small liquid (C = 20 J/K) exchanged with a big one by a stream whose flow jumps from 1e-3 to ``after`` kg/s."""
    g = fv.SignalGroup("flow", lambda t, T: np.array([1e-3 if t < jump_t else after]), 1)
    net = fv.Network("stream")
    net.extend([fv.Liquid("small", mass0=0.01, c0=2000.0), fv.Liquid("big", mass0=10.0, c0=2000.0),
                fv.Boundary("amb", T=300.0), fv.Conduction("k", "big", "amb", G=1.0),
                fv.Advection("out", "small", "big", mdot=g[0]), fv.Advection("back", "big", "small", mdot=g[0])])
    return net


def test_a_step_made_unstable_by_a_stream_is_refused_naming_the_volume():
    """After the jump |d(dE/dt)/dT| of 'small' is mdot c0 = 2000 W/K: the limit M c0 / 2000 = 0.01 s."""
    with pytest.raises(fv.StabilityError, match=r"stability limit 0\.01 s set by volume 'small' at t = 1 s"):
        fv.solve_explicit(stream_network(), (0.0, 3.0), 320.0, 0.05)
    sol = fv.solve_explicit(stream_network(after=0.1), (0.0, 3.0), 320.0, 0.05)  # 0.1 s limit: accepted
    assert np.all(np.isfinite(sol.T))


@pytest.mark.parametrize("factor,refused", [(1.0 + 1e-9, True), (1.0 - 1e-9, False)])
def test_kernel_refuses_exactly_beyond_the_limit_of_explicit_stable_step(factor, refused):
    """The cheap check (capacities from the inverse of u(T)) decides like the exact limit, even a hair either side."""
    g = fv.SignalGroup("h", lambda t, T: np.array([50.0 + 0.0 * t]), 1)
    net = fv.Network("limit")
    net.extend([fv.Liquid("oil", mass0=0.05, c0=1900.0, c1=3.0), fv.Solid("wall", C=300.0), fv.Boundary("amb", T=300.0),
                fv.Convection("h", "oil", "wall", h=g[0], area=0.2), fv.Conduction("k", "wall", "amb", G=0.5)])
    system = net.compile()
    lim, who = fv.explicit_stable_step(system, 0.0, np.array([300.0, 300.0]))  # at rest at 300 K: the limit stays
    assert who == "oil"
    run = lambda: fv.solve_explicit(system, (0.0, 5 * lim), 300.0, factor * lim, [0.0, 5 * lim])  # noqa: E731
    if refused:
        with pytest.raises(fv.StabilityError, match=r"volume 'oil' at t = 0 s \(step 0\)"):
            run()
    else:
        assert np.all(np.isfinite(run().T))


@pytest.mark.parametrize("value,message", [
    (-1.0, r"convection path 'h': h = -1\.0, allowed: finite and >= 0"),
    (np.nan, r"convection path 'h': h = nan, allowed: finite and >= 0"),
])
def test_kernel_names_the_path_of_a_bad_coefficient(value, message):
    g = fv.SignalGroup("h", lambda t, T: np.array([50.0 if t < 0.5 else value, 1e-3]), 2)
    net = fv.Network("bad")
    net.extend([fv.Liquid("l1", mass0=0.1, c0=1900.0), fv.Liquid("l2", mass0=0.1, c0=1900.0), fv.Solid("wall", C=300.0),
                fv.Boundary("amb", T=300.0), fv.Convection("h", "l1", "wall", h=g[0], area=0.01),
                fv.Conduction("k", "wall", "amb", G=0.5), fv.Conduction("kl", "l2", "wall", G=0.5),
                fv.Advection("a", "l1", "l2", mdot=g[1]), fv.Advection("b", "l2", "l1", mdot=g[1])])
    with pytest.raises(fv.SolverError, match=message):
        fv.solve_explicit(net, (0.0, 2.0), 320.0, 0.01)


def test_kernel_names_a_non_finite_stream_flow():
    g = fv.SignalGroup("m", lambda t, T: np.array([1e-3 if t < 0.5 else np.inf]), 1)
    net = fv.Network("bad flow")
    net.extend([fv.Liquid("l1", mass0=0.1, c0=1900.0), fv.Liquid("l2", mass0=0.1, c0=1900.0), fv.Boundary("amb", T=300.0),
                fv.Conduction("k1", "l1", "amb", G=0.5), fv.Conduction("k2", "l2", "amb", G=0.5),
                fv.Advection("a", "l1", "l2", mdot=g[0]), fv.Advection("b", "l2", "l1", mdot=g[0])])
    with pytest.raises(fv.SolverError, match=r"advection path 'a': mdot = inf, allowed: finite"):
        fv.solve_explicit(net, (0.0, 2.0), 320.0, 0.01)


def test_kernel_equals_the_reference_loop_on_a_network_too_big_for_a_dense_map():
    """300 solids in a chain, h(t) from a group: W is sparse there; same result as the reference loop."""
    n = 300
    g = fv.SignalGroup("h", lambda t, T: np.full(n, 10.0 * (1.5 + np.sin(t))), n)
    net = fv.Network("chain")
    net.add(fv.Boundary("amb", T=300.0))
    for i in range(n):
        net.add(fv.Solid(f"s{i}", C=50.0 + i))
        net.add(fv.Convection(f"c{i}", f"s{i}", "amb", h=g[i], area=0.01))
        if i:
            net.add(fv.Conduction(f"k{i}", f"s{i - 1}", f"s{i}", G=2.0))
    net.add(fv.Source("q", "s0", Q=20.0))
    system = net.compile()
    from fvthermal.explicit_kernel import _Plan

    assert not _Plan(system, 0.1).dense
    a = fv.solve_explicit(system, (0.0, 30.0), 320.0, 0.1, [0.0, 15.0, 30.0])
    b = fv.solve_explicit(system, (0.0, 30.0), 320.0, 0.1, [0.0, 15.0, 30.0], _path="reference")
    np.testing.assert_allclose(a.T, b.T, rtol=0, atol=1e-10)
    assert a.ledger.boundaries_J["amb"] == pytest.approx(b.ledger.boundaries_J["amb"], rel=1e-10)


def test_kernel_names_a_volume_whose_energy_has_no_temperature_like_the_reference_loop():
    """A liquid drained of energy below the root of its quadratic u(T) (c = c0 + c1 (T - Tr) would turn negative):
    the kernel's discriminant test names the volume, with the reference loop's message."""
    g = fv.SignalGroup("sink", lambda t, T: np.array([-2e7, 1.0]), 2)
    net = fv.Network("drained")
    net.extend([fv.Liquid("l0", mass0=0.1, c0=1900.0, c1=3.0), fv.Solid("s0", C=100.0),
                fv.Source("q0", "l0", Q=g[0]), fv.Convection("p", "l0", "s0", h=g[1], area=0.01)])
    msgs = []
    for path in ("kernel", "reference"):
        with pytest.raises(fv.SolverError, match=r"volume 'l0': energy -[0-9.]+ J below the range of its u\(T\)") as exc:
            fv.solve_explicit(net, (0.0, 1.0), 300.0, 0.01, [0.0, 1.0], _path=path)
        msgs.append(str(exc.value))
    assert msgs[0] == msgs[1]
