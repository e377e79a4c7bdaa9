"""Heat-transfer correlations and fluid properties for the thermal model of a twin-tube damper.

A plain library (numpy only): one pure, vectorised function per correlation,
SI units, temperatures in kelvin. Each function takes ``check: bool = True``;
with check=True bad input raises ValueError and an input outside the
correlation's validity range (the module-level ``VALIDITY`` dicts, merged in
:data:`VALIDITY` here) issues :class:`CorrelationRangeWarning`; the time loop
calls them with check=False.

Which correlation serves which pair of the model: docs/model.md §7;
:mod:`correlations.registry` picks one by name.

Modules: :mod:`~correlations.dimensionless`, :mod:`~correlations.properties`,
:mod:`~correlations.generic` (the fitted power law of Ramos et al. 2005, the
free-convection floor), :mod:`~correlations.internal`,
:mod:`~correlations.external`, :mod:`~correlations.disc`,
:mod:`~correlations.free`, :mod:`~correlations.enclosure`,
:mod:`~correlations.radiation`, :mod:`~correlations.registry`,
:mod:`~correlations.validity` (the fraction of a run outside a range).

Examples
--------
>>> import correlations as c
>>> Nu = c.nusselt_cylinder_churchill_bernstein(6071.0, 0.70)
>>> round(float(c.nusselt_to_h(Nu, 0.030, 0.0127)), 1)
96.0
"""

