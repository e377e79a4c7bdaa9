"""``fvthermal refine``: how fine must the rod (or the reserve tube) be? A mesh-refinement study."""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..errors import FvthermalError
from . import (SOLVERS, _sizing, add_clamp_arguments, add_layout_arguments, counts, default_out, finite_positive,
               load_config_from_args, positive_int)

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "refinement_study", "validate_sequences", "check_inputs", "within_tolerance"]

NAME = "refine"
HELP = "mesh-refinement study of the rod (and reserve-tube) subdivision"
DESCRIPTION = """\
A mesh-refinement study: the same test at increasing subdivisions of the rod
(--rod) and/or the reserve tube (--tube), in parallel over the machine's cores.
For each probe it prints the temperature at each level, the observed order, the
Richardson-extrapolated value, Roache's GCI of the finest pair (Celik et al.
2008), each level's difference from the extrapolated value, and with
--tolerance K the coarsest level within K kelvin of it on every probe: the
answer to "how fine must the rod be?". Writes refine.json, rod_profiles.csv and
rod_profiles.png (probe positions marked) into --out.

Examples:
  fvthermal refine --rod 3,6,12,24 --tolerance 0.05
  fvthermal refine my_damper.toml --rod 6,12,24 --tube 3,6,12 --duration 600 --json
  fvthermal refine --rod 3,6,12,24,48 --pt 2 --guide 4 --out study --force"""


def add_arguments(parser) -> None:
    parser.add_argument("config", nargs="?", metavar="CONFIG.toml",
                        help="TOML configuration, read on top of the reference damper (default: the reference damper)")
    add_layout_arguments(parser)
    parser.add_argument("--rod", metavar="N1,N2,...", help="rod segment counts, increasing, e.g. 3,6,12,24,48,96")
    parser.add_argument("--tube", metavar="M1,M2,...",
                        help="reserve-tube lateral counts, increasing (as many levels as --rod when both are given)")
    parser.add_argument("--pt", type=positive_int, metavar="K", help="pressure-tube segments K, fixed over the levels")
    parser.add_argument("--guide", type=positive_int, metavar="G", help="rod-guide segments G (>= 2), fixed over the levels")
    add_clamp_arguments(parser)
    parser.add_argument("--solver", choices=SOLVERS, help="solver of every level (default: the configuration's, periodic)")
    parser.add_argument("--duration", type=finite_positive, metavar="S", help="test duration [s] (default: the configuration's)")
    parser.add_argument("--tolerance", type=finite_positive, metavar="K",
                        help="report the coarsest level whose probes are all within K kelvin of the extrapolated values")
    parser.add_argument("--jobs", type=positive_int, metavar="N", help="worker processes (default: the machine's cores)")
    parser.add_argument("--json", action="store_true", help="print the report as one JSON object")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--out", metavar="DIR", help="result folder, created new (default: fvthermal-results/refine-<time>)")
    parser.add_argument("--force", action="store_true", help="replace an existing refine result folder")
    _sizing.add_size_arguments(parser)


# --------------------------------------------------------------------------------------------- checks
def validate_sequences(rods, tubes) -> int:
    """The number of levels of ``rods``/``tubes`` (each increasing, of equal lengths when both are given)."""
    rods, tubes = list(rods or []), list(tubes or [])
    n = max(len(rods), len(tubes))
    if n == 0:
        raise FvthermalError("refine: give --rod and/or --tube sequences, e.g. --rod 3,6,12,24")
    for name, seq in (("--rod", rods), ("--tube", tubes)):
        if seq and len(seq) != n:
            raise FvthermalError(f"refine: {name} has {len(seq)} levels, the other sequence {n}: allowed equal lengths")
        if seq and any(b <= a for a, b in zip(seq, seq[1:])):
            raise FvthermalError(f"refine: {name} {','.join(map(str, seq))} is not increasing")
    return n


def _sequences(args) -> tuple:
    rods = counts(args.rod, "--rod") if args.rod else []
    tubes = counts(args.tube, "--tube") if args.tube else []
    return rods, tubes, validate_sequences(rods, tubes)


