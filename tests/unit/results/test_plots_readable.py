"""Plots an engineer reads (issue 21), checked on the matplotlib objects (legends, labels, titles, colours), not
pixels: readable ledger names in distinct colours, opaque profile bars with the probe names inside the frame,
the road's window named, titles, corners spelled out, overlapping uncertainty bands with their edges drawn."""

import re

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from fvthermal import plots as P

RAW = re.compile(r"(power|friction):|\.work|\b(rco|bco|reco|amb)\b")


def _legend_texts(fig):
    legs = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    return [t.get_text() for leg in legs for t in leg.get_texts()]


def test_ledger_names_are_words_and_every_entry_has_its_own_colour(saved_result):
    fig = P.ledger_figure(saved_result)
    ax = fig.axes[0]
    labels = _legend_texts(fig)
    assert labels and not [t for t in labels if RAW.search(t)], labels
    assert "in: damping work into the rebound-chamber oil" in labels and "lost: to the ambient air" in labels
    colours = {}
    for bars in ax.containers:
        colours.setdefault(bars.get_label(), to_rgba(bars.patches[0].get_facecolor()))
    rgba = [tuple(np.round(c, 3)) for c in colours.values()]
    assert len(set(rgba)) == len(rgba) == len(labels)  # no two entries share a colour (issue: in power / lost amb)


def test_profiles_bars_are_opaque_and_probe_names_sit_inside_the_frame(saved_result):
    fig = P.profiles_figure(saved_result)
    fig.canvas.draw()
    for ax in fig.axes:
        for coll in ax.collections:
            assert coll.get_alpha() in (None, 1.0)  # no translucent bars blending into each other
        bbox = ax.get_window_extent()
        for t in ax.texts:
            ext = t.get_window_extent()
            assert bbox.x0 - 0.5 <= ext.x0 and ext.x1 <= bbox.x1 + 0.5, t.get_text()
            assert bbox.y0 - 0.5 <= ext.y0 and ext.y1 <= bbox.y1 + 0.5, t.get_text()
    assert sorted(t.get_text() for ax in fig.axes for t in ax.texts) == ["T_int", "T_low", "T_rod", "T_top"]


@pytest.fixture(scope="module")
def drive():
    from fvthermal.road.drive import run_drive

    return run_drive(None, speed=20.0, duration=12.0, road="C", seed=5, window=6.0)


def test_road_figures_have_titles_spelled_out_corners_and_say_their_window(drive):
    figs = P.road_figures(drive)
    assert list(figs) == ["road.png", "power.png", "probes.png"]
    road = figs["road.png"]
    assert "first 10 s of the 12 s drive" in road.axes[0].get_title()
    assert "whole drive" in road.axes[1].get_title()
    for name in ("front left (fl)", "front right (fr)", "rear left (rl)", "rear right (rr)"):
        assert name in _legend_texts(road)
        assert any(t.startswith(name) for t in _legend_texts(figs["power.png"]))
    assert "Power dissipated by each damper" in figs["power.png"].axes[0].get_title()
    probes = figs["probes.png"]
    assert "Probe temperatures of the four dampers" in probes.get_suptitle()
    assert [ax.get_title() for ax in probes.axes] == ["front left (fl)", "front right (fr)", "rear left (rl)",
                                                       "rear right (rr)"]
    assert set(_legend_texts(probes)) == {"T_top", "T_int", "T_low", "T_rod"}


def test_four_overlapping_uncertainty_bands_keep_their_edges():
    t = np.linspace(0.0, 600.0, 11)
    probes = {p: {"mean_K": 300.0 + t / 100, "p05_K": 299.5 + t / 100, "p95_K": 300.5 + t / 100}
              for p in ("T_top", "T_int", "T_low", "T_rod")}
    fig = P.bands_figure({"t_s": t, "probes": probes, "samples": 8, "method": "lhs", "ranking_overall": []})
    ax = fig.axes[0]
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    assert len(dashed) == 8  # each band's 5 % and 95 % edges
    assert len({ln.get_color() for ln in dashed}) == 4
    assert all(c.get_alpha() <= 0.15 for c in ax.collections)  # light fills: four can overlap and stay legible
    assert {"T_top", "T_int", "T_low", "T_rod", "mean", "5 % and 95 %", "5–95 % band"} <= set(_legend_texts(fig))


def test_plot_command_says_when_it_replaces_pngs(saved_result, tmp_path, capsys):
    import shutil

    from fvthermal.cli import main

    d = shutil.copytree(saved_result, tmp_path / "r")
    assert main(["plot", str(d)]) == 0
    first = capsys.readouterr().out
    assert "replaced" not in first
    assert main(["plot", str(d)]) == 0
    second = capsys.readouterr().out
    assert "(replaced the existing ledger.png)" in second and "PNG file(s) replaced" in second
