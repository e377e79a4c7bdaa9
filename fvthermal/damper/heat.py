"""Heat-transfer coefficients of the damper's paths, vectorised over paths and time samples.

Each convection path belongs to one *class*: the registered convection method its ``wets`` rule names
(:mod:`fvthermal.damper.methods`, one module each; docs/model.md §7, one row each). A class evaluates its h
[W/m² K] for all its paths at once with numpy broadcasting over the time samples (shape ``(K, n_paths)``);
:class:`ConvectionClasses` holds the per-class arrays and calls each method. The built-in methods' velocity and
length scales are the choices docs/model.md §7 asks us to state:

=============  =============================================================  ==========================
class          correlation                                                    velocity, length
=============  =============================================================  ==========================
internal       Nu = max(C Re^m Pr^1/3, Nu_lam) (C, m fitted; Nu_lam: laminar   ``vfac |v|``, D_h
               fully developed, Incropera Table 8.2 / 3.66) — rco–pt, rco–rod,
               bco–pt, reco–pt, reco–rt
disc           Nu_D = max(1.05 Re^0.5 Pr^0.36 (Sparrow & Geiger 1985), free   ``vfac |v|``, D
               horizontal plate) — oil–piston, oil–bv, rco–g1, reco–rt1
free_air       horizontal plate in air, hot-up/hot-down by the sign of ΔT     L = D/4
               (rt1 faces down, g2's top up)
free_gas       horizontal plate in the gas (air–g2 faces down, air–reco up)   L = gap/4... (D_h/4)
tube_ext       max(C Re_L^m Pr^1/3 along the moving tube (fitted), fan        ``|v|``, tube length; fan
               cross-flow Churchill–Bernstein, Popiel–Churchill vertical      speed, D_rt,o
               cylinder) — rt lateral – amb
tube_mixed     (option) tube_ext's forced law and free convection combined by     ``|v|``, tube length or the
               Churchill–Usagi, n = 3 (docs/model.md §7.1)                    stroke's restart length
rod_ext        max(Popiel–Churchill vertical cylinder, fan cross-flow)        exposed length, d_r
gap            gas gap: pure conduction (default: Ra_c* ~ 35–174 in a damper,  half gap, log-mean
               docs/data.md §1.7) or ``raithby_hollands`` k_eff/k (>= 1)
               — air–pt, air–rt
=============  =============================================================  ==========================

With ``heat_transfer.correlations = "regime"`` (the ``recommended`` preset) the internal class uses
:func:`correlations.nusselt_internal_regime` (laminar developing / Gnielinski transition blend / turbulent, on the
wetted length L of the chamber at mid-stroke) and the disc class :func:`correlations.nusselt_disc_regime` (a
laminar stagnation-flow branch below Sparrow–Geiger's range); the table above is the ``paper`` choice.

Properties: oil at the chamber's bulk temperature; air at the film
temperature; the gas at its temperature and pressure ``p = m R T / V``.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .methods import get_method, methods
from .methods.base import G_EARTH, _rows, cylinder_nu, plate_nu

__all__ = ["ConvectionClasses", "G_EARTH", "gas_properties"]

_FREE = {"plate": plate_nu, "cylinder": cylinder_nu}


def gas_properties(species, T, p=None):
    """(ν, k, Pr) of air or nitrogen at T [K] (and p [Pa] for ν; air: the standard atmosphere), with μ and k computed
    once: the operations of :func:`correlations.air_kinematic_viscosity` / ``_conductivity`` / ``_prandtl`` (and the
    nitrogen ones), so the same values to the bit (tests/unit/damper/test_signal_fast.py)."""
    mod = "air" if species == "air" else "nitrogen"
    mu = getattr(cr, f"{mod}_dynamic_viscosity")(T, check=False)
    rho = cr.air_density(T, check=False) if p is None else getattr(cr, f"{mod}_density")(T, p, check=False)
    k = getattr(cr, f"{mod}_conductivity")(T, check=False)
    return mu / rho, k, mu * getattr(cr, f"{mod}_specific_heat")(T, check=False) / k


class ConvectionClasses:
    """Per-class index arrays and parameters; :meth:`h` fills h for every convection path.

    ``arr[cls]`` holds the columns of the paths of method ``cls`` (``path``: their indices among the convection
    paths, one entry per parameter); ``method[cls]`` the method object; ``order``: the classes in the registry's order.
    """

    def __init__(self, n_paths: int):
        self.n = n_paths
        self.classes = {}

    def add(self, cls: str, **params):
        get_method(cls)
        self.classes.setdefault(cls, {k: [] for k in params})
        for k, v in params.items():
            self.classes[cls][k].append(v)

    def freeze(self):
        reg = [m.name for m in methods()]
        order = sorted(self.classes, key=lambda c: (reg.index(c) if c in reg else len(reg), c))
        self.method = {c: get_method(c) for c in order}
        self.arr = {c: {k: np.asarray(v) for k, v in self.classes[c].items()} for c in order}
        for c, m in self.method.items():
            m.freeze(self.arr[c])
        # air-film properties are evaluated once per call for every wall facing the ambient air, and the air-side
        # quantities of every such path (the classes one after the other: air_slot) at once
        air = [c for c in self.arr if self.method[c].faces_air]
        self.amb_walls = np.unique(np.concatenate([self.arr[c]["wall"] for c in air])) if air else np.zeros(0, int)
        self.air_pos = np.searchsorted(self.amb_walls, np.concatenate([self.arr[c]["wall"] for c in air])) if air else None
        self.air_L3 = np.concatenate([self.arr[c]["L"] ** 3 for c in air]) if air else None
        ends = np.cumsum([0] + [len(self.arr[c]["path"]) for c in air])
        self.air_slot = {c: slice(int(a), int(b)) for c, a, b in zip(air, ends[:-1], ends[1:])}
        for p in self.arr.values():  # where :meth:`h` writes a class: a slice where its paths are consecutive
            i = p["path"]
            p["slot"] = slice(int(i[0]), int(i[-1]) + 1) if len(i) and np.array_equal(i, np.arange(i[0], i[-1] + 1)) else i

    @property
    def MOVING(self) -> tuple:
        """The classes whose h reads the stroke speed |v(t)|; the others depend on the temperatures only."""
        return tuple(c for c, m in self.method.items() if m.moving)

    def air(self, ctx, cls):
        """(T_wall, T_film, nu, k, Pr, Ra_L) of the paths of one class facing the ambient air: the film properties of
        every such wall and the Rayleigh numbers g/T_f |T_w - T_amb| L³/ν² Pr of every such path once per call."""
        if ctx.air is None:
            Tw = ctx.T[self.amb_walls]
            Tf = 0.5 * (Tw + ctx.T_amb)
            nu, k, Pr = gas_properties("air", Tf)
            a = G_EARTH / Tf * np.abs(Tw - ctx.T_amb)
            j = self.air_pos
            Tw, Tf, nu, k, Pr, a = Tw[j], Tf[j], nu[j], k[j], Pr[j], a[j]
            ctx.air = (Tw, Tf, nu, k, Pr, a * self.air_L3 / nu**2 * Pr)
        sl = self.air_slot[cls]
        return tuple(a[sl] for a in ctx.air)

    def free(self, ctx, cls):
        """Nu_L of the free convection of class ``cls`` at the context (computed with :meth:`free_nu` once per
        context: every class of its shape at once when :meth:`h` asks first)."""
        cache = getattr(ctx, "free", None)
        if cache is None or cls not in cache:
            got = self.free_nu(ctx, (cls,))
            if cache is None:
                cache = {}
                ctx.free = cache
            cache.update(got)
        return cache[cls]

    def h(self, ctx) -> np.ndarray:
        """h [W/m² K] of every convection path, shape (K, n): :meth:`class_h` of every class, the free convection of
        all plates in one correlation call and of all cylinders in another (elementwise: the same values)."""
        out = np.zeros((ctx.K, self.n))
        ctx.free = self.free_nu(ctx, self.arr)
        for cls, p in self.arr.items():
            out[:, p["slot"]] = self.class_h(cls, ctx)
        return out

    def free_nu(self, ctx, classes) -> dict:
        """Nu_L of the free convection of each of ``classes`` that has one (a method's ``free``: plates, cylinders)."""
        out = {}
        for kind, corr in _FREE.items():
            cs = [c for c in self.arr if c in classes and self.method[c].free == kind]
            if len(cs) == 1:
                out[cs[0]] = corr(*self.method[cs[0]].free_input(ctx, self.arr[cs[0]], self))
            elif cs:
                Nu = corr(*[np.concatenate(a) for a in zip(*[self.method[c].free_input(ctx, self.arr[c], self) for c in cs])])
                i = 0
                for c in cs:
                    j = i + len(self.arr[c]["path"])
                    out[c] = Nu[i:j]
                    i = j
        return out

    def columns(self, cls):
        """(n_columns, column of each path) of class ``cls``: its distinct h(t) (the averager's unit)."""
        return self.method[cls].columns(self.arr[cls])

    def h_columns(self, cls, ctx) -> np.ndarray:
        """h of each distinct column of class ``cls``, (K, n_columns)."""
        return self.method[cls].h_columns(ctx, self.arr[cls], self)

    def class_h(self, cls, ctx, Nu_free=None) -> np.ndarray:
        """h [W/m² K] of the paths of one class (in the order of its ``path`` array), shape (K, n_class); ``Nu_free``:
        its free-convection Nu_L from :meth:`free_nu` (computed here if not given)."""
        if Nu_free is not None:
            if getattr(ctx, "free", None) is None:
                ctx.free = {}
            ctx.free[cls] = Nu_free
        p = self.arr[cls]
        return _rows(np.asarray(self.method[cls].h(ctx, p, self)), ctx.K, len(p["path"]))

    def outside_range(self, cls, ctx):
        """Per path of class ``cls``: the fraction of the context's samples outside its law's range (or None)."""
        return self.method[cls].outside_range(ctx, self.arr[cls], self)
