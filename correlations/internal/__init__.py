"""Internal forced convection: circular tubes and concentric annuli.

Used for the oil in the pressure-tube bore (bump chamber, D = D_pt,i), in the
rebound-chamber annulus around the rod and in the reserve annulus (D_h =
D_o - D_i), docs/model.md §7. The damper's oil flow is laminar or transitional
(Re ≲ 2000) with Pr = 50–1000 (docs/data.md §1.2), so the laminar-entry
forms matter most; the turbulent ones serve the cross-checks.

All Nusselt numbers are averages over the tube length L, based on the
(hydraulic) diameter, with properties at the bulk mean temperature (the
viscosity ratio of Sieder–Tate at the wall), docs/data.md §1.

References
----------
F. P. Incropera, D. P. DeWitt, T. L. Bergman, A. S. Lavine, *Fundamentals of
Heat and Mass Transfer*, 6th ed., Wiley 2007, ch. 8 (7th ed. 2011 for
Baehr–Stephan). Equation and table numbers are those of the 6th edition as
quoted in docs/data.md §1.1–1.2, tag [T]: verify them in your copy.
The ``ht`` library (C. Bell, 1.2.0) implements the same formulas and is the
test oracle (individual functions, never its ``Nu_conv_internal`` dispatcher,
whose laminar-entry names point at the wrong functions).

Modules: :mod:`~correlations.internal.laminar` (tubes: fully developed and
developing laminar flow), :mod:`~correlations.internal.turbulent` (smooth
tubes), :mod:`~correlations.internal.annulus` (laminar concentric annuli,
Incropera Table 8.2) and :mod:`~correlations.internal.regime` (the
regime-aware blend the damper model uses).
"""

from . import annulus as _annulus
from . import laminar as _laminar
from . import regime as _regime
from . import turbulent as _turbulent
from .annulus import (
    ANNULUS_TABLE_DIAMETER_RATIO,
    ANNULUS_TABLE_NU_INNER,
    ANNULUS_TABLE_NU_OUTER,
    nusselt_laminar_annulus,
)
from .laminar import (
    nusselt_laminar_entry_baehr_stephan,
    nusselt_laminar_entry_hausen,
    nusselt_laminar_entry_sieder_tate,
    nusselt_laminar_tube_constant_heat_flux,
    nusselt_laminar_tube_constant_wall_temperature,
)
from .regime import RE_LAMINAR_LIMIT, RE_TURBULENT_ONSET, nusselt_internal_regime
from .turbulent import (
    friction_factor_smooth_petukhov,
    nusselt_turbulent_colburn,
    nusselt_turbulent_dittus_boelter,
    nusselt_turbulent_gnielinski,
)

__all__ = [
    "VALIDITY",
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
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals; a value
#: outside gives a CorrelationRangeWarning when check=True. Sources in the
#: docstring of each function. The union of the modules' ``VALIDITY``.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    **_laminar.VALIDITY,
    **_turbulent.VALIDITY,
    **_annulus.VALIDITY,
    **_regime.VALIDITY,
}
