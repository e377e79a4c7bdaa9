"""Fluid properties against docs/data.md §2 (oil) and §3 (air, CoolProp), with their sources."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from correlations.exceptions import CorrelationRangeWarning
from correlations.properties import (
    GAS_CONSTANT_AIR,
    GAS_CONSTANT_AIR_DRY,
    GAS_CONSTANT_NITROGEN,
    MIL_H_5606,
    REFERENCE_OIL,
    OilProperties,
    air_conductivity,
    air_density,
    air_dynamic_viscosity,
    air_expansion_coefficient,
    air_kinematic_viscosity,
    air_prandtl,
    air_specific_heat,
    nitrogen_conductivity,
    nitrogen_density,
    nitrogen_dynamic_viscosity,
    nitrogen_kinematic_viscosity,
    nitrogen_prandtl,
    nitrogen_specific_heat,
)


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a table entry ("15.0" -> 0.05, "3380" -> 5)."""
    if "." in printed:
        return 0.5 * 10.0 ** -len(printed.split(".")[1])
    stripped = printed.rstrip("0")
    return 0.5 * 10.0 ** (len(printed) - len(stripped)) if len(printed) > 3 else 0.5


# --------------------------------------------------------------------------- oil

# docs/data.md §2.5 [C]: reference oil table. Walther REF (A = 9.1246,
# B = 3.6249) for nu, rho15 = 870 and alpha = 7e-4, Watson–Nelson c_p,
# Cragoe (1/SG) k.
#         T [°C]  nu [mm²/s] rho     mu [mPa s] c_p     k        Pr
OIL_TABLE = [
    ("-30", "982.3", "897", "881.6", "1697", "0.137", "10929"),
    ("-20", "384.6", "891", "342.8", "1734", "0.136", "4364"),
    ("0", "91.1", "879", "80.1", "1806", "0.135", "1074"),
    ("20", "32.4", "867", "28.1", "1879", "0.133", "396"),
    ("40", "15.0", "855", "12.8", "1952", "0.132", "190"),
    ("60", "8.3", "843", "7.0", "2024", "0.130", "109"),
    ("80", "5.2", "830", "4.3", "2097", "0.129", "71"),
    ("100", "3.6", "818", "2.9", "2170", "0.127", "50"),
    ("120", "2.6", "806", "2.1", "2243", "0.126", "38"),
]
# The table's k is Cragoe's 1/SG form; the package uses physics-data's
# recommended k = 0.133 - 7e-5 (T - 293.15) (§2.4 [A]); the two differ by at
# most 0.0006 W/m K (0 °C), 0.45 %, which also moves Pr by up to 0.45 %.
K_MODEL_DIFFERENCE = 6.0e-4
PR_RTOL = 0.005


def _oil_props(oil, T):
    # below -18 °C Watson–Nelson is outside its range: that warning is tested separately
    return (
        oil.kinematic_viscosity(T) * 1e6,
        oil.density(T),
        oil.dynamic_viscosity(T) * 1e3,
        oil.specific_heat(T, check=False),
        oil.conductivity(T),
        oil.prandtl(T, check=False),
    )


@pytest.mark.parametrize("row", OIL_TABLE, ids=[r[0] + "C" for r in OIL_TABLE])
def test_reference_oil_matches_physics_data_table_2_5(row):
    T = float(row[0]) + 273.15
    nu, rho, mu, cp, k, Pr = _oil_props(REFERENCE_OIL, T)
    for value, printed in zip((nu, rho, mu, cp), row[1:5]):
        assert abs(value - float(printed)) <= _half_unit(printed) + 1e-12, (value, printed)
    assert abs(k - float(row[5])) <= _half_unit(row[5]) + K_MODEL_DIFFERENCE
    assert Pr == pytest.approx(float(row[6]), rel=PR_RTOL)


def test_table_2_5_conductivity_is_cragoe_one_over_sg():
    # k = 0.813/SG [1 - 0.0003 (t_F - 32)] BTU in/(h ft² °F) (NBS Misc. Publ. 97,
    # docs/data.md §2.4 [U]); 1 BTU in/(h ft² °F) = 0.1442279 W/m K.
    for row in OIL_TABLE:
        t_F = float(row[0]) * 1.8 + 32
        k = 0.813 / 0.87 * (1 - 0.0003 * (t_F - 32)) * 0.1442279
        assert abs(k - float(row[5])) <= _half_unit(row[5]) + 1e-6  # 100 °C: 0.12750 printed 0.127


