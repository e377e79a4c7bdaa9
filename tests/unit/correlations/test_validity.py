"""Validity ranges warn (check=True) and stay silent (check=False); bad input raises ValueError.

Every (function, variable) pair of every VALIDITY dict has a case here that
goes outside the range, so every CorrelationRangeWarning the package can emit
is exercised with pytest.warns.
"""

from __future__ import annotations

import dataclasses
import re
import warnings

import numpy as np
import pytest

from correlations import disc, enclosure, external, free, generic, internal, properties, radiation
from correlations.exceptions import CorrelationRangeWarning
from correlations.properties import MIL_H_5606, REFERENCE_OIL, OilProperties

MODULES = [generic, internal, disc, external, free, enclosure, radiation, properties]

_VALID_ENTRY = dict(Re=1000.0, Pr=100.0, L=0.33, D=0.032)

# (callable name as in VALIDITY, callable, kwargs outside, variable key)
WARN_CASES = [
    ("nusselt_laminar_entry_hausen", internal.nusselt_laminar_entry_hausen,
     dict(_VALID_ENTRY, Re=5000.0), "Re"),
    ("nusselt_laminar_entry_sieder_tate", internal.nusselt_laminar_entry_sieder_tate,
     dict(_VALID_ENTRY, Re=5000.0), "Re"),
    ("nusselt_laminar_entry_sieder_tate", internal.nusselt_laminar_entry_sieder_tate,
     dict(_VALID_ENTRY, Re=1000.0, Pr=0.3), "Pr"),
    ("nusselt_laminar_entry_sieder_tate", internal.nusselt_laminar_entry_sieder_tate,
     dict(_VALID_ENTRY, mu_ratio=20.0), "mu_ratio"),
    ("nusselt_laminar_entry_sieder_tate", internal.nusselt_laminar_entry_sieder_tate,
     dict(Re=10.0, Pr=1.0, L=10.0, D=0.01), "Gz^(1/3) mu_ratio^0.14"),
    ("nusselt_laminar_entry_baehr_stephan", internal.nusselt_laminar_entry_baehr_stephan,
     dict(_VALID_ENTRY, Re=1.0e4), "Re"),
    ("nusselt_turbulent_colburn", internal.nusselt_turbulent_colburn,
     dict(Re=2000.0, Pr=0.7), "Re"),
    ("nusselt_turbulent_colburn", internal.nusselt_turbulent_colburn,
     dict(Re=5.0e4, Pr=100.0), "Pr"),
    ("nusselt_turbulent_dittus_boelter", internal.nusselt_turbulent_dittus_boelter,
     dict(Re=2000.0, Pr=0.7), "Re"),
    ("nusselt_turbulent_dittus_boelter", internal.nusselt_turbulent_dittus_boelter,
     dict(Re=5.0e4, Pr=500.0), "Pr"),
    ("nusselt_turbulent_gnielinski", internal.nusselt_turbulent_gnielinski,
     dict(Re=2000.0, Pr=5.0), "Re"),
    ("nusselt_turbulent_gnielinski", internal.nusselt_turbulent_gnielinski,
     dict(Re=1.0e4, Pr=5000.0), "Pr"),
    ("friction_factor_smooth_petukhov", internal.friction_factor_smooth_petukhov,
     dict(Re=1.0e7), "Re"),
    ("nusselt_laminar_annulus", internal.nusselt_laminar_annulus,
     dict(diameter_ratio=0.02, wall="inner"), "diameter_ratio (wall='inner')"),
    ("nusselt_impinging_jet_martin", disc.nusselt_impinging_jet_martin,
     dict(Re=1000.0, Pr=71.0, D=0.002, r=0.008, H=0.008), "Re"),
    ("nusselt_impinging_jet_martin", disc.nusselt_impinging_jet_martin,
     dict(Re=7692.0, Pr=71.0, D=0.002, r=0.008, H=0.04), "H/D"),
    ("nusselt_impinging_jet_martin", disc.nusselt_impinging_jet_martin,
     dict(Re=7692.0, Pr=71.0, D=0.002, r=0.004, H=0.008), "A_r"),
    ("nusselt_disc_in_uniform_stream", disc.nusselt_disc_in_uniform_stream,
     dict(Re=100.0, Pr=0.7), "Re"),
    ("nusselt_disc_stagnation_laminar", disc.nusselt_disc_stagnation_laminar,
     dict(Re=1.0, Pr=100.0), "Re"),
    ("nusselt_disc_regime", disc.nusselt_disc_regime, dict(Re=1.0e5, Pr=100.0), "Re"),
    ("nusselt_internal_regime", internal.nusselt_internal_regime,
     dict(Re=1.0e7, Pr=5.0, L=0.5, D=0.01), "Re"),
    ("nusselt_internal_regime", internal.nusselt_internal_regime,
     dict(Re=800.0, Pr=5000.0, L=0.5, D=0.01), "Pr"),
    ("nusselt_cylinder_churchill_bernstein", external.nusselt_cylinder_churchill_bernstein,
     dict(Re=0.1, Pr=0.7), "Re*Pr"),
    ("nusselt_cylinder_hilpert", external.nusselt_cylinder_hilpert,
     dict(Re=1.0e6, Pr=0.7), "Re"),
    ("nusselt_cylinder_hilpert", external.nusselt_cylinder_hilpert,
     dict(Re=1.0e4, Pr=0.01), "Pr"),
    ("nusselt_flat_plate_laminar", external.nusselt_flat_plate_laminar,
     dict(Re=1.0e6, Pr=0.7), "Re"),
    ("nusselt_flat_plate_laminar", external.nusselt_flat_plate_laminar,
     dict(Re=1.0e4, Pr=0.02), "Pr"),
    ("nusselt_flat_plate_churchill_ozoe", external.nusselt_flat_plate_churchill_ozoe,
     dict(Re=1.0e6, Pr=0.7), "Re"),
    ("nusselt_flat_plate_churchill_ozoe", external.nusselt_flat_plate_churchill_ozoe,
     dict(Re=100.0, Pr=0.02), "Re*Pr"),
    ("nusselt_horizontal_plate_upper_hot", free.nusselt_horizontal_plate_upper_hot,
     dict(Ra=100.0), "Ra"),
    ("nusselt_horizontal_plate_lower_hot", free.nusselt_horizontal_plate_lower_hot,
     dict(Ra=5.0e4, method="mcadams"), "Ra (method='mcadams')"),
    ("nusselt_horizontal_plate_lower_hot", free.nusselt_horizontal_plate_lower_hot,
     dict(Ra=5.0e9, method="incropera7"), "Ra (method='incropera7')"),
    ("nusselt_horizontal_plate", free.nusselt_horizontal_plate,
     dict(Ra=[1.0e6, 1.0e12], surface_faces="up", surface_hotter=True),
     "Ra (hot up / cold down)"),
    ("nusselt_horizontal_plate", free.nusselt_horizontal_plate,
     dict(Ra=5.0e4, surface_faces="down", surface_hotter=True),
     "Ra (hot down / cold up, method='mcadams')"),
    ("nusselt_horizontal_plate", free.nusselt_horizontal_plate,
     dict(Ra=5.0e9, surface_faces="up", surface_hotter=False, lower_method="incropera7"),
     "Ra (hot down / cold up, method='incropera7')"),
    ("nusselt_vertical_plate_churchill_chu", free.nusselt_vertical_plate_churchill_chu,
     dict(Ra=1.0e13, Pr=0.7), "Ra"),
    ("nusselt_vertical_plate_churchill_chu_laminar",
     free.nusselt_vertical_plate_churchill_chu_laminar, dict(Ra=1.0e10, Pr=0.7), "Ra"),
    ("nusselt_vertical_cylinder_popiel_churchill", free.nusselt_vertical_cylinder_popiel_churchill,
     dict(Ra=1.0e3, Pr=0.7, L=0.38, D=0.051), "Ra"),
    ("nusselt_vertical_cylinder_popiel_churchill", free.nusselt_vertical_cylinder_popiel_churchill,
     dict(Ra=1.0e6, Pr=200.0, L=0.38, D=0.051), "Pr"),
    ("nusselt_vertical_cylinder_popiel_churchill", free.nusselt_vertical_cylinder_popiel_churchill,
     dict(Ra=1.0e6, Pr=0.7, L=1.0, D=0.01), "L/D"),
    ("nusselt_vertical_cylinder_mcadams", free.nusselt_vertical_cylinder_mcadams,
     dict(Ra=1.0e3), "Ra"),
    ("conductivity_ratio_concentric_annulus_raithby_hollands",
     enclosure.conductivity_ratio_concentric_annulus_raithby_hollands,
     dict(Ra_L=1.0e12, Pr=0.7, D_i=0.035, D_o=0.046), "Ra_c*"),
    ("conductivity_ratio_concentric_annulus_raithby_hollands",
     enclosure.conductivity_ratio_concentric_annulus_raithby_hollands,
     dict(Ra_L=2606.0, Pr=0.1, D_i=0.035, D_o=0.046), "Pr"),
    ("OilProperties.specific_heat", REFERENCE_OIL.specific_heat, dict(T=243.15), "T"),
    ("air_dynamic_viscosity", properties.air_dynamic_viscosity, dict(T=100.0), "T"),
    ("air_conductivity", properties.air_conductivity, dict(T=2000.0), "T"),
    ("air_specific_heat", properties.air_specific_heat, dict(T=500.0), "T"),
    ("nitrogen_dynamic_viscosity", properties.nitrogen_dynamic_viscosity, dict(T=50.0), "T"),
    ("nitrogen_conductivity", properties.nitrogen_conductivity, dict(T=2000.0), "T"),
    ("nitrogen_specific_heat", properties.nitrogen_specific_heat, dict(T=600.0), "T"),
]


