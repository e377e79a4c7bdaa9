"""The checks of one configuration value or one table's keys, and their messages: the value, the key, the allowed
range or names, and the allowed name closest to a misspelt one (:func:`unknown_key_message`, difflib).

Part of :mod:`fvthermal.damper.config` (which holds the schema and re-exports :func:`unknown_key_message`).

>>> unknown_key_message("oil.nu40_cst", "nu40_cst", ["nu40_cSt", "nu100_cSt"])
"unknown key 'oil.nu40_cst' (did you mean 'nu40_cSt'?); allowed here: nu100_cSt, nu40_cSt"
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence

from ..errors import ConfigError

__all__ = ["unknown_key_message"]

#: A number in the schema (an integer or a float; never a bool).
_NUM = (int, float)


def _typename(t):
    if t is _NUM:
        return "a number"
    if t is object:
        return "a value"
    return {str: "a string", bool: "true/false", list: "a list", int: "an integer", dict: "a table"}.get(t, str(t))


def _check_value(key, spec, value):
    typ, _, rng, _ = spec
    if typ is _NUM:
        if isinstance(value, bool) or not isinstance(value, _NUM):
            raise ConfigError(f"{key} = {value!r}: must be a number")
        if not math.isfinite(value):
            raise ConfigError(f"{key} = {value!r}: must be finite")
        if rng is not None:
            lo, hi = rng
            excl = lo == 0 and key.endswith("_m")  # dimensions must be > 0
            if not ((lo < value <= hi) if excl else (lo <= value <= hi)):
                raise ConfigError(f"{key} = {value!r}: outside the allowed range {'(' if excl else '['}{lo}, {hi}]")
    elif typ is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key} = {value!r}: must be an integer")
        lo, hi = rng
        if not lo <= value <= hi:
            raise ConfigError(f"{key} = {value!r}: outside the allowed range [{lo}, {hi}]")
    elif typ is object:
        return
    elif not isinstance(value, typ):
        raise ConfigError(f"{key} = {value!r}: must be {_typename(typ)}")
    if typ is str and isinstance(rng, Sequence) and not isinstance(rng, str) and value not in rng:
        raise ConfigError(f"{key} = {value!r}{_close(value, rng)}: allowed: {', '.join(map(repr, rng))}")


def _close(key, allowed) -> str:
    """`` (did you mean 'x'?)`` for the allowed name closest to ``key`` (case ignored first: a case slip such as
    ``internal_c`` is the nearest of all), or ``""``."""
    allowed = [str(a) for a in allowed]
    lower = {a.lower(): a for a in allowed}
    key = str(key)
    close = [lower[key.lower()]] if key.lower() in lower else \
        [lower[c] for c in difflib.get_close_matches(key.lower(), list(lower), n=1, cutoff=0.6)]
    return f" (did you mean {close[0]!r}?)" if close else ""


def unknown_key_message(full: str, key: str, allowed, where: str = "") -> str:
    """``unknown key 'oil.nu40_cst' (did you mean 'nu40_cSt'?); allowed here: ...`` (difflib's close match)."""
    allowed = sorted(map(str, allowed))
    return f"unknown key {full!r}{where}{_close(key, allowed)}; allowed here: {', '.join(allowed)}"


def _check_keys(where: str, d, allowed, required=(), *, named: str | None = None) -> None:
    """A table's keys: each one known (a close match suggested), every required one present. ``named``: the
    table's own name for the message (``clamp 'c': unknown key(s) 'lenght_m' ...``) instead of its path."""
    if not isinstance(d, dict):
        raise ConfigError(f"{named or where} must be a table")
    for k in d:
        if k not in allowed:
            if named:
                raise ConfigError(f"{named}: unknown key(s) {k!r}{_close(k, allowed)}; allowed keys: {', '.join(allowed)}")
            raise ConfigError(unknown_key_message(f"{where}.{k}", k, allowed))
    for k in required:
        if k not in d:
            raise ConfigError(f"missing required value {where}.{k}")
