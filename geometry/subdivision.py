"""Subdivision of an axial part into segments, as a value.

A part (the rod, a tube, the guide) has *natural breakpoints*: the positions
where the baseline model of Ramos et al. (2005) splits it (for the reserve
tube: the mean oil level and the guide; for the guide: the step between its
spigot and its flange). A subdivision places segment edges so that every
level keeps the natural breakpoints: ``Uniform(n)`` spreads ``n`` segments
over the natural parts in proportion to their lengths (at least one each), so
``Uniform(number of natural parts)`` is exactly the baseline and each finer
level contains it (docs/model.md §3: the 17-volume case is the coarsest member).

>>> Uniform(4).edges(0.0, 1.0)
array([0.  , 0.25, 0.5 , 0.75, 1.  ])
>>> Graded(3, ratio=4.0).edges(0.0, 7.0)
array([0., 1., 3., 7.])
>>> Uniform(3).edges(0.0, 1.0, breakpoints=[0.5])
array([0.  , 0.25, 0.5 , 1.  ])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

import numpy as np

__all__ = ["Uniform", "Graded", "Edges", "Subdivision", "Segments", "parse_subdivision", "GeometryError", "MIN_SEGMENT_M"]

#: The shortest segment a subdivision may make [m] (1 µm: below it a control volume is no longer a piece of a
#: part, its conductances span ~10^10 orders with the rest of the network and the solvers' energy balance
#: degrades; ``rod = {n = 50, ratio = 1e30}`` made segments of 1e-31 m and a residual of 0.74).
MIN_SEGMENT_M = 1e-6


class GeometryError(ValueError):
    """A dimension, a subdivision or a position is outside its allowed range."""


def _check_count(field: str, n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise GeometryError(f"{field}: segment count {n!r}, allowed: an integer >= 1")
    return int(n)


def _check_lengths(e: np.ndarray, field: str, what: str, allowed: str = "", pts=None) -> np.ndarray:
    """Refuse edges ``e`` [m] that make a segment shorter than :data:`MIN_SEGMENT_M` (or not increasing).

    With ``pts`` (the natural breakpoints and ends), a natural part that is itself shorter than the minimum is the
    geometry's matter (its own checks name the dimension), not the subdivision's: its segments are not checked."""
    d = np.diff(e)
    if pts is not None and len(d):  # a segment that is a whole natural part: the geometry's own length
        whole = np.isin(e[:-1], pts) & np.isin(e[1:], pts)
        d = np.where(whole, np.inf, d)
    if len(d) and not (np.all(np.isfinite(d) | (d == np.inf)) and float(d.min()) >= MIN_SEGMENT_M):
        j = int(np.argmin(np.where(np.isnan(d), -np.inf, d)))
        raise GeometryError(f"{field}: {what} makes segment {j + 1} of {len(d)} {float(d[j]):.3g} m long over a part of "
                            f"{float(e[-1] - e[0]):.4g} m; allowed: segments >= {MIN_SEGMENT_M:g} m{allowed}")
    return e


def _graded_ratio_range(c: int, length: float) -> tuple:
    """(lo, hi): the ratios for which ``c`` graded segments over ``length`` [m] are all >= MIN_SEGMENT_M."""
    if c < 2 or length / c < MIN_SEGMENT_M:
        return (1.0, 1.0)

    def smallest(log_r):  # ratio > 1: the first segment is the smallest
        q = math.exp(log_r / (c - 1))
        return length * (q - 1) / (q ** c - 1) if q ** c < 1e300 else 0.0

    lo, hi = 0.0, 700.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if smallest(mid) >= MIN_SEGMENT_M else (lo, mid)
    r = math.exp(lo)
    return (1.0 / r, r)


def _allocate(n: int, lengths: np.ndarray, field: str) -> np.ndarray:
    """Split n segments over parts in proportion to their lengths, at least one each (largest remainder)."""
    k = len(lengths)
    if n < k:
        raise GeometryError(f"{field}: {n} segment(s) cannot keep the part's {k} natural divisions; allowed: >= {k}")
    share = lengths / lengths.sum() * n
    counts = np.maximum(1, np.floor(share).astype(int))
    while counts.sum() > n:
        j = int(np.argmax(np.where(counts > 1, counts - share, -np.inf)))
        counts[j] -= 1
    while counts.sum() < n:
        j = int(np.argmax(share - counts))
        counts[j] += 1
    return counts


@dataclass(frozen=True)
class Uniform:
    """``n`` segments of equal length within each natural part."""

    n: int

    def __post_init__(self):
        _check_count("Uniform.n", self.n)

    def edges(self, z0: float, z1: float, breakpoints=(), field: str = "subdivision") -> np.ndarray:
        pts = _points(z0, z1, breakpoints, field)
        counts = _allocate(self.n, np.diff(pts), field)
        e = np.concatenate([np.linspace(a, b, c + 1)[:-1] for a, b, c in zip(pts[:-1], pts[1:], counts)] + [[pts[-1]]])
        return _check_lengths(e, field, f"n = {self.n}", pts=pts)


@dataclass(frozen=True)
class Graded:
    """``n`` segments in geometric progression: ``ratio`` = last length / first length (> 0).

    A ratio below 1 makes the segments finer towards ``z1``. Within natural
    parts the grading applies to each part.
    """

    n: int
    ratio: float

    def __post_init__(self):
        _check_count("Graded.n", self.n)
        if not (isinstance(self.ratio, (int, float)) and math.isfinite(self.ratio) and self.ratio > 0):
            raise GeometryError(f"Graded.ratio = {self.ratio!r}, allowed: a finite number > 0")

    def edges(self, z0: float, z1: float, breakpoints=(), field: str = "subdivision") -> np.ndarray:
        pts = _points(z0, z1, breakpoints, field)
        counts = _allocate(self.n, np.diff(pts), field)
        out = []
        for a, b, c in zip(pts[:-1], pts[1:], counts):
            if c == 1 or self.ratio == 1:
                out.append(np.linspace(a, b, c + 1)[:-1])
                continue
            with np.errstate(over="ignore", invalid="ignore"):
                q = self.ratio ** (1.0 / (c - 1))
                w = q ** np.arange(c)
                part = a + (b - a) * np.concatenate([[0], np.cumsum(w)[:-1]]) / w.sum()
            if b - a >= MIN_SEGMENT_M:
                lo, hi = _graded_ratio_range(int(c), float(b - a))
                _check_lengths(np.concatenate([part, [b]]), field, f"ratio = {self.ratio!r} (n = {self.n})",
                               f" (here: ratio within [{lo:.3g}, {hi:.3g}])")
            out.append(part)
        return _check_lengths(np.concatenate(out + [[pts[-1]]]), field, f"ratio = {self.ratio!r} (n = {self.n})", pts=pts)


@dataclass(frozen=True)
class Edges:
    """Explicit edges as fractions of the part's length, from 0 to 1, strictly increasing."""

    fractions: tuple

    def __post_init__(self):
        f = np.asarray(self.fractions, dtype=float)
        if f.ndim != 1 or len(f) < 2 or not np.all(np.isfinite(f)):
            raise GeometryError(f"Edges.fractions = {self.fractions!r}, allowed: at least two finite numbers")
        if abs(f[0]) > 1e-12 or abs(f[-1] - 1) > 1e-12 or np.any(np.diff(f) <= 0):
            raise GeometryError(f"Edges.fractions = {self.fractions!r}, allowed: strictly increasing from 0 to 1")
        object.__setattr__(self, "fractions", tuple(float(v) for v in f))

    @property
    def n(self) -> int:
        return len(self.fractions) - 1

    def edges(self, z0: float, z1: float, breakpoints=(), field: str = "subdivision") -> np.ndarray:
        e = z0 + (z1 - z0) * np.asarray(self.fractions)
        for b in breakpoints:
            if not np.any(np.isclose(e, b, rtol=0, atol=1e-9 * max(1.0, abs(z1 - z0)))):
                frac = (b - z0) / (z1 - z0)
                raise GeometryError(
                    f"{field}: explicit edges {list(self.fractions)} miss the part's natural division at fraction "
                    f"{frac:.6g} (position {b:.6g} m); allowed: edges that include every natural division"
                )
        return _check_lengths(e, field, f"fractions = {list(self.fractions)}")