def test_specific_heat_below_minus_18C_warns():
    # Watson–Nelson is valid from -18 °C (docs/data.md §2.4): the -30 and
    # -20 °C rows of the table are extrapolations
    with pytest.warns(CorrelationRangeWarning, match=r"OilProperties.specific_heat: T = 243.15"):
        REFERENCE_OIL.specific_heat(243.15)
    with pytest.warns(CorrelationRangeWarning, match="OilProperties.specific_heat"):
        REFERENCE_OIL.prandtl(np.array([253.15, 293.15]))


# docs/data.md §2.2 [C]: two-point Walther coefficients and nu [mm²/s] at
# -30, 0, 20, 40, 60, 80, 100, 120 °C.
WALTHER_TABLE = [
    ("REF", (15.0, 3.6), ("9.1246", "3.6249"), ("982", "91.1", "32.3", "15.0", "8.3", "5.2", "3.6", "2.6")),
    ("VG22", (22.0, 4.3), ("9.5673", "3.7804"), ("3380", "187", "54.3", "22.0", "11.1", "6.6", "4.3", "3.0")),
    ("VG10", (10.0, 2.7), ("9.4241", "3.7710"), ("470", "52.2", "20.2", "10.0", "5.8", "3.8", "2.7", "2.0")),
    ("5606J", (13.5, 5.1), ("5.9228", "2.3485"), ("122", "38.1", "21.5", "13.5", "9.2", "6.7", "5.1", "4.0")),
]
WALTHER_T_C = [-30, 0, 20, 40, 60, 80, 100, 120]


@pytest.mark.parametrize("name, points, coeffs, nus", WALTHER_TABLE, ids=[w[0] for w in WALTHER_TABLE])
def test_walther_two_point_fit_matches_physics_data_table_2_2(name, points, coeffs, nus):
    oil = OilProperties.from_two_points(points[0], 313.15, points[1], 373.15, name=name)
    assert round(oil.walther_A, 4) == float(coeffs[0])
    assert round(oil.walther_B, 4) == float(coeffs[1])
    T = np.array(WALTHER_T_C) + 273.15
    nu = oil.kinematic_viscosity_cSt(T)
    for value, printed in zip(nu, nus):
        assert abs(value - float(printed)) <= _half_unit(printed) + 1e-9, (name, value, printed)
    # the fit passes through its two points
    np.testing.assert_allclose(oil.kinematic_viscosity_cSt([313.15, 373.15]), points, rtol=1e-12)


def test_reference_oil_uses_the_published_rounded_walther_coefficients():
    assert (REFERENCE_OIL.walther_A, REFERENCE_OIL.walther_B) == (9.1246, 3.6249)
    assert REFERENCE_OIL.rho15 == 870.0 and REFERENCE_OIL.alpha == 7.0e-4
    assert REFERENCE_OIL.specific_gravity == 0.87
    exact = OilProperties.from_two_points(15.0, 313.15, 3.6, 373.15)
    T = np.linspace(243.15, 393.15, 16)
    np.testing.assert_allclose(REFERENCE_OIL.kinematic_viscosity(T), exact.kinematic_viscosity(T), rtol=1e-3)


def test_mil_h_5606_is_the_two_point_walther_fit_of_the_datasheet():
    # Phillips 66 X/C 5606J [S]: 13.5 cSt at 40 °C, 5.1 at 100 °C, SG 0.871
    fit = OilProperties.from_two_points(13.5, 313.15, 5.1, 373.15)
    assert MIL_H_5606.walther_A == pytest.approx(fit.walther_A, rel=1e-14)
    assert MIL_H_5606.walther_B == pytest.approx(fit.walther_B, rel=1e-14)
    assert MIL_H_5606.specific_gravity == 0.871
    assert MIL_H_5606.rho15 == pytest.approx(0.871 * 999.0, abs=0.05)
    # docs/data.md §2.2 warning: the 2-point Walther fit gives 201 cSt at
    # -40 °C where the datasheet says 495
    assert round(MIL_H_5606.kinematic_viscosity_cSt(233.15)) == 201


def test_mil_h_5606_vogel_fit_reproduces_the_datasheet_cold_points():
    vogel = dataclasses.replace(MIL_H_5606, viscosity_model="vogel")
    # through its three points: 495 cSt at -40 °C, 13.5 at 40 °C, 5.1 at 100 °C
    np.testing.assert_allclose(vogel.kinematic_viscosity_cSt([233.15, 313.15, 373.15]), [495.0, 13.5, 5.1], rtol=1e-12)
    # and predicts the datasheet's 2450 cSt at -54 °C within 6 % (2318)
    assert vogel.kinematic_viscosity_cSt(219.15) == pytest.approx(2450.0, rel=0.06)
    refit = OilProperties.from_vogel_three_points((495.0, 13.5, 5.1), (233.15, 313.15, 373.15))
    assert (refit.vogel_a, refit.vogel_b, refit.vogel_c) == pytest.approx(
        (MIL_H_5606.vogel_a, MIL_H_5606.vogel_b, MIL_H_5606.vogel_c), rel=1e-12
    )


