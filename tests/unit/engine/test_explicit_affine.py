"""The explicit solver's affine fast path (fixed coefficients) equals its general path."""

import numpy as np

import fvthermal as fv


def _net(callable_G: bool):
    net = fv.Network("chain")
    for i in range(6):
        net.add(fv.Solid(f"v{i}", C=500.0 + 100 * i))
    net.add(fv.Liquid("oil_a", mass0=0.2, c0=2000.0))
    net.add(fv.Liquid("oil_b", mass0=0.3, c0=2000.0))
    net.add(fv.Boundary("amb", 300.0))
    G = (lambda t, T: 2.0) if callable_G else 2.0
    for i in range(5):
        net.add(fv.Conduction(f"c{i}", f"v{i}", f"v{i + 1}", G=G))
    for i in range(6):
        net.add(fv.Convection(f"h{i}", f"v{i}", "amb", h=10.0, area=0.01))
    net.add(fv.Convection("oa", "oil_a", "v0", h=100.0, area=0.01))
    net.add(fv.Convection("ob", "oil_b", "v5", h=100.0, area=0.01))
    net.add(fv.Advection("flow", "oil_a", "oil_b", mdot=0.01))
    net.add(fv.Advection("back", "oil_b", "oil_a", mdot=0.01))
    net.add(fv.Source("q", "v0", Q=40.0))
    return net


def test_affine_fast_path_matches_general_path():
    t_eval = np.linspace(0, 200, 11)
    fast = fv.solve_explicit(_net(False), (0, 200), 310.0, dt=0.05, t_eval=t_eval)
    slow = fv.solve_explicit(_net(True), (0, 200), 310.0, dt=0.05, t_eval=t_eval)
    assert fast.stats.extra.get("path") == "affine" and slow.stats.extra.get("path") == "kernel"
    np.testing.assert_allclose(fast.T, slow.T, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.M, slow.M, rtol=1e-12)
    np.testing.assert_allclose(fast.Q, slow.Q, rtol=1e-9, atol=1e-9)
    assert abs(fast.ledger.residual) < 1e-12
    assert abs(fast.ledger.boundaries_J["amb"] - slow.ledger.boundaries_J["amb"]) < 1e-6 * abs(slow.ledger.boundaries_J["amb"])
