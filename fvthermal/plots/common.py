"""What every figure shares: matplotlib on demand, the Agg canvas, atomic PNG files, °C, time axes and titles.

Package overview: :mod:`fvthermal.plots`.
"""

from __future__ import annotations

import math
import os
import uuid
from pathlib import Path

import numpy as np

from ..results import LoadedResult, load_result

__all__ = ["PlotDependencyError", "save_figure"]


_ZERO_C = 273.15
_MINUTES_BEYOND_S = 1200.0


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
    """User text (a title, a probe name) drawn as written: a ``$`` is not mathtext."""
    return str(s).replace("$", r"\$")


def _title(loaded: LoadedResult, what: str) -> str:
    title = loaded.summary.get("title") if isinstance(loaded.summary, dict) else None
    return f"{_text(title)}: {what}" if title else what


def save_figure(fig, out_png) -> Path:
    """Write a figure to a PNG file atomically (a hidden temporary file, then a rename)."""
    return _save(fig, out_png)