def _all_validity():
    out = {}
    for module in MODULES:
        out.update(module.VALIDITY)
    return out


def test_every_validity_range_has_a_warning_case():
    covered = {(name, var) for name, _, _, var in WARN_CASES}
    expected = {(name, var) for name, ranges in _all_validity().items() for var in ranges}
    assert expected == covered


def test_validity_ranges_are_ordered_pairs():
    for name, ranges in _all_validity().items():
        for var, (lo, hi) in ranges.items():
            assert lo < hi, (name, var)


@pytest.mark.parametrize("name, func, kwargs, var", WARN_CASES, ids=[f"{c[0]}-{c[3]}" for c in WARN_CASES])
def test_warning_outside_validity_names_function_variable_value_and_range(name, func, kwargs, var):
    lo, hi = _all_validity()[name][var]
    with pytest.warns(CorrelationRangeWarning) as record:
        func(**kwargs)
    messages = [str(w.message) for w in record if issubclass(w.category, CorrelationRangeWarning)]
    ours = [m for m in messages if m.startswith(f"{name}: {var} = ")]
    assert ours, messages
    assert f"[{lo:g}, {hi:g}]" in ours[0]
    assert "outside the validity range" in ours[0]
    # the warning points at the caller (this file), not inside the package
    assert any(w.filename == __file__ for w in record)


