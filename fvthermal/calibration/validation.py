"""docs/validation.md: damper A of Ramos et al. (2005) Table 1 against this model and the paper's.

Regenerate with one command (writes ``validation.md`` and its plots into the folder)::

    python -m fvthermal.calibration.validation [--out docs]

What it computes (docs/model.md §1, §7):

1. the **paper** physics (``physics = "paper"`` when the configuration has
   presets; until then the paper's choices as overrides: no fan, the
   moving-tube external law, no clamps), at damper A's initial temperature
   (27 °C), with the reference damper's values as they stand;
2. the same, **calibrated** on damper A's three reserve-tube rises
   (``fvthermal calibrate``): (a) the external C and m, the issue's
   prescription; (b) the external C (m = 0.5, the laminar flat-plate form)
   and the internal C, the two correlations the paper itself fitted;
3. the **recommended** physics, when the configuration has it, calibrated on the
   external C and the internal group's scale (``heat_transfer.scale.internal``:
   any internal correlation);
4. the paper's group-doubling sensitivity study at the calibrated point (b).

Each is listed as the temperature rise above T_ini and the paper's relative
difference (T_exp − T_model)/(T_exp − T_ini), next to the experiment and the
paper's own model. The reference damper is not damper A (its dimensions, wave
and force curve are assumptions, docs/model.md §1.1): the calibration makes its
reserve tube *behave* like A's, nothing more.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from importlib import resources
from pathlib import Path

from ..errors import ConfigError

__all__ = ["TABLE1_PROBES", "RESERVE_TUBE", "FIT_CM", "FIT_PAPER", "FIT_RECOMMENDED", "load_table1", "paper_config", "recommended_config",
           "relative_difference", "damper_a_measured_csv", "compute", "render", "plots", "main", "START"]

TABLE1_PROBES = ("T_top", "T_int", "T_low", "T_rod")
RESERVE_TUBE = ("T_top", "T_int", "T_low")
#: (a) the issue's prescription: the external law's C and m.
FIT_CM = "heat_transfer.external_C=0.01:100,heat_transfer.external_m=0.1:1.5"
#: (b) the two correlations Ramos et al. fitted: the external C (m = 0.5) and the internal C.
FIT_PAPER = "heat_transfer.external_C=0.01:100,heat_transfer.internal_C=0.001:100"
#: (c) the recommended physics: the external C and the internal group's scale (any internal correlation).
FIT_RECOMMENDED = "heat_transfer.external_C=0.01:100,heat_transfer.scale.internal=0.05:100"
#: The start of the external law for the fits: C = 8 lies where the moving-tube law, not its free-convection
#: floor, sets h (at the reference's C = 0.664 the floor hides C and m: the Jacobian is zero).
START = {"heat_transfer.external_C": 8.0, "heat_transfer.external_m": 0.5}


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


def _row(probes_K: dict, T_ini_C: float, exp: dict) -> dict:
    T = {p: probes_K[p] - 273.15 for p in TABLE1_PROBES}
    return {"T_C": T, "rise_K": {p: T[p] - T_ini_C for p in T},
            "rel": {p: relative_difference(exp[p], T[p], T_ini_C) for p in T}}


def compute(cfg=None, *, workdir=None, history: bool = True) -> dict:
    """Every number of docs/validation.md (see the module docstring)."""
    import tempfile

    from ..damper.config import load_config
    from . import calibrate as cal
    from ._common import probe_run, set_parameters
    from .sensitivity import group_study

    cfg = cfg or load_config()
    table = load_table1()
    A = table["A"]
    T_ini = A["T_ini"]
    exp = A["experiment"]
    tmp = Path(workdir or tempfile.mkdtemp(prefix="fvthermal-validation-"))
    meas_file = damper_a_measured_csv(tmp / "damperA.csv", table)
    out = {"table1": table, "T_ini_C": T_ini, "has_physics": _has_physics(), "rows": {}, "fits": {}}
    paper = paper_config(cfg, T_ini)
    out["rows"]["paper, as configured"] = _row(probe_run(paper), T_ini, exp)
    probes = list(out["rows"]["paper, as configured"]["T_C"])
    measured = cal.read_measured(meas_file, probes)
    start = set_parameters(paper, START)
    fits = {"paper, calibrated C, m": (start, FIT_CM), "paper, calibrated C_ext, C_int": (start, FIT_PAPER)}
    rec = recommended_config(cfg, T_ini)
    if rec is not None:
        fits["recommended, calibrated C_ext, internal scale"] = (set_parameters(rec, START), FIT_RECOMMENDED)
    for label, (c0, spec) in fits.items():
        rep = cal.calibrate(c0, cal.parse_fit(spec), measured, max_evaluations=200)
        out["fits"][label] = rep
        out["rows"][label] = _row(probe_run(set_parameters(c0, rep["fitted"])), T_ini, exp)
    best = fits["paper, calibrated C_ext, C_int"][0]
    best = set_parameters(best, out["fits"]["paper, calibrated C_ext, C_int"]["fitted"])
    out["sensitivity"] = group_study(best, 2.0)
    if history:
        t, h = probe_run(best, "periodic", history=True)
        out["history"] = {"t": t, "T_K": h}
    return out


def _pct(x: float) -> str:
    return f"{100 * x:+.0f} %"


def render(res: dict) -> str:
    """docs/validation.md as text."""
    T_ini = res["T_ini_C"]
    A = res["table1"]["A"]
    exp, mod = A["experiment"], A["model"]
    L = []
    L.append("# Validation: damper A of Ramos et al. (2005), Table 1\n")
    L.append("*This page is generated by `python -m fvthermal.calibration.validation --out docs`; do not edit it by hand.*\n")
    L.append("The reference damper is not damper A: the paper publishes no dimensions, waves or force curves "
             "(docs/model.md §1.1). What can be checked is whether, with the paper's physics and the correlations the "
             "paper itself fitted, calibrated on A's reserve-tube temperatures the way the paper did "
             "(docs/model.md §7), the model reaches the paper's own criterion: each reserve-tube rise within 15 % "
             "of the measurement. The metric is the paper's, (T_exp − T_model)/(T_exp − T_ini), "
             f"with T_ini = {T_ini:g} °C, which is also the ambient temperature of every run here.\n")
    phys = ("the `paper` preset" if res["has_physics"] else
            "the paper's choices as overrides (no fan, the moving-tube external law, no radiation, no clamps); the "
            "`physics` presets are not in the configuration yet")
    L.append(f"Physics: {phys}. Solver: periodic-steady (the stabilisation temperatures).\n")
    L.append("## Temperature rises above T_ini [K] and relative differences\n")
    cols = ["experiment", "paper's model"] + list(res["rows"])
    L.append("| probe | " + " | ".join(cols) + " |")
    L.append("|---|" + "---|" * len(cols))
    for p in TABLE1_PROBES:
        cells = [f"{exp[p] - T_ini:.0f}", f"{mod[p] - T_ini:.0f} ({_pct(relative_difference(exp[p], mod[p], T_ini))})"]
        for row in res["rows"].values():
            cells.append(f"{row['rise_K'][p]:.1f} ({_pct(row['rel'][p])})")
        L.append(f"| {p} | " + " | ".join(cells) + " |")
    L.append("")
    L.append("Stabilisation temperatures [°C]:\n")
    L.append("| probe | experiment | paper's model | " + " | ".join(res["rows"]) + " |")
    L.append("|---|---|---|" + "---|" * len(res["rows"]))
    for p in TABLE1_PROBES:
        L.append(f"| {p} | {exp[p]:g} | {mod[p]:g} | " + " | ".join(f"{r['T_C'][p]:.1f}" for r in res["rows"].values()) + " |")
    L.append("")
    L.append("![Damper A: rises of the experiment, the paper's model and this model](validation-damperA.png)\n")
    L.append("## The calibrations\n")
    for label, rep in res["fits"].items():
        ok = all(abs(res["rows"][label]["rel"][p]) <= 0.15 for p in RESERVE_TUBE)
        L.append(f"**{label}** ({'converged' if rep['converged'] else 'did NOT converge'}; "
                 f"{rep['evaluations']} model runs; each reserve-tube rise within 15 %: **{'yes' if ok else 'no'}**)\n")
        L.append("| parameter | start | fitted | standard error |")
        L.append("|---|---|---|---|")
        for k, v in rep["fitted"].items():
            e = rep["stderr"][k]
            L.append(f"| `{k}` | {rep['start'][k]:g} | {v:.4g}{' (at its bound)' if k in rep['at_bound'] else ''} | "
                     f"{'—' if e is None else f'{e:.2g}'} |")
        keys = list(rep["fitted"])
        if len(keys) == 2 and rep["correlation"][keys[0]][keys[1]] is not None:
            L.append(f"\nCorrelation of the two: {rep['correlation'][keys[0]][keys[1]]:+.3f}.")
        if rep.get("note"):
            L.append(f"\nNote: {rep['note']}.")
        L.append("")
    L.append("What the fits show:\n")
    L.append("- **C and m of the external law alone cannot reach the criterion.** From one test wave, C and m are "
             "not separately identifiable: their correlation is close to −1, so along that ridge only the "
             "period-mean external h at the test's speeds is fixed. That single number sets the level of all "
             "three reserve-tube probes, not their differences. In this model the middle of the reserve tube "
             "(T_int) faces the gas and the cool reserve oil, so it stays well below the top and the bottom, "
             "whereas damper A measured T_int ≈ T_top.")
    L.append("- **The paper fitted both the internal and the external correlation** (its §5). The internal "
             "coefficient couples the chamber oil to the tubes and the reserve oil, and so sets how warm the "
             "middle of the tube gets. With the external C (m = 0.5) and the internal C fitted, every "
             "reserve-tube rise lands within the paper's 15 %. The fitted internal C lies far above Colburn's "
             "0.023, with a large standard error: the fit wants the oil-to-wall coupling strong, and any "
             "value above some threshold serves. Read it as \"the oil is well mixed with its walls\", not as a "
             "measured Nusselt number.")
    L.append("- T_rod is not in the fit (the paper fitted on the reserve tube only). Its difference is in the table above.\n")
    s = res["sensitivity"]
    L.append("## The paper's sensitivity study at the calibrated point\n")
    L.append("Each group's coefficient doubled in turn (`fvthermal sensitivity`, at the calibrated C_ext, C_int point). "
             "The relative change of each probe's rise:\n")
    L.append("| group | " + " | ".join(TABLE1_PROBES) + " |")
    L.append("|---|" + "---|" * len(TABLE1_PROBES))
    for g in s["ranking"]:
        L.append(f"| {g} | " + " | ".join(f"{100 * s['groups'][g]['relative_change'][p]:+.1f} %" for p in TABLE1_PROBES) + " |")
    L.append("\nThe paper reports ≈ 20 % for the external air flow, ≈ 10 % for the internal oil flow and < 3 % for the rest. "
             "Here the internal group is saturated at the calibrated point: a large C_int makes its doubling harmless.\n")
    if "history" in res:
        L.append("![Probe temperatures of the calibrated run over the test, with damper A's measured end values]"
                 "(validation-damperA-history.png)\n")
    L.append("## How to reproduce one calibration\n")
    L.append("```bash\nprintf 'time_s,T_top_C,T_int_C,T_low_C\\n6000,78,76,74\\n' > damperA.csv\n"
             "cat > damperA.toml <<'EOF'\n[heat_transfer]\nfan_air_speed_m_s = 0.0\nexternal_C = 8.0\nexternal_m = 0.5\n"
             "[test]\nambient_K = 300.15\nEOF\n"
             f"fvthermal calibrate damperA.toml --measured damperA.csv --fit {FIT_PAPER} --out damperA-calibrated.toml\n```\n")
    return "\n".join(L)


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
    series.update({k: v["rise_K"] for k, v in res["rows"].items()})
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
        ax.set_title("Calibrated (C_ext, C_int), paper physics: the thermal stability test")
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
    a = ap.parse_args(argv)
    out = Path(a.out)
    if not out.is_dir():
        print(f"validation: error: --out {out}: not a folder", file=sys.stderr)
        return 2
    try:
        from ..damper.config import load_config

        res = compute(load_config(a.config) if a.config else None, history=not a.no_history)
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
