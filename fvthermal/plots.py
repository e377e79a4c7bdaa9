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
import io
import math
import os
import re
import uuid
from pathlib import Path

import numpy as np

from .results import LoadedResult, load_result

__all__ = [
    "PlotDependencyError",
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
    "save_figure",
    "source_label",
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


def _text(s) -> str:
    """User text (a title, a probe name) drawn as written: a ``$`` is not mathtext (issue 20)."""
    return str(s).replace("$", r"\$")


def _title(loaded: LoadedResult, what: str) -> str:
    title = loaded.summary.get("title") if isinstance(loaded.summary, dict) else None
    return f"{_text(title)}: {what}" if title else what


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
    from .inputfiles import MAX_CSV_BYTES, read_input_text

    p = Path(path)
    text = read_input_text(p, "measured data file", MAX_CSV_BYTES)  # a folder, a FIFO, too large, not UTF-8: one line
    rows = [(i + 1, r) for i, r in enumerate(csv.reader(io.StringIO(text, newline=""))) if r and not r[0].lstrip().startswith("#")]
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
    text = p.read_text(encoding="utf-8")  # read_measured_csv checked it
    rows = [(i + 1, [c.strip() for c in r]) for i, r in enumerate(csv.reader(io.StringIO(text, newline=""))) if r and not r[0].lstrip().startswith("#")]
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
        ax.plot(t[fin] / scale, T_C[fin], color=c, label=_text(name), marker="." if fin.sum() < 30 else None)
        if not fin.all():
            ax.axhline(T_C[~fin][-1], color=c, ls="--", lw=1.0, label=f"{_text(name)} (steady state)")
    if measured_csv is not None:
        tm, meas = read_measured_csv(measured_csv)
        k = len(colours)
        for name, T_C in meas.items():
            if name not in colours:
                colours[name] = f"C{k % 10}"
                k += 1
            ok = ~np.isnan(T_C)
            ax.plot(tm[ok] / scale, T_C[ok], ls="none", marker="o", ms=4, mfc="none", color=colours[name],
                    label=f"{_text(name)} measured")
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
    """A part's finite-volume profile: each volume's temperature drawn over its extent (a thick bar), and a thin line
    through the volume centres (the data line, so that a single-volume part is a bar, not a marker)."""
    line, = ax.plot(centres_mm, T_C, color=colour, ls=ls, lw=1.0)
    if extents_mm is not None:
        ax.hlines(T_C, extents_mm[:, 0], extents_mm[:, 1], colors=colour, linestyles="solid", lw=2.6, alpha=0.55)
    elif len(centres_mm) < 60:
        line.set_marker(".")
    return line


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
        for name, part, pos in _probe_marks(loaded):
            if (part == "rod") == (kind == "rod"):  # the other probes are on fixed parts: body frame
                ax.axvline(1e3 * pos, color="0.35", ls=":", lw=1.0, gid="probe")
                ax.annotate(_text(name), (1e3 * pos, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -10),
                            textcoords="offset points", fontsize="x-small", color="0.35")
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


def source_label(name: str, species: str | None, n_gas_work: int = 1) -> str:
    """A source's label in the ledger: a gas volume's compression work by the gas's species.

    >>> source_label("air.work", "N2"), source_label("air.work", "N2", 2), source_label("power:rco", "N2")
    ('N2.work', 'N2.work (air)', 'power:rco')
    """
    if species and name.endswith(".work"):
        volume = name[: -len(".work")]
        return f"{species}.work" if n_gas_work == 1 else f"{species}.work ({volume})"
    return name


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
    k = 0

    def colour():
        nonlocal k
        k += 1
        return f"C{(k - 1) % 10}"

    species = _species(loaded)
    n_work = sum(1 for n in led.sources_J if n.endswith(".work"))
    scale, unit = (1e3, "kJ") if max(abs(led.input_J), abs(led.stored_J), 1.0) > 1e4 else (1.0, "J")
    bars = [
        ("input", [(f"in: {source_label(n, species, n_work)}", v / scale, colour()) for n, v in led.sources_J.items()
                   if v != 0.0]),
        ("stored", [(f"stored: {g if g != 'gas' or not species else f'gas ({species})'}", v / scale, colour())
                    for g, v in ledger_groups(led.stored_by_volume_J).items() if v != 0.0]),
        ("lost", [(f"lost: {n}", v / scale, colour()) for n, v in led.boundaries_J.items() if v != 0.0]),
    ]
    for x, (name, items) in enumerate(bars):
        total = _stack(ax, x, items)
        ax.annotate(f"{total:.4g} {unit}", (x, max(total, 0.0)), ha="center", va="bottom", fontsize="small",
                    xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(range(len(bars)), [b[0] for b in bars])
    ax.set_ylabel(f"energy [{unit}]")
    ax.axhline(0.0, color="0.2", lw=0.8)
    ax.set_title(_title(loaded, f"energy ledger (residual {led.residual:.2g})"))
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
    loaded = _as_loaded(result_dir)  # a folder, or a LoadedResult (a run's folder before its COMPLETE marker)
    d = Path(loaded.path)
    out = []
    if loaded.probes:
        out.append(plot_probes(loaded, d / "probes.png", measured_csv))
    if any(p[0] in loaded.profiles for p in _PROFILE_PARTS):
        out.append(plot_profiles(loaded, d / "profiles.png"))
    out.append(plot_ledger(loaded, d / "ledger.png"))
    return out
