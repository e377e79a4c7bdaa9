"""Sparse, banded, bordered-banded and tridiagonal LU with reuse for the implicit solvers (:class:`LinearSolver`).

A refined damper's Jacobian is a chain (the rod's segments, numbered along it) plus a few volumes that touch
hundreds of segments (the oil chambers, the rod core): banded after those few are set apart, so
:class:`BorderedPlan` orders the rest by reverse Cuthill–McKee and solves by the Schur complement (block
elimination; Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3 and §3.2.10): with ``B`` the banded block,
``E``/``F`` the couplings to the ``k`` border volumes and ``D`` their own block,
``S = D - F B^-1 E`` (k x k), and ``A x = b`` is ``y = B^-1 b_1``, ``S x_2 = b_2 - F y``, ``x_1 = B^-1 (b_1 - E x_2)``:
two banded solves and the sparse couplings per solve, instead of a general sparse LU whose fill the dense couplings
make dear.
"""

from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from .compiled import CompiledNetwork
from .errors import SolverError

__all__ = ["LinearSolver", "BorderedPlan", "bordered_plan", "BORDERED_MIN_N"]

_PLANS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
#: the bordered solve from this many volumes (below, SuperLU factorises as fast: reference damper, 1014 volumes,
#: 0.51 ms against 0.54 ms; at 10 014 volumes 22 ms against 6.6 ms, the solves equal)
BORDERED_MIN_N = 2000
#: the largest border block (chain volumes x border volumes) the bordered solve keeps dense
DENSE_COUPLINGS = 65536


class BorderedPlan:
    """How a system's fixed Jacobian pattern splits into a banded block and a few dense border volumes.

    ``border``: the volumes (at most ``max_border``) coupled to more than ``dense_degree`` others; ``rest``: the
    other volumes in reverse Cuthill–McKee order, whose block has the bandwidth ``(kl, ku)``. The maps place each
    pattern entry in LAPACK's band storage of ``B`` or in the dense ``E`` (n-k x k), ``F`` (k x n-k), ``D`` (k x k).
    """

    def __init__(self, indices, indptr, n, border, rest, min_band: int = 0):
        self.n, self.k = n, len(border)
        self.border, self.rest = border, rest
        where = np.empty(n, np.int64)  # position of each volume in its block
        where[rest] = np.arange(len(rest))
        where[border] = np.arange(len(border))
        isb = np.zeros(n, bool)
        isb[border] = True
        col = np.repeat(np.arange(n), np.diff(indptr))
        row = indices
        rb, cb = isb[row], isb[col]
        m = len(rest)
        selB = ~rb & ~cb
        off = where[row[selB]] - where[col[selB]]
        self.kl = max(min_band, int(max(0, off.max())) if len(off) else 0)
        self.ku = max(min_band, int(max(0, -off.min())) if len(off) else 0)
        self.m = m
        self.iB = np.flatnonzero(selB)
        self.fB = (self.kl + self.ku + off) * m + where[col[selB]]
        self.iE = np.flatnonzero(~rb & cb)
        self.rE, self.cE = where[row[self.iE]], where[col[self.iE]]
        self.fE = self.cE * m + self.rE  # the place of each E entry in E's column-major (m x k) storage
        # the border volumes coupled to the chain at all (E's nonzero columns): B W = E is solved for those only (the
        # others' columns of W are 0; reference damper at 1014 volumes: 5 of 14), and each E entry's place among them
        self.cEnz = np.unique(self.cE)
        self.fEnz = np.searchsorted(self.cEnz, self.cE) * m + self.rE
        self.iF = np.flatnonzero(rb & ~cb)
        self.rF, self.cF = where[row[self.iF]], where[col[self.iF]]
        # likewise the border volumes the chain couples into (F's nonzero rows), and each F entry's place among them
        # (row-major): the dense couplings are kept as those rows and E's nonzero columns only, so the Schur
        # complement's update F W is the block of those rows and columns (the rest of F W is 0)
        self.rFnz = np.unique(self.rF)
        self.fFnz = np.searchsorted(self.rFnz, self.rF) * m + self.cF
        self.iD = np.flatnonzero(rb & cb)
        # a tridiagonal rest: each B entry's place in its diagonal (0: below, 1: on, 2: above; LAPACK's dl, d, du laid
        # end to end, m - 1, m and m - 1 long), so a factorisation fills them without the band array
        self.tri_flat = None
        if self.kl == 1 and self.ku == 1:
            jB = where[col[selB]]
            self.tri_flat = np.where(off == 1, jB, np.where(off == 0, (m - 1) + jB, (2 * m - 1) + jB - 1))
        self.fD = where[row[self.iD]] * self.k + where[col[self.iD]]
        # the couplings' sparse structures, built once: each factorisation only fills their values (a scipy matrix
        # built from coordinates costs ~0.1 ms, as much as the tridiagonal factorisation of 1000 volumes)
        E0 = sps.csc_matrix((np.arange(1.0, len(self.iE) + 1), (self.rE, self.cE)), shape=(m, self.k))
        F0 = sps.csr_matrix((np.arange(1.0, len(self.iF) + 1), (self.rF, self.cF)), shape=(self.k, m))
        E0.sort_indices()
        F0.sort_indices()
        self.E_struct = (E0.data.astype(np.int64) - 1, E0.indices, E0.indptr)
        self.F_struct = (F0.data.astype(np.int64) - 1, F0.indices, F0.indptr)
        # the rest as runs of consecutive volumes when it keeps the volume order (a few border volumes cut the chain):
        # a solve gathers and scatters it by slices, several times cheaper than by an index array at 10^5 volumes
        cut = np.flatnonzero(np.diff(rest) != 1) + 1 if m else np.zeros(0, np.int64)
        lo = np.split(rest, cut)
        self.runs = None
        if m and len(lo) <= 64 and np.all(np.diff(rest) > 0):
            starts = np.concatenate([[0], cut])
            self.runs = [(int(r[0]), int(r[-1]) + 1, int(s0)) for r, s0 in zip(lo, starts)]

    def gather(self, b):
        """``b[rest]``, a new array."""
        if self.runs is None:
            return b[self.rest]
        if len(self.runs) == 1:
            v0, v1, _ = self.runs[0]
            return b[v0:v1].copy()
        return np.concatenate([b[v0:v1] for v0, v1, _ in self.runs])

    def scatter(self, x, v):
        """``x[rest] = v``."""
        if self.runs is None:
            x[self.rest] = v
            return
        for v0, v1, s0 in self.runs:
            x[v0:v1] = v[s0:s0 + v1 - v0]


