"""Displacement excitations x(t) [m] and their velocities v(t) [m/s], vectorised in t.

* :class:`MultiSineCycle` — the thermal stability test of Ramos et al. (2005)
  §3: a cycle of segments (a bi-frequency sine, then a single low-frequency
  wave, ...), repeated. Periodic: the cycle length is its period.
* :class:`RecordedSignal` — a sampled displacement (a recorded road signal,
  a vehicle model's output), optionally with the force measured with it
  (:func:`read_signal_csv` reads ``time_s,x_m[,F_N]``), not periodic: solved
  through the resolved path.
* :class:`SampledMotion` — a motion on a uniform step, filled window by window
  (a vehicle model's corner, :mod:`fvthermal.road`): x piecewise linear, the
  velocity and the force constant over each step, so that the power any
  solver samples inside a step is the step's ``F v`` exactly.

An excitation with ``has_force = True`` also gives ``force(t)`` [N, positive
in rebound]: the damper model then dissipates ``force(t) v(t)`` instead of its
own force table's (the force that did the work elsewhere, e.g. in the car).

x is the rod extension, positive in rebound (docs/model.md §1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ConfigError

__all__ = ["SineSegment", "MultiSineCycle", "RecordedSignal", "SampledMotion", "read_signal_csv"]


def read_signal_csv(path, with_force: bool = False):
    """A recorded displacement from a CSV file with a header ``time_s,x_m`` or ``time_s,x_m,F_N``.

    x is positive in rebound [m]; the optional force F_N [N] is positive in rebound. Lines starting with
    ``#`` are comments. Returns ``(t, x)``, or ``(t, x, F)`` with ``with_force`` (``F`` is None when the
    file has no force column). Refused: a missing file or header, empty/missing cells, non-numbers,
    NaN or infinite values, fewer than 4 samples, times that do not increase strictly.
    """
    import csv
    import io
    from pathlib import Path

    from .inputfiles import MAX_CSV_BYTES, read_input_text

    p = Path(path)
    where = f"test.signal_csv = {str(p)!r}"
    text = read_input_text(p, "test.signal_csv =", MAX_CSV_BYTES, missing=": no such file")
    rows = [(i + 1, r) for i, r in enumerate(csv.reader(io.StringIO(text, newline=""))) if r and not r[0].lstrip().startswith("#")]
    header = [c.strip() for c in rows[0][1]] if rows else []
    if header not in (["time_s", "x_m"], ["time_s", "x_m", "F_N"]):
        raise ConfigError(f"{where}: the header must be time_s,x_m or time_s,x_m,F_N (found {','.join(header)!r})")
    ncol = len(header)
    data = []
    for line, r in rows[1:]:
        cells = [c.strip() for c in r]
        if len(cells) != ncol or any(c == "" for c in cells):
            raise ConfigError(f"{where}, line {line}: {len(cells)} cell(s) {cells}; allowed: {ncol} numbers ({','.join(header)})")
        try:
            vals = [float(c) for c in cells]
        except ValueError:
            raise ConfigError(f"{where}, line {line}: {cells} are not all numbers") from None
        if not all(np.isfinite(vals)):
            bad = header[int(np.flatnonzero(~np.isfinite(vals))[0])]
            raise ConfigError(f"{where}, line {line}: {bad} = {cells[header.index(bad)]!r}; allowed: a finite number")
        data.append((line, vals))
    if len(data) < 4:
        raise ConfigError(f"{where}: {len(data)} sample(s); allowed: at least 4")
    t = np.array([v[0] for _, v in data])
    bad = np.flatnonzero(np.diff(t) <= 0)
    if len(bad):
        j = int(bad[0])
        raise ConfigError(f"{where}, line {data[j + 1][0]}: time_s = {float(t[j + 1])!r} after {float(t[j])!r}; "
                          "allowed: strictly increasing times")
    x = np.array([v[1] for _, v in data])
    if not with_force:
        return t, x
    F = np.array([v[2] for _, v in data]) if ncol == 3 else None
    return t, x, F


@dataclass(frozen=True)
class SineSegment:
    """``x = offset + sum_i A_i sin(2 pi f_i tau)`` for ``tau`` in [0, duration)."""

    duration: float
    amplitudes: tuple
    frequencies: tuple

    def __post_init__(self):
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ConfigError(f"test segment duration_s = {self.duration!r}, allowed: > 0")
        if len(self.amplitudes) != len(self.frequencies) or not self.amplitudes:
            raise ConfigError(
                f"test segment: amplitudes_m {list(self.amplitudes)} and frequencies_Hz {list(self.frequencies)} "
                "must be non-empty lists of equal length"
            )
        for a in self.amplitudes:
            if not (math.isfinite(a) and a >= 0):
                raise ConfigError(f"test segment amplitude {a!r} m, allowed: finite >= 0")
        for f in self.frequencies:
            if not (math.isfinite(f) and f > 0):
                raise ConfigError(f"test segment frequency {f!r} Hz, allowed: finite > 0")
            cycles = f * self.duration
            if abs(cycles - round(cycles)) > 1e-6:
                raise ConfigError(
                    f"test segment: frequency {f} Hz x duration {self.duration} s = {cycles:.6g} cycles; "
                    "allowed: a whole number, so that x returns to its start at the segment's end (no jump)"
                )


class MultiSineCycle:
    """A cycle of :class:`SineSegment` s repeated for the whole test (periodic).

    >>> w = MultiSineCycle([SineSegment(2.0, (0.05,), (1.0,))])
    >>> w.period, round(float(w.x(0.25)), 6), round(float(w.v(0.0)), 6)
    (2.0, 0.05, 0.314159)
    """

    def __init__(self, segments, offset: float = 0.0):
        if not segments:
            raise ConfigError("test: at least one [[test.segment]] is required")
        self.segments = list(segments)
        self.offset = float(offset)
        self.starts = np.cumsum([0.0] + [s.duration for s in self.segments])
        self.period = float(self.starts[-1])
        nmax = max(len(s.amplitudes) for s in self.segments)
        self._A = np.zeros((len(self.segments), nmax))
        self._w = np.zeros((len(self.segments), nmax))
        for i, s in enumerate(self.segments):
            self._A[i, : len(s.amplitudes)] = s.amplitudes
            self._w[i, : len(s.frequencies)] = 2 * np.pi * np.asarray(s.frequencies)

    def _phase(self, t):
        t = np.asarray(t, dtype=float)
        tau = np.mod(t, self.period)
        seg = np.clip(np.searchsorted(self.starts, tau, side="right") - 1, 0, len(self.segments) - 1)
        return tau - self.starts[seg], seg

    def x(self, t):
        tau, seg = self._phase(t)
        return self.offset + np.sum(self._A[seg] * np.sin(self._w[seg] * tau[..., None]), axis=-1)

    def v(self, t):
        tau, seg = self._phase(t)
        return np.sum(self._A[seg] * self._w[seg] * np.cos(self._w[seg] * tau[..., None]), axis=-1)

    def x_range(self):
        """(min, max) of x over a cycle [m], sampled at 400 points per fastest period."""
        fmax = float(self._w.max()) / (2 * np.pi)
        t = np.linspace(0, self.period, int(max(20001, 400 * self.period * fmax)))
        x = self.x(t)
        return float(x.min()), float(x.max())

    def max_speed(self):
        return float(np.max(np.sum(self._A * self._w, axis=1)))

    def describe(self) -> str:
        parts = []
        for s in self.segments:
            comp = " + ".join(f"{a * 1e3:g} mm @ {f:g} Hz" for a, f in zip(s.amplitudes, s.frequencies))
            parts.append(f"{s.duration:g} s of {comp}")
        return "; then ".join(parts) + f" (cycle {self.period:g} s, repeated)"


class RecordedSignal:
    """A sampled displacement ``x(t_i)`` [m], interpolated by a monotone cubic (PCHIP, Fritsch & Carlson 1980).

    The interpolant is shape-preserving: between two samples x stays within them (no overshoot, so ``x_range``
    is the samples' range and the stroke check is exact), and the velocity ``v = dx/dt`` is the derivative of
    the same interpolant (continuous, so the dissipated power has no spikes), consistent with the displacement.

    The recording covers ``[t_0, t_N]``; a test must lie inside it (:meth:`check_covers`, called before a run).
    With ``repeat = True`` (``test.signal_repeat``) the recording is repeated with the period ``t_N - t_0``;
    the last sample must then close the loop (equal the first within 1e-3 of the range, or 1 µm). Evaluated
    beyond its coverage (a solver's window reaching past the test's end), a non-repeated recording holds its
    last position with ``v = 0`` (the derivative of that constant), never a frozen position with a moving rod.

    Not periodic (``period = None``): use a resolved or windowed solver. With ``force`` (samples [N], rebound
    positive, linearly interpolated) the damper dissipates ``force(t) v(t)`` (``has_force``).
    """

    period = None

    def __init__(self, t, x, force=None, repeat: bool = False, name: str = "recorded signal"):
        from scipy.interpolate import PchipInterpolator

        t = np.asarray(t, dtype=float)
        x = np.asarray(x, dtype=float)
        if t.ndim != 1 or t.shape != x.shape or len(t) < 4:
            raise ConfigError(f"{name}: t and x must be 1-D arrays of equal length >= 4")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
            raise ConfigError(f"{name}: non-finite samples")
        if np.any(np.diff(t) <= 0):
            raise ConfigError(f"{name}: times must be strictly increasing")
        self.t, self._x = t, x
        self.name = name
        self.repeat = bool(repeat)
        self.span = float(t[-1] - t[0])
        if self.repeat:
            gap = abs(float(x[-1] - x[0]))
            tol = max(1e-6, 1e-3 * float(x.max() - x.min()))
            if gap > tol:
                raise ConfigError(f"{name}: test.signal_repeat = true but the last sample x = {float(x[-1])!r} m does not "
                                  f"return to the first x = {float(x[0])!r} m (gap {gap:.3g} m); allowed: a gap <= {tol:.3g} m "
                                  "(a recording that closes its loop), or test.signal_repeat = false")
        self._pchip = PchipInterpolator(t, x, extrapolate=False)
        self._dpchip = self._pchip.derivative()
        self._F = None
        if force is not None:
            F = np.asarray(force, dtype=float)
            if F.shape != t.shape or not np.all(np.isfinite(F)):
                raise ConfigError(f"{name}: the force must be finite samples, one per time")
            self._F = F

    @property
    def has_force(self) -> bool:
        return self._F is not None

    def covers(self, t0: float, t1: float) -> bool:
        """Whether the recording covers the test's times ``[t0, t1]`` [s] (always, when repeated from before t0)."""
        eps = 1e-9 * max(1.0, abs(t1), self.span)
        if self.repeat:
            return self.t[0] <= t0 + eps
        return self.t[0] <= t0 + eps and self.t[-1] >= t1 - eps

    def check_covers(self, t0: float, t1: float, what: str = "the test") -> None:
        """Refuse a test ``[t0, t1]`` the recording does not cover (ConfigError naming both ranges)."""
        if not self.covers(t0, t1):
            raise ConfigError(f"{self.name}: the recording covers {self.t[0]:g} .. {self.t[-1]:g} s, {what} runs "
                              f"{t0:g} .. {t1:g} s; allowed: a recording that covers the whole test (from t <= {t0:g} s "
                              f"to t >= {t1:g} s), or test.signal_repeat = true to repeat it")

    def _tau(self, t):
        t = np.asarray(t, dtype=float)
        if self.repeat:
            return self.t[0] + np.mod(t - self.t[0], self.span)
        return np.clip(t, self.t[0], self.t[-1])

    def force(self, t):
        """The recorded force [N] at ``t`` (linear between samples); only with ``has_force``."""
        if self._F is None:
            raise ConfigError(f"{self.name}: no force column (F_N) was given")
        return np.interp(self._tau(t), self.t, self._F)

    def x(self, t):
        return self._pchip(self._tau(t))

    def v(self, t):
        t = np.asarray(t, dtype=float)
        v = self._dpchip(self._tau(t))
        if not self.repeat:  # held beyond the recording: x constant, so v = 0
            v = np.where((t < self.t[0]) | (t > self.t[-1]), 0.0, v)
        return v

    def x_range(self):
        """(min, max) of x [m]: the samples' range (the monotone interpolant never leaves it)."""
        return float(self._x.min()), float(self._x.max())

    def max_speed(self):
        """The largest |v| [m/s]: the derivative is quadratic on each interval, so its ends and vertex bound it."""
        c = self._pchip.c  # (4, n-1) power-basis coefficients on each interval, v = 3a s^2 + 2b s + c1
        h = np.diff(self.t)
        a, b, c1 = 3 * c[0], 2 * c[1], c[2]
        ends = np.maximum(np.abs(c1), np.abs(a * h * h + b * h + c1))
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.where(a != 0, -b / (2 * a), -1.0)
        inside = (s > 0) & (s < h)
        vert = np.where(inside, np.abs(a * s * s + b * s + c1), 0.0)
        return float(np.max(np.maximum(ends, vert)))

    def describe(self) -> str:
        extra = " with force" if self.has_force else ""
        rep = ", repeated" if self.repeat else ""
        return f"recorded signal{extra}, {len(self.t)} samples over {self.span:g} s{rep}"


class SampledMotion:
    """A displacement on a uniform step ``dt`` from ``t0``, filled window by window, with its force.

    ``x`` is piecewise linear through the samples ``x_j = x(t0 + j dt)``; the velocity
    ``(x_{j+1} - x_j)/dt`` and the force ``F_j`` are constant over step j. A step owns the times
    ``(t_j + dt/4, t_{j+1} + dt/4]``, so that a solver stepping on the grid (which reads the rates at
    the step's end) and one sampling midpoints both read step j's values, however round-off moves
    their times. The power any such solver integrates is then ``sum_j F_j v_j dt``, exactly.

    ``x_range()`` is the declared envelope, checked against the stroke when a model is built, before
    the motion is known: ``x_range`` if given, else the start point ``x0`` alone. :meth:`fill` refuses
    samples outside the ``limits`` (default: that envelope; :meth:`set_limits`, e.g. the stroke).

    >>> m = SampledMotion(0.0, 0.5, 4, x_range=(-0.1, 0.1))
    >>> m.fill(0, [0.0, 0.01, 0.03], [10.0, 20.0])
    >>> float(m.v(0.5)), float(m.force(0.75)), float(m.x(0.25))
    (0.02, 20.0, 0.005)
    """

    period = None
    has_force = True

    def __init__(self, t0: float, dt: float, n_steps: int, x_range=None, x0: float = 0.0):
        if not (np.isfinite(dt) and dt > 0) or int(n_steps) != n_steps or n_steps < 1:
            raise ConfigError(f"sampled motion: dt = {dt!r} s, n_steps = {n_steps!r}; allowed: dt > 0, n_steps >= 1")
        self.t0, self.dt, self.n = float(t0), float(dt), int(n_steps)
        self._x = np.full(self.n + 1, float(x0))
        self._v = np.zeros(self.n)
        self._F = np.zeros(self.n)
        self.filled = 0  # steps filled
        self._range = (float(x0), float(x0)) if x_range is None else (float(x_range[0]), float(x_range[1]))
        self.limits = self._range
        self.x_seen = (float(x0), float(x0))

    def set_limits(self, lo: float, hi: float) -> None:
        """The range [m] :meth:`fill` accepts (e.g. the damper's stroke)."""
        self.limits = (float(lo), float(hi))

    def fill(self, step: int, x, force) -> None:
        """Write steps ``step .. step+len(force)-1``: ``x`` holds their len(force)+1 end points (the first
        must continue the motion), ``force`` [N] their step-mean forces."""
        x = np.asarray(x, dtype=float)
        F = np.asarray(force, dtype=float)
        m = len(F)
        if x.shape != (m + 1,) or step < 0 or step + m > self.n:
            raise ConfigError(f"sampled motion: fill of {m} steps at {step} with {x.shape} points; allowed within {self.n} steps")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(F))):
            raise ConfigError("sampled motion: non-finite displacement or force")
        lo, hi = float(x.min()), float(x.max())
        if lo < self.limits[0] - 1e-12 or hi > self.limits[1] + 1e-12:
            raise ConfigError(f"sampled motion: x reaches [{lo:.4g}, {hi:.4g}] m between t = {self.t0 + step * self.dt:g} "
                              f"and {self.t0 + (step + m) * self.dt:g} s; allowed within [{self.limits[0]:.4g}, {self.limits[1]:.4g}] m")
        self._x[step:step + m + 1] = x
        self._v[step:step + m] = np.diff(x) / self.dt
        self._F[step:step + m] = F
        self.filled = max(self.filled, step + m)
        self.x_seen = (min(self.x_seen[0], lo), max(self.x_seen[1], hi))

    def _step(self, t):
        j = np.floor((np.asarray(t, dtype=float) - self.t0) / self.dt - 0.25).astype(np.int64)
        return np.clip(j, 0, self.n - 1)

    def x(self, t):
        t = np.asarray(t, dtype=float)
        u = np.clip((t - self.t0) / self.dt, 0.0, float(self.n))
        j = np.minimum(np.floor(u).astype(np.int64), self.n - 1)
        w = u - j
        return (1.0 - w) * self._x[j] + w * self._x[j + 1]

    def v(self, t):
        return self._v[self._step(t)]

    def force(self, t):
        return self._F[self._step(t)]

    def x_range(self):
        return self._range

    def max_speed(self):
        return float(np.max(np.abs(self._v[: self.filled]))) if self.filled else 0.0

    def describe(self) -> str:
        return (f"sampled motion, {self.n} steps of {self.dt:g} s from t = {self.t0:g} s "
                f"({self.filled} filled, x within [{self.x_seen[0]:.4g}, {self.x_seen[1]:.4g}] m)")
