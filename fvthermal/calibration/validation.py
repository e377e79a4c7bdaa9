"""docs/validation.md: damper A of Ramos et al. (2005) Table 1 against this model and the paper's, side by side.

Regenerate with one command (writes ``validation.md`` and its plots into the folder; a few minutes)::

    python -m fvthermal.calibration.validation [--out docs]

Four configurations (docs/model.md §1, §7; issue 23), each with the four probes' relative differences
(T_exp − T_model)/(T_exp − T_ini), its fit (values, standard errors, ratio to the published correlation value,
identified or not) and the paper's sensitivity study (each correlation group ×2):

1. **paper, 17 volumes**: the ``paper`` preset as the paper ran it (17 volumes, no clamps), with its shipped
   constants, and their refit (external C, internal C) on A's three reserve-tube probes;
2. **paper, converged mesh**: the same physics and constants on the converged subdivision (the ``recommended``
   preset's), and the same refit;
3. **rig, published**: ``examples/damperA_rig.toml`` (the damper clamped in the test machine, still air, the
   recommended physics, converged) with every correlation constant at its published value, no fit;
4. **rig, calibrated**: the same, fitted on A's three reserve-tube probes (:data:`RIG_FIT`) from the published
   constants.

Plus the refinement study behind the ``recommended`` preset's subdivision (every probe within 0.2 K of the
Richardson-extrapolated value), the rig's fit refitted one refinement level finer and from another start (the
issue's "Done when"), and the reserve tube's axial profile with the oil level and the probe positions.
The reference damper is not damper A (its dimensions, wave and force curve are assumptions, docs/model.md §1.1).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from importlib import resources
from pathlib import Path

from ..errors import ConfigError

__all__ = ["TABLE1_PROBES", "RESERVE_TUBE", "FIT_CM", "FIT_PAPER", "FIT_RECOMMENDED", "RIG_FIT", "RIG_FILE", "load_table1",
           "paper_config", "recommended_config", "rig_config", "relative_difference", "damper_a_measured_csv", "paper_case",
           "compute", "render", "plots", "main", "START", "refinement_table", "LEVELS", "SHAPE_CHANGES", "shape_study",
           "smooth_rig", "smooth_cases",
           "converged_subdivision"]

TABLE1_PROBES = ("T_top", "T_int", "T_low", "T_rod")
RESERVE_TUBE = ("T_top", "T_int", "T_low")
#: The external law's C and m (one test wave cannot separate them).
FIT_CM = "heat_transfer.external_C=0.01:100,heat_transfer.external_m=0.1:1.5"
#: The two correlations Ramos et al. fitted: the external C (m = 0.5) and the internal C.
FIT_PAPER = "heat_transfer.external_C=0.01:100,heat_transfer.internal_C=0.001:100"
#: The recommended physics: the external C and the internal group's scale (any internal correlation).
FIT_RECOMMENDED = "heat_transfer.external_C=0.01:100,heat_transfer.scale.internal=0.05:100"
#: The rig's fit (examples/damperA_rig.toml): the external group's scale (its ratio to the published law).
RIG_FIT = "heat_transfer.scale.external=0.1:20"
#: The rig as tested, shipped with the repository (examples/, next to the package).
RIG_FILE = Path(__file__).resolve().parents[2] / "examples" / "damperA_rig.toml"
#: The start of the paper physics' fits: the shipped preset's constants.
START = {"heat_transfer.external_C": 8.0, "heat_transfer.external_m": 0.5}
#: The refinement study's levels: the recommended subdivision times these factors (rod, pressure tube, reserve tube,
#: guide = 64, 64, 96, 32 at 1).
LEVELS = (0.25, 0.5, 1.0, 2.0)


def load_table1() -> dict:
    """``{damper: {"T_ini": °C, "experiment": {probe: °C}, "model": {probe: °C}}}`` from the packaged CSV."""
    text = resources.files("fvthermal").joinpath("data/ramos2005_table1.csv").read_text(encoding="utf-8")
    rows = [r for r in csv.reader(text.splitlines()) if r and not r[0].startswith("#")]
    head, body = rows[0], rows[1:]
    out = {}
    for r in body:
        d = dict(zip(head, r))
        e = out.setdefault(d["damper"], {"T_ini": float(d["T_ini"])})
        e[d["source"]] = {p: float(d[p]) for p in TABLE1_PROBES}
    return out


def relative_difference(T_exp: float, T_model: float, T_ini: float) -> float:
    """The paper's metric, (T_exp − T_model)/(T_exp − T_ini)."""
    return (T_exp - T_model) / (T_exp - T_ini)


def _has_physics() -> bool:
    from ..damper.config import SCHEMA

    return "physics" in SCHEMA


