"""Issue 23: every convection path is in the validity report, the fitted external law included (checked against the
laminar flat plate it is derived from), and the report's line says what the number means."""

import numpy as np
import pytest

import correlations as cr
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.damper.validity import _fractions, unchecked_paths, validity_fractions


@pytest.fixture(scope="module")
def paper_run(request):
    from fvthermal.damper.config import load_config

    cfg = load_config().with_overrides(**{"test.duration_s": 600.0, "solver.output_interval_s": 60.0})
    model = build_model(cfg)
    return model, run_model(model).solution


def test_every_convection_path_is_listed_the_external_law_included(paper_run):
    model, sol = paper_run
    f = validity_fractions(model, sol, rows=3, samples=64)
    rec = model.compiler.signal.rec
    assert set(f) == set(rec.conv_names) and not unchecked_paths(model)
    ext = [rec.conv_names[i] for i in rec.method_paths["tube_ext"]]
    gap = [rec.conv_names[i] for i in rec.method_paths["gap"]]
    assert ext and set(ext) <= set(f) and set(gap) <= set(f)
    assert all(0.0 <= v <= 1.0 for v in f.values())


def test_the_external_law_is_checked_against_the_laminar_flat_plate(paper_run):
    """At a stroke speed that puts Re_L beyond the flat plate's 5·10⁵ the fitted law is reported outside its range;
    at the test's speeds (Re_L ~ 10⁴) it is inside."""
    model, sol = paper_run
    sig = model.compiler.signal
    rec = sig.rec
    T = np.asarray(sol.T)[-1]
    i_ext = rec.method_paths["tube_ext"]
    nu = cr.air_kinematic_viscosity(0.5 * (T[sig.idx_ch].mean() + rec.T_amb))
    L = float(rec.classes.arr["tube_ext"]["L"][0])
    v_fast = 2 * 5e5 * nu / L  # Re_L ~ 10⁶ everywhere
    for v, expect in ((0.3, 0.0), (v_fast, 1.0)):
        ctx = sig.context(8, np.full((8, 1), v), T)
        fr = _fractions(rec.classes, ctx)
        assert [fr[int(i)] for i in i_ext] == [expect] * len(i_ext)


