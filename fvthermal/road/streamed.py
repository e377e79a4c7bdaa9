"""A corner's damper motion held in step with the car (docs/model.md §10): :class:`StreamedMotion` keeps only
the thermal steps not yet consumed, ``_MotionSpool`` appends the motion to CSV files window by window.

Split out of :mod:`fvthermal.road.drive`, which re-exports these names.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError, FvthermalError
from ..excitation import SampledMotion

__all__ = ["StreamedMotion"]


class StreamedMotion(SampledMotion):
    """A :class:`~fvthermal.excitation.SampledMotion` that holds only the steps not yet consumed: filled in order,
    :meth:`discard` drops the steps before a given one (memory independent of the drive's duration). Reads by
    time within the held steps are those of the full motion, exactly."""

    def __init__(self, t0: float, dt: float, n_steps: int, x_range=None, x0: float = 0.0):
        super().__init__(t0, dt, 1, x_range=x_range, x0=x0)
        self.n = int(n_steps)
        self.base = 0  # the global index of the first held step (its start point is self._x[0])
        self._x = np.array([float(x0)])
        self._v = np.zeros(0)
        self._F = np.zeros(0)
        self._vmax = 0.0

    def fill(self, step: int, x, force) -> None:
        x = np.asarray(x, dtype=float)
        F = np.asarray(force, dtype=float)
        m = len(F)
        if step != self.base + len(self._F) or x.shape != (m + 1,) or step + m > self.n:
            raise ConfigError(f"streamed motion: fill of {m} steps at {step}; allowed: the next steps in order, "
                              f"within {self.n}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(F))):
            raise ConfigError("sampled motion: non-finite displacement or force")
        lo, hi = float(x.min()), float(x.max())
        if lo < self.limits[0] - 1e-12 or hi > self.limits[1] + 1e-12:
            raise ConfigError(f"sampled motion: x reaches [{lo:.4g}, {hi:.4g}] m between t = {self.t0 + step * self.dt:g} "
                              f"and {self.t0 + (step + m) * self.dt:g} s; allowed within [{self.limits[0]:.4g}, {self.limits[1]:.4g}] m")
        v = np.diff(x) / self.dt
        self._x = np.concatenate([self._x[:-1], x])
        self._v = np.concatenate([self._v, v])
        self._F = np.concatenate([self._F, F])
        self.filled = step + m
        self.x_seen = (min(self.x_seen[0], lo), max(self.x_seen[1], hi))
        if m:
            self._vmax = max(self._vmax, float(np.max(np.abs(v))))

    def discard(self, before: int) -> None:
        """Drop the steps before global step ``before`` (keeping its start point)."""
        cut = min(max(0, int(before) - self.base), len(self._F))
        if cut:
            self._x, self._v, self._F = self._x[cut:].copy(), self._v[cut:].copy(), self._F[cut:].copy()
            self.base += cut

    def xs(self, a: int, b: int) -> np.ndarray:
        """Points ``a .. b - 1`` (global indices) of the displacement."""
        return self._x[a - self.base:b - self.base]

    def vs(self, a: int, b: int) -> np.ndarray:
        return self._v[a - self.base:b - self.base]

    def _local(self, j):
        j = np.asarray(j) - self.base
        if np.any(j < 0) or np.any(j > len(self._F)):
            raise FvthermalError(f"streamed motion: a read at step {int(np.min(j)) + self.base} outside the held "
                                 f"steps {self.base}..{self.base + len(self._F)}")
        return j

    def x(self, t):
        t = np.asarray(t, dtype=float)
        u = np.clip((t - self.t0) / self.dt, 0.0, float(self.n))
        j = np.minimum(np.floor(u).astype(np.int64), self.n - 1)
        w = u - j
        jl = self._local(j)
        jl1 = np.minimum(jl + 1, len(self._x) - 1)
        return (1.0 - w) * self._x[jl] + w * self._x[jl1]

    def _held(self, t):
        jl = self._local(self._step(t))
        return np.minimum(jl, max(len(self._F) - 1, 0))

    def v(self, t):
        return self._v[self._held(t)]

    def force(self, t):
        return self._F[self._held(t)]

    def max_speed(self):
        return self._vmax


def _xs(mot, a, b):
    return mot.xs(a, b) if hasattr(mot, "xs") else mot._x[a:b]


def _vs(mot, a, b):
    return mot.vs(a, b) if hasattr(mot, "vs") else mot._v[a:b]


class _MotionSpool:
    """Each corner's damper displacement, velocity and force on the thermal grid, appended window by window to
    CSV files in a temporary folder (constant memory); :meth:`close` returns {corner: path}."""

    def __init__(self, corners, step: float, mr: float):
        import tempfile
        from pathlib import Path

        self.dir = Path(tempfile.mkdtemp(prefix="fvthermal-road-motion-"))
        self.step, self.mr, self.names = step, mr, [c.name for c in corners]
        self.paths = {n: self.dir / f"motion_{n}.csv" for n in self.names}
        self.fh = {n: p.open("w", encoding="utf-8") for n, p in self.paths.items()}
        for f in self.fh.values():
            f.write("time_s,x_m,v_m_s,F_N\n")

    def add(self, i: int, k0: int, x_c, F_car):
        """Thermal steps from ``k0``: x at the step's end, the step-mean velocity and damper force (the car's
        step-mean force at the wheel over MR)."""
        m = (len(F_car)) // (len(x_c) - 1)
        F = np.asarray(F_car, float).reshape(-1, m).mean(axis=1) / self.mr
        v = np.diff(x_c) / self.step
        t = (k0 + 1 + np.arange(len(F))) * self.step
        rows = np.column_stack([t, x_c[1:], v, F])
        np.savetxt(self.fh[self.names[i]], rows, fmt="%.10g", delimiter=",")

    def close(self) -> dict:
        for f in self.fh.values():
            f.close()
        return dict(self.paths)

    def remove(self):
        import shutil

        for f in self.fh.values():
            f.close()
        shutil.rmtree(self.dir, ignore_errors=True)
