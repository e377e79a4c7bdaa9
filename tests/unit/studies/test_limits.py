"""Temperature limits (issue 15): validation, margins and first crossings, and the bisection for the largest safe scale."""

import numpy as np
import pytest

from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError, FvthermalError
from fvthermal.studies.limits import (CROSSING_SOLVER, crossing_runs, find_limit_scale, first_crossing, limit_report,
                                      parse_limits, resolve_limits)
from fvthermal.studies.params import apply_values


def _lim(part, max_K, source="test"):
    return {"part": part, "max_K": max_K, "source": source}


@pytest.mark.parametrize("table, words", [
    ({"seal": {"part": "rod_guide", "max_K": 393.15}}, "missing required value limits.seal.source"),
    ({"seal": {"max_K": 393.15, "source": "x"}}, "limits.seal.part"),
    ({"seal": {"part": "rod_guide", "max_K": 393.15, "source": "x", "min_K": 1}}, "unknown key limits.seal.min_K"),
    ({"seal": {"part": "rod_guide", "max_K": "hot", "source": "x"}}, "limits.seal.max_K"),
    ({"seal": {"part": "rod_guide", "max_K": 393.15, "source": " "}}, "limits.seal.source"),
    ({"seal": 393.15}, "limits.seal must be a table"),
])
def test_bad_limit_tables_are_refused_naming_the_field(table, words):
    with pytest.raises(ConfigError) as err:
        parse_limits(table)
    assert words in str(err.value)


def test_parts_fluids_volumes_and_probes_resolve(short_cfg):
    cfg = short_cfg.with_overrides(limits={"a": _lim("oil", 400), "b": _lim("gas", 400), "c": _lim("rod", 400),
                                           "d": _lim("ptfe", 400), "e": _lim("T_top", 400)})
    model = build_model(cfg)
    r = resolve_limits(model)
    assert r["a"] == ("volumes", ["rco", "bco", "reco"]) and r["b"] == ("volumes", ["air"])
    assert r["c"] == ("volumes", model.part_volumes("rod")) and r["d"] == ("volumes", ["ptfe"]) and r["e"] == ("probe", "T_top")
    bad = short_cfg.with_overrides(limits={"seal": _lim("seal_lip", 400)})
    with pytest.raises(ConfigError, match="limits.seal.part = 'seal_lip': no such part"):
        resolve_limits(build_model(bad))


def test_first_crossing_interpolates_between_samples():
    assert first_crossing([0.0, 10.0, 20.0, 30.0], [300.0, 310.0, 330.0, 340.0], 320.0) == 15.0
    assert first_crossing([0.0, 10.0], [321.0, 330.0], 320.0) == 0.0
    assert first_crossing([0.0, 10.0], [300.0, 320.0], 320.0) is None  # reaching is not crossing


def test_limit_report_margins_and_crossing_times(short_cfg):
    model0 = build_model(short_cfg)
    res0 = run_model(model0)
    T_oil_end = max(res0.solution.T[-1][model0.volume_names.index(n)] for n in ("rco", "bco", "reco"))
    mid = 0.5 * (298.15 + T_oil_end)  # crossed during the test; and one never reached
    cfg = short_cfg.with_overrides(limits={"oil": _lim("oil", float(mid)), "seal": _lim("rod_guide", 450.0)})
    model = build_model(cfg)
    res = run_model(model)
    rep = limit_report(model, res)
    assert rep["seal"]["first_crossed_s"] is None and not rep["seal"]["exceeded"]
    assert np.isclose(rep["seal"]["margin_K"], 450.0 - rep["seal"]["T_K"])
    oil = rep["oil"]
    assert oil["exceeded"] and oil["margin_K"] < 0 and oil["where"] in ("rco", "bco", "reco")
    t, T = res.solution.t, res.solution.T[:, [model.volume_names.index(n) for n in ("rco", "bco", "reco")]].max(axis=1)
    i = int(np.argmax(T > mid))
    assert t[i - 1] < oil["first_crossed_s"] <= t[i]  # the crossing lies within the output step where it happens
    assert limit_report(build_model(short_cfg), res0) == {}


@pytest.fixture(scope="module")
def found(short_cfg):
    cfg = short_cfg.with_overrides(limits={"seal": _lim("rod_guide", 373.15), "oil": _lim("oil", 375.15)})
    return cfg, find_limit_scale(cfg, "amplitude", tol_K=0.05)


def test_limit_search_ends_with_the_binding_temperature_at_its_limit(found):
    cfg, f = found
    assert f["binding"] in ("seal", "oil")
    # within the bisection tolerance below the limit, at the periodic steady state of the answer
    assert 0.0 <= f["margin_K"] <= f["tol_K"]
    assert np.isclose(f["binding_max_K"] - f["binding_T_K"], f["margin_K"])
    assert min(f["margins_K"].values()) == f["margin_K"]
    lo, hi = f["bracket"]
    assert lo == f["scale"] < hi
    # independently: the steady state just above the answer breaks the binding limit, the answer keeps it
    for s, above in ((lo, False), (hi, True)):
        model = build_model(apply_values(cfg, {"test.amplitude_scale": s}))
        rep = limit_report(model, run_model(model, "periodic-steady"))
        assert rep[f["binding"]]["exceeded"] is above


def test_the_transient_at_the_answer_keeps_the_limit_and_above_it_crosses_at_the_reported_time(found):
    cfg, f = found
    runs = crossing_runs(cfg, f, over_percent=(0.0, 5.0), duration=12000.0, output_interval=60.0)
    at, above = runs
    # at the answer the limit is kept, within the bisection tolerance (the transient may overshoot its steady
    # state by the BDF2 steps' few hundredths of a kelvin)
    assert min(at["margin_K"].values()) >= -f["tol_K"]
    t_rep = above["first_crossed_s"][f["binding"]]
    assert t_rep is not None
    # an independent transient run at that scale crosses the limit within the output step of the reported time
    c = apply_values(cfg, {"test.amplitude_scale": above["scale"], **CROSSING_SOLVER, "solver.output_interval_s": 60.0})
    model = build_model(c)
    res = run_model(model, "periodic", duration=12000.0)
    kind, vols = resolve_limits(model)[f["binding"]]
    T = res.solution.T[:, [model.volume_names.index(n) for n in vols]].max(axis=1)
    i = int(np.argmax(T > f["binding_max_K"]))
    assert i > 0 and res.solution.t[i - 1] < t_rep <= res.solution.t[i] and res.solution.t[i] - res.solution.t[i - 1] <= 60.0


def test_power_and_frequency_scales_and_bad_input(short_cfg):
    cfg = short_cfg.with_overrides(limits={"seal": _lim("rod_guide", 360.0)})
    p = find_limit_scale(cfg, "power", tol_K=0.1)
    q = find_limit_scale(cfg, "frequency", tol_K=0.1)
    assert p["binding"] == q["binding"] == "seal" and 0 <= p["margin_K"] <= 0.1 and 0 <= q["margin_K"] <= 0.1
    # a higher limit allows more power
    p2 = find_limit_scale(short_cfg.with_overrides(limits={"seal": _lim("rod_guide", 365.0)}), "power", tol_K=0.1)
    assert p2["scale"] > p["bracket"][1]
    with pytest.raises(ConfigError, match="no \\[limits\\]"):
        find_limit_scale(short_cfg, "amplitude")
    with pytest.raises(ConfigError, match="--scale"):
        find_limit_scale(cfg, "stroke")
    with pytest.raises(FvthermalError, match="exceeded even at"):
        find_limit_scale(short_cfg.with_overrides(limits={"cold": _lim("rod", 290.0)}), "amplitude")
