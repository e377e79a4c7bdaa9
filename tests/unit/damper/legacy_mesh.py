"""Triangle-mesh solids of the pre-layout twin-tube (trimesh), for cross-checks (moved from ``geometry/mesh.py``;
ParaView output meshes any layout, :func:`fvthermal.vtk.layout_meshes`).

Every solid volume of the thermal model becomes one closed (watertight)
prism: an annular cylinder for the tube and guide segments and the PTFE band,
a solid cylinder for the rod segments, the piston, the base valve and the
reserve tube's base. The axis is ``z``, in the body frame of
:mod:`legacy_geometry` [m] (upward from the outer bottom of the reserve
tube's base); the rod and the piston are placed at rod extension ``x`` [m]
(``x = 0``: mid-stroke). Circles are regular ``sections``-gons *inscribed* in
the true circle, so a mesh's cross-section is smaller than the formula's by
the factor :func:`polygon_area_ratio` and its lateral area by
:func:`polygon_perimeter_ratio`; :func:`cross_check` reports both.

:func:`damper_fluids` meshes the oil chambers and the gas at the same ``x``,
:func:`clamp_solids` draws simple rings (or a plate) for the clamps of
:mod:`clamping`. Every mesh carries ``metadata`` with its volume name, kind
and dimensions [m].

This module imports numpy, trimesh and :mod:`geometry` only.

>>> from legacy_geometry import TwinTubeGeometry
>>> g = TwinTubeGeometry()
>>> segs = {p: g.segments(p) for p in ("rod", "pressure_tube", "reserve_tube", "rod_guide")}
>>> solids = damper_solids(g, segs, sections=16)
>>> sorted(solids)[:5]
['bv', 'g1', 'g2', 'p', 'pt']
>>> all(m.is_watertight for m in solids.values())
True
>>> err = cross_check(g, segs, solids)
>>> bool(abs(err["rt2"]["volume"] - (polygon_area_ratio(16) - 1)) < 1e-9)
True
"""

from __future__ import annotations

import math
import re

import numpy as np
import trimesh

from legacy_geometry import TwinTubeGeometry

__all__ = [
    "damper_solids",
    "damper_fluids",
    "clamp_solids",
    "cross_check",
    "solid_materials",
    "polygon_area_ratio",
    "polygon_perimeter_ratio",
    "outer_lateral_area",
]

_MIN_SECTIONS = 3


def polygon_area_ratio(sections: int) -> float:
    """Area of a regular ``sections``-gon inscribed in a circle over the circle's area [-].

    ``n / (2 pi) sin(2 pi / n)``; it tends to 1 as ``n`` grows.

    >>> round(polygon_area_ratio(4), 12)
    0.636619772368
    """
    n = int(sections)
    return n / (2 * math.pi) * math.sin(2 * math.pi / n)


def polygon_perimeter_ratio(sections: int) -> float:
    """Perimeter of a regular ``sections``-gon inscribed in a circle over the circle's circumference [-].

    ``n / pi sin(pi / n)``.

    >>> round(polygon_perimeter_ratio(6), 12)
    0.954929658551
    """
    n = int(sections)
    return n / math.pi * math.sin(math.pi / n)


def _check_sections(sections) -> int:
    if isinstance(sections, bool) or not isinstance(sections, (int, np.integer)) or sections < _MIN_SECTIONS:
        raise ValueError(f"sections = {sections!r}, allowed: an integer >= {_MIN_SECTIONS}")
    return int(sections)


def _prism(name: str, kind: str, r_in: float, r_out: float, z_lo: float, z_hi: float, sections: int) -> trimesh.Trimesh:
    """A closed prism about the z axis: solid cylinder if ``r_in == 0``, else an annulus [m]."""
    if not (z_hi > z_lo and r_out > r_in >= 0.0):
        raise ValueError(f"{name}: empty solid (r {r_in}..{r_out} m, z {z_lo}..{z_hi} m)")
    seg = [[0.0, 0.0, float(z_lo)], [0.0, 0.0, float(z_hi)]]
    if r_in > 0.0:
        mesh = trimesh.creation.annulus(r_min=float(r_in), r_max=float(r_out), sections=sections, segment=seg)
    else:
        mesh = trimesh.creation.cylinder(radius=float(r_out), sections=sections, segment=seg)
    mesh.metadata.update(volume=name, kind=kind, r_inner_m=float(r_in), r_outer_m=float(r_out),
                         z_lo_m=float(z_lo), z_hi_m=float(z_hi), sections=sections)
    return mesh


