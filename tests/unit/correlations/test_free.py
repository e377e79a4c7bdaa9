"""Free convection: Incropera examples, ht's individual functions, physics-data's reference damper."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from ht import conv_free_immersed as hcf

from correlations.dimensionless import grashof, nusselt_to_h, rayleigh
from correlations.exceptions import CorrelationRangeWarning
from correlations.free import (
    POPIEL_CHURCHILL_RA_FLOOR,
    nusselt_horizontal_plate,
    nusselt_horizontal_plate_lower_hot,
    nusselt_horizontal_plate_upper_hot,
    nusselt_vertical_cylinder_mcadams,
    nusselt_vertical_cylinder_popiel_churchill,
    nusselt_vertical_plate_churchill_chu,
    nusselt_vertical_plate_churchill_chu_laminar,
)
from correlations.properties import (
    air_conductivity,
    air_expansion_coefficient,
    air_kinematic_viscosity,
    air_prandtl,
)
from correlations.radiation import radiation_coefficient_linearized

# ------------------------------------------------------------------ vertical plate


def test_churchill_chu_matches_ht_over_a_grid():
    grid = list(itertools.product([0.1, 1e3, 1e6, 1e9, 1e12], [0.01, 0.7, 7.0, 100.0, 1e4]))
    Ra, Pr = np.array(grid).T
    ref = [hcf.Nu_vertical_plate_Churchill(pr, ra / pr) for ra, pr in grid]
    np.testing.assert_allclose(nusselt_vertical_plate_churchill_chu(Ra, Pr), ref, rtol=1e-12)


def test_incropera_example_9_2_firescreen():
    """Incropera et al., 6th ed., Example 9.2: 0.71 m high firescreen, T_s = 232 °C, T_inf = 23 °C.

    Air at T_f = 400 K: nu = 26.41e-6, alpha = 38.3e-6 m²/s, k = 0.0338 W/m K,
    Pr = 0.690; published Ra_L = 1.813e9, Nu_L = 147, h = 7.0 W/m²K.
    """
    Ra = 9.8 * (1 / 400) * (232 - 23) * 0.71**3 / (26.41e-6 * 38.3e-6)
    assert Ra == pytest.approx(1.813e9, rel=1e-3)
    Nu = nusselt_vertical_plate_churchill_chu(Ra, 0.690)
    assert round(Nu) == 147
    assert round(nusselt_to_h(Nu, 0.0338, 0.71), 1) == 7.0


def test_churchill_chu_laminar_form_incropera_example_9_3_sides():
    """Incropera et al., 6th ed., Example 9.3: duct sides H = 0.3 m, 45 °C in air at 15 °C.

    T_f = 303 K: nu = 16.2e-6, alpha = 22.9e-6, k = 0.0265; Ra_L = 7.06e7 (laminar
    form, eq. 9.27), published h_s = 4.2 W/m²K.
    """
    Ra = 9.8 * (1 / 303) * 30 * 0.3**3 / (16.2e-6 * 22.9e-6)
    assert Ra == pytest.approx(7.06e7, rel=2e-3)
    h = nusselt_to_h(nusselt_vertical_plate_churchill_chu_laminar(Ra, 0.71), 0.0265, 0.3)
    assert round(h, 1) == 4.2


def test_churchill_chu_laminar_form_close_to_all_ra_form():
    # A sanity check: the laminar form (a refinement for Ra <= 1e9) agrees with
    # the all-Ra form within 10 % up to Ra = 1e7; above, the all-Ra form bends
    # towards its turbulent Ra^(1/3) asymptote (25 % higher at 1e9).
    Ra = np.geomspace(1e2, 1e7, 30)
    for Pr in (0.7, 7.0, 100.0):
        ratio = nusselt_vertical_plate_churchill_chu_laminar(Ra, Pr) / nusselt_vertical_plate_churchill_chu(Ra, Pr)
        assert np.all(np.abs(ratio - 1) < 0.1)


# ------------------------------------------------------------------ vertical cylinder


def test_popiel_churchill_matches_ht_over_its_range():
    grid = list(
        itertools.product([1e4, 1e6, 1e8, 1e9], [0.01, 0.7, 7.0, 100.0], [(0.38, 0.051), (1.0, 0.02), (0.1, 0.1)])
    )
    Ra = np.array([g[0] for g in grid])
    Pr = np.array([g[1] for g in grid])
    L = np.array([g[2][0] for g in grid])
    D = np.array([g[2][1] for g in grid])
    ref = [hcf.Nu_vertical_cylinder_Popiel_Churchill(pr, ra / pr, l_, d_) for ra, pr, (l_, d_) in grid]
    np.testing.assert_allclose(nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D), ref, rtol=1e-12)


def test_popiel_churchill_reproduces_ht_documentation_example():
    # ht: Nu_vertical_cylinder_Popiel_Churchill(0.7, 1E10, 2.5, 1) = 228.89790055149896
    Nu = nusselt_vertical_cylinder_popiel_churchill(0.7e10, 0.7, 2.5, 1.0, check=False)
    assert Nu == pytest.approx(228.89790055149896, rel=1e-12)


def test_popiel_churchill_below_its_range_is_finite_and_continuous():
    # dT = 0 (the initial state T = T_amb) gives Ra = 0: finite, no division by zero
    at_zero = nusselt_vertical_cylinder_popiel_churchill(0.0, 0.7, 0.38, 0.051, check=False)
    assert np.isfinite(at_zero) and at_zero > 0
    # continuous at the floor, equal to ht just above it
    lo = nusselt_vertical_cylinder_popiel_churchill(POPIEL_CHURCHILL_RA_FLOOR * (1 - 1e-9), 0.7, 0.38, 0.051, check=False)
    hi = nusselt_vertical_cylinder_popiel_churchill(POPIEL_CHURCHILL_RA_FLOOR, 0.7, 0.38, 0.051)
    assert lo == pytest.approx(hi, rel=1e-8)
    # below the floor the thin-cylinder factor is frozen; the plate part still falls
    Ra = np.array([0.0, 1e2, 1e3, 1e4])
    Nu = nusselt_vertical_cylinder_popiel_churchill(Ra, 0.7, 0.38, 0.051, check=False)
    assert np.all(np.diff(Nu) > 0)
    factor = Nu / nusselt_vertical_plate_churchill_chu(Ra, 0.7, check=False)
    np.testing.assert_allclose(factor, factor[-1], rtol=1e-12)


def test_popiel_churchill_tends_to_the_plate_for_thick_cylinders():
    Ra, Pr = 1e9, 0.7
    plate = nusselt_vertical_plate_churchill_chu(Ra, Pr)
    thick = nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, 0.1, 10.0)
    assert thick == pytest.approx(plate, rel=0.01)
    thin = nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, 1.0, 0.02)
    assert thin > 1.3 * plate


def test_mcadams_vertical_cylinder_matches_ht():
    Ra = np.array([1e4, 1e6, 0.999e9, 1.0000001e9, 1e10, 1e12])  # not on the switch itself
    ref = [hcf.Nu_vertical_cylinder_McAdams_Weiss_Saunders(0.7, ra / 0.7) for ra in Ra]
    np.testing.assert_allclose(nusselt_vertical_cylinder_mcadams(Ra), ref, rtol=1e-12)


class TestReferenceDamperStillAir:
    """docs/data.md §1.6 [C]: reserve tube T_s = 80 °C, T_inf = 25 °C, L = 0.38 m, D = 51 mm.

    Published (computed with ht 1.2.0 and CoolProp): Gr = 2.7e8, the thin-
    cylinder criterion D/L = 0.134 < 35/Gr^(1/4) = 0.272 NOT met; h = 6.1
    (Popiel–Churchill), 5.5 (Churchill–Chu plate), 5.2 (McAdams) W/m²K;
    radiation 7.1 W/m²K at ε = 0.9, 0.6 at ε = 0.08.
    """

    T_s, T_inf, L, D = 353.15, 298.15, 0.38, 0.051
    T_f = (353.15 + 298.15) / 2

    def groups(self):
        Tf = self.T_f
        Gr = grashof(air_expansion_coefficient(Tf), self.T_s - self.T_inf, self.L, air_kinematic_viscosity(Tf))
        Pr = air_prandtl(Tf)
        return Gr, Pr, rayleigh(Gr, Pr), air_conductivity(Tf)

    def test_grashof_and_thin_cylinder_criterion(self):
        Gr, *_ = self.groups()
        assert Gr == pytest.approx(2.7e8, rel=0.03)  # 2.77e8, quoted to 2 digits
        assert round(self.D / self.L, 3) == 0.134
        assert 35 / Gr**0.25 == pytest.approx(0.272, abs=1e-3)  # 0.2714 from Gr = 2.77e8
        assert self.D / self.L < 35 / Gr**0.25

    def test_h_popiel_churchill_6_1(self):
        Gr, Pr, Ra, k = self.groups()
        h = nusselt_to_h(nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, self.L, self.D), k, self.L)
        assert round(h, 1) == 6.1

    def test_h_churchill_chu_plate_5_5(self):
        Gr, Pr, Ra, k = self.groups()
        h = nusselt_to_h(nusselt_vertical_plate_churchill_chu(Ra, Pr), k, self.L)
        assert round(h, 1) == 5.5

    def test_h_mcadams_5_2(self):
        Gr, Pr, Ra, k = self.groups()
        assert round(nusselt_to_h(nusselt_vertical_cylinder_mcadams(Ra), k, self.L), 1) == 5.2

    def test_radiation_7_1_and_0_6(self):
        h_r = radiation_coefficient_linearized(self.T_s, self.T_inf, np.array([0.9, 0.08]))
        assert round(h_r[0], 1) == 7.1
        assert round(h_r[1], 1) == 0.6


# ------------------------------------------------------------------ horizontal plates


def test_horizontal_plate_upper_matches_ht_mcadams():
    Ra = np.array([1e4, 1e6, 0.999e7, 1.0000001e7, 1e9, 1e11])  # not on the switch itself
    ref = [hcf.Nu_horizontal_plate_McAdams(0.7, ra / 0.7, buoyancy=True) for ra in Ra]
    np.testing.assert_allclose(nusselt_horizontal_plate_upper_hot(Ra), ref, rtol=1e-12)


def test_horizontal_plate_lower_mcadams_matches_ht_in_its_range():
    # ht (buoyancy=False) switches to 0.15 Ra^(1/3) above 1e10, not textbook
    # (docs/data.md §1.4); within 1e5–1e10 both are 0.27 Ra^(1/4)
    Ra = np.array([1e5, 1e7, 1e9, 1e10])
    ref = [hcf.Nu_horizontal_plate_McAdams(0.7, ra / 0.7, buoyancy=False) for ra in Ra]
    np.testing.assert_allclose(nusselt_horizontal_plate_lower_hot(Ra), ref, rtol=1e-12)
    assert nusselt_horizontal_plate_lower_hot(1e11, check=False) == pytest.approx(0.27 * 1e11**0.25)


def test_horizontal_plate_lower_incropera7_form():
    Ra = np.array([1e4, 1e6, 1e9])
    np.testing.assert_allclose(nusselt_horizontal_plate_lower_hot(Ra, "incropera7"), 0.52 * Ra**0.2, rtol=1e-14)


def test_incropera_example_9_3_top_and_bottom():
    """Incropera et al., 6th ed., Example 9.3: 0.75 m wide duct at 45 °C, air at 15 °C.

    L = w/2 = 0.375 m (A/P of a long strip), T_f = 303 K: Ra_L = 1.38e8;
    published h_top = 5.5 W/m²K (0.15 Ra^(1/3)), h_bottom = 2.1 W/m²K
    (0.27 Ra^(1/4)).
    """
    Ra = 9.8 * (1 / 303) * 30 * 0.375**3 / (16.2e-6 * 22.9e-6)
    assert Ra == pytest.approx(1.38e8, rel=2e-3)
    top = nusselt_horizontal_plate(Ra, "up", surface_hotter=True)
    bottom = nusselt_horizontal_plate(Ra, "down", surface_hotter=True)
    assert round(nusselt_to_h(top, 0.0265, 0.375), 1) == 5.5
    assert round(nusselt_to_h(bottom, 0.0265, 0.375), 1) == 2.1


@pytest.mark.parametrize(
    "faces, hotter, form",
    [
        ("up", True, "unstable"),  # hot facing up
        ("down", False, "unstable"),  # cold facing down
        ("down", True, "stable"),  # hot facing down (the damper base in a warm test)
        ("up", False, "stable"),  # cold facing up
    ],
)
def test_horizontal_plate_orientation_and_sign_of_dT(faces, hotter, form):
    Ra = np.array([1e5, 1e6, 1e8])
    upper = nusselt_horizontal_plate_upper_hot(Ra)
    lower = nusselt_horizontal_plate_lower_hot(Ra)
    expected = upper if form == "unstable" else lower
    np.testing.assert_array_equal(nusselt_horizontal_plate(Ra, faces, hotter), expected)


def test_horizontal_plate_sign_array_broadcasts():
    # rt1 (base, faces down) over a time series where dT changes sign
    hotter = np.array([True, False, True])
    Ra = np.array([[1e6], [1e8]])
    out = nusselt_horizontal_plate(Ra, "down", hotter, lower_method="incropera7")
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out[:, 0], 0.52 * Ra[:, 0] ** 0.2)
    np.testing.assert_allclose(out[:, 1], nusselt_horizontal_plate_upper_hot(Ra[:, 0]))


def test_horizontal_plate_at_zero_dT_is_zero_for_both_signs():
    for hotter in (True, False):
        assert nusselt_horizontal_plate(0.0, "up", hotter, check=False) == 0.0


def test_horizontal_plate_warns_only_for_the_form_used():
    # Ra = 5e4 is inside the unstable form's range (1e4–1e11) but below the
    # stable McAdams form's (1e5–1e10): a cold face-down surface does not warn,
    # a hot face-down one does.
    nusselt_horizontal_plate(5e4, "down", False)
    with pytest.warns(CorrelationRangeWarning, match="hot down / cold up"):
        nusselt_horizontal_plate(5e4, "down", True)