def test_reference_oil_vogel_alternative_matches_physics_data():
    # docs/data.md §2.2 [C]: nu = exp(-2.3265 + 763.58/(T[°C] + 111.67)) through 0, 40, 100 °C
    vogel = dataclasses.replace(REFERENCE_OIL, viscosity_model="vogel")
    T_C = np.array([0.0, 40.0, 100.0])
    np.testing.assert_allclose(
        vogel.kinematic_viscosity_cSt(T_C + 273.15), np.exp(-2.3265 + 763.58 / (T_C + 111.67)), rtol=1e-12
    )
    # through the Walther values 91.06, 15.0, 3.6 (to the coefficients' rounding)
    np.testing.assert_allclose(vogel.kinematic_viscosity_cSt(T_C + 273.15), [91.06, 15.0, 3.6], rtol=1e-3)
    fit = OilProperties.from_vogel_three_points(
        tuple(REFERENCE_OIL.kinematic_viscosity_cSt(T_C + 273.15)), tuple(T_C + 273.15)
    )
    assert fit.vogel_a == pytest.approx(-2.3265, abs=5e-4)
    assert fit.vogel_b == pytest.approx(763.58, abs=0.5)
    assert fit.vogel_c == pytest.approx(-111.67, abs=0.05)


def test_kinematic_viscosity_units_and_dynamic_viscosity():
    T = np.array([273.15, 313.15, 373.15])
    np.testing.assert_allclose(
        REFERENCE_OIL.kinematic_viscosity(T), REFERENCE_OIL.kinematic_viscosity_cSt(T) * 1e-6, rtol=1e-15
    )
    np.testing.assert_allclose(
        REFERENCE_OIL.dynamic_viscosity(T), REFERENCE_OIL.density(T) * REFERENCE_OIL.kinematic_viscosity(T), rtol=1e-15
    )


def test_density_law_and_expansion_coefficient():
    assert REFERENCE_OIL.density(288.15) == 870.0
    T = np.linspace(250.0, 420.0, 9)
    rho = REFERENCE_OIL.density(T)
    np.testing.assert_allclose(rho, 870.0 * (1 - 7e-4 * (T - 288.15)), rtol=1e-15)
    # beta = -(1/rho) d rho/dT, exactly, for the linear law
    np.testing.assert_allclose(REFERENCE_OIL.expansion_coefficient(T), 870.0 * 7e-4 / rho, rtol=1e-14)
    # docs/model.md §3: 380 cm³ of oil heated by 80 K expands by ≈ 21 cm³, the
    # first-order alpha V dT = 21.3 cm³; the exact volume change of the linear
    # density law from 20 to 100 °C is 22.6 cm³ (rho falls by 5.6 %).
    V0 = 380e-6
    assert V0 * REFERENCE_OIL.alpha * 80.0 * 1e6 == pytest.approx(21.0, abs=0.5)
    dV = V0 * (REFERENCE_OIL.density(293.15) / REFERENCE_OIL.density(373.15) - 1)
    assert dV * 1e6 == pytest.approx(22.6, abs=0.05)


def test_specific_heat_linear_is_exactly_watson_nelson():
    c0, c1, T0 = REFERENCE_OIL.specific_heat_linear()
    assert T0 == 293.15
    T = np.linspace(255.15, 533.15, 30)
    T_F = (T - 273.15) * 9 / 5 + 32
    watson_nelson = (0.388 + 0.00045 * T_F) / math.sqrt(0.87) * 4186.8
    np.testing.assert_allclose(c0 + c1 * (T - T0), watson_nelson, rtol=1e-14)
    np.testing.assert_allclose(REFERENCE_OIL.specific_heat(T), watson_nelson, rtol=1e-14)
    # docs/data.md §2.4: 1879 J/kg K at 20 °C and 2170 at 100 °C for SG 0.87;
    # docs/model.md §5: c(T) ≈ 2020 + 3.6 (T - T_0)
    assert round(REFERENCE_OIL.specific_heat(293.15)) == 1879
    assert round(REFERENCE_OIL.specific_heat(373.15)) == 2170
    assert round(c1, 1) == 3.6


