"""The discretisation error from one refinement level finer (issue 23): which mesh, what is stated."""

from __future__ import annotations

import pytest

from fvthermal.calibration.discretisation import TOLERANCE_K, discretisation_error, format_discretisation, refined_config
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model


def test_the_refined_mesh_doubles_every_refinable_part():
    cfg = load_config()  # the paper's 17 volumes: rod 3, pressure tube 1, reserve tube 3, guide 2
    fine = refined_config(cfg)
    assert fine.get("subdivision") == {"pressure_tube": 2, "rod_guide": 4, "reserve_tube": 6, "rod": 6}
    graded = cfg.with_overrides(**{"subdivision.rod": {"n": 5, "ratio": 1.2}})
    assert refined_config(graded).get("subdivision")["rod"] == {"n": 10, "ratio": 1.2}


def test_the_17_volume_mesh_is_stated_as_not_converged():
    cfg = load_config().with_overrides(**{"test.ambient_K": 300.15})
    d = discretisation_error(cfg)
    assert d["volumes"] == 17 and d["volumes_fine"] == len(build_model(refined_config(cfg)).volume_names)
    assert d["exceeds"] and d["max_abs_K"] > TOLERANCE_K
    assert d["max_abs_K"] == pytest.approx(max(abs(v) for v in d["error_K"].values()))
    assert "not converged" in d["text"] and "T_top" in d["text"]


def test_a_converged_statement_says_so():
    d = {"error_K": {"T_top": 0.05}, "max_abs_K": 0.05, "tolerance_K": 0.2, "exceeds": False, "volumes": 184,
         "volumes_fine": 360, "order": 1.0}
    assert "converged to 0.05 K" in format_discretisation(d)
