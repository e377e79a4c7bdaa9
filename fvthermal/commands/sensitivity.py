"""``fvthermal sensitivity``: the paper's correlation sensitivity study and local derivatives of the probes."""

from __future__ import annotations

import json

from . import SOLVERS, _sizing, add_config_arguments, finite_positive, load_config_from_args

__all__ = ["NAME", "HELP", "DESCRIPTION", "add_arguments", "run"]

NAME = "sensitivity"
HELP = "which correlation groups and parameters the probe temperatures depend on"
DESCRIPTION = """\
The sensitivity study of Ramos et al. (2005, section 5): each correlation
group's coefficient (heat_transfer.scale.<group>: internal, disc, external,
free, gas_gap) is multiplied by --factor in turn, and the relative change of
every probe's temperature rise above the initial temperature is printed,
groups ranked by their largest effect. With --param KEY, also the local
derivative d(T_probe)/d(KEY) of any numeric configuration key, by central
differences with a step relative to its value (--rel-step), and the
elasticity (KEY/rise) d(T_probe)/d(KEY).

The default solver is periodic-steady (the stabilisation temperatures, a
fraction of a second per run); --solver periodic uses the values at the end
of the test.

Examples:
  fvthermal sensitivity
  fvthermal sensitivity --factor 2 --param heat_transfer.external_C geometry.reserve_oil_level_mid_m
  fvthermal sensitivity my_damper.toml --json"""


def add_arguments(parser) -> None:
    add_config_arguments(parser)
    parser.add_argument("--factor", type=finite_positive, default=2.0, help="multiplier of each group's coefficient")
    parser.add_argument("--param", action="extend", nargs="+", default=[], metavar="KEY",
                        help="numeric configuration keys to differentiate (one or more; repeatable), e.g. heat_transfer.external_C")
    parser.add_argument("--rel-step", type=finite_positive, default=1e-2, metavar="R",
                        help="finite-difference step relative to the value (the step is R when the value is 0)")
    parser.add_argument("--solver", choices=SOLVERS, default="periodic-steady", help="solver of every run")
    parser.add_argument("--json", action="store_true", help="print one JSON object (kelvin; relative changes as fractions)")
    _sizing.add_size_arguments(parser)


def run(args) -> int:
    from ..calibration.sensitivity import sensitivity_report
    from ..errors import ConfigError

    cfg = load_config_from_args(args)
    if args.factor == 1.0:
        raise ConfigError("--factor = 1: no change to study; allowed a number > 0 other than 1")
    from ..calibration.sensitivity import SCALE_GROUPS

    # the base run, one per group, two per derivative (central differences)
    _sizing.check_study(cfg, args, solver=args.solver, runs=1 + len(SCALE_GROUPS) + 2 * len(args.param),
                        option="--param" if args.param else "groups")
    rep = sensitivity_report(cfg, factor=args.factor, params=args.param, rel_step=args.rel_step, solver=args.solver)
    if args.json:
        from ..results import jsonable

        print(json.dumps(jsonable(rep), indent=2))
        return 0
    T0 = rep["T_ini_K"]
    probes = list(rep["base_K"])
    print(f"Relative change of the temperature rise (T - T_ini, T_ini = {T0 - 273.15:.2f} °C) with each group's "
          f"coefficient x {rep['factor']:g} ({rep['solver']}):")
    print(f"{'group':<10}" + "".join(f"{p:>10}" for p in probes))
    print(f"{'(rise K)':<10}" + "".join(f"{rep['base_K'][p] - T0:>10.2f}" for p in probes))
    for g in rep["ranking"]:
        rel = rep["groups"][g]["relative_change"]
        print(f"{g:<10}" + "".join(f"{100 * rel[p]:>9.1f}%" for p in probes))
    if rep["derivatives"]:
        print()
        print("Local derivatives dT/dp [K per unit of p] (elasticity (p/rise) dT/dp):")
        for key, d in rep["derivatives"].items():
            print(f"{key} = {d['value']:g} (step {d['step']:.3g}, {d['scheme']})")
            for p in probes:
                el = d["elasticity"][p]
                print(f"  {p:<8} {d['dT_dp'][p]:>12.5g}" + ("" if el is None else f"   ({el:+.3f})"))
    return 0
