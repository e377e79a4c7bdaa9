"""External forced convection and flow onto discs: published examples, ht, physics-data tables."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from ht import conv_external as hce

from correlations.disc import nusselt_disc_in_uniform_stream, nusselt_impinging_jet_martin
from correlations.external import (
    nusselt_cylinder_churchill_bernstein,
    nusselt_cylinder_hilpert,
    nusselt_flat_plate_churchill_ozoe,
    nusselt_flat_plate_laminar,
)
from correlations.properties import (
    REFERENCE_OIL,
    air_conductivity,
    air_kinematic_viscosity,
    air_prandtl,
)

# ----------------------------------------------------------- cylinder in cross flow


def test_churchill_bernstein_matches_ht_over_a_grid():
    grid = list(itertools.product([0.5, 10.0, 300.0, 6071.0, 4.0e4, 2.8e5, 1.0e7], [0.7, 7.0, 70.0, 700.0]))
    Re, Pr = np.array(grid).T
    ours = nusselt_cylinder_churchill_bernstein(Re, Pr)
    ref = [hce.Nu_cylinder_Churchill_Bernstein(re, pr) for re, pr in grid]
    np.testing.assert_allclose(ours, ref, rtol=1e-12)


def test_incropera_example_7_4():
    """Incropera et al., 6th ed., Example 7.4: D = 12.7 mm, air at 10 m/s, T_f ≈ 350 K.

    nu = 20.92e-6 m²/s, k = 0.030 W/m K, Pr = 0.70; Re_D = 6071.
    Published: Hilpert Nu_D = 37.3, h = 88 W/m²K; Churchill–Bernstein
    Nu_D = 40.6, h = 96.0 W/m²K.
    """
    Re = 10.0 * 0.0127 / 20.92e-6
    assert round(Re) == 6071
    nu_cb = nusselt_cylinder_churchill_bernstein(Re, 0.70)
    nu_h = nusselt_cylinder_hilpert(Re, 0.70)
    assert round(nu_cb, 1) == 40.6
    assert round(nu_cb * 0.030 / 0.0127, 1) == 96.0
    assert round(nu_h, 1) == 37.3
    assert round(nu_h * 0.030 / 0.0127) == 88


# Hilpert's table, Incropera et al., 6th ed., Table 7.2 (docs/data.md §1.5 [S]).
HILPERT = [
    (0.4, 4.0, 0.989, 0.330),
    (4.0, 40.0, 0.911, 0.385),
    (40.0, 4000.0, 0.683, 0.466),
    (4000.0, 40000.0, 0.193, 0.618),
    (40000.0, 400000.0, 0.027, 0.805),
]


@pytest.mark.parametrize("lo, hi, C, m", HILPERT)
def test_hilpert_uses_the_table_constants_in_each_band(lo, hi, C, m):
    Re = np.geomspace(lo, hi, 7)[:-1]  # band edge lo belongs to this band, hi to the next
    Pr = 0.71
    np.testing.assert_allclose(nusselt_cylinder_hilpert(Re, Pr), C * Re**m * Pr ** (1 / 3), rtol=1e-14)


def test_hilpert_is_vectorised_across_bands_and_extrapolates_end_bands():
    Re = np.array([0.5, 5.0, 50.0, 5.0e3, 5.0e4])
    expected = [0.989 * 0.5**0.330, 0.911 * 5**0.385, 0.683 * 50**0.466, 0.193 * 5e3**0.618, 0.027 * 5e4**0.805]
    np.testing.assert_allclose(nusselt_cylinder_hilpert(Re, 1.0), expected, rtol=1e-14)
    assert nusselt_cylinder_hilpert(4.0e5, 1.0) == pytest.approx(0.027 * 4e5**0.805)
    assert nusselt_cylinder_hilpert(0.0, 1.0, check=False) == 0.0  # Re = 0: no flow, no Nu


def test_hilpert_and_churchill_bernstein_agree_within_their_scatter():
    # Incropera §7.4: the cross-flow correlations are accurate to about 20 %;
    # Hilpert and Churchill–Bernstein agree within 13 % for 1 <= Re <= 4e4
    # and drift apart in Hilpert's last band (+28 % at Re = 2e5).
    Re = np.geomspace(1.0, 4.0e4, 40)
    ratio = nusselt_cylinder_hilpert(Re, 0.7) / nusselt_cylinder_churchill_bernstein(Re, 0.7)
    assert np.all(np.abs(ratio - 1.0) < 0.13)


# docs/data.md §5.4 [C]: forced cross-flow h [W/m²K] on the reserve tube
# (Ø51 mm; Churchill–Bernstein / Hilpert) and the rod (Ø22 mm, Churchill–
# Bernstein) at V = 1, 2, 5, 10, 20 m/s. The table gives no film temperature;
# these values reproduce it with air at T_f = (80 + 25)/2 °C = 325.65 K, the
# reference damper's T_s = 80 °C, T_inf = 25 °C of §1.6.
V = np.array([1.0, 2.0, 5.0, 10.0, 20.0])
PD_TUBE_CB = [15.0, 21.6, 35.7, 53.3, 81.5]
PD_TUBE_HILPERT = [13.6, 19.7, 34.7, 53.3, 88.4]
PD_ROD_CB = [22.6, 32.2, 52.2, 76.2, 113.0]


def _h(corr, D):
    Tf = 325.65
    Re = V * D / air_kinematic_viscosity(Tf)
    return corr(Re, air_prandtl(Tf)) * air_conductivity(Tf) / D


def test_physics_data_cross_flow_table_reserve_tube():
    np.testing.assert_allclose(_h(nusselt_cylinder_churchill_bernstein, 0.051), PD_TUBE_CB, rtol=0.005)
    np.testing.assert_allclose(_h(nusselt_cylinder_hilpert, 0.051), PD_TUBE_HILPERT, rtol=0.005)
    # the headline value of the brief: 35.7 W/m²K at 5 m/s
    assert round(float(_h(nusselt_cylinder_churchill_bernstein, 0.051)[2]), 1) == 35.7


def test_physics_data_cross_flow_table_rod():
    np.testing.assert_allclose(_h(nusselt_cylinder_churchill_bernstein, 0.022), PD_ROD_CB, rtol=0.005)


# ------------------------------------------------------------------ flat plate


def test_flat_plate_laminar_matches_ht_baehr_for_pr_below_10():
    # ht's Baehr variant uses 0.664 for 0.05 <= Pr < 10 and 0.678 above
    grid = list(itertools.product([10.0, 1.0e3, 1.0e5, 5.0e5], [0.6, 0.7, 2.0, 7.0, 9.9]))
    Re, Pr = np.array(grid).T
    ref = [hce.Nu_horizontal_plate_laminar_Baehr(re, pr) for re, pr in grid]
    np.testing.assert_allclose(nusselt_flat_plate_laminar(Re, Pr), ref, rtol=1e-12)
    # above Pr = 10 the two differ by exactly 0.678/0.664
    assert hce.Nu_horizontal_plate_laminar_Baehr(1e5, 50.0) / nusselt_flat_plate_laminar(1e5, 50.0) == (
        pytest.approx(0.678 / 0.664)
    )


def test_churchill_ozoe_matches_ht_over_a_grid():
    grid = list(itertools.product([1.0e2, 1.0e4, 1.0e5, 5.0e5], [0.01, 0.7, 7.0, 100.0, 1000.0]))
    Re, Pr = np.array(grid).T
    ref = [hce.Nu_horizontal_plate_laminar_Churchill_Ozoe(re, pr) for re, pr in grid]
    np.testing.assert_allclose(nusselt_flat_plate_churchill_ozoe(Re, Pr, check=False), ref, rtol=1e-12)


def test_churchill_ozoe_tends_to_pohlhausen_at_large_pr():
    # [1 + (0.0468/Pr)^(2/3)]^(1/4) -> 1 and 0.6774 -> 0.664 within 2 %
    ratio = nusselt_flat_plate_churchill_ozoe(1e5, 100.0) / nusselt_flat_plate_laminar(1e5, 100.0)
    assert ratio == pytest.approx(0.6774 / 0.664, rel=2e-3)


# ------------------------------------------------------------------ discs


def test_martin_formula_and_physics_data_valve_jet_range():
    """docs/data.md §1.3 [C]: 2 mm port, 20 m/s jet, r = 8 mm, H/D = 4 -> h ≈ 1.2–1.7e4 W/m²K."""
    D, r, H, v = 0.002, 0.008, 0.008, 20.0
    T = np.array([293.15, 353.15])  # 20 °C and 80 °C reference oil
    nu = REFERENCE_OIL.kinematic_viscosity(T)
    Re = v * D / nu
    Pr = REFERENCE_OIL.prandtl(T)
    h = nusselt_impinging_jet_martin(Re, Pr, D, r, H, check=False) * REFERENCE_OIL.conductivity(T) / D
    assert round(h[0], -2) == 12300.0
    assert round(h[1], -2) == 16700.0
    assert np.all((1.2e4 <= h) & (h <= 1.7e4))
    # the closed form, written out independently
    Ar = D**2 / (4 * r**2)
    G = 2 * Ar**0.5 * (1 - 2.2 * Ar**0.5) / (1 + 0.2 * (H / D - 6) * Ar**0.5)
    Re1, Pr1 = 7692.3, 71.0
    expected = Pr1**0.42 * G * 2 * Re1**0.5 * (1 + 0.005 * Re1**0.55) ** 0.5
    assert nusselt_impinging_jet_martin(Re1, Pr1, D, r, H) == pytest.approx(expected, rel=1e-14)


def test_martin_heat_transfer_falls_with_nozzle_distance_and_disc_radius():
    base = dict(Re=1.0e4, Pr=0.7, D=0.002)
    near = nusselt_impinging_jet_martin(**base, r=0.008, H=0.004)
    far = nusselt_impinging_jet_martin(**base, r=0.008, H=0.02)
    wide = nusselt_impinging_jet_martin(**base, r=0.0155, H=0.004)
    assert far < near and wide < near


def test_disc_in_uniform_stream_formula():
    # Sparrow & Geiger (1985), tag [U]: Nu_D = 1.05 Re^0.5 Pr^0.36
    Re = np.array([5e3, 1e4, 5e4])
    np.testing.assert_allclose(nusselt_disc_in_uniform_stream(Re, 0.7), 1.05 * Re**0.5 * 0.7**0.36, rtol=1e-14)
    assert "[U]" in nusselt_disc_in_uniform_stream.__doc__
