"""The 17-volume baseline (docs/model.md §2, §6), its equations, probes and signal function (issue 3)."""

import numpy as np
import pytest
from damper_testlib import BASELINE, builder

from fvthermal.damper.model import Probe, build_model
from fvthermal.errors import ConfigError
from fvthermal.network import Advection, Source


def _tex(name):
    return name.replace("_", r"\_")


# ---------------------------------------------------------------- 1. the unknowns and their equations
def test_baseline_has_the_17_volumes_in_order(ref_model):
    assert ref_model.volume_names == BASELINE
    assert len(ref_model.network.volumes) == 17
    kinds = {n: v.kind for n, v in ref_model.network.volumes.items()}
    assert [n for n, k in kinds.items() if k == "liquid"] == ["rco", "bco", "reco"]
    assert [n for n, k in kinds.items() if k == "gas"] == ["air"]
    assert all(kinds[n] == "solid" for n in BASELINE[4:])
    assert list(ref_model.network.boundaries) == ["amb"]  # the baseline has no clamp (docs/model.md §2)


def test_every_volume_has_an_equation_that_mentions_each_of_its_paths(ref_model):
    net = ref_model.network
    eq = net.equations()
    assert eq.volumes == BASELINE
    latex = eq.as_latex()
    md = eq.to_markdown()
    for v in BASELINE:
        text = latex[v]
        assert text.strip() and "=" in text
        assert f"| `{v}` |" in md
        assert rf"\frac{{d}}{{d t}} T_{{{_tex(v)}}}" in text  # the storage term of the volume itself
    touched = {v: [] for v in BASELINE}
    for p in net.paths.values():
        for end in net.ends(p):
            if end in touched:
                touched[end].append(p)
    for v, paths in touched.items():
        assert paths, f"{v} has no path"
        for p in paths:
            assert _tex(p.name) in latex[v], f"equation of {v} does not mention path {p.name}"
            if not isinstance(p, Source):
                other = p.b if p.a == v else p.a
                assert f"T_{{{_tex(other)}}}" in latex[v]
    # the gas's compression work (eq. 20) is in the gas equation only
    assert r"V_{air}" in latex["air"] and "R_{air}" in latex["air"]
    assert not any("R_{air}" in latex[v] for v in BASELINE if v != "air")


def test_streams_enter_only_the_downstream_chamber_as_in_eq16(ref_model):
    """docs/model.md §5: rco gains f2 mdot_p c (T_bco - T_rco), bco gains f1 [...] from rco and reco, reco f2 mdot_bv (...)."""
    net = ref_model.network
    assert isinstance(net.paths["piston"], Advection) and (net.paths["piston"].a, net.paths["piston"].b) == ("rco", "bco")
    assert isinstance(net.paths["base_valve"], Advection) and (net.paths["base_valve"].a, net.paths["base_valve"].b) == ("reco", "bco")
    L = net.equations().as_latex()
    plus, minus = r"\dot{m}^{+}_{%s}", r"\dot{m}^{-}_{%s}"
    assert minus % "piston" in L["rco"] and plus % "piston" not in L["rco"]
    assert plus % "piston" in L["bco"] and plus % _tex("base_valve") in L["bco"]
    assert minus % "piston" not in L["bco"] and minus % _tex("base_valve") not in L["bco"]
    assert minus % _tex("base_valve") in L["reco"] and plus % _tex("base_valve") not in L["reco"]
    # the dissipated power enters the oil only (the paper puts all of F x' in the oil)
    assert {p.volume for p in net.paths.values() if isinstance(p, Source)} == {"rco", "bco", "reco"}


def test_baseline_heat_exchange_pairs_of_section_6(ref_model):
    """Every pair of docs/model.md §6 is joined by a path (either orientation)."""
    net = ref_model.network
    pairs = {frozenset(net.ends(p)) for p in net.paths.values() if not isinstance(p, Source)}
    expected = [
        *[("rco", s) for s in ("pt", "r1", "r2", "r3", "p", "g1")],
        *[("air", s) for s in ("pt", "reco", "g2", "rt2", "rt3")],
        ("r1", "p"), ("r1", "r2"), ("r1", "g1"), ("r2", "r3"),
        ("bco", "pt"), ("bco", "p"), ("bco", "bv"),
        *[("reco", s) for s in ("pt", "rt2", "rt3", "rt1", "bv")],
        *[(s, "amb") for s in ("rt1", "g2", "rt2", "rt3", "rt4")],
        ("pt", "g1"), ("pt", "bv"), ("pt", "ptfe"), ("p", "ptfe"), ("bv", "rt1"), ("rt1", "rt2"), ("rt2", "rt3"),
        ("rt3", "rt4"), ("rt4", "g2"), ("g1", "g2"), ("r3", "g2"),
        ("rco", "bco"), ("reco", "bco"),  # the two oil streams
    ]
    missing = [p for p in expected if frozenset(p) not in pairs]
    assert not missing
    # the exposed rod convects to the ambient air (a part of it is outside at some x)
    assert any(frozenset((r, "amb")) in pairs for r in ("r1", "r2", "r3"))