def paper_config(cfg, T_ini_C: float):
    """The paper's physics at the initial (= ambient) temperature ``T_ini_C``: the preset, or its choices as overrides."""
    over = {"test.ambient_K": T_ini_C + 273.15, "clamp": []}
    if _has_physics():
        return cfg.with_overrides(physics="paper").with_overrides(**over)
    return cfg.with_overrides(**{**over, "heat_transfer.fan_air_speed_m_s": 0.0, "heat_transfer.radiation": False})


def recommended_config(cfg, T_ini_C: float):
    """The recommended physics at ``T_ini_C``, or None when the configuration has no presets yet."""
    if not _has_physics():
        return None
    return cfg.with_overrides(physics="recommended").with_overrides(**{"test.ambient_K": T_ini_C + 273.15, "clamp": []})


def damper_a_measured_csv(path, table=None) -> Path:
    """Write damper A's three reserve-tube temperatures as a one-row ``--measured`` file (°C)."""
    table = table or load_table1()
    a = table["A"]["experiment"]
    p = Path(path)
    p.write_text("# Ramos et al. (2005) Table 1, damper A, experiment (stabilisation temperatures, °C)\n"
                 "time_s," + ",".join(f"{q}_C" for q in RESERVE_TUBE) + "\n6000," + ",".join(f"{a[q]:g}" for q in RESERVE_TUBE) + "\n",
                 encoding="utf-8")
    return p


def converged_subdivision() -> dict:
    """The ``recommended`` preset's subdivision (the converged mesh of the reference damper)."""
    from ..damper.config import physics_preset

    return dict(physics_preset("recommended").get("subdivision", {}))


def _with_subdivision(cfg, sub: dict, factor: float = 1.0):
    least = {"rod_guide": 2, "reserve_tube": 3}  # the parts' natural divisions (the twin-tube layout)
    return cfg.with_overrides(**{f"subdivision.{k}": max(least.get(k, 1), int(round(v * factor))) for k, v in sub.items()})


def rig_config(T_ini_C: float | None = None):
    """examples/damperA_rig.toml (the rig as tested), or None when the examples are not next to the package."""
    from ..damper.config import load_config

    if not RIG_FILE.is_file():
        return None
    cfg = load_config(RIG_FILE)
    return cfg if T_ini_C is None else cfg.with_overrides(**{"test.ambient_K": T_ini_C + 273.15})


def _row(probes_K: dict, T_ini_C: float, exp: dict) -> dict:
    T = {p: probes_K[p] - 273.15 for p in TABLE1_PROBES}
    return {"T_C": T, "rise_K": {p: T[p] - T_ini_C for p in T},
            "rel": {p: relative_difference(exp[p], T[p], T_ini_C) for p in T}}


def _fit(c0, spec, measured, max_evaluations=60):
    from . import calibrate as cal

    return cal.calibrate(c0, cal.parse_fit(spec, c0), measured, max_evaluations=max_evaluations)


def paper_case(cfg=None, *, workdir=None, table=None, sub: dict | None = None, fit: str = FIT_PAPER,
               max_evaluations: int = 60) -> dict:
    """The paper's configuration (17 volumes, or ``sub``), its shipped constants and their refit on A's reserve tube."""
    import tempfile

    from ..damper.config import load_config
    from . import calibrate as cal
    from ._common import probe_run, set_parameters

    table = table or load_table1()
    A = table["A"]
    tmp = Path(workdir or tempfile.mkdtemp(prefix="fvthermal-validation-"))
    measured = cal.read_measured(damper_a_measured_csv(tmp / "damperA.csv", table), TABLE1_PROBES)
    c = paper_config(cfg or load_config(), A["T_ini"])
    if sub:
        c = _with_subdivision(c, sub)
    row = _row(probe_run(c), A["T_ini"], A["experiment"])
    rep = _fit(c, fit, measured, max_evaluations)
    fitted = set_parameters(c, rep["fitted"])
    return {"config": c, "row": row, "fit": rep, "fitted_config": fitted,
            "fitted_row": _row(probe_run(fitted), A["T_ini"], A["experiment"])}


def refinement_table(cfg, factors=LEVELS, sub: dict | None = None) -> dict:
    """Probes [K] at the converged subdivision times each factor; Richardson extrapolation of the three finest."""
    from ..damper.model import build_model
    from ..damper.run import run_model
    from ..refinement import convergence

    sub = sub or converged_subdivision()
    levels = []
    for f in factors:
        c = _with_subdivision(cfg, sub, f)
        m = build_model(c)
        levels.append({"factor": f, "subdivision": {k: c.get(f"subdivision.{k}") for k in sub},
                       "volumes": len(m.volume_names), "probes_K": dict(run_model(m, "periodic-steady").probes_K)})
    sizes = [1.0 / f for f in factors]
    T0 = float(cfg.get("test.initial_K") or cfg.get("test.ambient_K"))
    ext, order = {}, {}
    for p in levels[0]["probes_K"]:
        conv = convergence([lv["probes_K"][p] for lv in levels], sizes, reference=T0)
        ext[p], order[p] = conv.extrapolated, conv.observed_order
        if ext[p] is None or not conv.monotone or order[p] is None or order[p] < 0.5:
            # oscillating or stagnant at round-off (no asymptotic range): the finest level stands for the value
            ext[p], order[p] = levels[-1]["probes_K"][p], None
    for lv in levels:
        lv["difference_K"] = {p: lv["probes_K"][p] - ext[p] for p in ext}
    return {"levels": levels, "extrapolated_K": ext, "observed_order": order}


