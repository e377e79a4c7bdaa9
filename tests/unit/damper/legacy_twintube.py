"""The pre-layout twin-tube builder, frozen as the oracle of the layout compiler (tests only).

This is fvthermal/damper/builder.py as it was before the layouts redesign (issue 10): the
twin-tube hard-wired in code. ``tests/unit/damper/test_layout_reproduction.py`` checks that
the generic compiler with ``twintube.toml`` reproduces it to 1e-9 K. Not used by the package.

Original docstring: the damper network builder: volumes, heat paths by zone overlap, streams, power and clamps.

Used by :func:`fvthermal.damper.model.build_model`; see that module for the
physics overview. All time- and temperature-dependent coefficients come from
one vectorised signal function (:meth:`_Builder._signal`), evaluated once per
step, or once per period with time vectorised for the averaged solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import clamping
import correlations as cr
import geometry as geo
import legacy_geometry as lg

from fvthermal.errors import ConfigError
from fvthermal.network import (
    Advection,
    Boundary,
    Conduction,
    Convection,
    Gas,
    Liquid,
    Network,
    Radiation,
    SignalGroup,
    Solid,
    Source,
)
from fvthermal.damper.heat import ConvectionClasses

__all__ = ["build_legacy_network"]

CHAMBERS = ("rco", "bco", "reco")
_BIG = 1e3  # [m] upper end of the ambient zone above the reserve tube

# zone ids of the moving-overlap evaluator
Z_RCO, Z_BCO, Z_BAND, Z_RECO, Z_AIR, Z_AMB, Z_FIXED = range(7)


@dataclass
class _Ctx:
    K: int
    x: np.ndarray
    v: np.ndarray
    T: np.ndarray
    kin: dict
    oil_nu: np.ndarray
    oil_k: np.ndarray
    oil_Pr: np.ndarray
    oil_beta: np.ndarray
    T_amb: float
    T_gas: float
    gas_nu: float
    gas_k: float
    gas_Pr: float
    C_int: float
    m_int: float
    C_ext: float
    m_ext: float
    fan: float
    scale: dict
    gap_model: str = "conduction"
    air: tuple | None = None
    correlations: str = "paper"



class _Builder:
    """Builds the network; holds the arrays the damper signal function evaluates."""

    def __init__(self, cfg, G, segs, ex, oil, force, T_amb, T_ini):
        self.cfg, self.G, self.segs, self.ex, self.oil, self.force = cfg, G, segs, ex, oil, force
        self.T_amb, self.T_ini = T_amb, T_ini
        self.net = Network(cfg.get("title", "damper"))
        self.conv = []  # (name, a, b, cls, params, area_spec)
        self.slide = []  # (name, a, b, g_per_length, overlap_id)
        self.rad = []  # (name, a, b, F, area_spec)
        self.ov = []  # moving overlaps: (seg_lo, seg_hi, is_rod, zone, fixed_lo, fixed_hi)
        self.clamps = []
        self.info = {}
        ht = cfg.get("heat_transfer")
        self.Rc = float(ht.get("contact_resistance_m2K_W", 0.0))
        self.radiation = bool(ht.get("radiation", False))
        scale = {"internal": 1.0, "disc": 1.0, "external": 1.0, "free": 1.0, "gas_gap": 1.0}
        for k, v in (ht.get("scale") or {}).items():
            if k not in scale:
                raise ConfigError(f"heat_transfer.scale.{k}: unknown group; allowed: {', '.join(scale)}")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 <= v <= 100):
                raise ConfigError(f"heat_transfer.scale.{k} = {v!r}: allowed 0..100")
            scale[k] = float(v)
        self.scale = scale
        x = np.linspace(G.stroke_range()[0], G.stroke_range()[1], 401)
        self.xs = x
        self.kin_s = G.kinematics(x)
        self._zb = {}
        self._stroke = G.stroke_range()

    # ------------------------------------------------------------ overlap bookkeeping
    def _zone_bounds(self, kin, zone, flo=None, fhi=None):
        G = self.G
        if zone == Z_RCO:
            return kin["z_rod0"], np.full_like(kin["z_rod0"], G.z_g1_lo)
        if zone == Z_BCO:
            return np.full_like(kin["z_piston"], G.z_bv_hi), kin["z_piston"]
        if zone == Z_BAND:
            return kin["z_piston"], kin["z_rod0"]
        if zone == Z_RECO:
            return np.full_like(kin["z_oil"], G.base_thickness), kin["z_oil"]
        if zone == Z_AIR:
            return kin["z_oil"], np.full_like(kin["z_oil"], G.z_pt_hi)
        if zone == Z_AMB:
            return np.full_like(kin["z_oil"], G.rt_length), np.full_like(kin["z_oil"], _BIG)
        return np.full_like(kin["z_oil"], flo), np.full_like(kin["z_oil"], fhi)

    def _linear_zone(self, zone, flo=0.0, fhi=0.0):
        """Zone bounds as linear functions of x: (a0, a1, b0, b1) with lo = a0 + a1 x, hi = b0 + b1 x."""
        key = (zone, flo, fhi)
        z = self._zb.get(key)
        if z is None:
            k = self.G.kinematics(np.array([0.0, 1.0]))
            lo, hi = self._zone_bounds(k, zone, flo, fhi)
            z = self._zb[key] = (float(lo[0]), float(lo[1] - lo[0]), float(hi[0]), float(hi[1] - hi[0]))
        return z

    def _overlap_extrema(self, seg_lo, seg_hi, is_rod, zone, flo=0.0, fhi=0.0):
        """Exact (min, max) of the overlap over the stroke (broadcasting over segments).

        Every end moves linearly with x, so the overlap is piecewise linear in x with kinks where two
        ends meet; its extrema over the stroke are at the stroke's ends or at those kinks.
        """
        a0, a1, b0, b1 = self._linear_zone(zone, flo, fhi)
        o0, o1 = (self.G.z_rod0_mid, 1.0) if is_rod else (0.0, 0.0)
        lo = np.asarray(seg_lo, float) + o0
        hi = np.asarray(seg_hi, float) + o0
        x0, x1 = self.G.stroke_range()
        cands = [np.full_like(lo, x0), np.full_like(lo, x1)]
        for e, (c0, c1) in ((lo, (a0, a1)), (hi, (b0, b1)), (hi, (a0, a1)), (lo, (b0, b1))):
            if o1 != c1:
                cands.append(np.clip((c0 - e) / (o1 - c1), x0, x1))
        X = np.stack(cands)
        ov = np.maximum(np.minimum(hi + o1 * X, b0 + b1 * X) - np.maximum(lo + o1 * X, a0 + a1 * X), 0.0)
        return ov.min(axis=0), ov.max(axis=0)

    def _overlap_max(self, seg_lo, seg_hi, is_rod, zone, flo=0.0, fhi=0.0) -> float:
        """Scalar version of :meth:`_overlap_extrema`'s maximum (plain floats: called once per candidate pair)."""
        a0, a1, b0, b1 = self._linear_zone(zone, flo, fhi)
        o0, o1 = (self.G.z_rod0_mid, 1.0) if is_rod else (0.0, 0.0)
        lo, hi = float(seg_lo) + o0, float(seg_hi) + o0
        x0, x1 = self._stroke
        cands = [x0, x1]
        for e, c0, c1 in ((lo, a0, a1), (hi, b0, b1), (hi, a0, a1), (lo, b0, b1)):
            if o1 != c1:
                cands.append(min(max((c0 - e) / (o1 - c1), x0), x1))
        return max(min(hi + o1 * x, b0 + b1 * x) - max(lo + o1 * x, a0 + a1 * x) for x in cands)

    def _moving(self, seg_lo, seg_hi, is_rod, zone, flo=0.0, fhi=0.0):
        """Register a moving overlap if it can be non-zero over the stroke (exactly); returns its id or None."""
        if self._overlap_max(seg_lo, seg_hi, is_rod, zone, flo, fhi) <= 1e-15:
            return None
        self.ov.append((seg_lo, seg_hi, is_rod, zone, flo, fhi))
        return len(self.ov) - 1

    # ------------------------------------------------------------ path helpers
    def conduction(self, name, a, b, *resistances):
        self.net.add(Conduction.from_resistances(name, a, b, *resistances))

    def add_conv(self, name, a, b, cls, params, perimeter=None, ov=None, area=None):
        self.conv.append((name, a, b, cls, params, perimeter, ov, area))

    def add_rad(self, name, a, b, F, perimeter=None, ov=None, area=None):
        if self.radiation and F > 0:
            self.rad.append((name, a, b, F, perimeter, ov, area))

    # ------------------------------------------------------------ build
    def build(self) -> Network:
        cfg, G, segs, net = self.cfg, self.G, self.segs, self.net
        oil = self.oil
        T0 = self.T_ini
        c0, c1, Tr = oil.specific_heat_linear()
        vols = G.oil_volumes_mid()
        rho0 = float(oil.density(T0, check=False))
        x0 = float(self.ex.x(0.0))
        k0 = G.kinematics(x0)
        V0 = {"rco": G.A_ann * k0["L_rco"], "bco": G.A_p * k0["L_bco"], "reco": G.A_res * (k0["z_oil"] - G.base_thickness)}
        for ch in CHAMBERS:
            net.add(Liquid(ch, mass0=rho0 * float(V0[ch]), c0=c0, c1=c1, T_ref=Tr))
        self.info["oil_volume_m3"] = float(sum(vols.values()))
        gas = cfg.get("gas")
        species = gas.get("species", "N2")
        R = gas.get("R_J_kgK") or (296.8 if species == "N2" else 287.0)
        cv = gas.get("cv_J_kgK") or (743.0 if species == "N2" else 718.0)
        m_gas = gas["fill_pressure_Pa"] * G.A_res * G.L_air0 / (R * gas["fill_temperature_K"])
        self.gas = (species, R, cv, m_gas)
        self.sig_size = 0  # filled after paths are known
        net.add(Gas("air", mass=m_gas, cv=cv, R=R, volume=G.A_res * G.L_air0, volume_rate=0.0))  # signals set in _finish
        mat = {"rod": G.rod_material, "tube": G.tube_material}
        masses = G.masses(segs)
        cp = {}
        for nm in segs["pressure_tube"].names:
            cp[nm] = G.tube_material.cp
        cp.update(p=G.piston_material.cp, ptfe=G.band_material.cp, bv=G.base_valve_material.cp)
        for nm in segs["rod_guide"].names:
            cp[nm] = G.guide_material.cp
        cp["rt1"] = G.tube_material.cp
        for nm in segs["reserve_tube"].names:
            cp[nm] = G.tube_material.cp
        for nm in segs["rod"].names:
            cp[nm] = G.rod_material.cp
        order = [*segs["pressure_tube"].names, "p", "ptfe", "bv", *segs["rod_guide"].names, "rt1",
                 *segs["reserve_tube"].names, *segs["rod"].names]
        for nm in order:
            net.add(Solid.from_mass(nm, masses[nm], cp[nm]))
        net.add(Boundary("amb", self.T_amb))
        del mat
        self._paths_rod()
        self._paths_pressure_tube()
        self._paths_reserve_tube()
        self._paths_guide_piston_bv()
        self._streams_and_power()
        self._clamps()
        self._finish()
        return net

    # ---- rod
    def _paths_rod(self):
        G, net = self.G, self.net
        rs = self.segs["rod"]
        k = G.rod_material.k
        A = G.A_r
        P = math.pi * G.rod_d
        D_h = G.pt_d_in - G.rod_d
        a_ratio = G.rod_d / G.pt_d_in
        floor_in = float(cr.nusselt_laminar_annulus(a_ratio, "inner", check=False))
        gs = self.segs["rod_guide"]
        # which rod segments can meet which zone during the stroke: exact, vectorised over the segments
        elo, ehi = rs.edges[:-1], rs.edges[1:]
        meets = {Z_RCO: self._overlap_extrema(elo, ehi, True, Z_RCO)[1] > 1e-15,
                 Z_AMB: self._overlap_extrema(elo, ehi, True, Z_AMB)[1] > 1e-15}
        for glo, ghi in zip(gs.edges[:-1], gs.edges[1:]):
            meets[(glo, ghi)] = self._overlap_extrema(elo, ehi, True, Z_FIXED, glo, ghi)[1] > 1e-15

        def moving_rod(j, lo, hi, zone, flo=0.0, fhi=0.0):
            if not meets[zone if zone != Z_FIXED else (flo, fhi)][j]:
                return None
            self.ov.append((lo, hi, True, zone, flo, fhi))
            return len(self.ov) - 1

        for j, (nm, lo, hi) in enumerate(zip(rs.names, rs.edges[:-1], rs.edges[1:])):
            if j + 1 < rs.n:
                L1, L2 = hi - lo, rs.edges[j + 2] - hi
                self.conduction(f"{nm}-{rs.names[j + 1]}", nm, rs.names[j + 1], L1 / (2 * k * A), L2 / (2 * k * A), self.Rc / A)
            ov = moving_rod(j, lo, hi, Z_RCO)
            if ov is not None:
                self.add_conv(f"rco-{nm}", "rco", nm, "internal", dict(chamber=0, D=D_h, vfac=1.0, floor=floor_in, L=0.0), P, ov)
            ov = moving_rod(j, lo, hi, Z_AMB)
            if ov is not None:
                self.add_conv(f"{nm}-amb", nm, "amb", "rod_ext", dict(wall=net.index_of(nm), L=G.rod_exposed_mid_stroke, D=G.rod_d), P, ov)
                self.add_rad(f"rad:{nm}-amb", nm, "amb", self.cfg.get("heat_transfer.emissivity_rod", 0.08), P, ov)
            # sliding radial contact with each guide segment: rod centre -> surface 1/(8 pi k l), guide bore -> mean radius
            for gnm, glo, ghi in zip(gs.names, gs.edges[:-1], gs.edges[1:]):
                ov = moving_rod(j, lo, hi, Z_FIXED, glo, ghi)
                if ov is None:
                    continue
                r_o = float(G.guide_outer_radius(0.5 * (glo + ghi)))
                r_i = G.rod_d / 2
                r_m = 0.5 * (r_i + r_o)
                Rl = 1 / (8 * math.pi * k) + math.log(r_m / r_i) / (2 * math.pi * G.guide_material.k) + self.Rc / (2 * math.pi * r_i)
                self.slide.append((f"{nm}-{gnm}", nm, gnm, 1.0 / Rl, ov))
        # r1 - piston: axial through the rod section A_r (docs/model.md §5: the paper uses A_r)
        self.conduction(f"{rs.names[0]}-p", rs.names[0], "p", (rs.edges[1] - rs.edges[0]) / (2 * k * A),
                        G.piston_height / (2 * G.piston_material.k * A), self.Rc / A)

    # ---- pressure tube
    def _paths_pressure_tube(self):
        G, net = self.G, self.net
        ps = self.segs["pressure_tube"]
        k = G.tube_material.k
        A_w = math.pi * (G.pt_d_out**2 - G.pt_d_in**2) / 4
        P_in, P_out = math.pi * G.pt_d_in, math.pi * G.pt_d_out
        D_h_rco = G.pt_d_in - G.rod_d
        floor_out = float(cr.nusselt_laminar_annulus(G.rod_d / G.pt_d_in, "outer", check=False))
        D_h_res = G.rt_d_in - G.pt_d_out
        ratio_res = G.pt_d_out / G.rt_d_in
        fl_res_in = float(cr.nusselt_laminar_annulus(ratio_res, "inner", check=False))
        vres = G.A_r / G.A_res
        r_wi, r_wo = G.pt_d_in / 2, G.pt_d_out / 2
        r_wm = 0.5 * (r_wi + r_wo)
        band_o = G.pt_d_in / 2
        band_m = band_o - G.band_thickness / 2
        rts = self.segs["reserve_tube"]
        gap_D_m = 0.5 * (G.pt_d_out + G.rt_d_in)
        F_gap = float(cr.exchange_factor_concentric_cylinders(self.cfg.get("heat_transfer.emissivity_gap", 0.3),
                                                              self.cfg.get("heat_transfer.emissivity_gap", 0.3),
                                                              G.pt_d_out, G.rt_d_in, check=False))
        for j, (nm, lo, hi) in enumerate(zip(ps.names, ps.edges[:-1], ps.edges[1:])):
            wi = net.index_of(nm)
            if j + 1 < ps.n:
                L1, L2 = hi - lo, ps.edges[j + 2] - hi
                self.conduction(f"{nm}-{ps.names[j + 1]}", nm, ps.names[j + 1], L1 / (2 * k * A_w), L2 / (2 * k * A_w), self.Rc / A_w)
            for zone, ch, ci in ((Z_RCO, "rco", 0), (Z_BCO, "bco", 1)):
                ov = self._moving(lo, hi, False, zone)
                if ov is not None:
                    if ch == "rco":
                        prm = dict(chamber=0, D=D_h_rco, vfac=1.0, floor=floor_out, L=0.0)
                    else:
                        prm = dict(chamber=1, D=G.pt_d_in, vfac=1.0, floor=cr.nusselt_laminar_tube_constant_wall_temperature(), L=0.0)
                    self.add_conv(f"{ch}-{nm}", ch, nm, "internal", prm, P_in, ov)
            ov = self._moving(lo, hi, False, Z_RECO)
            if ov is not None:
                self.add_conv(f"reco-{nm}", "reco", nm, "internal", dict(chamber=2, D=D_h_res, vfac=vres, floor=fl_res_in, L=0.0), P_out, ov)
            ov = self._moving(lo, hi, False, Z_AIR)
            if ov is not None:
                self.add_conv(f"air-{nm}", "air", nm, "gap", dict(wall=wi, Lc=(G.rt_d_in - G.pt_d_out) / 2, D_i=G.pt_d_out, D_o=G.rt_d_in,
                                                                   D=G.pt_d_out, lnr=math.log(gap_D_m / G.pt_d_out)), P_out, ov)
                # radiation across the gas gap to each reserve-tube segment facing it
                for rnm, rlo, rhi in zip(rts.names, rts.edges[:-1], rts.edges[1:]):
                    lo2, hi2 = max(lo, rlo), min(hi, rhi)
                    if hi2 > lo2:
                        ov2 = self._moving(lo2, hi2, False, Z_AIR)
                        if ov2 is not None:
                            self.add_rad(f"rad:{nm}-{rnm}", nm, rnm, F_gap, P_out, ov2)
            # PTFE band sliding on the bore
            ov = self._moving(lo, hi, False, Z_BAND)
            if ov is not None:
                Rl = math.log(r_wm / r_wi) / (2 * math.pi * k) + math.log(band_o / band_m) / (2 * math.pi * G.band_material.k) \
                    + self.Rc / (2 * math.pi * band_o)
                self.slide.append((f"ptfe-{nm}", "ptfe", nm, 1.0 / Rl, ov))
            # fixed radial contacts: base valve, guide spigot
            l_bv = float(lg.overlap(lo, hi, G.z_pt_lo, G.z_bv_hi))
            if l_bv > 0:
                R = (math.log(r_wm / r_wi) / (2 * math.pi * k) + 1 / (8 * math.pi * G.base_valve_material.k)
                     + self.Rc / (2 * math.pi * r_wi)) / l_bv
                self.conduction(f"bv-{nm}", "bv", nm, R)
            self._guide_contacts(nm, lo, hi, lo_limit=-np.inf, r_wi=r_wi, r_wm=r_wm, k=k)

    def _guide_contacts(self, nm, lo, hi, lo_limit, r_wi, r_wm, k):
        """Radial contact of tube segment ``nm`` ([lo, hi], bore radius r_wi, mean radius r_wm, conductivity k)
        with every guide segment it overlaps above ``lo_limit``: wall half to the bore, guide bore-to-mean, R''_c."""
        G, gl = self.G, self.segs["rod_guide"]
        r_gm = 0.5 * (G.rod_d / 2 + r_wi)
        for gnm, glo, ghi in zip(gl.names, gl.edges[:-1], gl.edges[1:]):
            l = float(lg.overlap(lo, hi, max(glo, lo_limit), ghi))
            if l > 0:
                R = (math.log(r_wm / r_wi) / (2 * math.pi * k) + math.log(r_wi / r_gm) / (2 * math.pi * G.guide_material.k)
                     + self.Rc / (2 * math.pi * r_wi)) / l
                self.conduction(f"{gnm}-{nm}", gnm, nm, R)

    # ---- reserve tube
    def _paths_reserve_tube(self):
        G, net = self.G, self.net
        rts = self.segs["reserve_tube"]
        k = G.tube_material.k
        A_w = math.pi * (G.rt_d_out**2 - G.rt_d_in**2) / 4
        P_in, P_out = math.pi * G.rt_d_in, math.pi * G.rt_d_out
        D_h_res = G.rt_d_in - G.pt_d_out
        fl_res_out = float(cr.nusselt_laminar_annulus(G.pt_d_out / G.rt_d_in, "outer", check=False))
        vres = G.A_r / G.A_res
        r_wi, r_wo = G.rt_d_in / 2, G.rt_d_out / 2
        r_wm = 0.5 * (r_wi + r_wo)
        gap_D_m = 0.5 * (G.pt_d_out + G.rt_d_in)
        eps = self.cfg.get("heat_transfer.emissivity_reserve_tube", 0.9)
        # base rt1 to the first lateral segment: disc mean -> rim 1/(8 pi k t) + half of the first segment
        first = rts.names[0]
        self.conduction(f"rt1-{first}", "rt1", first, 1 / (8 * math.pi * k * G.base_thickness),
                        (rts.edges[1] - rts.edges[0]) / (2 * k * A_w), self.Rc / A_w)
        for j, (nm, lo, hi) in enumerate(zip(rts.names, rts.edges[:-1], rts.edges[1:])):
            wi = net.index_of(nm)
            if j + 1 < rts.n:
                L1, L2 = hi - lo, rts.edges[j + 2] - hi
                self.conduction(f"{nm}-{rts.names[j + 1]}", nm, rts.names[j + 1], L1 / (2 * k * A_w), L2 / (2 * k * A_w), self.Rc / A_w)
            ov = self._moving(lo, hi, False, Z_RECO)
            if ov is not None:
                self.add_conv(f"reco-{nm}", "reco", nm, "internal", dict(chamber=2, D=D_h_res, vfac=vres, floor=fl_res_out, L=0.0), P_in, ov)
            ov = self._moving(lo, hi, False, Z_AIR)
            if ov is not None:
                self.add_conv(f"air-{nm}", "air", nm, "gap", dict(wall=wi, Lc=(G.rt_d_in - G.pt_d_out) / 2, D_i=G.pt_d_out, D_o=G.rt_d_in,
                                                                   D=G.rt_d_in, lnr=math.log(G.rt_d_in / gap_D_m)), P_in, ov)
            self.add_conv(f"{nm}-amb", nm, "amb", "tube_ext", dict(wall=wi, L=G.rt_length, D=G.rt_d_out), area=P_out * (hi - lo))
            self.add_rad(f"rad:{nm}-amb", nm, "amb", eps, area=P_out * (hi - lo))
            self._guide_contacts(nm, lo, hi, lo_limit=G.z_pt_hi, r_wi=r_wi, r_wm=r_wm, k=k)
        # base: outside face down to ambient; reserve oil on its inside annulus
        A_base = math.pi * G.rt_d_out**2 / 4
        self.add_conv("rt1-amb", "rt1", "amb", "free_air", dict(wall=net.index_of("rt1"), L=G.rt_d_out / 4, up=False), area=A_base)
        self.add_rad("rad:rt1-amb", "rt1", "amb", eps, area=A_base)
        self.add_conv("reco-rt1", "reco", "rt1", "disc", dict(chamber=2, D=D_h_res, vfac=vres, wall=net.index_of("rt1"),
                                                              fluid=net.index_of("reco"), up=True), area=G.A_res)

    # ---- guide, piston, base valve
    def _paths_guide_piston_bv(self):
        G, net = self.G, self.net
        gl = self.segs["rod_guide"]
        kg = G.guide_material.k
        idx = net.index_of
        for j, (nm, lo, hi) in enumerate(zip(gl.names, gl.edges[:-1], gl.edges[1:])):
            if j + 1 < gl.n:
                nxt, hi2 = gl.names[j + 1], gl.edges[j + 2]
                A1 = math.pi * ((2 * float(G.guide_outer_radius(0.5 * (lo + hi)))) ** 2 - G.rod_d**2) / 4
                A2 = math.pi * ((2 * float(G.guide_outer_radius(0.5 * (hi + hi2)))) ** 2 - G.rod_d**2) / 4
                self.conduction(f"{nm}-{nxt}", nm, nxt, (hi - lo) / (2 * kg * A1), (hi2 - hi) / (2 * kg * A2), self.Rc / min(A1, A2))
        g_bot, g_top = gl.names[0], gl.names[-1]
        # the lowest guide segment's bottom face to the rebound oil (disc), the flange's bottom annulus to the gas,
        # the top face to ambient
        self.add_conv(f"rco-{g_bot}", "rco", g_bot, "disc", dict(chamber=0, D=G.pt_d_in, vfac=1.0, wall=idx(g_bot), fluid=idx("rco"), up=False),
                      area=G.A_ann)
        flange = [n for n, lo, hi in zip(gl.names, gl.edges[:-1], gl.edges[1:]) if lo >= G.z_pt_hi - 1e-12][0]
        D_h_res = G.rt_d_in - G.pt_d_out
        self.add_conv(f"air-{flange}", "air", flange, "free_gas", dict(wall=idx(flange), L=D_h_res / 4, up=False), area=G.A_res)
        A_top = G.A_int - G.A_r
        self.add_conv(f"{g_top}-amb", g_top, "amb", "free_air", dict(wall=idx(g_top), L=G.rt_d_in / 4, up=True), area=A_top)
        self.add_rad(f"rad:{g_top}-amb", g_top, "amb", self.cfg.get("heat_transfer.emissivity_reserve_tube", 0.9), area=A_top)
        # gas above the reserve oil surface
        self.add_conv("air-reco", "air", "reco", "free_gas", dict(wall=idx("reco"), L=D_h_res / 4, up=True), area=G.A_res)
        # piston faces and the band
        self.add_conv("rco-p", "rco", "p", "disc", dict(chamber=0, D=G.pt_d_in, vfac=1.0, wall=idx("p"), fluid=idx("rco"), up=True), area=G.A_ann)
        self.add_conv("bco-p", "bco", "p", "disc", dict(chamber=1, D=G.pt_d_in, vfac=1.0, wall=idx("p"), fluid=idx("bco"), up=False), area=G.A_p)
        r_b_o = G.pt_d_in / 2
        r_b_i = r_b_o - G.band_thickness
        r_b_m = 0.5 * (r_b_o + r_b_i)
        R = (1 / (8 * math.pi * G.piston_material.k) + math.log(r_b_m / r_b_i) / (2 * math.pi * G.band_material.k)
             + self.Rc / (2 * math.pi * r_b_i)) / G.piston_height
        self.conduction("p-ptfe", "p", "ptfe", R)
        # base valve: top face to the bump oil, its ports to the reserve oil [A: half the bore area], bottom on the base
        self.add_conv("bco-bv", "bco", "bv", "disc", dict(chamber=1, D=G.pt_d_in, vfac=1.0, wall=idx("bv"), fluid=idx("bco"), up=True), area=G.A_p)
        self.add_conv("reco-bv", "reco", "bv", "disc", dict(chamber=2, D=G.pt_d_in, vfac=G.A_r / G.A_p, wall=idx("bv"), fluid=idx("reco"), up=False),
                      area=0.5 * G.A_p)
        A_c = G.A_p
        self.conduction("bv-rt1", "bv", "rt1", G.base_valve_height / (2 * G.base_valve_material.k * A_c),
                        G.base_thickness / (2 * G.tube_material.k * A_c), self.Rc / A_c)

    # ---- streams, power
    def _streams_and_power(self):
        self.net.add(Advection("piston", "rco", "bco", mdot=None or 0.0))  # placeholder, replaced in _finish
        self.net.add(Advection("base_valve", "reco", "bco", mdot=0.0))
        for ch in CHAMBERS:
            self.net.add(Source(f"power:{ch}", ch, Q=0.0))
        d = self.cfg.get("dissipation")
        self.beta = float(d.get("beta", 0.0))
        self.alpha_bv = d.get("alpha_bv")
        if self.alpha_bv is None:
            self.alpha_bv = self.G.A_r / self.G.A_p
        self.K_kin = float(d.get("kinetic_K", 1.0))
        self.r_o = float(d.get("orifice_velocity_ratio", 8.0))
        self.stream_density = d.get("stream_density", "mean")
        f = self.cfg.get("force")
        self.includes_gas = bool(f.get("includes_gas_force", False))
        self.friction_solids = f.get("friction_deposit", "oil") == "solids" and self.force.friction > 0
        if self.friction_solids:
            self.net.add(Source("friction:ptfe", "ptfe", Q=0.0))
            self.net.add(Source(f"friction:{self.segs['rod_guide'].names[0]}", self.segs["rod_guide"].names[0], Q=0.0))

    # ---- clamps
    def _clamps(self):
        G = self.G
        raw = self.cfg.get("clamp", []) or []
        try:
            clamps = clamping.clamps_from_dicts(raw)
            extents = {"rod": (0.0, G.rod_length), "reserve_tube": (G.base_thickness, G.rt_length), "base": (0.0, 0.0)}
            clamps = clamping.validate_clamps(clamps, extents)
        except ValueError as exc:
            raise ConfigError("clamp: " + "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())) from None
        for c in clamps:
            if c.target == "rod":
                segs, dia = self.segs["rod"], G.rod_d
            elif c.target == "reserve_tube":
                segs, dia = self.segs["reserve_tube"], G.rt_d_out
            else:
                segs, dia = None, G.rt_d_out
            Gs = c.series_conductance(dia)
            if isinstance(c.machine, clamping.MachineMass):
                mname = f"clamp.{c.name}.machine"
                self.net.add(Solid(mname, c.machine.heat_capacity))
                self.net.add(Conduction(f"clamp.{c.name}.room", mname, "amb", c.machine.hA_room))
            else:
                mname = f"clamp.{c.name}"
                self.net.add(Boundary(mname, c.machine.temperature(self.T_amb)))
            if segs is None:
                self.net.add(Conduction(f"clamp.{c.name}:rt1", "rt1", mname, Gs))
            else:
                w = c.distribute(segs.edges)
                for nm, wi in zip(segs.names, w):
                    if wi > 0:
                        self.net.add(Conduction(f"clamp.{c.name}:{nm}", nm, mname, Gs * wi))
            self.clamps.append(c)

    # ------------------------------------------------------------ the signal function
    def _finish(self):
        net = self.net
        nc, ns, nr = len(self.conv), len(self.slide), len(self.rad)
        # layout of the damper signal vector: [h | A | G_sliding | A_radiation | mdot | sources | gas V, dV/dt]
        self.off_h, self.off_A = 0, nc
        self.off_G = 2 * nc
        self.off_rad = self.off_G + ns
        self.off_mdot = self.off_rad + nr
        self.off_src = self.off_mdot + 2
        nsrc = 3 + (2 if self.friction_solids else 0)
        self.off_gas = self.off_src + nsrc
        size = self.off_gas + 2
        # one overlap table in signal order (A, G, A_rad): multiplier x overlap length; fixed areas as overlap 1
        rows, mult = [], []
        for (name, a, b, cls, prm, perim, ovi, area) in self.conv:
            rows.append(self.ov[ovi] if ovi is not None else (0.0, 1.0, False, Z_FIXED, 0.0, 1.0))
            mult.append(perim if ovi is not None else area)
        for (name, a, b, g, ovi) in self.slide:
            rows.append(self.ov[ovi])
            mult.append(g)
        for (name, a, b, F, perim, ovi, area) in self.rad:
            rows.append(self.ov[ovi] if ovi is not None else (0.0, 1.0, False, Z_FIXED, 0.0, 1.0))
            mult.append(perim if ovi is not None else area)
        self.ov_lo = np.array([r[0] for r in rows], dtype=float)
        self.ov_hi = np.array([r[1] for r in rows], dtype=float)
        self.ov_rod = np.array([r[2] for r in rows], dtype=bool)
        self.ov_zone = np.array([r[3] for r in rows], dtype=int)
        self.ov_flo = np.array([r[4] for r in rows], dtype=float)
        self.ov_fhi = np.array([r[5] for r in rows], dtype=float)
        self.ov_mult = np.array(mult, dtype=float)
        self.ov_fixed = self.ov_zone == Z_FIXED
        # rows whose overlap cannot change over the stroke are evaluated once (most of a finely divided rod)
        omin = np.empty(len(rows))
        omax = np.empty(len(rows))
        for key in set(zip(self.ov_rod, self.ov_zone, self.ov_flo, self.ov_fhi)):
            sel = (self.ov_rod == key[0]) & (self.ov_zone == key[1]) & (self.ov_flo == key[2]) & (self.ov_fhi == key[3])
            omin[sel], omax[sel] = self._overlap_extrema(self.ov_lo[sel], self.ov_hi[sel], bool(key[0]), int(key[1]),
                                                         float(key[2]), float(key[3]))
        self.ov_const = (omax - omin) <= 1e-15 * np.maximum(1.0, omax)
        self.ov_const_val = omax * self.ov_mult
        self.ov_var = np.flatnonzero(~self.ov_const)
        self._tcache = {}
        sig = SignalGroup("damper", self._signal, size, vectorized_time=True)
        self.classes = ConvectionClasses(nc)
        for i, (name, a, b, cls, prm, perim, ovi, area) in enumerate(self.conv):
            self.classes.add(cls, path=i, **prm)
            net.add(Convection(name, a, b, h=sig[self.off_h + i], area=sig[self.off_A + i]))
        self.classes.freeze()
        for i, (name, a, b, _, _) in enumerate(self.slide):
            net.add(Conduction(name, a, b, G=sig[self.off_G + i]))
        for i, (name, a, b, F, perim, ovi, area) in enumerate(self.rad):
            net.add(Radiation(name, a, b, area=sig[self.off_rad + i], exchange_factor=float(F)))
        # replace the placeholder streams and sources with their signals
        net.paths["piston"] = Advection("piston", "rco", "bco", mdot=sig[self.off_mdot])
        net.paths["base_valve"] = Advection("base_valve", "reco", "bco", mdot=sig[self.off_mdot + 1])
        for j, ch in enumerate(CHAMBERS):
            net.paths[f"power:{ch}"] = Source(f"power:{ch}", ch, Q=sig[self.off_src + j])
        if self.friction_solids:
            g1 = self.segs["rod_guide"].names[0]
            net.paths["friction:ptfe"] = Source("friction:ptfe", "ptfe", Q=sig[self.off_src + 3])
            net.paths[f"friction:{g1}"] = Source(f"friction:{g1}", g1, Q=sig[self.off_src + 4])
        species, R, cv, m_gas = self.gas
        net.volumes["air"] = Gas("air", mass=m_gas, cv=cv, R=R, volume=sig[self.off_gas], volume_rate=sig[self.off_gas + 1])
        self.sig_size = size
        self.idx_ch = np.array([net.index_of(c) for c in CHAMBERS])
        self.idx_air = net.index_of("air")
        ht = self.cfg.get("heat_transfer")
        self.consts = dict(C_int=float(ht.get("internal_C", 0.023)), m_int=float(ht.get("internal_m", 0.8)),
                           C_ext=float(ht.get("external_C", 0.664)), m_ext=float(ht.get("external_m", 0.5)),
                           fan=float(ht.get("fan_air_speed_m_s", 0.0)), gap_model=ht.get("gas_gap", "conduction"))
        self.info.update(n_convection=nc, n_sliding=ns, n_radiation=nr, signal_size=size)

    _CACHE_BUDGET = 5e7  # floats kept for the time-only quantities of the averaging samples

    def _time_cache(self, ta):
        """Time-only quantities (x, v, kinematics, moving overlaps) of an array of sample times seen before."""
        if ta.size == 1:
            return None
        hit = self._tcache.get((ta.size, float(ta[0]), float(ta[-1])))
        if hit is None or not np.array_equal(hit[0], ta):
            return None
        return hit[1]

    def _time_store(self, ta, value):
        used = sum(v[1][3].size for v in self._tcache.values())
        if ta.size > 1 and used + value[3].size <= self._CACHE_BUDGET:
            self._tcache[(ta.size, float(ta[0]), float(ta[-1]))] = (ta.copy(), value)

    def _overlaps_rows(self, kin, rows):
        """Multiplier x overlap length of the given rows (signal order A, G, A_rad): (K, n_rows)."""
        z = kin["z_rod0"]  # (K,1)
        K = z.shape[0]
        zl = np.empty((K, 7))
        zh = np.empty((K, 7))
        for zone in range(6):
            a, b = self._zone_bounds(kin, zone)
            zl[:, zone], zh[:, zone] = a[:, 0], b[:, 0]
        zl[:, Z_FIXED] = zh[:, Z_FIXED] = 0.0
        fixed, zone = self.ov_fixed[rows], self.ov_zone[rows]
        off = np.where(self.ov_rod[rows], z, 0.0)
        ZL = np.where(fixed, self.ov_flo[rows], np.take(zl, zone, axis=1))
        ZH = np.where(fixed, self.ov_fhi[rows], np.take(zh, zone, axis=1))
        ov = lg.overlap(self.ov_lo[rows] + off, self.ov_hi[rows] + off, ZL, ZH)
        ov *= self.ov_mult[rows]
        return ov

    def _overlaps(self, kin, out=None):
        """Every row (K, n_rows) into ``out`` (new if None): the constant ones once, the moving ones per sample."""
        if out is None:
            out = np.empty((kin["z_rod0"].shape[0], len(self.ov_lo)))
        out[:] = self.ov_const_val
        if len(self.ov_var):
            out[:, self.ov_var] = self._overlaps_rows(kin, self.ov_var)
        return out

    def _signal(self, t, T):
        G = self.G
        scalar = np.ndim(t) == 0
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        K = ta.size
        out = np.empty((K, self.sig_size))
        cached = self._time_cache(ta)
        if cached is not None:
            x, v, kin, ovar = cached
            out[:, self.off_A:self.off_mdot] = self.ov_const_val
            if len(self.ov_var):
                out[:, self.off_A + self.ov_var] = ovar
        else:
            x = self.ex.x(ta)[:, None]
            v = self.ex.v(ta)[:, None]
            kin = G.kinematics(x)
            self._overlaps(kin, out[:, self.off_A:self.off_mdot])
            self._time_store(ta, (x, v, kin, out[:, self.off_A + self.ov_var].copy()))
        T = np.asarray(T, dtype=float)
        Tch = T[self.idx_ch]
        oil = self.oil
        nu = oil.kinematic_viscosity(Tch, check=False)
        species, R, cv, m_gas = self.gas
        Tg = T[self.idx_air]
        p_gas = m_gas * R * Tg / (G.A_res * G.L_air0)  # mean-volume pressure for the properties
        if species == "N2":
            g_nu = float(cr.nitrogen_kinematic_viscosity(Tg, p_gas, check=False))
            g_k = float(cr.nitrogen_conductivity(Tg, check=False))
            g_Pr = float(cr.nitrogen_prandtl(Tg, check=False))
        else:
            g_nu = float(cr.air_kinematic_viscosity(Tg, p_gas, check=False))
            g_k = float(cr.air_conductivity(Tg, check=False))
            g_Pr = float(cr.air_prandtl(Tg, check=False))
        ctx = _Ctx(K, x, v, T, kin, nu, oil.conductivity(Tch, check=False), oil.prandtl(Tch, check=False),
                   oil.expansion_coefficient(Tch, check=False), self.T_amb, Tg, g_nu, g_k, g_Pr,
                   scale=self.scale, **self.consts)
        nc = len(self.conv)
        if nc:
            out[:, self.off_h:self.off_h + nc] = self.classes.h(ctx)
        # streams: density of the streams (docs/model.md §4)
        masses_w = None
        if self.stream_density == "mean":
            rho = float(oil.density(float(np.mean(Tch)), check=False))
            rho_p = rho_b = rho
        else:
            up_p = np.where(v >= 0, Tch[0], Tch[1])
            up_b = np.where(v >= 0, Tch[2], Tch[1])
            rho_p, rho_b = oil.density(up_p, check=False), oil.density(up_b, check=False)
        del masses_w
        mdot_p = rho_p * G.A_ann * v  # rco -> bco in rebound
        mdot_b = rho_b * G.A_r * v  # reco -> bco in rebound
        out[:, self.off_mdot] = mdot_p[:, 0] if np.ndim(mdot_p) else mdot_p
        out[:, self.off_mdot + 1] = mdot_b[:, 0] if np.ndim(mdot_b) else mdot_b
        # power: F(v, T_upstream) v, deposited by the rule of docs/model.md §5
        reb = v >= 0
        T_up = np.where(reb, Tch[0], Tch[1])
        if getattr(self.ex, "has_force", False):  # a prescribed force history (recorded, or from a vehicle model)
            F = np.asarray(self.ex.force(ta), dtype=float).reshape(v.shape)
        else:
            F = self.force.force(v, T_up)
        if self.includes_gas:
            V = G.A_res * kin["L_air"]
            F = F - (m_gas * R * Tg / V - 101325.0) * G.A_r
        F_h = F
        if self.friction_solids:
            F_h = F - self.force.friction * np.where(reb, 1.0, -1.0) * (np.abs(v) > 0)
        P = np.maximum(F_h * v, 0.0)
        b = self.beta
        q_rco = np.where(reb, (1 - b) * P, b * (1 - self.alpha_bv) * P)
        q_bco = np.where(reb, b * P, (1 - b) * P)
        q_reco = np.where(reb, 0.0, b * self.alpha_bv * P)
        # kinetic-energy transfer on the piston stream: E_up -= K mdot v_o^2/2, E_down += the same
        ek = self.K_kin * np.abs(mdot_p) * 0.5 * (self.r_o * v) ** 2
        q_rco = q_rco + np.where(reb, -ek, ek)
        q_bco = q_bco + np.where(reb, ek, -ek)
        out[:, self.off_src] = q_rco[:, 0]
        out[:, self.off_src + 1] = q_bco[:, 0]
        out[:, self.off_src + 2] = q_reco[:, 0]
        if self.friction_solids:
            pf = (self.force.friction * np.abs(v) * (np.abs(v) > 0))[:, 0]
            out[:, self.off_src + 3] = 0.5 * pf
            out[:, self.off_src + 4] = 0.5 * pf
        out[:, self.off_gas] = G.A_res * kin["L_air"][:, 0]
        out[:, self.off_gas + 1] = G.A_r * v[:, 0]
        return out[0] if scalar else out

from fvthermal.damper.force import ForceModel, ForceTable
from fvthermal.excitation import MultiSineCycle, SineSegment

_GEOMETRY_KEYS = {
    "rod_d": "geometry.rod.d_m", "rod_length": "geometry.rod.length_m", "rod_exposed_mid_stroke": "geometry.rod.exposed_mid_stroke_m",
    "pt_d_in": "geometry.pressure_tube.d_in_m", "pt_d_out": "geometry.pressure_tube.d_out_m", "pt_length": "geometry.pressure_tube.length_m",
    "rt_d_in": "geometry.reserve_tube.d_in_m", "rt_d_out": "geometry.reserve_tube.d_out_m", "rt_length": "geometry.reserve_tube.length_m",
    "base_thickness": "geometry.reserve_tube.base_thickness_m", "piston_height": "geometry.piston.height_m",
    "band_thickness": "geometry.piston.band_thickness_m", "guide_spigot_length": "geometry.rod_guide.spigot_length_m",
    "base_valve_height": "geometry.base_valve.height_m", "stroke": "geometry.stroke_m",
    "reserve_oil_level_mid": "geometry.reserve_oil_level_mid_m",
}


def _config_message(msg: str) -> str:
    """Name configuration keys, not dataclass fields, in a geometry message."""
    import re

    def rep(m):
        return _GEOMETRY_KEYS.get(m.group(1), m.group(0))

    msg = re.sub(r"geometry\.([a-z_]+)", lambda m: _GEOMETRY_KEYS.get(m.group(1), m.group(0)), msg)
    return re.sub(r"\b(" + "|".join(sorted(_GEOMETRY_KEYS, key=len, reverse=True)) + r")\b(?= =)", rep, msg)


def _tables(cfg):
    f = cfg.get("force")
    base = ForceTable(float(f["temperature_K"]), tuple(f["velocity_m_s"]), tuple(f["rebound_N"]), tuple(f["compression_N"]))
    extra = []
    for i, t in enumerate(f.get("tables", [])):
        allowed = {"temperature_K", "rebound_N", "compression_N", "velocity_m_s"}
        if not isinstance(t, dict) or set(t) - allowed:
            raise ConfigError(f"force.tables[{i}]: allowed keys {sorted(allowed)}")
        extra.append(ForceTable(float(t["temperature_K"]), tuple(t.get("velocity_m_s", f["velocity_m_s"])),
                                tuple(t["rebound_N"]), tuple(t["compression_N"])))
    return [base] + extra


def _material(cfg, name, where):
    mats = dict(geo.MATERIALS)
    for mname, d in (cfg.get("materials") or {}).items():
        if not isinstance(d, dict):
            raise ConfigError(f"materials.{mname} must be a table")
        mats[mname] = geo.material_from_dict(mname, d)
    if name not in mats:
        raise ConfigError(f"{where} = {name!r}: unknown material; known: {', '.join(sorted(mats))}")
    return mats[name]


def make_geometry(cfg) -> lg.TwinTubeGeometry:
    g = cfg.get("geometry")
    try:
        return lg.TwinTubeGeometry(
            rod_d=g["rod"]["d_m"], rod_length=g["rod"]["length_m"], rod_exposed_mid_stroke=g["rod"]["exposed_mid_stroke_m"],
            pt_d_in=g["pressure_tube"]["d_in_m"], pt_d_out=g["pressure_tube"]["d_out_m"], pt_length=g["pressure_tube"]["length_m"],
            rt_d_in=g["reserve_tube"]["d_in_m"], rt_d_out=g["reserve_tube"]["d_out_m"], rt_length=g["reserve_tube"]["length_m"],
            base_thickness=g["reserve_tube"]["base_thickness_m"],
            piston_height=g["piston"]["height_m"], band_thickness=g["piston"]["band_thickness_m"],
            guide_spigot_length=g["rod_guide"]["spigot_length_m"], base_valve_height=g["base_valve"]["height_m"],
            stroke=g["stroke_m"], reserve_oil_level_mid=g["reserve_oil_level_mid_m"],
            rod_material=_material(cfg, g["rod"].get("material", "C45"), "geometry.rod.material"),
            tube_material=_material(cfg, g["reserve_tube"].get("material", "AISI1010"), "geometry.reserve_tube.material"),
            piston_material=_material(cfg, g["piston"].get("material", "sintered_Fe"), "geometry.piston.material"),
            band_material=_material(cfg, g["piston"].get("band_material", "PTFE"), "geometry.piston.band_material"),
            guide_material=_material(cfg, g["rod_guide"].get("material", "sintered_Fe"), "geometry.rod_guide.material"),
            base_valve_material=_material(cfg, g["base_valve"].get("material", "sintered_Fe"), "geometry.base_valve.material"),
        )
    except geo.GeometryError as exc:
        raise ConfigError(_config_message(str(exc))) from None


def make_excitation(cfg: DamperConfig):
    """The test's x(t): the repeated wave of ``[[test.segment]]``, or a recorded signal (``test.signal_csv``)."""
    csv_path = cfg.get("test.signal_csv")
    if csv_path:
        from fvthermal.excitation import RecordedSignal, read_signal_csv

        t, x = read_signal_csv(csv_path)
        return RecordedSignal(t, x)
    segs = [SineSegment(float(s["duration_s"]), tuple(map(float, s["amplitudes_m"])), tuple(map(float, s["frequencies_Hz"])))
            for s in cfg.get("test.segment")]
    return MultiSineCycle(segs, offset=float(cfg.get("test.offset_m", 0.0)))


def build_legacy_network(cfg, excitation=None):
    """The pre-layout network of configuration ``cfg`` (a resolved twin-tube configuration)."""
    cfg = _LegacyCfg(cfg)
    """Build the damper network for configuration ``cfg`` (and an optional excitation object)."""
    G = make_geometry(cfg)
    ex = excitation if excitation is not None else make_excitation(cfg)
    xmin, xmax = ex.x_range()
    try:
        G.check_wave(xmin, xmax, "test.segment (x(t))")
        segs = {part: G.segments(part, cfg.get(f"subdivision.{part}", base)) for part, base in lg.PARTS.items()}
    except geo.GeometryError as exc:
        raise ConfigError(_config_message(str(exc))) from None
    T_amb = float(cfg.get("test.ambient_K"))
    T_ini = float(cfg.get("test.initial_K") or T_amb)
    o = cfg.get("oil")
    try:
        oil = cr.OilProperties.from_two_points(o["nu40_cSt"], 313.15, o["nu100_cSt"], 373.15,
                                               rho15=o["rho15_kg_m3"], alpha=o["alpha_per_K"], specific_gravity=o["specific_gravity"])
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"oil: {exc}") from None
    f = cfg.get("force")
    force = ForceModel(_tables(cfg), fade=f.get("fade", "viscosity"), viscosity=lambda T: oil.kinematic_viscosity(T, check=False),
                       fade_w=f.get("fade_w", 0.29), fade_m=f.get("fade_m", 0.533), fade_per_K=f.get("fade_per_K", 0.0025),
                       friction_N=f.get("friction_N", 0.0))
    b = _Builder(cfg, G, segs, ex, oil, force, T_amb, T_ini)
    net = b.build()
    return net


class _LegacyCfg:
    """The configuration as the legacy builder read it (with the schema's defaults filled in)."""

    def __init__(self, cfg):
        self._c = cfg
        self.tree = cfg.resolved()

    def get(self, dotted, default=None):
        node = self.tree
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node