# ---------------------------------------------------------------- 7. probes
def test_probe_volumes_of_the_baseline(ref_model):
    assert [p.name for p in ref_model.probes] == ["T_top", "T_int", "T_low", "T_rod"]
    assert {p.name: ref_model.probe_volume(p) for p in ref_model.probes} == {
        "T_top": "rt4", "T_int": "rt3", "T_low": "rt2", "T_rod": "r3"}


def test_read_probes_volume_mode_returns_those_volumes(ref_model):
    rng = np.random.default_rng(7)
    T = rng.uniform(290.0, 400.0, len(BASELINE))
    got = ref_model.read_probes(T, "volume")
    want = {"T_top": "rt4", "T_int": "rt3", "T_low": "rt2", "T_rod": "r3"}
    for name, vol in want.items():
        assert got[name] == T[BASELINE.index(vol)]


def _linear_row(model, a_rt, b_rt, a_rod, b_rod):
    """Temperatures of a field linear in z on the reserve tube and in s on the rod, at the segment centres."""
    T = np.full(len(model.volume_names), 300.0)
    idx = {n: i for i, n in enumerate(model.volume_names)}
    g = model.geometry
    T[idx["rt1"]] = a_rt + b_rt * g.ns["base_t"] / 2  # the base's mid-plane
    segs = model.segments["reserve_tube"]
    for n, z in zip(segs.names, segs.centres):
        T[idx[n]] = a_rt + b_rt * z
    segs = model.segments["rod"]
    for n, s in zip(segs.names, segs.centres):
        T[idx[n]] = a_rod + b_rod * s
    return T


def _probe_model(cfg, positions):
    probes = [{"name": f"P{i}", "part": part, "position_m": pos} for i, (part, pos) in enumerate(positions)]
    return build_model(cfg.with_overrides(probe=probes))


def test_interpolated_probes_read_a_linear_field_exactly(ref_model):
    a_rt, b_rt, a_rod, b_rod = 310.0, 150.0, 330.0, -80.0
    T = _linear_row(ref_model, a_rt, b_rt, a_rod, b_rod)
    got = ref_model.read_probes(T, "interpolated")
    for p in ref_model.probes:
        if p.name == "T_top":
            continue  # beyond the last segment centre: see the test below
        want = (a_rt + b_rt * p.position) if p.part == "reserve_tube" else (a_rod + b_rod * p.position)
        assert got[p.name] == pytest.approx(want, abs=1e-9)


@pytest.mark.parametrize("rod", [3, 12])
def test_interpolated_probes_between_centres_are_exact_at_any_subdivision(ref_cfg, rod):
    cfg = ref_cfg.with_overrides(**{"subdivision.rod": rod, "subdivision.reserve_tube": 2 * rod})
    pos = [("reserve_tube", z) for z in (0.01, 0.05, 0.12, 0.19, 0.25, 0.30)] + [("rod", s) for s in (0.1, 0.2, 0.3)]
    m = _probe_model(cfg, pos)
    T = _linear_row(m, 305.0, 90.0, 320.0, 40.0)
    got = m.read_probes(T, "interpolated")
    for p in m.probes:
        want = (305.0 + 90.0 * p.position) if p.part == "reserve_tube" else (320.0 + 40.0 * p.position)
        assert got[p.name] == pytest.approx(want, abs=1e-9)


def test_interpolated_probe_in_an_end_half_segment_reads_the_nearest_centre(ref_cfg):
    """Beyond the first or last segment centre a probe reads that centre's volume (issue 20): never a linear
    extrapolation outside the range of the volumes it reads (it gave 32.01 °C where no volume was above 30.77)."""
    m = _probe_model(ref_cfg, [("reserve_tube", 0.360), ("rod", 0.395), ("rod", 0.01), ("rod", 0.2)])
    T = _linear_row(m, 310.0, 150.0, 330.0, -80.0)
    got = m.read_probes(T, "interpolated")
    for p in m.probes:
        z, idx, _ = m._profile_index(p.part)
        if z[0] <= p.position <= z[-1]:  # between centres: exact for a linear field
            want = (310.0 + 150.0 * p.position) if p.part == "reserve_tube" else (330.0 - 80.0 * p.position)
        else:
            want = T[idx[-1]] if p.position > z[-1] else T[idx[0]]
        assert got[p.name] == pytest.approx(want, abs=1e-9), p
        assert T[idx].min() - 1e-9 <= got[p.name] <= T[idx].max() + 1e-9