def _check_out(out: Path, force: bool) -> None:
    if out.exists() or out.is_symlink():
        if not force:
            raise FvthermalError(f"output folder {str(out)!r} exists; choose another folder or use --force to replace it")
        if not out.is_dir() or not ((out / "COMPLETE").is_file() or not any(out.iterdir())):
            raise FvthermalError(f"output folder {str(out)!r} exists and is not an fvthermal result folder (no COMPLETE "
                                 f"marker); --force replaces only an earlier result: remove it yourself or choose another")


def check_inputs(args, cfg) -> tuple:
    """Everything that needs no computation; returns ``(levels, out)`` with the level configurations."""
    rods, tubes, n = _sequences(args)
    out = Path(args.out) if args.out else default_out("refine")
    _check_out(out, args.force)
    over = {}
    if args.pt is not None:
        over["subdivision.pressure_tube"] = args.pt
    if args.guide is not None:
        over["subdivision.rod_guide"] = args.guide
    if args.duration is not None:
        over["test.duration_s"] = float(args.duration)
    base = cfg.with_overrides(**over) if over else cfg
    solver = args.solver or base.get("solver.name", "periodic")
    levels = []
    for i in range(n):
        lv = {}
        if rods:
            lv["subdivision.rod"] = rods[i]
        if tubes:
            lv["subdivision.reserve_tube"] = tubes[i]
        c = base.with_overrides(**lv)
        _sizing.check_size(c, args, solver=solver)
        levels.append(c)
    return base, levels, rods, tubes, out


# --------------------------------------------------------------------------------------------- one level
def _refine_level(payload):
    """One level of a refinement study (runs in a worker process)."""
    from ..damper.config import from_tree
    from ..damper.model import build_model
    from ..damper.run import run_model

    tree, source, solver = payload
    cfg = from_tree(tree, source)
    model = build_model(cfg)
    res = run_model(model, solver)
    z, T, names = model.part_profile("rod", res.solution.T[-1])
    rod_probes = {p.name: float(p.position) for p in model.probes if p.part == "rod"}
    return {
        "subdivision": {p: cfg.get(f"subdivision.{p}") for p in ("rod", "pressure_tube", "reserve_tube", "rod_guide")},
        "n_volumes": len(model.volume_names),
        "probes_K": res.probes_K,
        "probe_volumes": {p.name: model.probe_volume(p) for p in model.probes},
        "rod_profile": {"s_m": [float(v) for v in z], "T_K": [float(v) for v in T],
                        "s_edges_m": [float(v) for v in model.segments["rod"].edges]},
        "rod_probes_s_m": rod_probes,
        "wall_s": res.solution.stats.wall_s,
        "residual": res.solution.ledger.residual,
        "t_end_s": float(res.solution.t[-1]),
    }


def within_tolerance(levels: list, extrapolated: dict, tolerance: float):
    """Index of the coarsest level whose every probe is within ``tolerance`` K of ``extrapolated`` (None if none).

    Probes without an extrapolated value are left out; every finer level must be within it too.

    >>> lv = [{"probes_K": {"a": 300.0}}, {"probes_K": {"a": 300.3}}, {"probes_K": {"a": 300.38}}]
    >>> within_tolerance(lv, {"a": 300.4}, 0.15)
    1
    """
    ok = []
    for lv in levels:
        diffs = [abs(lv["probes_K"][p] - f) for p, f in extrapolated.items() if f is not None]
        ok.append(bool(diffs) and max(diffs) <= tolerance)
    for i in range(len(ok)):
        if all(ok[i:]):
            return i
    return None


