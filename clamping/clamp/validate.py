"""A set of clamps checked against the parts of a damper (names, targets, extents, overlaps).

See :mod:`clamping.clamp` (docs/model.md §9).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from .common import ABS_TOL_M, ClampError, _fmt
from .contact import Clamp

__all__ = ["validate_clamps"]


def validate_clamps(
    clamps: Iterable[Clamp],
    part_extents: Mapping[str, tuple[float, float] | None],
) -> tuple[Clamp, ...]:
    """Check a set of clamps against the parts of a damper.

    Parameters
    ----------
    clamps : iterable of Clamp
    part_extents : mapping
        target → (z_min, z_max) [m] of the part available on the damper, in
        the target's frame. For ``"base"`` only the presence of the key
        matters (its value may be None).

    Returns
    -------
    tuple of Clamp
        The clamps, unchanged, if all checks pass.

    Raises
    ------
    ClampError
        Listing every problem (one line, joined by "; "), each naming the clamps concerned: duplicate
        names; a clamp on a part that is not there (target missing from
        ``part_extents``); a contact outside its part; two contacts that
        overlap on the same target by more than :data:`ABS_TOL_M` (touching
        is allowed); two clamps on the base (they would claim the same face).

    Examples
    --------
    >>> from clamping.clamp import FixturePath
    >>> f = FixturePath(0.1, 1e-3, 45.0)
    >>> a = Clamp("a", "rod", 0.39, 0.02, fixture=f)
    >>> b = Clamp("b", "rod", 0.37, 0.02, fixture=f)   # [0.36, 0.38]: touches a
    >>> len(validate_clamps([a, b], {"rod": (0.0, 0.4)}))
    2
    """
    clamps = tuple(clamps)
    problems: list[str] = []
    for c in clamps:
        if not isinstance(c, Clamp):
            raise ClampError(f"validate_clamps: {_fmt(c)} is not a Clamp")

    seen: dict[str, int] = {}
    for c in clamps:
        seen[c.name] = seen.get(c.name, 0) + 1
    for name, n in seen.items():
        if n > 1:
            problems.append(f"clamp name {name!r} is used {n} times; names must be unique")

    for c in clamps:
        if c.target not in part_extents:
            problems.append(
                f"{c.owner}: target {c.target!r} is not a part of this damper "
                f"(available: {', '.join(repr(k) for k in part_extents) or 'none'})"
            )
            continue
        if not c.is_axial:
            continue
        ext = part_extents[c.target]
        try:
            z_min, z_max = (float(v) for v in ext)  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise ClampError(
                f"validate_clamps: part_extents[{c.target!r}] = {_fmt(ext)} is not a (z_min, z_max) pair"
            ) from None
        if not (math.isfinite(z_min) and math.isfinite(z_max) and z_min < z_max):
            raise ClampError(
                f"validate_clamps: part_extents[{c.target!r}] = {_fmt(ext)} is not allowed; "
                "allowed: finite z_min < z_max [m]"
            )
        z_lo, z_hi = c.interval()
        if z_lo < z_min - ABS_TOL_M or z_hi > z_max + ABS_TOL_M:
            half = 0.5 * float(c.contact_length or 0.0)
            lo_ok, hi_ok = z_min + half, z_max - half
            allowed = (f"{_g(lo_ok)} <= position_m <= {_g(hi_ok)} m" if lo_ok <= hi_ok
                       else f"contact_length_m <= {_g(z_max - z_min)} m")
            problems.append(
                f"{c.owner}: position_m = {_g(c.position)} m with contact_length_m = {_g(c.contact_length)} m puts "
                f"the contact at [{_g(z_lo)}, {_g(z_hi)}] m, outside the {c.target!r} part's extent "
                f"[{_g(z_min)}, {_g(z_max)}] m; allowed: {allowed}"
            )

    for i, a in enumerate(clamps):
        for b in clamps[i + 1 :]:
            if a.target != b.target:
                continue
            if not a.is_axial:
                problems.append(
                    f"{a.owner} and {b.owner} both grip the 'base' face: "
                    "two clamps claiming the same surface twice"
                )
                continue
            (a_lo, a_hi), (b_lo, b_hi) = a.interval(), b.interval()
            overlap = min(a_hi, b_hi) - max(a_lo, b_lo)
            if overlap > ABS_TOL_M:
                problems.append(
                    f"{a.owner} [{a_lo!r}, {a_hi!r}] m and {b.owner} [{b_lo!r}, {b_hi!r}] m overlap "
                    f"by {overlap!r} m on {a.target!r}: two clamps claiming the same surface twice"
                )
    if problems:
        raise ClampError("; ".join(problems))
    return clamps


def _g(x) -> str:
    """A length for a message: 6 significant digits, no float noise (``0.3875``, not ``0.38749999999999996``)."""
    return f"{float(x):.6g}"
