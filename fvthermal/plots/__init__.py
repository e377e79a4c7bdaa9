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
line, in the format described in :mod:`fvthermal.plots.measured`.

Modules: :mod:`~fvthermal.plots.common` (matplotlib on demand, atomic PNG,
shared axes and titles), :mod:`~fvthermal.plots.measured` (measured CSV),
:mod:`~fvthermal.plots.probes`, :mod:`~fvthermal.plots.profiles` and
:mod:`~fvthermal.plots.ledger` (the pictures of a result folder, drawn
together by :func:`write_plots`), :mod:`~fvthermal.plots.road` (a drive) and
:mod:`~fvthermal.plots.studies` (uncertainty bands, refinement profiles).
"""

from __future__ import annotations

from pathlib import Path

from ..results import load_result
from .common import PlotDependencyError, save_figure
from .ledger import (
    VOLUME_NAMES,
    boundary_label,
    ledger_figure,
    ledger_groups,
    plot_ledger,
    source_label,
    volume_label,
)
from .measured import check_measured_csv, read_measured_csv
from .probes import plot_probes, probes_figure
from .profiles import plot_profiles, profiles_figure
from .road import CORNER_NAMES, corner_label, road_figures
from .studies import bands_figure, refine_profiles_figure

# The old module's private helpers too, importable from here as before (``from ..plots import _mpl``); they are
# the submodules' own objects, so patch them where they live.
from .common import _MINUTES_BEYOND_S, _ZERO_C, _as_loaded, _figure, _mpl, _save, _time_label, _time_scale, _title  # noqa: F401
from .ledger import _GROUPS, _palette, _species, _stack  # noqa: F401
from .profiles import _PROFILE_PARTS, _draw_part, _probe_labels, _probe_marks, _profile_rows  # noqa: F401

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
