"""The paper's Table 1 and where the reference damper stands against it.

Source: Ramos, J.C., Rivas, A., Biera, J., Sacramento, G., Sala, J.A. (2005),
"Development of a thermal model for automotive twin-tube shock absorbers",
Applied Thermal Engineering 25: 1836–1853, Table 1: stabilisation temperatures
[°C] of dampers A–D, experiment and model, and the initial temperature T_ini.

The paper publishes none of the dampers' data (docs/model.md §1.1): Table 1 can be
approached, not reproduced. The reference damper is not one of A–D; it must
only land in the range the table spans and be stabilised at the end of the test.
"""

import numpy as np
import pytest

from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model

PROBES = ("T_top", "T_int", "T_low", "T_rod")
RESERVE_TUBE = ("T_top", "T_int", "T_low")

# damper: (T_ini, T_top, T_int, T_low, T_rod) [°C]
EXPERIMENT = {
    "A": (27, 78, 76, 74, 67),
    "B": (27, 79, 75, 73, 56),
    "C": (25, 103, 99, 93, 75),
    "D": (23, 116, 108, 105, 63),
}
MODEL = {
    "A": (27, 76, 72, 77, 69),
    "B": (27, 81, 75, 79, 51),
    "C": (25, 101, 96, 99, 93),
    "D": (23, 111, 106, 110, 86),
}


def relative_difference(T_exp, T_model, T_ini):
    """The paper's metric: the signed relative difference of the temperature rise, (T_exp - T_model)/(T_exp - T_ini)."""
    return (T_exp - T_model) / (T_exp - T_ini)


def _row(table, damper):
    T_ini, *T = table[damper]
    return T_ini, dict(zip(PROBES, T))


def test_relative_difference_of_damper_B_T_top_is_minus_4_percent():
    T_ini, exp = _row(EXPERIMENT, "B")
    _, mod = _row(MODEL, "B")
    r = relative_difference(exp["T_top"], mod["T_top"], T_ini)
    assert r == pytest.approx(-2 / 52)
    assert round(100 * r) == -4  # the extracted text prints "15 %": a typo, the table's own numbers give -4 %
    assert abs(100 * r - 15) > 10


def test_table1_is_internally_consistent():
    for damper in EXPERIMENT:
        assert EXPERIMENT[damper][0] == MODEL[damper][0]  # same initial temperature for experiment and model
        T_ini, exp = _row(EXPERIMENT, damper)
        _, mod = _row(MODEL, damper)
        assert all(T > T_ini for T in list(exp.values()) + list(mod.values()))
        # docs/model.md §9: measured T_int > T_low, the model has T_low > T_int (the missing clamp conduction)
        assert exp["T_int"] > exp["T_low"]
        assert mod["T_low"] > mod["T_int"]
        # the model overestimates the bottom of the reserve tube for every damper: negative relative difference
        assert relative_difference(exp["T_low"], mod["T_low"], T_ini) < 0
        # the top of the reserve tube is the hottest thermocouple in the experiment
        assert exp["T_top"] == max(exp.values())


def test_relative_differences_are_within_the_papers_agreement():
    """Reserve-tube probes agree within ~15 % of the rise; the rod is where the model is worst (dampers C, D)."""
    worst_rt = max(abs(relative_difference(_row(EXPERIMENT, d)[1][p], _row(MODEL, d)[1][p], EXPERIMENT[d][0]))
                   for d in EXPERIMENT for p in RESERVE_TUBE)
    worst_rod = {d: abs(relative_difference(_row(EXPERIMENT, d)[1]["T_rod"], _row(MODEL, d)[1]["T_rod"], EXPERIMENT[d][0]))
                 for d in EXPERIMENT}
    assert worst_rt < 0.15
    assert worst_rod["C"] > worst_rt and worst_rod["D"] > worst_rt


@pytest.fixture(scope="module")
def reference_run():
    cfg = load_config()
    return cfg, run_model(build_model(cfg), "periodic")


def test_reference_damper_lands_in_the_range_of_table1(reference_run):
    cfg, res = reference_run
    assert res.solution.t[-1] == cfg.get("test.duration_s")
    values = [T for table in (EXPERIMENT, MODEL) for d in table for T in _row(table, d)[1].values()]
    rt_values = [_row(t, d)[1][p] for t in (EXPERIMENT, MODEL) for d in t for p in RESERVE_TUBE]
    # Table 1's reserve tube spans 72-116 °C; the reference damper is none of A-D (its dimensions, wave and force
    # curves are assumptions, docs/model.md §1.1), so allow 15 K either side: roughly the 60-120 °C of the test's range
    lo, hi = min(rt_values) - 15.0, max(rt_values) + 15.0
    T_C = {p: T - 273.15 for p, T in res.probes_K.items()}
    for p in RESERVE_TUBE:
        assert lo <= T_C[p] <= hi, (p, T_C[p], lo, hi)
    assert min(values) - 15.0 <= T_C["T_rod"] <= max(values) + 15.0
    # as in every row of Table 1, the rod stays below the hottest reserve-tube reading
    assert T_C["T_rod"] < max(T_C[p] for p in RESERVE_TUBE)
    # and everything is well above the room: the test heats the damper by tens of kelvin
    T_amb_C = cfg.get("test.ambient_K") - 273.15
    assert all(T_C[p] - T_amb_C > 20.0 for p in PROBES)


def test_reference_run_is_stabilised(reference_run):
    cfg, res = reference_run
    t = res.solution.t
    last = t >= 0.9 * t[-1]
    assert last.sum() >= 5
    for p, h in res.probe_history_K.items():
        change = float(np.ptp(h[last]))
        assert change < 1.0, (p, change)
        assert h[-1] - h[0] > 20.0  # it got there by heating, not by standing still