def refinement_study(cfg, rods=None, tubes=None, solver=None, jobs=None, *, levels_cfg=None, tolerance=None,
                     report_progress=None):
    """Run the levels of a refinement study in parallel; returns the JSON-ready report (README schema)."""
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from ..refinement import FORMAL_ORDER, convergence

    rods = list(rods or [])
    tubes = list(tubes or [])
    n = validate_sequences(rods, tubes)
    if levels_cfg is None:
        levels_cfg = []
        for i in range(n):
            over = {}
            if rods:
                over["subdivision.rod"] = rods[i]
            if tubes:
                over["subdivision.reserve_tube"] = tubes[i]
            levels_cfg.append(cfg.with_overrides(**over))
    payloads = [(c.tree, c.source, solver) for c in levels_cfg]
    workers = max(1, min(jobs or os.cpu_count() or 1, n))
    say = report_progress or (lambda done, total, lv: None)
    if workers == 1:
        levels = []
        for i, p in enumerate(payloads):
            levels.append(_refine_level(p))
            say(i + 1, n, levels[-1])
    else:
        levels = [None] * n
        with ProcessPoolExecutor(max_workers=workers) as ex:
            futs = {ex.submit(_refine_level, p): i for i, p in enumerate(payloads)}
            for k, fut in enumerate(as_completed(futs)):
                levels[futs[fut]] = fut.result()
                say(k + 1, n, levels[futs[fut]])
    T0 = float(cfg.get("test.initial_K") or cfg.get("test.ambient_K"))
    counts_ = [(rods[i] if rods else tubes[i]) for i in range(n)]
    sizes = [1.0 / c for c in counts_]
    report = {"levels": levels, "observed_order": {}, "extrapolated_K": {}, "gci": {}, "gci_K": {}, "notes": {},
              "reliable": {}, "formal_order": FORMAL_ORDER}
    probes = list(levels[0]["probes_K"])
    for p in probes:
        vals = [lv["probes_K"][p] for lv in levels]
        conv = convergence(vals, sizes, reference=T0, formal_order=FORMAL_ORDER)
        report["reliable"][p] = conv.reliable
        report["observed_order"][p] = conv.observed_order
        report["extrapolated_K"][p] = conv.extrapolated
        report["gci"][p] = conv.gci
        report["gci_K"][p] = conv.gci_abs
        if conv.note:
            report["notes"][p] = conv.note
    for lv in levels:
        lv["difference_K"] = {p: (None if report["extrapolated_K"][p] is None else lv["probes_K"][p] - report["extrapolated_K"][p])
                              for p in probes}
    report["gci_definition"] = "Roache GCI of the finest pair, safety factor 1.25, relative to the temperature rise T - T_initial"
    report["sizes"] = {"rod" if rods else "reserve_tube": counts_}
    if tolerance is not None:
        i = within_tolerance(levels, report["extrapolated_K"], tolerance)
        report["tolerance_K"] = tolerance
        report["within_tolerance"] = None if i is None else {"level": i, "subdivision": levels[i]["subdivision"],
                                                              "n_volumes": levels[i]["n_volumes"]}
    return report


