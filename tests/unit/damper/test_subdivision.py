"""Subdivision of the rod, the tubes and the guide (issue 4; docs/model.md §3: the 17-volume case is the coarsest member).

Every axial segment exchanges heat with each zone it overlaps at time t, in
proportion to the overlap length; the overlaps of a segment therefore always
add up to its length, at every level and every x.
"""

import json
import math
import re

import numpy as np
import pytest
from damper_testlib import BASELINE, CHAMBERS, Dims, builder, oil_mass, path_overlaps

import legacy_geometry as geo  # the pre-layout twin-tube's parts and overlap (the oracle)
from fvthermal import cli
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError, FvthermalError

LEVELS = [("rod", 3), ("rod", 12), ("rod", 48), ("reserve_tube", 3), ("reserve_tube", 6), ("reserve_tube", 12),
          ("pressure_tube", 1), ("pressure_tube", 4), ("rod_guide", 2), ("rod_guide", 4)]


# ---------------------------------------------------------------- conservation at every level
@pytest.mark.parametrize("part,n", LEVELS)
def test_energy_and_oil_mass_are_conserved_at_every_level(short_cfg, part, n):
    cfg = short_cfg(300.0, 30.0, **{f"subdivision.{part}": n})
    model = build_model(cfg)
    assert len(model.segments[part].names) == n
    assert len(model.volume_names) == 17 - geo.PARTS[part] + n
    res = run_model(model, "periodic")
    sol = res.solution
    assert abs(sol.ledger.residual) <= 1e-6
    assert sol.ledger.input_J > 0 and sol.ledger.stored_J > 0
    m = oil_mass(sol)
    assert np.all(np.abs(m - m[0]) <= 1e-12 * m[0])
    # the same oil at every level: rho(T0) times the chamber volumes at x(0) (docs/model.md §3)
    d = Dims(cfg)
    L = d.lengths(float(model.excitation.x(0.0)))
    V = (d.A_p - d.A_r) * L["L_rco"] + d.A_p * L["L_bco"] + d.A_res * (L["z_oil"] - d.base)
    M0 = model.compile().M0[[model.volume_names.index(c) for c in CHAMBERS]].sum()
    assert M0 == pytest.approx(float(model.oil.density(model.T_initial, check=False)) * V, rel=1e-12)


@pytest.mark.parametrize("part,n", [("rod", 12), ("reserve_tube", 6), ("pressure_tube", 4), ("rod_guide", 4)])
def test_explicit_oil_mass_and_ledger_at_finer_levels(short_cfg, part, n):
    res = run_model(build_model(short_cfg(1.0, 0.1, **{f"subdivision.{part}": n})), "explicit")
    m = oil_mass(res.solution)
    assert np.all(np.abs(m - m[0]) <= 1e-12 * m[0])
    assert abs(res.solution.ledger.residual) <= 1e-9


def test_solid_masses_add_up_at_every_level(ref_cfg):
    """Splitting a part never changes its heat capacity."""
    def caps(model):
        net = model.network
        out = {}
        for part, prefix in (("rod", "r"), ("pressure_tube", "pt"), ("reserve_tube", "rt"), ("rod_guide", "g")):
            out[part] = sum(net.volumes[n].C for n in model.segments[part].names)
        return out

    base = caps(build_model(ref_cfg))
    fine = caps(build_model(ref_cfg.with_overrides(**{"subdivision.rod": 48, "subdivision.reserve_tube": 12,
                                                      "subdivision.pressure_tube": 4, "subdivision.rod_guide": 4})))
    for part in base:
        assert fine[part] == pytest.approx(base[part], rel=1e-12)


# ---------------------------------------------------------------- the 17-volume member
GENERAL = {"subdivision.rod": {"fractions": [0.0, 1 / 3, 2 / 3, 1.0]},
           "subdivision.reserve_tube": {"n": 3, "ratio": 1.0},
           "subdivision.pressure_tube": {"fractions": [0.0, 1.0]},
           "subdivision.rod_guide": {"n": 2}}


def _paths(model):
    net = model.network
    rows = []
    for name, p in net.paths.items():
        G = getattr(p, "G", None)
        rows.append((name, p.kind, tuple(net.ends(p)), float(G) if isinstance(G, (int, float)) else None))
    return rows


