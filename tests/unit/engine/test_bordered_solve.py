"""The bordered (Schur-complement) banded solve (fvthermal.linalg.BorderedPlan) equals SuperLU to round-off.

A refined rod's Jacobian is a chain plus a few volumes coupled to every segment (issue 24). On such a network
(two chains, three hubs touching every segment, a small part between the chains, an advection loop so the matrix
is not symmetric) and on the reference damper refined to 400 rod segments:

* the plan sets apart only the few coupled volumes and leaves a tridiagonal rest;
* the solve of ``(C - h J) x = b`` agrees with ``splu`` to round-off and its residual is at round-off;
* an implicit run through it equals the run through ``splu`` (the bordered path switched off) to round-off.
"""

import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

import fvthermal as fv
import fvthermal.linalg as la
from fvthermal.linalg import LinearSolver, bordered_plan


def hub_network(n=300):
    net = fv.Network("two chains and three hubs")
    for c in "ab":
        for i in range(n):
            net.add(fv.Solid(f"{c}{i}", C=50.0 + i % 7))
        for i in range(n - 1):
            net.add(fv.Conduction(f"k{c}{i}", f"{c}{i}", f"{c}{i + 1}", G=2.0))
    for h in ("h1", "h2", "h3"):
        net.add(fv.Liquid(h, mass0=2.0, c0=1800.0))
    net.add(fv.Solid("core", C=400.0))
    net.add(fv.Solid("cap", C=30.0))
    net.add(fv.Boundary("amb", 293.15))
    for a, b in (("h1", "h2"), ("h2", "h3"), ("h3", "h1")):  # a loop: constant masses, a matrix not symmetric
        net.add(fv.Advection(f"{a}-{b}", a, b, mdot=0.01))
    net.add(fv.Conduction("h3-core", "h3", "core", G=0.5))
    for c in "ab":
        for i in range(n):
            net.add(fv.Convection(f"c{c}{i}", f"{c}{i}", "h1" if c == "a" else "h2", h=300.0, area=1e-3))
            net.add(fv.Conduction(f"r{c}{i}", f"{c}{i}", "core", G=0.05))
    net.add(fv.Conduction("cap-a", "cap", "a0", G=1.0))
    net.add(fv.Conduction("cap-b", "cap", f"b{n - 1}", G=1.0))
    net.add(fv.Convection("cap-amb", "cap", "amb", h=10.0, area=0.01))
    net.add(fv.Source("heater", "a5", Q=50.0))
    return net.compile()


def _matrix(s, h=30.0):
    T = np.full(s.n, 320.0)
    c = s.coefficients(0.0, T)
    Tx = s.extended(0.0, T)
    Ad = -h * s.jacobian_data(c, Tx)
    Ad[s._j_diagpos] += s.M0 * s.specific_heat(T)
    return Ad, sps.csc_matrix((Ad, s._pat_indices, s._pat_indptr), shape=(s.n, s.n))


@pytest.fixture(scope="module")
def damper_system():
    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model

    return build_model(load_config().with_overrides(**{"subdivision.rod": 400})).compile()


@pytest.fixture(autouse=True)
def _bordered_at_any_size(monkeypatch):
    monkeypatch.setattr(la, "BORDERED_MIN_N", 0)  # small networks here; the default uses it from 2000 volumes


@pytest.mark.parametrize("which", ["hubs", "damper"])
def test_bordered_solve_equals_superlu(which, damper_system):
    s = hub_network() if which == "hubs" else damper_system
    plan = bordered_plan(s)
    assert plan is not None and plan.kl == plan.ku == 1 and 3 <= plan.k <= 32
    assert s.band[0] + s.band[1] > 8  # not banded as numbered: the plain band path does not apply
    if which == "damper":  # border volumes without a coupling to the chain: B W = E is solved for the others only
        assert 0 < len(plan.cEnz) < plan.k
    Ad, A = _matrix(s)
    if which == "hubs":
        assert abs(A - A.T).max() > 0  # advection: not symmetric
    lin = LinearSolver()
    lin.factor_pattern(s, Ad)
    assert lin._border is not None
    rng = np.random.default_rng(1)
    for _ in range(3):
        b = rng.standard_normal(s.n) * 100.0
        x = lin.solve(b)
        xr = spla.splu(A, permc_spec="COLAMD").solve(b)
        scale = np.max(np.abs(xr))
        assert np.max(np.abs(x - xr)) <= 1e-9 * scale
        assert np.max(np.abs(A @ x - b)) <= 1e-11 * np.max(np.abs(A).sum(axis=1)) * scale


def test_implicit_run_through_the_border_equals_superlu(monkeypatch):
    s = hub_network(120)
    te = np.linspace(0.0, 600.0, 7)
    bordered = fv.solve_implicit(s, (0.0, 600.0), 300.0, 20.0, te, method="bdf2")
    monkeypatch.setattr(la, "bordered_plan", lambda system, **kw: None)
    plain = fv.solve_implicit(s, (0.0, 600.0), 300.0, 20.0, te, method="bdf2")
    assert np.max(np.abs(bordered.T - plain.T)) < 1e-9
    assert bordered.ledger.residual < 1e-9
