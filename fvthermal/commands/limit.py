"""``fvthermal limit``: the largest scale of the test wave that keeps every temperature limit."""

from __future__ import annotations

import argparse
import json

from ..errors import FvthermalError
from . import _sizing, add_config_arguments, finite_positive, load_config_from_args

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "parse_limit_option"]

NAME = "limit"
HELP = "the largest amplitude, frequency or power of the test that keeps every temperature limit"
DESCRIPTION = """\
Find by bisection on the periodic steady state the largest scale of the test
wave (--scale amplitude: every amplitude x s; frequency: every frequency x s,
the same wave faster; power: every force x s) that keeps every temperature
limit of the configuration's [limits], and name the limit that binds. Then run
the transient test (periodic solver, 10 x the configured duration unless
--crossing-duration) at the answer and 5, 10 and 20 % above it, and report when
each limit is first crossed.

Limits come from the configuration,
  [limits.seal]
  part = "rod_guide"      # a part, a volume, a probe, "oil" or "gas"
  max_K = 393.15
  source = "rod seal maker's data sheet"
or from --limit NAME=PART:MAX_K (repeatable; source "command line").

Examples:
  fvthermal limit my_damper.toml --scale amplitude
  fvthermal limit --limit seal=rod_guide:393.15 --limit oil=oil:403.15 --scale power --json"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--scale", choices=("amplitude", "frequency", "power"), default="amplitude",
                        help="what is scaled: the wave's amplitudes, its frequencies, or the damper's force (power)")
    parser.add_argument("--limit", action="append", default=[], metavar="NAME=PART:MAX_K",
                        help="a limit in addition to the configuration's [limits], e.g. seal=rod_guide:393.15")
    parser.add_argument("--tol", type=finite_positive, default=0.05, metavar="K",
                        help="bisection tolerance: the binding temperature ends within K kelvin below its limit")
    parser.add_argument("--crossing-duration", type=finite_positive, metavar="S",
                        help="length of the transient runs that time the crossings (default: 10 x the test duration)")
    parser.add_argument("--no-crossing", action="store_true", help="skip the transient runs (the steady answer only)")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object (kelvin, seconds)")
    _sizing.add_size_arguments(parser)


def parse_limit_option(text: str) -> tuple:
    """``"seal=rod_guide:393.15"`` -> ``("seal", {"part": "rod_guide", "max_K": 393.15, "source": "command line"})``.

    >>> parse_limit_option("oil=oil:403.15")
    ('oil', {'part': 'oil', 'max_K': 403.15, 'source': 'command line'})
    """
    name, sep, rest = text.partition("=")
    part, sep2, T = rest.rpartition(":")
    if not sep or not sep2 or not name.strip() or not part.strip():
        raise FvthermalError(f"--limit {text!r}: allowed NAME=PART:MAX_K, e.g. seal=rod_guide:393.15")
    try:
        T_K = float(T)
    except ValueError:
        raise FvthermalError(f"--limit {text!r}: MAX_K = {T!r} is not a number (kelvin)") from None
    return name.strip(), {"part": part.strip(), "max_K": T_K, "source": "command line"}


def run(args) -> int:
    from ..damper.model import build_model
    from ..studies.limits import crossing_runs, find_limit_scale, parse_limits, resolve_limits

    cfg = load_config_from_args(args)
    if args.limit:
        table = dict(cfg.get("limits") or {})
        for text in args.limit:
            name, d = parse_limit_option(text)
            table[name] = d
        cfg = cfg.with_overrides(limits=table)
    parse_limits(cfg)
    # the bisection: up to ~40 periodic steady states; then 4 transient periodic runs of the crossing duration
    _sizing.check_study(cfg, args, solver="periodic-steady", runs=40, option="--scale " + args.scale)
    if not args.no_crossing:
        dur = args.crossing_duration or 10 * float(cfg.get("test.duration_s"))
        _sizing.check_study(cfg, argparse.Namespace(**{**vars(args), "duration": dur}), solver="periodic", runs=4,
                            option="--crossing-duration" if args.crossing_duration else "crossing runs")
    resolve_limits(build_model(cfg))  # a limit on a part that does not exist: refused before the search
    found = find_limit_scale(cfg, args.scale, tol_K=args.tol)
    if not args.no_crossing and found["binding"] != "stroke":
        found["crossings"] = crossing_runs(cfg, found, duration=args.crossing_duration)
    if args.json:
        from ..results import jsonable

        print(json.dumps(jsonable(found), indent=1))
        return 0
    s = found["scale"]
    print(f"{cfg.get('title')}: largest {args.scale} scale keeping every limit: {s:.4f} "
          f"(bisection bracket [{found['bracket'][0]:.5f}, {found['bracket'][1]:.5f}], tolerance {found['tol_K']:g} K)")
    if found["binding"] == "stroke":
        print(f"binding: the damper's stroke ({found['stroke_note']})")
    else:
        print(f"binding: {found['binding']} at {found['binding_T_K'] - 273.15:.2f} °C "
              f"(limit {found['binding_max_K'] - 273.15:.2f} °C) at the periodic steady state")
    print()
    print(f"{'limit':<10} {'part':<14} {'max [°C]':>9} {'steady [°C]':>12} {'margin [K]':>11}  where")
    for n, r in found["limits"].items():
        print(f"{n:<10} {r['part']:<14} {r['max_K'] - 273.15:>9.2f} {r['T_K'] - 273.15:>12.2f} {r['margin_K']:>11.3f}  {r['where']}")
    if found.get("crossings"):
        print()
    for c in found.get("crossings", []):
        if "note" in c:
            print(f"  scale {c['scale']:.4f} (+{c['over_percent']:g} %): {c['note']}")
            continue
        crossed = {n: t for n, t in c["first_crossed_s"].items() if t is not None}
        if c["over_percent"] == 0 and all(-c["margin_K"][n] <= found["tol_K"] for n in crossed):
            what = (f"every limit kept within the tolerance (smallest margin over the history "
                    f"{min(c['margin_K'].values()):+.3f} K)")
        else:
            what = ", ".join(f"{n} crossed at {t:.0f} s" for n, t in crossed.items()) or f"no limit crossed in {c['duration_s']:g} s"
        print(f"  transient at scale {c['scale']:.4f} (+{c['over_percent']:g} %): {what}")
    return 0