@pytest.mark.parametrize("name, func, kwargs, var", WARN_CASES, ids=[f"{c[0]}-{c[3]}" for c in WARN_CASES])
def test_no_warning_with_check_false(name, func, kwargs, var):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = func(**kwargs, check=False)
    assert np.all(np.isfinite(out))


def test_warning_on_arrays_counts_offending_elements():
    with pytest.warns(CorrelationRangeWarning, match=r"Re = 3000 .*\(2 of 3 values\)"):
        internal.nusselt_laminar_entry_hausen([100.0, 3000.0, 4000.0], 100.0, 0.33, 0.032)


def test_correlation_range_warning_is_a_userwarning():
    assert issubclass(CorrelationRangeWarning, UserWarning)


# ----------------------------------------------------------------- ValueError

BAD_INPUTS = [
    (internal.nusselt_laminar_entry_hausen, dict(_VALID_ENTRY, Re=-1.0), "Re"),
    (internal.nusselt_laminar_entry_hausen, dict(_VALID_ENTRY, D=-0.032), "D"),
    (internal.nusselt_laminar_entry_hausen, dict(_VALID_ENTRY, Pr=np.nan), "Pr"),
    (internal.nusselt_laminar_entry_sieder_tate, dict(_VALID_ENTRY, mu_ratio=0.0), "mu_ratio"),
    (internal.nusselt_laminar_entry_baehr_stephan, dict(_VALID_ENTRY, L=0.0), "L"),
    (internal.nusselt_turbulent_colburn, dict(Re=-5.0e4, Pr=0.7), "Re"),
    (internal.nusselt_turbulent_dittus_boelter, dict(Re=5.0e4, Pr=-0.7), "Pr"),
    (internal.nusselt_turbulent_gnielinski, dict(Re=1.0e4, Pr=5.0, friction_factor=-0.03),
     "friction_factor"),
    (internal.nusselt_turbulent_gnielinski, dict(Re=np.inf, Pr=5.0), "Re"),
    (internal.friction_factor_smooth_petukhov, dict(Re=0.0), "Re"),
    (internal.nusselt_laminar_annulus, dict(diameter_ratio=1.5, wall="outer"), "diameter_ratio"),
    (generic.nusselt_fitted_power_law, dict(Re=-1.0, Pr=100.0, C=0.5, m=0.6), "Re"),
    (generic.nusselt_fitted_power_law, dict(Re=1.0, Pr=100.0, C=-0.5, m=0.6), "C"),
    (generic.nusselt_fitted_power_law, dict(Re=1.0, Pr=100.0, C=0.5, m=np.nan), "m"),
    (generic.nusselt_with_floor, dict(nu_forced=[1.0, np.nan], nu_free=1.0), "nu_forced"),
    (disc.nusselt_impinging_jet_martin, dict(Re=7692.0, Pr=71.0, D=0.002, r=-0.008, H=0.008), "r"),
    (disc.nusselt_disc_in_uniform_stream, dict(Re=-1.0e4, Pr=0.7), "Re"),
    (external.nusselt_cylinder_churchill_bernstein, dict(Re=1.0e4, Pr=0.0), "Pr"),
    (external.nusselt_cylinder_hilpert, dict(Re=-1.0e4, Pr=0.7), "Re"),
    (external.nusselt_flat_plate_laminar, dict(Re=np.nan, Pr=0.7), "Re"),
    (external.nusselt_flat_plate_churchill_ozoe, dict(Re=1.0e4, Pr=-1.0), "Pr"),
    (free.nusselt_horizontal_plate_upper_hot, dict(Ra=-1.0e6), "Ra"),
    (free.nusselt_horizontal_plate_lower_hot, dict(Ra=-1.0e6), "Ra"),
    (free.nusselt_horizontal_plate, dict(Ra=-1.0e6, surface_faces="up", surface_hotter=True), "Ra"),
    (free.nusselt_vertical_plate_churchill_chu, dict(Ra=1.0e8, Pr=np.nan), "Pr"),
    (free.nusselt_vertical_plate_churchill_chu_laminar, dict(Ra=-1.0e8, Pr=0.7), "Ra"),
    (free.nusselt_vertical_cylinder_popiel_churchill, dict(Ra=1.0e8, Pr=0.7, L=0.38, D=-0.05), "D"),
    (free.nusselt_vertical_cylinder_mcadams, dict(Ra=np.nan), "Ra"),
    (enclosure.conductivity_ratio_concentric_annulus_raithby_hollands,
     dict(Ra_L=100.0, Pr=0.7, D_i=0.046, D_o=0.035), "D_o"),
    (enclosure.conductivity_ratio_concentric_annulus_raithby_hollands,
     dict(Ra_L=-100.0, Pr=0.7, D_i=0.035, D_o=0.046), "Ra_L"),
    (enclosure.conductance_cylindrical_gap, dict(k=0.03, D_i=0.035, D_o=0.046, length=-0.1),
     "length"),
    (enclosure.conductance_cylindrical_gap, dict(k=0.03, D_i=-0.035, D_o=0.046, length=0.1), "D_i"),
    (radiation.exchange_factor_concentric_cylinders,
     dict(eps_inner=1.2, eps_outer=0.9, D_inner=0.035, D_outer=0.046), "eps_inner"),
    (radiation.exchange_factor_concentric_cylinders,
     dict(eps_inner=0.5, eps_outer=0.0, D_inner=0.035, D_outer=0.046), "eps_outer"),
    (radiation.exchange_factor_concentric_cylinders,
     dict(eps_inner=0.5, eps_outer=0.9, D_inner=0.05, D_outer=0.046), "D_inner"),
    (radiation.exchange_factor_to_large_enclosure, dict(eps=-0.1), "eps"),
    (radiation.radiation_coefficient_linearized, dict(T_s=-353.0, T_inf=298.0, F=0.9), "T_s"),
    (radiation.radiation_coefficient_linearized, dict(T_s=353.0, T_inf=298.0, F=1.5), "F"),
    (properties.air_density, dict(T=300.0, p=-1.0), "p"),
    (properties.air_dynamic_viscosity, dict(T=0.0), "T"),
    (properties.air_kinematic_viscosity, dict(T=-300.0), "T"),
    (properties.air_conductivity, dict(T=np.nan), "T"),
    (properties.air_specific_heat, dict(T=-1.0), "T"),
    (properties.air_prandtl, dict(T=-1.0), "T"),
    (properties.air_expansion_coefficient, dict(T=0.0), "T"),
    (properties.nitrogen_density, dict(T=300.0, p=0.0), "p"),
    (properties.nitrogen_dynamic_viscosity, dict(T=-1.0), "T"),
    (properties.nitrogen_kinematic_viscosity, dict(T=300.0, p=-6e5), "p"),
    (properties.nitrogen_conductivity, dict(T=-1.0), "T"),
    (properties.nitrogen_specific_heat, dict(T=np.inf), "T"),
    (properties.nitrogen_prandtl, dict(T=0.0), "T"),
    (REFERENCE_OIL.density, dict(T=-10.0), "T"),
    (REFERENCE_OIL.kinematic_viscosity, dict(T=np.nan), "T"),
    (REFERENCE_OIL.dynamic_viscosity, dict(T=0.0), "T"),
    (REFERENCE_OIL.specific_heat, dict(T=-1.0), "T"),
    (REFERENCE_OIL.specific_internal_energy, dict(T=-1.0), "T"),
    (REFERENCE_OIL.conductivity, dict(T=-1.0), "T"),
    (REFERENCE_OIL.prandtl, dict(T=-1.0), "T"),
    (REFERENCE_OIL.expansion_coefficient, dict(T=-1.0), "T"),
]


