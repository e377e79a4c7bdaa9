"""``fvthermal run``: the thermal stability test, a table of the probes and a result folder."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..errors import FvthermalError
from . import out_path, SOLVERS, _sizing, add_config_arguments, default_out, finite_positive, load_config_from_args, progress

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run", "check_inputs", "summary_text", "probe_table"]

NAME = "run"
HELP = "run the thermal stability test"
DESCRIPTION = """\
Run the thermal stability test of a damper (the built-in reference damper of
Ramos et al. 2005 without a file): print the probe temperatures in °C over time
and at the end, the energy balance, and write a result folder (--out, created
new; an existing result is never replaced without --force).

Examples:
  fvthermal run                                     # reference damper, periodic solver, 6000 s
  fvthermal run my_damper.toml --rod 24 --plot      # a finer rod, with PNG plots
  fvthermal run --solver explicit --dt 0.01         # the paper's explicit Euler
  fvthermal run --plot --measured bench.csv         # overlay measured temperatures
  fvthermal run --json --quiet > summary.json       # one JSON object (kelvin, joules)"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--solver", choices=SOLVERS,
                        help="time integration (default: the configuration's solver.name, periodic)")
    parser.add_argument("--dt", type=finite_positive, metavar="S",
                        help="time step [s] (explicit/implicit: default 0.01 s; periodic: the first step)")
    parser.add_argument("--duration", type=finite_positive, metavar="S", help="test duration [s] (default: the configuration's)")
    parser.add_argument("--out", type=out_path, metavar="DIR", help="result folder, created new (default: fvthermal-results/run-<time>)")
    parser.add_argument("--force", action="store_true", help="replace an existing result folder")
    parser.add_argument("--json", action="store_true", help="print one JSON object (kelvin, joules) instead of the table")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--plot", action="store_true", help="write probes.png, profiles.png and ledger.png (needs matplotlib)")
    parser.add_argument("--measured", metavar="FILE.csv",
                        help="with --plot: measured probe temperatures to overlay. Header time_s [s], then <probe> "
                             "or <probe>_C columns in °C, <probe>_K in kelvin; empty cell = not measured; # = comment")
    parser.add_argument("--vtk", action="store_true", help="write a ParaView time series (paraview/damper.pvd and VTU files)")
    parser.add_argument("--full-history", action="store_true",
                        help="write the full history (history.csv, the path heat rates) even for a large network "
                             "(default: only when it holds at most 2e6 temperatures)")
    parser.add_argument("--error-estimate", action="store_true",
                        help="periodic solver only: measure the averaging error against a resolved run of two periods "
                             "(per probe and the volume of the largest error)")
    parser.add_argument("--mesh-error", action="store_true",
                        help="also solve the stabilisation temperatures on a mesh one level finer (every refinable part's "
                             "segments doubled) and state the estimated discretisation error of this mesh when it exceeds "
                             "0.2 K (two periodic-steady runs; summary key 'discretisation')")
    _sizing.add_size_arguments(parser)


def _check_options(args, solver) -> None:
    if args.measured and not args.plot:
        raise FvthermalError(f"--measured {args.measured!r} needs --plot (the measured data are drawn on probes.png); "
                             f"or overlay later with 'fvthermal plot RESULT_DIR --measured FILE'")
    if args.error_estimate and solver is not None and solver not in ("periodic", "windowed"):
        raise FvthermalError(f"--error-estimate with --solver {solver}: allowed only with --solver periodic or windowed "
                             f"(it measures the averaging, which {solver} does not do)")


def check_inputs(args, cfg) -> None:
    """Every check that needs no computation: options that go together, the measured CSV, the size."""
    solver = args.solver or cfg.get("solver.name")
    _check_options(args, solver)
    if args.measured:
        from ..plots import check_measured_csv

        check_measured_csv(args.measured, probes=[p.get("name") for p in (cfg.get("probe") or [])] or None)
    _sizing.check_size(cfg, args, solver=solver)


def probe_table(result, rows: int = 12) -> str:
    """The probe history as a table in °C (about ``rows`` lines)."""
    import numpy as np

    sol = result.solution
    names = list(result.probe_history_K)
    t = sol.t
    finite = np.isfinite(t)
    idx = np.unique(np.linspace(0, int(finite.sum()) - 1, min(rows, int(finite.sum()))).round().astype(int))
    head = f"{'time [s]':>10}  " + "  ".join(f"{n + ' [°C]':>12}" for n in names)
    lines = [head, "-" * len(head)]
    for i in idx:
        lines.append(f"{t[i]:>10.0f}  " + "  ".join(f"{result.probe_history_K[n][i] - 273.15:>12.2f}" for n in names))
    return "\n".join(lines)


def energy_line(e: dict, clamps: bool = True) -> str:
    """``Energy: input ..., stored ... (damper ..., machines ...), to amb ..., to clamp.x ..., residual ...``."""
    kj = lambda v: f"{v / 1e3:.1f} kJ"  # noqa: E731
    stored = f"stored {kj(e['stored_J'])}"
    if e.get("machines_stored_J"):
        stored += f" (damper {kj(e['damper_stored_J'])}, test machine {kj(sum(e['machines_stored_J'].values()))})"
    parts = [f"input {kj(e['input_J'])}", stored]
    parts += [f"to {b} {kj(v)}" for b, v in e["boundaries_J"].items()]
    line = "Energy: " + ", ".join(parts) + f", residual {e['residual']:.1e}"
    if clamps and e.get("clamps_J"):
        line += "\nHeat through the clamps: " + ", ".join(f"{c} {'not recorded' if v is None else kj(v)}"
                                                          for c, v in e["clamps_J"].items())
    return line


