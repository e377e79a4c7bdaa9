"""``tube_mixed``: the moving reserve tube's outside in air, forced and free convection combined (docs/model.md §7.1).

h = (h_F^n + h_N^n)^(1/n) (Churchill–Usagi, :func:`correlations.nusselt_combined_churchill_usagi`; n:
``heat_transfer.external_mixed_n``, 3 for assisting / transverse flows), with

* h_F the forced law along the moving tube, Nu = C Re^m Pr^(1/3) (C, m: ``heat_transfer.external_C/_m``; published:
  the laminar flat plate 0.664, 1/2) on the length ``L_f``: the tube length ``L`` (``heat_transfer.external_length
  = "tube"``, the paper's choice, default) or the boundary layer's restart length ``min(L, s)`` (``"stroke"``), s the
  relative travel of the air along the tube in one half cycle (peak-to-peak of the test's motion over its first
  period): the layer restarts each time the stroke reverses; with a fan the larger of it and Churchill–Bernstein's
  cross-flow, as in ``tube_ext``;
* h_N Popiel–Churchill free convection of the vertical cylinder (length ``L``, diameter ``D``).

Unlike ``tube_ext``'s max() floor the combination is smooth: dh/dC > 0 wherever the tube moves, so a fit of C can
start from the published constants where free convection dominates.
"""

from __future__ import annotations

import numpy as np

import correlations as cr

from ...errors import ConfigError
from .base import fraction_where
from .tube_ext import TubeExt

__all__ = ["TubeMixed", "half_cycle_travel"]


def half_cycle_travel(ex, samples: int = 2048) -> float:
    """Peak-to-peak displacement [m] of excitation ``ex`` over its first period (15 s if it states none)."""
    period = float(getattr(ex, "period", None) or 15.0)
    t = (np.arange(samples) + 0.5) * period / samples
    lo, hi = getattr(ex, "t_range", lambda: (-np.inf, np.inf))()
    x = np.asarray(ex.x(np.clip(t, lo, hi)), dtype=float)
    return float(np.max(x) - np.min(x))


class TubeMixed(TubeExt):
    name = "tube_mixed"
    params = {"L": None, "D": None}
    constants = {**TubeExt.constants, "n_mixed": ("external_mixed_n", 3.0), "ext_length": ("external_length", "tube")}
    doc = "forced law along the moving tube and free convection combined by Churchill–Usagi (n = 3)"

    def complete(self, prm, rule, fluid, compiler=None):
        prm["travel"] = half_cycle_travel(compiler.ex) if compiler is not None else float("inf")
        return prm

    def _length(self, ctx, p):
        if ctx.ext_length == "tube":
            return p["L"]
        if ctx.ext_length == "stroke":
            return np.minimum(p["L"], np.where(p["travel"] > 0, p["travel"], p["L"]))
        raise ConfigError(f"heat_transfer.external_length = {ctx.ext_length!r}; allowed: 'tube', 'stroke'")

    def _terms(self, ctx, p, cl):
        Tw, Tf, nu, k, Pr, Ra = cl.air(ctx, self.name)
        Lf = self._length(ctx, p)
        h_F = self.forced(ctx, dict(p, L=Lf), nu, k, Pr)
        h_N = cl.free(ctx, self.name) * k / p["L"]
        return h_F, h_N, Lf, nu, k, Pr, Ra

    def h(self, ctx, p, cl):
        h_F, h_N, Lf, nu, k, Pr, Ra = self._terms(ctx, p, cl)
        Nu = cr.nusselt_combined_churchill_usagi(h_F * Lf / k, h_N * Lf / k, ctx.n_mixed, check=False)
        return ctx.scale[self.group] * Nu * k / Lf

    def outside_range(self, ctx, p, cl):
        """The larger of the two terms against its law's range: the forced law against the laminar flat plate's
        (Re on L_f), free convection against Popiel–Churchill's."""
        h_F, h_N, Lf, nu, k, Pr, Ra = self._terms(ctx, p, cl)
        K, n = ctx.K, len(p["path"])
        forced = np.broadcast_to(h_F >= h_N, (K, n))
        Pr2 = np.broadcast_to(Pr, (K, n))
        Re = np.broadcast_to(np.abs(ctx.v) * Lf / nu, (K, n))
        return (fraction_where("nusselt_flat_plate_laminar", forced, Re=Re, Pr=Pr2)
                + fraction_where("nusselt_vertical_cylinder_popiel_churchill", ~forced, Ra=np.broadcast_to(Ra, (K, n)),
                                 Pr=Pr2, **{"L/D": np.broadcast_to(p["L"] / p["D"], (K, n))}))