def test_specific_internal_energy_integrates_the_specific_heat():
    T = np.linspace(260.0, 420.0, 17)
    u = REFERENCE_OIL.specific_internal_energy(T)
    assert REFERENCE_OIL.specific_internal_energy(293.15) == 0.0
    h = 1e-3
    du = (REFERENCE_OIL.specific_internal_energy(T + h) - REFERENCE_OIL.specific_internal_energy(T - h)) / (2 * h)
    np.testing.assert_allclose(du, REFERENCE_OIL.specific_heat(T), rtol=1e-8)
    # docs/model.md §5: u(T) is not c(T)*T; from 20 to 100 °C it is c at 60 °C times 80 K
    assert u[-1] - REFERENCE_OIL.specific_internal_energy(293.15) > 0
    assert REFERENCE_OIL.specific_internal_energy(373.15) == pytest.approx(REFERENCE_OIL.specific_heat(333.15) * 80.0)


def test_conductivity_recommendation():
    # docs/data.md §2.4 [A]: k = 0.133 - 7e-5 (T - 20 °C) W/m K
    T = np.array([243.15, 293.15, 393.15])
    np.testing.assert_allclose(REFERENCE_OIL.conductivity(T), 0.133 - 7e-5 * (T - 293.15), rtol=1e-15)


def test_oil_properties_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        REFERENCE_OIL.rho15 = 900.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "field, value",
    [
        ("rho15", -870.0),
        ("rho15", math.nan),
        ("alpha", 0.0),
        ("specific_gravity", math.inf),
        ("conductivity_20C", -0.1),
        ("conductivity_slope", -1e-5),
        ("walther_B", -3.6),
        ("walther_A", math.nan),
        ("vogel_b", -700.0),
        ("rho15", "870"),
    ],
)
def test_oil_properties_validation_names_field_and_value(field, value):
    with pytest.raises(ValueError, match=f"{field} = {value!r}".replace("(", r"\(").replace(")", r"\)")):
        dataclasses.replace(REFERENCE_OIL, **{field: value})


def test_oil_properties_validates_the_viscosity_model_literal():
    with pytest.raises(ValueError, match="viscosity_model = 'andrade'"):
        dataclasses.replace(REFERENCE_OIL, viscosity_model="andrade")


def test_oil_properties_requires_the_selected_model_coefficients():
    with pytest.raises(ValueError, match="walther_A = None"):
        OilProperties(walther_B=3.6)
    with pytest.raises(ValueError, match="vogel_c = None"):
        OilProperties(viscosity_model="vogel", vogel_a=-2.0, vogel_b=700.0)
    oil = OilProperties(viscosity_model="vogel", vogel_a=-2.3265, vogel_b=763.58, vogel_c=-111.67)
    assert oil.kinematic_viscosity_cSt(313.15) == pytest.approx(15.0, abs=0.01)


@pytest.mark.parametrize(
    "args, match",
    [
        ((15.0, 313.15, 3.6, 313.15), "must differ"),
        ((0.2, 313.15, 3.6, 373.15), "nu1_cSt = 0.2"),
        ((15.0, -313.15, 3.6, 373.15), "T1_K = -313.15"),
        ((3.6, 313.15, 15.0, 373.15), "walther_B"),
        ((15.0, 313.15, math.nan, 373.15), "nu2_cSt = nan"),
    ],
)
def test_from_two_points_rejects_bad_points(args, match):
    with pytest.raises(ValueError, match=match):
        OilProperties.from_two_points(*args)


@pytest.mark.parametrize(
    "nus, Ts, match",
    [
        ((91.0, 15.0), (273.15, 313.15), "3 values"),
        ((91.0, 15.0, 3.6), (313.15, 273.15, 373.15), "strictly increasing"),
        ((91.0, -15.0, 3.6), (273.15, 313.15, 373.15), r"nu_cSt\[1\]"),
        ((3.6, 15.0, 91.0), (273.15, 313.15, 373.15), "fall with temperature"),
        # ln(nu) falling faster at high T: the Vogel pole c would lie above T1
        ((100.0, 50.0, 5.0), (273.15, 313.15, 373.15), "no Vogel curve"),
    ],
)
def test_from_vogel_three_points_rejects_bad_points(nus, Ts, match):
    with pytest.raises(ValueError, match=match):
        OilProperties.from_vogel_three_points(nus, Ts)


# --------------------------------------------------------------------------- air