@pytest.mark.parametrize("which", ["rod only", "all parts"])
def test_the_general_path_builds_the_baseline_network(ref_cfg, ref_model, which):
    over = {"subdivision.rod": GENERAL["subdivision.rod"]} if which == "rod only" else GENERAL
    m = build_model(ref_cfg.with_overrides(**over))
    assert m.volume_names == BASELINE
    for part in geo.PARTS:
        np.testing.assert_allclose(m.segments[part].edges, ref_model.segments[part].edges, rtol=0, atol=1e-15)
    a, b = _paths(m), _paths(ref_model)
    assert [r[:3] for r in a] == [r[:3] for r in b]
    for ra, rb in zip(a, b):
        if ra[3] is not None:
            assert ra[3] == pytest.approx(rb[3], rel=1e-12), ra[0]
    assert m.network.connection_table() == ref_model.network.connection_table()


def test_the_17_volume_member_reproduces_the_baseline_to_1e_9_K(ref_cfg, ref_model):
    general = run_model(build_model(ref_cfg.with_overrides(**GENERAL)), "periodic")
    base = run_model(ref_model, "periodic")
    assert general.solution.t[-1] == base.solution.t[-1] == ref_cfg.get("test.duration_s")
    assert np.max(np.abs(general.solution.T - base.solution.T)) <= 1e-9
    for p in base.probes_K:
        assert general.probes_K[p] == pytest.approx(base.probes_K[p], abs=1e-9)


# ---------------------------------------------------------------- overlaps add up
def _x(model, n=241):
    lo, hi = model.geometry.stroke
    return np.linspace(lo, hi, n)


def _sum(L, names):
    """Sum of the overlap lengths of the named paths (a path that cannot overlap at any x does not exist: 0)."""
    return sum((L[n] for n in names if n in L), np.zeros(next(iter(L.values())).shape))


