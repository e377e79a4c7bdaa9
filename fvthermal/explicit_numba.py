"""The explicit Euler step of :mod:`fvthermal.explicit_kernel` compiled (numba), for signal groups that offer a compiled
evaluation of their coefficients (docs/model.md §8).

:func:`fvthermal.explicit_kernel._explicit_kernel_loop` spends, on a small network, most of a step in the
per-call overhead of some thirty numpy operations on a few numbers each. Where every signal group of a network
offers a compiled evaluation (:class:`fvthermal.elements.SignalGroup` ``compiled``: an object with
``explicit_runner(main, transferred)``, see :func:`compiled_loop`), the whole step runs in one numba call for a
block of up to :data:`BLOCK` steps, its output times included (:func:`record`): the group's own compiled code computes the coefficients and calls
:func:`eval_step` (the path rates, the stream flows over the step, the product ``r = W z``) and :func:`advance`
(the stability check, the accumulation, the closed-form inverse of u(T)) of this module. The arithmetic is that of
the numpy loop, operation by operation (the templates of :mod:`fvthermal.symbolic`, docs/model.md §5); the numpy loop
stays the reference (tests/unit/damper/test_compiled_explicit.py: equal to 1e-12) and the fallback (numba absent,
a group without a compiled form, a scalar coefficient callable, ``check_stability_every != 1``).

The outputs are recorded inside the block (:func:`record`: the numpy loop's :meth:`~fvthermal.stepping._Recorder.push`,
the same interpolation, into the recorder's own preallocated arrays), so a run with an output at every step costs
about what one without does. Whatever needs Python — confirming a flagged stability check with the exact capacities,
naming a bad coefficient or volume in the error — returns to Python with a status, at the step where it happened.

Note on numba's disk cache: it is keyed on each function's own source file. The cached kernels of
:mod:`fvthermal.damper.compiled` that call this module's functions record a hash of this file beside their cache
(:func:`fvthermal.damper.compiled.deps_stamp`) and drop their cache files when it changes.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from ._jit import jit_cached, nb as _nb, numba_available
from .errors import SolverError
from .stability import refuse_step
from .stepping import _check_finite

__all__ = ["compiled_loop", "numba_available", "OK", "BAD_COEF", "OUTPUT", "OVER", "BAD_ENERGY", "NO_GAS", "DONE"]

#: statuses a block of steps returns with (OUTPUT: no longer returned, the blocks record their outputs themselves)
OK, BAD_COEF, OUTPUT, OVER, BAD_ENERGY, NO_GAS, DONE = 0, 1, 2, 3, 4, 5, 6

#: steps below which the numpy loop runs: numba's start-up (loading the compiled step from the disk cache, ~0.3-2 s;
#: compiling it the first time on a machine, ~15-50 s) costs more than ~1000 numpy steps (~0.4 ms each)
MIN_STEPS = 1000
#: the most steps of one compiled block (its time-only parts are evaluated by numpy as arrays of this length)
BLOCK = 1024


_jit = jit_cached


# the integer layout of the step (IX) ------------------------------------------------------------------------------
(I_N, I_NB, I_NCC, I_NR, I_NA, I_NG, I_NCOEF, I_NPOS, I_V0, I_V1, I_K0, I_VD0, I_MD0, I_MS0, I_QCC0, I_G0, I_WG0,
 I_GW0, I_F0, I_AR0, I_QR0, I_DR0, I_ADV0, I_G10, I_G20, I_TA, I_TB, I_TRA, I_TRB, I_TADV, I_TGAS, I_NACC, I_RD,
 I_GDYN, I_GASDYN, I_QUAD, I_HASLIQ, I_HASTR, I_VARYBT, I_NW) = range(40)


@_jit
def eval_step(z, T, Tx, Tg, r, m_cur, m_next, h, last, first, bT, IX, gidx, lo, hi, not_m, a_C1, a_C0, a_Tr,
              negmR, m2, Wp, Wi, Wd):
    """The rates of one step from the coefficients in ``z[:n_coef]`` (and the moved masses at t_n+1 in ``m_next``):
    fills z's per-step fields and ``r = W z[k0:]``; returns OK or BAD_COEF (a coefficient out of its bounds)."""
    n, nb, ncc, nr, na, ng = IX[I_N], IX[I_NB], IX[I_NCC], IX[I_NR], IX[I_NA], IX[I_NG]
    ncoef = IX[I_NCOEF]
    for i in range(ncoef):
        c = z[i]
        if not (c >= lo[i] and c <= hi[i]):
            return 1
    for i in range(n):
        Tx[i] = T[i]
    if IX[I_VARYBT]:
        for i in range(nb):
            Tx[n + i] = bT[i]
    for i in range(gidx.shape[0]):
        Tg[i] = Tx[gidx[i]]
    if ncc:
        g1, g2, gg, ta, tb, qcc = IX[I_G10], IX[I_G20], IX[I_G0], IX[I_TA], IX[I_TB], IX[I_QCC0]
        if IX[I_GDYN] or first:
            for i in range(ncc):
                z[gg + i] = z[g1 + i] * z[g2 + i]
        for i in range(ncc):
            z[qcc + i] = z[gg + i] * (Tg[ta + i] - Tg[tb + i])
    if nr:
        f0, a0, q0, d0, tra, trb = IX[I_F0], IX[I_AR0], IX[I_QR0], IX[I_DR0], IX[I_TRA], IX[I_TRB]
        for i in range(nr):  # the radiation template (fvthermal.symbolic), as sympy's lambdify writes it
            F, A, Ta, Tb = z[f0 + i], z[a0 + i], Tg[tra + i], Tg[trb + i]
            z[q0 + i] = 5.670374419e-8 * A * F * (Ta ** 4 - Tb ** 4)
            z[d0 + i] = 2.2681497676e-7 * A * F * Ta ** 3
            z[d0 + nr + i] = -2.2681497676e-7 * A * F * Tb ** 3
    if na:
        md, ms, adv, tadv = IX[I_MD0], IX[I_MS0], IX[I_ADV0], IX[I_TADV]
        w = 2 * na
        # m2 (2 na): [mdot+, -mdot-]
        if IX[I_HASTR] and not last:  # the stream carries the moved mass m(t_n+1) - m(t_n) (docs/model.md §4)
            for i in range(na):
                zms = (m_next[i] - m_cur[i]) / h
                m_cur[i] = m_next[i]
                if not_m[i]:
                    zms = z[md + i]
                z[ms + i] = zms
                gm = max(abs(z[md + i]), abs(zms))  # the sampled gross exchange is kept (CompiledNetwork.with_mdot)
                m2[i] = (gm + zms) * 0.5
                m2[na + i] = min((-gm + zms) * 0.5, 0.0)
        else:
            for i in range(na):
                m2[i] = max(z[md + i], 0.0)
                m2[na + i] = min(z[md + i], 0.0)
        for j in range(w):  # X = [[mdot+ u(T_a), -mdot- u(T_b)], [mdot+ u'(T_a), -mdot- u'(T_b)]]
            d = Tg[tadv + j] - a_Tr[j]
            z[adv + j] = (a_C1[0, j] * d + a_C0[0, j]) * d * m2[j]
            z[adv + w + j] = (a_C1[1, j] * d + a_C0[1, j]) * 1.0 * m2[j]
    if ng:
        wg, gw, vd, v0, tgas = IX[I_WG0], IX[I_GW0], IX[I_VD0], IX[I_V0], IX[I_TGAS]
        if IX[I_GASDYN] or first:
            for i in range(ng):
                z[wg + i] = negmR[i] * z[vd + i] / z[v0 + i]
        for i in range(ng):
            z[gw + i] = z[wg + i] * Tg[tgas + i]
    k0 = IX[I_K0]
    for i in range(Wp.shape[0] - 1):
        s = 0.0
        for p in range(Wp[i], Wp[i + 1]):
            s += Wd[p] * z[k0 + Wi[p]]
        r[i] = s
    return 0