# docs/data.md §3 [C]: CoolProp 8.0.0 "Air" at 1 atm.
#        T [K]  rho     c_p     mu [1e-7] nu [1e-6] k [1e-3] Pr
AIR_TABLE = [
    (250, 1.4133, 1005.5, 160.4, 11.35, 22.56, 0.715),
    (275, 1.2843, 1005.7, 173.1, 13.48, 24.50, 0.711),
    (300, 1.1770, 1006.4, 185.4, 15.75, 26.38, 0.707),
    (325, 1.0863, 1007.5, 197.2, 18.16, 28.22, 0.704),
    (350, 1.0085, 1009.2, 208.7, 20.69, 30.00, 0.702),
    (375, 0.9412, 1011.4, 219.8, 23.35, 31.75, 0.700),
    (400, 0.8823, 1014.1, 230.6, 26.13, 33.45, 0.699),
    (425, 0.8304, 1017.4, 241.0, 29.03, 35.12, 0.698),
    (450, 0.7842, 1021.1, 251.2, 32.04, 36.76, 0.698),
]


def test_air_closed_forms_within_2_percent_of_coolprop():
    table = np.array(AIR_TABLE)
    T = table[:, 0]
    np.testing.assert_allclose(air_density(T), table[:, 1], rtol=0.02)
    np.testing.assert_allclose(air_specific_heat(T), table[:, 2], rtol=0.02)
    np.testing.assert_allclose(air_dynamic_viscosity(T) * 1e7, table[:, 3], rtol=0.02)
    np.testing.assert_allclose(air_kinematic_viscosity(T) * 1e6, table[:, 4], rtol=0.02)
    np.testing.assert_allclose(air_conductivity(T) * 1e3, table[:, 5], rtol=0.02)
    np.testing.assert_allclose(air_prandtl(T), table[:, 6], rtol=0.02)


def test_air_closed_forms_against_physics_data_accuracy_claims():
    # docs/data.md §3 claims Sutherland mu "within 0.5 % of CoolProp", k
    # within 1.6 %, c_p ±0.5 %. Against its own CoolProp table mu is 0.3 % low
    # at 250 K but 1.1 % low at 450 K: the 0.5 % claim holds only up to 325 K.
    table = np.array(AIR_TABLE)
    T = table[:, 0]
    mu_dev = air_dynamic_viscosity(T) * 1e7 / table[:, 3] - 1
    assert np.all(np.abs(mu_dev[T <= 325]) <= 0.0052)
    assert np.abs(mu_dev).max() == pytest.approx(0.0114, abs=5e-4)
    np.testing.assert_allclose(air_conductivity(T) * 1e3, table[:, 5], rtol=0.016)
    np.testing.assert_allclose(air_specific_heat(T), table[:, 2], rtol=0.006)
    # the [C] Sutherland values quoted there: 1.599/1.846/2.074/2.285/2.483e-5 Pa s
    np.testing.assert_allclose(
        air_dynamic_viscosity([250.0, 300.0, 350.0, 400.0, 450.0]) * 1e5,
        [1.599, 1.846, 2.074, 2.285, 2.483],
        atol=5e-4,
    )


def test_air_density_pressure_and_expansion():
    assert air_density(300.0, 2 * 101325.0) == pytest.approx(2 * air_density(300.0))
    assert air_kinematic_viscosity(300.0, 2 * 101325.0) == pytest.approx(air_kinematic_viscosity(300.0) / 2)
    np.testing.assert_allclose(air_expansion_coefficient([250.0, 400.0]), [1 / 250.0, 1 / 400.0])


def test_gas_constants():
    R_universal = 8.314462618  # J/(mol K), CODATA 2018 (exact)
    assert GAS_CONSTANT_AIR == 287.0  # Ramos et al. (2005) nomenclature
    assert GAS_CONSTANT_AIR_DRY == pytest.approx(R_universal / 0.0289647, abs=0.01)
    assert GAS_CONSTANT_NITROGEN == pytest.approx(R_universal / 0.0280134, abs=0.01)


def test_nitrogen_gas_charge_at_6_bar_80C():
    # docs/data.md §3 [C] (CoolProp): rho = 5.72 kg/m³, k = 0.0298 W/m K, Pr = 0.713
    T, p = 353.15, 6.0e5
    assert round(nitrogen_density(T, p), 2) == 5.72
    assert nitrogen_conductivity(T) == pytest.approx(0.0298, rel=0.01)
    assert nitrogen_prandtl(T) == pytest.approx(0.713, rel=0.02)
    assert nitrogen_specific_heat(T) == 1040.0
    assert nitrogen_kinematic_viscosity(T, p) == pytest.approx(nitrogen_dynamic_viscosity(T) / nitrogen_density(T, p))


def test_nitrogen_specific_heat_is_vectorised():
    out = nitrogen_specific_heat(np.array([300.0, 350.0]))
    assert out.shape == (2,) and out.dtype == np.float64
