"""Plots from saved results: non-empty PNGs, the measured overlay, the missing-matplotlib error."""

import shutil
import sys

import numpy as np
import pytest

from fvthermal import plots as P
from fvthermal.results import load_result, write_damper_result, write_result

PNG = b"\x89PNG\r\n\x1a\n"


def assert_png(path, min_bytes=5000):
    data = path.read_bytes()
    assert data[:8] == PNG
    assert len(data) > min_bytes


@pytest.fixture
def result_dir(saved_result, tmp_path):
    """A private copy of the saved reference result (the plots write into it)."""
    return shutil.copytree(saved_result, tmp_path / "result")


@pytest.fixture
def measured_csv(tmp_path):
    p = tmp_path / "measured.csv"
    p.write_text("# rig 3, run 17\n"
                 "time_s,T_top,T_int_C,T_low_K,T_extra\n"
                 "0,25.0,25.0,298.15,24.9\n"
                 "120,27.5,,300.5,25.5\n"
                 "300,31.0,28.0,305.0,\n", encoding="utf-8")
    return p


def test_each_plot_writes_a_png(result_dir):
    loaded = load_result(result_dir)
    for fn, name in ((P.plot_probes, "p.png"), (P.plot_profiles, "f.png"), (P.plot_ledger, "l.png")):
        out = fn(loaded, result_dir / name)
        assert out == result_dir / name
        assert_png(out)
    assert not [p for p in result_dir.iterdir() if p.name.startswith(".")]  # no temporary files left


def test_write_plots_redraws_all(result_dir, measured_csv):
    written = P.write_plots(result_dir, measured_csv)
    assert [p.name for p in written] == ["probes.png", "profiles.png", "ledger.png"]
    for p in written:
        assert p.parent == result_dir
        assert_png(p)
    again = P.write_plots(result_dir)  # replaces them
    assert [p.name for p in again] == ["probes.png", "profiles.png", "ledger.png"]
    assert load_result(result_dir).solution.T.shape[0] == 11  # the result is still a valid result


def test_read_measured_csv(measured_csv):
    t, meas = P.read_measured_csv(measured_csv)
    np.testing.assert_array_equal(t, [0.0, 120.0, 300.0])
    assert list(meas) == ["T_top", "T_int", "T_low", "T_extra"]
    np.testing.assert_allclose(meas["T_low"], [25.0, 27.35, 31.85])  # K -> °C
    assert np.isnan(meas["T_int"][1]) and meas["T_int"][2] == 28.0
    assert np.isnan(meas["T_extra"][2])


def test_measured_overlay_uses_the_probe_colours(saved_result, measured_csv):
    fig = P.probes_figure(load_result(saved_result), measured_csv)
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    for name in ("T_top", "T_int", "T_low"):
        model, meas = lines[name], lines[f"{name} measured"]
        assert meas.get_color() == model.get_color()
        assert meas.get_linestyle() == "None" and meas.get_marker() == "o"
    assert lines["T_int measured"].get_xdata().size == 2  # the empty cell is skipped
    assert lines["T_extra measured"].get_color() not in {lines[n].get_color() for n in ("T_top", "T_int", "T_low", "T_rod")}
    assert fig.axes[0].get_xlabel() == "time [s]"  # 600 s: seconds
    np.testing.assert_allclose(lines["T_top"].get_ydata(), load_result(saved_result).probes["T_top"] - 273.15)


def test_bad_measured_files_are_refused(tmp_path, saved_result):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,T_top\n0,25\n")
    with pytest.raises(ValueError, match="time_s"):
        P.plot_probes(saved_result, tmp_path / "x.png", bad)
    bad.write_text("time_s,T_top\n0,hot\n")
    with pytest.raises(ValueError, match=r"bad.csv:2: T_top = 'hot'"):
        P.read_measured_csv(bad)
    with pytest.raises(FileNotFoundError):
        P.read_measured_csv(tmp_path / "none.csv")
    assert not (tmp_path / "x.png").exists()


def test_profiles_at_chosen_times(saved_result, tmp_path):
    fig = P.profiles_figure(saved_result, times=[0.0, 90.0, 600.0])
    body, rod_ax = fig.axes[:2]  # the tubes in the body frame, the rod in its own frame
    data = lambda ax: [ln for ln in ax.get_lines() if ln.get_gid() != "probe"]  # noqa: E731
    assert len(data(body)) == 3 * 3  # 3 times x pressure tube, reserve tube, rod guide
    assert len(data(rod_ax)) == 3
    loaded = load_result(saved_result)
    rod = data(rod_ax)[1]  # t = 90 s (interpolated)
    T90 = loaded.solution.at(90.0)
    idx = {n: i for i, n in enumerate(loaded.solution.names)}
    np.testing.assert_allclose(rod.get_ydata(), [T90[idx[n]] - 273.15 for n in loaded.profiles["rod"]["names"]])
    np.testing.assert_allclose(rod.get_xdata(), 1e3 * np.asarray(loaded.profiles["rod"]["s_m"]))  # rod frame
    assert "rod frame" in rod_ax.get_xlabel() and "body frame" in body.get_xlabel()
    assert_png(P.plot_profiles(loaded, tmp_path / "p.png", times=[600.0]), 3000)


