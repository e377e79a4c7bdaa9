"""``fvthermal calibrate``: fit configuration parameters to measured probe temperatures (bounded least squares)."""

from __future__ import annotations

import json

from . import out_path, SOLVERS, add_config_arguments, finite_positive, load_config_from_args, positive_int, _sizing

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "calibrate"
HELP = "fit parameters (e.g. the external C and m) to measured probe temperatures"
DESCRIPTION = """\
Bounded least squares (scipy.optimize.least_squares) of the parameters named
with --fit on the measured temperatures of --measured. It prints the fitted
values, their standard errors and correlations from the Jacobian, and each
probe's residual. --out writes the calibrated configuration as TOML, but
only when the fit converged: a fit that does not converge says so, shows its
best point and exits with status 1.

--fit NAME[=LO:HI],...: continuous numeric configuration keys (as in
'fvthermal sensitivity --param'); the start is the configuration's value,
the default bounds are the key's allowed range.

--measured FILE: CSV with a header 'time_s' followed by probe columns:
<probe> or <probe>_C in °C, <probe>_K in kelvin; an empty cell means not
measured then; lines starting with # are comments. One data row means final
(stabilisation) values, compared with the periodic-steady solution. Several
rows are histories, compared with the periodic solution at those times.

Example (damper A of Ramos et al. 2005, Table 1, T_ini = 27 °C):
  printf 'time_s,T_top_C,T_int_C,T_low_C\\n6000,78,76,74\\n' > damperA.csv
  fvthermal calibrate damperA.toml --measured damperA.csv \\
      --fit heat_transfer.external_C=0.01:100,heat_transfer.external_m=0.1:1.5 --out calibrated.toml"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--measured", required=True, metavar="FILE", help="measured temperatures (CSV, format above)")
    parser.add_argument("--fit", required=True, action="append", metavar="NAME[=LO:HI],...",
                        help="parameters to fit with optional bounds (repeatable)")
    parser.add_argument("--solver", choices=SOLVERS,
                        help="solver of every run (default: periodic-steady for final values, periodic for histories)")
    parser.add_argument("--sigma", type=finite_positive, metavar="K",
                        help="measurement noise [K] for the standard errors (default: estimated from the residuals)")
    parser.add_argument("--max-evaluations", type=positive_int, metavar="N", help="model runs allowed (default 60 per parameter)")
    _sizing.add_size_arguments(parser)
    parser.add_argument("--out", type=out_path, metavar="FILE.toml", help="write the calibrated configuration (a new file; converged fits only)")
    parser.add_argument("--force", action="store_true", help="replace an existing --out file")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object: fitted, stderr, correlation, residuals_K, converged, ... (kelvin)")


def run(args) -> int:
    from pathlib import Path

    from ..calibration import calibrate as cal
    from ..damper.model import build_model
    from ..errors import ConfigError

    cfg = load_config_from_args(args)
    params = cal.parse_fit(args.fit)
    _sizing.check_study(cfg, args, solver=args.solver or "periodic-steady",
                        runs=args.max_evaluations or 60 * max(1, len(params)),
                        option="--max-evaluations" if args.max_evaluations else "--fit")
    if args.out is not None:
        out = Path(args.out)
        if out.exists() and not args.force:
            raise ConfigError(f"--out {out}: the file exists; allowed: a new file, or --force to replace it")
        if not out.parent.is_dir():
            raise ConfigError(f"--out {out}: the folder {str(out.parent)!r} does not exist")
        from ..results import check_writable

        check_writable(out, "--out file")  # a read-only folder is found now, not after the fit
    probes = [p.name for p in build_model(cfg).probes]
    measured = cal.read_measured(args.measured, probes)
    rep = cal.calibrate(cfg, params, measured, solver=args.solver, sigma_K=args.sigma, max_evaluations=args.max_evaluations)
    written = None
    if rep["converged"] and args.out is not None:
        written = str(cal.write_calibrated(cfg, rep, args.out, force=args.force))
    rep["out"] = written
    if args.json:
        from ..results import jsonable

        print(json.dumps(jsonable(rep), indent=2))
    else:
        print(cal.format_report(rep))
        if written:
            print(f"calibrated configuration: {written}")
    return 0 if rep["converged"] else 1
