"""Damper A of Table 1 with the paper's physics, calibrated as the paper did: the paper's 15 % criterion.

Source of the measurements: Ramos et al. (2005), Table 1, packaged as
``fvthermal/data/ramos2005_table1.csv``. The calibration (``fvthermal
calibrate``) fits the external C (m = 0.5) and the internal C on A's three
reserve-tube stabilisation temperatures (docs/validation.md); the external C
and m alone are not separately identifiable from one test wave.
"""

from __future__ import annotations

import pytest

from fvthermal.calibration import validation as val


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return val.compute(workdir=tmp_path_factory.mktemp("val"), history=False)


def test_packaged_table1_is_the_papers():
    t = val.load_table1()
    assert set(t) == {"A", "B", "C", "D"}
    assert t["A"] == {"T_ini": 27.0, "experiment": {"T_top": 78.0, "T_int": 76.0, "T_low": 74.0, "T_rod": 67.0},
                      "model": {"T_top": 76.0, "T_int": 72.0, "T_low": 77.0, "T_rod": 69.0}}
    assert t["D"]["T_ini"] == 23.0 and t["D"]["experiment"]["T_top"] == 116.0


def test_calibrated_paper_physics_meets_the_papers_15_percent_on_the_reserve_tube(results):
    rep = results["fits"]["paper, calibrated C_ext, C_int"]
    assert rep["converged"]
    row = results["rows"]["paper, calibrated C_ext, C_int"]
    for p in val.RESERVE_TUBE:
        assert abs(row["rel"][p]) <= 0.15, (p, row["rel"][p])
    # the paper's metric, recomputed from the temperatures
    exp = results["table1"]["A"]["experiment"]
    for p in val.TABLE1_PROBES:
        assert row["rel"][p] == pytest.approx((exp[p] - row["T_C"][p]) / (exp[p] - 27.0))


def test_external_C_and_m_are_not_separately_identifiable_from_one_wave(results):
    rep = results["fits"]["paper, calibrated C, m"]
    r = rep["correlation"]["heat_transfer.external_C"]["heat_transfer.external_m"]
    assert r is not None and abs(r) > 0.99


def test_the_report_renders_every_row(results, tmp_path):
    text = val.render(results)
    for label in results["rows"]:
        assert label in text
    assert "| T_int | 49 | 45 (+8 %)" in text  # experiment and the paper's model, from Table 1