@_jit
def advance(r, acc, M, T, cap, e, skip_check, IX, c0, Tr, c0sq, c1x2):
    """The step's end from ``r``: the stability check (OVER: a diagonal beyond ``cap``, for Python to confirm), the
    accumulation ``[E, M, boundary, sources] += r``, and T = u^-1(E/M) with the next capacities (BAD_ENERGY: no real
    root)."""
    n, nacc, rd = IX[I_N], IX[I_NACC], IX[I_RD]
    if not skip_check:
        for i in range(n):
            if abs(r[rd + i]) > cap[i]:
                return 3
    for i in range(nacc):
        acc[i] += r[i]
    for i in range(n):
        e[i] = acc[i] / M[i]
    if IX[I_QUAD]:
        for i in range(n):
            if c1x2[i] * e[i] + c0sq[i] < 0:
                return 4
        for i in range(n):
            c = math.sqrt(c1x2[i] * e[i] + c0sq[i])
            ee = e[i] + e[i]
            T[i] = Tr[i] + ee / (c0[i] + c)
            cap[i] = M[i] * c
    else:
        for i in range(n):
            T[i] = Tr[i] + e[i] / c0[i]
        if IX[I_HASLIQ]:
            for i in range(n):
                cap[i] = M[i] * c0[i]
    return 0


