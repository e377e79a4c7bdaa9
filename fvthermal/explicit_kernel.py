"""The explicit Euler step as a few dozen whole-array operations per step (docs/model.md §8), for :func:`fvthermal.explicit.solve_explicit`.

What does not depend on T or t is prepared once (:class:`_Plan`): where every
coefficient comes from (:class:`_Gather`), one gather of the end temperatures,
and one dense matrix ``W`` that maps the per-step path quantities to every
per-volume sum the step needs (energy and mass increments, boundary and source
energies, the Jacobian's diagonal for the stability check). The rates are the
templates of :mod:`fvthermal.symbolic` (docs/model.md §5), tested equal to the
reference loop of :func:`~fvthermal.explicit.solve_explicit` (``_path="reference"``).
"""

from __future__ import annotations


import weakref

import numpy as np
import scipy.sparse as sps

from .errors import SolverError
from .stability import refuse_step
from .stepping import _check_finite

__all__: list = []


def _explicit_kernel_loop(system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog, compiled=True):
    """The explicit Euler step of :func:`solve_explicit` in about thirty whole-array operations (plan: :class:`_Plan`).

    Per step: each signal group once, one gather of every coefficient and one
    of the end temperatures, the path rates and their T-derivatives
    (conduction/convection ``g (T_a - T_b)``; advection ``mdot+ u(T_a) - mdot- u(T_b)``
    written out; radiation from its template), one product ``W @ z`` for the
    energy and mass increments, the boundary and source energies and the
    Jacobian's diagonal, and the closed-form inverse of ``u(T)``, whose square
    root is ``c(T)`` (``c0^2 + 2 c1 u = (c0 + c1 (T - T_r))^2``) and gives the
    heat capacities ``M c`` for the next stability check (a flagged step is
    confirmed with :meth:`~fvthermal.compiled.CompiledNetwork.specific_heat`).
    The templates of :mod:`fvthermal.symbolic` define these rates; the
    reference loop (``_path="reference"``) uses them directly and is tested equal.

    Where every signal group offers a compiled form (``compiled``, :mod:`fvthermal.explicit_numba`), the same step
    runs compiled in blocks of steps (the outputs recorded inside them); ``compiled=False`` keeps this numpy loop
    (the oracle).
    """
    from .symbolic import TEMPLATES

    P = _plan(system, dt)
    if compiled and _offers_compiled(P):
        from .explicit_numba import compiled_loop  # imports numba (~0.3 s): only where a group offers a compiled form

        done = compiled_loop(P, system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog)
        if done is not None:
            return done
    grids = _announce_steps(P, t0, dt, nsteps)
    n, nb, na, nr, ncc = system.n, system.nb, P.na, P.nr, P.ncc
    W, z, gather, tr = P.W, np.zeros(P.nz), P.gather, P.transferred
    zW = z[P.k0:]
    q_r, da_r, db_r = (getattr(TEMPLATES["radiation"], f) for f in ("_q", "_da", "_db"))
    Tx, Tg = np.empty(n + nb), np.empty(len(P.gidx))
    Tx[n:] = system.boundary_T(t0) if nb else 0.0
    vary_bT = nb and not system._const_bT
    zc, zQ, zVd, zV, zm, zms, zpair = (z[s_] for s_ in (slice(0, P.n_coef), P.Q, P.Vd, P.V, P.mdot,
                                                              P.mstep, P.mdot_pair))
    zg1, zg2, zQcc, zg, zwg, zgw, zF, zAr, zQr, zdr = (z[s_] for s_ in (P.g1, P.g2, P.Qcc, P.g, P.wg, P.gw, P.F, P.Ar, P.Qr, P.dr))
    X = z[P.adv].reshape(2, 2 * na)  # [[mdot+ u(T_a), -mdot- u(T_b)], [mdot+ u'(T_a), -mdot- u'(T_b)]]
    m2 = np.empty((2, na))  # [mdot+, -mdot-]
    m2p, m2n = m2
    m2f, a_C1, a_C0, a_Tr, sgn = m2.reshape(-1), P.a_C1, P.a_C0, P.a_Tr, np.array([[1.0], [-1.0]])
    d0 = np.empty(2 * na)  # T - T_r at the stream ends
    X0 = X[0]
    Ta, Tb, Tra, Trb, Tadv, Tgas = (Tg[s_] for s_ in (P.t_a, P.t_b, P.t_ra, P.t_rb, P.t_adv, P.t_gas))
    dTcc, absm, gm = np.empty(ncc), np.empty(2 * na), np.empty(na)
    acc = np.concatenate([E, M if P.has_liq else np.zeros(0), bnd_J, src_J])
    E = acc[:n]
    if P.has_liq:
        M = acc[n:2 * n]
    rM = acc[:P.n_acc]
    e, disc, c, den = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    c0, Tr, c0sq, c1x2, quad, has_liq = system.c0, system.Tr, P.c0sq, P.c1x2, P.quad, P.has_liq
    cap = M * system.specific_heat(T)
    absd, over, r_diag, scale = np.empty(n), np.empty(n, dtype=bool), P.r_diag, dt * (1.0 + 1e-12)
    all_m, not_m, negmR = P.all_m, P.not_m, P.negmR
    g_dyn, gas_dyn = P.g_dynamic, P.gas_dynamic
    m_cur = tr(t0, T) if tr is not None else None
    t_out, k_out, n_out = rec.t_eval, rec.k, len(rec.t_eval)
    names, t, first = system.names, t0, True
    gidx = P.gidx
    lo, hi = P.bounds()
    ok, n_ok = np.empty((2, P.n_coef), bool), 2 * P.n_coef
    ok_lo, ok_hi = ok  # both bounds counted in one call
    gather.fill(zc)
    t_out = t_out.tolist()
    # per step some thirty numpy calls on a few numbers each: their call overhead is the step's cost, so the calls are
    # the cheapest forms (ufuncs with out= and array operands, count_nonzero for the tests, the dense W's dot into a
    # buffer)
    count = np.count_nonzero
    dense_W = isinstance(W, np.ndarray)
    Wdot = W.dot if dense_W else None
    r = np.empty(W.shape[0])
    r_d, r_acc = r[r_diag], r[:P.n_acc]
    has_gw = len(zgw) > 0
    thr = t_out[k_out] if k_out < n_out else np.inf  # the next output time
    zero_a, zero_n, neg = np.zeros(na), np.zeros(n), np.empty(n, dtype=bool)
    # the ufuncs as local names (a global and an attribute look-up less per call)
    (_abs, _add, _copyto, _divide, _greater, _greater_equal, _less, _less_equal, _maximum, _minimum, _multiply, _sqrt,
     _subtract) = (np.abs, np.add, np.copyto, np.divide, np.greater, np.greater_equal, np.less, np.less_equal,
                   np.maximum, np.minimum, np.multiply, np.sqrt, np.subtract)
    for step in range(nsteps + 1):
        gather(t, T, zc)
        _greater_equal(zc, lo, out=ok_lo)  # every coefficient finite, the first ones >= 0, gas volumes > 0
        _less_equal(zc, hi, out=ok_hi)
        if count(ok) != n_ok:
            system.coefficients(t, T)  # raises, naming the path
            raise SolverError(f"explicit: a non-finite coefficient at t = {t:.6g} s (step {step})")
        last = step == nsteps
        h = 0.0 if last else (dt if step + 1 < nsteps else t1 - (t0 + step * dt))
        t_new = t1 if step + 1 >= nsteps else t0 + (step + 1) * dt
        if h != dt and not last:
            W = P.scaled(h, dt)
            Wdot = W.dot if dense_W else None
        Tx[:n] = T
        if vary_bT:
            Tx[n:] = system.boundary_T(t)
        Tg[:] = Tx[gidx]
        if ncc:
            if g_dyn or first:
                _multiply(zg1, zg2, out=zg)
            _subtract(Ta, Tb, out=dTcc)
            _multiply(zg, dTcc, out=zQcc)
        if nr:
            zQr[:] = q_r(zF, zAr, Tra, Trb)
            zdr[:nr] = da_r(zF, zAr, Tra, Trb)
            zdr[nr:] = db_r(zF, zAr, Tra, Trb)
        if na:
            if tr is not None and not last:  # the stream carries the moved mass m(t_n+1) - m(t_n) (docs/model.md §4)
                m_next = tr(t_new, T)
                _subtract(m_next, m_cur, out=zms)
                zms /= h
                m_cur = m_next
                if not all_m:
                    _copyto(zms, zm, where=not_m)
                _abs(zpair, out=absm)  # the sampled gross exchange is kept (CompiledNetwork.with_mdot)
                _maximum(absm[:na], absm[na:], out=gm)
                _multiply(sgn, gm, out=m2)
                m2 += zms
                m2 *= 0.5
                _minimum(m2n, 0.0, out=m2n)
            else:
                _maximum(zm, zero_a, out=m2p)
                _minimum(zm, zero_a, out=m2n)
            _subtract(Tadv, a_Tr, out=d0)
            _multiply(a_C1, d0, out=X)
            X += a_C0  # [c0 + c1/2 d, c0 + c1 d]
            X0 *= d0  # [u, u'] (the second row's factor is 1)
            X *= m2f
        if has_gw:
            if gas_dyn or first:
                _multiply(negmR, zVd, out=zwg)
                zwg /= zV
            _multiply(zwg, Tgas, out=zgw)
        first = False
        if dense_W:
            Wdot(zW, out=r)
        else:
            r = W @ zW
            r_d, r_acc = r[r_diag], r[:P.n_acc]
        if thr <= (t_new if not last else t) + 1e-9 * max(1.0, abs(t_new)):
            Q = np.concatenate([zQcc, zQr, X[0, :na] + X[0, na:]])
            rec.push(t, T, M, Q, zQ)
            k_out = rec.k
            thr = t_out[k_out] if k_out < n_out else np.inf
        if last:
            break
        _abs(r_d, out=absd)
        _greater(absd, cap, out=over)
        if count(over):  # confirmed with the exact capacities M c(T) (explicit_stable_step)
            diag = absd / scale
            cap_x = M * system.specific_heat(T)
            if np.any(h * diag > cap_x):
                refuse_step(system, t, T, M, h, step)  # the number quoted is explicit_stable_step's
        rM += r_acc
        _divide(E, M, out=e)
        if quad:
            _multiply(c1x2, e, out=disc)
            disc += c0sq
            if count(_less(disc, zero_n, out=neg)):
                system.temperature_from_energy(E, M)  # raises, naming the volume
            _sqrt(disc, out=c)
            _add(c0, c, out=den)
            e += e
            T = Tr + e / den
            _multiply(M, c, out=cap)  # M c(T) at the new state
        else:
            T = Tr + e / c0
            if has_liq:
                _multiply(M, c0, out=cap)
        t = t_new
        if step % 1000 == 0:
            _check_finite(system, T, t)
            prog(t)
    stats.steps += nsteps
    _check_finite(system, T, t)
    for announce in grids:
        announce(t0, dt, 0)
    ns = len(src_J)
    bnd_J[:] = acc[P.n_acc - nb - ns:P.n_acc - ns]
    src_J[:] = acc[P.n_acc - ns:P.n_acc]
    return T, M.copy(), E.copy()


