"""Regime-aware correlations (internal flow, disc) and the fraction of a run outside a validity range.

Oracles: the ``ht`` library's individual functions (Gnielinski, Baehr–Stephan,
Churchill–Chu) and hand arithmetic of the published formulas (docs/data.md §1.1 I10, §1.3).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ht import conv_free_immersed, conv_internal

import correlations as cr
from correlations import disc, internal


def _gnielinski_smooth(Re, Pr):
    f = (0.790 * math.log(Re) - 1.64) ** -2
    return conv_internal.turbulent_Gnielinski(Re, Pr, f)


@pytest.mark.parametrize("Pr", [0.7, 5.0, 100.0])
def test_internal_turbulent_branch_is_gnielinski_with_the_vdi_entry_factor(Pr):
    L, D = 0.5, 0.01
    for Re in (1.0e4, 3.0e4, 1.0e6):
        expect = _gnielinski_smooth(Re, Pr) * (1 + (D / L) ** (2 / 3))
        assert float(internal.nusselt_internal_regime(Re, Pr, L, D)) == pytest.approx(expect, rel=1e-12)


@pytest.mark.parametrize("Re", [50.0, 800.0, 2300.0])
def test_internal_laminar_branch_is_baehr_stephan_above_the_fully_developed_value(Re):
    Pr, L, D = 100.0, 0.3, 0.01
    bs = conv_internal.laminar_entry_Baehr_Stephan(Re, Pr, L, D)
    assert float(internal.nusselt_internal_regime(Re, Pr, L, D, Nu_fd=3.66)) == pytest.approx(max(3.66, bs), rel=1e-12)
    # a geometry whose fully developed Nu is larger keeps it
    assert float(internal.nusselt_internal_regime(Re, Pr, L, D, Nu_fd=1e3)) == 1e3


def test_internal_transition_is_the_linear_blend_and_continuous():
    Pr, L, D = 5.0, 0.5, 0.01
    lo = float(internal.nusselt_internal_regime(2300.0, Pr, L, D))
    hi = float(internal.nusselt_internal_regime(1.0e4, Pr, L, D))
    mid = float(internal.nusselt_internal_regime(0.5 * (2300.0 + 1.0e4), Pr, L, D))
    assert mid == pytest.approx(0.5 * (lo + hi), rel=1e-12)
    eps = 1e-6
    for Re in (2300.0, 1.0e4):
        a, b = internal.nusselt_internal_regime(np.array([Re * (1 - eps), Re * (1 + eps)]), Pr, L, D)
        assert abs(a - b) < 1e-3 * a
    Re = np.geomspace(1.0, 1.0e6, 400)
    Nu = internal.nusselt_internal_regime(Re, Pr, L, D)
    assert np.all(np.diff(Nu) >= -1e-12)  # monotone in Re


def test_internal_turning_point_keeps_the_floors():
    Pr, L, D = 100.0, 0.2, 0.01
    assert float(internal.nusselt_internal_regime(0.0, Pr, L, D, Nu_fd=5.4)) == 5.4
    Ra = 1.0e9
    free = conv_free_immersed.Nu_vertical_plate_Churchill(Pr, Ra / Pr) * D / L
    assert free > 5.4
    assert float(internal.nusselt_internal_regime(0.0, Pr, L, D, Nu_fd=5.4, Ra_L=Ra)) == pytest.approx(free, rel=1e-9)
    # a weak floor changes nothing
    assert float(internal.nusselt_internal_regime(0.0, Pr, L, D, Nu_fd=5.4, Ra_L=1.0)) == 5.4


def test_disc_low_re_branch_is_sibulkin_with_the_disc_velocity_gradient():
    Re, Pr, D, nu, k = 80.0, 100.0, 0.032, 5e-6, 0.13
    V = Re * nu / D
    a = 4 * V / (math.pi * D)  # potential flow on a disc facing a stream
    h = 0.763 * math.sqrt(a / nu) * Pr**0.4 * k  # Sibulkin, uniform over the face
    assert float(disc.nusselt_disc_stagnation_laminar(Re, Pr)) == pytest.approx(h * D / k, rel=1e-12)


def test_disc_regime_is_the_larger_branch():
    Re = np.array([20.0, 80.0, 1e4])
    for Pr in (0.7, 100.0):
        both = np.maximum(disc.nusselt_disc_stagnation_laminar(Re, Pr), disc.nusselt_disc_in_uniform_stream(Re, Pr, check=False))
        assert np.array_equal(disc.nusselt_disc_regime(Re, Pr), both)
    # in Sparrow-Geiger's own range and gas Pr the published correlation is what is used
    assert float(disc.nusselt_disc_regime(1e4, 0.7)) == float(disc.nusselt_disc_in_uniform_stream(1e4, 0.7))


def test_fraction_outside_validity_counts_samples_per_path():
    Re = np.array([[80.0, 2e4], [2000.0, 3e4], [1e4, 5e5], [5e4, 5e4]])
    f = cr.fraction_outside_validity("nusselt_turbulent_colburn", axis=0, Re=Re, Pr=1.0)
    assert f.tolist() == [0.5, 0.25]
    # a Pr outside counts too, in any sample
    f = cr.fraction_outside_validity("nusselt_turbulent_colburn", axis=0, Re=Re, Pr=np.array([[1.0], [1.0], [1.0], [50.0]]))
    assert f.tolist() == [0.75, 0.5]
    assert float(cr.fraction_outside_validity("nusselt_turbulent_colburn", Re=Re, Pr=1.0)) == 3 / 8


def test_fraction_outside_validity_weights_and_empty_ranges():
    Re = np.array([80.0, 2e4])
    assert float(cr.fraction_outside_validity("nusselt_turbulent_colburn", weights=[3.0, 1.0], Re=Re, Pr=1.0)) == 0.75
    assert float(cr.fraction_outside_validity("nusselt_fitted_power_law")) == 0.0
    assert float(cr.fraction_outside_validity("nusselt_disc_regime", Re=[5.0, 80.0, np.nan])) == pytest.approx(2 / 3)


def test_fraction_outside_validity_refuses_wrong_names():
    with pytest.raises(ValueError, match="no validity range"):
        cr.fraction_outside_validity("nusselt_nonexistent", Re=1.0)
    with pytest.raises(ValueError, match="missing \\['Pr'\\]"):
        cr.fraction_outside_validity("nusselt_turbulent_colburn", Re=1.0)
    with pytest.raises(ValueError, match="unknown \\['Ra'\\]"):
        cr.fraction_outside_validity("nusselt_disc_regime", Re=1.0, Ra=1.0)
    with pytest.raises(ValueError, match="weights"):
        cr.fraction_outside_validity("nusselt_disc_regime", weights=[0.0], Re=[1.0])


def test_horizontal_plate_fraction_uses_the_range_of_the_form_in_use():
    # one path facing down (the base), one facing up (the guide top), both hotter than the air at three samples
    Ra = np.array([[5e4, 5e4], [2e5, 2e5], [1e3, 1e3]])
    g = cr.horizontal_plate_groups(Ra, np.array([False, True]), True)
    f = cr.fraction_outside_validity("nusselt_horizontal_plate", axis=0, **g)
    # facing down and hotter: the stable McAdams form, Ra 1e5-1e10 -> 5e4 and 1e3 outside; facing up: 1e4-1e11 -> 1e3
    assert f.tolist() == [2 / 3, 1 / 3]
    # the same counts as the correlation's own warnings per form
    g7 = cr.horizontal_plate_groups(Ra, np.array([False, True]), True, lower_method="incropera7")
    assert cr.fraction_outside_validity("nusselt_horizontal_plate", axis=0, **g7).tolist() == [1 / 3, 1 / 3]
    with pytest.raises(ValueError, match="lower_method"):
        cr.horizontal_plate_groups(Ra, True, True, lower_method="vdi")
