"""``internal``: forced oil flow along a bore or annulus (docs/model.md §7, class internal).

``paper``: the fitted power law Nu = C Re^m Pr^(1/3) (:func:`correlations.nusselt_fitted_power_law`; C, m:
``heat_transfer.internal_C/_m``) floored by the laminar fully developed Nu (``floor``: Incropera Table 8.2 / 3.66).
``regime`` (``heat_transfer.correlations``): :func:`correlations.nusselt_internal_regime` (laminar developing /
transition / Gnielinski, on the wetted length ``L``). Velocity ``vfac |v|``, length the hydraulic diameter ``D``.
The paths of a refined part share h: each distinct parameter set is evaluated once.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import ConvectionMethod, fraction_where

__all__ = ["Internal"]


class Internal(ConvectionMethod):
    name = "internal"
    params = {"D": None, "vfac": 1.0, "floor": None, "L": 0.0}  # L: wetted length (default: the fluid's at x = 0)
    constants = {"C_int": ("internal_C", 0.023), "m_int": ("internal_m", 0.8), "correlations": ("correlations", "paper")}
    group = "internal"
    moving = True
    reads_wall = False
    fluid = "oil"
    doc = "fitted power law with a laminar floor (paper) or the regime-aware internal correlation"

    def complete(self, prm, rule, fluid, compiler=None):
        if "L" not in rule:
            prm["L"] = float(fluid.length(0.0))
        return prm

    def freeze(self, p):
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

    def columns(self, p):
        return len(p["u_D"]), p["u_inv"]

    def _Re_Pr(self, ctx, p):
        ci = p["u_chamber"]
        nu, k, Pr = ctx.oil_nu[ci], ctx.oil_k[ci], ctx.oil_Pr[ci]
        return p["u_vfac"] * np.abs(ctx.v) * p["u_D"] / nu, Pr, k

    def h_columns(self, ctx, p, cl=None):
        """h of each distinct parameter set, (K, U); path j has column ``u_inv[j]``."""
        Re, Pr, k = self._Re_Pr(ctx, p)
        if ctx.correlations == "regime":  # laminar (developing) / transition / turbulent (docs/model.md §7)
            Nu = cr.nusselt_internal_regime(Re, Pr, p["u_L"], p["u_D"], Nu_fd=p["u_floor"], check=False)
        else:  # the paper's fitted Colburn form with the laminar floor
            Nu = np.maximum(cr.nusselt_fitted_power_law(Re, Pr, ctx.C_int, ctx.m_int, check=False), p["u_floor"])
        return ctx.scale[self.group] * Nu * k / p["u_D"]

    def h(self, ctx, p, cl=None):
        return self.h_columns(ctx, p)[:, p["u_inv"]]

    def outside_range(self, ctx, p, cl=None):
        Re, Pr, _ = self._Re_Pr(ctx, p)
        Re = Re[:, p["u_inv"]]
        Pr = np.broadcast_to(Pr[p["u_inv"]], Re.shape)
        if ctx.correlations == "regime":
            return cr.fraction_outside_validity("nusselt_internal_regime", axis=0, Re=Re, Pr=Pr)
        # only where the fitted law (Colburn's form) beats the laminar floor does it set h
        sets = cr.nusselt_fitted_power_law(Re, Pr, ctx.C_int, ctx.m_int, check=False) > p["u_floor"][p["u_inv"]]
        lam_out = (~sets) & (Re > 2300.0)  # the fully developed laminar floor beyond laminar flow
        return fraction_where("nusselt_turbulent_colburn", sets, Re=Re, Pr=Pr) + lam_out.mean(axis=0)
