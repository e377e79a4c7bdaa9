"""Free convection from immersed surfaces: horizontal plates, vertical plates and cylinders.

docs/model.md §7: the base of the damper (rt1) and the outer face of the guide
(g2) to ambient, the gas to the guide (air–g2) and to the reserve oil surface
(air–reco) use free convection on a horizontal surface, the form chosen by
the sign of ΔT; the rod outside (fixed in the test) uses free convection on
a vertical cylinder; the still-air reserve tube likewise.

Properties at the film temperature T_f = (T_s + T_inf)/2, beta = 1/T_f for
gases (docs/data.md §1). Ra = g beta |T_s - T_inf| L^3 / (nu alpha) with
the characteristic length stated per function.

References
----------
F. P. Incropera, D. P. DeWitt, T. L. Bergman, A. S. Lavine, *Fundamentals of
Heat and Mass Transfer*, 6th ed., Wiley 2007, ch. 9 (7th ed. 2011 for the
0.52 Ra^(1/5) lower-surface form). Equation numbers as quoted in
docs/data.md §1.4 and §1.6, tag [S]/[T]: verify in your copy.

Modules: :mod:`~correlations.free.horizontal` (horizontal plates: the upper-
and lower-face forms, chosen by orientation and the sign of ΔT) and
:mod:`~correlations.free.vertical` (vertical plates, Churchill–Chu, and
vertical cylinders, Popiel–Churchill and McAdams).
"""

from . import horizontal as _horizontal
from . import vertical as _vertical
from .horizontal import (
    nusselt_horizontal_plate,
    nusselt_horizontal_plate_lower_hot,
    nusselt_horizontal_plate_upper_hot,
)
from .vertical import (
    POPIEL_CHURCHILL_RA_FLOOR,
    nusselt_vertical_cylinder_mcadams,
    nusselt_vertical_cylinder_popiel_churchill,
    nusselt_vertical_plate_churchill_chu,
    nusselt_vertical_plate_churchill_chu_laminar,
)

__all__ = [
    "VALIDITY",
    "POPIEL_CHURCHILL_RA_FLOOR",
    "nusselt_horizontal_plate_upper_hot",
    "nusselt_horizontal_plate_lower_hot",
    "nusselt_horizontal_plate",
    "nusselt_vertical_plate_churchill_chu",
    "nusselt_vertical_plate_churchill_chu_laminar",
    "nusselt_vertical_cylinder_popiel_churchill",
    "nusselt_vertical_cylinder_mcadams",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals. The
#: union of the modules' ``VALIDITY``.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {**_horizontal.VALIDITY, **_vertical.VALIDITY}
