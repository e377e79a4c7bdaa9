"""legacy_mesh (the pre-layout twin-tube's meshes): watertight solids whose volumes and areas are the model's formulas up to the n-gon error."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import clamping
from geometry import Graded
from legacy_geometry import TwinTubeGeometry
from legacy_mesh import (
    clamp_solids,
    cross_check,
    damper_fluids,
    damper_solids,
    outer_lateral_area,
    polygon_area_ratio,
    polygon_perimeter_ratio,
    solid_materials,
)

PARTS = ("rod", "pressure_tube", "reserve_tube", "rod_guide")
G = TwinTubeGeometry()


def segments(geom=G, **sub):
    return {p: geom.segments(p, sub.get(p)) for p in PARTS}


SUBDIVISIONS = {
    "baseline": {},
    "fine": {"rod": 12, "pressure_tube": 4, "reserve_tube": 7, "rod_guide": 4},
    "graded": {"rod": Graded(6, ratio=0.25), "reserve_tube": Graded(5, ratio=3.0)},
}


def within_polygon_error(rel, ratio):
    """|rel| within the inscribed polygon's error plus 1e-9, and equal to it to round-off."""
    assert abs(rel) <= (1.0 - ratio) + 1e-9
    assert rel == pytest.approx(ratio - 1.0, abs=1e-9)


@pytest.mark.parametrize("sections", [8, 64])
@pytest.mark.parametrize("sub", list(SUBDIVISIONS))
def test_solids_are_watertight_and_have_the_formula_volumes(sections, sub):
    segs = segments(**SUBDIVISIONS[sub])
    solids = damper_solids(G, segs, sections=sections)
    assert set(solids) == set(G.masses(segs))  # one solid per solid volume
    ratio = polygon_area_ratio(sections)
    rho = {n: m.rho for n, m in solid_materials(G, solids).items()}
    for name, mesh in solids.items():
        assert mesh.is_watertight and mesh.is_winding_consistent, name
        assert mesh.volume > 0, name  # outward normals
        within_polygon_error((mesh.volume - G.masses(segs)[name] / rho[name]) / (G.masses(segs)[name] / rho[name]), ratio)
    err = cross_check(G, segs, solids)
    assert set(err) == set(solids)
    for name, e in err.items():
        within_polygon_error(e["volume"], ratio)
        assert e["expected_volume"] == pytest.approx(ratio - 1, abs=1e-15)
        within_polygon_error(e["outer_area"], polygon_perimeter_ratio(sections))


@pytest.mark.parametrize("sections", [6, 48])
def test_reserve_tube_outer_lateral_areas_are_pi_D_L(sections):
    segs = segments(reserve_tube=5)
    solids = damper_solids(G, segs, sections=sections)
    rt = segs["reserve_tube"]
    for name, L in zip(rt.names, rt.lengths):
        exact = math.pi * G.rt_d_out * L
        # the same area from the mesh's own vertices: n flat strips of width 2 r sin(pi/n)
        within_polygon_error((outer_lateral_area(solids[name]) - exact) / exact, polygon_perimeter_ratio(sections))


def test_polygon_ratios():
    assert polygon_area_ratio(4) == pytest.approx(2 / math.pi)
    assert polygon_perimeter_ratio(4) == pytest.approx(2 * math.sqrt(2) / math.pi)
    assert 1 - polygon_area_ratio(1000) < 1e-4
    n = np.arange(3, 200)
    assert np.all(np.diff([polygon_area_ratio(k) for k in n]) > 0)


def bounds(mesh):
    (x0, y0, z0), (x1, y1, z1) = mesh.bounds
    return z0, z1, x1


