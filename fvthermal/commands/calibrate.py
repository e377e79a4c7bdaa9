"""``fvthermal calibrate``: fit configuration parameters to measured probe temperatures (bounded least squares)."""

from __future__ import annotations

import json

from . import out_path, SOLVERS, add_config_arguments, finite_positive, load_config_from_args, positive_int, _sizing

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "calibrate"
HELP = "fit parameters (e.g. the external C and m) to measured probe temperatures"
DESCRIPTION = """\
Bounded least squares (scipy.optimize.least_squares) of the parameters named
with --fit on the measured temperatures of --measured. Positive coefficients
are fitted in log space. It prints the fitted values, their standard errors,
each one's ratio to the published correlation value, whether it is identified
(inside its bounds, relative standard error <= 50 %), the correlation matrix
and each probe's residual. A fit is converged only when the optimiser stopped
on a tolerance AND every parameter is identified. --out writes the calibrated
configuration as TOML, but only for a converged fit: a fit that does not
converge says so, shows its best point and exits with status 1.

--fit NAME[=LO:HI][:normal(MU,SIGMA)],...: continuous numeric configuration
keys (as in 'fvthermal sensitivity --param'; list elements as clamp[1].key);
the start is the configuration's value, the default bounds are the key's
allowed range; normal(MU,SIGMA) adds a Gaussian prior (a regularised fit;
NAME=normal(MU,SIGMA) alone keeps the default bounds).

--also CONFIG.toml=FILE.csv: one more configuration of the same damper with
its own measurements (with and without clamps, another test wave), fitted at
the same time with the same parameters (repeatable).

After the fit, the calibrated configuration is solved once more on a mesh one
level finer (every refinable part's segments doubled, periodic-steady) and the
estimated discretisation error of the fitted mesh is stated when it exceeds
0.2 K (--no-mesh-error skips this run): a fit on an unconverged mesh absorbs
that error into the fitted constants.

--measured FILE: CSV with a header 'time_s' followed by probe columns:
<probe> or <probe>_C in °C, <probe>_K in kelvin; an empty cell means not
measured then; lines starting with # are comments. One data row means final
(stabilisation) values, compared with the periodic-steady solution. Several
rows are histories, compared with the periodic solution at those times.

Example (damper A of Ramos et al. 2005 in the test machine as tested, Table 1,
T_ini = 27 °C; both files ship in the repository's examples/):
  fvthermal calibrate examples/damperA_rig.toml --measured examples/damperA_measured.csv \\
      --probes T_top,T_int,T_low --fit heat_transfer.scale.external=0.1:20 --out damperA_calibrated.toml"""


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
    parser.add_argument("--probes", metavar="P,Q,...",
                        help="fit only these of the measured probes (default: every probe in the file)")
    parser.add_argument("--also", action="append", default=[], metavar="CONFIG.toml=FILE.csv",
                        help="another configuration and its measurements, fitted together with the first (repeatable)")
    parser.add_argument("--no-mesh-error", dest="mesh_error", action="store_false",
                        help="skip the run one refinement level finer that estimates the mesh's discretisation error")
    _sizing.add_size_arguments(parser)
    parser.add_argument("--out", type=out_path, metavar="FILE.toml", help="write the calibrated configuration (a new file; converged fits only)")
    parser.add_argument("--force", action="store_true", help="replace an existing --out file")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object: fitted, stderr, correlation, residuals_K, converged, ... (kelvin)")


def run(args) -> int:
    from pathlib import Path

    from ..calibration import calibrate as cal
    from ..damper.config import load_config
    from ..damper.model import build_model
    from ..errors import ConfigError

    cfg = load_config_from_args(args)
    params = cal.parse_fit(args.fit, cfg)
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
    if args.probes:
        measured = cal.select_probes(measured, args.probes)
    also = []
    for spec in args.also:
        cfile, sep, mfile = spec.rpartition("=")
        if not sep or not cfile or not mfile:
            raise ConfigError(f"--also {spec!r}: allowed CONFIG.toml=FILE.csv")
        c2 = load_config(cfile)
        m2 = cal.read_measured(mfile, [p.name for p in build_model(c2).probes])
        also.append((cfile, c2, cal.select_probes(m2, args.probes) if args.probes else m2))
    rep = cal.calibrate(cfg, params, measured, solver=args.solver, sigma_K=args.sigma, max_evaluations=args.max_evaluations,
                        also=also)
    rep["discretisation"] = None
    if args.mesh_error and rep["mode"] == "final":
        from ..calibration.discretisation import discretisation_error

        at = cal.set_parameters(cfg, rep["fitted"])
        steady = rep["solver"] == "periodic-steady"
        rep["discretisation"] = discretisation_error(at, rep["model_K"] if steady else None)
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
