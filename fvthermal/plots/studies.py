"""Figures of two studies: uncertainty bands (``fvthermal uncertainty``), refinement profiles (``fvthermal refine``)."""

from __future__ import annotations

import numpy as np

from .common import _ZERO_C, _figure

__all__ = ["bands_figure", "refine_profiles_figure"]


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
