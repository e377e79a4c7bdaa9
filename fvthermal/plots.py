"""Pictures of a saved result: probe histories, axial profiles, the energy ledger (matplotlib).

matplotlib is an optional dependency (``pip install 'fvthermal[plot]'``): it
is imported only when a picture is drawn, and a missing matplotlib raises
:class:`PlotDependencyError` (an :class:`ImportError`) saying so. Figures are
drawn on matplotlib's Agg canvas (``matplotlib.backends.backend_agg``)
without pyplot, so no display is needed and no global backend is switched.

Everything is drawn from a saved result folder (:func:`fvthermal.results.load_result`):
temperatures are shown in °C (stored in K), positions in mm, times in s (in
minutes beyond 20 min). PNG files are written atomically (a hidden temporary
file in the same folder, then :func:`os.replace`).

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
import os
import re
import uuid
from pathlib import Path

import numpy as np

from .results import LoadedResult, load_result

__all__ = [
    "CORNER_NAMES",
    "PlotDependencyError",
    "VOLUME_NAMES",
    "bands_figure",
    "corner_label",
    "ledger_figure",
    "ledger_groups",
    "plot_ledger",
    "plot_probes",
    "plot_profiles",
    "probes_figure",
    "profiles_figure",
    "check_measured_csv",
    "read_measured_csv",
    "refine_profiles_figure",
    "road_figures",
    "save_figure",
    "source_label",
    "boundary_label",
    "volume_label",
    "write_plots",
]

_ZERO_C = 273.15
_MINUTES_BEYOND_S = 1200.0
_PROFILE_PARTS = (("rod", "rod", "-", "o"), ("pressure_tube", "pressure tube", ":", "s"),
                  ("reserve_tube", "reserve tube", "--", "^"), ("rod_guide", "rod guide", "-.", "d"))


class PlotDependencyError(ImportError):
    """matplotlib, needed for plots, is not installed."""


def _mpl():
    """(Figure, FigureCanvasAgg) from matplotlib, or :class:`PlotDependencyError`."""
    try:
        import matplotlib  # noqa: F401  (the parent first: a blocked matplotlib fails here)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        raise PlotDependencyError("fvthermal's plots need matplotlib, an optional dependency: "
                                  "pip install 'fvthermal[plot]'") from exc
    return Figure, FigureCanvasAgg


def _figure(width=7.5, height=4.8):
    Figure, Canvas = _mpl()
    fig = Figure(figsize=(width, height), dpi=110, layout="constrained")
    Canvas(fig)
    return fig


def _save(fig, out_png) -> Path:
    out = Path(out_png)
    tmp = out.with_name(f".{out.name}.{uuid.uuid4().hex[:12]}.tmp")
    try:
        fig.savefig(tmp, format="png")
        os.replace(tmp, out)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return out


def _as_loaded(result) -> LoadedResult:
    return result if isinstance(result, LoadedResult) else load_result(result)


def _time_scale(t: np.ndarray) -> tuple:
    fin = t[np.isfinite(t)]
    if fin.size and fin.max() > _MINUTES_BEYOND_S:
        return 60.0, "time [min]"
    return 1.0, "time [s]"


def _time_label(t: float) -> str:
    if not math.isfinite(t):
        return "steady state"
    if t >= 120.0:
        return f"t = {t / 60:.4g} min"
    return f"t = {t:.4g} s"


def _title(loaded: LoadedResult, what: str) -> str:
    title = loaded.summary.get("title") if isinstance(loaded.summary, dict) else None
    return f"{title}: {what}" if title else what


# ------------------------------------------------------------------------------ measured data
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


# ------------------------------------------------------------------------------ probes
def probes_figure(result, measured_csv=None):
    """The figure of :func:`plot_probes` (a :class:`matplotlib.figure.Figure`)."""
    loaded = _as_loaded(result)
    if not loaded.probes:
        raise ValueError(f"result {str(loaded.path)!r} has no probes (no probes.csv)")
    fig = _figure()
    ax = fig.add_subplot()
    t = np.asarray(loaded.solution.t, dtype=float)
    scale, xlabel = _time_scale(t)
    fin = np.isfinite(t)
    colours = {}
    for k, (name, T) in enumerate(loaded.probes.items()):
        c = f"C{k % 10}"
        colours[name] = c
        T_C = np.asarray(T) - _ZERO_C
        ax.plot(t[fin] / scale, T_C[fin], color=c, label=name, marker="." if fin.sum() < 30 else None)
        if not fin.all():
            ax.axhline(T_C[~fin][-1], color=c, ls="--", lw=1.0, label=f"{name} (steady state)")
    if measured_csv is not None:
        tm, meas = read_measured_csv(measured_csv)
        k = len(colours)
        for name, T_C in meas.items():
            if name not in colours:
                colours[name] = f"C{k % 10}"
                k += 1
            ok = ~np.isnan(T_C)
            ax.plot(tm[ok] / scale, T_C[ok], ls="none", marker="o", ms=4, mfc="none", color=colours[name],
                    label=f"{name} measured")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("temperature [°C]")
    ax.set_title(_title(loaded, "probe temperatures"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def plot_probes(loaded, out_png, measured_csv=None) -> Path:
    """Probe temperatures [°C] against time (s, or min for long runs), one line per probe.

    Parameters
    ----------
    loaded : LoadedResult or path
        A saved result (:func:`~fvthermal.results.load_result`).
    out_png : str or Path
        The PNG file to write.
    measured_csv : str or Path, optional
        Measured temperatures (see :func:`read_measured_csv`), drawn as markers
        in the colour of the probe of the same name.

    Returns
    -------
    Path
        ``out_png``.
    """
    return _save(probes_figure(loaded, measured_csv), out_png)


# ------------------------------------------------------------------------------ profiles
def _profile_rows(loaded: LoadedResult, times) -> list:
    sol = loaded.solution
    t = np.asarray(sol.t, dtype=float)
    if times is None:
        idx = sorted(set(np.round(np.linspace(0, len(t) - 1, min(4, len(t)))).astype(int).tolist()))
        return [(float(t[i]), sol.T[i]) for i in idx]
    rows = []
    for tt in times:
        tt = float(tt)
        hit = np.flatnonzero(t == tt)
        rows.append((tt, sol.T[hit[-1]] if hit.size else sol.at(tt)))
    return rows


def _probe_marks(loaded: LoadedResult) -> list:
    """``[(name, part, position_m)]`` of the result's configured probes (positions in the part's frame)."""
    out = []
    for p in (loaded.config or {}).get("probe") or []:
        if isinstance(p, dict) and {"name", "part", "position_m"} <= set(p):
            out.append((str(p["name"]), str(p["part"]), float(p["position_m"])))
    return out


def _draw_part(ax, centres_mm, extents_mm, T_C, colour, ls):
    """A part's finite-volume profile: each volume's temperature drawn over its extent (an opaque bar: bars of
    different times never blend into a third colour), and a thin line through the volume centres (the data line,
    so that a single-volume part is a bar, not a marker)."""
    line, = ax.plot(centres_mm, T_C, color=colour, ls=ls, lw=1.0)
    if extents_mm is not None:
        ax.hlines(T_C, extents_mm[:, 0], extents_mm[:, 1], colors=colour, linestyles="solid", lw=2.0)
    elif len(centres_mm) < 60:
        line.set_marker(".")
    return line


def _probe_labels(ax, marks) -> None:
    """Dotted lines at the probe positions and their names inside the frame: near the top, right-aligned when the
    line is in the right fifth, and stepped down when two names would touch."""
    if not marks:
        return
    lo, hi = ax.get_xlim()
    span = hi - lo or 1.0
    last_x, level = None, 0
    for name, x_mm in sorted(marks, key=lambda m: m[1]):
        ax.axvline(x_mm, color="0.35", ls=":", lw=1.0, gid="probe")
        level = level + 1 if last_x is not None and (x_mm - last_x) / span < 0.08 else 0
        last_x = x_mm
        right = (x_mm - lo) / span > 0.8
        ax.annotate(name, (x_mm, 1.0), xycoords=("data", "axes fraction"), xytext=(-3 if right else 3, -10 - 10 * (level % 3)),
                    textcoords="offset points", fontsize="x-small", color="0.25", ha="right" if right else "left",
                    va="top", annotation_clip=True)


def profiles_figure(result, times=None):
    """The figure of :func:`plot_profiles` (a :class:`matplotlib.figure.Figure`).

    Two panels: the tubes (and the rod guide) in the body frame, z from the
    base's outer bottom; the rod in its own frame, s from the piston's top (the
    rod moves with the stroke, so in the body frame its profile would shift).
    Each volume is drawn over its extent, so a part of one volume (the pressure
    tube by default) is a bar across its length. Colours are the times and line
    styles the parts, in one legend beside the panels; the probes are marked
    by dotted vertical lines at their positions.
    """
    loaded = _as_loaded(result)
    prof = loaded.profiles
    parts = [p for p in _PROFILE_PARTS if p[0] in prof]
    if not parts:
        raise ValueError(f"result {str(loaded.path)!r} has no axial profiles of the rod or the tubes (no profiles.json)")
    from matplotlib.lines import Line2D

    sol = loaded.solution
    idx = {n: i for i, n in enumerate(sol.names)}
    rows = _profile_rows(loaded, times)
    body_parts = [p for p in parts if p[0] != "rod"]
    rod_part = [p for p in parts if p[0] == "rod"]
    fig = _figure(8.5, 6.4 if body_parts and rod_part else 4.8)
    panels = []
    if body_parts:
        panels.append(("body", body_parts, "z [mm], body frame: from the base's outer bottom"))
    if rod_part:
        panels.append(("rod", rod_part, "s [mm], rod frame: from the piston's top along the rod"))
    axes = fig.subplots(len(panels), 1, squeeze=False)[:, 0]
    for ax, (kind, pparts, xlabel) in zip(axes, panels):
        for k, (tt, T_row) in enumerate(rows):
            c = f"C{k % 10}"
            for part, _, ls, _mk in pparts:
                entry = prof[part]
                x = np.asarray(entry["s_m"] if kind == "rod" and "s_m" in entry else entry["z_m"], dtype=float)
                ext = entry.get("s_extent_m" if kind == "rod" else "extent_m")
                ext = None if ext is None else 1e3 * np.asarray(ext, dtype=float).reshape(-1, 2)
                T_C = np.array([T_row[idx[n]] for n in entry["names"]]) - _ZERO_C
                _draw_part(ax, 1e3 * x, ext, T_C, c, ls)
        # the other probes are on fixed parts: body frame
        _probe_labels(ax, [(name, 1e3 * pos) for name, part, pos in _probe_marks(loaded) if (part == "rod") == (kind == "rod")])
        ax.set_xlabel(xlabel)
        ax.set_ylabel("temperature [°C]")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(_title(loaded, "axial profiles"))
    handles = [Line2D([], [], color=f"C{k % 10}", lw=2.0, label=_time_label(tt)) for k, (tt, _) in enumerate(rows)]
    handles += [Line2D([], [], color="0.3", ls=ls, label=label) for _, label, ls, _ in parts]
    if _probe_marks(loaded):
        handles.append(Line2D([], [], color="0.35", ls=":", lw=1.0, label="probe position"))
    fig.legend(handles=handles, loc="outside right upper", fontsize="small")
    return fig


def plot_profiles(loaded, out_png, times=None) -> Path:
    """Axial temperature profiles [°C] of the tubes, the rod guide and the rod against position [mm].

    Parameters
    ----------
    loaded : LoadedResult or path
        A saved result with profiles (``write_result(profiles=...)``:
        ``{part: {"z_m": [...], "names": [...], "extent_m": [[lo, hi], ...]}}``,
        the rod also ``"s_m"`` and ``"s_extent_m"`` in its own frame; the
        temperatures are those of the named volumes in the solution; without
        extents the volumes are drawn as points).
    out_png : str or Path
    times : sequence of float, optional
        Times [s] to draw (an output time is used as is, others interpolated);
        default: four output times from the start to the end.

    Returns
    -------
    Path
        ``out_png``.
    """
    return _save(profiles_figure(loaded, times), out_png)


# ------------------------------------------------------------------------------ ledger
_GROUPS = (("oil", re.compile(r"rco|bco|reco")), ("gas", re.compile(r"air")), ("rod", re.compile(r"r\d+")),
           ("tubes", re.compile(r"pt\d*|rt\d+")), ("piston and band", re.compile(r"p|ptfe")),
           ("rod guide", re.compile(r"g\d+")), ("base valve", re.compile(r"bv")),
           ("test machine", re.compile(r"clamp\..+\.machine")))


def ledger_groups(stored_by_volume_J: dict) -> dict:
    """Energy stored [J] per group: oil (rco, bco, reco), gas (air), rod (r*), tubes (pt*, rt*), piston and band
    (p, ptfe), rod guide (g*), base valve (bv), test machine (clamp.*.machine); any other volume under its own name.

    >>> ledger_groups({"rco": 1.0, "air": 2.0, "r1": 3.0, "r2": 1.0, "pt": 4.0, "rt1": 1.0, "g1": 5.0, "fp": 0.5})
    {'oil': 1.0, 'gas': 2.0, 'rod': 4.0, 'tubes': 5.0, 'rod guide': 5.0, 'fp': 0.5}
    """
    out = {}
    for name, E in stored_by_volume_J.items():
        group = next((g for g, rx in _GROUPS if rx.fullmatch(name)), name)
        out[group] = out.get(group, 0.0) + float(E)
    order = [g for g, _ in _GROUPS]
    return dict(sorted(out.items(), key=lambda kv: order.index(kv[0]) if kv[0] in order else len(order)))


def _species(loaded: LoadedResult) -> str | None:
    gas = (loaded.config or {}).get("gas") or {}
    sp = gas.get("species") if isinstance(gas, dict) else None
    return str(sp) if sp else None


#: Readable names of the volumes the ledger names (the built-in layouts'; any other volume keeps its name).
VOLUME_NAMES = {"rco": "rebound-chamber oil", "bco": "compression-chamber oil", "cco": "compression-chamber oil",
                "reco": "reservoir oil", "air": "gas", "gas": "gas", "p": "piston", "ptfe": "piston band",
                "bv": "base valve", "pt": "pressure tube"}


def volume_label(name: str) -> str:
    """A volume's name for people: ``rco`` -> "rebound-chamber oil", ``g1`` -> "rod guide 1", ``r2`` -> "rod 2".

    >>> volume_label("rco"), volume_label("g2"), volume_label("rt3"), volume_label("x9")
    ('rebound-chamber oil', 'rod guide 2', 'reserve tube 3', 'x9')
    """
    if name in VOLUME_NAMES:
        return VOLUME_NAMES[name]
    for rx, what in ((r"g(\d+)", "rod guide"), (r"rt(\d+)", "reserve tube"), (r"pt(\d+)", "pressure tube"),
                     (r"r(\d+)", "rod")):
        m = re.fullmatch(rx, name)
        if m:
            return f"{what} {m.group(1)}"
    return name


def source_label(name: str, species: str | None, n_gas_work: int = 1) -> str:
    """A heat source's label in the ledger, in words: the damping power into a chamber's oil, the seal friction
    into a volume, the gas's compression work by the gas's species.

    >>> source_label("air.work", "N2"), source_label("air.work", "N2", 2), source_label("power:rco", "N2")
    ('gas compression work (N2)', 'gas compression work (N2 in gas)', 'damping work into the rebound-chamber oil')
    >>> source_label("friction:g1", None)
    'seal friction into rod guide 1'
    """
    if name.endswith(".work"):
        volume = name[: -len(".work")]
        what = species or volume_label(volume)
        return f"gas compression work ({what})" if n_gas_work == 1 else f"gas compression work ({what} in {volume_label(volume)})"
    kind, sep, vol = name.partition(":")
    if sep and kind == "power":
        return f"damping work into the {volume_label(vol)}"
    if sep and kind == "friction":
        return f"seal friction into {volume_label(vol)}"
    return name


def boundary_label(name: str) -> str:
    """A boundary's label: ``amb`` -> "to the ambient air", ``clamp.top`` -> "to clamp top (test machine)".

    >>> boundary_label("amb"), boundary_label("clamp.top")
    ('to the ambient air', 'to clamp top (test machine)')
    """
    if name == "amb":
        return "to the ambient air"
    if name.startswith("clamp."):
        return f"to clamp {name[len('clamp.'):]} (test machine)"
    return f"to {name}"


def _palette(n: int, family: str) -> list:
    """``n`` distinct colours of one family (inputs warm, stores cool, losses grey-violet)."""
    from matplotlib import colormaps

    cmap = colormaps[{"in": "autumn", "stored": "viridis", "lost": "Greys"}[family]]
    if family == "lost":
        return [cmap(0.8 - 0.4 * i / max(n - 1, 1)) for i in range(n)]
    if family == "in":  # red to orange (the yellow end is unreadable on white)
        return [cmap(0.6 * i / max(n - 1, 1)) for i in range(n)]
    return [cmap(0.15 + 0.8 * i / max(n - 1, 1)) for i in range(n)]


def _stack(ax, x, items, width=0.6):
    """Stacked bar at ``x``: positive parts upward from 0, negative ones downward."""
    up = down = 0.0
    for label, value, colour in items:
        if value >= 0:
            ax.bar(x, value, width, bottom=up, color=colour, label=label, edgecolor="white", linewidth=0.5)
            up += value
        else:
            ax.bar(x, value, width, bottom=down, color=colour, label=label, edgecolor="white", linewidth=0.5, hatch="//")
            down += value
    return up + down


def ledger_figure(result):
    """The figure of :func:`plot_ledger` (a :class:`matplotlib.figure.Figure`)."""
    loaded = _as_loaded(result)
    led = loaded.solution.ledger
    fig = _figure(8.0, 5.0)
    ax = fig.add_subplot()
    species = _species(loaded)
    n_work = sum(1 for n in led.sources_J if n.endswith(".work"))
    scale, unit = (1e3, "kJ") if max(abs(led.input_J), abs(led.stored_J), 1.0) > 1e4 else (1.0, "J")
    src = [(f"in: {source_label(n, species, n_work)}", v / scale) for n, v in led.sources_J.items() if v != 0.0]
    sto = [(f"stored: {g if g != 'gas' or not species else f'gas ({species})'}", v / scale)
           for g, v in ledger_groups(led.stored_by_volume_J).items() if v != 0.0]
    los = [(f"lost: {boundary_label(n)}", v / scale) for n, v in led.boundaries_J.items() if v != 0.0]
    bars = [(name, [(lab, v, c) for (lab, v), c in zip(items, _palette(len(items), fam))])
            for name, fam, items in (("input", "in", src), ("stored", "stored", sto), ("lost", "lost", los))]
    for x, (name, items) in enumerate(bars):
        total = _stack(ax, x, items)
        ax.annotate(f"{total:.4g} {unit}", (x, max(total, 0.0)), ha="center", va="bottom", fontsize="small",
                    xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(range(len(bars)), [b[0] for b in bars])
    ax.set_ylabel(f"energy [{unit}]")
    ax.axhline(0.0, color="0.2", lw=0.8)
    ax.set_title(_title(loaded, f"energy ledger (residual {led.residual:.2g})").replace(": ", ":\n", 1), fontsize="medium")
    ax.grid(True, axis="y", alpha=0.3)
    if any(items for _, items in bars):
        ax.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.01, 0.5))
    return fig


def plot_ledger(loaded, out_png) -> Path:
    """The energy ledger as stacked bars [J or kJ]: input per source, stored per group, lost per boundary.

    Groups of the stored energy: :func:`ledger_groups`. Negative parts (a
    volume that cooled, a boundary that gave heat) are hatched below zero.

    Returns
    -------
    Path
        ``out_png``.
    """
    return _save(ledger_figure(loaded), out_png)


# ------------------------------------------------------------------------------ road
#: The corners of a car, spelled out.
CORNER_NAMES = {"fl": "front left", "fr": "front right", "rl": "rear left", "rr": "rear right"}


def corner_label(name: str) -> str:
    """``fl`` -> "front left (fl)"; another name as it is.

    >>> corner_label("rr"), corner_label("x")
    ('rear right (rr)', 'x')
    """
    return f"{CORNER_NAMES[name]} ({name})" if name in CORNER_NAMES else name


def road_figures(result, road_window_s: float = 10.0) -> dict:
    """The figures of a drive (:class:`fvthermal.road.drive.DriveResult`): ``{"road.png": ..., "power.png": ...,
    "probes.png": ...}``.

    ``road.png``: the road at the four wheels over the first ``road_window_s`` (the title says which window of
    the whole drive it shows) above the whole drive's 1-s RMS elevation per wheel; ``power.png``: each damper's
    1-s mean power over the drive; ``probes.png``: one panel per corner, the probes in the same colours in each.
    """
    CORNERS = [c.name for c in result.corners]  # the rows of road_sample, in the same order

    dur = float(result.info["duration_s"])
    figs = {}
    fig = _figure(8.0, 6.0)
    top, bottom = fig.subplots(2, 1)
    t = np.asarray(result.road_t, float)
    w = min(road_window_s, float(t[-1]))
    sel = t <= w
    for i, name in enumerate(CORNERS):
        top.plot(t[sel], 1e3 * result.road_sample[i, sel], lw=0.8, color=f"C{i}", label=corner_label(name))
    top.set_xlabel("time [s]")
    top.set_ylabel("road elevation [mm]")
    top.set_title(f"Road at the wheels, first {w:g} s of the {dur:g} s drive: {result.road_spec.describe()}",
                  fontsize="small", wrap=True)
    top.legend(fontsize="small", ncol=2)
    top.grid(True, alpha=0.3)
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0
    nb = max(1, int(round(1.0 / dt)))
    m = (len(t) // nb) * nb
    if m >= nb:
        tb = t[:m].reshape(-1, nb).mean(axis=1)
        scale, xlabel = _time_scale(tb)
        for i, name in enumerate(CORNERS):
            rms = np.sqrt(np.mean(np.asarray(result.road_sample[i, :m]).reshape(-1, nb) ** 2, axis=1))
            bottom.plot(tb / scale, 1e3 * rms, lw=0.8, color=f"C{i}", label=corner_label(name))
        bottom.set_xlabel(xlabel)
    bottom.set_ylabel("RMS elevation, 1-s [mm]")
    bottom.set_title("The whole drive: road roughness at each wheel", fontsize="small")
    bottom.grid(True, alpha=0.3)
    figs["road.png"] = fig
    fig = _figure(8.0, 4.6)
    ax = fig.add_subplot()
    pt = np.asarray(result.power_t, float)
    scale, xlabel = _time_scale(pt)
    for i, c in enumerate(result.corners):
        ax.plot(pt / scale, c.power_bins, lw=0.8, color=f"C{i}",
                label=f"{corner_label(c.name)}: mean {c.work / dur:.1f} W")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("damper power, 1-s means [W]")
    ax.set_title(f"Power dissipated by each damper over the {dur:g} s drive")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    figs["power.png"] = fig
    fig = _figure(9.0, 6.4)
    axes = fig.subplots(2, 2, sharex=True, sharey=True).ravel()
    for ax, c in zip(axes, result.corners):
        hist = result.probe_history(c)
        th = np.asarray(c.t_hist, float)
        scale, xlabel = _time_scale(th)
        for j, (p, v) in enumerate(hist.items()):
            ax.plot(th / scale, np.asarray(v) - _ZERO_C, color=f"C{j}", lw=1.2, label=p)
        ax.set_title(corner_label(c.name), fontsize="medium")
        ax.grid(True, alpha=0.3)
    for ax in axes[2:]:
        ax.set_xlabel(xlabel)
    for ax in axes[::2]:
        ax.set_ylabel("temperature [°C]")
    axes[0].legend(fontsize="small", title="probe")
    fig.suptitle(f"Probe temperatures of the four dampers over the {dur:g} s drive")
    figs["probes.png"] = fig
    return figs


# ------------------------------------------------------------------------------ uncertainty
def bands_figure(result: dict, title: str | None = None):
    """Every probe's mean (line) and 5–95 % band of an uncertainty study (``fvthermal uncertainty``), against time
    [min]. Legible when the bands overlap: each band is a light fill *and* its two edges drawn as dashed lines in
    the probe's colour, so that where four bands overlap each one's limits can still be followed."""
    import textwrap

    fig = _figure(8.0, 5.0)
    ax = fig.add_subplot()
    t = np.asarray(result["t_s"], float)
    fin = np.isfinite(t)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = []
    for k, (p, d) in enumerate(result["probes"].items()):
        c = f"C{k % 10}"
        mean = np.asarray(d["mean_K"])[fin] - _ZERO_C
        lo = np.asarray(d["p05_K"])[fin] - _ZERO_C
        hi = np.asarray(d["p95_K"])[fin] - _ZERO_C
        ax.fill_between(t[fin] / 60.0, lo, hi, color=c, alpha=0.12, lw=0)
        ax.plot(t[fin] / 60.0, lo, color=c, ls="--", lw=0.9)
        ax.plot(t[fin] / 60.0, hi, color=c, ls="--", lw=0.9)
        ax.plot(t[fin] / 60.0, mean, color=c, lw=1.8)
        handles.append(Line2D([], [], color=c, lw=1.8, label=p))
    handles += [Line2D([], [], color="0.3", lw=1.8, label="mean"), Line2D([], [], color="0.3", ls="--", lw=0.9,
                                                                           label="5 % and 95 %"),
                Patch(color="0.3", alpha=0.12, label="5–95 % band")]
    ax.set_xlabel("time [min]")
    ax.set_ylabel("temperature [°C]")
    what = "Latin hypercube, N = %d" % result["samples"] if result.get("method") == "lhs" else "linearised"
    top = ", ".join(f"{r['key']} {100 * r['share']:.0f} %" for r in (result.get("ranking_overall") or [])[:3])
    note = textwrap.fill(f"{what}; the band at the end is driven by {top}" if top else what, 95)
    ax.set_title((title or "Probe temperatures: mean and 5–95 % band") + "\n" + note, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(handles=handles, loc="lower right", fontsize=9)
    return fig


# ------------------------------------------------------------------------------ refinement
def refine_profiles_figure(report: dict):
    """The rod's axial profile at the end of the test at each level of a refinement study (``fvthermal refine``).

    Each level is drawn as its finite-volume steps (one temperature per segment,
    over the segment) when the report has the segment edges, with the segment
    centres marked on coarse levels; the probe positions on the rod are marked
    by vertical lines.
    """
    fig = _figure(7.5, 4.8)
    ax = fig.add_subplot()
    probes = {}
    for k, lv in enumerate(report["levels"]):
        prof = lv["rod_profile"]
        c = f"C{k % 10}"
        s_mm = 1e3 * np.asarray(prof["s_m"], dtype=float)
        T_C = np.asarray(prof["T_K"], dtype=float) - _ZERO_C
        label = f"rod N = {lv['subdivision'].get('rod')} ({lv['n_volumes']} volumes)"
        edges = prof.get("s_edges_m")
        if edges is not None and len(edges) == len(T_C) + 1:
            ax.stairs(T_C, 1e3 * np.asarray(edges, dtype=float), color=c, label=label, baseline=None)
            if len(T_C) < 40:
                ax.plot(s_mm, T_C, ls="none", marker=".", color=c)
        else:
            ax.plot(s_mm, T_C, color=c, marker="." if len(T_C) < 40 else None, label=label)
        probes.update(lv.get("rod_probes_s_m") or {})
    for j, (name, s) in enumerate(probes.items()):
        ax.axvline(1e3 * s, color="0.3", ls=":", lw=1.0, label="probe position" if j == 0 else None)
        ax.annotate(name, (1e3 * s, 1.0), xycoords=("data", "axes fraction"), xytext=(3, -12), textcoords="offset points",
                    fontsize="small", color="0.3")
    ax.set_xlabel("position along the rod from the piston s [mm] (rod frame)")
    ax.set_ylabel("temperature [°C]")
    ax.set_title("Rod axial profile at the end of the test, per refinement level")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def save_figure(fig, out_png) -> Path:
    """Write a figure to a PNG file atomically (a hidden temporary file, then a rename)."""
    return _save(fig, out_png)


# ------------------------------------------------------------------------------ all
def write_plots(result_dir, measured_csv=None) -> list:
    """Redraw the result folder's pictures from its saved files (``fvthermal plot RESULT_DIR``).

    Writes ``probes.png`` (if the result has probes; with the measured data
    overlaid if ``measured_csv`` is given), ``profiles.png`` (if it has
    profiles) and ``ledger.png`` into ``result_dir``, each atomically.

    Returns
    -------
    list of Path
        The files written.
    """
    _mpl()  # fail early and clearly without matplotlib
    loaded = load_result(result_dir)
    d = Path(result_dir)
    out = []
    if loaded.probes:
        out.append(plot_probes(loaded, d / "probes.png", measured_csv))
    if any(p[0] in loaded.profiles for p in _PROFILE_PARTS):
        out.append(plot_profiles(loaded, d / "profiles.png"))
    out.append(plot_ledger(loaded, d / "ledger.png"))
    return out
