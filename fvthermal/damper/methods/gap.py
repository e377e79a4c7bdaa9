"""``gap``: the gas gap between two tubes (docs/model.md §7, class gap).

Pure conduction across the narrow gap (default ``heat_transfer.gas_gap = "conduction"``: Ra_c* ≈ 35–174 in a
damper, docs/data.md §1.7) or Raithby–Hollands k_eff/k (``"raithby_hollands"``), h = 2 k ratio / (D ln r): the
log-mean form per unit area of the surface of diameter ``D`` (``lnr`` = ln(D_o/D_i), ``Lc`` the half gap).
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import G_EARTH, ConvectionMethod

__all__ = ["Gap"]


class Gap(ConvectionMethod):
    name = "gap"
    params = {"Lc": None, "D_i": None, "D_o": None, "D": None, "lnr": None}
    constants = {"gap_model": ("gas_gap", "conduction")}
    group = "gas_gap"
    reads_wall = True
    fluid = "gas"
    doc = "conduction across the gas gap, or Raithby–Hollands k_eff/k"

    def _Ra_L(self, ctx, p):
        Tw, Tg = ctx.T[p["wall"]], ctx.T_gas
        return G_EARTH / Tg * np.abs(Tw - Tg) * 2 * p["Lc"]**3 / ctx.gas_nu**2 * ctx.gas_Pr

    def h(self, ctx, p, cl=None):
        k = ctx.gas_k
        if ctx.gap_model == "raithby_hollands":
            ratio = cr.conductivity_ratio_concentric_annulus_raithby_hollands(
                np.maximum(self._Ra_L(ctx, p), 1e-9), ctx.gas_Pr, p["D_i"], p["D_o"], check=False)
        else:  # pure conduction across the narrow gap (docs/data.md §1.7: Ra_c* ~ 35-174, Nu ~ 1)
            ratio = 1.0
        return ctx.scale[self.group] * 2 * k * ratio / (p["D"] * p["lnr"])

    def outside_range(self, ctx, p, cl=None):
        """Conduction: the fraction with Ra_c* above Raithby–Hollands' conduction limit (100: convection sets in);
        Raithby–Hollands: its published range (Ra_c* <= 10⁷, Pr 0.7–6000)."""
        n = len(p["path"])
        Ra_c = np.broadcast_to(cr.rayleigh_modified_concentric_annulus(self._Ra_L(ctx, p), p["D_i"], p["D_o"], check=False),
                               (ctx.K, n))
        if ctx.gap_model == "raithby_hollands":
            return np.asarray(cr.fraction_outside_validity("conductivity_ratio_concentric_annulus_raithby_hollands", axis=0,
                                                           **{"Ra_c*": Ra_c, "Pr": np.broadcast_to(ctx.gas_Pr, Ra_c.shape)}))
        return (Ra_c > cr.RAITHBY_HOLLANDS_RA_CONDUCTION).mean(axis=0)
