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


def _free_plate(Ra, faces_up, hotter):
    up = cr.nusselt_horizontal_plate(Ra, "up", hotter, check=False)
    down = cr.nusselt_horizontal_plate(Ra, "down", hotter, check=False)
    return np.where(faces_up, up, down)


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
            keys = np.stack([p["chamber"], p["D"], p["vfac"], p["floor"], p["L"]], axis=1)
            uniq, inv = np.unique(keys, axis=0, return_inverse=True)
            p["u_chamber"], p["u_D"], p["u_vfac"], p["u_floor"], p["u_L"] = (uniq[:, 0].astype(int), uniq[:, 1], uniq[:, 2],
                                                                             uniq[:, 3], uniq[:, 4])
            p["u_inv"] = inv.ravel()
        # air-film properties are evaluated once per call for every wall facing the ambient air
        walls = [self.arr[c]["wall"] for c in ("free_air", "tube_ext", "rod_ext") if c in self.arr]
        self.amb_walls = np.unique(np.concatenate(walls)) if walls else np.zeros(0, int)
        for c in ("free_air", "tube_ext", "rod_ext"):
            if c in self.arr:
                self.arr[c]["amb_pos"] = np.searchsorted(self.amb_walls, self.arr[c]["wall"])

    def _air(self, ctx, p):
        """(T_wall, T_film, nu, k, Pr) of the ambient-facing walls of one class."""
        if ctx.air is None:
            Tw = ctx.T[self.amb_walls]
            Tf = 0.5 * (Tw + ctx.T_amb)
            ctx.air = (Tw, Tf, cr.air_kinematic_viscosity(Tf, check=False), cr.air_conductivity(Tf, check=False),
                       cr.air_prandtl(Tf, check=False))
        j = p["amb_pos"]
        return tuple(a[j] for a in ctx.air)

    #: classes whose h reads the stroke speed |v(t)|; the others depend on the temperatures only
    MOVING = ("internal", "disc", "tube_ext")

    def h(self, ctx) -> np.ndarray:
        """h [W/m² K] of every convection path, shape (K, n)."""
        out = np.zeros((ctx.K, self.n))
        for cls, p in self.arr.items():
            out[:, p["path"]] = self.class_h(cls, ctx)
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

    def class_h(self, cls, ctx) -> np.ndarray:
        """h [W/m² K] of the paths of one class (in the order of its ``path`` array), shape (K, n_class)."""
        K = ctx.K
        p = self.arr[cls]
        idx = p["path"]
        av = np.abs(ctx.v)  # (K, 1)
        T = ctx.T
        hs = ctx.scale
        if cls == "internal":
            return self.internal_unique(ctx)[:, p["u_inv"]]
        if cls == "disc":
            ci = p["chamber"]
            nu, k, Pr, beta = ctx.oil_nu[ci], ctx.oil_k[ci], ctx.oil_Pr[ci], ctx.oil_beta[ci]
            D = p["D"]
            Re = p["vfac"] * av * D / nu
            if ctx.correlations == "regime":  # a laminar stagnation-flow branch below Sparrow-Geiger's range
                Nu_f = cr.nusselt_disc_regime(Re, Pr, check=False)
            else:
                Nu_f = cr.nusselt_disc_in_uniform_stream(Re, Pr, check=False)
            dT = T[p["wall"]] - T[p["fluid"]]
            L = D / 4
            Ra = G_EARTH * beta * np.abs(dT) * L**3 / nu**2 * Pr
            Nu_free = _free_plate(Ra, p["up"], dT > 0)
            return np.broadcast_to(hs["disc"] * np.maximum(Nu_f * k / D, Nu_free * k / L), (K, len(idx)))
        if cls == "free_air":
            Tw, Tf, nu, k, Pr = self._air(ctx, p)
            L = p["L"]
            Ra = G_EARTH / Tf * np.abs(Tw - ctx.T_amb) * L**3 / nu**2 * Pr
            Nu = _free_plate(Ra, p["up"], Tw > ctx.T_amb)
            return np.broadcast_to(hs["free"] * (Nu * k / L), (K, len(idx)))
        if cls == "free_gas":
            Tw = T[p["wall"]]
            Tg = ctx.T_gas
            nu, k, Pr = ctx.gas_nu, ctx.gas_k, ctx.gas_Pr
            L = p["L"]
            Ra = G_EARTH / Tg * np.abs(Tw - Tg) * L**3 / nu**2 * Pr
            Nu = _free_plate(Ra, p["up"], Tw > Tg)
            return np.broadcast_to(hs["free"] * Nu * k / L, (K, len(idx)))
        if cls == "tube_ext":
            Tw, Tf, nu, k, Pr = self._air(ctx, p)
            L, D = p["L"], p["D"]
            Re_L = av * L / nu
            h_ax = ctx.C_ext * Re_L ** ctx.m_ext * Pr ** (1 / 3) * k / L
            h = h_ax
            if ctx.fan > 0:
                h_fan = cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D
                h = np.maximum(h, h_fan)
            Ra = G_EARTH / Tf * np.abs(Tw - ctx.T_amb) * L**3 / nu**2 * Pr
            Ra = np.maximum(Ra, 1e-6)
            h_free = cr.nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D, check=False) * k / L
            return np.broadcast_to(hs["external"] * np.maximum(h, h_free), (K, len(idx)))
        if cls == "rod_ext":
            Tw, Tf, nu, k, Pr = self._air(ctx, p)
            L, D = p["L"], p["D"]
            Ra = np.maximum(G_EARTH / Tf * np.abs(Tw - ctx.T_amb) * L**3 / nu**2 * Pr, 1e-6)
            h = cr.nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D, check=False) * k / L
            if ctx.fan > 0:
                h = np.maximum(h, cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D)
            return np.broadcast_to(hs["free"] * h, (K, len(idx)))
        if cls == "gap":
            Tw = T[p["wall"]]
            Tg = ctx.T_gas
            k = ctx.gas_k
            Lc = p["Lc"]
            if ctx.gap_model == "raithby_hollands":
                Ra_L = G_EARTH / Tg * np.abs(Tw - Tg) * 2 * Lc**3 / ctx.gas_nu**2 * ctx.gas_Pr
                ratio = cr.conductivity_ratio_concentric_annulus_raithby_hollands(
                    np.maximum(Ra_L, 1e-9), ctx.gas_Pr, p["D_i"], p["D_o"], check=False)
            else:  # pure conduction across the narrow gap (docs/data.md §1.7: Ra_c* ~ 35-174, Nu ~ 1)
                ratio = 1.0
            return np.broadcast_to(hs["gas_gap"] * 2 * k * ratio / (p["D"] * p["lnr"]), (K, len(idx)))
        raise ValueError(cls)  # pragma: no cover - guarded by add()