def damper_solids(geom: TwinTubeGeometry, segments: dict, x: float = 0.0, sections: int = 64) -> dict:
    """One watertight solid per solid volume of the damper, in the body frame [m].

    Parameters
    ----------
    geom : TwinTubeGeometry
        Dimensions [m].
    segments : dict
        Part name -> :class:`~geometry.twintube.Segments` for the parts
        ``rod`` (rod frame ``s``), ``pressure_tube``, ``reserve_tube`` (lateral
        segments; the base ``rt1`` is added here) and ``rod_guide`` (body
        frame ``z``), as a model's ``segments``.
    x : float, optional
        Rod extension [m] (positive in rebound, 0 at mid-stroke) placing the
        rod, the piston and its band; the other parts are fixed.
    sections : int, optional
        Number of sides of the polygons approximating the circles (>= 3).

    Returns
    -------
    dict of str -> trimesh.Trimesh
        In the order: pressure tube ``pt*``, ``p``, ``ptfe``, ``bv``, guide
        ``g*``, ``rt1``, reserve tube ``rt2..``, rod ``r1..``. The rod segment
        ``s in [a, b]`` spans ``z = z_rod0_mid + x + [a, b]``; the piston
        (diameter ``pt_d_in - 2 band_thickness``) and its band fill
        ``z_rod0_mid + x - piston_height .. z_rod0_mid + x``; the base valve
        (the pressure tube's bore) ``base_thickness .. z_bv_hi``; a guide
        segment has the rod's radius inside and the pressure tube's bore
        outside below ``z_pt_hi`` (spigot), the reserve tube's bore above
        (flange).
    """
    n = _check_sections(sections)
    g = geom
    x = float(x)
    lo_x, hi_x = g.stroke_range()
    if not (lo_x - 1e-12 <= x <= hi_x + 1e-12):
        raise ValueError(f"x = {x!r} m, allowed within the stroke [{lo_x:.4g}, {hi_x:.4g}] m")
    out: dict = {}
    pt = segments["pressure_tube"]
    for name, a, b in zip(pt.names, pt.edges[:-1], pt.edges[1:]):
        out[name] = _prism(name, "tube", g.pt_d_in / 2, g.pt_d_out / 2, a, b, n)
    z0 = g.z_rod0_mid + x
    d_p = g.pt_d_in - 2 * g.band_thickness
    out["p"] = _prism("p", "piston", 0.0, d_p / 2, z0 - g.piston_height, z0, n)
    out["ptfe"] = _prism("ptfe", "band", d_p / 2, g.pt_d_in / 2, z0 - g.piston_height, z0, n)
    out["bv"] = _prism("bv", "base_valve", 0.0, g.pt_d_in / 2, g.base_thickness, g.z_bv_hi, n)
    gs = segments["rod_guide"]
    for name, a, b in zip(gs.names, gs.edges[:-1], gs.edges[1:]):
        r_o = float(g.guide_outer_radius(0.5 * (a + b)))
        out[name] = _prism(name, "guide", g.rod_d / 2, r_o, a, b, n)
    out["rt1"] = _prism("rt1", "base", 0.0, g.rt_d_out / 2, 0.0, g.base_thickness, n)
    rt = segments["reserve_tube"]
    for name, a, b in zip(rt.names, rt.edges[:-1], rt.edges[1:]):
        out[name] = _prism(name, "tube", g.rt_d_in / 2, g.rt_d_out / 2, a, b, n)
    rod = segments["rod"]
    for name, a, b in zip(rod.names, rod.edges[:-1], rod.edges[1:]):
        out[name] = _prism(name, "rod", 0.0, g.rod_d / 2, z0 + a, z0 + b, n)
    return out


def damper_fluids(geom: TwinTubeGeometry, x: float = 0.0, sections: int = 64) -> dict:
    """The oil chambers ``rco``, ``bco``, ``reco`` and the gas ``air`` at rod extension ``x`` [m] as solids.

    ``rco``: annulus between the rod and the pressure tube's bore from the rod's
    lower end to the guide's spigot; ``bco``: the bore from the base valve to
    the piston; ``reco``: annulus between the tubes from the base to the oil
    level ``z_oil(x)``; ``air``: the same annulus from ``z_oil(x)`` to the
    pressure tube's top. Body frame [m]; their volumes are the model's
    chamber volumes at ``x`` (times :func:`polygon_area_ratio`).
    """
    n = _check_sections(sections)
    g = geom
    k = g.kinematics(float(x))
    z0, zp, zo = float(k["z_rod0"]), float(k["z_piston"]), float(k["z_oil"])
    return {
        "rco": _prism("rco", "liquid", g.rod_d / 2, g.pt_d_in / 2, z0, g.z_g1_lo, n),
        "bco": _prism("bco", "liquid", 0.0, g.pt_d_in / 2, g.z_bv_hi, zp, n),
        "reco": _prism("reco", "liquid", g.pt_d_out / 2, g.rt_d_in / 2, g.base_thickness, zo, n),
        "air": _prism("air", "gas", g.pt_d_out / 2, g.rt_d_in / 2, zo, g.z_pt_hi, n),
    }