#: What moves the reserve tube's axial shape (the investigation of issue 23): one change at a time at the calibrated
#: rig. The gas-gap group stands for a gas zone that is not a quiescent gas layer (oil film, splash, emulsion).
SHAPE_CHANGES = (("gas-gap group ×10", {"heat_transfer.scale.gas_gap": 10.0}),
                 ("gas-gap group ×100", {"heat_transfer.scale.gas_gap": 100.0}),
                 ("oil level at mid-stroke 0.20 m (from 0.16)", {"geometry.reserve_oil_level_mid_m": 0.20}),
                 ("seal and band friction 100 N (from 50)", {"force.friction_N": 100.0}),
                 ("internal group ×5", {"heat_transfer.scale.internal": 5.0}),
                 ("base clamp contact 10 000 W/m²K (from 3000)", {"clamp[1].contact_conductance_W_m2K": 10000.0}))


def smooth_rig(rig, workdir):
    """The rig with the methods registry's ``tube_mixed`` outside (Churchill–Usagi forced + free, the forced law over
    the stroke's restart length, ``heat_transfer.external_length = "stroke"``; docs/model.md §7.1): the twin-tube
    layout with that one method changed, written to ``workdir``. None when the layout or the method is not there."""
    from ..damper.methods import method_names

    if "tube_mixed" not in method_names():
        return None
    text = resources.files("fvthermal").joinpath("data/layouts/twintube.toml").read_text(encoding="utf-8")
    if text.count('method = "tube_ext"') != 1:
        return None
    f = Path(workdir) / "twintube_tube_mixed.toml"
    f.write_text(text.replace('method = "tube_ext"', 'method = "tube_mixed"'), encoding="utf-8")
    return rig.with_overrides(layout=str(f), **{"heat_transfer.external_length": "stroke"})


def smooth_cases(rig, measured, workdir, T_ini, exp) -> dict:
    """``{"rig, smooth law, published constants": case, "rig, smooth law, calibrated": case}`` (see :func:`smooth_rig`)."""
    from ._common import probe_run, set_parameters

    c = smooth_rig(rig, workdir)
    if c is None:
        return {}
    rep = _fit(c, RIG_FIT, measured)
    fitted = set_parameters(c, rep["fitted"])
    return {"rig, smooth law, published constants": {"config": c, "row": _row(probe_run(c), T_ini, exp), "fit": None,
                                                     "fitted_config": c},
            "rig, smooth law, calibrated": {"config": c, "row": _row(probe_run(fitted), T_ini, exp), "fit": rep,
                                            "fitted_config": fitted}}


def shape_study(cfg) -> dict:
    """Probes [K] of ``cfg`` and of each :data:`SHAPE_CHANGES` entry (periodic-steady)."""
    from ._common import probe_run, set_parameters

    out = {"base": probe_run(cfg)}
    for label, change in SHAPE_CHANGES:
        out[label] = probe_run(set_parameters(cfg, change))
    return out


