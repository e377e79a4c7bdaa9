"""Temperature limits of parts and fluids (the configuration's ``[limits]``): parsing, margins, first crossings.

The configuration's ``[limits]`` table holds one named limit per sub-table::

    [limits.seal]                  # the rod seal sits in the rod guide
    part = "rod_guide"             # a part, a volume, a probe, "oil" or "gas"
    max_K = 393.15                 # 120 °C
    source = "NBR rod seal: continuous service limit of the seal maker's data sheet"

    [limits.oil]
    part = "oil"
    max_K = 403.15
    source = "damper oil: oxidation limit given by the oil supplier"

Keys of a limit:

* ``part`` (required): what the limit applies to —

  - a segmented part of the model (``rod``, ``pressure_tube``, ``reserve_tube``,
    ``rod_guide``: :meth:`DamperModel.part_volumes`), or
  - ``"oil"``: the oil chambers (the liquids, ``rco``, ``bco``, ``reco``), or
    ``"gas"``: the gas volume(s), or
  - one volume by name (``"ptfe"``, ``"p"``, ``"g1"``...), or
  - a probe by name (``"T_top"``...): its (interpolated) temperature;

  the limit holds for the hottest of the volumes (or the probe);
* ``max_K`` (required): the highest allowed temperature [K], in (0, 2000];
* ``source`` (required): where the number comes from (a data sheet, a standard);
* ``note`` (optional): free text.

Temperatures are the solver's: for ``periodic`` and ``periodic-steady`` the
period means, not the peaks within a stroke cycle (the gas swings by tens of
kelvin within a cycle of the reference test; docs/model.md §8 describes the
period averaging); with a resolved solver they are the instantaneous values at the
saved output times.

:func:`limit_report` gives, for a run, each limit's margin [K] (``max_K``
minus the highest temperature over the history; negative when exceeded) and the
time it is first crossed (linear interpolation between the saved outputs;
``None`` if never).
The studies built on them (:func:`fvthermal.studies.limits.find_limit_scale`, the crossing runs) live in
:mod:`fvthermal.studies.limits`.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

from ..errors import ConfigError

__all__ = ["Limit", "parse_limits", "resolve_limits", "limit_report", "first_crossing"]

_FIELDS = {"part", "max_K", "source", "note"}
_FLUIDS = ("oil", "gas")


@dataclass(frozen=True)
class Limit:
    """A temperature limit: ``name``, ``part`` (part, volume, probe, ``oil`` or ``gas``), ``max_K``, ``source``."""

    name: str
    part: str
    max_K: float
    source: str
    note: str = ""


def parse_limits(cfg_or_table) -> list:
    """The limits of a configuration (or of its ``limits`` table), validated; ``[]`` when there are none.

    >>> [l.name for l in parse_limits({"seal": {"part": "rod_guide", "max_K": 393.15, "source": "data sheet"}})]
    ['seal']
    >>> parse_limits({"seal": {"part": "rod_guide", "max_K": -1.0, "source": "x"}})
    Traceback (most recent call last):
    ...
    fvthermal.errors.ConfigError: limits.seal.max_K = -1.0: allowed a temperature in (0, 2000] K
    """
    table = cfg_or_table.get("limits") if hasattr(cfg_or_table, "tree") else cfg_or_table
    if table is None:
        return []
    if not isinstance(table, dict):
        raise ConfigError("limits must be a table of named limits, e.g. [limits.seal] part = ..., max_K = ..., source = ...")
    out = []
    for name, d in table.items():
        where = f"limits.{name}"
        if not isinstance(d, dict):
            raise ConfigError(f"{where} must be a table with part, max_K and source")
        unknown = sorted(set(d) - _FIELDS)
        if unknown:
            close = difflib.get_close_matches(unknown[0], sorted(_FIELDS), n=1)
            raise ConfigError(f"unknown key {where}.{unknown[0]}" + (f" (did you mean {close[0]!r}?)" if close else "")
                              + f"; allowed: {', '.join(sorted(_FIELDS))}")
        for k in ("part", "max_K", "source"):
            if k not in d:
                raise ConfigError(f"missing required value {where}.{k}")
        if not isinstance(d["part"], str) or not d["part"]:
            raise ConfigError(f"{where}.part = {d['part']!r}: must be the name of a part, a volume, a probe, 'oil' or 'gas'")
        T = d["max_K"]
        if isinstance(T, bool) or not isinstance(T, (int, float)) or not math.isfinite(T) or not 0 < T <= 2000:
            raise ConfigError(f"{where}.max_K = {T!r}: allowed a temperature in (0, 2000] K")
        if not isinstance(d["source"], str) or not d["source"].strip():
            raise ConfigError(f"{where}.source = {d['source']!r}: say where the limit comes from (a data sheet, a standard)")
        note = d.get("note", "")
        if not isinstance(note, str):
            raise ConfigError(f"{where}.note = {note!r}: must be a string")
        out.append(Limit(str(name), d["part"], float(T), d["source"], note))
    return out


def resolve_limits(model, limits=None) -> dict:
    """``{name: ("volumes", [names]) or ("probe", name)}``; a limit on a part that does not exist is refused."""
    from ..network import Gas, Liquid

    limits = parse_limits(model.config) if limits is None else limits
    vols = list(model.volume_names)
    probes = [p.name for p in model.probes]
    parts = list(getattr(model, "parts", []))
    out = {}
    for lim in limits:
        if lim.part == "oil":
            names = [n for n in vols if isinstance(model.network.volumes[n], Liquid)]
        elif lim.part == "gas":
            names = [n for n in vols if isinstance(model.network.volumes[n], Gas)]
        elif lim.part in parts:
            names = list(model.part_volumes(lim.part))
        elif lim.part in vols:
            names = [lim.part]
        elif lim.part in probes:
            out[lim.name] = ("probe", lim.part)
            continue
        else:
            raise ConfigError(f"limits.{lim.name}.part = {lim.part!r}: no such part, volume or probe; allowed: "
                              f"oil, gas, parts {', '.join(parts)}, volumes {', '.join(vols)}, probes {', '.join(probes)}")
        if not names:
            raise ConfigError(f"limits.{lim.name}.part = {lim.part!r}: this model has no {lim.part} volume")
        out[lim.name] = ("volumes", names)
    return out


def first_crossing(t, T, T_max):
    """The first time ``T(t)`` rises above ``T_max`` (linear between samples); ``None`` if it never does.

    A history that starts above the limit is crossed at ``t[0]``.

    >>> first_crossing([0.0, 10.0, 20.0], [300.0, 310.0, 330.0], 320.0)
    15.0
    >>> first_crossing([0.0, 10.0], [300.0, 310.0], 320.0) is None
    True
    """
    for i in range(len(t)):
        if T[i] > T_max:
            if i == 0 or not math.isfinite(t[i]):
                return float(t[0]) if i == 0 else None
            t0, t1, a, b = float(t[i - 1]), float(t[i]), float(T[i - 1]), float(T[i])
            return t0 + (T_max - a) * (t1 - t0) / (b - a)
    return None


def limit_report(model, result) -> dict:
    """Each limit's state in a run: ``{name: {part, max_K, source, T_K, T_final_K, where, margin_K,
    exceeded, first_crossed_s}}``; ``{}`` when the configuration has no limits.

    ``T_K`` is the highest temperature over the history (of the hottest volume of the part, or the probe),
    ``where`` the volume (or probe) that reached it, ``margin_K = max_K - T_K`` (negative: exceeded),
    ``first_crossed_s`` the time the limit is first crossed (``None`` if never; for a steady-state result,
    which has no time, ``None`` with ``exceeded`` saying whether the steady state is above the limit).
    """
    import numpy as np

    limits = parse_limits(model.config)
    if not limits:
        return {}
    where = resolve_limits(model, limits)
    sol = result.solution
    t = np.asarray(sol.t, float)
    idx = {n: i for i, n in enumerate(sol.names)}
    steady = not np.isfinite(t[-1])
    out = {}
    for lim in limits:
        kind, target = where[lim.name]
        if kind == "probe":
            hist = np.asarray(result.probe_history_K[target], float)
            label = np.array([target] * len(hist))
        else:
            cols = sol.T[:, [idx[n] for n in target]]
            hist = cols.max(axis=1)
            label = np.array(target)[cols.argmax(axis=1)]
        rows = [len(hist) - 1] if steady else list(range(len(hist)))
        j = max(rows, key=lambda i: hist[i])
        T_peak = float(hist[j])
        out[lim.name] = {
            "part": lim.part,
            "max_K": lim.max_K,
            "source": lim.source,
            "T_K": T_peak,
            "T_final_K": float(hist[-1]),
            "where": str(label[j]),
            "margin_K": lim.max_K - T_peak,
            "exceeded": bool(T_peak > lim.max_K),
            "first_crossed_s": None if steady else first_crossing(t, hist, lim.max_K),
        }
    return out