def _filled(kind, struct, values, shape):
    """The compressed sparse matrix of a fixed structure ``(order, indices, indptr)`` holding ``values[order]`` (the
    same matrix as built from the coordinates, whose duplicates there are none of)."""
    order, indices, indptr = struct
    return kind((values[order], indices, indptr), shape=shape)


def bordered_plan(system, dense_degree: int = 16, max_border: int = 16, max_band: int = 8):
    """The :class:`BorderedPlan` of ``system`` (cached), or None when its pattern is not banded plus a few border
    volumes: more than ``max_border`` volumes of more than ``dense_degree`` couplings, or a rest whose bandwidth
    ``kl + ku`` exceeds ``max_band`` in reverse Cuthill–McKee order."""
    try:
        return _PLANS[system]
    except (KeyError, TypeError):
        pass
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    n = system.n
    indices, indptr = system._pat_indices, system._pat_indptr
    deg = np.diff(indptr)
    border = np.flatnonzero(deg > dense_degree + 1)  # the diagonal is in the pattern
    plan = None
    if 0 < len(border) <= max_border and n - len(border) > 64:
        rest = np.setdiff1d(np.arange(n), border)
        # first choice: the rest tridiagonal in the volume order (the chains numbered along themselves), the few
        # volumes coupled off the tridiagonal (a chain's ends, the small parts between chains) moved to the border
        isb = np.zeros(n, bool)
        isb[border] = True
        col = np.repeat(np.arange(n), np.diff(indptr))
        pos = np.cumsum(~isb) - 1  # position in the rest, in the volume order
        inner = ~isb[indices] & ~isb[col]
        far = inner & (np.abs(pos[indices] - pos[col]) > 1)
        extra = np.unique(np.concatenate([indices[far], col[far]]))
        if len(border) + len(extra) <= 2 * max_border:
            border2 = np.union1d(border, extra)
            cand = BorderedPlan(indices, indptr, n, border2, np.setdiff1d(np.arange(n), border2), min_band=1)
            if cand.kl == 1 and cand.ku == 1:
                plan = cand
        if plan is None:  # else the rest banded in reverse Cuthill-McKee order
            P = sps.csc_matrix((np.ones(len(indices)), indices, indptr), shape=(n, n))
            sub = P[rest][:, rest]
            sub = (sub + sub.T).tocsr()
            rest = rest[reverse_cuthill_mckee(sub, symmetric_mode=True)]
            cand = BorderedPlan(indices, indptr, n, border, rest)
            if cand.kl + cand.ku <= max_band:
                plan = cand
    try:
        _PLANS[system] = plan
    except TypeError:
        pass
    return plan