def compute(cfg=None, *, workdir=None, history: bool = True, quick: bool = False) -> dict:
    """Every number of docs/validation.md (see the module docstring); ``quick``: the 17-volume case only."""
    import tempfile

    from ..damper.config import load_config
    from . import calibrate as cal
    from ._common import probe_run, set_parameters
    from .discretisation import discretisation_error
    from .sensitivity import group_study

    cfg = cfg or load_config()
    table = load_table1()
    A = table["A"]
    T_ini, exp = A["T_ini"], A["experiment"]
    tmp = Path(workdir or tempfile.mkdtemp(prefix="fvthermal-validation-"))
    measured = cal.read_measured(damper_a_measured_csv(tmp / "damperA.csv", table), TABLE1_PROBES)
    out = {"table1": table, "T_ini_C": T_ini, "cases": {}, "sensitivity": {}}
    sub = converged_subdivision()
    p17 = paper_case(cfg, workdir=tmp, table=table)
    out["cases"]["paper, 17 volumes"] = p17
    out["discretisation_17"] = discretisation_error(p17["config"])
    if quick:
        return out
    pconv = paper_case(cfg, workdir=tmp, table=table, sub=sub)
    out["cases"]["paper, converged mesh"] = pconv
    rig = rig_config(T_ini)
    if rig is not None:
        row = _row(probe_run(rig), T_ini, exp)
        rep = _fit(rig, RIG_FIT, measured)
        fitted = set_parameters(rig, rep["fitted"])
        out["cases"]["rig, published constants"] = {"config": rig, "row": row, "fit": None, "fitted_config": rig}
        out["cases"]["rig, calibrated"] = {"config": rig, "row": _row(probe_run(fitted), T_ini, exp), "fit": rep,
                                           "fitted_config": fitted}
        # the "Done when": one refinement level finer, and another start, reach the same fit
        finer = _with_subdivision(rig, sub, 2.0)
        out["rig_finer_fit"] = _fit(finer, RIG_FIT, measured)
        other = set_parameters(rig, {"heat_transfer.scale.external": 5.0})
        out["rig_other_start_fit"] = _fit(other, RIG_FIT, measured)
        out["rig_discretisation"] = discretisation_error(fitted)
        from ..damper.expansion import reservoir_state
        from ..damper.model import build_model
        from ..damper.run import run_model

        m = build_model(fitted)
        res = run_model(m, "periodic-steady")
        Tfin = res.solution.T[-1]
        out["rig_profile"] = {part: m.part_profile(part, Tfin) for part in ("reserve_tube", "pressure_tube")}
        out["rig_reservoir"] = {k: float(v[0]) for k, v in reservoir_state(m, Tfin).items()}
        out["rig_probe_positions"] = {p.name: p.position for p in m.probes}
        out["rig_fluids"] = {n: float(Tfin[m.volume_names.index(n)]) for n in ("rco", "bco", "reco", "air")}
        out["rig_energy"] = None
        out["shape"] = shape_study(fitted)
        out["cases"].update(smooth_cases(rig, measured, tmp, T_ini, exp))
    rec = recommended_config(cfg, T_ini)
    out["refinement"] = refinement_table(rec, sub=sub)
    if rig is not None:
        out["refinement_rig"] = refinement_table(set_parameters(rig, out["cases"]["rig, calibrated"]["fit"]["fitted"]), sub=sub)
    for label, case in out["cases"].items():
        out["sensitivity"][label] = group_study(case["fitted_config"], 2.0)
    if history and rig is not None:
        from ..damper.model import build_model
        from ..damper.run import run_model

        r = run_model(build_model(out["cases"]["rig, calibrated"]["fitted_config"]), "periodic")
        out["history"] = {"t": r.solution.t, "T_K": dict(r.probe_history_K)}
        led = r.solution.ledger
        out["rig_energy"] = {"input_J": float(led.input_J), "boundaries_J": {k: float(v) for k, v in led.boundaries_J.items()}}
    return out


def _pct(x: float) -> str:
    return f"{100 * x:+.0f} %"


def _pct1(x: float) -> str:
    return f"{100 * x:+.1f} %"


def _fit_table(rep: dict) -> list:
    from .calibrate import PUBLISHED

    L = ["| parameter | start | fitted | standard error | rel. SE | published | fitted / published | identified |",
         "|---|---|---|---|---|---|---|---|"]
    for k, v in rep["fitted"].items():
        e, rel, ratio = rep["stderr"][k], rep["relative_stderr"][k], rep["ratio_to_published"][k]
        L.append(f"| `{k}` | {rep['start'][k]:.4g} | {v:.4g}{' (at its bound)' if k in rep['at_bound'] else ''} | "
                 f"{'—' if e is None else f'{e:.2g}'} | {'—' if rel is None else f'{100 * rel:.0f} %'} | "
                 f"{PUBLISHED.get(k, '—')} | {'—' if ratio is None else f'{ratio:.3g}'} | "
                 f"{'yes' if rep['identified'][k] else '**no**'} |")
    keys = list(rep["fitted"])
    if len(keys) == 2 and rep["correlation"][keys[0]][keys[1]] is not None:
        L.append(f"\nCorrelation of the two: {rep['correlation'][keys[0]][keys[1]]:+.3f}.")
    state = "converged" if rep["converged"] else "**not converged**"
    L.append(f"\nFit: {state}, {rep['evaluations']} model runs, RMS residual {rep['rms_K']:.2f} K over "
             f"{rep['n_values']} probes{'; ' + rep['note'] if rep.get('note') else ''}.")
    return L


