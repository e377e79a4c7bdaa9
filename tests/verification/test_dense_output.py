"""Output times between implicit steps (issue 20): the state there is a step of the method itself, not an interpolant.

A heated 50-volume rod from rest, stepped far coarser than its fast modes (ESDIRK4 at dt = 600 s, BDF2 and backward
Euler at dt = 60 s) with output times inside the steps:

* the output at t = 100 s equals, to round-off, the end state of the same method run to t = 100 s (the trajectory is
  the same; only the last step is cut there): the output is what the method computes, to its own order;
* the error there against a tight reference is no larger than the method's error at the ends of the step that holds
  it (a cubic Hermite interpolant was 186 K off where the step ends are within 24 K; linear interpolation 24 K);
* the step ends, and so every output on the step grid, are unchanged by the output times asked for.
"""

import numpy as np
import pytest

import fvthermal as fv
from tests.verification.test_esdirk import _rod

T_END = 1200.0


@pytest.fixture(scope="module")
def rod():
    return _rod(50, q=50.0).compile()


@pytest.fixture(scope="module")
def reference(rod):
    te = np.array([0.0, 60.0, 100.0, 120.0, 600.0, 1200.0])
    return te, fv.solve_implicit(rod, (0.0, T_END), 293.15, 2.0, te, method="esdirk4").T


@pytest.mark.parametrize("method,dt", [("esdirk4", 600.0), ("bdf2", 60.0), ("backward_euler", 60.0)])
def test_output_inside_a_step_is_the_methods_own_state(rod, method, dt):
    te = np.array([0.0, 100.0, 600.0, 1200.0])
    full = fv.solve_implicit(rod, (0.0, T_END), 293.15, dt, te, method=method)
    cut = fv.solve_implicit(rod, (0.0, 100.0), 293.15, dt, [0.0, 100.0], method=method)
    assert np.max(np.abs(full.T[1] - cut.T[-1])) < 1e-9 * 300.0
    assert full.ledger.residual < 1e-9
    # the trajectory does not depend on the output times: the step ends are the same with or without t = 100 s
    grid = fv.solve_implicit(rod, (0.0, T_END), 293.15, dt, [0.0, 600.0, 1200.0], method=method)
    assert np.array_equal(full.T[[0, 2, 3]], grid.T)


@pytest.mark.parametrize("method,dt,ends", [("esdirk4", 600.0, (0, 4)), ("bdf2", 60.0, (1, 3))])
def test_output_error_bounded_by_the_step_ends(rod, reference, method, dt, ends):
    te, ref = reference
    sol = fv.solve_implicit(rod, (0.0, T_END), 293.15, dt, te, method=method)
    err = np.max(np.abs(sol.T - ref), axis=1)
    assert err[2] <= max(err[ends[0]], err[ends[1]]) + 1e-6, err