from .dimensionless import STANDARD_GRAVITY, grashof, nusselt_to_h, prandtl, rayleigh, reynolds
from .disc import (
    SIBULKIN_DISC_CONSTANT,
    nusselt_disc_in_uniform_stream,
    nusselt_disc_regime,
    nusselt_disc_stagnation_laminar,
    nusselt_impinging_jet_martin,
)
from .enclosure import (
    RAITHBY_HOLLANDS_RA_CONDUCTION,
    conductance_cylindrical_gap,
    conductivity_ratio_concentric_annulus_raithby_hollands,
    rayleigh_modified_concentric_annulus,
)
from .exceptions import CorrelationRangeWarning
from .external import (
    HILPERT_TABLE,
    nusselt_cylinder_churchill_bernstein,
    nusselt_cylinder_hilpert,
    nusselt_flat_plate_churchill_ozoe,
    nusselt_flat_plate_laminar,
)
from .free import (
    POPIEL_CHURCHILL_RA_FLOOR,
    nusselt_horizontal_plate,
    nusselt_horizontal_plate_lower_hot,
    nusselt_horizontal_plate_upper_hot,
    nusselt_vertical_cylinder_mcadams,
    nusselt_vertical_cylinder_popiel_churchill,
    nusselt_vertical_plate_churchill_chu,
    nusselt_vertical_plate_churchill_chu_laminar,
)
from .generic import nusselt_combined_churchill_usagi, nusselt_fitted_power_law, nusselt_with_floor
from .internal import (
    ANNULUS_TABLE_DIAMETER_RATIO,
    ANNULUS_TABLE_NU_INNER,
    ANNULUS_TABLE_NU_OUTER,
    RE_LAMINAR_LIMIT,
    RE_TURBULENT_ONSET,
    friction_factor_smooth_petukhov,
    nusselt_internal_regime,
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
from .properties import (
    BTU_PER_LB_F,
    GAS_CONSTANT_AIR,
    GAS_CONSTANT_AIR_DRY,
    GAS_CONSTANT_NITROGEN,
    MIL_H_5606,
    REFERENCE_OIL,
    STANDARD_ATMOSPHERE,
    T_15C,
    T_20C,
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
from .radiation import (
    STEFAN_BOLTZMANN,
    exchange_factor_concentric_cylinders,
    exchange_factor_to_large_enclosure,
    radiation_coefficient_linearized,
)
from .registry import (
    KINDS,
    REGISTRY,
    CorrelationEntry,
    get_correlation,
    register_correlation,
    unregister_correlation,
)
from .validity import fraction_outside_validity, horizontal_plate_groups, outside_validity, validity_range
from . import disc as _disc
from . import enclosure as _enclosure
from . import external as _external
from . import free as _free
from . import generic as _generic
from . import internal as _internal
from . import properties as _properties
from . import radiation as _radiation

#: All validity ranges, {function or property: {variable: (lo, hi)}}.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    **_generic.VALIDITY,
    **_internal.VALIDITY,
    **_disc.VALIDITY,
    **_external.VALIDITY,
    **_free.VALIDITY,
    **_enclosure.VALIDITY,
    **_radiation.VALIDITY,
    **_properties.VALIDITY,
}

__all__ = [
    # warnings and ranges
    "CorrelationRangeWarning",
    "VALIDITY",
    # dimensionless groups
    "STANDARD_GRAVITY",
    "reynolds",
    "prandtl",
    "grashof",
    "rayleigh",
    "nusselt_to_h",
    # properties
    "T_15C",
    "T_20C",
    "BTU_PER_LB_F",
    "STANDARD_ATMOSPHERE",
    "GAS_CONSTANT_AIR",
    "GAS_CONSTANT_AIR_DRY",
    "GAS_CONSTANT_NITROGEN",
    "OilProperties",
    "REFERENCE_OIL",
    "MIL_H_5606",
    "air_density",
    "air_dynamic_viscosity",
    "air_kinematic_viscosity",
    "air_conductivity",
    "air_specific_heat",
    "air_prandtl",
    "air_expansion_coefficient",
    "nitrogen_density",
    "nitrogen_dynamic_viscosity",
    "nitrogen_kinematic_viscosity",
    "nitrogen_conductivity",
    "nitrogen_specific_heat",
    "nitrogen_prandtl",
    # generic
    "nusselt_fitted_power_law",
    "nusselt_with_floor",
    "nusselt_combined_churchill_usagi",
    # internal flow
    "ANNULUS_TABLE_DIAMETER_RATIO",
    "ANNULUS_TABLE_NU_INNER",
    "ANNULUS_TABLE_NU_OUTER",
    "nusselt_laminar_tube_constant_wall_temperature",
    "nusselt_laminar_tube_constant_heat_flux",
    "nusselt_laminar_entry_hausen",
    "nusselt_laminar_entry_sieder_tate",
    "nusselt_laminar_entry_baehr_stephan",
    "nusselt_turbulent_colburn",
    "nusselt_turbulent_dittus_boelter",
    "nusselt_turbulent_gnielinski",
    "friction_factor_smooth_petukhov",
    "nusselt_laminar_annulus",
    "nusselt_internal_regime",
    "RE_LAMINAR_LIMIT",
    "RE_TURBULENT_ONSET",
    # disc
    "nusselt_impinging_jet_martin",
    "nusselt_disc_in_uniform_stream",
    "nusselt_disc_stagnation_laminar",
    "nusselt_disc_regime",
    "SIBULKIN_DISC_CONSTANT",
    # validity over a run
    "validity_range",
    "outside_validity",
    "fraction_outside_validity",
    "horizontal_plate_groups",
    # external forced
    "HILPERT_TABLE",
    "nusselt_cylinder_churchill_bernstein",
    "nusselt_cylinder_hilpert",
    "nusselt_flat_plate_laminar",
    "nusselt_flat_plate_churchill_ozoe",
    # free convection
    "POPIEL_CHURCHILL_RA_FLOOR",
    "nusselt_horizontal_plate_upper_hot",
    "nusselt_horizontal_plate_lower_hot",
    "nusselt_horizontal_plate",
    "nusselt_vertical_plate_churchill_chu",
    "nusselt_vertical_plate_churchill_chu_laminar",
    "nusselt_vertical_cylinder_popiel_churchill",
    "nusselt_vertical_cylinder_mcadams",
    # enclosure
    "RAITHBY_HOLLANDS_RA_CONDUCTION",
    "conductivity_ratio_concentric_annulus_raithby_hollands",
    "conductance_cylindrical_gap",
    "rayleigh_modified_concentric_annulus",
    # radiation
    "STEFAN_BOLTZMANN",
    "exchange_factor_concentric_cylinders",
    "exchange_factor_to_large_enclosure",
    "radiation_coefficient_linearized",
    # registry
    "KINDS",
    "REGISTRY",
    "CorrelationEntry",
    "get_correlation",
    "register_correlation",
    "unregister_correlation",
]
