"""Factorizations of the time step's effective matrix: banded Cholesky, banded LU, SuperLU.

The integrator (:mod:`.integrator`) solves S d = r on the free dofs once per step
(twice at a joint, where the mass matrix is solved too), S = c_m M + c_d C + K' with
c_m = 4/dt^2, c_d = 2/dt and K' = K_s + (1 - c B) K_inf the springs and the elements'
share of the Zener solid; S does not change during a run, so it is factorized once.
S is symmetric (the element, spring and mass matrices are) and positive definite
(c_m M is, and C and K' are semi-definite), so a Cholesky factor exists;
:func:`factorize` checks both (symmetry to 1e-12, and LAPACK's dpbtrf fails on a
matrix that is not positive definite) and falls back to a banded LU with partial
pivoting otherwise.

Why a module of its own: the solve is the largest share of a step (~45 % at 13 spans
with both vehicles: four columns and the contact's), and its choice is the one
option of the integrator (``solver``) that must not change a result:

* ``'banded'``: S in the band numbering of
  :meth:`~pviaduct_lite.time_domain.viaduct.FiniteViaduct.band_order` (half-bandwidth
  9 whatever the number of spans), LAPACK's banded Cholesky (``dpbtrf``, through
  ``scipy.linalg.cholesky_banded``), the band's zeros dropped (~4 nonzeros per
  column of the factor), and the triangular solves of :class:`BandedCholesky`;
* ``'splu'``: SuperLU (``scipy.sparse.linalg.splu``) on the assembly's own
  numbering, the solver of the first version, kept so that the two can be run side
  by side (:mod:`.benchmark`, ``tests/test_time_domain_solvers.py``).

Both return the same solution to round-off (~1e-15 relative).  Over a whole run the
histories agree to 1e-10 of their largest value in-plane (6e-11 on chapter 8's
13 spans); out-of-plane the histories carry ~1e-9 of round-off of their own (a change
of 1e-15 in the wave's amplitude moves them by as much), and the two agree to that.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from scipy.linalg import lapack

#: the solvers of :func:`factorize`
SOLVERS = ("banded", "splu")


def half_bandwidth(A: sp.spmatrix) -> int:
    """The largest |i - j| of a stored entry of A."""
    c = A.tocoo()
    return int(np.abs(c.row - c.col).max()) if c.nnz else 0


def _band_rows(A: sp.spmatrix, offset: int, rows: int, upper_only: bool) -> NDArray:
    """LAPACK band storage: A[i, j] at [offset + i - j, j]; ``upper_only`` keeps i <= j."""
    c = A.tocoo()
    keep = c.row <= c.col if upper_only else np.ones(c.nnz, bool)
    ab = np.zeros((rows, A.shape[0]), order="F")
    np.add.at(ab, (offset + c.row[keep] - c.col[keep], c.col[keep]), c.data[keep])
    return ab


class BandedCholesky:
    """S = U^T U of a symmetric positive definite banded matrix (upper band storage).

    LAPACK's ``dpbtrf`` factorizes (through ``scipy.linalg.cholesky_banded``);
    the two triangular solves of :meth:`solve` run in SuperLU's triangular kernel
    (``scipy.sparse.linalg._dsolve._superlu.gstrs``, the kernel of the public
    ``scipy.sparse.linalg.spsolve_triangular``), whose loops run over the factor's
    nonzeros only (the band's zeros dropped) with no BLAS call per row: 0.37 ms for
    5 columns at 13 spans against 0.64 ms for LAPACK's ``dpbtrs``, whose ``dtbsv``
    calls a BLAS kernel for every row and column.  The kernel is private to SciPy: it
    is checked against ``dpbtrs`` on the factor when set up, and ``dpbtrs`` serves if
    it is missing or disagrees (``kernel`` says which runs).

    Raises :class:`numpy.linalg.LinAlgError` if S is not positive definite.
    """

    kind = "banded Cholesky"

    def __init__(self, A: sp.spmatrix, kd: int | None = None, kernel: str = "superlu"
                 ) -> None:
        self.kd = half_bandwidth(A) if kd is None else kd
        ab = _band_rows(A, self.kd, self.kd + 1, upper_only=True)
        self._u = np.asfortranarray(sla.cholesky_banded(ab, lower=False,
                                                        check_finite=False))
        self.kernel = "lapack"
        if kernel == "superlu":
            self._setup_superlu()

    def _setup_superlu(self) -> None:
        """S = (U^T D^{-1}) (D U), D = diag(U), in SuperLU's storage: the unit lower
        factor's strict part with the upper factor's diagonal D^2 in L's place, the
        strict upper part of D U in U's."""
        try:
            from scipy.sparse.linalg._dsolve import _superlu
        except ImportError:                                   # pragma: no cover
            return
        kd, n = self.kd, self._u.shape[1]
        off = [(d, np.arange(d, n)) for d in range(1, kd + 1)]
        D = self._u[kd]
        rows = np.concatenate([j - d for d, j in off])
        cols = np.concatenate([j for _, j in off])
        vals = np.concatenate([self._u[kd - d, d:] for d, _ in off])   # U[j - d, j]
        nz = vals != 0.0                      # the factor's profile: the band's zeros go
        rows, cols, vals = rows[nz], cols[nz], vals[nz]
        DU = sp.csc_matrix((D[rows] * vals, (rows, cols)), shape=(n, n))
        L = sp.csc_matrix((np.concatenate([vals / D[rows], D**2]),
                           (np.concatenate([cols, np.arange(n)]),
                            np.concatenate([rows, np.arange(n)]))), shape=(n, n))
        L.sort_indices()
        DU.sort_indices()
        self._L = (L.data, L.indices.astype(np.intc), L.indptr.astype(np.intc))
        self._U = (DU.data, DU.indices.astype(np.intc), DU.indptr.astype(np.intc))
        self._gstrs = _superlu.gstrs
        b = np.random.default_rng(1).standard_normal((n, 2))
        try:
            ok = np.abs(self._superlu(b) - self._lapack(b)).max() <= 1e-12 * np.abs(
                self._lapack(b)).max()
        except Exception:                                    # pragma: no cover
            ok = False
        self.kernel = "superlu" if ok else "lapack"

    def _superlu(self, B: NDArray) -> NDArray:
        n = self._u.shape[1]
        x, info = self._gstrs("N", n, len(self._L[0]), *self._L, n, len(self._U[0]),
                              *self._U, B)
        if info:
            raise np.linalg.LinAlgError(f"gstrs: info = {info}")
        return x

    def _lapack(self, B: NDArray) -> NDArray:
        x, info = lapack.dpbtrs(self._u, B, lower=0)
        if info:
            raise np.linalg.LinAlgError(f"dpbtrs: info = {info}")
        return x

    def solve(self, B: NDArray) -> NDArray:
        """S^{-1} B (B of shape (n,) or (n, k)); a Fortran-ordered array."""
        return self._superlu(B) if self.kernel == "superlu" else self._lapack(B)


class BandedLU:
    """P S = L U of a banded matrix with partial pivoting (LAPACK dgbtrf/dgbtrs)."""

    kind = "banded LU"

    def __init__(self, A: sp.spmatrix, kd: int | None = None) -> None:
        self.kd = half_bandwidth(A) if kd is None else kd
        ab = _band_rows(A, 2 * self.kd, 3 * self.kd + 1, upper_only=False)
        self._lu, self._piv, info = lapack.dgbtrf(ab, self.kd, self.kd)
        if info:
            raise np.linalg.LinAlgError(f"dgbtrf: the matrix is singular (info = {info})")

    def solve(self, B: NDArray) -> NDArray:
        """S^{-1} B (B of shape (n,) or (n, k)); a Fortran-ordered array."""
        x, info = lapack.dgbtrs(self._lu, self.kd, self.kd, B, self._piv)
        if info:
            raise np.linalg.LinAlgError(f"dgbtrs: info = {info}")
        return x


class SparseLU:
    """SuperLU of the sparse matrix in its own numbering (the first version's solver)."""

    kind = "SuperLU"

    def __init__(self, A: sp.spmatrix) -> None:
        self.kd = half_bandwidth(A)
        self._lu = spla.splu(sp.csc_matrix(A))

    def solve(self, B: NDArray) -> NDArray:
        """S^{-1} B (B of shape (n,) or (n, k))."""
        return self._lu.solve(np.asarray(B, float))


def is_symmetric(A: sp.spmatrix, rtol: float = 1e-12) -> bool:
    """max |A - A^T| <= rtol max |A|."""
    scale = abs(A).max()
    return scale == 0 or abs(A - A.T).max() <= rtol * scale


def factorize(A: sp.spmatrix, solver: str = "banded"):
    """The factorization of A for repeated solves: an object with ``solve(B)``, ``kd``
    (the half-bandwidth) and ``kind``.

    ``solver='banded'`` (A in a band numbering): banded Cholesky if A is symmetric and
    positive definite, else a banded LU; ``solver='splu'``: SuperLU.
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r}; use one of {SOLVERS}")
    if solver == "splu":
        return SparseLU(A)
    kd = half_bandwidth(A)
    if is_symmetric(A):
        try:
            return BandedCholesky(A, kd)
        except np.linalg.LinAlgError:
            pass                                  # not positive definite: LU below
    return BandedLU(A, kd)