def _id(case):
    func, _, param = case
    return f"{getattr(func, '__qualname__', func)}-{param}"


@pytest.mark.parametrize("func, kwargs, param", BAD_INPUTS, ids=[_id(c) for c in BAD_INPUTS])
def test_bad_input_raises_valueerror_naming_parameter_and_value(func, kwargs, param):
    with pytest.raises(ValueError) as info:
        func(**kwargs)
    message = str(info.value)
    assert f"{param} = " in message
    assert "not allowed" in message


@pytest.mark.parametrize("func, kwargs, param", BAD_INPUTS, ids=[_id(c) for c in BAD_INPUTS])
def test_bad_input_is_not_checked_with_check_false(func, kwargs, param):
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        func(**kwargs, check=False)


def test_valueerror_message_names_the_offending_element_of_an_array():
    with pytest.raises(ValueError, match=re.escape("D = -2.0 is not allowed")):
        internal.nusselt_laminar_entry_hausen(1000.0, 100.0, 0.33, [0.03, -2.0, -3.0])


@pytest.mark.parametrize(
    "func, kwargs, param",
    [
        (internal.nusselt_laminar_annulus, dict(diameter_ratio=0.5, wall="middle"), "wall"),
        (free.nusselt_horizontal_plate_lower_hot, dict(Ra=1e6, method="vdi"), "method"),
        (free.nusselt_horizontal_plate, dict(Ra=1e6, surface_faces="sideways", surface_hotter=True),
         "surface_faces"),
        (free.nusselt_horizontal_plate,
         dict(Ra=1e6, surface_faces="up", surface_hotter=True, lower_method="x"), "lower_method"),
    ],
)
def test_unknown_literal_raises_even_with_check_false(func, kwargs, param):
    for check in (True, False):
        with pytest.raises(ValueError, match=f"{param} = "):
            func(**kwargs, check=check)


def test_vogel_temperature_below_c_raises():
    oil = dataclasses.replace(MIL_H_5606, viscosity_model="vogel")
    assert isinstance(oil, OilProperties)
    with pytest.raises(ValueError, match="T = 150.0 is not allowed with the Vogel law"):
        oil.kinematic_viscosity(150.0)
