"""Sparse, banded and tridiagonal LU with reuse for the implicit solvers (:class:`LinearSolver`)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from .compiled import CompiledNetwork
from .errors import SolverError

__all__ = ["LinearSolver"]


class LinearSolver:
    """Sparse LU with reuse: solves ``A x = b`` by the factorisation of an earlier matrix.

    :meth:`factor` factorises (``splu``, COLAMD ordering). Newton iterations
    then solve with the stored factors even after the matrix has moved a
    little (a modified Newton / defect correction); the caller refactors when
    the contraction rate says the stored factors no longer serve.
    """

    def __init__(self):
        self.lu = None
        self.factorizations = 0
        self._dense = None
        self._band = None
        self._tri = None

    def factor(self, A: sps.csc_matrix):
        self.factorizations += 1
        if A.shape[0] <= 64:
            import scipy.linalg as sla

            self._dense = sla.lu_factor(A.toarray(), check_finite=False)
            self.lu = None
        else:
            self._dense = None
            try:
                self.lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
            except RuntimeError as exc:
                raise SolverError(f"sparse LU failed ({exc}): the system matrix is singular") from None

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
                self._dense = None
                self.lu = None
                return
            lu, piv, info = lapack.dgbtrf(ab, kl, ku)
            if info != 0:
                raise SolverError(f"banded LU failed (info = {info}): the system matrix is singular")
            self._band = (lu, piv, kl, ku)
            self._dense = None
            self.lu = None
            return
        self._band = None
        self.factor(sps.csc_matrix((data, system._pat_indices, system._pat_indptr), shape=(n, n)))

    def solve(self, b):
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

            return sla.lu_solve(self._dense, b, check_finite=False)
        return self.lu.solve(b)

    @property
    def ready(self):
        return self.lu is not None or self._dense is not None or getattr(self, "_band", None) is not None
