"""``tube_ext``: the moving reserve tube's outside in air (docs/model.md §7, class tube_ext).

The paper's fitted power law along the moving tube, Nu_L = C Re_L^m Pr^(1/3) (:func:`correlations.
nusselt_fitted_power_law`; C, m: ``heat_transfer.external_C/_m``, derived from the laminar flat plate 0.664/0.5),
Re_L = |v| L/ν; with a fan (``fan_air_speed_m_s`` > 0) the larger of it and Churchill–Bernstein cross-flow; floored
by Popiel–Churchill free convection of a vertical cylinder (length ``L``, diameter ``D``).
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import ConvectionMethod, fraction_where

__all__ = ["TubeExt"]


class TubeExt(ConvectionMethod):
    name = "tube_ext"
    params = {"L": None, "D": None}
    constants = {"C_ext": ("external_C", 0.664), "m_ext": ("external_m", 0.5), "fan": ("fan_air_speed_m_s", 0.0)}
    group = "external"
    moving = True
    reads_wall = True
    faces_air = True
    free = "cylinder"
    doc = "fitted power law along the moving tube, floored by free convection of a vertical cylinder"

    def free_input(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        return np.maximum(Ra, 1e-6), Pr, p["L"], p["D"]

    def forced(self, ctx, p, nu, k, Pr):
        """h [W/m² K] of the forced law (the fitted law, or the fan's cross-flow where larger)."""
        L, D = p["L"], p["D"]
        Re_L = np.abs(ctx.v) * L / nu
        h = cr.nusselt_fitted_power_law(Re_L, Pr, ctx.C_ext, ctx.m_ext, check=False) * k / L
        if ctx.fan > 0:
            h = np.maximum(h, cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D)
        return h

    def h(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, _ = cl.air(ctx, self.name)
        h = self.forced(ctx, p, nu, k, Pr)
        return ctx.scale[self.group] * np.maximum(h, cl.free(ctx, self.name) * k / p["L"])

    def outside_range(self, ctx, p, cl):
        """The law that sets h at each sample, against the range of the law it comes from: the fitted law against
        the laminar flat plate's (Re_L <= 5·10⁵, Pr >= 0.6: C, m are the flat plate's 0.664, 1/2 refitted; docs/model.md
        §7), the fan's cross-flow against Churchill–Bernstein's, the free-convection floor against Popiel–Churchill's."""
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        L, D = p["L"], p["D"]
        K, n = ctx.K, len(p["path"])
        Re_L = np.broadcast_to(np.abs(ctx.v) * L / nu, (K, n))
        h_fit = np.broadcast_to(cr.nusselt_fitted_power_law(Re_L, Pr, ctx.C_ext, ctx.m_ext, check=False) * k / L, (K, n))
        h_free = np.broadcast_to(cl.free(ctx, self.name) * k / L, (K, n))
        Pr2 = np.broadcast_to(Pr, (K, n))
        if ctx.fan > 0:
            Re_D = np.broadcast_to(ctx.fan * D / nu, (K, n))
            h_fan = np.broadcast_to(cr.nusselt_cylinder_churchill_bernstein(Re_D, Pr, check=False) * k / D, (K, n))
        else:
            Re_D, h_fan = None, np.zeros((K, n))
        fit = (h_fit >= h_fan) & (h_fit >= h_free)
        fan = ~fit & (h_fan >= h_free) & (ctx.fan > 0)
        free = ~fit & ~fan
        f = fraction_where("nusselt_flat_plate_laminar", fit, Re=Re_L, Pr=Pr2)
        if Re_D is not None:
            f = f + fraction_where("nusselt_cylinder_churchill_bernstein", fan, **{"Re*Pr": Re_D * Pr2})
        return f + fraction_where("nusselt_vertical_cylinder_popiel_churchill", free, Ra=np.broadcast_to(Ra, (K, n)),
                                  Pr=Pr2, **{"L/D": np.broadcast_to(L / D, (K, n))})
