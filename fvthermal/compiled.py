"""A network compiled to arrays and sparse matrices.

The compiled system evaluates, for a time ``t`` and volume temperatures ``T``:

* the coefficients of every path (constants once, signal groups once per
  call, scalar callables one by one: the slow path, for convenience);
* the heat rate of every path from the symbolic templates of
  :mod:`fvthermal.symbolic`, vectorised over all paths of a type;
* the energy rate ``dE/dt`` of every volume (a sparse incidence product), the
  mass rate of every liquid, and the sparse Jacobian ``d(dE/dt)/dT`` assembled
  from the templates' symbolic derivatives into a fixed CSC pattern.

Energy of volume i: ``E_i = M_i u_i(T_i)``, ``u_i = c0_i (T - Tr_i) + c1_i/2 (T - Tr_i)^2``
(see :mod:`fvthermal.network`). Build time is linear in the number of paths. The coefficients' time means
(:meth:`~CompiledNetwork.coefficients_mean`, :meth:`~CompiledNetwork.coefficient_samples`) live in
:mod:`fvthermal.compiled_means`, a base class.
"""

from __future__ import annotations

from itertools import compress
from operator import attrgetter

import numpy as np
import scipy.sparse as sps

from .errors import NetworkError, SolverError
from .elements import Gas, Junction, Liquid, Solid
from .coefficients import Coefs, TimePartCache, _CoefArray
from .compiled_means import _EXCHANGE, CoefficientMeans, _sample_mean  # noqa: F401 (_sample_mean: re-exported)
from .symbolic import TEMPLATES
from . import rates_numba as _rates_numba
from .rates_numba import fused_energy_rate, fused_kernel, jacobian_scatter

__all__ = ["CompiledNetwork", "compile_network", "Coefs", "TimePartCache"]