def _offers_compiled(P) -> bool:
    """Whether every signal group of the plan offers a compiled form (``SignalGroup.compiled``): the cheap test before
    :mod:`fvthermal.explicit_numba` (and numba with it) is imported; that module decides the rest."""
    gathers = [g for g in (P.gather, getattr(P, "transferred", None)) if g is not None]
    groups = [g for gat in gathers for g, _, _ in gat.groups]
    return bool(groups) and all(getattr(g, "compiled", None) is not None for g in groups)


_F64 = np.dtype(np.float64)  # (a float64 array's dtype is this object; any other goes the checked way)
_PLANS = weakref.WeakKeyDictionary()  # system -> {dt: _Plan}: a plan depends on the network and dt only


def _plan(system, dt):
    """The :class:`_Plan` of ``system`` at step ``dt``, kept per system (a run's setup is then paid once; the time
    parts its gathers remember are forgotten at each run)."""
    try:
        plans = _PLANS.setdefault(system, {})
    except TypeError:  # pragma: no cover - a system that cannot be weakly referenced
        return _Plan(system, dt)
    P = plans.get(float(dt))
    if P is None:
        if len(plans) > 8:
            plans.clear()
        P = plans[float(dt)] = _Plan(system, dt)
    P.gather.memo.clear()
    return P


