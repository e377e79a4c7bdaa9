"""``fvthermal plot``: redraw the plots of a saved result folder."""

from __future__ import annotations

from pathlib import Path

from ..errors import FvthermalError

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "plot"
HELP = "redraw the plots of a saved result"
DESCRIPTION = """\
Redraw probes.png, profiles.png and ledger.png of a saved result folder (made by
'fvthermal run') without re-running it; needs matplotlib. --measured overlays
measured probe temperatures. PNG files already in the folder are replaced (the
command says which); the result's data files are never touched.

Measured data: a CSV file with a header line time_s,<probe>,... where a column
named <probe> or <probe>_C is in °C and <probe>_K in kelvin; an empty cell
means not measured then; lines starting with # are comments.

Examples:
  fvthermal plot fvthermal-results/run-20261215-081500
  fvthermal plot RESULT_DIR --measured bench.csv"""


def add_arguments(parser) -> None:
    parser.add_argument("result_dir", metavar="RESULT_DIR", help="a result folder written by 'fvthermal run'")
    parser.add_argument("--measured", metavar="FILE.csv",
                        help="measured probe temperatures to overlay: time_s [s], then <probe> or <probe>_C [°C] "
                             "or <probe>_K [K] columns")


def run(args) -> int:
    d = Path(args.result_dir)
    if not d.is_dir():
        raise FvthermalError(f"RESULT_DIR {str(d)!r} is not a folder; allowed: a result folder of 'fvthermal run'")
    from .. import plots
    from ..results import load_result

    loaded = load_result(d)
    if args.measured:
        plots.check_measured_csv(args.measured, probes=list(loaded.probes or {}))
    before = {p.name for p in d.glob("*.png")}
    written = plots.write_plots(d, measured_csv=args.measured)
    replaced = [p for p in written if p.name in before]
    for p in written:
        print(f"{p}  (replaced the existing {p.name})" if p in replaced else str(p))
    if replaced:
        print(f"{len(replaced)} PNG file(s) replaced in {d}; the result's data files are unchanged")
    return 0
