"""``fvthermal fmu``: export a damper as an FMI 2.0 co-simulation FMU (needs the ``fmu`` extra)."""

from __future__ import annotations

from ..errors import FvthermalError
from . import add_config_arguments, finite_positive, load_config_from_args

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "fmu"
HELP = "export the damper as an FMI 2.0 co-simulation FMU (for Simulink, Dymola, CarMaker, FMPy...)"
DESCRIPTION = """\
Export a damper configuration (any layout, preset, subdivision, clamps) as an
FMI 2.0 co-simulation FMU built with pythonfmu (pip install 'fvthermal[fmu]').

Inputs: x_m [m], v_m_s [m/s], F_N [N] (used with the parameter force_input =
true; else the damper's own force tables), T_amb_K [K], air_speed_m_s [m/s].
Outputs: <probe>_K for every probe, oil_mean_K, power_W, force_factor,
gas_pressure_Pa, ledger_residual, thermal_time_s. Parameters: T_initial_K,
window_s (the averaging window, 5 s), force_input.

The FMU buffers the communication steps (fixed, e.g. 1 ms) and advances the
thermal model window by window with the windowed averaging of 'fvthermal road';
its temperatures are those of the last completed window (thermal_time_s). It
runs in the host's Python: fvthermal must be installed in that environment
(the FMU carries the configuration in resources/, not the package).

Examples:
  fvthermal fmu --out damper.fmu                       # the reference damper
  fvthermal fmu my_damper.toml --layout monotube --out mono.fmu
  python -c "import fmpy; fmpy.dump('damper.fmu')"     # its variables"""


def add_arguments(parser) -> None:
    add_config_arguments(parser, clamps=True)
    parser.add_argument("--out", required=True, metavar="FILE.fmu", help="the FMU file to write")
    parser.add_argument("--force", action="store_true", help="replace an existing FMU file")
    parser.add_argument("--step", type=finite_positive, default=1e-3, metavar="S",
                        help="the default experiment's communication step [s] written into the FMU")


def run(args) -> int:
    from pathlib import Path

    out = Path(args.out)
    if out.suffix != ".fmu":
        raise FvthermalError(f"--out {args.out!r}: allowed: a file name ending in .fmu")
    if out.exists() and not args.force:
        raise FvthermalError(f"--out {args.out!r} exists; use --force to replace it")
    try:
        import pythonfmu  # noqa: F401
    except ImportError:
        raise FvthermalError("fvthermal fmu needs pythonfmu: pip install 'fvthermal[fmu]'") from None
    cfg = load_config_from_args(args)
    from ..fmu import build_fmu, variable_table

    path = build_fmu(cfg, out, force=args.force, step_s=args.step)
    probes = [p["name"] for p in (cfg.get("probe") or [])]
    rows = variable_table(probes) + [("force_input", "parameter", "", "")]
    print(f"{cfg.get('title')}: FMI 2.0 co-simulation FMU written: {path}")
    for kind in ("parameter", "input", "output"):
        print(f"  {kind + 's':<11}" + ", ".join(f"{n} [{u}]" if u else n for n, c, u, _ in rows if c == kind))
    print("  runs in this Python environment (fvthermal must be importable where the FMU is used)")
    return 0
