"""Damper A of Table 1 with the paper's physics on the paper's 17 volumes, calibrated as the paper did.

Source of the measurements: Ramos et al. (2005), Table 1, packaged as ``fvthermal/data/ramos2005_table1.csv``.
The fast part only (17 volumes, a fraction of a second a run): the converged mesh, the rig and their fits live in
the generated docs/validation.md (``python -m fvthermal.calibration.validation``), not in the test suite.
"""

from __future__ import annotations

import pytest

from fvthermal.calibration import validation as val


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return val.compute(workdir=tmp_path_factory.mktemp("val"), history=False, quick=True)


def test_packaged_table1_is_the_papers():
    t = val.load_table1()
    assert set(t) == {"A", "B", "C", "D"}
    assert t["A"] == {"T_ini": 27.0, "experiment": {"T_top": 78.0, "T_int": 76.0, "T_low": 74.0, "T_rod": 67.0},
                      "model": {"T_top": 76.0, "T_int": 72.0, "T_low": 77.0, "T_rod": 69.0}}
    assert t["D"]["T_ini"] == 23.0 and t["D"]["experiment"]["T_top"] == 116.0


def test_the_paper_configuration_meets_the_papers_15_percent_but_its_internal_C_is_not_identified(results):
    case = results["cases"]["paper, 17 volumes"]
    assert case["config"].get("physics") == "paper" and not case["config"].get("clamp")
    for row in (case["row"], case["fitted_row"]):
        for p in val.RESERVE_TUBE:
            assert abs(row["rel"][p]) <= 0.15, (p, row["rel"][p])
    rep = case["fit"]
    # the internal C is saturated (the oil well mixed with its walls): the data do not determine it
    assert rep["identified"]["heat_transfer.internal_C"] is False and rep["converged"] is False
    assert rep["identified"]["heat_transfer.external_C"] is True
    assert rep["ratio_to_published"]["heat_transfer.external_C"] == pytest.approx(
        rep["fitted"]["heat_transfer.external_C"] / 0.664)
    # the paper's metric, recomputed from the temperatures
    exp = results["table1"]["A"]["experiment"]
    for p in val.TABLE1_PROBES:
        assert case["row"]["rel"][p] == pytest.approx((exp[p] - case["row"]["T_C"][p]) / (exp[p] - 27.0))


def test_the_17_volume_mesh_is_reported_far_from_converged(results):
    d = results["discretisation_17"]
    assert d["exceeds"] and d["max_abs_K"] > 1.0


def test_external_C_and_m_are_not_separately_identifiable_from_one_wave(tmp_path):
    rep = val.paper_case(workdir=tmp_path, fit=val.FIT_CM, max_evaluations=12)["fit"]
    r = rep["correlation"]["heat_transfer.external_C"]["heat_transfer.external_m"]
    assert not rep["converged"]
    assert r is None or abs(r) > 0.99


def test_the_report_renders_every_row(results):
    text = val.render(results)
    for label in results["cases"]:
        assert label in text
    assert "| T_int | 76 | 72 (+8 %)" in text  # experiment and the paper's model, from Table 1


def test_the_rig_file_is_damper_A_as_tested_and_its_measurements_are_table_1():
    from fvthermal.calibration import calibrate as cal
    from fvthermal.commands import calibrate as cmd
    from fvthermal.damper.config import load_config

    rig = load_config(val.RIG_FILE)
    assert rig.get("physics") == "recommended" and rig.get("heat_transfer.fan_air_speed_m_s") == 0.0
    assert rig.get("test.ambient_K") == pytest.approx(27.0 + 273.15)
    assert {c["name"]: c["target"] for c in rig.get("clamp")} == {"rod_top": "rod", "base": "base"}
    assert rig.get("heat_transfer.external_C") == 0.664  # the published laminar flat plate, not a fitted constant
    csv = val.RIG_FILE.parent / "damperA_measured.csv"
    m = cal.read_measured(csv, list(val.TABLE1_PROBES))
    exp = val.load_table1()["A"]["experiment"]
    assert m.final and {p: v[0] - 273.15 for p, v in m.T_K.items()} == pytest.approx(exp)
    # the --help example names the shipped files
    assert "examples/damperA_rig.toml" in cmd.DESCRIPTION and "examples/damperA_measured.csv" in cmd.DESCRIPTION