def render(res: dict) -> str:
    """docs/validation.md as text."""
    T_ini = res["T_ini_C"]
    A = res["table1"]["A"]
    exp, mod = A["experiment"], A["model"]
    cases = res["cases"]
    L = []
    L.append("# Validation: damper A of Ramos et al. (2005), Table 1\n")
    L.append("*This page is generated by `python -m fvthermal.calibration.validation --out docs`; do not edit it by hand.*\n")
    L.append("The reference damper is not damper A: the paper publishes no dimensions, waves or force curves "
             "(docs/model.md §1.1). The metric is the paper's, (T_exp − T_model)/(T_exp − T_ini), "
             f"with T_ini = {T_ini:g} °C, the ambient of every run here. Solver: periodic-steady (the stabilisation "
             "temperatures). The paper's criterion: each reserve-tube rise within 15 %.\n")
    L.append("The four configurations, side by side:\n")
    L.append("1. **paper, 17 volumes**: the `paper` preset as the paper ran it (17 volumes, no clamps), its shipped "
             "constants (fitted on this mesh);")
    L.append("2. **paper, converged mesh**: the same physics and constants on the converged subdivision (rod 64, "
             "pressure tube 64, reserve tube 96, guide 32: the `recommended` preset's, below);")
    L.append("3. **rig, published constants**: `examples/damperA_rig.toml`, the damper clamped in the test machine at its "
             "rod end and its base, the tube moving in still air, no fan, the `recommended` physics on its converged "
             "mesh, every correlation constant at its published value (laminar flat plate outside, the regime "
             "correlations inside); no fit;")
    L.append(f"4. **rig, calibrated**: the same, fitted on A's three reserve-tube probes (`--fit {RIG_FIT}`), "
             "starting from the published constants;")
    L.append("5. **rig, smooth law** (published constants, and calibrated the same way): the rig with the methods "
             "registry's `tube_mixed` outside (forced and free convection combined by Churchill–Usagi, the forced law "
             "over the stroke's restart length, `heat_transfer.external_length = \"stroke\"`).\n")
    L.append("## Relative differences of the rises, (T_exp − T_model)/(T_exp − T_ini)\n")
    cols = ["experiment [°C]", "paper's model"]
    for lab, c in cases.items():
        cols.append(lab + (", shipped constants" if lab.startswith("paper") else ""))
        if c.get("fit") is not None and lab.startswith("paper"):
            cols.append(lab + ", refitted C_ext, C_int")
    L.append("| probe | " + " | ".join(cols) + " |")
    L.append("|---|" + "---|" * len(cols))
    for p in TABLE1_PROBES:
        cells = [f"{exp[p]:g}", f"{mod[p]:g} ({_pct(relative_difference(exp[p], mod[p], T_ini))})"]
        for lab, c in cases.items():
            cells.append(f"{c['row']['T_C'][p]:.1f} ({_pct1(c['row']['rel'][p])})")
            if c.get("fit") is not None and lab.startswith("paper"):
                cells.append(f"{c['fitted_row']['T_C'][p]:.1f} ({_pct1(c['fitted_row']['rel'][p])})")
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    L.append("\nTemperatures in °C, the relative difference in brackets. T_rod is not in any fit (the paper fitted on "
             "the reserve tube only).\n")
    L.append("![Damper A: rises of the experiment, the paper's model and this model](validation-damperA.png)\n")
    d17 = res.get("discretisation_17")
    if d17:
        L.append(f"The 17-volume mesh: {d17['text']}. Its shipped constants were fitted on it, so they carry that "
                 "error: on the converged mesh the same constants give the column \"paper, converged mesh, shipped constants\".\n")
    L.append("## The fits\n")
    for lab, c in cases.items():
        if c.get("fit") is None:
            continue
        L.append(f"**{lab}**\n")
        L.extend(_fit_table(c["fit"]))
        L.append("")
    if "rig_finer_fit" in res:
        base = cases["rig, calibrated"]["fit"]
        L.append("### The rig's fit: refinement and start (issue 23, \"Done when\")\n")
        L.append("| fit | " + " | ".join(f"`{k}`" for k in base["fitted"]) + " | converged | identified |")
        L.append("|---|" + "---|" * (len(base["fitted"]) + 2))
        for name, rep in (("converged mesh, published start", base),
                          ("one refinement level finer (every part's segments ×2)", res["rig_finer_fit"]),
                          ("another start (scale 5)", res["rig_other_start_fit"])):
            L.append(f"| {name} | " + " | ".join(f"{rep['fitted'][k]:.4g} ± {rep['stderr'][k]:.2g}" if rep['stderr'][k] is not None
                                                 else f"{rep['fitted'][k]:.4g}" for k in base["fitted"])
                     + f" | {'yes' if rep['converged'] else 'no'} | {'yes' if all(rep['identified'].values()) else 'no'} |")
        moved = {k: abs(res["rig_finer_fit"]["fitted"][k] - base["fitted"][k]) for k in base["fitted"]}
        ok = all(base["stderr"][k] is not None and moved[k] < base["stderr"][k] for k in moved)
        within = all(abs(cases["rig, calibrated"]["row"]["rel"][p]) <= 0.10 for p in RESERVE_TUBE)
        L.append(f"\nRefining moves every fitted value by less than its standard error: **{'yes' if ok else 'no'}** "
                 "(" + ", ".join(f"{k}: {moved[k]:.3g}" for k in moved) + "). Each reserve-tube rise within 10 %: "
                 f"**{'yes' if within else 'no'}** (" + ", ".join(f"{p} {_pct1(cases['rig, calibrated']['row']['rel'][p])}"
                                                                   for p in RESERVE_TUBE) + ").")
        if res.get("rig_discretisation"):
            L.append(f"\nThe calibrated rig's mesh: {res['rig_discretisation']['text']}.\n")
    L.extend(_render_notes(res))
    L.append("## The refinement study behind `physics = \"recommended\"`\n")
    for key, title in (("refinement", "the reference damper, `recommended` preset (no clamps)"),
                       ("refinement_rig", "the rig, calibrated")):
        if key not in res:
            continue
        ref = res[key]
        L.append(f"**{title}**: the recommended subdivision times a factor; probe − extrapolated value [K] "
                 "(Richardson from the three finest levels, Celik et al. 2008):\n")
        L.append("| factor | rod, pressure tube, reserve tube, guide | volumes | " + " | ".join(TABLE1_PROBES) + " |")
        L.append("|---|---|---|" + "---|" * len(TABLE1_PROBES))
        for lv in ref["levels"]:
            sd = lv["subdivision"]
            L.append(f"| {lv['factor']:g} | {', '.join(str(sd[k]) for k in sd)} | {lv['volumes']} | "
                     + " | ".join(f"{lv['difference_K'][p]:+.2f}" for p in TABLE1_PROBES) + " |")
        L.append("| extrapolated [°C] | | | " + " | ".join(f"{ref['extrapolated_K'][p] - 273.15:.2f}" for p in TABLE1_PROBES) + " |")
        L.append("| observed order | | | " + " | ".join("—" if ref['observed_order'][p] is None else f"{ref['observed_order'][p]:.2g}"
                                                      for p in TABLE1_PROBES) + " |\n")
    if "refinement" in res:
        lv1 = next(lv for lv in res["refinement"]["levels"] if lv["factor"] == 1.0)
        worst = max(abs(v) for v in lv1["difference_K"].values())
        L.append("The pressure tube needs the finest segments: the piston band (where half the friction heat goes with "
                 "`friction_deposit = \"solids\"`) slides along it, and a coarse tube smears that source over a segment "
                 f"longer than the band. At factor 1 the largest |probe − extrapolated| is {worst:.2f} K "
                 f"({'within' if worst <= 0.2 else 'NOT within'} the 0.2 K tolerance).\n")
    L.append("## The paper's sensitivity study (each group ×2)\n")
    L.append("The relative change of each probe's rise when one correlation group's coefficient is doubled "
             "(`fvthermal sensitivity`), at each configuration's (fitted) constants:\n")
    L.append("| configuration | group | " + " | ".join(TABLE1_PROBES) + " |")
    L.append("|---|---|" + "---|" * len(TABLE1_PROBES))
    for lab, s in res["sensitivity"].items():
        for g in s["ranking"]:
            L.append(f"| {lab} | {g} | " + " | ".join(f"{100 * s['groups'][g]['relative_change'][p]:+.1f} %" for p in TABLE1_PROBES) + " |")
    L.append("\nThe paper reports ≈ 20 % for the external air flow, ≈ 10 % for the internal oil flow and < 3 % for "
             "the rest.\n")
    if "history" in res:
        L.append("![Probe temperatures of the calibrated rig over the test, with damper A's measured end values]"
                 "(validation-damperA-history.png)\n")
    L.append("## How to reproduce the rig's calibration\n")
    L.append("```bash\nfvthermal calibrate examples/damperA_rig.toml --measured examples/damperA_measured.csv "
             f"--probes T_top,T_int,T_low --fit {RIG_FIT}\n```\n")
    return "\n".join(L)


