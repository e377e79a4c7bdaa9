"""Probe temperatures against time (``probes.png``), with measured data overlaid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common import _ZERO_C, _as_loaded, _figure, _save, _time_scale, _title
from .measured import read_measured_csv

__all__ = ["plot_probes", "probes_figure"]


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
