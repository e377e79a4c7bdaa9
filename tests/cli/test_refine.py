"""``fvthermal refine``: early refusals, --tolerance, --duration/--pt/--guide, progress, folder permissions, plot."""

import io
import json
import os
import stat
import sys

import pytest

from fvthermal import cli
from fvthermal.commands import refine as R


def _main(*argv):
    out, err = io.StringIO(), io.StringIO()
    mp = pytest.MonkeyPatch()
    mp.setattr(sys, "stdout", out)
    mp.setattr(sys, "stderr", err)
    try:
        rc = cli.main(list(argv))
    finally:
        mp.undo()
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("refine") / "study"
    rc, o, e = _main("refine", "--rod", "3,6,12", "--duration", "300", "--pt", "2", "--guide", "3", "--jobs", "1",
                     "--tolerance", "0.05", "--json", "--out", str(out))
    assert rc == 0, e
    return json.loads(o), out, e


def test_options_reach_every_level(study):
    rep, _, _ = study
    assert [lv["subdivision"]["rod"] for lv in rep["levels"]] == [3, 6, 12]
    for lv in rep["levels"]:
        assert lv["subdivision"]["pressure_tube"] == 2 and lv["subdivision"]["rod_guide"] == 3
        assert lv["t_end_s"] == 300.0
    assert [lv["n_volumes"] for lv in rep["levels"]] == [8 + 3 + 2 + 3 + 3, 8 + 6 + 2 + 3 + 3, 8 + 12 + 2 + 3 + 3]


def test_differences_from_the_extrapolated_value_and_the_level_within_tolerance(study):
    rep, _, _ = study
    tol = rep["tolerance_K"]
    assert tol == 0.05
    ok = []
    for lv in rep["levels"]:
        for p, d in lv["difference_K"].items():
            assert d == pytest.approx(lv["probes_K"][p] - rep["extrapolated_K"][p], abs=1e-12)
        ok.append(max(abs(d) for d in lv["difference_K"].values()) <= tol)
    w = rep["within_tolerance"]
    expected = next((i for i in range(len(ok)) if all(ok[i:])), None)
    if expected is None:
        assert w is None
    else:
        assert w["level"] == expected and w["subdivision"]["rod"] == [3, 6, 12][expected]


def test_within_tolerance_requires_every_finer_level_too():
    lv = lambda T: {"probes_K": {"a": T}}  # noqa: E731
    assert R.within_tolerance([lv(300.0), lv(300.39), lv(300.2), lv(300.41)], {"a": 300.4}, 0.05) == 3
    assert R.within_tolerance([lv(300.0), lv(300.1)], {"a": 300.4}, 0.05) is None


def test_text_output_answers_how_fine(tmp_path):
    rc, out, err = _main("refine", "--rod", "3,6,12", "--duration", "300", "--jobs", "1", "--tolerance", "10",
                         "--out", str(tmp_path / "t"))
    assert rc == 0, err
    assert "difference from the extrapolated value [K]" in out
    assert "Coarsest level within 10 K of the extrapolated values on every probe: rod = 3" in out
    # progress: one line per level on stderr
    assert [ln for ln in err.splitlines() if ln.startswith("refine: level")] == [
        ln for ln in err.splitlines() if "done" in ln] and err.count("refine: level") == 3
    rc, out, err = _main("refine", "--rod", "3,6,12", "--duration", "300", "--jobs", "1", "--quiet",
                         "--out", str(tmp_path / "q"))
    assert rc == 0 and err == ""


def test_existing_out_is_refused_before_any_level_runs(tmp_path, monkeypatch):
    def boom(payload):
        raise AssertionError("a level ran before the refusal")

    monkeypatch.setattr(R, "_refine_level", boom)
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "COMPLETE").write_text("ok\n")
    rc, out, err = _main("refine", "--rod", "3,6,12", "--jobs", "1", "--out", str(tmp_path / "old"))
    assert rc == 2 and out == ""
    assert "exists" in err and "--force" in err and len(err.strip().splitlines()) == 1
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "mine.txt").write_text("keep")
    rc, out, err = _main("refine", "--rod", "3,6,12", "--jobs", "1", "--out", str(tmp_path / "other"), "--force")
    assert rc == 2 and "not an fvthermal result folder" in err
    assert (tmp_path / "other" / "mine.txt").read_text() == "keep"


def test_refine_folder_has_the_permissions_of_a_run_folder(study, tmp_path):
    _, out, _ = study
    rc, _, err = _main("run", "--duration", "60", "--quiet", "--out", str(tmp_path / "run"))
    assert rc == 0, err
    mode = lambda p: stat.S_IMODE(os.stat(p).st_mode)  # noqa: E731
    umask = os.umask(0)
    os.umask(umask)
    assert mode(out) == mode(tmp_path / "run") == 0o777 & ~umask


def test_profile_plot_marks_the_probe_positions(study):
    pytest.importorskip("matplotlib")
    rep, out, _ = study
    from fvthermal.plots import refine_profiles_figure

    assert (out / "rod_profiles.png").is_file()
    fig = refine_profiles_figure(rep)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.texts] == list(rep["levels"][0]["rod_probes_s_m"]) == ["T_rod"]
    s_mm = 1e3 * rep["levels"][0]["rod_probes_s_m"]["T_rod"]
    vlines = [ln for ln in ax.get_lines() if list(ln.get_xdata()) == [s_mm, s_mm]]
    assert len(vlines) == 1
    assert "probe position" in [t.get_text() for t in ax.get_legend().get_texts()]
