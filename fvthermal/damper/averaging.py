"""Period means of the damper's coefficients at the cost of its chambers, not of its segments (docs/model.md §8).

Every area and sliding conductance of a compiled layout is ``multiplier × overlap(x)`` of two intervals whose ends move
affinely with the extension x (docs/model.md §3), so as a function of x it is piecewise linear with at most six breaks
(where two of its four end lines cross). Each convection path's h(t) is, in turn, either

* a function of the temperatures only (free convection, the gas gap, the rod outside: the classes not in
  :attr:`~fvthermal.damper.heat.ConvectionClasses.MOVING`), or
* shared by every segment of a part in one chamber (the internal-flow class: one h(t) per distinct parameter set;
  a method's ``columns``), or
* its own (the disc and the tube-outside classes, whose h also reads the wall temperature; few paths).

Which classes move is each method's ``moving`` (:mod:`fvthermal.damper.methods`).

The mean over the samples t_s (weights w_s) of ``h(t) · A(x(t))`` is therefore, per piece ``[e_q, e_q+1)`` of A,
``α_q Σ w_s h_s + β_q Σ w_s h_s x_s`` over the samples whose x lies in the piece: with the samples sorted by x once per
sample grid, two prefix sums per distinct h(t) answer every path by two look-ups per piece. An averaging then costs
``samples × distinct h`` plus ``paths × pieces`` instead of ``samples × paths``; it reproduces the sample-by-sample mean
to round-off (the prefix sums are carried in extended precision; tests/unit/damper/test_overlap_averaging.py).
Overlaps that move with the oil's thermal expansion (their breaks depend on the temperatures) are averaged sample by
sample, as are requests of any other form.
"""

from __future__ import annotations

import numpy as np

__all__ = ["OverlapAverager", "overlap_pieces"]

_PAIRS = ((0, 1), (2, 3), (0, 2), (0, 3), (1, 2), (1, 3))  # which end lines can cross: hi-hi, lo-lo, hi-lo


