"""Helpers shared by the damper-model tests (imported by the test modules; see conftest.py).

Geometry numbers the tests need are recomputed here from the configuration
tree (docs/model.md §3), never taken from the model under test.
"""

import math

import numpy as np

BASELINE = ["rco", "bco", "reco", "air", "pt", "p", "ptfe", "bv", "g1", "g2",
            "rt1", "rt2", "rt3", "rt4", "r1", "r2", "r3"]
CHAMBERS = ("rco", "bco", "reco")


def builder(model):
    """The layout compiler that built the model (its rows: ``conv``, ``slide``, ``rad``; its ``signal``)."""
    return model.compiler


def conv_index(b, name):
    return [c[0] for c in b.conv].index(name)


def slide_index(b, name):
    return [s[0] for s in b.slide].index(name)


class Dims:
    """The reference geometry recomputed from a configuration tree (docs/model.md §3)."""

    def __init__(self, cfg):
        g = cfg.get("geometry")
        self.d_r = g["rod"]["d_m"]
        self.rod_L = g["rod"]["length_m"]
        self.exposed = g["rod"]["exposed_mid_stroke_m"]
        self.Dpi, self.Dpo, self.pt_L = g["pressure_tube"]["d_in_m"], g["pressure_tube"]["d_out_m"], g["pressure_tube"]["length_m"]
        self.Dri, self.Dro, self.rt_L = g["reserve_tube"]["d_in_m"], g["reserve_tube"]["d_out_m"], g["reserve_tube"]["length_m"]
        self.base = g["reserve_tube"]["base_thickness_m"]
        self.h_p = g["piston"]["height_m"]
        self.spigot = g["rod_guide"]["spigot_length_m"]
        self.h_bv = g["base_valve"]["height_m"]
        self.stroke = g["stroke_m"]
        self.level = g["reserve_oil_level_mid_m"]
        self.A_p = math.pi * self.Dpi**2 / 4
        self.A_r = math.pi * self.d_r**2 / 4
        self.A_res = math.pi * (self.Dri**2 - self.Dpo**2) / 4
        # body frame z from the base's outer face (docs/model.md §3 / geometry.twintube)
        self.z_pt_hi = self.base + self.pt_L
        self.z_g1_lo = self.z_pt_hi - self.spigot
        self.z_bv_hi = self.base + self.h_bv
        self.z_rod0 = self.rt_L - (self.rod_L - self.exposed)  # piston top at mid-stroke
        self.L_rco0 = self.z_g1_lo - self.z_rod0
        self.L_bco0 = self.z_rod0 - self.h_p - self.z_bv_hi
        self.z_oil0 = self.base + self.level
        self.L_air0 = self.z_pt_hi - self.z_oil0

    def lengths(self, x):
        x = np.asarray(x, float)
        return {
            "L_rco": self.L_rco0 - x,
            "L_bco": self.L_bco0 + x,
            "z_oil": self.z_oil0 - self.A_r * x / self.A_res,
            "L_air": self.L_air0 + self.A_r * x / self.A_res,
        }


def oil_mass(sol):
    idx = [sol.names.index(c) for c in CHAMBERS]
    return sol.M[:, idx].sum(axis=1)


def path_overlaps(b, x):
    """Overlap length [m] (K,) of every moving path's segment with its zone, by path name, at extensions ``x`` (K,).

    The signal's rows are multiplier x overlap length in signal order: the convection areas, the sliding
    conductances, the radiation areas.
    """
    sig = b.signal
    x = np.asarray(x, dtype=float).reshape(-1, 1)
    rows = np.arange(len(sig.mult))
    ov = sig.overlaps_rows(x, rows)
    names = [c[0] for c in b.conv] + [s[0] for s in b.slide] + [r[0] for r in b.rad]
    assert ov.shape == (x.shape[0], len(names)), "layout of the signal's rows changed"
    return dict(zip(names, (ov / sig.mult).T)), dict(zip(names, range(len(names))))