@pytest.mark.parametrize("x", [-0.09, 0.0, 0.05, 0.09])
def test_placement_in_the_body_frame(x):
    segs = segments(rod=5, rod_guide=3)
    s = damper_solids(G, segs, x=x, sections=32)
    z0 = G.z_rod0_mid + x
    for name, a, b in zip(segs["rod"].names, segs["rod"].edges[:-1], segs["rod"].edges[1:]):
        lo, hi, r = bounds(s[name])
        assert (lo, hi) == pytest.approx((z0 + a, z0 + b), abs=1e-15)
        assert r == pytest.approx(G.rod_d / 2)
    assert bounds(s["p"]) == pytest.approx((z0 - G.piston_height, z0, G.pt_d_in / 2 - G.band_thickness))
    assert bounds(s["ptfe"])[:2] == pytest.approx((z0 - G.piston_height, z0))
    assert s["ptfe"].metadata["r_inner_m"] == pytest.approx(G.pt_d_in / 2 - G.band_thickness)
    assert bounds(s["bv"]) == pytest.approx((G.base_thickness, G.z_bv_hi, G.pt_d_in / 2))
    assert bounds(s["rt1"]) == pytest.approx((0.0, G.base_thickness, G.rt_d_out / 2))
    assert bounds(s["pt"]) == pytest.approx((G.z_pt_lo, G.z_pt_hi, G.pt_d_out / 2))
    rt = segs["reserve_tube"]
    assert bounds(s[rt.names[0]])[0] == pytest.approx(G.base_thickness)
    assert bounds(s[rt.names[-1]])[1] == pytest.approx(G.rt_length)
    for name, a, b in zip(segs["rod_guide"].names, segs["rod_guide"].edges[:-1], segs["rod_guide"].edges[1:]):
        lo, hi, r = bounds(s[name])
        assert (lo, hi) == pytest.approx((a, b))
        assert r == pytest.approx(G.pt_d_in / 2 if b <= G.z_pt_hi + 1e-12 else G.rt_d_in / 2)
        assert s[name].metadata["r_inner_m"] == pytest.approx(G.rod_d / 2)


@settings(max_examples=15, deadline=None)
@given(x=st.floats(-0.09, 0.09), sections=st.integers(3, 40), n_rod=st.integers(1, 9))
def test_any_position_and_resolution(x, sections, n_rod):
    segs = segments(rod=n_rod)
    solids = damper_solids(G, segs, x=x, sections=sections)
    err = cross_check(G, segs, solids)
    for name, mesh in solids.items():
        assert mesh.is_watertight, name
        within_polygon_error(err[name]["volume"], polygon_area_ratio(sections))


@pytest.mark.parametrize("x", [-0.08, 0.0, 0.07])
def test_fluids_have_the_chamber_volumes(x):
    k = G.kinematics(x)
    f = damper_fluids(G, x=x, sections=24)
    ratio = polygon_area_ratio(24)
    exact = {"rco": G.A_ann * k["L_rco"], "bco": G.A_p * k["L_bco"],
             "reco": G.A_res * (k["z_oil"] - G.base_thickness), "air": k["V_air"]}
    for name, mesh in f.items():
        assert mesh.is_watertight
        assert mesh.volume / exact[name] == pytest.approx(ratio, rel=1e-9), name


def test_clamp_rings():
    rod_top, base = clamping.reference_clamps(rod_length=G.rod_length)
    c = clamp_solids(G, [rod_top, base], x=0.02, sections=16)
    assert set(c) == {"clamp.rod_top", "clamp.base"}
    assert all(m.is_watertight for m in c.values())
    lo, hi, _ = bounds(c["clamp.rod_top"])
    assert (lo + hi) / 2 == pytest.approx(G.z_rod0_mid + 0.02 + rod_top.position)
    assert hi - lo == pytest.approx(rod_top.contact_length)
    assert bounds(c["clamp.base"])[1] == pytest.approx(0.0)


def test_bad_arguments_are_refused():
    segs = segments()
    with pytest.raises(ValueError, match="sections"):
        damper_solids(G, segs, sections=2)
    with pytest.raises(ValueError, match="stroke"):
        damper_solids(G, segs, x=0.5)
    with pytest.raises(KeyError, match="not a solid"):
        solid_materials(G, ["rco"])
