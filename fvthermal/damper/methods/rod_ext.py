"""``rod_ext``: the exposed piston rod in air (docs/model.md §7, class rod_ext).

Popiel–Churchill free convection of a vertical cylinder (exposed length ``L``, diameter ``D``); with a fan the larger
of it and Churchill–Bernstein cross-flow.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import ConvectionMethod, fraction_where

__all__ = ["RodExt"]


class RodExt(ConvectionMethod):
    name = "rod_ext"
    params = {"L": None, "D": None}
    constants = {"fan": ("fan_air_speed_m_s", 0.0)}
    group = "free"
    reads_wall = True
    faces_air = True
    free = "cylinder"
    doc = "free convection of a vertical cylinder (Popiel–Churchill), or a fan's cross-flow"

    def free_input(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        return np.maximum(Ra, 1e-6), Pr, p["L"], p["D"]

    def h(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, _ = cl.air(ctx, self.name)
        L, D = p["L"], p["D"]
        h = cl.free(ctx, self.name) * k / L
        if ctx.fan > 0:
            h = np.maximum(h, cr.nusselt_cylinder_churchill_bernstein(ctx.fan * D / nu, Pr, check=False) * k / D)
        return ctx.scale[self.group] * h

    def outside_range(self, ctx, p, cl):
        """Popiel–Churchill's range where free convection sets h, Churchill–Bernstein's where the fan's does."""
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        L, D = p["L"], p["D"]
        K, n = ctx.K, len(p["path"])
        h_free = np.broadcast_to(cl.free(ctx, self.name) * k / L, (K, n))
        Pr2 = np.broadcast_to(Pr, (K, n))
        fan = np.zeros((K, n), dtype=bool)
        f = np.zeros(n)
        if ctx.fan > 0:
            Re_D = np.broadcast_to(ctx.fan * D / nu, (K, n))
            fan = np.broadcast_to(cr.nusselt_cylinder_churchill_bernstein(Re_D, Pr, check=False) * k / D > h_free, (K, n))
            f = fraction_where("nusselt_cylinder_churchill_bernstein", fan, **{"Re*Pr": Re_D * Pr2})
        return f + fraction_where("nusselt_vertical_cylinder_popiel_churchill", ~fan, Ra=np.broadcast_to(Ra, (K, n)),
                                  Pr=Pr2, **{"L/D": np.broadcast_to(L / D, (K, n))})
