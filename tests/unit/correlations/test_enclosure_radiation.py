"""Enclosure (the gas gap) and radiation: physics-data values and Incropera examples."""

from __future__ import annotations

import numpy as np
import pytest

from correlations.enclosure import (
    RAITHBY_HOLLANDS_RA_CONDUCTION,
    conductance_cylindrical_gap,
    conductivity_ratio_concentric_annulus_raithby_hollands,
)
from correlations.properties import (
    nitrogen_conductivity,
    nitrogen_kinematic_viscosity,
    nitrogen_prandtl,
)
from correlations.radiation import (
    STEFAN_BOLTZMANN,
    exchange_factor_concentric_cylinders,
    exchange_factor_to_large_enclosure,
    radiation_coefficient_linearized,
)

D_I, D_O = 0.035, 0.046  # reference damper gas gap: pressure tube OD / reserve tube ID
L_C = (D_O - D_I) / 2


def _ra_c_star(Ra_L):
    return np.log(D_O / D_I) ** 4 * Ra_L / (L_C**3 * (D_I**-0.6 + D_O**-0.6) ** 5)


def _raw_fit(Ra_c, Pr):
    return 0.386 * (Pr / (0.861 + Pr)) ** 0.25 * Ra_c**0.25


class TestReferenceDamperGasGap:
    """docs/data.md §1.7 [C]: N₂ at 6 bar, 80 °C, L_c = 5.5 mm, ΔT = 2–10 K.

    Published: Ra_c* = 35–174, k_eff/k = 0.77–1.15 by Raithby–Hollands
    (0.77 is the raw fit, below the conduction limit); model the gap as
    conduction, k_N₂ = 0.030 W/m K.
    """

    T, p = 353.15, 6.0e5

    def ra_L(self, dT):
        nu = nitrogen_kinematic_viscosity(self.T, self.p)
        return 9.80665 / self.T * dT * L_C**3 / nu**2 * nitrogen_prandtl(self.T)

    def test_modified_rayleigh_range(self):
        ra_c = _ra_c_star(self.ra_L(np.array([2.0, 10.0])))
        np.testing.assert_allclose(ra_c, [35.0, 174.0], rtol=0.02)

    def test_conductivity_ratio(self):
        Pr = nitrogen_prandtl(self.T)
        ratio = conductivity_ratio_concentric_annulus_raithby_hollands(self.ra_L(np.array([2.0, 10.0])), Pr, D_I, D_O)
        assert ratio[1] == pytest.approx(1.15, abs=0.005)
        # at ΔT = 2 K the raw fit is the quoted 0.77, the function floors it at 1
        assert _raw_fit(_ra_c_star(self.ra_L(2.0)), Pr) == pytest.approx(0.77, abs=0.005)
        assert ratio[0] == 1.0

    def test_nitrogen_conductivity_of_the_gap(self):
        assert nitrogen_conductivity(self.T) == pytest.approx(0.030, abs=0.0005)


def test_raithby_hollands_formula_above_the_conduction_limit():
    Ra_L = np.geomspace(3e3, 1e7, 20)
    Pr = 0.7
    expected = _raw_fit(_ra_c_star(Ra_L), Pr)
    assert np.all(_ra_c_star(Ra_L) >= RAITHBY_HOLLANDS_RA_CONDUCTION)
    np.testing.assert_allclose(
        conductivity_ratio_concentric_annulus_raithby_hollands(Ra_L, Pr, D_I, D_O), np.maximum(expected, 1.0), rtol=1e-13
    )


def test_raithby_hollands_pure_conduction_below_ra_c_100_even_for_large_pr():
    # Incropera §9.8: Ra_c* < 100 -> k_eff = k. At Pr = 100 the raw fit would
    # already give 1.2 at Ra_c* = 99.
    Ra_L = np.array([0.0, 10.0, 1000.0])
    Ra_L = np.append(Ra_L, 99.0 / _ra_c_star(1.0))
    out = conductivity_ratio_concentric_annulus_raithby_hollands(Ra_L, 100.0, D_I, D_O)
    np.testing.assert_array_equal(out, 1.0)
    assert _raw_fit(99.0, 100.0) > 1.2


