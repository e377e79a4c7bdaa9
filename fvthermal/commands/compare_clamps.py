"""``fvthermal compare-clamps``: the same test with and without clamps to the test machine."""

from __future__ import annotations

import json

from ..errors import FvthermalError
from . import (SOLVERS, _sizing, add_config_arguments, finite_positive, load_config_from_args, progress,
               reference_clamp_dicts)

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "compare"]

NAME = "compare-clamps"
HELP = "the test with and without clamps to the test machine, side by side"
DESCRIPTION = """\
Run the same test twice, without any clamp (the paper's baseline) and with the
configuration's [[clamp]] tables (the reference clamps, rod top and base, when
it has none, or with --clamps), and print each probe side by side, the heat
through every clamp (to a machine at a fixed temperature or to a machine of
finite heat capacity, kind = "mass") and both energy balances.

Examples:
  fvthermal compare-clamps
  fvthermal compare-clamps my_damper.toml --duration 1200 --json"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--solver", choices=SOLVERS, help="solver of both runs (default: the configuration's, periodic)")
    parser.add_argument("--duration", type=finite_positive, metavar="S", help="test duration [s] (default: the configuration's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object (kelvin, joules)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    _sizing.add_size_arguments(parser)


def compare(r0, r1, clamps) -> dict:
    """The JSON report of two damper results (without, with clamps)."""
    import math

    e0, e1 = r0.summary()["energy"], r1.summary()["energy"]
    dur = float(r1.solution.t[-1])
    dur = dur if math.isfinite(dur) and dur > 0 else None
    clamp_J = dict(e1.get("clamps_J") or {})
    return {
        "probes_K": {p: {"without": r0.probes_K[p], "with": r1.probes_K[p], "difference": r1.probes_K[p] - r0.probes_K[p]}
                     for p in r0.probes_K},
        "clamps_J": clamp_J,
        "clamps_mean_W": {b: (None if v is None or dur is None else v / dur) for b, v in clamp_J.items()},
        "energy_without": e0,
        "energy_with": e1,
        "clamps": clamps,
    }


def run(args) -> int:
    if args.clamps is False:
        raise FvthermalError("compare-clamps --no-clamps: meaningless (the comparison runs without clamps itself); "
                             "allowed: --clamps or neither")
    base = load_config_from_args(args)
    solver = args.solver or base.get("solver.name", "periodic")
    _sizing.check_size(base, args, solver=solver, runs=2)  # the reference clamps add no volume
    without = base.with_overrides(clamp=[])
    with_ = base if base.get("clamp") else base.with_overrides(clamp=reference_clamp_dicts(base))
    from ..damper.model import build_model
    from ..damper.run import run_model

    m0, m1 = build_model(without), build_model(with_)
    r0 = run_model(m0, args.solver, duration=args.duration, progress=progress(args, "no clamps"))
    r1 = run_model(m1, args.solver, duration=args.duration, progress=progress(args, "clamps   "))
    report = compare(r0, r1, with_.get("clamp"))
    if args.json:
        from ..results import jsonable

        print(json.dumps(jsonable(report), indent=2))
        return 0
    from .run import energy_line

    print(f"{'probe':<8} {'no clamps [°C]':>15} {'clamps [°C]':>12} {'difference [K]':>15}")
    for p, d in report["probes_K"].items():
        print(f"{p:<8} {d['without'] - 273.15:>15.2f} {d['with'] - 273.15:>12.2f} {d['difference']:>15.2f}")
    print()
    for b, v in report["clamps_J"].items():
        w = report["clamps_mean_W"][b]
        if v is None:
            print(f"heat through {b}: not recorded (this run stored no path heat rates)")
        else:
            print(f"heat through {b}: {v / 1e3:.1f} kJ" + (f" (mean {w:.2f} W)" if w is not None else ""))
    print()
    print("without clamps: " + energy_line(report["energy_without"], clamps=False).replace("Energy: ", ""))
    print("with clamps:    " + energy_line(report["energy_with"], clamps=False).replace("Energy: ", ""))
    return 0
