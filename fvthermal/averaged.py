"""Period means of a network's coefficients through the signal groups' own averagers (docs/model.md §8).

The default averaging (:meth:`fvthermal.compiled.CompiledNetwork.coefficients_mean`) evaluates every signal at every
sample of the period and forms the products the templates need (h·A) per sample and path: its cost is
``samples × paths``. A :class:`~fvthermal.network.SignalGroup` that knows the structure of its entries can do better:
with an ``averager`` it is asked, once per averaging, for exactly what the averaged network needs:

* ``pairs`` (P, 2): the (weighted) mean over the samples of ``sig[i] · sig[j]`` for each row ``(i, j)``, or of
  ``sig[i]`` alone where ``j == -1``;
* ``columns`` (C,): the per-sample values of those entries (the mass flows, whose positive and negative parts are
  averaged apart, and the gas volumes and their rates, whose ratio is averaged).

The averager must reproduce the sample means of ``func`` to round-off, or return None to decline (the engine then
averages sample by sample, as it does for a group without one); :class:`GroupMeans` assembles them into the
same :class:`~fvthermal.coefficients.Coefs` as the default path. The damper's signal
(:mod:`fvthermal.damper.averaging`) uses it to average its piecewise-linear overlaps analytically against each
chamber's shared h(t), so that an averaging costs ``samples × chambers + paths`` instead of ``samples × paths``.
"""

from __future__ import annotations

import numpy as np

from .errors import SolverError

__all__ = ["GroupMeans", "period_samples"]


class _Field:
    """Where the entries of one coefficient field come from: a constant background, or a pair/column slot of a group."""

    def __init__(self, n):
        self.const = np.ones(n)  # the value (no group), or the constant factor of a group's mean
        self.pos = {}  # group id -> (positions in the field, slot in that group's answer)