@_jit
def record(t, kr, fr, t_eval, oT, oM, oQ, oS, pT, pM, pQ, pS, cQ, z, T, M, IX):
    """:meth:`fvthermal.stepping._Recorder.push` of the state at step time ``t`` (T, M, the path heats from ``z`` as
    the numpy loop concatenates them, the source powers ``z[k0:k0 + ns]``), without leaving the compiled block: the
    output times ``t_eval[kr[0]:]`` up to t are stored into the recorder's own arrays ``oT, oM, oQ, oS`` by the same
    linear interpolation from the previous push (``pT, pM, pQ, pS`` at ``fr[0]``; ``kr[1]``: there is one), the
    same operations in the same order; ``kr[2]``: the heats are saved. Returns the next output time (inf: none)."""
    n, ncc, nr, na = IX[I_N], IX[I_NCC], IX[I_NR], IX[I_NA]
    qcc, q0, adv, k0 = IX[I_QCC0], IX[I_QR0], IX[I_ADV0], IX[I_K0]
    ns, nt, save_q = oS.shape[1], t_eval.shape[0], kr[2]
    for i in range(ncc):
        cQ[i] = z[qcc + i]
    for i in range(nr):
        cQ[ncc + i] = z[q0 + i]
    for i in range(na):
        cQ[ncc + nr + i] = z[adv + i] + z[adv + na + i]
    k = kr[0]
    if kr[1] == 0:  # the first push: the outputs up to t are its state
        while k < nt and t_eval[k] <= t + 1e-12:
            for i in range(n):
                oT[k, i] = (1 - 0.0) * T[i] + 0.0 * T[i]
                oM[k, i] = (1 - 0.0) * M[i] + 0.0 * M[i]
            if save_q:
                for i in range(cQ.shape[0]):
                    oQ[k, i] = (1 - 0.0) * cQ[i] + 0.0 * cQ[i]
            for i in range(ns):
                oS[k, i] = (1 - 0.0) * z[k0 + i] + 0.0 * z[k0 + i]
            k += 1
    else:
        t0 = fr[0]
        tol = 1e-9 * max(1.0, abs(t))
        while k < nt and t_eval[k] <= t + tol:
            w = 1.0 if t == t0 else min(1.0, max(0.0, (t_eval[k] - t0) / (t - t0)))
            for i in range(n):
                oT[k, i] = (1 - w) * pT[i] + w * T[i]
                oM[k, i] = (1 - w) * pM[i] + w * M[i]
            if save_q:
                for i in range(cQ.shape[0]):
                    oQ[k, i] = (1 - w) * pQ[i] + w * cQ[i]
            for i in range(ns):
                oS[k, i] = (1 - w) * pS[i] + w * z[k0 + i]
            k += 1
    for i in range(n):
        pT[i] = T[i]
        pM[i] = M[i]
    for i in range(cQ.shape[0]):
        pQ[i] = cQ[i]
    for i in range(ns):
        pS[i] = z[k0 + i]
    fr[0] = t
    kr[0] = k
    kr[1] = 1
    return t_eval[k] if k < nt else np.inf


def _csr(W):
    W = sps.csr_matrix(W)
    W.sort_indices()
    return (np.ascontiguousarray(W.indptr, dtype=np.int64), np.ascontiguousarray(W.indices, dtype=np.int64),
            np.ascontiguousarray(W.data, dtype=np.float64))


def _runner(P, system):
    """The compiled block runner the network's signal groups offer, or None (with no compiled form, numba absent)."""
    if _nb is None or P.gather.calls or (P.transferred is not None and P.transferred.calls) or not P.gather.groups:
        return None
    owners = {id(g.compiled): g.compiled for gat in (P.gather, P.transferred) if gat is not None for g, _, _ in gat.groups}
    if len(owners) != 1 or None in owners.values():
        return None
    owner = next(iter(owners.values()))
    try:
        return owner.explicit_runner(P.gather.groups, P.transferred.groups if P.transferred is not None else [],
                                     P.gather.const, P.transferred.const if P.transferred is not None else np.zeros(0))
    except SolverError:
        raise
    except Exception:  # numba could not compile or cache here: the numpy loop
        return None


