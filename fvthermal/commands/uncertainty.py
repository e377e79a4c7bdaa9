"""``fvthermal uncertainty``: every probe's history as a mean and a 5–95 % band, and what drives the band."""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import FvthermalError
from . import out_path, SOLVERS, add_config_arguments, default_out, finite_positive, load_config_from_args, positive_int, _sizing

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "uncertainty"
HELP = "uncertainty bands of the probe temperatures (Latin hypercube or linearised) and which input drives them"
DESCRIPTION = """\
Propagate uncertain inputs to the probe temperatures: every probe's history as
a mean and a 5-95 % band, and the ranking of the inputs by their share of the
band at the end of the test. --param KEY=DIST (repeat) with DIST normal(mu,sigma)
or uniform(lo,hi); the inputs are taken as independent.

--method lhs (default): --samples N Latin-hypercube runs (scipy.stats.qmc,
--seed S); quantiles of the samples; ranking by standardised regression
coefficients. --method linear: 1 + 2k runs for k inputs (central differences
at mean +- sigma), the linearised band; a quick answer when the response is
close to linear. Writes uncertainty.json and bands.csv (kelvin) into --out, and
with --plot uncertainty.png (°C).

Examples:
  fvthermal uncertainty --param 'heat_transfer.scale.external=normal(1,0.15)' \\
      --param 'heat_transfer.contact_resistance_m2K_W=uniform(0,2e-4)' --samples 40 --plot
  fvthermal uncertainty --param 'oil.nu40_cSt=normal(15,1)' --method linear --json"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--param", action="append", metavar="KEY=DIST", default=[],
                        help="an uncertain key: normal(mu,sigma) or uniform(lo,hi)")
    parser.add_argument("--samples", type=positive_int, default=32, metavar="N", help="--method lhs: the number of runs")
    parser.add_argument("--method", choices=("lhs", "linear"), default="lhs",
                        help="lhs: Latin-hypercube sampling; linear: linearised propagation from finite-difference sensitivities")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="random seed of the Latin hypercube")
    parser.add_argument("--solver", choices=SOLVERS, help="solver of every run (default: the configuration's, periodic)")
    parser.add_argument("--duration", type=finite_positive, metavar="S", help="test duration [s] (default: the configuration's)")
    parser.add_argument("--jobs", type=positive_int, metavar="N", help="local worker processes (default: the machine's cores)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a Dask distributed scheduler, e.g. tcp://host:8786")
    parser.add_argument("--connect-timeout", type=finite_positive, default=5.0, metavar="S", help="seconds to wait for the scheduler")
    parser.add_argument("--out", type=out_path, metavar="DIR", help="result folder, created new (default: fvthermal-results/uncertainty-<time>)")
    parser.add_argument("--force", action="store_true", help="replace the files in an existing --out")
    parser.add_argument("--plot", action="store_true", help="draw the bands into uncertainty.png (needs matplotlib)")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object (kelvin)")
    _sizing.add_size_arguments(parser)


def run(args) -> int:
    from ..studies.params import parse_params
    from ..studies.uncertainty import as_json, plot_bands, propagate, write_bands_csv

    cfg = load_config_from_args(args)
    params = parse_params(args.param, cfg)
    import os

    runs = args.samples if args.method == "lhs" else 1 + 2 * len(params)
    _sizing.check_study(cfg, args, solver=args.solver, runs=runs, option="--samples" if args.method == "lhs" else
                        "--method linear", parallel=args.jobs or os.cpu_count() or 1)
    out = Path(args.out) if args.out else default_out("uncertainty")
    if out.exists() and any(out.iterdir()) and not args.force:
        raise FvthermalError(f"output folder {str(out)!r} exists and is not empty; use --force to replace its files")
    if not out.exists():
        from ..results import check_writable

        check_writable(out)  # a read-only place is found now, not after the runs
    if args.plot:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise FvthermalError("--plot needs matplotlib: pip install 'fvthermal[plot]'") from None
    res = propagate(cfg, params, method=args.method, samples=args.samples, seed=args.seed, solver=args.solver,
                    duration=args.duration, jobs=args.jobs, scheduler=args.scheduler, connect_timeout=args.connect_timeout,
                    size_limits=_sizing.size_limits(args))
    out.mkdir(parents=True, exist_ok=True)
    doc = as_json(res)
    doc["config_source"] = cfg.source
    (out / "uncertainty.json").write_text(json.dumps(doc, indent=1))
    write_bands_csv(res, out / "bands.csv")
    files = [str(out / "uncertainty.json"), str(out / "bands.csv")]
    if args.plot:
        files.append(str(plot_bands(res, out / "uncertainty.png", title=f"{cfg.get('title')}: mean and 5–95 % band")))
    if args.json:
        doc["out"] = str(out)
        doc["files"] = files
        print(json.dumps(doc, indent=1))
        return 0
    n = f"{res['samples']} Latin-hypercube samples" if res["method"] == "lhs" else f"{res['runs']} runs, linearised"
    print(f"{cfg.get('title')}: {n}, solver {res['solver']}" + (f"; {len(res['failed'])} failed" if res["failed"] else ""))
    print()
    print(f"{'probe':<8} {'mean [°C]':>10} {'5 % [°C]':>9} {'95 % [°C]':>10} {'std [K]':>8}   driven by")
    for p, f in res["final"].items():
        drivers = ", ".join(f"{r['key']} {100 * r['share']:.0f} %" for r in res["ranking"][p][:3]) or "-"
        print(f"{p:<8} {f['mean_K'] - 273.15:>10.2f} {f['p05_K'] - 273.15:>9.2f} {f['p95_K'] - 273.15:>10.2f} "
              f"{f['std_K']:>8.3f}   {drivers}")
    print()
    print("at the end of the test; ranking over all probes: "
          + ", ".join(f"{r['key']} {100 * r['share']:.0f} %" for r in res["ranking_overall"]))
    for f in res["failed"]:
        print(f"  sample {f['sample']} {f['inputs']}: {f['error']}")
    print(f"\nResults: {out}")
    for f in files:
        print(f"  {f}")
    return 0
