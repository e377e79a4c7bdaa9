"""``free_air``: free convection of a horizontal face in the ambient air (docs/model.md §7, class free_air).

McAdams / Incropera horizontal plate (:func:`correlations.nusselt_horizontal_plate`), hot-up/hot-down by the face's
``up`` and the sign of T_wall − T_amb; air at the film temperature; length ``L`` (D/4).
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from .base import G_EARTH, ConvectionMethod

__all__ = ["FreeAir", "plate_fraction"]


class FreeAir(ConvectionMethod):
    name = "free_air"
    params = {"L": None}
    group = "free"
    reads_wall = True
    faces_air = True
    free = "plate"
    doc = "horizontal plate in the ambient air (McAdams)"

    def free_input(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        return Ra, p["up"] == (Tw > ctx.T_amb)

    def h(self, ctx, p, cl):
        k = cl.air(ctx, self.name)[3]
        return ctx.scale[self.group] * (cl.free(ctx, self.name) * k / p["L"])

    def outside_range(self, ctx, p, cl=None):
        Tw = ctx.T[p["wall"]]
        Tf = 0.5 * (Tw + ctx.T_amb)
        nu, Pr = cr.air_kinematic_viscosity(Tf, check=False), cr.air_prandtl(Tf, check=False)
        return plate_fraction(Tw, ctx.T_amb, 1 / Tf, nu, Pr, p)


def plate_fraction(Tw, Tref, beta, nu, Pr, p):
    """Fraction outside the horizontal plate's Ra range, per path (``Tw`` the wall, ``Tref`` the fluid)."""
    Ra = G_EARTH * beta * np.abs(Tw - Tref) * p["L"] ** 3 / nu**2 * Pr
    return cr.fraction_outside_validity("nusselt_horizontal_plate", axis=0, **cr.horizontal_plate_groups(
        np.atleast_2d(Ra), p["up"], Tw > Tref))