def compiled_loop(P, system, t0, t1, dt, nsteps, T, M, E, rec, src_J, bnd_J, stats, prog):
    """The explicit Euler loop of :func:`fvthermal.explicit_kernel._explicit_kernel_loop` in compiled blocks, or None
    where the network's groups offer no compiled form (the numpy loop runs instead).

    A block runner (``explicit_runner``'s) is called as ``run(k, k1, kb, nsteps, pending, skip, ts, h_last, dt, rec_st,
    first, st, bTs, eng_fix, adv_fix, W)`` and returns ``(status, step)``: it takes steps k .. k1 - 1 with
    :func:`eval_step` and :func:`advance`, and where an output time falls within a step (the numpy loop's test) it
    calls :func:`record` with ``rec_st`` (the recorder's arrays and state) before the step's end."""
    if nsteps < MIN_STEPS:
        return None
    run = _runner(P, system)
    if run is None:
        return None
    n, nb, na, nr, ncc = system.n, system.nb, P.na, P.nr, P.ncc
    ng = len(system.gas_idx)
    o = {k: getattr(P, k).start for k in ("V", "Vd", "mdot", "mstep", "Qcc", "g", "wg", "gw", "F", "Ar", "Qr", "dr",
                                          "adv", "g1", "g2")}
    vary_bT = bool(nb and not system._const_bT)
    has_tr = P.transferred is not None
    IX = np.array([n, nb, ncc, nr, na, ng, P.n_coef, P.n_pos, P.V.start, P.V.stop, P.k0, o["Vd"], o["mdot"],
                   o["mstep"], o["Qcc"], o["g"], o["wg"], o["gw"], o["F"], o["Ar"], o["Qr"], o["dr"], o["adv"],
                   o["g1"], o["g2"], P.t_a.start, P.t_b.start, P.t_ra.start, P.t_rb.start, P.t_adv.start,
                   P.t_gas.start, P.n_acc, P.r_diag.start, int(P.g_dynamic), int(P.gas_dynamic), int(P.quad),
                   int(P.has_liq), int(has_tr), int(vary_bT), 0], dtype=np.int64)
    lo, hi = P.bounds()
    z = np.zeros(P.nz)
    P.gather.fill(z[:P.n_coef])
    Tx, Tg = np.empty(n + nb), np.empty(len(P.gidx))
    Tx[n:] = system.boundary_T(t0) if nb else 0.0
    r = np.zeros(P.W0.shape[0])
    acc = np.concatenate([E, M if P.has_liq else np.zeros(0), bnd_J, src_J])
    Ev = acc[:n]
    Mv = acc[n:2 * n] if P.has_liq else np.array(M, dtype=float)
    T = np.array(T, dtype=float)
    cap = Mv * system.specific_heat(T)
    e = np.empty(n)
    m_cur = np.array(P.transferred(t0, T), dtype=float) if has_tr else np.zeros(0)
    m_next = np.zeros(len(m_cur))
    eng_fix = (IX, np.ascontiguousarray(P.gidx, dtype=np.int64), lo, hi, np.ascontiguousarray(P.not_m, dtype=np.bool_),
               np.ascontiguousarray(P.a_C1, dtype=float), np.ascontiguousarray(P.a_C0, dtype=float),
               np.ascontiguousarray(P.a_Tr, dtype=float), np.ascontiguousarray(P.negmR, dtype=float), np.zeros(2 * na))
    adv_fix = (IX, np.ascontiguousarray(system.c0, dtype=float), np.ascontiguousarray(system.Tr, dtype=float),
               np.ascontiguousarray(P.c0sq, dtype=float), np.ascontiguousarray(P.c1x2, dtype=float))
    if getattr(P, "_csr", None) is None:
        P._csr = _csr(P.W)
    W_dt = P._csr
    h_last = t1 - (t0 + (nsteps - 1) * dt)
    if h_last == dt:
        W_last = W_dt
    else:
        got = getattr(P, "_csr_last", None)
        if got is None or got[0] != h_last:
            got = P._csr_last = (h_last, _csr(P.scaled(h_last, dt)))
        W_last = got[1]
    nE, ns = system.n_exchange, rec.S.shape[1]
    if rec.prev is not None:  # pragma: no cover - the solvers hand over a fresh recorder
        return None
    # the recorder's state as the blocks push into it (record): [next output, a previous push, heats saved], the
    # previous push's time and state; the output rows are the recorder's own arrays
    kr = np.array([rec.k, 0, int(rec.save_q)], dtype=np.int64)
    fr = np.zeros(1)
    rec_st = (kr, fr, np.ascontiguousarray(rec.t_eval, dtype=float), rec.T, rec.M,
              rec.Q if rec.save_q else np.zeros((0, nE)), rec.S, np.empty(n), np.empty(n), np.empty(nE),
              np.empty(ns), np.empty(nE))
    state = dict(first=True)

    def t_of(k):
        return t1 if k >= nsteps else t0 + k * dt

    k, pending, skip = 0, False, False
    kb, kb1, ts, bTs = -1, -1, None, None
    while k <= nsteps:
        if not kb <= k < kb1:  # the block of time-only rows: steps kb .. kb1 - 1 and the time after the last
            kb, kb1 = k, min(k + BLOCK, nsteps + 1)
            if h_last != dt and kb < nsteps - 1 < kb1:
                kb1 = nsteps - 1  # the partial last step (its own W) on its own
            rows = np.arange(kb, min(kb1, nsteps) + 1)
            ts = np.where(rows >= nsteps, t1, t0 + rows * dt)  # the numpy loop's t0 + k dt, and t1 at the end
            bTs = np.ascontiguousarray(np.array([system.boundary_T(float(t_)) for t_ in ts]).reshape(len(ts), nb)) \
                if vary_bT else np.zeros((len(ts), nb))
        W = W_last if k >= nsteps - 1 else W_dt
        args = (k, kb1, kb, nsteps, pending, skip, ts, h_last, dt, rec_st, state["first"],
                (z, T, Tx, Tg, r, m_cur, m_next, acc, Mv, cap, e), bTs, eng_fix, adv_fix, W)
        if state["first"]:
            try:  # numba compiles (or loads) the block on its first call, before it changes anything
                status, j = run(*args)
            except Exception as exc:
                if _nb is None or not isinstance(exc, _nb.core.errors.NumbaError):
                    raise
                stats.extra["compiled_failed"] = f"{type(exc).__name__}: {str(exc)[:200]}"
                return None  # the numpy loop, from the start (the caller's T, M, E and the recorder are untouched)
        else:
            status, j = run(*args)
        state["first"] = False
        pending = skip = False
        stats.steps += min(j, nsteps) - min(k, nsteps)
        k = j
        t = t_of(k)
        if status == DONE:
            prog(t)
            continue
        if status == BAD_COEF:
            system.coefficients(t, T)  # raises, naming the path
            raise SolverError(f"explicit: a non-finite coefficient at t = {t:.6g} s (step {k})")
        if status == OVER:  # confirmed with the exact capacities M c(T) (explicit_stable_step)
            h = dt if k + 1 < nsteps else h_last
            diag = np.abs(r[P.r_diag]) / (dt * (1.0 + 1e-12))
            if np.any(h * diag > Mv * system.specific_heat(T)):
                refuse_step(system, t, T, Mv, h, k)  # the number quoted is explicit_stable_step's
            pending = skip = True
            continue
        if status == BAD_ENERGY:
            system.temperature_from_energy(Ev, Mv)  # raises, naming the volume
            raise SolverError(f"explicit: no temperature for the energy at t = {t:.6g} s")
        if status == NO_GAS:
            system.coefficients(t, T)  # raises the signal's own error
            raise SolverError(f"explicit: the signal failed at t = {t:.6g} s (step {k})")
        raise SolverError(f"explicit: compiled block returned status {status}")  # pragma: no cover
    _check_finite(system, T, t1)
    rec.k = int(kr[0])
    if kr[1]:
        pT, pM, pQ, pS = rec_st[7:11]
        rec.prev = (float(fr[0]), pT.copy(), pM.copy(), pQ.copy(), pS.copy())
    ns = len(src_J)
    bnd_J[:] = acc[P.n_acc - nb - ns:P.n_acc - ns]
    src_J[:] = acc[P.n_acc - ns:P.n_acc]
    stats.extra["compiled"] = True
    return T, Mv.copy(), Ev.copy()