def test_single_volume_pressure_tube_is_drawn_over_its_length(saved_result):
    """The pressure tube of one volume is a bar across the tube, not a single marker."""
    loaded = load_result(saved_result)
    pt = loaded.profiles["pressure_tube"]
    assert len(pt["names"]) == 1
    lo, hi = pt["extent_m"][0]
    assert hi - lo > 0.3  # the whole tube
    fig = P.profiles_figure(saved_result, times=[600.0])
    body = fig.axes[0]
    spans = [seg[:, 0] for coll in body.collections for seg in coll.get_segments()]
    assert any(abs(x[0] - 1e3 * lo) < 1e-9 and abs(x[1] - 1e3 * hi) < 1e-9 for x in spans)


def test_profiles_have_one_combined_legend_and_the_probes(saved_result):
    fig = P.profiles_figure(saved_result)
    assert len(fig.legends) == 1
    assert all(ax.get_legend() is None for ax in fig.axes)
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "t = 0 s" in texts and "t = 10 min" in texts
    assert len([s for s in texts if s.startswith("t = ")]) == 4
    assert {"rod", "pressure tube", "reserve tube", "probe position"} <= set(texts)
    marks = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert sorted(marks) == ["T_int", "T_low", "T_rod", "T_top"]


def test_ledger_labels_the_gas_work_by_its_species_and_names_every_store(saved_result):
    fig = P.ledger_figure(saved_result)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "in: gas compression work (N2)" in labels and not any("air.work" in t for t in labels)
    assert "stored: gas (N2)" in labels
    assert not any("other" in t for t in labels)
    assert {"stored: piston and band", "stored: rod guide", "stored: base valve"} <= set(labels)


def test_steady_state_result_plots(steady_run, tmp_path):
    out = write_damper_result(tmp_path / "steady", steady_run)
    written = P.write_plots(out)
    assert len(written) == 3
    for p in written:
        assert_png(p)
    fig = P.probes_figure(out)
    assert any("steady state" in ln.get_label() for ln in fig.axes[0].get_lines())


def test_result_without_probes_or_profiles(damper_run, tmp_path):
    out = write_result(tmp_path / "bare", solution=damper_run.solution, summary={}, config_resolved={})
    assert [p.name for p in P.write_plots(out)] == ["ledger.png"]
    with pytest.raises(ValueError, match="no probes"):
        P.plot_probes(out, tmp_path / "p.png")
    with pytest.raises(ValueError, match="no axial profiles"):
        P.plot_profiles(out, tmp_path / "p.png")


def test_ledger_groups():
    g = P.ledger_groups({"rco": 1.0, "bco": 2.0, "reco": 3.0, "air": 0.5, "r1": 1.0, "r12": 1.0, "pt1": 2.0, "rt1": 1.0,
                         "g1": 4.0, "p": 1.0, "ptfe": 0.5, "bv": 0.25, "clamp.base.machine": 1.0, "fp": 7.0})
    assert g == {"oil": 6.0, "gas": 0.5, "rod": 2.0, "tubes": 3.0, "piston and band": 1.5, "rod guide": 4.0,
                 "base valve": 0.25, "test machine": 1.0, "fp": 7.0}


def test_missing_matplotlib_raises_a_clear_error(monkeypatch, saved_result, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    for call in (lambda: P.plot_probes(saved_result, tmp_path / "a.png"),
                 lambda: P.plot_profiles(saved_result, tmp_path / "b.png"),
                 lambda: P.plot_ledger(saved_result, tmp_path / "c.png"),
                 lambda: P.write_plots(saved_result)):
        with pytest.raises(P.PlotDependencyError, match=r"pip install 'fvthermal\[plot\]'") as exc:
            call()
        assert isinstance(exc.value, ImportError)
    assert list(tmp_path.iterdir()) == []


def test_profiles_of_an_older_result_without_extents(saved_result, tmp_path):
    """profiles.json of an older result has no extents: the volumes are drawn as points on a line."""
    import json
    import shutil

    old = tmp_path / "old"
    shutil.copytree(saved_result, old)
    prof = json.loads((old / "profiles.json").read_text())
    for entry in prof.values():
        entry.pop("extent_m", None)
        entry.pop("s_extent_m", None)
    (old / "profiles.json").write_text(json.dumps(prof))
    fig = P.profiles_figure(old, times=[600.0])
    assert all(not ax.collections for ax in fig.axes)  # no bars
    assert any(ln.get_marker() == "." for ax in fig.axes for ln in ax.get_lines())
    assert_png(P.plot_profiles(old, tmp_path / "p.png"), 3000)
