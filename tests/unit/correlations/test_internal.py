"""Internal flow: tubes and annuli, against ht's individual functions and Incropera's tables.

The oracle is ``ht`` 1.2.0 (C. Bell), its individual functions only: the
dispatcher ``ht.conv_internal.Nu_conv_internal`` maps the names of the three
laminar-entry methods to the wrong functions (docs/data.md §1.1).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from ht import conv_internal as hci

from correlations.generic import nusselt_fitted_power_law
from correlations.internal import (
    friction_factor_smooth_petukhov,
    nusselt_laminar_annulus,
    nusselt_laminar_entry_baehr_stephan,
    nusselt_laminar_entry_hausen,
    nusselt_laminar_entry_sieder_tate,
    nusselt_laminar_tube_constant_heat_flux,
    nusselt_laminar_tube_constant_wall_temperature,
    nusselt_turbulent_colburn,
    nusselt_turbulent_dittus_boelter,
    nusselt_turbulent_gnielinski,
)

# Laminar grid: Re 1–2300, Pr from air to cold damper oil, short to long tubes.
RE_LAM = [1.0, 10.0, 100.0, 1000.0, 2300.0]
PR_ALL = [0.7, 5.0, 50.0, 500.0, 5000.0]
L_OVER_D = [1.0, 10.0, 100.0, 1000.0]
LAMINAR_GRID = list(itertools.product(RE_LAM, PR_ALL, L_OVER_D))

RE_TURB = [1.0e4, 3.0e4, 1.0e5, 1.0e6]
PR_TURB = [0.5, 0.7, 1.2, 3.0, 10.0, 100.0]
TURB_GRID = list(itertools.product(RE_TURB, PR_TURB))


def _grid(grid):
    cols = np.array(grid, dtype=float).T
    return [c for c in cols]


def test_fully_developed_constants_match_incropera_and_ht():
    # Incropera 6th ed. eqs. 8.53 and 8.55: 4.36 (uniform q'') and 3.66 (uniform T_s)
    assert nusselt_laminar_tube_constant_wall_temperature() == 3.66 == hci.laminar_T_const()
    assert nusselt_laminar_tube_constant_heat_flux() == pytest.approx(48 / 11, rel=1e-15)
    assert nusselt_laminar_tube_constant_heat_flux() == pytest.approx(hci.laminar_Q_const(), rel=1e-15)
    assert round(nusselt_laminar_tube_constant_heat_flux(), 2) == 4.36


def test_hausen_matches_ht_individual_function():
    Re, Pr, LD = _grid(LAMINAR_GRID)
    D = 0.032
    ours = nusselt_laminar_entry_hausen(Re, Pr, LD * D, D, check=False)
    ref = [hci.laminar_entry_thermal_Hausen(re, pr, ld * D, D) for re, pr, ld in LAMINAR_GRID]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


@pytest.mark.parametrize("mu_ratio", [0.5, 1.0, 3.0])
def test_sieder_tate_matches_ht_individual_function(mu_ratio):
    Re, Pr, LD = _grid(LAMINAR_GRID)
    D = 0.032
    ours = nusselt_laminar_entry_sieder_tate(Re, Pr, LD * D, D, mu_ratio, check=False)
    # ht takes the bulk and wall viscosities: mu/mu_w = mu_ratio
    ref = [
        hci.laminar_entry_Seider_Tate(re, pr, ld * D, D, mu=mu_ratio * 1e-3, mu_w=1e-3)
        for re, pr, ld in LAMINAR_GRID
    ]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_baehr_stephan_matches_ht_individual_function():
    Re, Pr, LD = _grid(LAMINAR_GRID)
    D = 0.032
    ours = nusselt_laminar_entry_baehr_stephan(Re, Pr, LD * D, D, check=False)
    ref = [hci.laminar_entry_Baehr_Stephan(re, pr, ld * D, D) for re, pr, ld in LAMINAR_GRID]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_laminar_entry_long_tube_limits():
    # Incropera: the entry correlations tend to the fully developed Nu_D = 3.66
    # as L/D -> infinity (Baehr–Stephan to its 3.657).
    assert nusselt_laminar_entry_hausen(10.0, 1.0, 1.0e3, 0.01) == pytest.approx(3.66, abs=1e-3)
    assert nusselt_laminar_entry_hausen(0.0, 100.0, 1.0, 0.01) == 3.66
    assert nusselt_laminar_entry_baehr_stephan(10.0, 1.0, 1.0e3, 0.01) == pytest.approx(3.657, abs=1e-3)
    # Re = 0 (the stroke's turning point) is the limit itself, finite, no warning
    assert nusselt_laminar_entry_baehr_stephan(0.0, 100.0, 1.0, 0.01) == pytest.approx(3.657, rel=1e-12)
    near = nusselt_laminar_entry_baehr_stephan(1e-9, 100.0, 1.0, 0.01)
    assert near == pytest.approx(3.657, rel=1e-6)


def test_laminar_entry_values_exceed_fully_developed_in_the_entry_region():
    # Reference damper bump chamber: D = 32 mm, L = 0.33 m, Re = 1000, Pr = 100
    # (docs/data.md §1.2: laminar, Pr 50–1000): a strong entry effect.
    args = (1000.0, 100.0, 0.33, 0.032)
    for f in (nusselt_laminar_entry_hausen, nusselt_laminar_entry_baehr_stephan):
        assert f(*args) > 10 * 3.66
    # Hausen (thermal entry only) < Baehr–Stephan (combined entry, the
    # developing velocity profile adds heat transfer)
    assert nusselt_laminar_entry_hausen(*args) < nusselt_laminar_entry_baehr_stephan(*args)


def test_colburn_matches_ht_and_the_fitted_power_law():
    Re, Pr = _grid(TURB_GRID)
    ours = nusselt_turbulent_colburn(Re, Pr, check=False)
    ref = [hci.turbulent_Colburn(re, pr) for re, pr in TURB_GRID]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)
    # Ramos et al. (2005) form Nu = C Re^m Pr^(1/3) with C = 0.023, m = 0.8
    np.testing.assert_allclose(nusselt_fitted_power_law(Re, Pr, C=0.023, m=0.8), ours, rtol=1e-14)


@pytest.mark.parametrize("heating", [True, False])
def test_dittus_boelter_matches_ht(heating):
    Re, Pr = _grid(TURB_GRID)
    ours = nusselt_turbulent_dittus_boelter(Re, Pr, heating, check=False)
    ref = [hci.turbulent_Dittus_Boelter(re, pr, heating=heating) for re, pr in TURB_GRID]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_dittus_boelter_heating_is_vectorised():
    out = nusselt_turbulent_dittus_boelter(1.0e5, 5.0, np.array([True, False]))
    assert out[0] == pytest.approx(0.023 * 1e5**0.8 * 5.0**0.4)
    assert out[1] == pytest.approx(0.023 * 1e5**0.8 * 5.0**0.3)


def test_gnielinski_matches_ht_with_the_smooth_tube_friction_factor():
    grid = list(itertools.product([3.0e3, 1.0e4, 1.0e5, 1.0e6, 5.0e6], [0.5, 0.7, 7.0, 50.0, 2000.0]))
    Re, Pr = _grid(grid)
    ours = nusselt_turbulent_gnielinski(Re, Pr)
    # docs/data.md §1.1 I8: f = (0.790 ln Re - 1.64)^-2 for smooth tubes
    ref = [hci.turbulent_Gnielinski(re, pr, (0.790 * np.log(re) - 1.64) ** -2) for re, pr in grid]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_gnielinski_with_given_friction_factor_reproduces_ht_example():
    # ht documentation: turbulent_Gnielinski(Re=1E5, Pr=1.2, fd=0.0185) = 254.62682749359632
    assert nusselt_turbulent_gnielinski(1e5, 1.2, friction_factor=0.0185) == pytest.approx(
        254.62682749359632, rel=1e-12
    )


def test_petukhov_friction_factor_against_colebrook_smooth():
    # The Petukhov fit agrees with the smooth-pipe Colebrook (Prandtl–Kármán)
    # friction factor within 5 % over its range (fluids.friction; the worst
    # point is Re = 3000, +4.7 %; within 0.5 % from Re = 1e5 up).
    from fluids.friction import Colebrook

    Re = np.array([3e3, 1e4, 1e5, 1e6, 5e6])
    ref = np.array([Colebrook(re, 0.0) for re in Re])
    np.testing.assert_allclose(friction_factor_smooth_petukhov(Re), ref, rtol=0.05)
    np.testing.assert_allclose(friction_factor_smooth_petukhov(Re[2:]), ref[2:], rtol=0.005)


# ------------------------------------------------------------------ annulus

# Incropera et al., 6th ed., Table 8.2 (docs/data.md §1.2 [S]).
TABLE_8_2 = [
    (0.05, 17.46, 4.06),
    (0.10, 11.56, 4.11),
    (0.25, 7.37, 4.23),
    (0.50, 5.74, 4.43),
    (1.00, 4.86, 4.86),
]


@pytest.mark.parametrize("ratio, nu_i, nu_o", TABLE_8_2)
def test_annulus_reproduces_incropera_table_8_2(ratio, nu_i, nu_o):
    assert nusselt_laminar_annulus(ratio, "inner") == nu_i
    assert nusselt_laminar_annulus(ratio, "outer") == nu_o


def test_annulus_outer_wall_at_zero_ratio_is_the_tube_value():
    assert nusselt_laminar_annulus(0.0, "outer") == 3.66


def test_annulus_interpolates_linearly_and_is_vectorised():
    ratios = np.array([0.075, 0.375, 0.75])
    inner = nusselt_laminar_annulus(ratios, "inner")
    outer = nusselt_laminar_annulus(ratios, "outer")
    np.testing.assert_allclose(inner, [(17.46 + 11.56) / 2, (7.37 + 5.74) / 2, (5.74 + 4.86) / 2])
    np.testing.assert_allclose(outer, [(4.06 + 4.11) / 2, (4.23 + 4.43) / 2, (4.43 + 4.86) / 2])
    # Nu_i falls, Nu_o rises with D_i/D_o; both meet at the parallel-plate 4.86
    fine = np.linspace(0.05, 1.0, 50)
    assert np.all(np.diff(nusselt_laminar_annulus(fine, "inner")) < 0)
    assert np.all(np.diff(nusselt_laminar_annulus(fine, "outer")) > 0)


def test_annulus_reference_damper_reserve_annulus():
    # docs/data.md §4.2: reserve annulus 35/46 mm, D_h = 11 mm. With
    # Nu ~ 4.5–5.1 and k_oil = 0.13, h = Nu k / D_h ~ 55–60 W/m²K, the order
    # of docs/data.md §1.2's "h_oil ≈ 60 W/m²K in the annulus".
    ratio = 35 / 46
    h_inner = nusselt_laminar_annulus(ratio, "inner") * 0.13 / 0.011
    h_outer = nusselt_laminar_annulus(ratio, "outer") * 0.13 / 0.011
    assert 50 < h_outer < h_inner < 65


def test_annulus_inner_below_table_warns_and_holds_end_value():
    from correlations.exceptions import CorrelationRangeWarning

    with pytest.warns(CorrelationRangeWarning, match="diameter_ratio"):
        assert nusselt_laminar_annulus(0.01, "inner") == 17.46