class GroupMeans:
    """The plan that maps every coefficient of a compiled network onto requests to its groups' averagers.

    ``GroupMeans(system).ok`` is false when some coefficient is a plain callable, comes from a group without an
    averager, or is a product of two different groups; the engine then averages sample by sample.
    """

    def __init__(self, system):
        self.ok = False
        self.groups, gid = [], {}
        arrays = [c for k in ("conduction", "convection", "radiation", "advection") for c in system._coef[k]]
        arrays += [system._src, system._gasV, system._gasVd]
        for arr in arrays:
            if arr.calls:
                return
            for g, _, _ in arr.groups:
                if getattr(g, "averager", None) is None:
                    return
                if id(g) not in gid:
                    gid[id(g)] = len(self.groups)
                    self.groups.append(g)
        if not self.groups:
            return
        self._pairs = [[] for _ in self.groups]
        self._cols = [[] for _ in self.groups]
        sys_ = system
        self.conduction = tuple(self._entries(c, gid, pairs=True) for c in sys_._coef["conduction"])
        self.convection = self._product(*sys_._coef["convection"], gid)
        self.radiation = self._product(*sys_._coef["radiation"], gid)
        if self.convection is None or self.radiation is None:
            return
        self.mdot = self._entries(sys_._coef["advection"][0], gid, pairs=False)
        self.source = self._entries(sys_._src, gid, pairs=True)
        self.transferred_ok = not sys_._adv_m.calls and all(id(g) in gid for g, _, _ in sys_._adv_m.groups)
        self.V = self._entries(sys_._gasV, gid, pairs=False)
        self.Vd = self._entries(sys_._gasVd, gid, pairs=False)
        self.pairs = [np.concatenate(p).reshape(-1, 2) if p else np.zeros((0, 2), np.int64) for p in self._pairs]
        self.columns = [np.concatenate(c) if c else np.zeros(0, np.int64) for c in self._cols]
        self.ok = True

    @staticmethod
    def _sources(arr, gid):
        """(group id, index) of every entry, -1 where the entry is a constant."""
        g_of = np.full(arr.n, -1, dtype=np.int64)
        i_of = np.full(arr.n, -1, dtype=np.int64)
        for g, pos, idx in arr.groups:
            g_of[pos] = gid[id(g)]
            i_of[pos] = idx
        return g_of, i_of

    def _request(self, store, g, keys):
        """Append ``keys`` (an int array: (n, 2) pairs or (n,) columns) to group ``g``'s requests; their slots."""
        start = sum(len(k) for k in store[g])
        store[g].append(np.asarray(keys, dtype=np.int64))
        return np.arange(start, start + len(keys))

    def _entries(self, arr, gid, pairs):
        """Each group entry of ``arr`` asked for as a mean (``pairs``) or as samples; constants kept as they are."""
        f = _Field(arr.n)
        f.const = np.array(arr.const, dtype=float)
        g_of, i_of = self._sources(arr, gid)
        for g in np.unique(g_of[g_of >= 0]):
            pos = np.flatnonzero(g_of == g)
            f.const[pos] = 1.0  # the factor of a group's mean (samples overwrite these positions)
            keys = np.stack([i_of[pos], np.full(len(pos), -1)], axis=1) if pairs else i_of[pos]
            f.pos[int(g)] = (pos, self._request(self._pairs if pairs else self._cols, int(g), keys))
        return f

    def _product(self, a, b, gid):
        n = a.n
        f = _Field(n)
        ga, ia = self._sources(a, gid)
        gb, ib = self._sources(b, gid)
        if np.any((ga >= 0) & (gb >= 0) & (ga != gb)):
            return None
        f.const = np.where(ga >= 0, 1.0, a.const) * np.where(gb >= 0, 1.0, b.const)
        g_any = np.where(ga >= 0, ga, gb)
        for g in np.unique(g_any[g_any >= 0]):
            pos = np.flatnonzero(g_any == g)
            i = np.where(ga[pos] >= 0, ia[pos], ib[pos])
            j = np.where((ga[pos] >= 0) & (gb[pos] >= 0), ib[pos], -1)
            f.pos[int(g)] = (pos, self._request(self._pairs, int(g), np.stack([i, j], axis=1)))
        return f

    def samples(self, arr, ts, T):
        """Values of the coefficient array ``arr`` (a field every entry of which is a constant or a group entry) at
        each of the times ``ts``, through the groups' averagers: (K, n)."""
        gid = {id(g): k for k, g in enumerate(self.groups)}
        g_of, i_of = self._sources(arr, gid)
        out = np.tile(np.asarray(arr.const, dtype=float), (len(ts), 1))
        for g in np.unique(g_of[g_of >= 0]):
            pos = np.flatnonzero(g_of == g)
            _, cols = self.groups[g].averager(ts, T, None, np.zeros((0, 2), np.int64), i_of[pos])
            out[:, pos] = cols
        return out

    # ------------------------------------------------------------ one averaging
    def __call__(self, ts, T, weights, rows=None):
        """``(exchange fields, source, V samples, Vd samples, mdot samples)`` averaged over ``ts`` at ``T``, or None
        where a group declined. With ``rows`` (indices of ``ts``, plain means) the pair of those over ``ts`` and over
        ``ts[rows]``, each group answering both from one evaluation where its averager takes ``rows``."""
        if rows is None:
            answers = [g.averager(ts, T, weights, self.pairs[k], self.columns[k]) for k, g in enumerate(self.groups)]
            return None if any(a is None for a in answers) else self._assemble(answers, len(ts))
        both = []
        for k, g in enumerate(self.groups):
            if self._takes_rows(k):
                got = g.averager(ts, T, None, self.pairs[k], self.columns[k], rows=rows)
            else:
                got = (g.averager(ts, T, None, self.pairs[k], self.columns[k]),
                       g.averager(ts[rows], T, None, self.pairs[k], self.columns[k]))
            if got is None or got[0] is None or got[1] is None:
                return None
            both.append(got)
        return (self._assemble([a for a, _ in both], len(ts)),
                self._assemble([b for _, b in both], len(np.arange(len(ts))[rows])))

    def _takes_rows(self, k) -> bool:
        """Whether group ``k``'s averager takes the keyword ``rows`` (:class:`~fvthermal.elements.SignalGroup`)."""
        if not hasattr(self, "_rows_ok"):
            self._rows_ok = {}
        got = self._rows_ok.get(k)
        if got is None:
            import inspect

            try:
                got = "rows" in inspect.signature(self.groups[k].averager).parameters
            except (TypeError, ValueError):
                got = False
            self._rows_ok[k] = got
        return got

    def _assemble(self, answers, K):
        """The fields of one averaging from every group's answer ``(means, samples)``."""

        def mean_of(f):
            out = f.const.copy()
            for g, (pos, slot) in f.pos.items():
                out[pos] = f.const[pos] * answers[g][0][slot]
            return out

        def samples_of(f):
            out = np.tile(f.const, (K, 1))
            for g, (pos, slot) in f.pos.items():
                out[:, pos] = answers[g][1][:, slot]
            return out

        exchange = {"conduction": tuple(mean_of(f) for f in self.conduction),
                    "convection": mean_of(self.convection), "radiation": mean_of(self.radiation)}
        return exchange, mean_of(self.source), samples_of(self.V), samples_of(self.Vd), samples_of(self.mdot)


def period_samples(period: float, samples: int, t_start: float = 0.0) -> np.ndarray:
    """Midpoint sample times of one period ``[t_start, t_start + period)``."""
    if not (period > 0 and np.isfinite(period)):
        raise SolverError(f"periodic: period={period!r} s, allowed: finite > 0")
    if int(samples) != samples or samples < 8:
        raise SolverError(f"periodic: samples={samples!r}, allowed: integer >= 8")
    return t_start + (np.arange(int(samples)) + 0.5) * (period / samples)
