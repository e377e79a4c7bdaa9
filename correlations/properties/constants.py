"""Constants and helpers shared by the oil, air and nitrogen properties.

Temperatures in kelvin, SI units (docs/data.md §2–§3; docs/model.md §5).
"""

from __future__ import annotations

import numpy as np

from .._checks import require_positive

__all__ = [
    "T_15C",
    "T_20C",
    "BTU_PER_LB_F",
    "STANDARD_ATMOSPHERE",
    "GAS_CONSTANT_AIR",
    "GAS_CONSTANT_AIR_DRY",
    "GAS_CONSTANT_NITROGEN",
]

#: 15 °C and 20 °C in kelvin.
T_15C = 288.15
T_20C = 293.15
#: 1 BTU/(lb °F) in J/(kg K) (International Table BTU, exact).
BTU_PER_LB_F = 4186.8
#: Standard atmosphere [Pa].
STANDARD_ATMOSPHERE = 101325.0
#: Specific gas constant of air [J/(kg K)], as used by Ramos et al. (2005),
#: nomenclature "R air constant, = 287 J/kg K" (docs/model.md §5).
GAS_CONSTANT_AIR = 287.0
#: Specific gas constant of dry air [J/(kg K)], 8.314462618 / 0.0289647,
#: used by :func:`air_density` (docs/data.md §3).
GAS_CONSTANT_AIR_DRY = 287.05
#: Specific gas constant of N₂ [J/(kg K)], 8.314462618 / 0.0280134 (docs/model.md §5).
GAS_CONSTANT_NITROGEN = 296.8


def _check_T(func: str, T: np.ndarray) -> None:
    require_positive(func, "T", T)


def _sutherland(T: np.ndarray, x0: float, T0: float, S: float) -> np.ndarray:
    return x0 * (T / T0) ** 1.5 * (T0 + S) / (T + S)

