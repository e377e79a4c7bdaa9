"""Fluid properties: damper oil, air at 1 atm, and the nitrogen gas charge.

Temperatures in kelvin, SI units throughout (the oil viscosity laws work in
cSt = mm²/s internally, as they are published, and return m²/s).

Sources (docs/data.md §2–§3; provenance tags as there: [S] sourced,
[T] textbook-standard, [C] computed, [A] assumed, [U] unverified):

* oil viscosity: Walther / ASTM D341 simple form [S], Vogel [T];
* oil density: linear expansion, α = 7·10⁻⁴ 1/K (Incropera Table A.5,
  engine oil, β = 0.70·10⁻³ 1/K) [S], ρ₁₅ = 870 kg/m³ [A];
* oil c_p: Watson–Nelson / Cragoe (API Technical Data Book) [S];
* oil k: 0.133 − 7·10⁻⁵ (T − 293.15) W/m K, ±10 % [A] (recommendation of
  docs/data.md §2.4; the §2.5 table uses Cragoe's 1/SG form instead, which
  differs by < 0.5 % over −30…120 °C);
* air: Sutherland's laws [T] (F. M. White, *Viscous Fluid Flow*, 2nd ed.,
  McGraw-Hill 1991, Tables 1-2 and 1-3), ideal gas, linear c_p [T];
  within 2 % of CoolProp 250–450 K (docs/data.md §3, tested);
* nitrogen: Sutherland's laws with White's N₂ constants [T/U], c_p = 1040
  J/kg K [C].

Modules: :mod:`~correlations.properties.oil` (:class:`OilProperties` and the
two oils), :mod:`~correlations.properties.oil_viscosity` (its Walther and
Vogel viscosity laws and their fits), :mod:`~correlations.properties.air`,
:mod:`~correlations.properties.nitrogen` and
:mod:`~correlations.properties.constants` (the constants they share).
"""

from . import air as _air
from . import nitrogen as _nitrogen
from . import oil as _oil
from .air import (
    air_conductivity,
    air_density,
    air_dynamic_viscosity,
    air_expansion_coefficient,
    air_kinematic_viscosity,
    air_prandtl,
    air_specific_heat,
)
from .constants import (
    BTU_PER_LB_F,
    GAS_CONSTANT_AIR,
    GAS_CONSTANT_AIR_DRY,
    GAS_CONSTANT_NITROGEN,
    STANDARD_ATMOSPHERE,
    T_15C,
    T_20C,
)
from .nitrogen import (
    nitrogen_conductivity,
    nitrogen_density,
    nitrogen_dynamic_viscosity,
    nitrogen_kinematic_viscosity,
    nitrogen_prandtl,
    nitrogen_specific_heat,
)
from .oil import MIL_H_5606, REFERENCE_OIL, OilProperties

__all__ = [
    "VALIDITY",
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
]

#: Validity ranges {property: {variable: (lo, hi)}}, closed intervals, T in K
#: (the union of the modules' ``VALIDITY``).
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    **_oil.VALIDITY,
    **_air.VALIDITY,
    **_nitrogen.VALIDITY,
}
