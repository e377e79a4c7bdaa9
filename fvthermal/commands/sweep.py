"""``fvthermal sweep``: a parameter sweep, locally or on a Dask cluster, into one table."""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import FvthermalError
from . import out_path, SOLVERS, add_config_arguments, default_out, finite_positive, load_config_from_args, positive_int, _sizing

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "table_text"]

NAME = "sweep"
HELP = "a parameter sweep (grid or Latin hypercube), locally or on a Dask cluster, into one table"
DESCRIPTION = """\
Run the test at every point of a design and collect one table of inputs and
results: final and peak probe temperatures [K], mean power [W], the energy
ledger's residual and the wall time (sweep.csv, sweep.parquet with pyarrow, and
summary.json in --out). Each point is written to points.jsonl as it finishes:
an interrupted sweep continues with --resume (same command) and loses nothing.
A failed point is reported with its error; the others complete (exit status 1
when a point failed).

--param KEY=SPEC (repeat for several keys): KEY is a configuration key
(geometry.rod.d_m, heat_transfer.fan_air_speed_m_s, oil.nu40_cSt,
subdivision.rod, layout, test.segment[0].amplitudes_m[0], ...) or an alias
(test.amplitude_scale, test.frequency_scale, force.scale); SPEC is a list
a,b,c, a range lo:hi:n or lo:hi:n:log, or (with --lhs) a distribution
normal(mu,sigma) or uniform(lo,hi) (quote it in a shell). --grid (the
default) runs every combination; --lhs N draws N Latin-hypercube points (--seed S).

Locally the points run on a process pool (--jobs, default the cores); with
--scheduler tcp://host:port on a Dask distributed cluster (pip install
'fvthermal[dist]'; the workers need fvthermal installed).

Examples:
  fvthermal sweep --param heat_transfer.fan_air_speed_m_s=0,2,5 --param subdivision.rod=3,6,12
  fvthermal sweep --param geometry.rod.d_m=0.018:0.026:5 --duration 3000 --out rod-study
  fvthermal sweep --param 'oil.nu40_cSt=uniform(10,30)' --param test.amplitude_scale=0.8:1.2:3 --lhs 50 --seed 1
  fvthermal sweep --param subdivision.rod=3:96:6:log --scheduler tcp://10.0.0.5:8786 --out big --resume"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--param", action="append", metavar="KEY=SPEC", default=[],
                        help="a swept key and its values: a,b,c | lo:hi:n[:log] | normal(mu,sigma) | uniform(lo,hi)")
    g = parser.add_mutually_exclusive_group()
    g.add_argument("--grid", action="store_true", help="every combination of the lists and ranges (the default)")
    g.add_argument("--lhs", type=positive_int, metavar="N", help="N Latin-hypercube points (scipy.stats.qmc)")
    parser.add_argument("--seed", type=int, metavar="S", help="with --lhs: the random seed (default 0)")
    parser.add_argument("--solver", choices=SOLVERS, help="solver of every point (default: the configuration's, periodic)")
    parser.add_argument("--duration", type=finite_positive, metavar="S", help="test duration [s] (default: the configuration's)")
    parser.add_argument("--jobs", type=positive_int, metavar="N", help="local worker processes (default: the machine's cores)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a Dask distributed scheduler, e.g. tcp://host:8786")
    parser.add_argument("--connect-timeout", type=finite_positive, default=5.0, metavar="S",
                        help="seconds to wait for the scheduler")
    parser.add_argument("--out", type=out_path, metavar="DIR", help="sweep folder (default: fvthermal-results/sweep-<time>)")
    parser.add_argument("--resume", action="store_true", help="continue the sweep in --out: run only the points not done")
    parser.add_argument("--force", action="store_true", help="start again in a non-empty --out (its sweep is deleted)")
    parser.add_argument("--stop-after", type=int, metavar="K",
                        help="run at most K new points, then stop (--resume continues): to split a sweep into batches")
    parser.add_argument("--json", action="store_true", help="print the JSON summary instead of the table")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    _sizing.add_size_arguments(parser)


def _c(v):
    return "" if v is None else f"{v - 273.15:.2f}"


def table_text(summary: dict, rows: list) -> str:
    """The table for people: inputs, status, final probe temperatures [°C], mean power [W], wall time [s]."""
    keys = [p["key"] for p in summary["params"]]
    probes = [c[len("final_K."):] for c in summary["columns"] if c.startswith("final_K.")]
    head = ["point", *keys, "status", *[f"{p} [°C]" for p in probes], "power [W]", "wall [s]"]
    body = []
    for r in rows:
        def fmt(v):
            return f"{v:.6g}" if isinstance(v, float) else str(v)
        body.append([str(r["point"]), *[fmt(r[k]) for k in keys], r["status"],
                     *[_c(r.get(f"final_K.{p}")) for p in probes],
                     "" if r.get("mean_power_W") is None else f"{r['mean_power_W']:.1f}",
                     "" if r.get("wall_s") is None else f"{r['wall_s']:.2f}"])
    width = [max(len(h), *(len(b[i]) for b in body)) if body else len(h) for i, h in enumerate(head)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(head, width)), "  ".join("-" * w for w in width)]
    lines += ["  ".join(c.rjust(w) for c, w in zip(b, width)) for b in body]
    return "\n".join(lines)


#: Keys that change a run's size: a sweep over them is estimated point by point, any other one run times the points.
_SIZE_KEYS = ("subdivision", "solver", "test.duration_s", "test.segment", "clamp", "layout", "geometry")


def _check_sweep_size(cfg, params, method, args) -> None:
    """The shared size guard over the whole sweep (every point's estimate), before any point runs."""
    import os

    from ..studies.params import apply_values, design_points

    option = "--lhs" if method == "lhs" else "--grid"
    if method == "lhs":
        _sizing.check_runs(args.lhs, "--lhs")
    points = design_points(params, method, args.lhs, args.seed if args.seed is not None else 0)
    parallel = 1 if args.scheduler is None and args.jobs == 1 else (args.jobs or os.cpu_count() or 1)
    if any(p.key.startswith(_SIZE_KEYS) for p in params):
        configs = [apply_values(cfg, v) for v in points]
        _sizing.check_study(cfg, args, solver=args.solver, configs=configs, option=option, parallel=parallel)
    else:
        _sizing.check_study(cfg, args, solver=args.solver, runs=len(points), option=option, parallel=parallel)


def run(args) -> int:
    import sys

    from ..studies.params import parse_params
    from ..studies.sweep import run_sweep

    cfg = load_config_from_args(args)
    params = parse_params(args.param, cfg)
    if args.seed is not None and not args.lhs:
        raise FvthermalError(f"--seed {args.seed}: allowed only with --lhs N")
    if args.resume and not args.out:
        raise FvthermalError("--resume needs --out DIR: the folder of the sweep to continue")
    if args.resume and args.force:
        raise FvthermalError("--resume and --force: choose one (continue the sweep, or start it again)")
    method = "lhs" if args.lhs else "grid"
    _check_sweep_size(cfg, params, method, args)
    out = Path(args.out) if args.out else default_out("sweep")
    show = not args.json and not args.quiet and sys.stderr.isatty()

    def on_point(rec):
        if show:
            msg = "ok" if rec["status"] == "ok" else f"FAILED: {rec['error']}"
            sys.stderr.write(f"point {rec['point']}: {msg}\n")

    summary = run_sweep(cfg, params, out=out, method=method, n=args.lhs, seed=(args.seed if args.seed is not None else 0),
                        solver=args.solver, duration=args.duration, jobs=args.jobs, scheduler=args.scheduler,
                        connect_timeout=args.connect_timeout, resume=args.resume, force=args.force,
                        stop_after=args.stop_after, on_point=on_point, size_limits=_sizing.size_limits(args))
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        import csv

        with open(summary["files"]["csv"], newline="") as fh:
            rows = []
            for r in csv.DictReader(fh):
                rows.append({k: _parse(v) for k, v in r.items()})
        print(table_text(summary, rows))
        print()
        print(f"{summary['ok']} of {summary['points']} points ok, {summary['failed']} failed"
              + (f", {summary['pending']} pending (continue with --resume --out {out})" if summary["pending"] else ""))
        for f in summary["failures"]:
            print(f"  point {f['point']} {f['inputs']}: {f['error']}")
        print(f"Table: {summary['files']['csv']}" + (f" and {summary['files']['parquet']}" if summary["files"]["parquet"] else ""))
    return 1 if summary["failed"] else 0


def _parse(v: str):
    if v == "":
        return None
    try:
        return int(v)
    except ValueError:
        try:
            return float(v)
        except ValueError:
            return v