def _render_notes(res: dict) -> list:
    """What the fits and the profile show (the uncalibrated run's differences with the reasons; the axial profile)."""
    L = []
    cases = res["cases"]
    if "rig, published constants" not in cases:
        return L
    r0 = cases["rig, published constants"]["row"]
    rc = cases["rig, calibrated"]
    L.append("## What the configurations show\n")
    p17 = cases["paper, 17 volumes"]["fit"]
    d12 = {p: cases["paper, converged mesh"]["row"]["T_C"][p] - cases["paper, 17 volumes"]["row"]["T_C"][p]
           for p in TABLE1_PROBES} if "paper, converged mesh" in cases else {}
    L.append(f"- **The paper's constants absorb the coarse mesh.** On 17 volumes the paper preset's refit gives "
             f"C_ext = {p17['fitted']['heat_transfer.external_C']:.3g} "
             f"({p17['ratio_to_published']['heat_transfer.external_C']:.3g}× the laminar flat plate) and an internal C "
             f"{'not identified' if not p17['identified']['heat_transfer.internal_C'] else 'identified'} "
             f"({p17['fitted']['heat_transfer.internal_C']:.3g}, {p17['ratio_to_published']['heat_transfer.internal_C']:.3g}× "
             "Colburn): doubling the internal group hardly moves the probes (the sensitivity table), so the data "
             "cannot fix it. The same constants on the converged mesh change the probes by "
             + ", ".join(f"{p} {v:+.1f} K" for p, v in d12.items())
             + ": on 17 volumes the whole gas-zone wall is one or two volumes that touch the oil through the moving "
             "level, and the constants fitted there carry that error.")
    L.append("- **Uncalibrated, the rig with every constant at its published value** lands at "
             + ", ".join(f"{p} {_pct1(r0['rel'][p])}" for p in TABLE1_PROBES)
             + ". Why: (a) the outside h is too low: the fit wants the external group "
             f"{rc['fit']['fitted']['heat_transfer.scale.external']:.3g} ± {rc['fit']['stderr']['heat_transfer.scale.external'] or float('nan'):.2g} "
             "times the published law (the laminar flat plate over the 0.38 m tube, or free convection where that is "
             "larger). Part of it is the law's form: the boundary layer of a tube that strokes ±35 mm restarts each "
             "stroke (a 76 mm length instead of 0.38 m raises the forced h by √(0.38/0.076) ≈ 2.2), and forced and free "
             "convection add rather than the larger one winning; but at these speeds free convection carries most of "
             "the outside heat, so the forced law's length alone does not close the gap; (b) the clamps take a share of the heat"
             + (" (" + ", ".join(f"{k} {100 * v / res['rig_energy']['input_J']:.0f} %" for k, v in
                                 res["rig_energy"]["boundaries_J"].items()) + " of the heat input over the calibrated rig's "
                "6000 s test)" if res.get("rig_energy") else "")
             + ", which the paper's configuration does not have and its fitted constants make up for; the smooth "
             "external law is the next bullet.")
    sm = cases.get("rig, smooth law, calibrated")
    if sm:
        r1 = cases["rig, smooth law, published constants"]["row"]
        L.append("- **With the smooth external law** (the methods registry's `tube_mixed`: forced and free convection "
                 "combined by Churchill–Usagi, n = 3, the forced law over the stroke's restart length; the twin-tube "
                 "layout with that one method changed) the published-constant rig lands at "
                 + ", ".join(f"{p} {_pct1(r1['rel'][p])}" for p in TABLE1_PROBES)
                 + f", and the fitted external scale drops from {rc['fit']['fitted']['heat_transfer.scale.external']:.3g} "
                 f"to {sm['fit']['fitted']['heat_transfer.scale.external']:.3g} ± "
                 f"{sm['fit']['stderr']['heat_transfer.scale.external'] or float('nan'):.2g} "
                 f"({'identified' if sm['fit']['identified']['heat_transfer.scale.external'] else 'not identified'}), "
                 "with the same residual shape (" + ", ".join(f"{p} {_pct1(sm['row']['rel'][p])}" for p in RESERVE_TUBE)
                 + "): the law's form explains part of the missing outside conductance, not the profile.")
    prof = res.get("rig_profile", {}).get("reserve_tube")
    lev = res.get("rig_reservoir", {})
    pos = res.get("rig_probe_positions", {})
    if prof is not None and lev:
        import numpy as np

        z, T, _ = prof
        zl, zh = lev.get("oil_level_m"), lev.get("oil_level_max_m")
        i_max = int(np.argmax(T))
        L.append(f"- **The reserve tube's axial profile** (calibrated rig): the wall is hottest at z = {z[i_max]:.3f} m "
                 f"({T[i_max] - 273.15:.1f} °C), inside the wetted band; the oil level lies at z = {zl:.3f} m at mid-"
                 f"stroke and reaches {zh:.3f} m with the rod in (the expanded oil, docs/model.md §3); above it the "
                 f"wall faces the gas, which insulates it from the pressure tube, and it cools to "
                 f"{min(T[(z > zh) & (z < 0.33)]) - 273.15 if np.any((z > zh) & (z < 0.33)) else float('nan'):.1f} °C before the guide "
                 f"warms it again. The probes: " + ", ".join(f"{p} at z = {v:.3f} m" for p, v in pos.items() if p != "T_rod")
                 + ". So T_int sits on the level's fringe, wetted only for part of each stroke, and T_top on the gas-zone "
                 "wall next to the guide, heated only by the guide's conduction; T_low is in the wetted band. The "
                 "paper's own model has the same shape (T_low 77 > T_top 76 > T_int 72 °C, Table 1): it is the "
                 "hypotheses both models share (a quiescent gas layer, a level below the middle probe, no oil film "
                 "or splash on the wall above the level), not a discretisation or a coding error. The measured shape "
                 "(T_top hottest) needs heat at the top that neither model has: a higher oil level in damper A, "
                 "the oil film the stroking rod and the foaming reserve oil leave on the upper wall, or more of the "
                 "seal friction in the guide. The fits here do not change the model's shape; a level fit "
                 "(`geometry.reserve_oil_level_mid_m`) reaches T_int but goes to the gas-free limit (not identified).")
    sh = res.get("shape")
    if sh:
        L.append("\nWhat moves the shape (one change at a time at the calibrated rig; °C):\n")
        L.append("| change | " + " | ".join(RESERVE_TUBE) + " | T_top − T_low [K] |")
        L.append("|---|" + "---|" * (len(RESERVE_TUBE) + 1))
        exp = res["table1"]["A"]["experiment"]
        L.append("| measured (damper A) | " + " | ".join(f"{exp[p]:g}" for p in RESERVE_TUBE)
                 + f" | {exp['T_top'] - exp['T_low']:+.1f} |")
        for label, T in sh.items():
            L.append(f"| {'calibrated rig' if label == 'base' else label} | "
                     + " | ".join(f"{T[p] - 273.15:.1f}" for p in RESERVE_TUBE) + f" | {T['T_top'] - T['T_low']:+.1f} |")
        L.append("\nA gas zone coupled far more strongly than a quiescent gas layer (the gas-gap group ×100) or a "
                 "higher level lifts T_int to or past T_top and lowers T_low (a stronger internal coupling lifts T_int "
                 "too); none of the changes makes T_top the hottest, the measured shape. Fitted "
                 "as a second parameter, each goes to its bound (the level to the gas-free limit, the gas-gap scale to "
                 "its range limit 100): the data want physics the model does not have, and the fit says so instead of "
                 "absorbing it.")
    L.append("")
    return L