def summary_text(result) -> str:
    """The lines after the table: stabilisation temperatures, the energy balance, the solver, the error estimate."""
    s = result.summary()
    lines = ["", "Stabilisation (end of test):"]
    for n, T in s["probes_K"].items():
        lines.append(f"  {n:<8} {T - 273.15:7.2f} °C   (volume {s['probe_volumes'][n]})")
    lines.append("")
    lines.append(energy_line(s["energy"]))
    sv = s["solver"]
    lines.append(f"Solver: {sv['name']}, {sv['steps']} steps, {sv['wall_s']:.2f} s wall")
    for note in s.get("notices") or ():
        lines.append(f"Notice: {note}")
    est = s.get("averaging_error_K")
    if est:
        where = f" in volume {est['max_volume']}" if est.get("max_volume") else ""
        lines.append(f"Averaging error estimate (vs a resolved run): max {est['max_abs']:.3f} K{where}; probes: "
                     + ", ".join(f"{p} {v:.3f} K" for p, v in est.get("probes", {}).items()))
    for name, r in (s.get("limits") or {}).items():
        lines.append(f"Limit {name} ({r['part']}): peak {r['T_K'] - 273.15:.1f} °C, limit {r['max_K'] - 273.15:.1f} °C, "
                     f"margin {r['margin_K']:.2f} K"
                     + (f", first crossed at {r['first_crossed_s']:.0f} s" if r.get("first_crossed_s") is not None else ""))
    rv = (s.get("reservoir") or {}).get("final")
    if rv and "oil_level_m" in rv:
        lines.append(f"Reservoir (end, mean stroke): oil level {1e3 * rv['oil_level_m']:.1f} mm (up to "
                     f"{1e3 * rv['oil_level_max_m']:.1f} mm), gas {1e6 * rv['gas_volume_m3']:.1f} cm3 at "
                     f"{rv['gas_pressure_Pa'] / 1e5:.2f} bar (up to {rv['gas_pressure_max_Pa'] / 1e5:.2f}), gas force "
                     f"{rv['gas_force_N']:.0f} N")
    d = s.get("discretisation")
    if d:
        lines.append(f"Discretisation: {d['text']}")
    from ..damper.report import validity_message

    msg = validity_message(s.get("validity_outside_fraction"), result.model.config.get("physics"))
    if msg:
        lines.append(msg)
    return "\n".join(lines)


def run(args) -> int:
    _check_options(args, args.solver)  # before the configuration is read
    cfg = load_config_from_args(args)
    check_inputs(args, cfg)
    from .. import results

    out = Path(args.out) if args.out else default_out()
    results.check_output_dir(out, force=args.force)  # refuse before a long run, not after
    if args.plot:
        from ..plots import _mpl

        _mpl()  # matplotlib missing: refused now, not after the run
    from ..damper.model import build_model
    from ..damper.run import run_model

    model = build_model(cfg)
    res = run_model(model, args.solver, dt=args.dt, duration=args.duration, progress=progress(args),
                    error_estimate=args.error_estimate)
    if args.mesh_error:
        from ..calibration.discretisation import discretisation_error

        res.extra["discretisation"] = discretisation_error(cfg)
    failed = results.ledger_failure(res.solution)
    written = []
    full = True if getattr(args, "full_history", False) else None

    def before_marker(loaded):  # the pictures and the ParaView series are part of the result: before COMPLETE
        if args.plot:
            from .. import plots

            written.extend(p.relative_to(loaded.path) for p in plots.write_plots(loaded, measured_csv=args.measured))
        if args.vtk:
            from .. import vtk

            pv = vtk.write_vtk_series(model, res.solution, loaded.path / "paraview")
            written.append((pv / "damper.pvd" if (pv / "damper.pvd").is_file() else pv).relative_to(loaded.path))
        return [str(f) for f in written]

    path = results.write_damper_result(out, res, force=args.force, failed=failed, full_history=full,
                                       before_marker=before_marker if (args.plot or args.vtk) else None)
    extra_files = [str(path / f) for f in written]
    if failed:
        print(f"fvthermal: error: run failed: {failed}; its folder, marked FAILED: {path}", file=sys.stderr)
        return 1
    if args.json:
        s = res.summary()
        s["out"] = str(path)
        if not results.history_written(res.solution, full):
            s["history"] = results.history_note(res.solution, full)
        if extra_files:
            s["files"] = extra_files
        print(json.dumps(results.jsonable(s), indent=2))
    else:
        print(f"{cfg.get('title')}: {model.excitation.describe()}")
        print(f"{len(model.volume_names)} volumes, {len(model.network.paths)} paths; solver {res.solver}\n")
        print(probe_table(res))
        print(summary_text(res))
        print(f"\nResults: {path}")
        note = results.history_note(res.solution, full)
        if note != "written":
            print(f"  (history {note})")
        for f in extra_files:
            print(f"  {f}")
    return 0