@pytest.mark.parametrize("n", [3, 7, 50])
def test_rod_overlaps_add_up_to_the_rod_length(ref_cfg, n):
    model = build_model(ref_cfg.with_overrides(**{"subdivision.rod": n, "subdivision.rod_guide": 3}))
    b = builder(model)
    d = Dims(model.config)
    x = _x(model)
    # the rod's lower end is the piston's top face; the rebound chamber starts there (nothing of the rod below it)
    rod, piston = model.geometry.parts["rod"], model.geometry.parts["piston"]
    np.testing.assert_allclose(rod.frame[0] + rod.frame[1] * x, d.z_rod0 + x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(piston.edges[-1] - piston.edges[0], d.h_p, rtol=1e-12)
    L, row = path_overlaps(b, x)
    sig = b.signal
    segs = model.segments["rod"]
    guides = model.segments["rod_guide"].names
    total = np.zeros(len(x))
    for nm, lo, hi in zip(segs.names, segs.edges[:-1], segs.edges[1:]):
        names = [f"rco-{nm}", f"{nm}-amb"] + [f"{nm}-{g}" for g in guides]
        for p in names:
            if p in row:  # each row's segment is this rod segment, in the rod frame
                j = row[p]
                assert (sig.s_lo[j] - d.z_rod0, sig.s_hi[j] - d.z_rod0, sig.s1[j]) == pytest.approx((lo, hi, 1.0), abs=1e-15)
        s = _sum(L, names)
        np.testing.assert_allclose(s, hi - lo, rtol=1e-12, atol=1e-14)
        total += s
    np.testing.assert_allclose(total, d.rod_L, rtol=1e-12)
    wetted = _sum(L, [f"rco-{nm}" for nm in segs.names])
    np.testing.assert_allclose(wetted, d.lengths(x)["L_rco"], rtol=1e-12)  # the rod is wetted over L_rco
    inside = _sum(L, [f"{nm}-{g}" for nm in segs.names for g in guides])
    np.testing.assert_allclose(inside, d.rt_L - d.z_g1_lo, rtol=1e-12)  # the guide's bore is always filled by rod


@pytest.mark.parametrize("npt,ng", [(1, 2), (4, 2), (9, 4)])
def test_pressure_tube_overlaps_add_up(ref_cfg, npt, ng):
    model = build_model(ref_cfg.with_overrides(**{"subdivision.pressure_tube": npt, "subdivision.rod_guide": ng}))
    b = builder(model)
    d = Dims(model.config)
    x = _x(model)
    L, row = path_overlaps(b, x)
    sig = b.signal
    segs = model.segments["pressure_tube"]
    lens = d.lengths(x)
    for nm, lo, hi in zip(segs.names, segs.edges[:-1], segs.edges[1:]):
        l_bv = float(geo.overlap(lo, hi, d.base, d.z_bv_hi))  # fixed: the base valve inside the tube's bottom
        l_spigot = float(geo.overlap(lo, hi, d.z_g1_lo, d.z_pt_hi))  # fixed: the guide's spigot in its top
        inner = _sum(L, [f"rco-{nm}", f"bco-{nm}", f"ptfe-{nm}"])
        np.testing.assert_allclose(inner + l_bv + l_spigot, hi - lo, rtol=1e-12, atol=1e-14)
        outer = _sum(L, [f"reco-{nm}", f"air-{nm}"])
        np.testing.assert_allclose(outer, hi - lo, rtol=1e-12, atol=1e-14)
        for p in (f"rco-{nm}", f"reco-{nm}"):
            if p in row:
                assert (sig.s_lo[row[p]], sig.s_hi[row[p]], sig.s1[row[p]]) == (lo, hi, 0.0)
    np.testing.assert_allclose(_sum(L, [f"rco-{nm}" for nm in segs.names]), lens["L_rco"], rtol=1e-12)
    np.testing.assert_allclose(_sum(L, [f"bco-{nm}" for nm in segs.names]), lens["L_bco"], rtol=1e-12)
    np.testing.assert_allclose(_sum(L, [f"ptfe-{nm}" for nm in segs.names]), d.h_p, rtol=1e-12)  # the band = piston height
    np.testing.assert_allclose(_sum(L, [f"air-{nm}" for nm in segs.names]), lens["L_air"], rtol=1e-12)


@pytest.mark.parametrize("nrt,ng", [(3, 2), (6, 2), (12, 4)])
def test_reserve_tube_overlaps_add_up(ref_cfg, nrt, ng):
    model = build_model(ref_cfg.with_overrides(**{"subdivision.reserve_tube": nrt, "subdivision.rod_guide": ng}))
    b = builder(model)
    d = Dims(model.config)
    x = _x(model)
    L, _ = path_overlaps(b, x)
    segs = model.segments["reserve_tube"]
    lens = d.lengths(x)
    for nm, lo, hi in zip(segs.names, segs.edges[:-1], segs.edges[1:]):
        l_flange = float(geo.overlap(lo, hi, d.z_pt_hi, d.rt_L))  # fixed: the guide's flange fills the top
        inner = _sum(L, [f"reco-{nm}", f"air-{nm}"])
        np.testing.assert_allclose(inner + l_flange, hi - lo, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(_sum(L, [f"reco-{nm}" for nm in segs.names]), lens["z_oil"] - d.base, rtol=1e-12)
    np.testing.assert_allclose(_sum(L, [f"air-{nm}" for nm in segs.names]), lens["L_air"], rtol=1e-12)
    # the natural breakpoints are kept at every level: the mean oil level and the pressure tube's top
    for z in (d.z_oil0, d.z_pt_hi):
        assert np.min(np.abs(segs.edges - z)) <= 1e-12


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("part,value,pattern", [
    ("rod", 2.5, r"subdivision\.rod = 2\.5, allowed: an integer >= 1"),
    ("rod", 0, r"subdivision\.rod: segment count 0, allowed: an integer >= 1"),
    ("rod", -4, r"subdivision\.rod: segment count -4, allowed: an integer >= 1"),
    ("rod", 6.0, r"subdivision\.rod = 6\.0: a segment count must be an integer"),
    ("reserve_tube", 2, r"subdivision\.reserve_tube: 2 segment\(s\) cannot keep the part's 3 natural divisions; allowed: >= 3"),
    ("rod_guide", 1, r"subdivision\.rod_guide: 1 segment\(s\) cannot keep the part's 2 natural divisions; allowed: >= 2"),
    ("rod", {"n": 6, "ratio": 0}, r"ratio = 0, allowed: a finite number > 0"),
    ("rod", {"n": 6, "ratio": -2.0}, r"ratio = -2\.0, allowed: a finite number > 0"),
    ("rod", {"fractions": [0.0, 0.6, 0.4, 1.0]}, r"strictly increasing from 0 to 1"),
    ("rod", {"n": 6, "grading": 2}, r"subdivision\.rod: keys \['grading', 'n'\]"),
])
def test_bad_subdivision_is_refused(ref_cfg, part, value, pattern):
    with pytest.raises(ConfigError, match=pattern):
        build_model(ref_cfg.with_overrides(**{f"subdivision.{part}": value}))


def test_bad_grading_ratio_names_the_key(ref_cfg):
    with pytest.raises(ConfigError, match=r"subdivision\.rod.*ratio = 0"):
        build_model(ref_cfg.with_overrides(**{"subdivision.rod": {"n": 6, "ratio": 0}}))


def test_guide_edges_without_the_flange_step_are_refused(ref_cfg):
    with pytest.raises(ConfigError, match=r"subdivision\.rod_guide"):
        build_model(ref_cfg.with_overrides(**{"subdivision.rod_guide": {"fractions": [0.0, 1.0]}}))


def test_probe_outside_the_subdivided_damper_is_refused(ref_cfg):
    cfg = ref_cfg.with_overrides(**{"subdivision.rod": 12})
    with pytest.raises(ConfigError, match=r"probe 'T_far'.*position_m = 0\.41 outside the rod \[0\.0, 0\.4\] m"):
        build_model(cfg.with_overrides(probe=[{"name": "T_far", "part": "rod", "position_m": 0.41}]))


def test_refinement_sequence_must_increase(ref_cfg, tmp_path, capsys):
    with pytest.raises(FvthermalError, match=r"refine: --rod 6,3,12 is not increasing"):
        cli.refinement_study(ref_cfg, rods=[6, 3, 12], jobs=1)
    with pytest.raises(FvthermalError, match=r"refine: --rod 3,3,12 is not increasing"):
        cli.refinement_study(ref_cfg, rods=[3, 3, 12], jobs=1)
    with pytest.raises(FvthermalError, match=r"--tube has 2 levels, the other sequence 3"):
        cli.refinement_study(ref_cfg, rods=[3, 6, 12], tubes=[3, 6], jobs=1)
    rc = cli.main(["refine", "--rod", "6,3,12", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.strip() == "fvthermal: error: refine: --rod 6,3,12 is not increasing"
    assert not (tmp_path / "r").exists()
    rc = cli.main(["refine", "--rod", "3,x,12", "--out", str(tmp_path / "r")])
    assert rc == 2 and "comma-separated whole numbers" in capsys.readouterr().err


# ---------------------------------------------------------------- the refinement study
@pytest.fixture(scope="module")
def study(ref_cfg):
    cfg = ref_cfg.with_overrides(**{"test.duration_s": 600.0})
    return cli.refinement_study(cfg, rods=[3, 6, 12, 24], jobs=1)


def test_refinement_study_report(study):
    assert {"levels", "observed_order", "extrapolated_K", "gci"} <= set(study)
    assert [lv["subdivision"]["rod"] for lv in study["levels"]] == [3, 6, 12, 24]
    assert [lv["n_volumes"] for lv in study["levels"]] == [17, 20, 26, 38]
    probes = ["T_top", "T_int", "T_low", "T_rod"]
    for lv in study["levels"]:
        assert list(lv["probes_K"]) == probes
        assert abs(lv["residual"]) <= 1e-6
        assert len(lv["rod_profile"]["s_m"]) == lv["subdivision"]["rod"]
    for key in ("observed_order", "extrapolated_K", "gci"):
        assert set(study[key]) == set(probes)
    p = study["observed_order"]["T_rod"]
    assert p is not None and math.isfinite(p) and p > 0
    for name in probes:
        ext, band = study["extrapolated_K"][name], study["gci_K"][name]
        if ext is None or band is None:
            continue
        finest = study["levels"][-1]["probes_K"][name]
        assert abs(finest - ext) <= band + 1e-12, name
    # the rod probe converges: successive changes shrink
    T = [lv["probes_K"]["T_rod"] for lv in study["levels"]]
    assert abs(T[3] - T[2]) < abs(T[2] - T[1])


def test_cli_refine_writes_its_report(tmp_path, capsys):
    cfg = tmp_path / "short.toml"
    cfg.write_text("[test]\nduration_s = 600.0\n", encoding="utf-8")
    out = tmp_path / "refine"
    rc = cli.main(["refine", str(cfg), "--rod", "3,6,12", "--json", "--out", str(out)])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    rep = json.loads(cap.out)
    assert {"levels", "observed_order", "extrapolated_K", "gci"} <= set(rep)
    assert [lv["subdivision"]["rod"] for lv in rep["levels"]] == [3, 6, 12]
    for lv in rep["levels"]:
        assert {"subdivision", "probes_K"} <= set(lv)
        assert all(280.0 < v < 450.0 for v in lv["probes_K"].values())
    for f in ("refine.json", "rod_profiles.csv", "rod_profiles.png"):
        assert (out / f).is_file(), f
    saved = json.loads((out / "refine.json").read_text())
    assert saved["observed_order"] == rep["observed_order"]
    lines = (out / "rod_profiles.csv").read_text().strip().split("\n")
    assert lines[0] == "level,subdivision_rod,s_m,T_K"
    assert len(lines) == 1 + 3 + 6 + 12
    assert all(re.fullmatch(r"\d,\d+,[-+.e\d]+,[-+.e\d]+", ln) for ln in lines[1:])