def _announce_steps(P, t0, dt, nsteps):
    """Tell the signal groups that offer it (:attr:`fvthermal.network.SignalGroup.step_grid`) that the steps will ask
    for the times ``t0 + k * dt``, k < nsteps, so that they can evaluate them in blocks; returns the hooks told (one
    call per distinct hook)."""
    hooks = {}
    for gat in (P.gather, P.transferred):
        for g, _, _ in (gat.groups if gat is not None else ()):
            if g.step_grid is not None:
                hooks[(id(getattr(g.step_grid, "__self__", g.step_grid)), getattr(g.step_grid, "__name__", ""))] = g.step_grid
    for hook in hooks.values():
        hook(t0, dt, nsteps)
    return list(hooks.values())


def _entry_sources(c):
    """Where each entry of a coefficient array comes from: ("const", v), ("group", g, i) or ("call", f)."""
    src = [("const", float(v)) for v in c.const]
    for g, pos, idx in c.groups:
        for p, i in zip(pos, idx):
            src[int(p)] = ("group", g, int(i))
    for i, f, _ in c.calls:
        src[i] = ("call", f)
    return src


class _Gather:
    """The coefficient arrays ``cols`` (lists of entry sources) laid out one after the other in a vector.

    The constants are written once (:meth:`fill`); per step every signal group
    is evaluated once (its time-only part, if it has one, kept from the step
    that already needed it) and scattered into its places, and every scalar
    callable is called.
    """

    def __init__(self, cols, memo=None):
        flat = [e for col in cols for e in col]
        self.size = len(flat)
        self.const = np.zeros(self.size)
        groups = {}
        self.calls = []
        for j, e in enumerate(flat):
            if e[0] == "group":
                groups.setdefault(id(e[1]), (e[1], [], []))
                groups[id(e[1])][1].append(j)
                groups[id(e[1])][2].append(e[2])
            elif e[0] == "call":
                self.calls.append((j, e[1]))
            else:
                self.const[j] = e[1]
        self.groups = []
        for g, dst, idx in groups.values():
            idx = np.array(idx, dtype=np.int64)
            whole = len(idx) == g.size and np.array_equal(idx, np.arange(g.size))
            self.groups.append((g, np.array(dst, dtype=np.int64), None if whole else idx))
        self._groups = [(g, dst, idx, (g.size,)) for g, dst, idx in self.groups]
        self.static = not self.groups and not self.calls
        self.memo = memo if memo is not None else {}  # id(group) -> (t, time part): the part at t_n+1 computed for the transferred masses serves step n+1

    def fill(self, out):
        out[:] = self.const

    def __call__(self, t, T, out=None):
        """The coefficients at (t, T), into ``out`` (filled with the constants before) or a new array."""
        if out is None:
            out = self.const.copy()
        for g, dst, idx, shape in self._groups:
            if g.time_part is None:
                v = g.func(t, T)
            else:
                got = self.memo.get(id(g))
                if got is None or got[0] != t:
                    got = (t, g.time_part(float(t)))
                    self.memo[id(g)] = got
                v = g.combine(got[1], T)
            if type(v) is not np.ndarray or v.dtype is not _F64 or v.shape != shape:
                v = np.asarray(v, dtype=float)
                if v.shape != (g.size,):
                    raise SolverError(f"signal group {g.name!r}: value of shape {v.shape} at t = {t:.6g} s, allowed: ({g.size},)")
            out[dst] = v if idx is None else v[idx]
        for j, f in self.calls:
            out[j] = f(t, T)
        return out