def clamp_solids(geom: TwinTubeGeometry, clamps, x: float = 0.0, sections: int = 64, thickness: float = 0.005) -> dict:
    """Simple pictures of clamps: a ring of radial ``thickness`` [m] over each axial contact, a plate under the base.

    Parameters
    ----------
    geom : TwinTubeGeometry
    clamps : iterable
        Objects with ``name``, ``target`` (``"rod"``, ``"reserve_tube"`` or
        ``"base"``), ``position`` and ``contact_length`` [m] (as
        :class:`clamping.Clamp`; ``position`` in the rod frame for the rod, the
        body frame for the reserve tube).
    x : float, optional
        Rod extension [m] placing rod clamps.
    sections : int, optional
    thickness : float, optional
        Radial thickness of a ring, and the plate's thickness [m].

    Returns
    -------
    dict of str -> trimesh.Trimesh
        Keyed ``clamp.<name>``; geometry only (a clamp is not a volume of the
        damper: its fixture node and machine side are lumped).
    """
    n = _check_sections(sections)
    g = geom
    out = {}
    for c in clamps:
        key = f"clamp.{c.name}"
        if c.target == "base":
            out[key] = _prism(key, "clamp", 0.0, g.rt_d_out / 2, -thickness, 0.0, n)
            continue
        if c.target == "rod":
            r, z_c = g.rod_d / 2, g.z_rod0_mid + float(x) + float(c.position)
        elif c.target == "reserve_tube":
            r, z_c = g.rt_d_out / 2, float(c.position)
        else:
            raise ValueError(f"clamp {c.name!r}: target {c.target!r}, allowed: 'rod', 'reserve_tube', 'base'")
        half = float(c.contact_length) / 2
        out[key] = _prism(key, "clamp", r, r + thickness, z_c - half, z_c + half, n)
    return out


def solid_materials(geom: TwinTubeGeometry, names) -> dict:
    """Volume name -> :class:`~geometry.materials.Material` of the damper's solid volumes ``names``."""
    g = geom
    out = {}
    for name in names:
        if name == "p":
            out[name] = g.piston_material
        elif name == "ptfe":
            out[name] = g.band_material
        elif name == "bv":
            out[name] = g.base_valve_material
        elif re.fullmatch(r"pt\d*|rt\d+", name):
            out[name] = g.tube_material
        elif re.fullmatch(r"g\d+", name):
            out[name] = g.guide_material
        elif re.fullmatch(r"r\d+", name):
            out[name] = g.rod_material
        else:
            raise KeyError(f"{name!r} is not a solid volume of the damper")
    return out


def outer_lateral_area(mesh: trimesh.Trimesh) -> float:
    """Area [m²] of a prism's outer lateral faces.

    A lateral face has a horizontal normal (axial component below 1e-9); it is
    on the outer surface if its normal points away from the axis (the inner
    surface of an annulus faces the axis).
    """
    normals = mesh.face_normals
    centres = mesh.triangles_center
    outward = np.einsum("ij,ij->i", normals[:, :2], centres[:, :2]) > 0
    sel = (np.abs(normals[:, 2]) < 1e-9) & outward
    return float(mesh.area_faces[sel].sum())


def cross_check(geom: TwinTubeGeometry, segments: dict, solids: dict) -> dict:
    """Relative differences between the meshes and the model's formulas.

    For each solid volume: ``volume`` = (mesh volume - mass/rho) / (mass/rho),
    with the mass of :meth:`TwinTubeGeometry.masses` and the volume's material
    density, and ``outer_area`` = (mesh outer lateral area - pi D_o L) / (pi D_o L).
    ``expected_volume`` and ``expected_outer_area`` are the inscribed polygon's
    errors (``polygon_area_ratio(n) - 1``, ``polygon_perimeter_ratio(n) - 1``)
    that a correct mesh reproduces to round-off. All values dimensionless.
    """
    masses = geom.masses(segments)
    mats = solid_materials(geom, solids)
    out = {}
    for name, mesh in solids.items():
        md = mesh.metadata
        V_formula = float(masses[name]) / mats[name].rho
        L = float(md["z_hi_m"] - md["z_lo_m"])
        A_formula = math.pi * 2 * md["r_outer_m"] * L
        n = md["sections"]
        out[name] = {
            "volume": (float(mesh.volume) - V_formula) / V_formula,
            "outer_area": (outer_lateral_area(mesh) - A_formula) / A_formula,
            "expected_volume": polygon_area_ratio(n) - 1.0,
            "expected_outer_area": polygon_perimeter_ratio(n) - 1.0,
        }
    return out
