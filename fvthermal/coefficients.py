"""The coefficients of a compiled network's paths: where each entry comes from (a constant, a signal group's entry, a
callable), their evaluation at one time or at many (the time-only parts of split groups cached per sample grid), and
the :class:`Coefs` a solver step uses."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import compress, repeat
from operator import attrgetter, is_, not_

import numpy as np

from .elements import Signal

_NUMBERS = {float, int, np.float64, np.int64}
_group, _index = attrgetter("group"), attrgetter("index")

__all__ = ["Coefs", "TimePartCache"]


def _evaluate_group(g, t, T, cache, many):
    """Evaluate a signal group at one time or (``many``) at an array of times, T frozen.

    A group with a time/temperature split (:class:`~fvthermal.network.SignalGroup`
    ``time_part`` / ``combine``) has its time-only part taken from the cache that
    ``cache["_time"]`` points to (a :class:`TimePartCache`), so that it is computed
    once per sample grid, however often the temperatures change.
    """
    if g.time_part is not None:
        tc = cache.get("_time")
        tp = tc.get(g, t) if tc is not None else g.time_part(t)
        return np.asarray(g.combine(tp, T), dtype=float)
    if not many or g.vectorized_time:
        return np.asarray(g.func(t, T), dtype=float)
    return np.array([np.asarray(g.func(tk, T), dtype=float) for tk in t])


class TimePartCache:
    """The time-only parts of split signal groups, kept per sample grid (a few grids, least recently used dropped).

    The key is the group and the exact bytes of the time array, so a cached
    value is only ever reused for the very same times.
    """

    def __init__(self, max_grids: int = 8):
        self.max_grids = int(max_grids)
        self._store: dict = {}
        self.hits = 0
        self.misses = 0

    def get(self, g, t):
        ta = np.asarray(t, dtype=float)
        key = (id(g), ta.shape, ta.tobytes())
        val = self._store.pop(key, None)
        if val is None:
            self.misses += 1
            val = g.time_part(ta if ta.ndim else float(ta))
            while len(self._store) >= self.max_grids:
                self._store.pop(next(iter(self._store)))
        else:
            self.hits += 1
        self._store[key] = val  # most recent last
        return val

    def clear(self):
        self._store.clear()


class _CoefArray:
    """Values of one coefficient field over all paths of one type."""

    def __init__(self, owner_kind: str, field: str, specs: list, names: list):
        self.field = field
        self.n = len(specs)
        self.const = np.zeros(self.n)
        groups: dict = {}
        self.calls = []
        types = list(map(type, specs))
        kinds = set(types)
        numbers = kinds - {Signal} <= _NUMBERS
        sig = None
        if Signal in kinds and numbers:  # Signals (and numbers): one group gives every Signal entry? (C loops)
            is_sig = None if kinds == {Signal} else list(map(is_, types, repeat(Signal)))
            sig = specs if is_sig is None else list(compress(specs, is_sig))
            if len(set(map(_group, sig))) != 1:  # (a group hashes by identity)
                sig = None
        if sig is not None:  # the bulk: one group gives every Signal entry, numbers the rest
            if is_sig is None:
                pos = np.arange(self.n)
            else:
                mask = np.array(is_sig, dtype=bool)
                pos = np.flatnonzero(mask)
                self.const[~mask] = list(map(float, compress(specs, map(not_, is_sig))))
            groups[sig[0].group] = (pos, np.fromiter(map(_index, sig), np.int64, len(sig)))
        elif kinds and kinds <= _NUMBERS:  # constants only
            self.const = np.array(specs, dtype=float)
        else:
            for i, s in enumerate(specs):
                if isinstance(s, Signal):
                    groups.setdefault(s.group, ([], []))
                    groups[s.group][0].append(i)
                    groups[s.group][1].append(s.index)
                elif callable(s):
                    self.calls.append((i, s, names[i]))
                else:
                    self.const[i] = float(s)
        self.groups = [(g, np.array(pos), np.array(idx)) for g, (pos, idx) in groups.items()]
        self.static = not self.groups and not self.calls
        # the common case: one group gives every entry, as a contiguous block -> a view, no copy
        self.block = None
        if len(self.groups) == 1 and not self.calls:
            g, pos, idx = self.groups[0]
            if len(pos) == self.n and np.array_equal(pos, np.arange(self.n)) and np.array_equal(idx, idx[0] + np.arange(self.n)):
                self.block = (g, slice(int(idx[0]), int(idx[0]) + self.n))
        # one group gives every entry, in any order: a single gather, no constant background to tile
        self.perm = None
        if self.block is None and len(self.groups) == 1 and not self.calls:
            g, pos, idx = self.groups[0]
            if len(pos) == self.n and len(np.unique(pos)) == self.n:
                perm = np.empty(self.n, dtype=np.int64)
                perm[pos] = idx
                self.perm = (g, perm)
        self.owner_kind = owner_kind
        self.names = names

    def _group(self, g, t, T, cache, many=False):
        key = ("many", id(g)) if many else id(g)
        val = cache.get(key)
        if val is None:
            val = _evaluate_group(g, t, T, cache, many)
            cache[key] = val
        return val

    def __call__(self, t, T, cache):
        if self.static:
            return self.const
        if self.block is not None:
            return self._group(self.block[0], t, T, cache)[self.block[1]]
        if self.perm is not None:
            return self._group(self.perm[0], t, T, cache)[self.perm[1]]
        out = self.const.copy()
        for g, pos, idx in self.groups:
            out[pos] = self._group(g, t, T, cache)[idx]
        for i, f, _ in self.calls:
            out[i] = f(t, T)
        return out

    def many(self, ts, T, cache):
        """Values at each of the times ``ts`` (shape (K,)) with T frozen: (K, n)."""
        K = len(ts)
        if self.static:
            return np.broadcast_to(self.const, (K, self.n))
        if self.block is not None:
            return self._group(self.block[0], ts, T, cache, many=True)[:, self.block[1]]
        if self.perm is not None:
            return self._group(self.perm[0], ts, T, cache, many=True)[:, self.perm[1]]
        out = np.tile(self.const, (K, 1))
        for g, pos, idx in self.groups:
            out[:, pos] = self._group(g, ts, T, cache, many=True)[:, idx]
        for i, f, _ in self.calls:
            out[:, i] = [f(tk, T) for tk in ts]
        return out


@dataclass
class Coefs:
    """Coefficient values of every path at one instant (or averaged over a period).

    ``exchange[kind]`` is a tuple of arrays in the template's coefficient order;
    ``source`` the source powers [W]; ``gas`` (m, R, V, Vdot) of each gas;
    ``mdot`` the signed mass flow of each advection path [kg/s].
    """

    exchange: dict
    source: np.ndarray
    gas: tuple
    mdot: np.ndarray
    static: bool = False
    dQ: np.ndarray | None = None  # additive correction of the exchange rates [W] (ripple correction)
    dgas: np.ndarray | None = None  # additive correction of the gas work [W]
    averaged: bool = False  # mean over samples (mdot+ and mdot- are then mean gross flows, not parts of one mdot)
    samples: dict | None = None  # per-sample extras an averaging asked for (e.g. "mdot": (K, n_adv))
