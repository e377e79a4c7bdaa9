"""``disc``: oil flow perpendicular to a disc face — piston, valve, end faces (docs/model.md §7, class disc).

``paper``: Sparrow–Geiger Nu_D = 1.05 Re^0.5 Pr^0.36 (:func:`correlations.nusselt_disc_in_uniform_stream`);
``regime``: :func:`correlations.nusselt_disc_regime` (a laminar stagnation-flow branch below Sparrow–Geiger's
range); both floored by free convection of a horizontal plate (L = D/4, hot-up/hot-down by ``up`` and the sign of
ΔT). Velocity ``vfac |v|``, length ``D``.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import G_EARTH, ConvectionMethod

__all__ = ["Disc"]


class Disc(ConvectionMethod):
    name = "disc"
    params = {"D": None, "vfac": 1.0}
    constants = {"correlations": ("correlations", "paper")}
    group = "disc"
    moving = True
    reads_wall = True
    fluid = "oil"
    free = "plate"
    reads_fluid = True  # p["fluid"]: index of the oil volume (faces)
    doc = "Sparrow–Geiger disc in a uniform stream, floored by a free-convection plate"

    def free_input(self, ctx, p, cl=None):
        ci = p["chamber"]
        dT = ctx.T[p["wall"]] - ctx.T[p["fluid"]]
        L = p["D"] / 4
        return G_EARTH * ctx.oil_beta[ci] * np.abs(dT) * L**3 / ctx.oil_nu[ci]**2 * ctx.oil_Pr[ci], p["up"] == (dT > 0)

    def _Re(self, ctx, p):
        return p["vfac"] * np.abs(ctx.v) * p["D"] / ctx.oil_nu[p["chamber"]]

    def h(self, ctx, p, cl):
        ci = p["chamber"]
        k, Pr = ctx.oil_k[ci], ctx.oil_Pr[ci]
        D = p["D"]
        Re = self._Re(ctx, p)
        if ctx.correlations == "regime":  # a laminar stagnation-flow branch below Sparrow-Geiger's range
            Nu_f = cr.nusselt_disc_regime(Re, Pr, check=False)
        else:
            Nu_f = cr.nusselt_disc_in_uniform_stream(Re, Pr, check=False)
        return ctx.scale[self.group] * np.maximum(Nu_f * k / D, cl.free(ctx, self.name) * k / (D / 4))

    def outside_range(self, ctx, p, cl=None):
        name = "nusselt_disc_regime" if ctx.correlations == "regime" else "nusselt_disc_in_uniform_stream"
        return cr.fraction_outside_validity(name, axis=0, Re=self._Re(ctx, p))
