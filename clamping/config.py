"""Clamps from and to plain dicts (a TOML ``[[clamp]]`` table array).

Keys carry their units. A clamp table::

    [[clamp]]
    name = "rod_top"
    target = "rod"                       # "rod", "reserve_tube" or "base"
    position_m = 0.3875                  # contact centre; not for "base"
    contact_length_m = 0.025             # not for "base"
    contact_conductance_W_m2K = 3000.0   # optional, default 3000
    # contact_perimeter_m = 0.03         # optional, rod / reserve_tube only
    # contact_area_m2 = 1e-3             # optional, overrides perimeter x length
    fixture = {length_m = 0.1, area_m2 = 1e-3, conductivity_W_mK = 45.0}
    machine = {kind = "boundary"}        # T_K optional: absent = ambient
    # machine = {kind = "mass", heat_capacity_J_K = 2170.0, hA_room_W_K = 0.5}

TOML has no null: an optional value is written by leaving its key out, and
:func:`clamp_to_dict` leaves out every value that is None, so that
``clamp_from_dict(clamp_to_dict(c)) == c``.
"""

from __future__ import annotations

import re

from collections.abc import Mapping
from typing import Any

from .clamp import (
    FACE_TARGETS,
    TARGETS,
    Clamp,
    ClampError,
    FixturePath,
    Machine,
    MachineBoundary,
    MachineMass,
)

__all__ = [
    "CLAMP_KEYS",
    "FIXTURE_KEYS",
    "MACHINE_KEYS",
    "clamp_from_dict",
    "clamp_to_dict",
    "clamps_from_dicts",
]

CLAMP_KEYS: tuple[str, ...] = (
    "name",
    "target",
    "position_m",
    "contact_length_m",
    "contact_conductance_W_m2K",
    "contact_perimeter_m",
    "contact_area_m2",
    "fixture",
    "machine",
)
"""Allowed keys of a clamp table."""

_CLAMP_REQUIRED: tuple[str, ...] = ("name", "target", "fixture")

FIXTURE_KEYS: tuple[str, ...] = ("length_m", "area_m2", "conductivity_W_mK", "name")
"""Allowed keys of a clamp's ``fixture`` table (``name`` optional)."""

_FIXTURE_REQUIRED: tuple[str, ...] = ("length_m", "area_m2", "conductivity_W_mK")

MACHINE_KEYS: dict[str, tuple[str, ...]] = {
    "boundary": ("kind", "T_K"),
    "mass": ("kind", "heat_capacity_J_K", "hA_room_W_K", "T_initial_K"),
}
"""Allowed keys of a clamp's ``machine`` table, by ``kind``."""

_MACHINE_REQUIRED: dict[str, tuple[str, ...]] = {
    "boundary": ("kind",),
    "mass": ("kind", "heat_capacity_J_K", "hA_room_W_K"),
}


def _check_keys(
    where: str, d: Any, allowed: tuple[str, ...], required: tuple[str, ...]
) -> None:
    if not isinstance(d, Mapping):
        raise ClampError(f"{where}: expected a table (dict), got {d!r}")
    unknown = [k for k in d if k not in allowed]
    if unknown:
        raise ClampError(
            f"{where}: unknown key(s) {', '.join(repr(k) for k in unknown)}; "
            f"allowed keys: {', '.join(allowed)}"
        )
    missing = [k for k in required if k not in d]
    if missing:
        raise ClampError(
            f"{where}: missing required key(s) {', '.join(repr(k) for k in missing)}"
        )


# attribute of the Python objects -> key of the [[clamp]] table, for messages in the table's terms
_CLAMP_FIELDS = {"position": "position_m", "contact_length": "contact_length_m",
                 "contact_conductance": "contact_conductance_W_m2K", "contact_perimeter": "contact_perimeter_m",
                 "contact_area_override": "contact_area_m2"}
_FIXTURE_FIELDS = {"length": "length_m", "area": "area_m2", "conductivity": "conductivity_W_mK"}
_MACHINE_FIELDS = {"T": "T_K", "heat_capacity": "heat_capacity_J_K", "hA_room": "hA_room_W_K",
                   "T_initial": "T_initial_K"}