def plots(res: dict, out: Path) -> list:
    """validation-damperA.png (rises) and validation-damperA-history.png; [] without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    import numpy as np

    T_ini = res["T_ini_C"]
    A = res["table1"]["A"]
    series = {"experiment": {p: A["experiment"][p] - T_ini for p in TABLE1_PROBES},
              "paper's model": {p: A["model"][p] - T_ini for p in TABLE1_PROBES}}
    series.update({k: v["row"]["rise_K"] for k, v in res["cases"].items()})
    fig, ax = plt.subplots(figsize=(9, 4.5), dpi=110)
    x = np.arange(len(TABLE1_PROBES))
    w = 0.8 / len(series)
    for i, (name, s) in enumerate(series.items()):
        ax.bar(x + (i - (len(series) - 1) / 2) * w, [s[p] for p in TABLE1_PROBES], w, label=name)
    for j, p in enumerate(RESERVE_TUBE):
        r = A["experiment"][p] - T_ini
        ax.plot([j - 0.45, j + 0.45], [0.85 * r] * 2, "k:", lw=1)
        ax.plot([j - 0.45, j + 0.45], [1.15 * r] * 2, "k:", lw=1)
    ax.set_xticks(x, TABLE1_PROBES)
    ax.set_ylabel(f"rise above T_ini = {T_ini:g} °C [K]")
    ax.set_title("Damper A (Ramos et al. 2005, Table 1); dotted: ±15 % of the measured rise")
    ax.set_ylim(0, 1.6 * max(max(s.values()) for s in series.values() if all(math.isfinite(v) for v in s.values())))
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    files = [out / "validation-damperA.png"]
    fig.savefig(files[0])
    plt.close(fig)
    if "history" in res:
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=110)
        t = res["history"]["t"]
        for i, p in enumerate(TABLE1_PROBES):
            line, = ax.plot(t, np.asarray(res["history"]["T_K"][p]) - 273.15, label=f"{p} (model)")
            ax.plot([t[-1]], [A["experiment"][p]], "o", color=line.get_color(), label=f"{p} measured (end)")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("temperature [°C]")
        ax.set_title("The rig as tested, calibrated: the thermal stability test")
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        files.append(out / "validation-damperA-history.png")
        fig.savefig(files[1])
        plt.close(fig)
    return files


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fvthermal.calibration.validation",
                                 description="Regenerate docs/validation.md and its plots (damper A of Table 1).")
    ap.add_argument("--out", default="docs", help="folder to write validation.md and the PNGs into (must exist)")
    ap.add_argument("--config", help="a configuration file instead of the reference damper")
    ap.add_argument("--no-history", action="store_true", help="skip the 6000 s periodic run and its plot")
    ap.add_argument("--save", metavar="FILE.pkl", help="also keep the computed numbers (pickle) to re-render with --load")
    ap.add_argument("--load", metavar="FILE.pkl", help="render from numbers kept with --save instead of computing")
    a = ap.parse_args(argv)
    out = Path(a.out)
    if not out.is_dir():
        print(f"validation: error: --out {out}: not a folder", file=sys.stderr)
        return 2
    try:
        from ..damper.config import load_config

        import pickle

        if a.load:
            with open(a.load, "rb") as f:
                res = pickle.load(f)
        else:
            res = compute(load_config(a.config) if a.config else None, history=not a.no_history)
        if a.save:
            with open(a.save, "wb") as f:
                pickle.dump(res, f)
    except ConfigError as exc:
        print(f"validation: error: {exc}", file=sys.stderr)
        return 2
    files = plots(res, out)
    text = render(res)
    if not files:
        text = text.replace("![", "(plot not made: matplotlib is missing) ![")
    (out / "validation.md").write_text(text, encoding="utf-8")
    print(f"wrote {out / 'validation.md'}" + "".join(f", {f}" for f in files))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