def test_raithby_hollands_depends_on_ra_l_and_the_diameter_ratio_only():
    # Ra_c* / Ra_L = [ln(Do/Di)]^4 / [L_c^3 (Di^-3/5 + Do^-3/5)^5] is
    # dimensionless: geometrically similar gaps at the same Ra_L (based on L_c)
    # have the same k_eff/k; k_eff/k grows as Ra_L^(1/4).
    a = conductivity_ratio_concentric_annulus_raithby_hollands(5e4, 0.7, 0.035, 0.046)
    b = conductivity_ratio_concentric_annulus_raithby_hollands(5e4, 0.7, 0.07, 0.092)
    c = conductivity_ratio_concentric_annulus_raithby_hollands(16 * 5e4, 0.7, 0.07, 0.092)
    assert a == pytest.approx(b, rel=1e-12)
    assert c == pytest.approx(2 * a, rel=1e-12)


def test_conductance_cylindrical_gap_exact_and_thin_gap_limit():
    # Incropera eq. 3.28: R = ln(r2/r1)/(2 pi L k)
    G = conductance_cylindrical_gap(0.0298, D_I, D_O, 0.1)
    assert G == pytest.approx(2 * np.pi * 0.0298 * 0.1 / np.log(D_O / D_I), rel=1e-14)
    # thin gap: plane wall k A_m / t with the mean area
    Di, Do = 0.050, 0.0501
    thin = conductance_cylindrical_gap(1.0, Di, Do, 1.0)
    plane = 1.0 * np.pi * (Di + Do) / 2 * 1.0 / ((Do - Di) / 2)
    assert thin == pytest.approx(plane, rel=1e-6)
    assert conductance_cylindrical_gap(1.0, Di, Do, 0.0) == 0.0  # no overlap


# ------------------------------------------------------------------ radiation


def test_incropera_example_13_5_concentric_tubes():
    """Incropera et al., 6th ed., Example 13.5: cryogenic fluid in a 20 mm tube (ε = 0.02)
    inside a 50 mm tube (ε = 0.05) at 300 K, fluid at 77 K: q' = 0.50 W/m gained."""
    F = exchange_factor_concentric_cylinders(0.02, 0.05, 0.02, 0.05)
    q_per_length = F * STEFAN_BOLTZMANN * np.pi * 0.02 * (300.0**4 - 77.0**4)
    assert round(q_per_length, 2) == 0.50


def test_concentric_cylinder_limits():
    # black surfaces: F = 1; a thin wire in a large tube: F -> eps_inner;
    # parallel plates (D_i = D_o): 1/(1/e1 + 1/e2 - 1)
    assert exchange_factor_concentric_cylinders(1.0, 1.0, 0.03, 0.05) == 1.0
    assert exchange_factor_concentric_cylinders(0.3, 0.5, 1e-6, 1.0) == pytest.approx(0.3, rel=1e-5)
    assert exchange_factor_concentric_cylinders(0.3, 0.5, 1.0, 1.0) == pytest.approx(1 / (1 / 0.3 + 1 / 0.5 - 1))


def test_large_enclosure_factor_is_emissivity_and_does_not_alias_input():
    eps = np.array([0.08, 0.9])
    out = exchange_factor_to_large_enclosure(eps)
    np.testing.assert_array_equal(out, eps)
    out[0] = 0.5
    assert eps[0] == 0.08


def test_linearized_coefficient_is_exact():
    T_s = np.array([300.0, 353.15, 373.15])
    T_inf = 298.15
    F = 0.9
    h_r = radiation_coefficient_linearized(T_s, T_inf, F)
    np.testing.assert_allclose(h_r * (T_s - T_inf), F * STEFAN_BOLTZMANN * (T_s**4 - T_inf**4), rtol=1e-13)


def test_radiation_at_100C_is_about_7_w_m2k():
    # docs/model.md §7: "at 100 °C a painted tube radiates ≈ 7 W/m²K"
    h_r = radiation_coefficient_linearized(373.15, 298.15, 0.9)
    assert 7.0 < h_r < 8.0


def test_stefan_boltzmann_codata():
    assert STEFAN_BOLTZMANN == 5.670374419e-8
