"""The figures of a drive (``fvthermal road``): the road at the wheels, each damper's power, the probes per corner."""

from __future__ import annotations

import numpy as np

from .common import _ZERO_C, _figure, _time_scale

__all__ = ["CORNER_NAMES", "corner_label", "road_figures"]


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
