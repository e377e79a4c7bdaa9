"""The time means of a compiled network's coefficients at frozen temperatures (period averaging, docs/model.md
§8.1): :class:`CoefficientMeans`, a base class of :class:`~fvthermal.compiled.CompiledNetwork` (its methods
:meth:`~CoefficientMeans.coefficients_mean` and :meth:`~CoefficientMeans.coefficient_samples` read the compiled
network's coefficient evaluators; nothing here is used without one).
"""

from __future__ import annotations

import numpy as np

from .coefficients import Coefs
from .errors import SolverError

__all__ = ["CoefficientMeans"]

_EXCHANGE = ("conduction", "convection", "radiation", "advection")


class CoefficientMeans:
    """The coefficient means and samples of :class:`~fvthermal.compiled.CompiledNetwork` (a base class of it)."""

    def coefficients_mean(self, ts, T, *, want_mdot: bool = False, weights=None, subset=None):
        """Coefficients averaged over the times ``ts`` at frozen ``T`` (period averaging, docs/model.md §8.1).

        Evaluated in chunks of times so that memory stays bounded for large
        networks. With ``want_mdot`` the per-sample mass flows of the same
        evaluation are returned in ``samples["mdot"]`` (K, n_adv), so that a
        caller who integrates them does not evaluate the signals again.
        ``weights`` (K,), summing to 1, replaces the plain mean by a weighted
        one (the windowed solver weights windows by their overlap with a step).
        With ``subset`` (a slice or index array of the times; plain means only; ``want_mdot`` goes with the
        first) the result is the pair ``(means over ts, means over ts[subset])``, the second from the same samples where the network is averaged
        sample by sample (a coarse rule nested in the full one: the periodic averager's control variate,
        :class:`fvthermal.periodic._Averager`).
        """
        ts = np.asarray(ts, dtype=float)
        K = len(ts)
        if subset is not None:
            if weights is not None:
                raise SolverError("coefficients_mean: subset takes plain means only (no weights)")
            sub = np.arange(K)[subset]
            if len(sub) == 0:
                raise SolverError("coefficients_mean: an empty subset of the sample times")
            if self._mean_plan() is not None:
                got = self._coefficients_mean_grouped(ts, T, want_mdot, None, rows=sub)
                if got is not None:  # the groups' averagers: the coarse rule asked of them with the full one
                    return got
            per = max(1, int(2e7 // max(1, 2 * self.n_exchange + len(self.source_names) + 1)))
            if K <= per:
                return self._coefficients_mean(ts, T, want_mdot, rows=sub)
            return (CoefficientMeans.coefficients_mean(self, ts, T, want_mdot=want_mdot),
                    CoefficientMeans.coefficients_mean(self, ts[sub], T))
        if weights is not None:
            weights = np.asarray(weights, dtype=float)
            if weights.shape != (K,) or not np.all(np.isfinite(weights)) or abs(weights.sum() - 1.0) > 1e-9:
                raise SolverError(f"coefficients_mean: weights of shape {weights.shape}, allowed: ({K},), finite, summing to 1")
        if self._mean_plan() is not None:
            out = self._coefficients_mean_grouped(ts, T, want_mdot, weights)
            if out is not None:
                return out
        per = max(1, int(2e7 // max(1, 2 * self.n_exchange + len(self.source_names) + 1)))
        if K <= per:
            return self._coefficients_mean(ts, T, want_mdot, weights)
        chunks = [slice(i, min(K, i + per)) for i in range(0, K, per)]
        if weights is None:
            parts = [(self._coefficients_mean(ts[c], T, want_mdot), (c.stop - c.start) / K) for c in chunks]
        else:
            parts = []
            for c in chunks:
                ws = float(weights[c].sum())
                if ws > 0:
                    parts.append((self._coefficients_mean(ts[c], T, want_mdot, weights[c] / ws), ws))
        w = np.array([wi for _, wi in parts], dtype=float)
        first = parts[0][0]
        ex = {}
        for k in _EXCHANGE:
            ex[k] = tuple(
                sum(wi * c.exchange[k][j] for (c, _), wi in zip(parts, w)) if j < (2 if k == "advection" else len(first.exchange[k])) else first.exchange[k][j]
                for j in range(len(first.exchange[k]))
            )
        src = sum(wi * c.source for (c, _), wi in zip(parts, w))
        gas = first.gas[:3] + (sum(wi * c.gas[3] for (c, _), wi in zip(parts, w)),)
        mdot = sum(wi * c.mdot for (c, _), wi in zip(parts, w))
        samples = {"mdot": np.concatenate([c.samples["mdot"] for c, _ in parts])} if want_mdot else None
        return Coefs(ex, src, gas, mdot, averaged=True, samples=samples)

    def _coefficients_mean_grouped(self, ts, T, want_mdot, weights, rows=None) -> Coefs:
        """:meth:`coefficients_mean` through the groups' averagers (:class:`fvthermal.averaged.GroupMeans`): the same
        means, each product asked of the group that knows its structure; None where a group declined. With
        ``rows`` (plain means) the pair over ``ts`` and over ``ts[rows]`` (``want_mdot`` goes with the first)."""
        got = self._plan(ts, T, weights, rows=rows) if rows is not None else self._plan(ts, T, weights)
        if got is None:
            return None
        if rows is not None:
            return (self._grouped_coefs(got[0], len(ts), want_mdot, None),
                    self._grouped_coefs(got[1], len(got[1][2]), False, None))
        return self._grouped_coefs(got, len(ts), want_mdot, weights)

    def _grouped_coefs(self, got, K, want_mdot, weights) -> Coefs:
        """The :class:`Coefs` of one averaging through the groups (:meth:`_coefficients_mean_grouped`)."""
        ex, src, V, Vd, m = got
        mean = _sample_mean(weights, K)
        exchange = {"conduction": ex["conduction"], "convection": (ex["convection"], np.ones(len(ex["convection"]))),
                    "radiation": (ex["radiation"], np.ones(len(ex["radiation"])))}
        c0, c1, Tr = self._adv_u
        exchange["advection"] = (mean(np.maximum(m, 0)), mean(np.maximum(-m, 0)), c0, c1, Tr)
        gas = (self._gas_m, self._gas_R, np.ones(V.shape[1]), mean(Vd / V))
        samples = {"mdot": np.array(m, dtype=float, copy=True)} if want_mdot else None
        return Coefs(exchange, src, gas, mean(m), averaged=True, samples=samples)

    def _coefficients_mean(self, ts, T, want_mdot=False, weights=None, rows=None):
        """Coefficients averaged over the times ``ts`` at frozen ``T`` (period averaging, docs/model.md §8.1).

        Products that the templates form (h·A) and the split of a signed mass
        flow into its positive and negative parts are averaged as products, so
        the averaged network is the exact period mean of the linear operator.
        With ``rows`` (sample indices) the pair of the means over all samples and over those rows.
        """
        cache = {"_time": self.time_cache}
        if rows is not None:
            whole, part = _sample_mean(None, len(ts)), (lambda x: _plain_mean(np.asarray(x)[rows]))
            mean = lambda x: (whole(x), part(x))  # noqa: E731  (both rules from the same samples)
        else:
            mean = _sample_mean(weights, len(ts))
        ex = {}
        for k in _EXCHANGE:
            vals = [c.many(ts, T, cache) for c in self._coef[k]]
            if k == "convection":
                ex[k] = (mean(vals[0] * vals[1]), np.ones(vals[0].shape[1]))
            elif k == "radiation":
                ex[k] = (mean(vals[0] * vals[1]), np.ones(vals[0].shape[1]))
            elif k == "advection":
                m = vals[0]
                ex[k] = (m,)  # split below
            else:
                ex[k] = tuple(mean(v) for v in vals)
        m = ex["advection"][0]
        mp, mn, mdot = mean(np.maximum(m, 0)), mean(np.maximum(-m, 0)), mean(m)
        src = mean(self._src.many(ts, T, cache))
        V = self._gasV.many(ts, T, cache)
        Vd = self._gasVd.many(ts, T, cache)
        gas = (self._gas_m, self._gas_R, np.ones(V.shape[1]), mean(Vd / V))
        c0, c1, Tr = self._adv_u
        if rows is not None:  # the pairs of means into two sets of coefficients
            out = []
            for r in (0, 1):
                exchange = {k: tuple(v[r] if isinstance(v, tuple) else v for v in ex[k])
                            for k in ("conduction", "convection", "radiation")}
                exchange["advection"] = (mp[r], mn[r], c0, c1, Tr)
                out.append(Coefs(exchange, src[r], gas[:3] + (gas[3][r],), mdot[r], averaged=True))
            if want_mdot:
                out[0].samples = {"mdot": np.array(m, dtype=float, copy=True)}
            return tuple(out)
        exchange = {k: ex[k] for k in ("conduction", "convection", "radiation")}
        exchange["advection"] = (mp, mn, c0, c1, Tr)
        samples = {"mdot": np.array(m, dtype=float, copy=True)} if want_mdot else None
        return Coefs(exchange, src, gas, mdot, averaged=True, samples=samples)

    def coefficient_samples(self, ts, T) -> dict:
        """Per-sample coefficients at the times ``ts`` with ``T`` frozen, in template order.

        Returns ``{"exchange": {kind: tuple of (K, n_kind) arrays}, "source": (K, n_src),
        "gas": (m, R, V (K, n_gas), Vdot (K, n_gas)), "mdot": (K, n_adv)}``.
        """
        cache = {"_time": self.time_cache}
        vals = {k: [c.many(ts, T, cache) for c in self._coef[k]] for k in _EXCHANGE}
        m = vals["advection"][0]
        c0, c1, Tr = self._adv_u
        ex = {k: tuple(vals[k]) for k in ("conduction", "convection", "radiation")}
        ex["advection"] = (np.maximum(m, 0.0), np.maximum(-m, 0.0), c0, c1, Tr)
        return {
            "exchange": ex,
            "source": self._src.many(ts, T, cache),
            "gas": (self._gas_m, self._gas_R, self._gasV.many(ts, T, cache), self._gasVd.many(ts, T, cache)),
            "mdot": m,
        }


def _plain_mean(x):
    """``np.mean(x, axis=0)``: for float64 samples its own two operations (the sum, then the division by the count:
    the same values to the bit) without its Python wrapper, which cost more than the sum on the averager's arrays."""
    x = np.asarray(x)
    if x.dtype == np.float64 and x.ndim:
        return np.add.reduce(x, axis=0) / x.shape[0]
    return np.mean(x, axis=0)


def _sample_mean(weights, K):
    """The mean over K samples (axis 0) of an array (or of a row broadcast to them): plain, or weighted."""
    if weights is None:
        return _plain_mean
    return lambda x: weights @ np.broadcast_to(x, (K,) + np.shape(x)[1:])
