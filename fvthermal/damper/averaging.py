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
        self.plans = {}  # per request (OverlapAverager._request): where its rows read (OverlapAverager._rows_plan)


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
        self._requests = {}  # the requests sorted (:meth:`_request`), per pair of request arrays
        self._n_requests = 0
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

    def _request(self, pairs, columns):
        """What a request ``(pairs, columns)`` asks, sorted once (the engine asks the same arrays at every averaging):
        which pairs are an h·A, an area alone, an h alone, a tail entry, or anything else, and where they go."""
        key = (id(pairs), id(columns))
        got = self._requests.get(key)
        if got is not None and got[0] is pairs and got[1] is columns:
            return got[2]
        sig, nc = self.sig, self.nc
        i, j = pairs[:, 0].copy(), pairs[:, 1].copy()
        swap = (j >= 0) & (j < nc)  # (A, h) -> (h, A)
        i[swap], j[swap] = j[swap], i[swap]
        off_A, off_t = sig.off_A, sig.off_mdot
        hA = (i < nc) & (j == i + off_A)  # h·A of one convection path
        area = (j < 0) & (i >= off_A) & (i < off_t)  # an area or sliding conductance alone
        hal = (j < 0) & (i < nc)  # an h alone
        tl = (j < 0) & (i >= off_t)  # a flow, source or gas entry
        rest = ~(hA | area | hal | tl)
        cols_tail = columns >= off_t
        req = dict(
            n=len(i), i_hA=i[hA],
            rows=np.concatenate([i[hA] - sig.off_h, i[area] - off_A]),
            ucol=np.concatenate([self.u[i[hA]], np.zeros(int(area.sum()), np.int64)]),
            dest=np.concatenate([np.flatnonzero(hA), np.flatnonzero(area)]),
            hal=hal, i_hal=i[hal], u_hal=self.u[i[hal]], tl=tl, t_tl=i[tl] - off_t,
            rest=rest, any_rest=bool(rest.any()), i_rest=i[rest], j_rest=j[rest],
            cols_tail=cols_tail, all_tail=bool(cols_tail.all()), c_tail=columns[cols_tail] - off_t,
            c_full=columns[~cols_tail], key=self._n_requests)
        self._n_requests += 1  # a key no other request has had (the grids' plans are kept under it)
        if not len(pairs):  # a flows-only request (GroupMeans.samples) builds new arrays each time: not worth keeping
            return req
        if len(self._requests) >= 8:
            self._requests.pop(next(iter(self._requests)))
        self._requests[key] = (pairs, columns, req)
        return req

    def __call__(self, ts, T, weights, pairs, columns, rows=None):
        """``(means, samples)`` of the request over ``ts`` (the engine's averager protocol,
        :class:`fvthermal.elements.SignalGroup`), or None to decline. With ``rows`` (indices of ``ts``; plain means)
        the pair of answers over ``ts`` and over ``ts[rows]``, the second from the first's samples of h and of the
        tail (the same values: both are elementwise in the samples)."""
        sig = self.sig
        if len(pairs) and len(sig.var) < self.decline_factor * self.U:  # a small network: sampling is cheaper
            return None
        ts = np.asarray(ts, dtype=float)
        g = self._grid(ts)
        T = np.asarray(T, dtype=float)
        w = np.full(g.K, 1.0 / g.K) if weights is None else np.asarray(weights, dtype=float)
        req = self._request(pairs, columns)
        delta = sig.delta(g.x, T)
        tail = sig.tail(g.x, g.v, g.F, T, delta)
        H, scale = self._h(g, T)
        out = self._answer(g, ts, T, w, req, tail, H, scale, delta)
        self.answered += 1
        if rows is None:
            return out
        sub = np.arange(g.K)[rows]
        g2 = self._grid(ts[sub])
        d2 = delta[sub] if np.ndim(delta) else delta
        return out, self._answer(g2, ts[sub], T, np.full(g2.K, 1.0 / g2.K), req, tail[sub], H[sub], scale, d2)

    def _answer(self, g, ts, T, w, req, tail, H, scale, delta):
        """``(means, samples)`` of the request ``req`` on the grid ``g`` from the samples of the tail and of h."""
        sig = self.sig
        WH = (w[:, None] * H)[g.order].astype(np.longdouble)
        P0 = np.concatenate([np.zeros((1, self.U), np.longdouble), np.cumsum(WH, axis=0)])
        P1 = np.concatenate([np.zeros((1, self.U), np.longdouble), np.cumsum(WH * g.xs[:, None], axis=0)])
        PP = (P0, P1)
        means = np.zeros(req["n"])
        vals = self._rows(g, req, PP, H, w, delta)
        nh = len(req["i_hA"])
        dest = req["dest"]
        means[dest[:nh]] = scale[req["i_hA"]] * vals[:nh]
        means[dest[nh:]] = vals[nh:]
        means[req["hal"]] = scale[req["i_hal"]] * np.asarray(P0[-1, req["u_hal"]], dtype=float)
        means[req["tl"]] = w @ tail[:, req["t_tl"]]
        full = None
        if req["any_rest"] or not req["all_tail"]:  # any other request: from the samples themselves
            full = sig.combine(sig.time_part(ts), T)
            jr = req["j_rest"]
            other = np.where(jr >= 0, full[:, np.maximum(jr, 0)], 1.0)
            means[req["rest"]] = w @ (full[:, req["i_rest"]] * other)
        cols_tail = req["cols_tail"]
        samples = np.empty((g.K, len(req["cols_tail"])))
        samples[:, cols_tail] = tail[:, req["c_tail"]]
        if full is not None:
            samples[:, ~cols_tail] = full[:, req["c_full"]]
        return means, samples

    def _rows(self, g, req, PP, H, w, delta):
        """Weighted mean of ``h_u(t) · overlap_row(x(t))`` for each (row, u) of the request ``req`` (:meth:`_request`),
        from the prefix sums ``PP`` = (P0, P1) of ``w h`` and ``w h x``."""
        plan = g.plans.get(req["key"])
        if plan is None or plan[0] is not req:
            plan = g.plans[req["key"]] = (req, self._rows_plan(g, req["rows"], req["ucol"]))
        p = plan[1]
        out = np.empty(len(req["rows"]))
        P0, P1 = PP
        out[p["k0"]] = p["c0"] * np.asarray(P0[-1, p["u0"]], dtype=float)
        if p["n1"]:
            f0, f1 = P0.ravel(), P1.ravel()
            val = p["alpha"] * (f0[p["hi0"]] - f0[p["lo0"]])
            sl = p["sl"]
            val[sl] += p["beta"] * (f1[p["hi1"]] - f1[p["lo1"]])
            out[p["k1"]] = np.bincount(p["row"], weights=np.asarray(val, dtype=float), minlength=p["n1"])
        if len(p["k2"]):
            ov = self.sig.overlaps_rows(g.x, p["r2"], delta)  # (K, n)
            out[p["k2"]] = w @ (ov * H[:, p["u2"]])
        return out

    def _rows_plan(self, g, rows, ucol):
        """Where :meth:`_rows` reads each (row, u) on the grid ``g``: the constant rows' values, the moving rows'
        pieces (flat positions in the prefix sums), the rows that move with the expansion."""
        sig, U = self.sig, self.U
        kind = self.kind[rows]
        k0 = kind == 0
        p = dict(k0=k0, c0=sig.const_val[rows[k0]], u0=ucol[k0])
        k1 = np.flatnonzero(kind == 1)
        p["k1"], p["n1"] = k1, len(k1)
        if len(k1):
            vp = self.var_pos[rows[k1]]
            cnt = g.count[vp]
            # the pieces of the requested rows, flat: piece q of request r is start[r] + q
            first = np.repeat(g.start[vp] - np.concatenate([[0], np.cumsum(cnt)[:-1]]), cnt)
            q = first + np.arange(int(cnt.sum()))
            u = np.repeat(ucol[k1], cnt)
            lo, hi = g.lo[q] * U + u, g.hi[q] * U + u
            sl = g.sloped[q]
            p.update(alpha=g.alpha[q], lo0=lo, hi0=hi, sl=sl, beta=g.beta[q][sl], lo1=lo[sl],
                     hi1=hi[sl], row=np.repeat(np.arange(len(k1)), cnt))
        k2 = np.flatnonzero(kind == 2)
        p.update(k2=k2, r2=rows[k2], u2=ucol[k2])
        return p