class LinearSolver:
    """Sparse LU with reuse: solves ``A x = b`` by the factorisation of an earlier matrix.

    :meth:`factor` factorises (``splu``, COLAMD ordering). Newton iterations
    then solve with the stored factors even after the matrix has moved a
    little (a modified Newton / defect correction); the caller refactors when
    the contraction rate says the stored factors no longer serve.

    ``bordered_min_n``: the fewest volumes for the bordered solve (default :data:`BORDERED_MIN_N`); a caller that
    factorises at every step asks for it on smaller networks, where its factorisation is the cheaper one (the
    reference damper at 1014 volumes: about half SuperLU's) though each solve costs a little more.
    """

    def __init__(self, bordered_min_n: int | None = None):
        self.bordered_min_n = bordered_min_n
        self.lu = None
        self.factorizations = 0
        self._dense = None
        self._band = None
        self._tri = None
        self._border = None

    def factor(self, A: sps.csc_matrix):
        self.factorizations += 1
        self._border = None
        if A.shape[0] <= 64:
            self._factor_dense(A.toarray())
        else:
            self._dense = None
            try:
                self.lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
            except RuntimeError as exc:
                raise SolverError(f"sparse LU failed ({exc}): the system matrix is singular") from None

    def _factor_dense(self, A: np.ndarray):
        """Dense LU by LAPACK's getrf directly (what ``lu_factor`` calls, without its wrapper's ~10 us); a singular
        matrix takes ``lu_factor``'s own path (its warning)."""
        lu, piv, info = lapack.dgetrf(A)
        if info == 0:
            self._dense = (lu, piv)
        else:
            import scipy.linalg as sla

            self._dense = sla.lu_factor(A, check_finite=False)
        self.lu = None

    def factor_pattern(self, system: CompiledNetwork, data: np.ndarray):
        """Factorise the matrix given by its values in the system's fixed Jacobian pattern.

        Banded networks (a chain numbered along itself: ``system.band`` small)
        go to LAPACK's banded LU (``gbtrf``, O(n b^2)), small ones to dense LU,
        the rest to ``splu``; no sparse matrix arithmetic is done.
        """
        n = system.n
        kl, ku = system.band
        if n > 64 and kl + ku <= 8:
            self.factorizations += 1
            ab = np.zeros((2 * kl + ku + 1, n))
            ab.flat[system._band_flat] = data
            self._tri = None
            if kl == 1 and ku == 1:
                # tridiagonal (a chain): LAPACK's tridiagonal LU (gttrf), or LDL^T (pttrf) when the matrix is symmetric
                # and positive definite (conduction and convection only): several times cheaper solves than gbtrs
                du, d, dl = ab[1, 1:], ab[2], ab[3, :-1]
                if np.array_equal(du, dl):
                    dd, ee, info = lapack.dpttrf(d, dl)
                    if info == 0:
                        self._tri = ("pt", dd, ee)
                if self._tri is None:
                    dl2, d2, du2, du22, ipiv, info = lapack.dgttrf(dl, d, du)
                    if info != 0:
                        raise SolverError(f"tridiagonal LU failed (info = {info}): the system matrix is singular")
                    self._tri = ("gt", dl2, d2, du2, du22, ipiv)
                self._band = True
                self._border = None
                self._dense = None
                self.lu = None
                return
            lu, piv, info = lapack.dgbtrf(ab, kl, ku)
            if info != 0:
                raise SolverError(f"banded LU failed (info = {info}): the system matrix is singular")
            self._border = None
            self._band = (lu, piv, kl, ku)
            self._dense = None
            self.lu = None
            return
        self._band = None
        min_n = BORDERED_MIN_N if self.bordered_min_n is None else self.bordered_min_n
        plan = bordered_plan(system) if n >= min_n else None
        if plan is not None:
            self._factor_bordered(plan, data)
            return
        self._border = None
        if n <= 64:  # dense LU: the values go straight into the dense matrix (no sparse matrix built per step)
            A = np.zeros(n * n)
            A[system._dense_flat] = data
            self.factorizations += 1
            self._factor_dense(A.reshape(n, n))
            return
        self.factor(sps.csc_matrix((data, system._pat_indices, system._pat_indptr), shape=(n, n)))

    def _factor_bordered(self, plan: BorderedPlan, data: np.ndarray):
        """Factorise by the Schur complement of the border (module docstring): B banded (LAPACK), S dense."""
        self.factorizations += 1
        m, k, kl, ku = plan.m, plan.k, plan.kl, plan.ku
        if plan.tri_flat is not None:  # the three diagonals straight from the values (the band array's same numbers)
            tri = np.zeros(3 * m - 2)
            tri[plan.tri_flat] = data[plan.iB]
        else:
            ab = np.zeros((2 * kl + ku + 1, m))
            ab.flat[plan.fB] = data[plan.iB]
        dE, dF = data[plan.iE], data[plan.iF]
        dense = m * k <= DENSE_COUPLINGS  # a short chain: the couplings as dense blocks (BLAS, no sparse matrices)
        nz, rnz = plan.cEnz, plan.rFnz
        if dense:  # F's nonzero rows only (F[rnz])
            F = np.zeros(len(rnz) * m)
            F[plan.fFnz] = dF
            F = F.reshape(len(rnz), m)
        else:
            F = _filled(sps.csr_matrix, plan.F_struct, dF, (k, m))
        D = np.zeros(k * k)
        D[plan.fD] = data[plan.iD]
        D = D.reshape(k, k)
        if kl == 1 and ku == 1:
            # a tridiagonal rest: LAPACK's tridiagonal LU (gttrf), LDL^T (pttrf) when symmetric positive definite
            dl, d, du = tri[:m - 1], tri[m - 1:2 * m - 1], tri[2 * m - 1:]
            Bf = None
            if np.array_equal(du, dl):
                dd, ee, info = lapack.dpttrf(d, dl)
                if info == 0:
                    Bf = ("pt", dd, ee)
            if Bf is None:
                dl2, d2, du2, du22, ipiv, info = lapack.dgttrf(dl, d, du)
                if info != 0:
                    raise SolverError(f"tridiagonal LU failed (info = {info}): the system matrix is singular")
                Bf = ("gt", dl2, d2, du2, du22, ipiv)
        else:
            lu, piv, info = lapack.dgbtrf(ab, kl, ku)
            if info != 0:
                raise SolverError(f"banded LU failed (info = {info}): the system matrix is singular")
            Bf = ("gb", lu, piv)
        self._border = (plan, Bf, None, None, None, None)
        # B^-1 E, only for the Schur complement (not kept): the nonzero columns' right-hand sides at once, the other
        # columns 0 (the same numbers as solving all k: each column is solved alone, a zero one to 0)
        if len(nz) < k:
            Enz = np.zeros(m * len(nz))
            Enz[plan.fEnz] = dE
            Enz = Enz.reshape((m, len(nz)), order="F")
            Wnz = self._solve_B(Enz.copy(order="F") if dense else Enz, overwrite=True)
        else:
            Ed = np.zeros(m * k)  # the right-hand sides of B W = E, column-major as LAPACK takes them
            Ed[plan.fE] = dE
            Enz = Ed = Ed.reshape((m, k), order="F")
            Wnz = self._solve_B(Ed)
        if Wnz.size:
            aW = np.abs(Wnz)
            if aW.min() < 1e-280:  # the tails along a long chain underflow; subnormals would make F @ W crawl
                Wnz[aW < 1e-280] = 0.0
        if dense:  # S = D - F W on the block of F's nonzero rows and W's nonzero columns (elsewhere D itself)
            S = D.copy()
            if len(rnz) and len(nz):
                S[np.ix_(rnz, nz)] -= F @ Wnz
        else:
            if len(nz) < k:
                W = np.zeros((m, k))
                W[:, nz] = Wnz
            else:
                W = Wnz
            S = D - F @ W
        # the solve applies E, not B^-1 E (by columns: k few; dense: E's nonzero columns only)
        E = Enz if dense else _filled(sps.csc_matrix, plan.E_struct, dE, (m, k))
        Slu, Spiv, info = lapack.dgetrf(S)
        if info != 0 or not np.isfinite(Slu).all():
            raise SolverError("bordered LU failed: the Schur complement is singular")
        self._border = (plan, Bf, E, F, Slu, Spiv)
        self._dense = None
        self.lu = None

    def _solve_B(self, b, overwrite=False):
        """``B^-1 b``; with ``overwrite`` LAPACK may solve in ``b`` (a temporary of the caller's)."""
        plan, Bf = self._border[0], self._border[1]
        ow = int(bool(overwrite))
        if Bf[0] == "pt":
            return lapack.dpttrs(Bf[1], Bf[2], b, overwrite_b=ow)[0]
        if Bf[0] == "gt":
            return lapack.dgttrs(*Bf[1:], b, overwrite_b=ow)[0]
        return lapack.dgbtrs(Bf[1], plan.kl, plan.ku, b, Bf[2], overwrite_b=ow)[0]

    def _solve_bordered(self, b):
        """``y = B^-1 b_1``, ``S x_2 = b_2 - F y``, ``x_1 = B^-1 (b_1 - E x_2)``: two banded solves and the sparse
        couplings (cheaper than applying the dense ``B^-1 E``: at 10^5 volumes 11 MB, read at every solve)."""
        plan, Bf, E, F, Slu, Spiv = self._border
        b1 = plan.gather(b)
        y = self._solve_B(b1)
        if isinstance(F, np.ndarray):  # dense couplings, kept as F's nonzero rows and E's nonzero columns
            b2 = b[plan.border]
            b2[plan.rFnz] -= F @ y
            x2 = lapack.dgetrs(Slu, Spiv, b2)[0]
            r = E @ x2[plan.cEnz]
        else:
            x2 = lapack.dgetrs(Slu, Spiv, b[plan.border] - F @ y)[0]
            r = E @ x2
        np.subtract(b1, r, out=r)
        x = np.empty(plan.n)
        plan.scatter(x, self._solve_B(r, overwrite=True))
        x[plan.border] = x2
        return x

    def solve(self, b):
        if getattr(self, "_border", None) is not None:
            return self._solve_bordered(b)
        if getattr(self, "_band", None) is not None:
            tri = self._tri
            if tri is not None:
                if tri[0] == "pt":
                    return lapack.dpttrs(tri[1], tri[2], b)[0]
                return lapack.dgttrs(*tri[1:], b)[0]
            lu, piv, kl, ku = self._band
            x, info = lapack.dgbtrs(lu, kl, ku, b, piv)
            return x
        if self._dense is not None:
            import scipy.linalg as sla

            if self._dense[1].dtype == np.int32 and b.dtype == np.float64 and b.ndim == 1:
                return lapack.dgetrs(self._dense[0], self._dense[1], b)[0]  # lu_solve's own call, without its wrapper
            return sla.lu_solve(self._dense, b, check_finite=False)
        return self.lu.solve(b)

    @property
    def ready(self):
        return (self.lu is not None or self._dense is not None or getattr(self, "_band", None) is not None
                or getattr(self, "_border", None) is not None)
