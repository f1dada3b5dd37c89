"""Solving the Floquet-reduced cell: D(omega, k) u = f, with fixed or moving pier base.

Two solvers give the same answer (to round-off; tested):

* :func:`solve_sparse` forms D(omega, k) of :mod:`pviaduct_lite.periodic.cell` and calls
  a sparse LU (SuperLU).  Straightforward; the reference.
* :class:`FloquetSolver` uses the structure: D(omega, k) = s K_el + K_0
  + e^{ikL} C + e^{-ikL} C^T - omega^2 M is a fixed linear combination of five
  real matrices with one sparsity pattern.  The free dofs are renumbered once
  (reverse Cuthill-McKee) so that the pattern is a narrow band; the five
  matrices are stored in LAPACK band format, so forming D is a few array
  operations and solving it one banded LU (zgbtrf, partial pivoting) whose
  factors serve any number of load vectors (zgbtrs).

A modal condensation of the cell interior (all clamped-interface modes kept) was
tried and rejected: the interior eigenvalues span nine decades
(lambda_max / lambda_min ~ 1e9 from the axial and high bending modes), and
LAPACK's absolute eigenvalue accuracy eps lambda_max then costs ~7 digits in
the lowest modes; the banded LU keeps the residual at round-off.

The pier base either is fixed (u_g = 0) or follows a prescribed motion u_g
(the seismic input); its reaction is not needed.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import zgbtrf, zgbtrs
from scipy.sparse.csgraph import reverse_cuthill_mckee
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from .cell import Cell


def solve_sparse(cell: Cell, omega: float, k: float, f: NDArray | None = None,
                 u_base: NDArray | None = None) -> NDArray:
    """Reference solve of D(omega, k) u = f by sparse LU.

    Parameters
    ----------
    cell : Cell
        Assembled cell.
    omega : float
        Angular frequency, rad/s.
    k : float
        Floquet wavenumber, rad/m (response to e^{-ikx} loading).
    f : array (ndof,) or (ndof, m), optional
        Nodal load amplitudes (N, N m); entries on the base dofs are ignored.
    u_base : array (3,), optional
        Prescribed base motion (default fixed base).

    Returns
    -------
    array (ndof,) or (ndof, m)
        Complex nodal amplitudes, base dofs included.
    """
    D = cell.dynamic_stiffness(omega, k).tocsc()
    fr, g = cell.free, cell.base
    shape = (cell.ndof,) if f is None or np.ndim(f) == 1 else (cell.ndof, np.shape(f)[1])
    F = np.zeros(shape, complex) if f is None else np.array(f, dtype=complex)
    ug = np.zeros(3, complex) if u_base is None else np.asarray(u_base, complex)
    rhs = F[fr] - (D[fr][:, g] @ ug if F.ndim == 1 else (D[fr][:, g] @ ug)[:, None])
    u = np.zeros(shape, complex)
    u[fr] = spla.splu(D[fr][:, fr]).solve(rhs)
    u[g] = ug if F.ndim == 1 else ug[:, None]
    return u


class FloquetSolver:
    """Banded LU solver of the Floquet-reduced cell, reusable for many (omega, k).

    Parameters
    ----------
    cell : Cell
        Assembled cell; its ``modulus`` gives s(omega) = E(omega)/E_ref.

    Examples
    --------
    >>> lu = solver.factor(omega, k)          # one matrix ...
    >>> u = solver.solve_factored(lu, F)      # ... many load vectors (columns)
    """

    def __init__(self, cell: Cell) -> None:
        self.cell = cell
        fr, g = cell.free, cell.base
        K, M = cell.K_el.tocsr(), cell.M.tocsr()
        parts = [K, cell.K0, cell.C, cell.C.T.tocsr(), M]
        pattern = sum(abs(P) for P in parts)[fr][:, fr].tocsr()
        perm = reverse_cuthill_mckee(pattern.tocsr(), symmetric_mode=True)
        self.perm = perm                       # position -> index into free
        self.dofs = fr[perm]                   # position -> cell dof
        Pp = pattern[perm][:, perm].tocoo()
        bw = int(np.max(np.abs(Pp.row - Pp.col)))
        self.kl = self.ku = bw
        self.n = len(fr)
        self.bands = [self._band(P[fr][:, fr][perm][:, perm].tocoo()) for P in parts]
        self.K_fg = K[self.dofs][:, g].toarray()
        self.M_fg = M[self.dofs][:, g].toarray()
        self.L = cell.params.L

    def _band(self, A) -> NDArray:
        """LAPACK band storage for zgbtrf: row kl + ku + i - j holds A[i, j]."""
        ab = np.zeros((2 * self.kl + self.ku + 1, self.n))
        np.add.at(ab, (self.kl + self.ku + A.row - A.col, A.col), A.data)
        return ab

    @property
    def bandwidth(self) -> int:
        """Half-bandwidth of the renumbered cell matrix."""
        return self.kl

    def band_matrix(self, omega: float, k: float) -> NDArray:
        """D(omega, k) on the free dofs in band storage (renumbered)."""
        Kb, K0b, Cb, CTb, Mb = self.bands
        s = complex(self.cell.scale(omega))
        ph = np.exp(1j * k * self.L)
        return s * Kb + K0b + ph * Cb + (1.0 / ph) * CTb - omega**2 * Mb

    def factor(self, omega: float, k: float) -> tuple[NDArray, NDArray]:
        """Banded LU of D(omega, k); raises LinAlgError on an exactly singular pivot."""
        lu, piv, info = zgbtrf(self.band_matrix(omega, k), self.kl, self.ku,
                               overwrite_ab=1)
        if info > 0:
            raise np.linalg.LinAlgError(
                f"D(omega={omega:.6g} rad/s, k={k:.6g} rad/m) is singular "
                "(omega on an undamped eigenfrequency of the cell)")
        return lu, piv

    def solve_factored(self, lu: tuple[NDArray, NDArray], F: NDArray) -> NDArray:
        """Solve with a factorisation from :meth:`factor`; F on the free dofs,
        in *renumbered* order, shape (n,) or (n, m)."""
        x, info = zgbtrs(lu[0], self.kl, self.ku, F, lu[1])
        return x

    def solve(self, omega: float, k: float, f: NDArray | None = None,
              u_base: NDArray | None = None) -> NDArray:
        """Solve D(omega, k) u = f; arguments and result as :func:`solve_sparse`."""
        n = self.cell.ndof
        one = f is None or np.ndim(f) == 1
        F = np.zeros((n, 1), complex) if f is None else np.array(f, complex).reshape(n, -1)
        ug = np.zeros(3, complex) if u_base is None else np.asarray(u_base, complex)
        rhs = F[self.dofs]
        if np.any(ug):
            s = complex(self.cell.scale(omega))
            rhs = rhs - ((s * self.K_fg - omega**2 * self.M_fg) @ ug)[:, None]
        x = self.solve_factored(self.factor(omega, k), rhs)
        u = np.empty((n, F.shape[1]), complex)
        u[self.dofs] = x
        u[self.cell.base] = ug[:, None]
        return u[:, 0] if one else u
