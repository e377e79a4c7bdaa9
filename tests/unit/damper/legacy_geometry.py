"""The pre-layout twin-tube (the test oracle only): a twin-tube damper described by its dimensions.

Moved here from ``geometry/twintube.py``: the package builds every damper from a layout
(``fvthermal/data/layouts/twintube.toml``); this hand-written geometry is the independent oracle the
reproduction tests compare it with, to the bit (test_layout_reproduction.py).

Frames (docs/model.md §3)
    *Body frame* ``z`` [m]: along the damper axis, upward, from the outer
    bottom of the reserve tube's base. The reserve tube, pressure tube, base
    valve and rod guide are fixed in it. *Rod frame* ``s`` [m]: along the rod
    from its lower end (the piston's top face). The rod's lower end sits at
    ``z = z_rod0_mid + x`` where ``x`` is the rod extension (positive in
    rebound, docs/model.md §1), so the chambers follow x(t):
    ``L_rco = L_rco,0 - x``, ``L_bco = L_bco,0 + x``,
    ``z_oil = z_oil,0 - A_r x / A_res``, ``L_air = L_air,0 + A_r x / A_res``.

Layout (bottom to top): the reserve tube's base (``rt1``, thickness
``base_thickness``); the pressure tube standing on it; the base valve inside
the pressure tube's bottom; the bump chamber; the piston with its PTFE band;
the rebound chamber around the rod; the rod guide, whose *spigot* (``g1``)
sits in the pressure tube's top and whose *flange* (``g2``) fills the reserve
tube's bore from the pressure tube's top to the reserve tube's top (the
paper's hypothesis: the top of the damper is represented by the guide alone);
the reserve chamber between the tubes: oil below ``z_oil``, gas above, up to
the flange.

Every wetted or contact area follows these lengths: an axial segment of a
part exchanges heat with each *zone* (a body-frame interval that may move with
x) in proportion to their overlap (:func:`overlap`). That is what makes
subdivision consistent: the 17-volume case is the coarsest member.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from geometry.materials import MATERIALS, Material
from geometry.subdivision import GeometryError, Segments, Subdivision, parse_subdivision

__all__ = ["TwinTubeGeometry", "overlap", "PARTS", "Segments"]

#: The segmented axial parts and their baseline segment counts (docs/model.md §2).
PARTS = {"rod": 3, "pressure_tube": 1, "reserve_tube": 3, "rod_guide": 2}


def overlap(a_lo, a_hi, b_lo, b_hi):
    """Length [m] of the intersection of intervals [a_lo, a_hi] and [b_lo, b_hi] (broadcasting)."""
    return np.maximum(np.minimum(a_hi, b_hi) - np.maximum(a_lo, b_lo), 0.0)


def _pos(owner, name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
        raise GeometryError(f"{owner}.{name} = {v!r}, allowed: a finite number > 0 [m]")
    return float(v)


@dataclass(frozen=True)
class TwinTubeGeometry:
    """Dimensions [m] and materials of a twin-tube damper, validated on construction.

    The defaults are the reference damper of ``docs/data.md`` §4.2 (all
    tagged [A], assumed, except where noted there): a mid-size-car MacPherson
    strut, rod Ø22, pressure tube 32/35, reserve tube 46/51.
    """

    rod_d: float = 0.022
    rod_length: float = 0.400
    rod_exposed_mid_stroke: float = 0.150
    pt_d_in: float = 0.032
    pt_d_out: float = 0.035
    pt_length: float = 0.330
    rt_d_in: float = 0.046
    rt_d_out: float = 0.051
    rt_length: float = 0.380
    base_thickness: float = 0.003
    piston_height: float = 0.014
    band_thickness: float = 0.0004
    guide_spigot_length: float = 0.015
    base_valve_height: float = 0.015
    stroke: float = 0.180
    reserve_oil_level_mid: float = 0.200
    rod_material: Material = field(default_factory=lambda: MATERIALS["C45"])
    tube_material: Material = field(default_factory=lambda: MATERIALS["AISI1010"])
    piston_material: Material = field(default_factory=lambda: MATERIALS["sintered_Fe"])
    band_material: Material = field(default_factory=lambda: MATERIALS["PTFE"])
    guide_material: Material = field(default_factory=lambda: MATERIALS["sintered_Fe"])
    base_valve_material: Material = field(default_factory=lambda: MATERIALS["sintered_Fe"])

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, Material):
                continue
            _pos("geometry", f.name, v)
        g = self
        if not g.rod_d < g.pt_d_in:
            raise GeometryError(f"geometry.rod_d = {g.rod_d} is not smaller than the pressure tube bore pt_d_in = {g.pt_d_in}")
        if not g.pt_d_in < g.pt_d_out:
            raise GeometryError(f"geometry.pt_d_out = {g.pt_d_out} must exceed pt_d_in = {g.pt_d_in}")
        if not g.pt_d_out < g.rt_d_in:
            raise GeometryError(f"geometry.pt_d_out = {g.pt_d_out} is not smaller than the reserve tube bore rt_d_in = {g.rt_d_in}")
        if not g.rt_d_in < g.rt_d_out:
            raise GeometryError(f"geometry.rt_d_out = {g.rt_d_out} must exceed rt_d_in = {g.rt_d_in}")
        if not 2 * g.band_thickness < g.pt_d_in - g.rod_d:
            raise GeometryError(f"geometry.band_thickness = {g.band_thickness} leaves no piston between rod and band")
        if not g.z_g2_lo < g.rt_length:
            raise GeometryError(
                f"geometry.rt_length = {g.rt_length} leaves no room for the guide flange above the pressure tube "
                f"(base_thickness + pt_length = {g.z_g2_lo}); allowed: rt_length > {g.z_g2_lo}"
            )
        if not g.guide_spigot_length < g.pt_length:
            raise GeometryError(f"geometry.guide_spigot_length = {g.guide_spigot_length}, allowed: < pt_length = {g.pt_length}")
        if not g.rod_exposed_mid_stroke < g.rod_length:
            raise GeometryError(f"geometry.rod_exposed_mid_stroke = {g.rod_exposed_mid_stroke}, allowed: < rod_length = {g.rod_length}")
        half = g.stroke / 2
        if g.L_rco0 - half <= 0:
            raise GeometryError(
                f"geometry.stroke = {g.stroke} drives the piston into the rod guide: rebound chamber length at "
                f"mid-stroke {g.L_rco0:.4g} m, allowed: stroke < {2 * g.L_rco0:.4g} m"
            )
        if g.L_bco0 - half <= 0:
            raise GeometryError(
                f"geometry.stroke = {g.stroke} drives the piston into the base valve: bump chamber length at "
                f"mid-stroke {g.L_bco0:.4g} m, allowed: stroke < {2 * g.L_bco0:.4g} m"
            )
        if g.rod_exposed_mid_stroke - half <= 0:
            raise GeometryError(f"geometry.stroke = {g.stroke} pulls the whole rod in: allowed stroke < {2 * g.rod_exposed_mid_stroke}")
        swing = g.A_r * half / g.A_res
        if g.L_air0 - swing <= 0:
            raise GeometryError(
                f"geometry.reserve_oil_level_mid = {g.reserve_oil_level_mid} leaves no gas at full compression: "
                f"allowed: < {g.pt_length - swing:.4g} m"
            )
        if g.reserve_oil_level_mid - swing <= 0:
            raise GeometryError(
                f"geometry.reserve_oil_level_mid = {g.reserve_oil_level_mid} uncovers the base at full extension: "
                f"allowed: > {swing:.4g} m"
            )

    # ------------------------------------------------------------ areas [m^2]
    @property
    def A_p(self):
        return math.pi * self.pt_d_in**2 / 4

    @property
    def A_r(self):
        return math.pi * self.rod_d**2 / 4

    @property
    def A_ann(self):
        return self.A_p - self.A_r

    @property
    def A_int(self):
        return math.pi * self.rt_d_in**2 / 4

    @property
    def A_ext(self):
        return math.pi * self.pt_d_out**2 / 4

    @property
    def A_res(self):
        return self.A_int - self.A_ext

    # ------------------------------------------------------------ fixed positions (body frame)
    @property
    def z_pt_lo(self):
        return self.base_thickness

    @property
    def z_pt_hi(self):
        return self.base_thickness + self.pt_length

    @property
    def z_g2_lo(self):
        return self.z_pt_hi

    @property
    def z_g1_lo(self):
        return self.z_pt_hi - self.guide_spigot_length

    @property
    def z_bv_hi(self):
        return self.base_thickness + self.base_valve_height

    @property
    def z_rod0_mid(self):
        """Body position of the rod's lower end (the piston top) at mid-stroke."""
        return self.rt_length - (self.rod_length - self.rod_exposed_mid_stroke)

    @property
    def L_rco0(self):
        return self.z_g1_lo - self.z_rod0_mid

    @property
    def L_bco0(self):
        return self.z_rod0_mid - self.piston_height - self.z_bv_hi

    @property
    def z_oil0(self):
        return self.base_thickness + self.reserve_oil_level_mid

    @property
    def L_air0(self):
        return self.z_pt_hi - self.z_oil0

    @property
    def L_g2(self):
        return self.rt_length - self.z_g2_lo

    def stroke_range(self):
        return (-self.stroke / 2, self.stroke / 2)

    # ------------------------------------------------------------ kinematics (vectorised in x)
    def kinematics(self, x, v=None) -> dict:
        """Moving lengths at extension ``x`` [m] (and their rates at velocity ``v`` [m/s]).

        Keys: ``L_rco``, ``L_bco``, ``z_oil``, ``L_air``, ``z_rod0`` (rod lower
        end), ``z_piston`` (piston bottom), ``V_air`` [m³]; with ``v``:
        ``dL_rco``, ``dL_bco``, ``dz_oil``, ``dV_air``.
        """
        x = np.asarray(x, dtype=float)
        k = {
            "L_rco": self.L_rco0 - x,
            "L_bco": self.L_bco0 + x,
            "z_oil": self.z_oil0 - self.A_r * x / self.A_res,
            "L_air": self.L_air0 + self.A_r * x / self.A_res,
            "z_rod0": self.z_rod0_mid + x,
            "z_piston": self.z_rod0_mid - self.piston_height + x,
        }
        k["V_air"] = self.A_res * k["L_air"]
        if v is not None:
            v = np.asarray(v, dtype=float)
            k.update(dL_rco=-v, dL_bco=v, dz_oil=-self.A_r * v / self.A_res, dV_air=self.A_r * v)
        return k

    def check_wave(self, x_min: float, x_max: float, field: str = "test wave") -> None:
        """Refuse a displacement range beyond the geometric stroke (docs/model.md §3)."""
        lo, hi = self.stroke_range()
        if x_min < lo - 1e-12 or x_max > hi + 1e-12:
            raise GeometryError(f"{field}: x reaches [{x_min:.4g}, {x_max:.4g}] m, allowed within the stroke [{lo:.4g}, {hi:.4g}] m")

    # ------------------------------------------------------------ oil volumes at mid-stroke [m^3]
    def oil_volumes_mid(self) -> dict:
        return {
            "rco": self.A_ann * self.L_rco0,
            "bco": self.A_p * self.L_bco0,
            "reco": self.A_res * self.reserve_oil_level_mid,
        }

    # ------------------------------------------------------------ parts and segments
    def part_extent(self, part: str) -> tuple:
        """Extent of a segmented part in its own frame (rod: rod frame; others: body frame)."""
        if part == "rod":
            return (0.0, self.rod_length)
        if part == "pressure_tube":
            return (self.z_pt_lo, self.z_pt_hi)
        if part == "reserve_tube":
            return (self.base_thickness, self.rt_length)
        if part == "rod_guide":
            return (self.z_g1_lo, self.rt_length)
        raise GeometryError(f"unknown part {part!r}; parts: {', '.join(PARTS)}")

    def natural_breakpoints(self, part: str) -> tuple:
        """Where the baseline splits the part (docs/model.md §2): kept by every subdivision level."""
        if part == "reserve_tube":
            return (self.z_oil0, self.z_pt_hi)  # rt2|rt3 at the mean oil level (choice), rt3|rt4 at the guide
        if part == "rod_guide":
            return (self.z_pt_hi,)  # spigot g1 | flange g2
        return ()

    def segments(self, part: str, subdivision: Subdivision | int | None = None) -> Segments:
        """Segment edges and names of ``part``; names keep the baseline's (r1.., pt, rt2.., g1..)."""
        sub = parse_subdivision(PARTS[part] if subdivision is None else subdivision, field=f"subdivision.{part}")
        lo, hi = self.part_extent(part)
        edges = sub.edges(lo, hi, self.natural_breakpoints(part), field=f"subdivision.{part}")
        n = len(edges) - 1
        if part == "rod":
            names = tuple(f"r{i + 1}" for i in range(n))
        elif part == "pressure_tube":
            names = ("pt",) if n == 1 else tuple(f"pt{i + 1}" for i in range(n))
        elif part == "reserve_tube":
            names = tuple(f"rt{i + 2}" for i in range(n))
        else:
            names = tuple(f"g{i + 1}" for i in range(n))
        return Segments(part, edges, names)

    def with_(self, **changes) -> "TwinTubeGeometry":
        """A validated copy with ``changes``."""
        return replace(self, **changes)

    # ------------------------------------------------------------ radii of parts for conduction
    def guide_outer_radius(self, z_mid):
        """Outer radius [m] of the guide at body position(s) z (spigot below the pressure-tube top, flange above)."""
        return np.where(np.asarray(z_mid) < self.z_pt_hi, self.pt_d_in / 2, self.rt_d_in / 2)

    def masses(self, segs: dict) -> dict:
        """Mass [kg] of every solid volume given the segments of each part."""
        g = self
        ring = lambda d_o, d_i: math.pi * (d_o**2 - d_i**2) / 4  # noqa: E731
        out = {}
        for name, L in zip(segs["rod"].names, segs["rod"].lengths):
            out[name] = g.rod_material.rho * g.A_r * L
        for name, L in zip(segs["pressure_tube"].names, segs["pressure_tube"].lengths):
            out[name] = g.tube_material.rho * ring(g.pt_d_out, g.pt_d_in) * L
        out["rt1"] = g.tube_material.rho * math.pi * g.rt_d_out**2 / 4 * g.base_thickness
        for name, L in zip(segs["reserve_tube"].names, segs["reserve_tube"].lengths):
            out[name] = g.tube_material.rho * ring(g.rt_d_out, g.rt_d_in) * L
        gs = segs["rod_guide"]
        for name, a, b in zip(gs.names, gs.edges[:-1], gs.edges[1:]):
            d_o = 2 * float(g.guide_outer_radius(0.5 * (a + b)))
            out[name] = g.guide_material.rho * ring(d_o, g.rod_d) * (b - a)
        d_p = g.pt_d_in - 2 * g.band_thickness
        out["p"] = g.piston_material.rho * ring(d_p, 0.0) * g.piston_height
        out["ptfe"] = g.band_material.rho * ring(g.pt_d_in, d_p) * g.piston_height
        out["bv"] = g.base_valve_material.rho * g.A_p * g.base_valve_height
        return out