Subdivision = Union[Uniform, Graded, Edges]


def _points(z0, z1, breakpoints, field):
    if not z1 > z0:
        raise GeometryError(f"{field}: part extent [{z0}, {z1}] is empty")
    bp = sorted(float(b) for b in breakpoints)
    for b in bp:
        if not z0 < b < z1:
            raise GeometryError(f"{field}: natural breakpoint {b} outside the part ({z0}, {z1})")
    return np.array([z0] + bp + [z1], dtype=float)


def parse_subdivision(value, field: str = "subdivision") -> Subdivision:
    """An int -> ``Uniform``; ``{"n": .., "ratio": ..}`` -> ``Graded``; ``{"fractions": [...]}`` or a list -> ``Edges``.

    Errors name ``field`` (e.g. ``subdivision.rod``).
    """
    try:
        return _parse_subdivision(value, field)
    except GeometryError as exc:
        msg = str(exc)
        for cls, key in (("Graded.ratio", "ratio"), ("Graded.n", "n"), ("Uniform.n", "n"), ("Edges.fractions", "fractions")):
            if msg.startswith(cls):  # name the configuration key, not the dataclass field
                msg = f"{field}.{key}" + msg[len(cls):]
        raise GeometryError(msg if msg.startswith(field) else f"{field}: {msg}") from None


def _parse_subdivision(value, field: str) -> Subdivision:
    if isinstance(value, (Uniform, Graded, Edges)):
        return value
    if isinstance(value, bool):
        raise GeometryError(f"{field} = {value!r}, allowed: an integer >= 1, {{n, ratio}} or {{fractions}}")
    if isinstance(value, (int, np.integer)):
        return Uniform(_check_count(field, value))
    if isinstance(value, float) and value.is_integer():
        raise GeometryError(f"{field} = {value!r}: a segment count must be an integer, not a float")
    if isinstance(value, (list, tuple)):
        return Edges(tuple(value))
    if isinstance(value, dict):
        keys = set(value)
        if keys == {"n"}:
            return Uniform(_check_count(f"{field}.n", value["n"]))
        if keys == {"n", "ratio"}:
            return Graded(_check_count(f"{field}.n", value["n"]), value["ratio"])
        if keys == {"fractions"}:
            return Edges(tuple(value["fractions"]))
        raise GeometryError(f"{field}: keys {sorted(keys)}, allowed: {{n}}, {{n, ratio}} or {{fractions}}")
    raise GeometryError(f"{field} = {value!r}, allowed: an integer >= 1, {{n, ratio}} or {{fractions}}")


@dataclass(frozen=True)
class Segments:
    """The segments of one part: ``edges`` in the part's frame and the volume ``names``."""

    part: str
    edges: np.ndarray
    names: tuple

    @property
    def n(self):
        return len(self.names)

    @property
    def lengths(self):
        return np.diff(self.edges)

    @property
    def centres(self):
        return 0.5 * (self.edges[:-1] + self.edges[1:])
