"""Accurate lowest eigenfrequencies of K phi = omega^2 M phi."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray


def lowest_frequencies(K, M, n: int) -> NDArray:
    """Lowest n eigenfrequencies (Hz) of K phi = omega^2 M phi (K Hermitian, M SPD).

    Shift-invert Lanczos (ARPACK) about sigma = -1 rad^2/s^2, below the
    spectrum: the eigenvalues come out with a *relative* accuracy near round-off.
    A dense eigh would give only eps * lambda_max absolute accuracy, and the
    cell's stiff axial and high bending modes make lambda_max / lambda_min ~ 1e9,
    which would leave ~1e-6 relative error in the lowest bands.
    """
    K, M = sp.csc_matrix(K), sp.csc_matrix(M)
    if n >= K.shape[0] - 1:
        w2 = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True)[:n]
    else:
        w2 = spla.eigsh(K.tocsc(), k=n, M=M.tocsc(), sigma=-1.0, which="LM",
                        return_eigenvectors=False, tol=1e-14)
    w2 = np.sort(np.real(w2))
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


