"""Dimensionless groups: definitions, Incropera examples, and fluids.core as a cross-check."""

from __future__ import annotations

import numpy as np
import pytest
from fluids import core

from correlations.dimensionless import STANDARD_GRAVITY, grashof, nusselt_to_h, prandtl, rayleigh, reynolds


def test_reynolds_incropera_example_7_4():
    # Incropera et al., 6th ed., Example 7.4: V = 10 m/s, D = 12.7 mm, nu = 20.92e-6 -> Re_D = 6071
    assert round(reynolds(10.0, 0.0127, 20.92e-6)) == 6071


def test_reynolds_drops_the_sign_of_the_velocity():
    # the stroke velocity xdot is signed; Re uses |xdot|
    np.testing.assert_array_equal(reynolds([-0.5, 0.5], 0.032, 5e-6), [3200.0, 3200.0])


def test_groups_match_fluids_core():
    assert reynolds(2.0, 0.05, 1.5e-5) == pytest.approx(core.Reynolds(V=2.0, D=0.05, nu=1.5e-5), rel=1e-14)
    assert prandtl(1006.4, 1.854e-5, 0.02638) == pytest.approx(core.Prandtl(Cp=1006.4, mu=1.854e-5, k=0.02638), rel=1e-14)
    # fluids' Grashof takes two temperatures; g = 9.80665 there too
    gr = core.Grashof(L=0.38, beta=1 / 325.65, T1=353.15, T2=298.15, nu=1.8127e-5)
    assert grashof(1 / 325.65, 353.15 - 298.15, 0.38, 1.8127e-5) == pytest.approx(gr, rel=1e-12)
    assert rayleigh(2.77e8, 0.702) == pytest.approx(core.Rayleigh(Pr=0.702, Gr=2.77e8), rel=1e-14)
    assert nusselt_to_h(82.3, 0.0282, 0.38) == pytest.approx(82.3 * 0.0282 / 0.38)


def test_grashof_uses_the_magnitude_of_dT_and_standard_gravity():
    assert STANDARD_GRAVITY == 9.80665
    assert grashof(1 / 300, -10.0, 0.1, 1.6e-5) == grashof(1 / 300, 10.0, 0.1, 1.6e-5)
    assert grashof(1 / 300, 10.0, 0.1, 1.6e-5, g=2 * 9.80665) == pytest.approx(2 * grashof(1 / 300, 10.0, 0.1, 1.6e-5))


def test_reference_damper_grashof_physics_data():
    # docs/data.md §1.6 [C]: Gr = 2.7e8 for the reserve tube in still air
    assert grashof(1 / 325.65, 55.0, 0.38, 18.13e-6) == pytest.approx(2.7e8, rel=0.03)


def test_groups_broadcast():
    out = reynolds(np.array([[0.1], [1.0]]), np.array([0.01, 0.02, 0.05]), 1e-5)
    assert out.shape == (2, 3) and out.dtype == np.float64
    assert isinstance(prandtl(1000.0, 1e-3, 0.6), float)


@pytest.mark.parametrize(
    "func, kwargs, param",
    [
        (reynolds, dict(v=1.0, L=-0.1, nu=1e-5), "L"),
        (reynolds, dict(v=np.nan, L=0.1, nu=1e-5), "v"),
        (prandtl, dict(cp=1000.0, mu=0.0, k=0.6), "mu"),
        (grashof, dict(beta=-1e-3, dT=1.0, L=0.1, nu=1e-5), "beta"),
        (grashof, dict(beta=1e-3, dT=1.0, L=0.1, nu=1e-5, g=0.0), "g"),
        (rayleigh, dict(Gr=-1.0, Pr=0.7), "Gr"),
        (nusselt_to_h, dict(Nu=10.0, k=0.03, L=np.inf), "L"),
    ],
)
def test_bad_input_raises(func, kwargs, param):
    with pytest.raises(ValueError, match=f"{func.__name__}: {param} = "):
        func(**kwargs)
    with np.errstate(all="ignore"):
        func(**kwargs, check=False)