_OWNER = re.compile(r"^(?:fixture(?: '[^']*')?|clamp '[^']*'|Clamp|FixturePath|MachineMass|MachineBoundary): ")


def _in_table_terms(where: str, exc: ClampError, fields: dict, prefix: str = "") -> ClampError:
    """``exc`` of a clamping object re-worded for a ``[[clamp]]`` table: its own owner prefix replaced by
    ``where`` and its attribute names by the table's keys (``fixture: length = -0.1 m`` ->
    ``clamp 'a': fixture.length_m = -0.1 m``)."""
    msg = _OWNER.sub("", str(exc), count=1)
    for attr in sorted(fields, key=len, reverse=True):
        msg = re.sub(rf"(?<![\w.]){re.escape(attr)}(?= = | is missing| and )", prefix + fields[attr], msg)
    return ClampError(f"{where}: {msg}")


def _fixture_from_dict(where: str, d: Any) -> FixturePath:
    _check_keys(f"{where}: fixture", d, FIXTURE_KEYS, _FIXTURE_REQUIRED)
    try:
        return FixturePath(
            length=d["length_m"],
            area=d["area_m2"],
            conductivity=d["conductivity_W_mK"],
            name=d.get("name", ""),
        )
    except ClampError as exc:
        raise _in_table_terms(where, exc, _FIXTURE_FIELDS, "fixture.") from None


def _machine_from_dict(where: str, d: Any) -> Machine:
    clamp_where = where
    where = f"{where}: machine"
    if not isinstance(d, Mapping):
        raise ClampError(f"{where}: expected a table (dict), got {d!r}")
    if "kind" not in d:
        raise ClampError(
            f"{where}: missing required key 'kind'; allowed kinds: "
            + ", ".join(repr(k) for k in MACHINE_KEYS)
        )
    kind = d["kind"]
    if kind not in MACHINE_KEYS:
        raise ClampError(
            f"{where}: kind = {kind!r} is unknown; allowed kinds: "
            + ", ".join(repr(k) for k in MACHINE_KEYS)
        )
    _check_keys(f"{where} (kind {kind!r})", d, MACHINE_KEYS[kind], _MACHINE_REQUIRED[kind])
    try:
        if kind == "boundary":
            return MachineBoundary(T=d.get("T_K"))
        return MachineMass(
            heat_capacity=d["heat_capacity_J_K"],
            hA_room=d["hA_room_W_K"],
            T_initial=d.get("T_initial_K"),
        )
    except ClampError as exc:
        raise _in_table_terms(clamp_where, exc, _MACHINE_FIELDS, "machine.") from None


