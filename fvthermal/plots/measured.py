"""Measured temperatures: read for the plots (:func:`read_measured_csv`), checked before a run (``--measured``).

Measured temperatures (:func:`read_measured_csv`) are a CSV file with a header
line; ``#`` lines are comments::

    time_s,T_top,T_int,T_low_K
    0,25.0,25.1,298.2
    60,26.3,,299.0

* ``time_s``: time [s] (required);
* ``<name>`` or ``<name>_C``: temperature [°C];
* ``<name>_K``: temperature [K];
* an empty cell: not measured at that time.

A column whose name is a probe's is drawn as markers in that probe's colour.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .common import _ZERO_C

__all__ = ["check_measured_csv", "read_measured_csv"]


def read_measured_csv(path) -> tuple:
    """Measured temperatures from a CSV file (format in the module's docstring).

    Returns
    -------
    t : ndarray
        Times [s].
    temperatures : dict of str -> ndarray
        Temperature [°C] of each column, NaN where a cell is empty; the name
        without its ``_C`` / ``_K`` suffix.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"measured data file {str(p)!r} does not exist")
    with open(p, encoding="utf-8", newline="") as f:
        rows = [(i + 1, r) for i, r in enumerate(csv.reader(f)) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{p}: empty measured data file (expected a header line time_s,<probe>,...)")
    _, header = rows[0]
    header = [h.strip() for h in header]
    if "time_s" not in header:
        raise ValueError(f"{p}: no 'time_s' column in the header {header}; expected time_s,<probe>[_C|_K],...")
    it = header.index("time_s")
    data = np.full((len(rows) - 1, len(header)), np.nan)
    for k, (line, r) in enumerate(rows[1:]):
        if len(r) > len(header):
            raise ValueError(f"{p}:{line}: {len(r)} values for {len(header)} columns")
        for j, v in enumerate(r):
            v = v.strip()
            if v == "":
                continue
            try:
                data[k, j] = float(v)
            except ValueError:
                raise ValueError(f"{p}:{line}: {header[j]} = {v!r} is not a number") from None
    if np.any(np.isnan(data[:, it])):
        raise ValueError(f"{p}: every line needs a time_s value")
    out = {}
    for j, h in enumerate(header):
        if j == it:
            continue
        if h.endswith("_K"):
            out[h[:-2]] = data[:, j] - _ZERO_C
        elif h.endswith("_C"):
            out[h[:-2]] = data[:, j]
        else:
            out[h] = data[:, j]
    return data[:, it].copy(), out


def check_measured_csv(path, probes=None) -> tuple:
    """:func:`read_measured_csv` plus the checks a run makes before it starts (``--measured``).

    Refused, with the file, the line, the column, the value and what is allowed:
    no data line, a duplicated column, a time that is not finite, negative or
    not increasing, a temperature that is not finite or below absolute zero,
    and (when ``probes`` names the run's probes) a column that is no probe.
    Returns what :func:`read_measured_csv` returns.
    """
    p = Path(path)
    t, temps = read_measured_csv(p)
    with open(p, encoding="utf-8", newline="") as f:
        rows = [(i + 1, [c.strip() for c in r]) for i, r in enumerate(csv.reader(f)) if r and not r[0].lstrip().startswith("#")]
    header, data = rows[0][1], rows[1:]
    if not data:
        raise ValueError(f"measured data {p}: no data line after the header; allowed: one line per time, time_s first")
    col_of, seen = {}, set()
    for j, h in enumerate(header):
        base = h[:-2] if h.endswith(("_C", "_K")) else h
        if base in seen:
            raise ValueError(f"measured data {p}: column {h!r} repeats {base!r}; allowed: one column per probe")
        seen.add(base)
        col_of[base] = j
    for k, tk in enumerate(t.tolist()):
        line = data[k][0]
        if not math.isfinite(tk) or tk < 0:
            raise ValueError(f"measured data {p}:{line}: time_s = {tk!r}; allowed: a finite time >= 0 s")
        if k and not tk > t[k - 1]:
            raise ValueError(f"measured data {p}:{line}: time_s = {tk!r} after {float(t[k - 1])!r}; "
                             f"allowed: strictly increasing times")
    for name, T_C in temps.items():
        j = col_of[name]
        col = header[j]
        kelvin = col.endswith("_K")
        for k, v in enumerate(T_C):
            line, cells = data[k]
            given = j < len(cells) and cells[j] != ""
            if given and not (math.isfinite(v) and v > -_ZERO_C):
                shown = float(cells[j])
                raise ValueError(f"measured data {p}:{line}: {col} = {shown!r} {'K' if kelvin else '°C'}; allowed: a finite "
                                 f"temperature > {'0 K' if kelvin else '-273.15 °C'} (columns <probe> and <probe>_C are °C, "
                                 f"<probe>_K kelvin)")
    if probes is not None:
        probes = list(probes)
        for name in temps:
            if name not in probes:
                raise ValueError(f"measured data {p}: column {header[col_of[name]]!r} is not a probe of this run; "
                                 f"allowed: {', '.join(probes)} (each as <probe> or <probe>_C in °C, <probe>_K in K)")
    return t, temps
