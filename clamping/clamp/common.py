"""What the clamp modules share: targets, contact-conductance data, tolerance, error, field checks.

Frames and targets: :mod:`clamping.clamp`; the conductance data: docs/data.md §6.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Self

import numpy as np

__all__ = [
    "ABS_TOL_M",
    "AXIAL_TARGETS",
    "FACE_TARGETS",
    "CONTACT_CONDUCTANCE_DEFAULT",
    "CONTACT_CONDUCTANCE_RANGE",
    "TARGETS",
    "ClampError",
    "Target",
]

Target = str
"""The damper part a clamp grips: the name of a part of the damper's layout (``rod``, ``reserve_tube``, ``base``,
``pressure_tube``...). The composition layer checks it against the layout's parts (:func:`validate_clamps`)."""

TARGETS: tuple[str, ...] = ("rod", "reserve_tube", "base")
"""The twin-tube's usual targets (any part of a layout is allowed)."""

FACE_TARGETS: tuple[str, ...] = ("base",)
"""Targets gripped by a face (the whole contact conductance goes to that part's volume; no position)."""

AXIAL_TARGETS: tuple[str, ...] = ("rod", "reserve_tube")
"""The twin-tube's axial targets; every target not in :data:`FACE_TARGETS` is gripped over an axial interval."""

CONTACT_CONDUCTANCE_DEFAULT: float = 3000.0
"""Default contact conductance h_c [W/m² K].

[A] Recommendation of docs/data.md §6 for a bolted or clamped steel–steel
joint in air, based on Incropera Table 3.1 (stainless steel, R'' = 0.7–25e-4
m² K/W), the Cooper–Mikic–Yovanovich plastic-contact estimate (≈ 3e3 W/m² K
at 1 MPa for turned steel) and Jungnickel (2010) (≈ 1.7e4 W/m² K). It is
uncertain by an order of magnitude: treat it as a calibration parameter.
"""

CONTACT_CONDUCTANCE_RANGE: tuple[float, float] = (500.0, 20_000.0)
"""Documented plausible range of h_c [W/m² K] (docs/data.md §6, [A]).

Values outside it are accepted (oily interfaces reach 1e4–1e5 W/m² K); the
range is documentation, not a limit.
"""

ABS_TOL_M: float = 1e-9
"""Absolute tolerance on axial positions [m] (1 nm).

Used when checking that a contact lies inside its part and whether two
contacts overlap, so that a contact placed flush with a part's end (computed
as ``L - l/2 + l/2``) or two contacts that touch are not refused for a
rounding error.
"""


class ClampError(ValueError):
    """An invalid clamp description or an inconsistent set of clamps."""


# --------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------


def _fmt(value: Any) -> str:
    return repr(value)


def _real(owner: str, field: str, value: Any, unit: str) -> float:
    """Coerce ``value`` to a finite float, refusing bools, strings, NaN, inf."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} is not a number; "
            f"allowed: a finite number [{unit}]"
        )
    out = float(value)
    if not math.isfinite(out):
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} is not finite; allowed: a finite number [{unit}]"
        )
    return out


def _positive(owner: str, field: str, value: Any, unit: str) -> float:
    out = _real(owner, field, value, unit)
    if out <= 0.0:
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} {unit}; allowed: finite and > 0 {unit}"
        )
    return out


def _non_negative(owner: str, field: str, value: Any, unit: str, hint: str = "") -> float:
    out = _real(owner, field, value, unit)
    if out < 0.0:
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} {unit}; "
            f"allowed: finite and >= 0 {unit}{hint}"
        )
    return out


def _temperature(owner: str, field: str, value: Any) -> float | None:
    if value is None:
        return None
    return _positive(owner, field, value, "K")


def _set(obj: object, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


class _WithMixin:
    """``with_(**changes)``: a validated copy (``dataclasses.replace``)."""

    def with_(self, **changes: Any) -> Self:
        """Return a copy with ``changes`` applied, validated again.

        Equivalent to ``dataclasses.replace(self, **changes)``.
        """
        return dataclasses.replace(self, **changes)  # type: ignore[type-var, no-any-return]