def overlap_pieces(c, m, mult, xs):
    """Pieces of ``mult × max(min(l0, l1) - max(l2, l3), 0)`` with lines ``l_k = c[:, k] + m[:, k] x``.

    ``xs`` are the sorted sample positions. Returns ``(alpha, beta, lo, hi)``, each (P, 7): on the samples
    ``xs[lo:hi]`` the function is ``alpha + beta x``.
    """
    P = len(mult)
    bps = np.full((P, 6), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k, (i, j) in enumerate(_PAIRS):
            dm = m[:, i] - m[:, j]
            cross = (c[:, j] - c[:, i]) / dm
            bps[:, k] = np.where(dm != 0, cross, np.inf)
    bps.sort(axis=1)
    edges = np.concatenate([np.full((P, 1), -np.inf), bps, np.full((P, 1), np.inf)], axis=1)
    left, right = edges[:, :-1], edges[:, 1:]
    with np.errstate(invalid="ignore"):
        rep = np.where(np.isfinite(left) & np.isfinite(right), 0.5 * (left + right),
                       np.where(np.isfinite(left), left + 1.0, np.where(np.isfinite(right), right - 1.0, 0.0)))
    val = c[:, None, :] + m[:, None, :] * rep[:, :, None]  # (P, 7, 4)
    ih = np.where(val[:, :, 0] <= val[:, :, 1], 0, 1)
    il = np.where(val[:, :, 2] >= val[:, :, 3], 2, 3)
    take = np.take_along_axis
    ch, mh = take(c, ih, axis=1), take(m, ih, axis=1)
    cl, ml = take(c, il, axis=1), take(m, il, axis=1)
    on = (ch + mh * rep) - (cl + ml * rep) > 0
    alpha = np.where(on, (ch - cl) * mult[:, None], 0.0)
    beta = np.where(on, (mh - ml) * mult[:, None], 0.0)
    lo = np.searchsorted(xs, left.ravel()).reshape(P, 7)
    hi = np.searchsorted(xs, right.ravel()).reshape(P, 7)
    keep = hi > lo
    return alpha * keep, beta * keep, np.where(keep, lo, 0), np.where(keep, hi, 0)


class _Grid:
    """What a sample grid fixes: positions, speeds, their order, and the pieces of every moving overlap."""

    def __init__(self, sig, ts):
        x, v, F = sig.kinematics(ts)
        self.x, self.v, self.F = x, v, F
        self.K = len(ts)
        self.xc = float(np.mean(x))
        self.order = np.argsort(x[:, 0], kind="stable")
        xs = x[self.order, 0] - self.xc
        self.xs = xs
        r = sig.var
        shift = sig.s1[r] * self.xc
        c = np.stack([sig.s_hi[r] + shift, sig.b0[r] + sig.b1[r] * self.xc, sig.s_lo[r] + shift,
                      sig.a0[r] + sig.a1[r] * self.xc], axis=1)
        m = np.stack([sig.s1[r], sig.b1[r], sig.s1[r], sig.a1[r]], axis=1)
        alpha, beta, lo, hi = overlap_pieces(c, m, sig.mult[r], xs)
        # keep only the pieces that hold samples and a non-zero overlap, row by row (CSR)
        keep = (hi > lo) & ((alpha != 0) | (beta != 0))
        self.count = keep.sum(axis=1)
        self.start = np.concatenate([[0], np.cumsum(self.count)[:-1]]).astype(np.int64)
        self.alpha, self.beta = alpha[keep], beta[keep]
        self.lo, self.hi = lo[keep].astype(np.int64), hi[keep].astype(np.int64)
        self.sloped = self.beta != 0


class OverlapAverager:
    """The damper signal's ``averager`` (:class:`fvthermal.network.SignalGroup`): see the module text."""

    #: decline below this many moving overlaps per distinct h(t) (measured crossover on the reference damper: ~2)
    decline_factor = 2.0

    def __init__(self, sig):
        self.sig = sig
        c = sig.rec
        self.nc = c.n_conv
        nrow = len(sig.mult)
        self.kind = np.zeros(nrow, dtype=np.int8)  # 0 constant, 1 moving (pieces), 2 moving with the expansion
        self.kind[sig.var] = 1
        self.kind[sig.var_T] = 2
        self.var_pos = np.full(nrow, -1)
        self.var_pos[sig.var] = np.arange(len(sig.var))
        # each convection path's h = scale × column u of H(t); column 0 is 1 (h depends on T only)
        cl = c.classes
        self.u = np.zeros(self.nc, dtype=np.int64)
        self.moving = [k for k in cl.MOVING if k in cl.arr]
        self.static = [k for k in cl.arr if k not in cl.MOVING]
        col = 1
        self.cols = {}
        for k in self.moving:  # a method's distinct h(t) (the internal flow: one per parameter set; else one per path)
            n, inv = cl.columns(k)
            self.u[cl.arr[k]["path"]] = col + inv
            self.cols[k] = slice(col, col + n)
            col += n
        self.U = col
        self._grids = {}
        self.answered = 0

    def _grid(self, ts):
        key = (ts.shape, ts.tobytes())
        g = self._grids.get(key)
        if g is None:
            if len(self._grids) >= 4:
                self._grids.pop(next(iter(self._grids)))
            g = self._grids[key] = _Grid(self.sig, ts)
        return g

    def _h(self, g, T):
        """(H (K, U), scale (nc,)): h of path k at the samples is ``scale[k] * H[:, u[k]]``."""
        sig, cl = self.sig, self.sig.rec.classes
        H = np.empty((g.K, self.U))
        H[:, 0] = 1.0
        scale = np.ones(self.nc)
        if self.moving:
            ctx = sig.context(g.K, g.v, T)
            for k in self.moving:
                H[:, self.cols[k]] = cl.h_columns(k, ctx)
        if self.static:
            ctx1 = sig.context(1, np.zeros((1, 1)), T)
            for k in self.static:
                scale[cl.arr[k]["path"]] = cl.class_h(k, ctx1)[0]
        return H, scale

    def __call__(self, ts, T, weights, pairs, columns):
        sig = self.sig
        if len(pairs) and len(sig.var) < self.decline_factor * self.U:  # a small network: sampling is cheaper
            return None
        ts = np.asarray(ts, dtype=float)
        g = self._grid(ts)
        T = np.asarray(T, dtype=float)
        w = np.full(g.K, 1.0 / g.K) if weights is None else np.asarray(weights, dtype=float)
        delta = sig.delta(g.x, T)
        tail = sig.tail(g.x, g.v, g.F, T, delta)
        H, scale = self._h(g, T)
        WH = (w[:, None] * H)[g.order].astype(np.longdouble)
        P0 = np.concatenate([np.zeros((1, self.U), np.longdouble), np.cumsum(WH, axis=0)])
        P1 = np.concatenate([np.zeros((1, self.U), np.longdouble), np.cumsum(WH * g.xs[:, None], axis=0)])
        i, j = pairs[:, 0].copy(), pairs[:, 1].copy()
        swap = (j >= 0) & (j < self.nc)  # (A, h) -> (h, A)
        i[swap], j[swap] = j[swap], i[swap]
        off_A, off_t, nc = sig.off_A, sig.off_mdot, self.nc
        hA = (i < nc) & (j == i + off_A)  # h·A of one convection path
        area = (j < 0) & (i >= off_A) & (i < off_t)  # an area or sliding conductance alone
        hal = (j < 0) & (i < nc)  # an h alone
        tl = (j < 0) & (i >= off_t)  # a flow, source or gas entry
        means = np.zeros(len(i))
        rows = np.concatenate([i[hA] - sig.off_h, i[area] - off_A])
        ucol = np.concatenate([self.u[i[hA]], np.zeros(int(area.sum()), np.int64)])
        fac = np.concatenate([scale[i[hA]], np.ones(int(area.sum()))])
        means[np.concatenate([np.flatnonzero(hA), np.flatnonzero(area)])] = fac * self._rows(g, rows, ucol, P0, P1, H, w, delta)
        means[hal] = scale[i[hal]] * np.asarray(P0[-1, self.u[i[hal]]], dtype=float)
        means[tl] = w @ tail[:, i[tl] - off_t]
        rest = ~(hA | area | hal | tl)
        cols_tail = columns >= off_t
        full = None
        if rest.any() or not cols_tail.all():  # any other request: from the samples themselves
            full = sig.combine(sig.time_part(ts), T)
            other = np.where(j[rest] >= 0, full[:, np.maximum(j[rest], 0)], 1.0)
            means[rest] = w @ (full[:, i[rest]] * other)
        self.answered += 1
        samples = np.empty((g.K, len(columns)))
        samples[:, cols_tail] = tail[:, columns[cols_tail] - off_t]
        if full is not None:
            samples[:, ~cols_tail] = full[:, columns[~cols_tail]]
        return means, samples

    def _rows(self, g, rows, ucol, P0, P1, H, w, delta):
        """Weighted mean of ``h_u(t) · overlap_row(x(t))`` for each (row, u)."""
        sig = self.sig
        out = np.empty(len(rows))
        kind = self.kind[rows]
        k0 = kind == 0
        out[k0] = sig.const_val[rows[k0]] * np.asarray(P0[-1, ucol[k0]], dtype=float)
        k1 = np.flatnonzero(kind == 1)
        if len(k1):
            vp = self.var_pos[rows[k1]]
            cnt = g.count[vp]
            # the pieces of the requested rows, flat: piece q of request r is start[r] + q
            first = np.repeat(g.start[vp] - np.concatenate([[0], np.cumsum(cnt)[:-1]]), cnt)
            q = first + np.arange(int(cnt.sum()))
            u = np.repeat(ucol[k1], cnt)
            U = P0.shape[1]
            f0, f1 = P0.ravel(), P1.ravel()
            lo, hi = g.lo[q] * U + u, g.hi[q] * U + u
            val = g.alpha[q] * (f0[hi] - f0[lo])
            sl = g.sloped[q]
            val[sl] += g.beta[q][sl] * (f1[hi[sl]] - f1[lo[sl]])
            row = np.repeat(np.arange(len(k1)), cnt)
            out[k1] = np.bincount(row, weights=np.asarray(val, dtype=float), minlength=len(k1))
        k2 = np.flatnonzero(kind == 2)
        if len(k2):
            ov = sig.overlaps_rows(g.x, rows[k2], delta)  # (K, n)
            out[k2] = w @ (ov * H[:, ucol[k2]])
        return out