def clamp_from_dict(d: Mapping[str, Any]) -> Clamp:
    """Build a :class:`~clamping.clamp.Clamp` from a plain dict.

    Parameters
    ----------
    d : mapping
        One ``[[clamp]]`` table; keys in :data:`CLAMP_KEYS` (units in the key
        names). Required: ``name``, ``target``, ``fixture``, and for
        ``"rod"`` / ``"reserve_tube"`` also ``position_m`` and
        ``contact_length_m``. ``machine`` defaults to
        ``{kind = "boundary"}`` (a sink at the ambient temperature).

    Raises
    ------
    ClampError
        Naming the unknown key (with the allowed keys), the missing key, or
        the invalid value.

    Examples
    --------
    >>> c = clamp_from_dict({
    ...     "name": "base", "target": "base",
    ...     "fixture": {"length_m": 0.08, "area_m2": 1.5e-3, "conductivity_W_mK": 45.0},
    ...     "machine": {"kind": "boundary", "T_K": 298.15},
    ... })
    >>> c.machine
    MachineBoundary(T=298.15)
    >>> try:
    ...     clamp_from_dict({"name": "x", "target": "rod", "lenght_m": 1})
    ... except ValueError as exc:
    ...     print(str(exc).split(";")[0])
    clamp 'x': unknown key(s) 'lenght_m'
    """
    if not isinstance(d, Mapping):
        raise ClampError(f"clamp: expected a table (dict), got {d!r}")
    name = d.get("name")
    where = f"clamp {name!r}" if isinstance(name, str) else "clamp"
    target = d.get("target")
    required = _CLAMP_REQUIRED
    if "target" in d and (not isinstance(target, str) or not target.isidentifier()):
        raise ClampError(f"{where}: target = {target!r} is not allowed; allowed: the name of a part of the damper "
                         f"(e.g. {', '.join(repr(t) for t in TARGETS)})")
    if target not in FACE_TARGETS:
        required = required + ("position_m", "contact_length_m")
    _check_keys(where, d, CLAMP_KEYS, required)
    fixture = _fixture_from_dict(where, d["fixture"])
    machine = _machine_from_dict(where, d.get("machine", {"kind": "boundary"}))
    kwargs: dict[str, Any] = {}
    if "contact_conductance_W_m2K" in d:
        kwargs["contact_conductance"] = d["contact_conductance_W_m2K"]
    try:
        return Clamp(
            name,  # type: ignore[arg-type]
            target,
            position=d.get("position_m"),
            contact_length=d.get("contact_length_m"),
            fixture=fixture,
            machine=machine,
            contact_perimeter=d.get("contact_perimeter_m"),
            contact_area_override=d.get("contact_area_m2"),
            **kwargs,
        )
    except ClampError as exc:
        raise _in_table_terms(where, exc, _CLAMP_FIELDS) from None


def clamps_from_dicts(tables: Any) -> tuple[Clamp, ...]:
    """Build clamps from a list of tables (the ``[[clamp]]`` array).

    Each table goes through :func:`clamp_from_dict`; the set is not checked
    against a damper here (see :func:`~clamping.clamp.validate_clamps`).
    """
    if isinstance(tables, Mapping) or isinstance(tables, (str, bytes)):
        raise ClampError(f"clamps: expected a list of tables, got {tables!r}")
    return tuple(clamp_from_dict(t) for t in tables)


def clamp_to_dict(clamp: Clamp) -> dict[str, Any]:
    """The inverse of :func:`clamp_from_dict`: a plain dict, None values left out.

    Examples
    --------
    >>> from clamping.clamp import FixturePath
    >>> c = Clamp("rod_top", "rod", 0.3875, 0.025, fixture=FixturePath(0.1, 1e-3, 45.0))
    >>> d = clamp_to_dict(c)
    >>> d["machine"]
    {'kind': 'boundary'}
    >>> clamp_from_dict(d) == c
    True
    """
    if not isinstance(clamp, Clamp):
        raise ClampError(f"clamp_to_dict: {clamp!r} is not a Clamp")
    out: dict[str, Any] = {"name": clamp.name, "target": clamp.target}
    optional = {
        "position_m": clamp.position,
        "contact_length_m": clamp.contact_length,
    }
    out.update({k: v for k, v in optional.items() if v is not None})
    out["contact_conductance_W_m2K"] = clamp.contact_conductance
    if clamp.contact_perimeter is not None:
        out["contact_perimeter_m"] = clamp.contact_perimeter
    if clamp.contact_area_override is not None:
        out["contact_area_m2"] = clamp.contact_area_override
    f = clamp.fixture
    fixture: dict[str, Any] = {
        "length_m": f.length,
        "area_m2": f.area,
        "conductivity_W_mK": f.conductivity,
    }
    if f.name:
        fixture["name"] = f.name
    out["fixture"] = fixture
    m = clamp.machine
    if isinstance(m, MachineBoundary):
        machine: dict[str, Any] = {"kind": "boundary"}
        if m.T is not None:
            machine["T_K"] = m.T
    else:
        machine = {
            "kind": "mass",
            "heat_capacity_J_K": m.heat_capacity,
            "hA_room_W_K": m.hA_room,
        }
        if m.T_initial is not None:
            machine["T_initial_K"] = m.T_initial
    out["machine"] = machine
    return out
