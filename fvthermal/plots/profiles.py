"""Axial temperature profiles of the tubes, the rod guide and the rod (``profiles.png``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..results import LoadedResult
from .common import _ZERO_C, _as_loaded, _figure, _save, _time_label, _title

__all__ = ["plot_profiles", "profiles_figure"]


_PROFILE_PARTS = (("rod", "rod", "-", "o"), ("pressure_tube", "pressure tube", ":", "s"),
                  ("reserve_tube", "reserve tube", "--", "^"), ("rod_guide", "rod guide", "-.", "d"))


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