# --------------------------------------------------------------------------------------------- output
def _write_refine(out: Path, report: dict, force: bool):
    """Write refine.json, rod_profiles.csv (and rod_profiles.png when matplotlib is there), atomically.

    The folder gets the permissions of a ``run`` result folder (0777 less the umask; mkdtemp alone makes 0700).
    """
    import shutil
    import tempfile

    from ..results import jsonable

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)
    try:
        (tmp / "refine.json").write_text(json.dumps(jsonable(report), indent=2, allow_nan=False) + "\n")
        lines = ["level,subdivision_rod,s_m,T_K"]
        for i, lv in enumerate(report["levels"]):
            for s, T in zip(lv["rod_profile"]["s_m"], lv["rod_profile"]["T_K"]):
                lines.append(f"{i},{lv['subdivision']['rod']},{s:.9g},{T:.9g}")
        (tmp / "rod_profiles.csv").write_text("\n".join(lines) + "\n")
        try:
            from ..plots import refine_profiles_figure, save_figure

            save_figure(refine_profiles_figure(report), tmp / "rod_profiles.png")
        except ImportError:
            pass
        (tmp / "COMPLETE").write_text(json.dumps({"kind": "refine", "files": ["refine.json", "rod_profiles.csv"]}) + "\n")
        if out.exists():
            if not force:
                raise FvthermalError(f"output folder {str(out)!r} exists; use --force")
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            os.rename(out, old)
            os.rename(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _table(report: dict, key: str) -> str:
    c = lambda T: T - 273.15  # noqa: E731
    fmt = lambda v, f: "-" if v is None else f.format(v)  # noqa: E731
    probes = list(report["levels"][0]["probes_K"])
    head = f"{key + ' N':>14} {'volumes':>8}  " + "  ".join(f"{p + ' [°C]':>12}" for p in probes) + f"  {'wall [s]':>9}"
    lines = [head, "-" * len(head)]
    for lv in report["levels"]:
        lines.append(f"{lv['subdivision'][key]!s:>14} {lv['n_volumes']:>8}  "
                     + "  ".join(f"{c(lv['probes_K'][p]):>12.4f}" for p in probes) + f"  {lv['wall_s']:>9.2f}")
    lines.append("")
    lines.append(f"{'difference from the extrapolated value [K]':<44}")
    for lv in report["levels"]:
        lines.append(f"{lv['subdivision'][key]!s:>14} {lv['n_volumes']:>8}  "
                     + "  ".join(f"{fmt(lv['difference_K'][p], '{:+.4f}'):>12}" for p in probes))
    lines.append("")
    lines.append(f"{'':>23}  " + "  ".join(f"{p:>12}" for p in probes))
    lines.append(f"{'order p':>23}  " + "  ".join(f"{fmt(report['observed_order'][p], '{:.2f}'):>12}" for p in probes))
    lines.append(f"{'extrap. °C':>23}  " + "  ".join(
        f"{fmt(None if report['extrapolated_K'][p] is None else c(report['extrapolated_K'][p]), '{:.4f}'):>12}" for p in probes))
    lines.append(f"{'GCI fine %':>23}  " + "  ".join(
        f"{fmt(None if report['gci'][p] is None else 100 * report['gci'][p], '{:.3f}'):>12}" for p in probes))
    lines.append(f"{'GCI band K':>23}  " + "  ".join(f"{fmt(report['gci_K'][p], '{:.4f}'):>12}" for p in probes))
    for p, n in report["notes"].items():
        lines.append(f"  note {p}: {n}")
    bad = [p for p, ok in (report.get("reliable") or {}).items() if not ok]
    if bad:
        lines.append(f"\nWARNING: the extrapolated values and GCI of {', '.join(bad)} are not reliable (observed order far "
                     f"from the scheme's {report.get('formal_order', 2):g}); read the level-to-level changes instead.")
    if "tolerance_K" in report:
        w = report["within_tolerance"]
        tol = report["tolerance_K"]
        if w is None:
            lines.append(f"\nNo level is within {tol:g} K of the extrapolated values on every probe: refine further.")
        else:
            lines.append(f"\nCoarsest level within {tol:g} K of the extrapolated values on every probe: "
                         f"{key} = {w['subdivision'][key]} ({w['n_volumes']} volumes)"
                         + (" -- judged against extrapolated values that are not reliable (above)." if bad else "."))
    return "\n".join(lines)


def run(args) -> int:
    _sequences(args)  # the option errors before the configuration is read
    _check_out(Path(args.out), args.force) if args.out else None
    cfg = load_config_from_args(args)
    base, levels_cfg, rods, tubes, out = check_inputs(args, cfg)  # every refusal before the first level runs
    solver = args.solver
    quiet = args.quiet or args.json

    def say(done, total, lv):
        if not quiet:
            import sys

            sub = ", ".join(f"{k} {v}" for k, v in lv["subdivision"].items() if k in ("rod", "reserve_tube"))
            print(f"refine: level {done}/{total} done ({sub}; {lv['n_volumes']} volumes, {lv['wall_s']:.1f} s)",
                  file=sys.stderr, flush=True)

    report = refinement_study(base, rods, tubes, solver, args.jobs, levels_cfg=levels_cfg, tolerance=args.tolerance,
                              report_progress=say)
    _write_refine(out, report, args.force)
    if args.json:
        from ..results import jsonable

        report["out"] = str(out)
        print(json.dumps(jsonable(report), indent=2))
        return 0
    print(_table(report, "rod" if rods else "reserve_tube"))
    print(f"\n{report['gci_definition']}\nResults: {out}")
    return 0
