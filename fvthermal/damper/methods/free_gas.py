"""``free_gas``: free convection of a horizontal face in the damper's gas (docs/model.md §7, class free_gas).

The horizontal plate of ``free_air`` in the gas at its temperature and pressure; length ``L`` (D_h/4).
"""

from __future__ import annotations

import numpy as np

from .base import G_EARTH, ConvectionMethod
from .free_air import plate_fraction

__all__ = ["FreeGas"]


class FreeGas(ConvectionMethod):
    name = "free_gas"
    params = {"L": None}
    group = "free"
    reads_wall = True
    fluid = "gas"
    free = "plate"
    doc = "horizontal plate in the gas space"

    def free_input(self, ctx, p, cl=None):
        Tw, Tg = ctx.T[p["wall"]], ctx.T_gas
        return G_EARTH / Tg * np.abs(Tw - Tg) * p["L"]**3 / ctx.gas_nu**2 * ctx.gas_Pr, p["up"] == (Tw > Tg)

    def h(self, ctx, p, cl):
        return ctx.scale[self.group] * cl.free(ctx, self.name) * ctx.gas_k / p["L"]

    def outside_range(self, ctx, p, cl=None):
        return plate_fraction(ctx.T[p["wall"]], ctx.T_gas, 1 / ctx.T_gas, ctx.gas_nu, ctx.gas_Pr, p)
