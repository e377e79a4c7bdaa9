"""The layout compiler: any resolved layout and subdivision -> a :class:`~fvthermal.network.Network`.

One generic pass over a layout's rules (docs/model.md §11), with no knowledge of
any particular damper:

* every oil space becomes a :class:`Liquid` (mass from its exact volume at the
  initial stroke), the gas space a :class:`Gas` (mass from its fill state),
  every segment of every part a :class:`Solid`, the ambient a :class:`Boundary`;
* consecutive segments of a part conduct axially (each half L/(2kA), plus the
  contact resistance R''_c/A; docs/model.md §5, eq. 24);
* ``wets`` rules: one convection path per (fluid, surface segment) pair that
  can ever overlap over the stroke, area = perimeter × overlap(x) (exact,
  piecewise linear in x) or a fixed face area; h from the named convection method (any registered in
  :mod:`fvthermal.damper.methods`); with ``emissivity``, a radiation path beside it;
* ``contact`` rules: radial contacts (outer ~ inner where the radii meet) with
  per-length resistance half_a + half_b + R''_c/(2π r) and conductance
  G = overlap/R' (sliding when the frames differ); axial contacts between two
  end faces, half L/(2kA) unless given (docs/model.md §5);
* ``radiation`` rules across a fluid (grey concentric cylinders);
* ``stream`` rules (area × rod speed, checked against the chambers' volume
  rates: continuity holds for every x) and the ``power`` rule (the dissipated
  F·ẋ, its deposition, the kinetic-energy transfer, friction, the gas force).

Every time- and temperature-dependent coefficient is an entry of one
vectorised signal (:class:`fvthermal.damper.signal.DamperSignal`); the masses
the streams have moved (``Advection.transferred``) of a second, small group
(:meth:`~fvthermal.damper.signal.DamperSignal.masses`).
"""

from __future__ import annotations

import math
from itertools import compress, repeat
from operator import attrgetter, itemgetter, not_

import numpy as np

import correlations as cr
from geometry.components import overlap_extrema

from ..errors import ConfigError
from ..network import (Advection, Boundary, Conduction, Convection, Gas, Liquid, Network, Radiation, SignalGroup, Solid, Source,
                       build_many)
from .clamps import add_clamps
from .expansion import expansion_setup, part_shift, widen, zone_shift
from .heat import ConvectionClasses
from .methods import MethodParams, get_method, method_names, method_params
from .methods.base import RULE_KEYS
from .record import layout_record
from .rows import Rows
from .signal import DamperSignal

__all__ = ["LayoutCompiler", "LAYOUT_FUNCTIONS", "METHOD_PARAMS", "wets_keys"]

#: Functions a layout expression may call (resolved in ``correlations`` by name).
LAYOUT_FUNCTIONS = {
    "laminar_annulus": lambda ratio, wall: float(cr.nusselt_laminar_annulus(ratio, wall, check=False)),
    "laminar_tube": lambda: float(cr.nusselt_laminar_tube_constant_wall_temperature()),
    "concentric_cylinders": lambda e1, e2, d1, d2: float(cr.exchange_factor_concentric_cylinders(e1, e2, d1, d2, check=False)),
}


#: Parameters of each convection method written in a layout (the rest are filled in by the compiler): a live view
#: of the registry (:mod:`fvthermal.damper.methods`).
METHOD_PARAMS = MethodParams()
_EPS = 1e-15


def wets_keys() -> set:
    """The keys a ``wets`` rule may hold: the rule's own and every registered method's parameters."""
    return {*RULE_KEYS, *{k for p in method_params().values() for k in p}}


def _radial_half(ri, ro, k, side) -> float:
    """Per-length resistance [K m/W] from a shell's mean radius to its ``side`` (outer: the solid rod's 1/(8 pi k))."""
    rm = 0.5 * (ri + ro)
    if side == "outer":
        return 1 / (8 * math.pi * k) if ri == 0 else math.log(ro / rm) / (2 * math.pi * k)
    return math.log(rm / ri) / (2 * math.pi * k)


