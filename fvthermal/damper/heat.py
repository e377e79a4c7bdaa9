"""Heat-transfer coefficients of the damper's paths, vectorised over paths and time samples.

Each convection path belongs to one *class* (docs/model.md §7, one row each); a
class evaluates its h [W/m² K] for all its paths at once with numpy
broadcasting over the time samples (shape ``(K, n_paths)``). The velocity
and length scales are the choices docs/model.md §7 asks us to state:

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

__all__ = ["ConvectionClasses", "G_EARTH"]

G_EARTH = 9.80665


def gas_properties(species, T, p=None):
    """(ν, k, Pr) of air or nitrogen at T [K] (and p [Pa] for ν; air: the standard atmosphere), with μ and k computed
    once: the operations of :func:`correlations.air_kinematic_viscosity` / ``_conductivity`` / ``_prandtl`` (and the
    nitrogen ones), so the same values to the bit (tests/unit/damper/test_signal_fast.py)."""
    mod = "air" if species == "air" else "nitrogen"
    mu = getattr(cr, f"{mod}_dynamic_viscosity")(T, check=False)
    rho = cr.air_density(T, check=False) if p is None else getattr(cr, f"{mod}_density")(T, p, check=False)
    k = getattr(cr, f"{mod}_conductivity")(T, check=False)
    return mu / rho, k, mu * getattr(cr, f"{mod}_specific_heat")(T, check=False) / k


def _rows(h, K, n):
    """``h`` (n,) or (K, n) as a (K, n) array (a view)."""
    if h.ndim == 1 and K == 1:
        return h[None]
    return h if h.shape == (K, n) else np.broadcast_to(h, (K, n))


class ConvectionClasses:
    """Per-class index arrays and parameters; :meth:`h` fills h for every convection path."""

    def __init__(self, n_paths: int):
        self.n = n_paths
        self.classes = {}

    def add(self, cls: str, **params):
        self.classes.setdefault(cls, {k: [] for k in params})
        for k, v in params.items():
            self.classes[cls][k].append(v)

    def freeze(self):
        self.arr = {c: {k: np.asarray(v) for k, v in p.items()} for c, p in self.classes.items()}
        # internal-flow paths of a refined part share h: evaluate each distinct parameter set once
        if "internal" in self.arr:
            p = self.arr["internal"]
            # the distinct rows of (chamber, D, vfac, floor, L) in lexicographic order, as np.unique(axis=0) gives them:
            # each column coded by its sorted distinct values, the codes combined most significant first
            cols = [np.asarray(p[k], dtype=float) for k in ("chamber", "D", "vfac", "floor", "L")]
            code = np.zeros(len(cols[0]), dtype=np.int64)
            values = []
            for c in cols:
                u, inv_c = np.unique(c, return_inverse=True)
                values.append(u)
                code = code * len(u) + inv_c.ravel()
            ucode, inv = np.unique(code, return_inverse=True)
            digits = []
            for u in reversed(values):  # decode the combined codes column by column
                digits.append(u[ucode % len(u)])
                ucode = ucode // len(u)
            ch, D, vfac, floor, L = reversed(digits)
            p["u_chamber"], p["u_D"], p["u_vfac"], p["u_floor"], p["u_L"] = ch.astype(int), D, vfac, floor, L
            p["u_inv"] = inv.ravel()
        # air-film properties are evaluated once per call for every wall facing the ambient air, and the air-side
        # quantities of every such path (the classes one after the other: air_slot) at once
        air = [c for c in ("free_air", "tube_ext", "rod_ext") if c in self.arr]
        self.amb_walls = np.unique(np.concatenate([self.arr[c]["wall"] for c in air])) if air else np.zeros(0, int)
        self.air_pos = np.searchsorted(self.amb_walls, np.concatenate([self.arr[c]["wall"] for c in air])) if air else None
        self.air_L3 = np.concatenate([self.arr[c]["L"] ** 3 for c in air]) if air else None
        ends = np.cumsum([0] + [len(self.arr[c]["path"]) for c in air])
        self.air_slot = {c: slice(int(a), int(b)) for c, a, b in zip(air, ends[:-1], ends[1:])}
        for p in self.arr.values():  # where :meth:`h` writes a class: a slice where its paths are consecutive
            i = p["path"]
            p["slot"] = slice(int(i[0]), int(i[-1]) + 1) if len(i) and np.array_equal(i, np.arange(i[0], i[-1] + 1)) else i

    def _air(self, ctx, cls):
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

    #: classes whose h reads the stroke speed |v(t)|; the others depend on the temperatures only
    MOVING = ("internal", "disc", "tube_ext")
    #: the classes whose free convection is a horizontal plate, and those whose is a vertical cylinder (Popiel–Churchill)
    PLATES, CYLINDERS = ("disc", "free_air", "free_gas"), ("tube_ext", "rod_ext")

    def h(self, ctx) -> np.ndarray:
        """h [W/m² K] of every convection path, shape (K, n): :meth:`class_h` of every class, the free convection of
        all plates in one correlation call and of all cylinders in another (elementwise: the same values)."""
        out = np.zeros((ctx.K, self.n))
        free = self.free_nu(ctx, self.arr)
        for cls, p in self.arr.items():
            out[:, p["slot"]] = self.class_h(cls, ctx, free.get(cls))
        return out

    def _free_input(self, cls, ctx):
        """The free-convection inputs of one class at the temperatures (1-D over its paths): a plate's
        ``(Ra, unstable)`` (a hot face up or a cold face down), a cylinder's ``(Ra, Pr, L, D)``."""
        p, T = self.arr[cls], ctx.T
        if cls == "disc":
            ci = p["chamber"]
            dT = T[p["wall"]] - T[p["fluid"]]
            L = p["D"] / 4
            return G_EARTH * ctx.oil_beta[ci] * np.abs(dT) * L**3 / ctx.oil_nu[ci]**2 * ctx.oil_Pr[ci], p["up"] == (dT > 0)
        if cls == "free_gas":
            Tw, Tg = T[p["wall"]], ctx.T_gas
            return G_EARTH / Tg * np.abs(Tw - Tg) * p["L"]**3 / ctx.gas_nu**2 * ctx.gas_Pr, p["up"] == (Tw > Tg)
        Tw, Tf, nu, k, Pr, Ra = self._air(ctx, cls)
        if cls == "free_air":
            return Ra, p["up"] == (Tw > ctx.T_amb)
        return np.maximum(Ra, 1e-6), Pr, p["L"], p["D"]

    def free_nu(self, ctx, classes) -> dict:
        """Nu_L of the free convection of each of ``classes`` that has one (:attr:`PLATES`, :attr:`CYLINDERS`)."""
        out = {}
        for kind, corr in ((self.PLATES, _plate_nu), (self.CYLINDERS, _cylinder_nu)):
            cs = [c for c in kind if c in classes and c in self.arr]
            if len(cs) == 1:
                out[cs[0]] = corr(*self._free_input(cs[0], ctx))
            elif cs:
                Nu = corr(*[np.concatenate(a) for a in zip(*[self._free_input(c, ctx) for c in cs])])
                i = 0
                for c in cs:
                    j = i + len(self.arr[c]["path"])
                    out[c] = Nu[i:j]
                    i = j
        return out

    def internal_unique(self, ctx) -> np.ndarray:
        """h of each distinct internal-flow parameter set, (K, U); path j of the class has column ``u_inv[j]``."""
        p = self.arr["internal"]
        ci = p["u_chamber"]
        nu, k, Pr = ctx.oil_nu[ci], ctx.oil_k[ci], ctx.oil_Pr[ci]
        Re = p["u_vfac"] * np.abs(ctx.v) * p["u_D"] / nu
        if ctx.correlations == "regime":  # laminar (developing) / transition / turbulent (docs/model.md §7)
            Nu = cr.nusselt_internal_regime(Re, Pr, p["u_L"], p["u_D"], Nu_fd=p["u_floor"], check=False)
        else:  # the paper's fitted Colburn form with the laminar floor
            Nu = np.maximum(ctx.C_int * Re ** ctx.m_int * Pr ** (1 / 3), p["u_floor"])
        return ctx.scale["internal"] * Nu * k / p["u_D"]

    def class_h(self, cls, ctx, Nu_free=None) -> np.ndarray:
        """h [W/m² K] of the paths of one class (in the order of its ``path`` array), shape (K, n_class); ``Nu_free``:
        its free-convection Nu_L from :meth:`free_nu` (computed here if not given)."""
        K = ctx.K
        p = self.arr[cls]
        n = len(p["path"])
        hs = ctx.scale
        if cls == "internal":
            return self.internal_unique(ctx)[:, p["u_inv"]]
        if Nu_free is None and (cls in self.PLATES or cls in self.CYLINDERS):
            Nu_free = self.free_nu(ctx, (cls,))[cls]
        if cls == "disc":
            ci = p["chamber"]
            nu, k, Pr = ctx.oil_nu[ci], ctx.oil_k[ci], ctx.oil_Pr[ci]
            D = p["D"]
            Re = p["vfac"] * np.abs(ctx.v) * D / nu
            if ctx.correlations == "regime":  # a laminar stagnation-flow branch below Sparrow-Geiger's range
                Nu_f = cr.nusselt_disc_regime(Re, Pr, check=False)
            else:
                Nu_f = cr.nusselt_disc_in_uniform_stream(Re, Pr, check=False)
            return _rows(hs["disc"] * np.maximum(Nu_f * k / D, Nu_free * k / (D / 4)), K, n)
        if cls == "free_air":
            k = self._air(ctx, cls)[3]
            return _rows(hs["free"] * (Nu_free * k / p["L"]), K, n)
        if cls == "free_gas":
            return _rows(hs["free"] * Nu_free * ctx.gas_k / p["L"], K, n)
        if cls == "tube_ext":
            Tw, Tf, nu, k, Pr, _ = self._air(ctx, cls)
            L, D = p["L"], p["D"]
            Re_L = np.abs(ctx.v) * L / nu
            h = ctx.C_ext * Re_L ** ctx.m_ext * Pr ** (1 / 3) * k / L
            if ctx.fan > 0:
                h = np.maximum(h, cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D)
            return _rows(hs["external"] * np.maximum(h, Nu_free * k / L), K, n)
        if cls == "rod_ext":
            Tw, Tf, nu, k, Pr, _ = self._air(ctx, cls)
            L, D = p["L"], p["D"]
            h = Nu_free * k / L
            if ctx.fan > 0:
                h = np.maximum(h, cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D)
            return _rows(hs["free"] * h, K, n)
        if cls == "gap":
            Tw = ctx.T[p["wall"]]
            Tg = ctx.T_gas
            k = ctx.gas_k
            Lc = p["Lc"]
            if ctx.gap_model == "raithby_hollands":
                Ra_L = G_EARTH / Tg * np.abs(Tw - Tg) * 2 * Lc**3 / ctx.gas_nu**2 * ctx.gas_Pr
                ratio = cr.conductivity_ratio_concentric_annulus_raithby_hollands(
                    np.maximum(Ra_L, 1e-9), ctx.gas_Pr, p["D_i"], p["D_o"], check=False)
            else:  # pure conduction across the narrow gap (docs/data.md §1.7: Ra_c* ~ 35-174, Nu ~ 1)
                ratio = 1.0
            return _rows(hs["gas_gap"] * 2 * k * ratio / (p["D"] * p["lnr"]), K, n)
        raise ValueError(cls)  # pragma: no cover - guarded by add()


def _plate_nu(Ra, unstable):
    """Horizontal plates (McAdams; docs/model.md §7): the unstable form where ``unstable``, else the stable one."""
    return cr.nusselt_horizontal_plate(Ra, "up", unstable, check=False)


def _cylinder_nu(Ra, Pr, L, D):
    """Vertical cylinders, Popiel–Churchill (docs/model.md §7)."""
    return cr.nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D, check=False)