class CompiledNetwork(CoefficientMeans):
    """Arrays and sparse operators of a validated :class:`~fvthermal.network.Network`."""

    def __init__(self, network):
        checked = network._validated()  # network.validate(), keeping the paths' split and end indices it computed
        self.network = network
        self.title = network.title
        self.names = list(network.volumes)
        self.boundary_names = list(network.boundaries)
        self.n = n = len(self.names)
        self.nb = len(self.boundary_names)
        self.index = dict(zip(self.names, range(n)))
        vols = list(network.volumes.values())
        self.boundaries = list(network.boundaries.values())
        # the many volumes by type (C loops: a refined network has ~10^5); kind is a class attribute
        vol_types = list(map(type, vols))
        self.kinds = np.array(list(map({t: t.kind for t in set(vol_types)}.__getitem__, vol_types)))
        self.M0 = np.zeros(n)
        self.c0 = np.zeros(n)
        self.c1 = np.zeros(n)
        self.Tr = np.full(n, 293.15)
        solid_types = {t for t in set(vol_types) if issubclass(t, Solid)}
        solid_list = list(map(solid_types.__contains__, vol_types))
        solid = np.array(solid_list, dtype=bool).reshape(n)
        self.M0[solid] = 1.0
        self.c0[solid] = list(map(float, map(attrgetter("C"), compress(vols, solid_list))))
        for i in np.flatnonzero(~solid).tolist():
            v = vols[i]
            if isinstance(v, Liquid):
                self.M0[i], self.c0[i], self.c1[i], self.Tr[i] = v.mass0, v.c0, v.c1, v.T_ref
            elif isinstance(v, Gas):
                self.M0[i], self.c0[i] = v.mass, v.cv
            elif isinstance(v, Junction):
                self.M0[i], self.c0[i] = 0.0, 1.0
        self.liquid = self.kinds == "liquid"
        self.junction = self.kinds == "junction"
        self.junction_idx = np.flatnonzero(self.junction)
        self._const_bT = all(not callable(b.T) for b in self.boundaries)
        self._bT = np.array([b.temperature(0.0) for b in self.boundaries]) if self._const_bT else None

        # ---- paths by kind (in the network's order within each kind), their ends and coefficient specs
        # (the exchange paths' ends are the indices validate() computed, taken per kind: the same numbers)
        ex = checked.ex
        code = {t: _EXCHANGE.index(t.kind) if t.kind in _EXCHANGE else -1 for t in set(checked.ex_types)}  # kind: a class attribute
        if -1 in code.values():
            odd = next(t.kind for t, c in code.items() if c < 0)
            raise NetworkError(f"network {self.title!r}: path kind {odd!r}; allowed: {', '.join(_EXCHANGE)}, source")
        kind = np.fromiter(map(code.__getitem__, checked.ex_types), dtype=np.int8, count=len(ex))
        order = np.argsort(kind, kind="stable")  # by kind, in the network's order within each kind
        cut = np.searchsorted(kind[order], np.arange(len(_EXCHANGE) + 1, dtype=np.int8)).tolist()
        grouped = list(map(ex.__getitem__, order.tolist()))
        a_by, b_by = checked.a[order], checked.b[order]
        by_kind = {k: grouped[cut[c]:cut[c + 1]] for c, k in enumerate(_EXCHANGE)}
        self.a = {k: a_by[cut[c]:cut[c + 1]].copy() for c, k in enumerate(_EXCHANGE)}
        self.b = {k: b_by[cut[c]:cut[c + 1]].copy() for c, k in enumerate(_EXCHANGE)}
        srcs = checked.src
        src_names = [p.name for p in srcs]
        src_vol = [self.index[p.volume] for p in srcs]
        src_specs = [p.Q for p in srcs]
        spec_fields = {"conduction": ("G",), "convection": ("h", "area"), "radiation": ("exchange_factor", "area"),
                       "advection": ("mdot",)}
        self.path_names = {k: list(map(attrgetter("name"), by_kind[k])) for k in _EXCHANGE}
        columns = {k: [list(map(attrgetter(f), by_kind[k])) for f in spec_fields[k]] for k in _EXCHANGE}
        transferred = [p.transferred for p in by_kind["advection"]]
        fields = {"conduction": ("G",), "convection": ("h", "A"), "radiation": ("F", "A"), "advection": ("mdot",)}
        self._coef = {
            k: tuple(_CoefArray(k, f, columns[k][j], self.path_names[k]) for j, f in enumerate(fields[k]))
            for k in _EXCHANGE
        }
        self.source_names = src_names
        self.source_vol = np.array(src_vol, dtype=np.int64)
        self._src = _CoefArray("source", "Q", src_specs, src_names)
        gas_types = {t for t in set(vol_types) if issubclass(t, Gas)}
        gases = [(i, vols[i]) for i in compress(range(n), map(gas_types.__contains__, vol_types))]
        self.gas_idx = np.array([i for i, _ in gases], dtype=np.int64)
        self.gas_names = [v.name for _, v in gases]
        self._gas_m = np.array([v.mass for _, v in gases])
        self._gas_R = np.array([v.R for _, v in gases])
        self._gasV = _CoefArray("gas", "V", [v.volume for _, v in gases], self.gas_names)
        self._gasVd = _CoefArray("gas", "Vdot", [v.volume_rate for _, v in gases], self.gas_names)
        # advection paths that carry the antiderivative of their mass flow (exact masses at any step)
        self.adv_transferred = np.array([m is not None for m in transferred], dtype=bool)
        self.has_transferred = bool(self.adv_transferred.any())
        self._adv_m = _CoefArray("advection", "transferred", [0.0 if m is None else m for m in transferred],
                                 self.path_names["advection"])
        self.time_cache = TimePartCache()
        #: average through the signal groups' ``averager`` where every group has one (False: sample by sample)
        self.group_means = True
        self._plan = None
        self.all_static = all(c.static for k in _EXCHANGE for c in self._coef[k]) and self._src.static \
            and self._gasV.static and self._gasVd.static and not self.has_transferred

        # linear in T: no radiation, every u(T) linear (c1 = 0); then a Newton step with the exact matrix is the solution
        self.linear_in_T = len(self.a["radiation"]) == 0 and not np.any(self.c1)
        # ---- advection: liquid u-coefficients of the stream ends
        adv_a = self.a["advection"]
        self._adv_u = (self.c0[adv_a], self.c1[adv_a], self.Tr[adv_a]) if len(adv_a) else (np.zeros(0),) * 3

        # ---- one incidence matrix over all exchange paths (concatenated by kind)
        self.kind_slices = {}
        start = 0
        for k in _EXCHANGE:
            self.kind_slices[k] = slice(start, start + len(self.a[k]))
            start += len(self.a[k])
        self.n_exchange = start
        A = np.concatenate([self.a[k] for k in _EXCHANGE]) if start else np.zeros(0, np.int64)
        B = np.concatenate([self.b[k] for k in _EXCHANGE]) if start else np.zeros(0, np.int64)
        self.A_all, self.B_all = A, B
        P = np.arange(start)
        rows = np.concatenate([B[B < n], A[A < n]])
        cols = np.concatenate([P[B < n], P[A < n]])
        vals = np.concatenate([np.ones((B < n).sum()), -np.ones((A < n).sum())])
        self.D = sps.csr_matrix((vals, (rows, cols)), shape=(n, start))
        rows_b = np.concatenate([B[B >= n] - n, A[A >= n] - n])
        cols_b = np.concatenate([P[B >= n], P[A >= n]])
        vals_b = np.concatenate([np.ones((B >= n).sum()), -np.ones((A >= n).sum())])
        self.Db = sps.csr_matrix((vals_b, (rows_b, cols_b)), shape=(self.nb, start))
        self.S = sps.csr_matrix((np.ones(len(src_vol)), (self.source_vol, np.arange(len(src_vol)))), shape=(n, len(src_vol)))
        # one source per volume at most (the usual case): energy_rate adds them by index, not by a sparse product
        # (at 10^5 volumes the product's n-long result costs as much as a tenth of a tridiagonal solve)
        self._src_unique = len(np.unique(self.source_vol)) == len(self.source_vol)
        adv = self.kind_slices["advection"]
        aa, ab = A[adv], B[adv]
        self.Dm = sps.csr_matrix(
            (np.concatenate([np.ones(len(ab)), -np.ones(len(aa))]), (np.concatenate([ab, aa]), np.concatenate([np.arange(len(ab))] * 2))),
            shape=(n, len(aa)),
        )
        # ---- fixed Jacobian pattern: entries (e, a) and (e, b) for each end e that is a volume
        jr, jc, jsign, jwhich, jpath = [], [], [], [], []
        for end, sign in ((B, 1.0), (A, -1.0)):
            for dep, which in ((A, 0), (B, 1)):
                m = (end < n) & (dep < n)
                jr.append(end[m])
                jc.append(dep[m])
                jsign.append(np.full(m.sum(), sign))
                jwhich.append(np.full(m.sum(), which))
                jpath.append(P[m])
        diag = np.arange(n)
        jr = np.concatenate(jr + [diag])
        jc = np.concatenate(jc + [diag])
        nexch = len(jr) - n
        # the pattern from the diagonal and the entries off it: an end's own entries (e, e), half of all, lie on the
        # diagonal already (the same pattern from about half the entries)
        er, ec = jr[:nexch], jc[:nexch]
        off_diag = er != ec
        pattern = sps.csc_matrix((np.ones(int(off_diag.sum()) + n), (np.concatenate([er[off_diag], diag]),
                                                                      np.concatenate([ec[off_diag], diag]))), shape=(n, n))
        pattern.sum_duplicates()
        pattern.sort_indices()
        self._pat_indices, self._pat_indptr = pattern.indices, pattern.indptr
        # position of each COO entry in the CSC data array (an entry on the diagonal: its volume's diagonal position)
        lookup = sps.csc_matrix((np.arange(1, pattern.nnz + 1, dtype=float), pattern.indices, pattern.indptr), shape=(n, n))
        pos = np.empty(len(jr), dtype=np.int64)
        pos[nexch:] = np.asarray(lookup[diag, diag]).ravel().astype(np.int64) - 1
        epos = pos[:nexch]  # a view: written in place
        epos[~off_diag] = pos[nexch:][er[~off_diag]]
        if off_diag.any():  # (scipy answers an empty index with a matrix)
            epos[off_diag] = np.asarray(lookup[er[off_diag], ec[off_diag]]).ravel().astype(np.int64) - 1
        self._j_pos = pos[:nexch]
        self._j_diagpos = pos[nexch:]
        self._j_sign = np.concatenate(jsign) if nexch else np.zeros(0)
        self._j_which = np.concatenate(jwhich) if nexch else np.zeros(0, np.int64)
        self._j_path = np.concatenate(jpath) if nexch else np.zeros(0, np.int64)
        self._j_flat = self._j_which * start + self._j_path  # the same entries of the (2, paths) dq, by one flat take
        self.nnz = pattern.nnz
        # bandwidth of the pattern in the volume order (a chain numbered along itself is tridiagonal)
        pcol = np.repeat(np.arange(n), np.diff(pattern.indptr))
        off = pattern.indices - pcol
        self.band = (int(max(0, off.max())) if len(off) else 0, int(max(0, -off.min())) if len(off) else 0)  # (kl, ku)
        kl, ku = self.band
        self._band_flat = (kl + ku + off) * n + pcol  # position of each pattern entry in LAPACK's (2kl+ku+1, n) storage
        self._dense_flat = pattern.indices * n + pcol if n <= 64 else None  # ... and in a dense (n, n) matrix
        # the Jacobian's diagonal from (dQ/dT_a, dQ/dT_b) of every path: one small operator (dense for small networks)
        ia, ib = np.flatnonzero(A < n), np.flatnonzero(B < n)
        dop = sps.csr_matrix((np.concatenate([-np.ones(len(ia)), np.ones(len(ib))]),
                              (np.concatenate([A[ia], B[ib]]), np.concatenate([ia, start + ib]))), shape=(n, 2 * start))
        self._diag_op = dop.toarray() if n * 2 * start <= 40000 else dop
        self._D_small = self.D.toarray() if n * start <= 40000 else None
        self._bnd_plan = None  # the paths that touch a boundary (boundary_heat_rates), found at first use

    # ------------------------------------------------------------ basics
    def boundary_T(self, t) -> np.ndarray:
        if self._const_bT:
            return self._bT
        bT = np.array([b.temperature(t) for b in self.boundaries])
        bad = ~(np.isfinite(bT) & (bT > 0))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SolverError(f"boundary {self.boundary_names[i]!r}: T({t:.6g} s) = {float(bT[i])!r} K, allowed: finite > 0")
        return bT

    def energy(self, M, T):
        """Stored energy per volume ``M u(T)`` [J] relative to each volume's T_ref."""
        d = T - self.Tr
        return M * (self.c0 * d + 0.5 * self.c1 * d * d)

    def specific_heat(self, T):
        return self.c0 + self.c1 * (T - self.Tr)

    def temperature_from_energy(self, E, M):
        """Invert ``E = M u(T)`` (closed form of the quadratic, stable for c1 -> 0)."""
        e = np.divide(E, M, out=np.zeros_like(E), where=M > 0)
        disc = self.c0 * self.c0 + 2.0 * self.c1 * e
        if np.any(disc < 0):
            i = int(np.argmin(disc))
            raise SolverError(f"volume {self.names[i]!r}: energy {float(E[i])!r} J below the range of its u(T)")
        return self.Tr + 2.0 * e / (self.c0 + np.sqrt(disc))

    # ------------------------------------------------------------ coefficients
    def coefficients(self, t, T) -> Coefs:
        """All coefficients at time ``t`` and temperatures ``T`` (lagged values for a step)."""
        cache = {"_time": self.time_cache}
        ex = {k: tuple(c(t, T, cache) for c in self._coef[k]) for k in _EXCHANGE}
        mdot = ex["advection"][0]
        src = self._src(t, T, cache)
        gas = (self._gas_m, self._gas_R, self._gasV(t, T, cache), self._gasVd(t, T, cache))
        out = self._finish(ex, src, gas, mdot)
        out.static = self.all_static
        return out

    # ------------------------------------------------------------ exact mass transfer
    def transferred(self, t, T) -> np.ndarray:
        """Net mass [kg] moved a -> b since t = 0 by each advection path that carries its antiderivative
        (:attr:`~fvthermal.network.Advection.transferred`); 0 for the others."""
        m = self._adv_m(t, T, {"_time": self.time_cache})
        return np.where(self.adv_transferred, m, 0.0)

    def transferred_many(self, ts, T) -> np.ndarray:
        """:meth:`transferred` at each of the times ``ts``: (K, n_adv)."""
        ts = np.asarray(ts, float)
        plan = self._mean_plan()
        if plan is not None and plan.transferred_ok:
            m = plan.samples(self._adv_m, ts, T)
        else:
            m = self._adv_m.many(ts, T, {"_time": self.time_cache})
        return np.where(self.adv_transferred, m, 0.0)

    def _mean_plan(self):
        """The :class:`fvthermal.averaged.GroupMeans` plan when averaging through the groups applies, else None."""
        if not self.group_means:
            return None
        if self._plan is None:
            from .averaged import GroupMeans

            self._plan = GroupMeans(self)
        return self._plan if self._plan.ok else None

    def with_mdot(self, coefs: Coefs, mdot_step: np.ndarray, where=None) -> Coefs:
        """A copy of ``coefs`` whose advection paths (those in ``where``, default: the ones that carry
        ``transferred``) move the net flow ``mdot_step`` [kg/s] over the step instead of the sampled one.

        The gross exchange of the stream is kept: with ``g = max(mdot+ + mdot-, |mdot_step|)``
        the stream carries ``mdot+ = (g + mdot_step)/2`` from a and ``mdot- = (g - mdot_step)/2``
        from b. At a step that aliases a fast wave the net flow over the step is
        small while the stream still mixes the two liquids; the sampled gross
        flow, whose phase wanders from step to step, keeps that mixing right on
        average (on a 10 Hz stroke at dt = 0.0549 s it gives 0.02 K against a
        resolved run where the pure upwind split of the net flow gives 0.1 K).
        Averaged coefficients keep their mean gross flows the same way.
        """
        where = self.adv_transferred if where is None else np.asarray(where, bool)
        mdot = np.where(where, mdot_step, coefs.mdot)
        mp, mn, c0, c1, Tr = coefs.exchange["advection"]
        g = np.maximum(mp + mn, np.abs(mdot))
        mp2 = np.where(where, 0.5 * (g + mdot), mp)
        mn2 = np.where(where, np.maximum(0.5 * (g - mdot), 0.0), mn)
        exchange = dict(coefs.exchange)
        exchange["advection"] = (mp2, mn2, c0, c1, Tr)
        return Coefs(exchange, coefs.source, coefs.gas, mdot, static=False, dQ=coefs.dQ, dgas=coefs.dgas,
                     averaged=coefs.averaged, samples=coefs.samples)

    def _finish(self, ex, src, gas, mdot) -> Coefs:
        if not self._finish_ok(ex, src, gas):
            self._finish_check(ex, src, gas)
        c0, c1, Tr = self._adv_u
        exchange = {k: ex[k] for k in ("conduction", "convection", "radiation")}
        exchange["advection"] = (np.maximum(mdot, 0.0), np.maximum(-mdot, 0.0), c0, c1, Tr)
        return Coefs(exchange, src, gas, mdot)

    def _finish_ok(self, ex, src, gas) -> bool:
        """One cheap pass: every dynamic coefficient finite (and >= 0 but mdot), gas volumes > 0, sources finite."""
        for k, vals in ex.items():
            for c, v in zip(self._coef[k], vals):
                if c.static:
                    continue
                if c.field == "mdot":
                    if not np.isfinite(v).all():
                        return False
                elif not (v >= 0).all() or not np.isfinite(v).all():
                    return False
        if len(self.gas_idx):
            V_, Vd_ = np.asarray(gas[2]), np.asarray(gas[3])
            if not ((V_ > 0).all() and np.isfinite(V_).all() and np.isfinite(Vd_).all()):
                return False
        return bool(np.isfinite(src).all()) if len(src) else True

    def _finish_check(self, ex, src, gas):
        for k, vals in ex.items():
            for c, v in zip(self._coef[k], vals):
                if c.static:
                    continue
                bad = ~np.isfinite(v)
                if bad.any() or (c.field != "mdot" and (v < 0).any()):
                    i = int(np.flatnonzero(bad | (v < 0))[0])
                    raise SolverError(f"{k} path {c.names[i]!r}: {c.field} = {float(v[i])!r}, allowed: finite and >= 0")
        m_, R_, V_, Vd_ = gas
        for field, arr, ok in (("V", V_, lambda a: np.isfinite(a) & (a > 0)), ("dV/dt", Vd_, np.isfinite)):
            good = ok(np.asarray(arr))
            if not np.all(good):
                i = int(np.flatnonzero(~good)[0])
                raise SolverError(f"gas {self.gas_names[i]!r}: {field} = {float(arr[i])!r}, allowed: finite" + (" and > 0" if field == "V" else ""))
        if not np.all(np.isfinite(src)):
            i = int(np.flatnonzero(~np.isfinite(src))[0])
            raise SolverError(f"source {self.source_names[i]!r}: Q = {float(src[i])!r}, allowed: finite")

    # ------------------------------------------------------------ rates
    def extended(self, t, T):
        return np.concatenate([T, self.boundary_T(t)]) if self.nb else T

    def path_rates(self, coefs: Coefs, Tx) -> np.ndarray:
        """Heat rate of every exchange path [W], concatenated by kind (positive a -> b)."""
        out = np.empty(self.n_exchange)
        for k in _EXCHANGE:
            s = self.kind_slices[k]
            if s.start == s.stop:
                continue
            # np.take: the same values as Tx[idx], gathered faster (a Newton iteration at 10^5 volumes gathers 670 000)
            out[s] = TEMPLATES[k].q(coefs.exchange[k], np.take(Tx, self.a[k], axis=0), np.take(Tx, self.b[k], axis=0))
        return out

    def gas_work(self, coefs: Coefs, T) -> np.ndarray:
        if not len(self.gas_idx):
            return np.zeros(0)
        m, R, V, Vd = coefs.gas
        w = -m * R * T[self.gas_idx] * Vd / V
        return w if coefs.dgas is None else w + coefs.dgas

    def energy_rate(self, coefs: Coefs, Tx, Q=None):
        """``dE/dt`` of every volume [W] and the exchange-path rates used."""
        kernel = fused_kernel() if Q is None and self.n_exchange >= _rates_numba.FUSED_MIN_PATHS else None
        if kernel is not None:  # a large network: the path rates and their sums in one pass (fvthermal.rates_numba)
            dE, Q = fused_energy_rate(self, coefs, Tx, kernel)
        else:
            if Q is None:
                Q = self.path_rates(coefs, Tx)
            if coefs.dQ is not None:
                Q = Q + coefs.dQ
            dE = self.D @ Q if self._D_small is None else self._D_small @ Q
        if len(self.source_vol):
            if self._src_unique:
                dE[self.source_vol] += coefs.source
            else:
                dE += self.S @ coefs.source
        if len(self.gas_idx):
            dE[self.gas_idx] += self.gas_work(coefs, Tx[: self.n])
        return dE, Q

    def mass_rate(self, coefs: Coefs):
        return self.Dm @ coefs.mdot if self.Dm.shape[1] else np.zeros(self.n)

    def boundary_rates(self, Q) -> np.ndarray:
        """Heat received by each boundary [W] from the exchange rates ``Q``."""
        return self.Db @ Q

    def boundary_heat_rates(self, coefs: Coefs, Tx) -> np.ndarray:
        """Heat received by each boundary [W] at the state ``Tx``: :meth:`boundary_rates` of :meth:`energy_rate`'s
        ``Q`` (the same templates on the same numbers; the sum to round-off), from the paths that touch a boundary
        only (a damper: the outer surfaces' few convection paths of its hundreds)."""
        plan = getattr(self, "_bnd_plan", None)
        if plan is None:
            paths = np.flatnonzero((self.A_all >= self.n) | (self.B_all >= self.n))
            per_kind = []
            for k in _EXCHANGE:
                s = self.kind_slices[k]
                j = paths[(paths >= s.start) & (paths < s.stop)] - s.start
                if len(j):
                    per_kind.append((TEMPLATES[k]._q, k, len(self.a[k]), j, self.a[k][j], self.b[k][j]))
            plan = self._bnd_plan = (paths, per_kind, self.Db[:, paths].toarray())
        paths, per_kind, Db = plan
        if not len(paths):
            return np.zeros(self.nb)
        parts = []
        for q, k, m, j, a, b in per_kind:
            # each coefficient on the boundary paths: a path array is gathered, a scalar (or samples x 1) broadcasts
            sub = [c[..., j] if (isinstance(c, np.ndarray) and c.ndim and c.shape[-1] == m) else c for c in coefs.exchange[k]]
            r = q(*sub, Tx[a], Tx[b])
            parts.append(r if getattr(r, "shape", None) == (len(j),) else np.broadcast_to(r, (len(j),)))
        qb = parts[0] if len(parts) == 1 else np.concatenate(parts)
        if coefs.dQ is not None:
            qb = qb + coefs.dQ[paths]
        return Db @ qb

    def rate_remainder(self, coefs: Coefs, Tx, dT) -> np.ndarray:
        """``dE/dt(T + dT) - dE/dt(T) - J(T) dT`` [W] per volume, with ``coefs`` held and the boundaries fixed: the
        templates' Taylor remainders (:meth:`~fvthermal.symbolic.Template.remainder`) on the paths of the kinds not
        linear in T only (radiation; advection, whose ``u(T)`` may be quadratic), summed to the volumes. Sources and gas
        work are linear in T (docs/model.md §5), so a network without such paths gives 0."""
        plan = getattr(self, "_rem_plan", None)
        if plan is None:
            plan = []
            for k in _EXCHANGE:
                s = self.kind_slices[k]
                if s.start != s.stop and not TEMPLATES[k].linear:
                    Dk = self.D[:, s]
                    plan.append((k, self.a[k], self.b[k], Dk.toarray() if self.n * (s.stop - s.start) <= 40000 else Dk.tocsr()))
            self._rem_plan = plan
        out = np.zeros(self.n)
        if not plan:
            return out
        dTx = np.concatenate([dT, np.zeros(self.nb)]) if self.nb else dT
        for k, a, b, Dk in plan:
            out += Dk @ TEMPLATES[k].remainder(coefs.exchange[k], Tx[a], Tx[b], dTx[a], dTx[b])
        return out

    def jacobian(self, coefs: Coefs, Tx) -> sps.csc_matrix:
        """Sparse ``d(dE/dt)/dT`` [W/K] from the templates' symbolic derivatives."""
        return sps.csc_matrix((self.jacobian_data(coefs, Tx), self._pat_indices, self._pat_indptr), shape=(self.n, self.n))

    def jacobian_data(self, coefs: Coefs, Tx) -> np.ndarray:
        """The Jacobian's values in the fixed CSC pattern (``_pat_indices``, ``_pat_indptr``); diagonal at ``_j_diagpos``."""
        dq = np.empty((2, self.n_exchange))
        for k in _EXCHANGE:
            s = self.kind_slices[k]
            if s.start == s.stop:
                continue
            da, db = TEMPLATES[k].dq(coefs.exchange[k], Tx[self.a[k]], Tx[self.b[k]])
            dq[0, s], dq[1, s] = da, db
        data = np.zeros(self.nnz)
        if not jacobian_scatter(self, dq, data):  # large networks: one numba pass (fvthermal.rates_numba)
            data = self._jacobian_scatter_matrix() @ dq.ravel()
        if len(self.gas_idx):
            m, R, V, Vd = coefs.gas
            data[self._j_diagpos[self.gas_idx]] += -m * R * Vd / V  # each gas its own volume: one term per position
        return data

    def _jacobian_scatter_matrix(self) -> sps.csr_matrix:
        """The fixed map from every path's ``(dQ/dT_a, dQ/dT_b)`` (flattened, 2 x paths) to the Jacobian's CSC values:
        row p holds the signs of the entries that land at position p, in their order. Its product is the sum
        ``np.bincount(_j_pos, weights=_j_sign * dq[_j_which, _j_path])`` to the bit (each position's terms added
        from 0 in the same order) in one pass, without the gathered copy (1014 volumes: 27 us against 87)."""
        S = getattr(self, "_j_scatter", None)
        if S is None:
            order = np.argsort(self._j_pos, kind="stable")
            indptr = np.concatenate([[0], np.cumsum(np.bincount(self._j_pos, minlength=self.nnz))])
            S = self._j_scatter = sps.csr_matrix((self._j_sign[order], self._j_flat[order], indptr),
                                                 shape=(self.nnz, 2 * self.n_exchange))
        return S

    def jacobian_diagonal_sum(self, coefs: Coefs, Tx) -> np.ndarray:
        """|d(dE_i/dt)/dT_i| per volume: the explicit stability measure.

        Only the diagonal is formed (one derivative pass over the paths and one
        bincount), not the sparse Jacobian, so it is cheap enough to check at
        every explicit step.
        """
        n = self.n
        if self.n_exchange:
            da_all = np.empty(self.n_exchange)
            db_all = np.empty(self.n_exchange)
            for k in _EXCHANGE:
                s = self.kind_slices[k]
                if s.start == s.stop:
                    continue
                da_all[s], db_all[s] = TEMPLATES[k].dq(coefs.exchange[k], Tx[self.a[k]], Tx[self.b[k]])
            # dE_a/dT_a = -dQ/dT_a ; dE_b/dT_b = +dQ/dT_b
            diag = self._diag_op @ np.concatenate([da_all, db_all])
        else:
            diag = np.zeros(n)
        if len(self.gas_idx):
            m, R, V, Vd = coefs.gas
            np.add.at(diag, self.gas_idx, -m * R * Vd / V)
        return np.abs(diag)

    # ------------------------------------------------------------ presentation
    def path_report(self, t, T):
        coefs = self.coefficients(t, T)
        Tx = self.extended(t, T)
        rows = []
        for k in _EXCHANGE:
            vals = coefs.exchange[k]
            for j, name in enumerate(self.path_names[k]):
                a = (self.names + self.boundary_names)[self.a[k][j]]
                b = (self.names + self.boundary_names)[self.b[k][j]]
                if k == "conduction":
                    text = f"G = {vals[0][j]:.4g} W/K"
                elif k == "convection":
                    text = f"h = {vals[0][j]:.4g} W/m2K, A = {vals[1][j]:.4g} m2, hA = {vals[0][j] * vals[1][j]:.4g} W/K"
                elif k == "radiation":
                    Ta_, Tb_ = Tx[self.a[k][j]], Tx[self.b[k][j]]
                    g = 5.670374419e-8 * vals[0][j] * vals[1][j] * (Ta_**2 + Tb_**2) * (Ta_ + Tb_)
                    text = f"F = {vals[0][j]:.4g}, A = {vals[1][j]:.4g} m2, G_lin = {g:.4g} W/K"
                else:
                    text = f"mdot = {coefs.mdot[j]:.4g} kg/s"
                rows.append((name, k, a, b, text))
        for j, name in enumerate(self.source_names):
            rows.append((name, "source", "-", self.names[self.source_vol[j]], f"Q = {coefs.source[j]:.4g} W"))
        for j, name in enumerate(self.gas_names):
            m, R, V, Vd = coefs.gas
            rows.append((f"{name}.work", "gas work", "-", name, f"V = {V[j]:.4g} m3, dV/dt = {Vd[j]:.4g} m3/s"))
        return rows



def compile_network(network) -> CompiledNetwork:
    """Validate ``network`` and compile it (see :class:`CompiledNetwork`)."""
    if not network.volumes:
        raise NetworkError(f"network {network.title!r} has no volumes")
    return CompiledNetwork(network)