@pytest.mark.parametrize("part,pos,limit", [("rod", 0.45, "0.4"), ("rod", -0.01, "0.0"),
                                            ("reserve_tube", 0.5, "0.38"), ("reserve_tube", -0.2, "0.0")])
def test_probe_outside_the_damper_is_refused(ref_cfg, part, pos, limit):
    with pytest.raises(ConfigError, match=rf"probe 'X'.*position_m = {pos}.*{part}.*{limit}"):
        build_model(ref_cfg.with_overrides(probe=[{"name": "X", "part": part, "position_m": pos}]))


def test_probe_on_an_unknown_part_is_refused(ref_cfg):
    with pytest.raises(ConfigError, match=r"probe\[0\]\.part = 'seal'.*allowed"):
        ref_cfg.with_overrides(probe=[{"name": "X", "part": "seal", "position_m": 0.1}])


def test_probe_volume_follows_the_edges(ref_model):
    g = ref_model.geometry
    edges = ref_model.segments["reserve_tube"].edges
    assert ref_model.probe_volume(Probe("a", "reserve_tube", g.ns["base_t"] / 2)) == "rt1"
    for name, lo, hi in zip(ref_model.segments["reserve_tube"].names, edges[:-1], edges[1:]):
        assert ref_model.probe_volume(Probe("a", "reserve_tube", 0.5 * (lo + hi))) == name
    for name, lo, hi in zip(ref_model.segments["rod"].names, ref_model.segments["rod"].edges[:-1], ref_model.segments["rod"].edges[1:]):
        assert ref_model.probe_volume(Probe("a", "rod", 0.5 * (lo + hi))) == name


# ---------------------------------------------------------------- 8. the vectorised signal function
def test_signal_with_an_array_of_times_equals_the_stacked_scalar_calls(ref_model):
    b = builder(ref_model)
    period = ref_model.excitation.period
    rng = np.random.default_rng(3)
    T = rng.uniform(280.0, 420.0, len(BASELINE))
    t = np.concatenate([np.linspace(0.0, period, 41), rng.uniform(0, 3 * period, 20), [2.5, 10.0, 12.25]])
    vec = b.signal(t, T)
    assert vec.shape == (len(t), b.signal.size)
    stack = np.array([b.signal(float(tk), T) for tk in t])
    assert stack.shape == vec.shape
    scale = np.maximum(np.abs(stack).max(axis=0), 1e-300)
    assert np.all(np.abs(vec - stack) <= 1e-12 * scale)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_signal_is_finite_and_h_non_negative_for_250_to_450_K(ref_model, seed):
    b = builder(ref_model)
    nc = len(b.conv)
    t = np.linspace(0.0, ref_model.excitation.period, 1501)
    rng = np.random.default_rng(seed)
    rows = [rng.uniform(250.0, 450.0, len(BASELINE)), np.full(len(BASELINE), 250.0), np.full(len(BASELINE), 450.0)]
    for k, T in enumerate(rows):
        s = b.signal(t, T)
        assert np.all(np.isfinite(s))
        h = s[:, b.signal.off_h:b.signal.off_h + nc]
        assert np.all(h >= 0.0)
        if k == 0:
            # distinct temperatures: every path conducts, also at the turning points (free-convection floors).
            # (At a uniform temperature the free-convection paths air-g2, air-reco rightly give h = 0.)
            assert np.all(h.min(axis=0) > 0.0)
        assert np.all(s[:, b.signal.off_A:b.signal.off_A + nc] >= 0.0)
        assert np.all(s[:, b.signal.off_G:b.signal.off_mdot] >= 0.0)


def test_time_only_part_cached_reproduces_the_uncached_signal_to_1e_12(ref_cfg):
    """The engine caches the damper's time-only part per sample grid; combining it at new temperatures equals the
    signal evaluated from scratch."""
    model = build_model(ref_cfg.with_overrides(**{"subdivision.rod": 40, "subdivision.reserve_tube": 6}))
    sig = model.compiler.signal
    t = np.linspace(0.0, 15.0, 257)[:-1]
    tp = sig.time_part(t)
    rng = np.random.default_rng(3)
    for _ in range(3):
        T = 300.0 + 60.0 * rng.random(len(model.volume_names))
        np.testing.assert_allclose(sig.combine(tp, T), sig(t, T), rtol=1e-12, atol=1e-15)
    g = model.network.paths["piston"].mdot.group
    assert g.time_part is not None and g.combine is not None