class LayoutCompiler:
    """Builds the network of one resolved layout (``R``) for one configuration; holds what the signal needs."""

    def __init__(self, R, cfg, ex, oil, force, T_amb, T_ini):
        cfg = type(cfg)(cfg.resolved(), cfg.source)  # every default filled in: none lives in this code
        self.R, self.cfg, self.ex, self.oil, self.force = R, cfg, ex, oil, force
        self.T_amb, self.T_ini = T_amb, T_ini
        self.net = Network(cfg.get("title", "damper"))
        self.rows = Rows()
        self.conv, self.slide, self.rad = [], [], []
        self._conv_blocks = []  # (method, parameter dicts, count, one shared dict) per rule, in the order of conv
        self.clamps, self.info, self.used = (), {}, set()
        ht = cfg.get("heat_transfer")
        self.Rc = float(ht["contact_resistance_m2K_W"])
        self.radiation = bool(ht["radiation"])
        self.liquids = [f for f in R.fluids.values() if f.kind == "oil"]
        gases = [f for f in R.fluids.values() if f.kind == "gas"]
        ambs = [f for f in R.fluids.values() if f.kind == "ambient"]
        if len(gases) > 1 or len(ambs) != 1:
            raise ConfigError(f"layout {R.name!r}: {len(gases)} gas spaces and {len(ambs)} ambient; allowed: at most one gas, one ambient")
        self.gas, self.amb = (gases[0] if gases else None), ambs[0]
        self.x0 = float(ex.x(0.0))
        self._expansion_setup()

    def _expansion_setup(self):
        self.expansion = expansion_setup(self.R, self.cfg, self.liquids)

    def _shift(self, fluid):
        return zone_shift(self.expansion, fluid)

    def _moves(self, part) -> float:
        return part_shift(self.expansion, part)

    def _widen(self, lo_shift, hi_shift, s_shift=0.0):
        return widen(self.expansion, lo_shift, hi_shift, s_shift)

    # ------------------------------------------------------------ helpers
    def ev(self, text, where, **extra):
        return float(self.R.ev(text, f"layout {self.R.name!r}: {where}", **extra))

    def _part_or_fluid(self, ref, where):
        obj, side = self.R.surface(ref, where)
        self.used.add(ref)
        return obj, side

    def _face_index(self, part, side, at, where):
        if at is None:
            return 0 if side == "bottom" else part.segments.n - 1
        z = self.ev(at, where + " at")
        edges = part.edges[:-1] if side == "bottom" else part.edges[1:]
        j = int(np.argmin(np.abs(edges - z)))
        if abs(edges[j] - z) > 1e-9:
            raise ConfigError(f"{where}: no segment of {part.name!r} has its {side} face at z = {z:.6g} m")
        return j

    def _zone(self, rule, fluid, where):
        if "z" in rule:
            from geometry.expressions import affine

            (a0, a1), (b0, b1) = (affine(e, self.R.ns, f"{where} z") for e in rule["z"])
            return a0, a1, b0, b1
        return fluid.lo[0], fluid.lo[1], fluid.hi[0], fluid.hi[1]

    def _lateral(self, part, a0, a1, b0, b1, shift=(0.0, 0.0)):
        """Indices of the segments of ``part`` that can overlap [a0 + a1 x, b0 + b1 x] (widened by the largest
        expansion shift where a bound is the free surface or the part moves with it), and their row bounds."""
        o0, o1 = part.frame
        lo, hi = part.edges[:-1] + o0, part.edges[1:] + o0
        dl, dh, ds = self._widen(*shift, self._moves(part))
        _, omax = overlap_extrema(lo - ds, hi + ds, o1, a0 - dl, a1, b0 + dh, b1, *self.R.stroke)
        return np.flatnonzero(omax > _EPS), lo, hi

    def _same_axis(self, a, b, where, what="wets"):
        """A fluid wets, and two parts touch radially or radiate, only on one axis (the ambient meets every axis)."""
        ax_a, ax_b = getattr(a, "axis", None), getattr(b, "axis", None)
        if ax_a is None or ax_b is None or ax_a == ax_b:
            return
        raise ConfigError(f"layout {self.R.name!r}: {where}: {what} {a.name!r} (axis {ax_a!r}) and {b.name!r} (axis {ax_b!r}) "
                          f"lie on two axes; allowed: one axis (parts on two axes meet only by an axial contact with an "
                          f"area, their oil only by a stream)")

    def _k(self, vol):
        return self._kmap[vol]

    # ------------------------------------------------------------ build
    def build(self) -> Network:
        R, net, oil = self.R, self.net, self.oil
        c0, c1, Tr = oil.specific_heat_linear()
        rho0 = float(oil.density(self.T_ini, check=False))
        for f in self.liquids:
            net.add(Liquid(f.name, mass0=rho0 * float(f.volume(self.x0)), c0=c0, c1=c1, T_ref=Tr))
        self.info["oil_volume_m3"] = float(sum(f.volume(0.0) for f in self.liquids))
        if self.gas is not None:
            g = self.cfg.get("gas")
            species = g["species"]
            n2 = species == "N2"
            Rg = g.get("R_J_kgK") or (cr.GAS_CONSTANT_NITROGEN if n2 else cr.GAS_CONSTANT_AIR)
            cv = g.get("cv_J_kgK") or (cr.CV_NITROGEN if n2 else cr.CV_AIR)
            m = g["fill_pressure_Pa"] * float(self.gas.volume(0.0)) / (Rg * g["fill_temperature_K"])
            self.gas_props = (species, Rg, cv, m)
            net.add(Gas(self.gas.name, mass=m, cv=cv, R=Rg, volume=float(self.gas.volume(0.0)), volume_rate=0.0))
        self._kmap = {}
        for p in R.parts.values():
            masses, cp = p.masses(), p.material.cp
            if not (np.all(np.isfinite(masses) & (masses > 0)) and cp > 0):
                for nm, mass in zip(p.names, masses.tolist()):  # one at a time: the first bad one is refused by name
                    Solid.from_mass(nm, mass, cp)
            net.extend(build_many(Solid, name=p.names, C=(masses * float(cp)).tolist()))
            self._kmap.update(dict.fromkeys(p.names, p.material.k))
        net.add(Boundary(self.amb.name, self.T_amb))
        self._vol_index = dict(zip(net.volumes, range(len(net.volumes))))  # net.index_of, for the rules' walls
        for p in R.parts.values():
            self._axial_chain(p)
        for i, rule in enumerate(R.rules.get("wets", [])):
            self._wets(rule, f"wets[{i}]")
        for i, rule in enumerate(R.rules.get("contact", [])):
            self._contact(rule, f"contact[{i}]")
        for i, rule in enumerate(R.rules.get("radiation", [])):
            self._radiation(rule, f"radiation[{i}]")
        self._guide_return(R.rules.get("guide_return"))
        self._streams()
        self.clamps = add_clamps(self.net, R, self.cfg.get("clamp") or [], self.amb.name, self.T_amb)
        R.validate(self.used)
        self.classes = self._classes()
        self.record = layout_record(self)  # what the signal reads: never the live compiler
        sig = DamperSignal(self.record)
        self.signal = sig
        group = SignalGroup("damper", sig, sig.size, vectorized_time=True, time_part=sig.time_part, combine=sig.combine,
                            averager=sig.averager, step_grid=sig.step_grid, compiled=sig)
        self._attach(group, sig)
        paths = list(net.paths.values())
        is_src = list(map(issubclass, map(type, paths), repeat(Source)))  # C loops: a refined damper has ~3 x 10^5 paths
        exch = list(compress(paths, map(not_, is_src)))
        ends = set(map(attrgetter("volume"), compress(paths, is_src)))
        ends.update(map(attrgetter("a"), exch))
        ends.update(map(attrgetter("b"), exch))
        lonely = [v for v in net.volumes if v not in ends] if not ends.issuperset(net.volumes) else []
        if lonely:
            raise ConfigError(f"layout {R.name!r}: volume {lonely[0]!r} has no heat path (no rule reaches it); give its "
                              f"surfaces a wets or contact rule")
        return net

    def _axial_chain(self, p):
        """Consecutive segments in series: two half-lengths L/(2kA) and the contact R''_c / min(A) (docs/model.md eq. 24),
        computed for the whole part at once (the same floating-point operations as one path at a time)."""
        if p.segments.n < 2:
            return
        A, L, k = p.section_areas(), p.segments.lengths, p.material.k
        r1, r2 = L[:-1] / (2 * k * A[:-1]), L[1:] / (2 * k * A[1:])
        r3 = self.Rc / np.minimum(A[:-1], A[1:])
        names = p.names
        if not (np.all(np.isfinite(r1) & np.isfinite(r2) & np.isfinite(r3)) and np.all((r1 >= 0) & (r2 >= 0) & (r3 >= 0))
                and np.all(r1 + r2 + r3 > 0)):
            for j in range(p.segments.n - 1):  # one path at a time: the first bad one is refused by name
                Conduction.from_resistances(f"{names[j]}-{names[j + 1]}", names[j], names[j + 1], r1[j], r2[j], r3[j])
        self.net.extend(build_many(Conduction, name=[f"{a}-{b}" for a, b in zip(names[:-1], names[1:])], a=names[:-1],
                                   b=names[1:], G=(1.0 / (r1 + r2 + r3)).tolist()))

    def _wets(self, rule, where):
        fname = rule.get("fluid")
        if fname not in self.R.fluids:
            raise ConfigError(f"layout {self.R.name!r}: {where}: fluid {fname!r} does not exist; fluids: {', '.join(self.R.fluids)}")
        fluid = self.R.fluids[fname]
        method = rule.get("method")
        if not isinstance(method, str) or method not in method_names():
            raise ConfigError(f"layout {self.R.name!r}: {where}: method {method!r}, allowed: {', '.join(method_names())} "
                              f"(or one registered with fvthermal.damper.methods.register_method)")
        meth = get_method(method)
        chosen = self.cfg.get("heat_transfer.external_method") or "layout"
        if chosen != "layout" and meth.group == "external" and chosen != method:
            # heat_transfer.external_method: the moving tube's outside by another registered external method
            method, meth = chosen, get_method(chosen)
            where = f"{where} (method {chosen!r} from heat_transfer.external_method)"
        keys = wets_keys()
        bad = sorted(set(rule) - keys)
        if bad:
            raise ConfigError(f"layout {self.R.name!r}: {where}: unknown key {bad[0]!r}; allowed: {', '.join(sorted(keys))}")
        prm = {}
        for k, default in meth.params.items():
            if k not in rule and default is None:
                raise ConfigError(f"layout {self.R.name!r}: {where}: method {method!r} needs {k!r}")
            prm[k] = self.ev(rule.get(k, default), f"{where}.{k}")
        prm = meth.complete(prm, rule, fluid, self)
        if meth.fluid == "oil":
            if fluid.kind != "oil":
                raise ConfigError(f"layout {self.R.name!r}: {where}: method {method!r} needs an oil space, {fname!r} is {fluid.kind}")
            prm["chamber"] = [f.name for f in self.liquids].index(fname)
        if meth.fluid == "gas" and fluid.kind != "gas":
            raise ConfigError(f"layout {self.R.name!r}: {where}: method {method!r} needs the gas space, {fname!r} is {fluid.kind}")
        obj, side = self._part_or_fluid(rule.get("surface"), where)
        self._same_axis(fluid, obj, where)
        eps = self.ev(rule["emissivity"], where + ".emissivity") if "emissivity" in rule else 0.0
        idx = self.net.index_of
        if side in ("outer", "inner"):
            a0, a1, b0, b1 = self._zone(rule, fluid, where)
            shift = (0.0, 0.0) if "z" in rule else self._shift(fluid)
            js, lo, hi = self._lateral(obj, a0, a1, b0, b1, shift)
            if not len(js):
                return
            r = obj.r_out if side == "outer" else obj.r_in
            perim = self.ev(rule["perimeter"], where + ".perimeter") if "perimeter" in rule else 2 * math.pi * r[js]
            cols = (lo[js], hi[js], obj.frame[1], a0, a1, b0, b1, perim, *shift, self._moves(obj))
            self._add_convs(fluid, list(map(obj.names.__getitem__, js.tolist())), method, prm, cols, eps)
        else:
            up = side == "top"
            if hasattr(obj, "segments"):
                j = self._face_index(obj, side, rule.get("at"), where)
                wall = obj.names[j]
                area = self.ev(rule["area"], where + ".area") if "area" in rule else math.pi * float(obj.r_out[j]**2 - obj.r_in[j]**2)
            else:  # a fluid's free surface
                wall, area = obj.name, self.ev(rule["area"], where + ".area")
            prm = dict(prm, up=up)
            if getattr(meth, "reads_fluid", False):
                prm["fluid"] = self._vol_index[fname] if fname in self._vol_index else idx(fname)
            self._add_convs(fluid, [wall], method, prm, (0.0, 1.0, 0.0, -1e3, 0.0, 1e3, 0.0, area, 0.0, 0.0, 0.0), eps)

    #: ρ c_p of the returning oil is taken at this temperature [K] (80 °C: a stabilisation temperature; ρ c_p moves
    #: ±5 % over 50–110 °C)
    RETURN_T_REF = 353.15

    def _guide_return(self, rule):
        """``oil.guide_return_ml_s`` > 0: the oil that leaks from a chamber past the rod guide's bushing and returns to
        the reserve through the guide's passage gives up its heat to the guide on the way (docs/model.md §5 "The
        guide's return flow"): a conduction G = ρ c_p Q from the layout's ``[guide_return]`` ``from`` fluid to the
        segment of ``part`` at height ``at``. Heat leaves the oil at G (T_oil − T_guide); the loop's other legs
        (reserve -> base valve -> bump -> piston) join chambers that the streams already mix."""
        q = float(self.cfg.get("oil.guide_return_ml_s") or 0.0) * 1e-6
        if q <= 0.0:
            return
        if not rule:
            raise ConfigError(f"oil.guide_return_ml_s = {q * 1e6:g}: layout {self.R.name!r} declares no [guide_return] "
                              f"passage (from, part, at); allowed: 0 for this layout")
        where = "guide_return"
        bad = sorted(set(rule) - {"from", "part", "at"})
        if bad or not all(k in rule for k in ("from", "part", "at")):
            raise ConfigError(f"layout {self.R.name!r}: {where}: keys from, part, at required"
                              + (f"; unknown key {bad[0]!r}" if bad else ""))
        fl = self.R.fluids.get(rule["from"])
        if fl is None or fl.kind != "oil":
            raise ConfigError(f"layout {self.R.name!r}: {where}.from = {rule['from']!r}: not an oil space; oil spaces: "
                              f"{', '.join(f.name for f in self.liquids)}")
        part = self.R.parts.get(rule["part"])
        if part is None or not hasattr(part, "segments"):
            raise ConfigError(f"layout {self.R.name!r}: {where}.part = {rule['part']!r}: no such part; parts: "
                              f"{', '.join(self.R.parts)}")
        z = self.ev(rule["at"], where + ".at")
        edges = part.edges + part.frame[0]
        if not edges[0] <= z <= edges[-1]:
            raise ConfigError(f"layout {self.R.name!r}: {where}.at = {z:.6g} m: outside part {part.name!r} "
                              f"({edges[0]:.6g}..{edges[-1]:.6g} m)")
        j = int(min(max(np.searchsorted(edges, z, side="right") - 1, 0), part.segments.n - 1))
        T = self.RETURN_T_REF
        G = float(self.oil.density(T, check=False) * self.oil.specific_heat(T, check=False) * q)
        name = f"{fl.name}-{part.names[j]}.return"
        self.net.add(Conduction(name, fl.name, part.names[j], G))
        self.info["guide_return_W_K"], self.info["guide_return_path"] = G, name

    def _add_convs(self, fluid, walls, method, prm, cols, eps):
        """Convection paths from ``fluid`` to each of ``walls`` (one rule), the overlap rows ``cols`` (columns: numbers
        or arrays over the walls), and with ``eps`` > 0 towards the ambient a radiation path beside each."""
        n = len(walls)
        rows = self.rows.add_block(*cols)
        shared = not get_method(method).reads_wall  # one parameter set for the rule's paths
        if not shared:
            idx = self._vol_index
            prms = [dict(prm, wall=idx[w]) for w in walls]
        else:
            prm = dict(prm)
            prms = [prm] * n  # one parameter set, shared by the rule's paths (never changed after the build)
        fn = fluid.name
        if fluid.kind == "ambient":  # (zip's tuples: name, a, b, method, parameters, row)
            self.conv.extend(zip([f"{w}-{fn}" for w in walls], walls, repeat(fn), repeat(method), prms, rows))
        else:
            self.conv.extend(zip([f"{fn}-{w}" for w in walls], repeat(fn), walls, repeat(method), prms, rows))
        self._conv_blocks.append((method, prms, n, shared))
        if self.radiation and eps > 0 and fluid.kind == "ambient":
            rad_rows = self.rows.add_block(*cols)
            self.rad.extend(zip([f"rad:{w}-{fn}" for w in walls], walls, repeat(fn), repeat(eps), rad_rows))

    # ------------------------------------------------------------ solid contacts
    def _half(self, part, j, side, where, override=None, area=None):
        k = part.material.k
        if override is not None:
            return self.ev(override, where, k=k, L=float(part.segments.lengths[j]), A=area)
        if side in ("top", "bottom"):
            return float(part.segments.lengths[j]) / (2 * k * area)
        return _radial_half(float(part.r_in[j]), float(part.r_out[j]), k, side)

    def _contact(self, rule, where):
        pa, sa = self._part_or_fluid(rule.get("a"), where)
        pb, sb = self._part_or_fluid(rule.get("b"), where)
        if not (hasattr(pa, "segments") and hasattr(pb, "segments")):
            raise ConfigError(f"layout {self.R.name!r}: {where}: a contact joins two parts")
        if {sa, sb} == {"outer", "inner"}:
            self._same_axis(pa, pb, where, "radial contact of")
            return self._radial(pa, sa, pb, sb, rule, where)
        if {sa, sb} <= {"top", "bottom"} and sa != sb:
            i, j = self._face_index(pa, sa, rule.get("a_at"), where), self._face_index(pb, sb, rule.get("b_at"), where)
            A = self.ev(rule["area"], where + ".area")
            R = (self._half(pa, i, sa, where + ".a_half", rule.get("a_half"), A)
                 + self._half(pb, j, sb, where + ".b_half", rule.get("b_half"), A) + self.Rc / A)
            self.net.add(Conduction(f"{pa.names[i]}-{pb.names[j]}", pa.names[i], pb.names[j], 1.0 / R))
            return None
        raise ConfigError(f"layout {self.R.name!r}: {where}: a contact joins outer ~ inner (radial) or top ~ bottom (axial); "
                          f"got {rule.get('a')!r} ~ {rule.get('b')!r}")

    @staticmethod
    def _radial_halves(part, side, idx) -> np.ndarray:
        """Per-length radial half resistances [K m/W] of the segments ``idx`` of ``part`` towards ``side``."""
        # once per distinct (r_in, r_out) bit pattern of the segments (a refined part repeats a few shells ~10^5 times)
        ri, ro = part.r_in[np.asarray(idx).ravel()], part.r_out[np.asarray(idx).ravel()]
        bi, bo = ri.view(np.int64), ro.view(np.int64)
        order = np.lexsort((bo, bi))
        first = np.ones(len(order), dtype=bool)
        first[1:] = (np.diff(bi[order]) != 0) | (np.diff(bo[order]) != 0)
        k = part.material.k
        vals = np.array([_radial_half(a, b, k, side) for a, b in zip(ri[order][first].tolist(), ro[order][first].tolist())],
                        dtype=float)
        out = np.empty(len(order))
        out[order] = vals[np.cumsum(first) - 1]
        return out

    def _pairs(self, pa, pb, wa, wb):
        """(i, j) of the segments of ``pa`` and ``pb`` whose axial intervals (widened by wa, wb) can overlap over the
        stroke, i-major and j ascending: a superset of the pairs with a positive overlap, from sorted edges."""
        x0, x1 = self.R.stroke
        rel = pa.frame[1] - pb.frame[1]
        dmin, dmax = min(rel * x0, rel * x1), max(rel * x0, rel * x1)
        off = pa.frame[0] - pb.frame[0]
        tol = 1e-9 * (1.0 + abs(pa.edges[-1]) + abs(pb.edges[-1]) + abs(off) + abs(dmin) + abs(dmax))
        lo_a, hi_a = pa.edges[:-1] + off - wa, pa.edges[1:] + off + wa
        blo, bhi = pb.edges[:-1] - wb, pb.edges[1:] + wb
        j0 = np.searchsorted(bhi, lo_a + dmin - tol, side="right")
        j1 = np.searchsorted(blo, hi_a + dmax + tol, side="left")
        cnt = np.maximum(j1 - j0, 0)
        I = np.repeat(np.arange(len(cnt)), cnt)
        start = np.cumsum(cnt) - cnt
        return I, j0[I] + (np.arange(len(I)) - start[I])

    def _radial(self, pa, sa, pb, sb, rule, where):
        """Radial contacts of every pair of segments that meet at one radius and can overlap axially: the same
        overlap extrema, filters and resistances as one pair at a time, computed for all candidate pairs at once."""
        ra = pa.r_out if sa == "outer" else pa.r_in
        rb = pb.r_out if sb == "outer" else pb.r_in
        ma, mb = self._moves(pa), self._moves(pb)  # a part the expanding oil pushes slides on the other
        slide = pa.frame[1] != pb.frame[1] or ma != mb
        _, _, wa = self._widen(0.0, 0.0, ma)
        _, _, wb = self._widen(0.0, 0.0, mb)
        I, J = self._pairs(pa, pb, wa, wb)
        keep = np.abs(rb[J] - ra[I]) <= 1e-9 * np.maximum(ra[I], 1e-3)
        I, J = I[keep], J[keep]
        lo_a, hi_a = pa.edges[:-1][I] + pa.frame[0], pa.edges[1:][I] + pa.frame[0]
        blo, bhi = pb.edges[:-1][J] + pb.frame[0], pb.edges[1:][J] + pb.frame[0]
        _, omax = overlap_extrema(lo_a - wa, hi_a + wa, pa.frame[1], blo - wb, pb.frame[1], bhi + wb, pb.frame[1], *self.R.stroke)
        keep = omax > _EPS
        I, J, omax = I[keep], J[keep], omax[keep]
        if not len(I):
            return
        lo_a, hi_a, blo, bhi = lo_a[keep], hi_a[keep], blo[keep], bhi[keep]
        Rl = self._radial_halves(pa, sa, I) + self._radial_halves(pb, sb, J) + self.Rc / (2 * math.pi * ra[I])
        A, B = list(map(pa.names.__getitem__, I.tolist())), list(map(pb.names.__getitem__, J.tolist()))
        names = [f"{a}-{b}" for a, b in zip(A, B)]
        if slide:
            rows = self.rows.add_block(lo_a, hi_a, pa.frame[1], blo, pb.frame[1], bhi, pb.frame[1], 1.0 / Rl, mb, mb, ma)
            self.slide.extend(zip(names, A, B, rows))
        else:
            self.net.extend(build_many(Conduction, name=names, a=A, b=B, G=(omax / Rl).tolist()))

    def _radiation(self, rule, where):
        if not self.radiation:
            for k in ("a", "b"):
                self._part_or_fluid(rule.get(k), where)
            return
        pa, sa = self._part_or_fluid(rule.get("a"), where)
        pb, sb = self._part_or_fluid(rule.get("b"), where)
        fluid = self.R.fluids.get(rule.get("through"))
        self._same_axis(pa, pb, where, "radiation between")
        if fluid is not None:
            self._same_axis(fluid, pa, where, "radiation through")
        if fluid is None or pa.frame[1] != pb.frame[1]:
            raise ConfigError(f"layout {self.R.name!r}: {where}: radiation needs 'through' = a fluid space and two parts of one frame")
        F = self.ev(rule["exchange"], where + ".exchange")
        ra = pa.r_out if sa == "outer" else pa.r_in
        I, J = self._pairs(pa, pb, 0.0, 0.0)  # the segment pairs that face each other (one frame: a fixed overlap)
        lo = np.maximum(pa.edges[:-1][I] + pa.frame[0], pb.edges[:-1][J] + pb.frame[0])
        hi = np.minimum(pa.edges[1:][I] + pa.frame[0], pb.edges[1:][J] + pb.frame[0])
        keep = hi > lo
        I, J, lo, hi = I[keep], J[keep], lo[keep], hi[keep]
        shift = self._shift(fluid)
        dl, dh, _ = self._widen(*shift)
        _, omax = overlap_extrema(lo, hi, pa.frame[1], fluid.lo[0] - dl, fluid.lo[1], fluid.hi[0] + dh, fluid.hi[1], *self.R.stroke)
        keep = omax > _EPS
        I, J, lo, hi = I[keep], J[keep], lo[keep], hi[keep]
        if not len(I):
            return
        perim = self.ev(rule["perimeter"], where + ".perimeter") if "perimeter" in rule else 2 * math.pi * ra[I]
        rows = self.rows.add_block(lo, hi, pa.frame[1], fluid.lo[0], fluid.lo[1], fluid.hi[0], fluid.hi[1], perim, *shift, 0.0)
        na, nb = pa.names, pb.names
        self.rad.extend((f"rad:{na[i]}-{nb[j]}", na[i], nb[j], F, r) for i, j, r in zip(I.tolist(), J.tolist(), rows))

    # ------------------------------------------------------------ streams, power, clamps
    def _streams(self):
        names = [f.name for f in self.liquids]
        self.streams = []
        net_rate = {n: 0.0 for n in names}
        for i, s in enumerate(self.R.rules.get("stream", [])):
            w = f"layout {self.R.name!r}: stream[{i}] {s.get('name')!r}"
            if s.get("from") not in names or s.get("to") not in names or s["from"] == s["to"]:
                raise ConfigError(f"{w}: joins {s.get('from')!r} -> {s.get('to')!r}; a stream joins two different oil spaces "
                                  f"({', '.join(names)})")
            rate = self.ev(s["rate"], f"stream[{i}].rate")
            self.streams.append((s["name"], names.index(s["from"]), names.index(s["to"]), rate))
            net_rate[s["to"]] += rate
            net_rate[s["from"]] -= rate
        for f in self.liquids:  # continuity: the streams must fill and empty every chamber exactly as its volume moves
            if not math.isclose(net_rate[f.name], f.dV_dx, rel_tol=1e-9, abs_tol=1e-12):
                raise ConfigError(f"layout {self.R.name!r}: the streams into {f.name!r} give dV/dx = {net_rate[f.name]:.6g} m^2, its "
                                  f"volume moves by {f.dV_dx:.6g} m^2 (continuity); check the streams' rates")
        for s in self.streams:
            self.net.add(Advection(s[0], names[s[1]], names[s[2]], mdot=0.0))
        for f in self.liquids:
            self.net.add(Source(f"power:{f.name}", f.name, Q=0.0))
        pw = self.R.rules.get("power", {})  # its keys and stream names were checked at load (damper/layouts.py)
        if self.gas is not None and self.cfg.get("force.includes_gas_force") and pw.get("stream") and "gas_force_area" not in pw:
            raise ConfigError(f"force.includes_gas_force = true: layout {self.R.name!r}: power.gas_force_area (the area the gas "
                              f"pushes the rod out by) is not given")
        self.friction_targets = []
        f = self.cfg.get("force")
        if f["friction_deposit"] == "solids" and self.force.friction > 0:
            for ref in pw.get("friction", []):
                part, side = self._part_or_fluid(ref, "power.friction")
                vol = part.names[self._face_index(part, side, None, "power.friction") if side in ("top", "bottom") else 0]
                self.friction_targets.append(vol)
                self.net.add(Source(f"friction:{vol}", vol, Q=0.0))
            if not self.friction_targets:
                raise ConfigError(f"force.friction_deposit = 'solids': layout {self.R.name!r} names no power.friction parts")

    def _classes(self) -> ConvectionClasses:
        """The convection classes of every path, frozen: the columns of ConvectionClasses.add(method, path=i, **prm)
        for i in order, filled rule by rule instead of path by path."""
        classes = ConvectionClasses(len(self.conv))
        i = 0
        for method, prms, n, shared in self._conv_blocks:
            cols = classes.classes.setdefault(method, {k: [] for k in ("path", *prms[0])})
            cols["path"].extend(range(i, i + n))
            if n and (shared or all(q is prms[0] for q in prms)):
                for k, v in prms[0].items():
                    cols[k].extend([v] * n)
            else:
                for k in prms[0]:
                    cols[k].extend(map(itemgetter(k), prms))
            i += n
        classes.freeze()
        return classes

    def _attach(self, group, sig):
        net = self.net
        nc, ns, nr = len(self.conv), len(self.slide), len(self.rad)
        cols = lambda rows: tuple(list(map(itemgetter(k), rows)) for k in range(3))  # noqa: E731
        name, a, b = cols(self.conv)
        net.extend(build_many(Convection, name=name, a=a, b=b, h=group.entries(sig.off_h, sig.off_h + nc),
                              area=group.entries(sig.off_A, sig.off_A + nc)))
        name, a, b = cols(self.slide)
        net.extend(build_many(Conduction, name=name, a=a, b=b, G=group.entries(sig.off_G, sig.off_G + ns)))
        name, a, b = cols(self.rad)
        net.extend(build_many(Radiation, name=name, a=a, b=b, area=group.entries(sig.off_rad, sig.off_rad + nr),
                              exchange_factor=[float(r[3]) for r in self.rad]))
        liq = [f.name for f in self.liquids]
        if self.streams:  # the moved masses: their own small group, asked for at times the coefficients are not needed
            masses = SignalGroup("damper masses", sig.masses, len(self.streams), vectorized_time=True,
                                 step_grid=sig.step_grid, compiled=sig)
        for i, (name, u, d, _) in enumerate(self.streams):
            net.paths[name] = Advection(name, liq[u], liq[d], mdot=group[sig.off_mdot + i], transferred=masses[i])
        for j, ch in enumerate(liq):
            net.paths[f"power:{ch}"] = Source(f"power:{ch}", ch, Q=group[sig.off_src + j])
        for j, vol in enumerate(self.friction_targets):
            net.paths[f"friction:{vol}"] = Source(f"friction:{vol}", vol, Q=group[sig.off_src + len(liq) + j])
        if self.gas is not None:
            species, Rg, cv, m = self.gas_props
            net.volumes[self.gas.name] = Gas(self.gas.name, mass=m, cv=cv, R=Rg, volume=group[sig.off_gas],
                                             volume_rate=group[sig.off_gas + 1])
        self.info.update(n_convection=len(self.conv), n_sliding=len(self.slide), n_radiation=len(self.rad), signal_size=sig.size)
