"""Damper force F(v, T_oil) [N], positive in rebound, so the power F·v >= 0 (docs/model.md §5).

A force–velocity table (rebound and compression forces at positive speeds,
piecewise-linear, zero at rest) at one or more oil temperatures, interpolated
linearly in temperature (constant beyond the outermost), optionally times a
fade factor when only one temperature is given:

* ``"viscosity"`` — ``F/F_ref = (1 - w) + w (nu(T)/nu(T_ref))^m`` with
  w = 0.290, m = 0.533 (docs/data.md §5.3 [C]: fits 2.5x at −30 °C,
  Hryciów 2022, and −20 % at 100 °C, Dixon);
* ``"linear"`` — ``F/F_ref = 1 - a (T - T_ref)``, a = 0.0025 /K [A];
* ``"none"``.

The temperature is the upstream chamber's (docs/model.md §5, choice): rco in
rebound, bco in bump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np

from ..errors import ConfigError

__all__ = ["ForceTable", "ForceModel"]


@dataclass(frozen=True)
class ForceTable:
    """Forces [N] at speeds [m/s] for one oil temperature [K]."""

    temperature: float
    speed: tuple
    rebound: tuple
    compression: tuple

    def __post_init__(self):
        v = np.asarray(self.speed, float)
        if v.ndim != 1 or len(v) < 2:
            raise ConfigError(f"force.velocity_m_s = {list(self.speed)}: at least two speeds are required")
        if abs(v[0]) > 0 or np.any(np.diff(v) <= 0):
            raise ConfigError(f"force.velocity_m_s = {list(self.speed)}: must start at 0 and increase strictly")
        for nm, f in (("rebound_N", self.rebound), ("compression_N", self.compression)):
            f = np.asarray(f, float)
            if f.shape != v.shape:
                raise ConfigError(f"force.{nm} has {f.size} values for {v.size} speeds")
            if not np.all(np.isfinite(f)) or np.any(f < 0):
                raise ConfigError(f"force.{nm} = {f.tolist()}: allowed finite values >= 0")
            if np.any(np.diff(f) < 0):
                i = int(np.flatnonzero(np.diff(f) < 0)[0])
                raise ConfigError(
                    f"force.{nm} is not monotonic: {f[i]:g} N at {v[i]:g} m/s, then {f[i + 1]:g} N at {v[i + 1]:g} m/s; "
                    "allowed: non-decreasing with speed"
                )
        if not (math.isfinite(self.temperature) and self.temperature > 0):
            raise ConfigError(f"force.temperature_K = {self.temperature!r}, allowed: > 0 K")


class ForceModel:
    """F(v, T) [N] from one or more :class:`ForceTable` s and a fade law; vectorised."""

    def __init__(self, tables, fade: Literal["viscosity", "linear", "none"] = "viscosity",
                 viscosity: Callable | None = None, fade_w: float = 0.290, fade_m: float = 0.533,
                 fade_per_K: float = 0.0025, friction_N: float = 0.0):
        self.tables = sorted(tables, key=lambda t: t.temperature)
        if not self.tables:
            raise ConfigError("force: at least one table is required")
        if fade not in ("viscosity", "linear", "none"):
            raise ConfigError(f"force.fade = {fade!r}, allowed: 'viscosity', 'linear', 'none'")
        if len(self.tables) > 1:
            fade = "none"  # the tables themselves carry the temperature dependence
        if fade == "viscosity" and viscosity is None:
            raise ConfigError("force.fade = 'viscosity' needs the oil's viscosity law")
        if not (0 <= fade_w <= 1):
            raise ConfigError(f"force.fade_w = {fade_w!r}, allowed: 0..1")
        if friction_N < 0:
            raise ConfigError(f"force.friction_N = {friction_N!r}, allowed: >= 0")
        self.fade, self.nu, self.w, self.m, self.a = fade, viscosity, fade_w, fade_m, fade_per_K
        self.T_ref = self.tables[0].temperature
        self.friction = float(friction_N)
        self._v = [np.asarray(t.speed, float) for t in self.tables]
        self._reb = [np.asarray(t.rebound, float) for t in self.tables]
        self._com = [np.asarray(t.compression, float) for t in self.tables]
        self._T = np.array([t.temperature for t in self.tables])
        if fade == "viscosity":
            self._nu_ref = float(viscosity(self.T_ref))

    def _table_force(self, i, v):
        s = np.abs(v)
        vv = self._v[i]
        # piecewise-linear; beyond the last speed, extrapolate with the last slope
        reb = np.interp(s, vv, self._reb[i])
        com = np.interp(s, vv, self._com[i])
        over = s > vv[-1]
        if over.any():
            sr = (self._reb[i][-1] - self._reb[i][-2]) / (vv[-1] - vv[-2])
            sc = (self._com[i][-1] - self._com[i][-2]) / (vv[-1] - vv[-2])
            reb = np.where(over, self._reb[i][-1] + sr * (s - vv[-1]), reb)
            com = np.where(over, self._com[i][-1] + sc * (s - vv[-1]), com)
        return np.where(v >= 0, reb, -com)

    def fade_factor(self, T):
        if self.fade == "viscosity":
            return (1 - self.w) + self.w * (self.nu(T) / self._nu_ref) ** self.m
        if self.fade == "linear":
            return np.maximum(1 - self.a * (np.asarray(T) - self.T_ref), 0.05)
        return np.ones_like(np.asarray(T, dtype=float))

    def force(self, v, T):
        """Hydraulic force [N] (sign of v) at speed v and upstream oil temperature T, plus friction."""
        v = np.asarray(v, float)
        T = np.asarray(T, float)
        if len(self.tables) == 1:
            F = self._table_force(0, v) * self.fade_factor(T)
        else:
            Tc = np.clip(T, self._T[0], self._T[-1])
            j = np.clip(np.searchsorted(self._T, Tc, side="right") - 1, 0, len(self._T) - 2)
            F = np.zeros(np.broadcast(v, Tc).shape)
            for k in range(len(self._T) - 1):
                sel = j == k
                if not np.any(sel):
                    continue
                w = (Tc - self._T[k]) / (self._T[k + 1] - self._T[k])
                Fk = (1 - w) * self._table_force(k, v) + w * self._table_force(k + 1, v)
                F = np.where(sel, Fk, F)
        if self.friction:
            F = F + self.friction * np.sign(v)
        return F