class _Plan:
    """What the explicit step of :func:`_explicit_kernel_loop` needs that does not depend on T or t, prepared once.

    One vector ``z`` holds every per-step quantity: ``[coefficients | stream
    flows over the step | Q and g of the linear paths | gas-work coefficient,
    gas work | radiation Q, dQ/dT_a, dQ/dT_b | advection (2, 2 n_adv)]``, the
    coefficients in the order ``[G | h, 1 | A (the linear paths' two factors),
    F, A (radiation), V (gas) — the entries that must be >= 0 —, source Q,
    dV/dt, mdot]``, advection ``[[mdot+ u(T_a), -mdot- u(T_b)], [mdot+ u'(T_a),
    -mdot- u'(T_b)]]``. One product ``r = W @ z`` gives ``[h dE/dt, h dM/dt
    (liquids), h x boundary heats, h x source and gas-work powers,
    dt (1 + 1e-12) x the Jacobian's diagonal]``; the coefficients before the
    source powers enter only through the rates after them, so W skips their
    columns.
    """

    def bounds(self):
        """``(lo, hi)``: the bounds every coefficient must keep, [0 | 5e-324 (gas volumes) | -max, max] (both loops
        only read them)."""
        got = self.__dict__.get("_bounds")
        if got is None:
            big = np.finfo(float).max
            lo = np.full(self.n_coef, -big)
            lo[:self.n_pos] = 0.0
            lo[self.V] = np.nextafter(0.0, 1.0)
            got = self._bounds = (lo, np.full(self.n_coef, big))
        return got

    def __init__(self, s, dt):
        n, nb, nE = s.n, s.nb, s.n_exchange
        nk = {k: len(s.a[k]) for k in ("conduction", "convection", "radiation", "advection")}
        ncc, nr, na = nk["conduction"] + nk["convection"], nk["radiation"], nk["advection"]
        ns, ng = len(s.source_names), len(s.gas_idx)
        cond, conv, rad, adv = (s._coef[k] for k in ("conduction", "convection", "radiation", "advection"))
        cols = [_entry_sources(cond[0]) + _entry_sources(conv[0]), [("const", 1.0)] * nk["conduction"] + _entry_sources(conv[1]),
                _entry_sources(rad[0]), _entry_sources(rad[1]), _entry_sources(s._gasV), _entry_sources(s._src),
                _entry_sources(s._gasVd), _entry_sources(adv[0])]
        dyn = [any(e[0] != "const" for e in c) for c in cols]
        self.gather = _Gather(cols)
        self.transferred = _Gather([_entry_sources(s._adv_m)], self.gather.memo) if s.has_transferred else None
        self.all_m, self.not_m = bool(s.adv_transferred.all()), ~s.adv_transferred
        # z = [coefficients (8 fields) | mdot over the step | Q_cc | g_cc | wg | gw | rad Q, da, db | adv (2, 2 na)]
        sizes = [len(c) for c in cols] + [na if s.has_transferred else 0, ncc, ncc, ng, ng, nr, 2 * nr, 4 * na]
        o = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        sl = [slice(o[i], o[i + 1]) for i in range(len(sizes))]
        (self.g1, self.g2, self.F, self.Ar, self.V, self.Q, self.Vd, self.mdot, self.mstep, self.Qcc, self.g, self.wg,
         self.gw, self.Qr, self.dr, self.adv) = sl
        self.nz, self.n_coef, self.n_pos = int(o[-1]), int(o[8]), int(o[5])
        self.g_dynamic, self.gas_dynamic = dyn[0] or dyn[1], dyn[4] or dyn[6]
        self.mdot_pair = slice(o[7], o[9])  # [sampled mdot | mdot over the step], adjacent
        # the end temperatures every path and gas needs, in one gather of Tx = [T, boundary T]
        A, B = s.A_all, s.B_all
        sr, sa = s.kind_slices["radiation"], s.kind_slices["advection"]
        self.gidx = np.concatenate([A[:ncc], B[:ncc], A[sr], B[sr], A[sa], B[sa], s.gas_idx]).astype(np.int64)
        p = np.cumsum([0, ncc, ncc, nr, nr, 2 * na, ng])
        self.t_a, self.t_b, self.t_ra, self.t_rb, self.t_adv, self.t_gas = (slice(p[i], p[i + 1]) for i in range(6))
        # rows of W
        self.has_liq = bool(s.liquid.any()) and na > 0
        nm = n if self.has_liq else 0
        rM, rb, rs, rd = (int(x) for x in np.cumsum([n, nm, nb, ns + ng]))
        self.n_acc, self.r_diag = rd, slice(rd, rd + n)
        Wr, Wc, Wv = [], [], []  # W in COO form (duplicates add up), then dense for small networks

        def add(rows, cols_, val, row0=0, mask=None):
            rows, cols_ = np.asarray(rows, dtype=np.int64), np.asarray(cols_, dtype=np.int64)
            if mask is not None:
                rows, cols_ = rows[mask], cols_[mask]
            Wr.append(row0 + rows)
            Wc.append(cols_)
            Wv.append(np.full(len(rows), float(val)))

        va, vb = A < n, B < n
        # Q of each exchange path: its column(s) in z (advection: two halves, mdot+ u(T_a) and -mdot- u(T_b))
        qcol = np.empty(nE, dtype=np.int64)
        qcol[:ncc] = o[9] + np.arange(ncc)
        qcol[sr] = o[13] + np.arange(nr)
        qcol[sa] = o[15] + np.arange(na)
        qcols = [qcol, np.concatenate([np.full(ncc + nr, -1), o[15] + na + np.arange(na)])]
        for qc in qcols:
            m = qc >= 0
            add(B, qc, 1.0, 0, vb & m)  # dE/dt: +Q at b, -Q at a
            add(A, qc, -1.0, 0, va & m)
            add(B - n, qc, 1.0, rb, ~vb & m)  # boundary heats
            add(A - n, qc, -1.0, rb, ~va & m)
        add(s.source_vol, o[5] + np.arange(ns), 1.0)
        add(s.gas_idx, o[12] + np.arange(ng), 1.0)
        if nm:  # dM/dt of the liquids: the sampled flows, or the flows over the step where the stream carries its mass
            mc = o[8] + np.arange(na) if s.has_transferred else o[7] + np.arange(na)
            add(B[sa], mc, 1.0, rM)
            add(A[sa], mc, -1.0, rM)
        add(np.arange(ns), o[5] + np.arange(ns), 1.0, rs)  # the source and gas-work powers
        add(ns + np.arange(ng), o[12] + np.arange(ng), 1.0, rs)
        # the diagonal: linear paths -g at both ends; others -dQ/dT_a at a, +dQ/dT_b at b; the gas-work coefficient
        a_cc, b_cc, pc = A[:ncc], B[:ncc], o[10] + np.arange(ncc)
        add(a_cc, pc, -1.0, rd, va[:ncc])
        add(b_cc, pc, -1.0, rd, vb[:ncc])
        for da0, db0, k, sk in ((o[14], o[14] + nr, nr, sr), (o[15] + 2 * na, o[15] + 3 * na, na, sa)):
            add(A[sk], da0 + np.arange(k), -1.0, rd, va[sk])
            add(B[sk], db0 + np.arange(k), 1.0, rd, vb[sk])
        add(s.gas_idx, o[11] + np.arange(ng), 1.0, rd)
        self.k0 = int(o[5])  # the coefficients before the source powers reach W only through the rates after them
        W = sps.coo_matrix((np.concatenate(Wv), (np.concatenate(Wr), np.concatenate(Wc) - self.k0)),
                           shape=(rd + n, self.nz - self.k0)).tocsr()
        W.sum_duplicates()
        self.dense = W.shape[0] * W.shape[1] <= 60000
        self.W0 = W.toarray() if self.dense else W
        self.W = self.scaled(dt, dt)
        c0, c1, Tr = s._adv_u
        self.a_C1 = np.stack([np.concatenate([0.5 * c1, 0.5 * c1]), np.concatenate([c1, c1])])
        self.a_C0 = np.stack([np.concatenate([c0, c0])] * 2)
        self.a_Tr = np.concatenate([Tr, Tr])
        self.negmR = -s._gas_m * s._gas_R
        self.na, self.nr, self.ncc = na, nr, ncc
        self.c0sq, self.c1x2 = s.c0 * s.c0, 2.0 * s.c1
        self.quad = bool(np.any(s.c1))

    def scaled(self, h, dt):
        """W for a step h (accumulated rows times h; the diagonal times dt (1 + 1e-12), to compare with M c)."""
        rows = np.ones(self.W0.shape[0])
        rows[:self.n_acc] = h
        rows[self.r_diag] = dt * (1.0 + 1e-12)
        return rows[:, None] * self.W0 if self.dense else sps.diags(rows) @ self.W0
