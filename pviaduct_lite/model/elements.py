"""Two-node element matrices: axial bar, Saint-Venant torsion, Euler-Bernoulli bending.

Consistent mass matrices throughout (Przemieniecki 1968, ch. 11). Units: SI.
All stiffness matrices are linear in the modulus, so a complex, frequency-
dependent modulus multiplies the assembled stiffness by one scalar.

Bending degrees of freedom are (w1, phi1, w2, phi2) with w the transverse
displacement and phi = sign * dw/ds the *physical* nodal rotation about the
axis normal to the bending plane (right-hand rule); ``sign`` is +1 or -1
according to the member's orientation (see :mod:`pviaduct_lite.periodic.cell`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def bar(EA: float, mu: float, h: float) -> tuple[NDArray, NDArray]:
    """Axial bar (linear shape functions): stiffness EA/h [[1,-1],[-1,1]],
    consistent mass mu h/6 [[2,1],[1,2]], mu = rho A (kg/m)."""
    K = EA / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
    M = mu * h / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    return K, M


def torsion(GJ: float, mu_p: float, h: float) -> tuple[NDArray, NDArray]:
    """Saint-Venant torsion: same form as the bar with GJ and the rotary
    inertia mu_p = rho I_p (kg m) per unit length."""
    return bar(GJ, mu_p, h)


def bending(EI: float, mu: float, h: float, sign: float = 1.0) -> tuple[NDArray, NDArray]:
    """Euler-Bernoulli beam, cubic Hermite shape functions.

    Returns the 4x4 stiffness and consistent mass on (w1, phi1, w2, phi2),
    phi = sign * dw/ds.  mu = rho A (kg/m).
    """
    K = EI / h**3 * np.array([
        [12.0, 6 * h, -12.0, 6 * h],
        [6 * h, 4 * h**2, -6 * h, 2 * h**2],
        [-12.0, -6 * h, 12.0, -6 * h],
        [6 * h, 2 * h**2, -6 * h, 4 * h**2],
    ])
    M = mu * h / 420.0 * np.array([
        [156.0, 22 * h, 54.0, -13 * h],
        [22 * h, 4 * h**2, 13 * h, -3 * h**2],
        [54.0, 13 * h, 156.0, -22 * h],
        [-13 * h, -3 * h**2, -22 * h, 4 * h**2],
    ])
    T = np.diag([1.0, sign, 1.0, sign])
    return T @ K @ T, T @ M @ T


def hermite(s: NDArray, h: float, sign: float = 1.0) -> tuple[NDArray, NDArray, NDArray]:
    """Hermite shape functions at local coordinate s in [0, h].

    Returns N, dN/ds, d2N/ds2 each of shape (len(s), 4) on (w1, phi1, w2, phi2).
    """
    xi = np.asarray(s, dtype=float) / h
    N = np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)], axis=-1)
    dN = np.stack([(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2,
                   (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2], axis=-1)
    d2N = np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h,
                    (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h], axis=-1)
    t = np.array([1.0, sign, 1.0, sign])
    return N * t, dN * t, d2N * t


def linear(s: NDArray, h: float) -> tuple[NDArray, NDArray]:
    """Linear shape functions and their derivative, shape (len(s), 2)."""
    xi = np.asarray(s, dtype=float) / h
    N = np.stack([1 - xi, xi], axis=-1)
    dN = np.stack([-np.ones_like(xi) / h, np.ones_like(xi) / h], axis=-1)
    return N, dN


def assemble_chain(Ke: NDArray, Me: NDArray, n_el: int) -> tuple[NDArray, NDArray]:
    """Assemble ``n_el`` identical elements in a chain (dense, for checks).

    ``Ke``/``Me`` are 2d x 2d element matrices with d dofs per node; returns the
    (n_el + 1) d square stiffness and mass.
    """
    d = Ke.shape[0] // 2
    n = (n_el + 1) * d
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e in range(n_el):
        sl = slice(e * d, e * d + 2 * d)
        K[sl, sl] += Ke
        M[sl, sl] += Me
    return K, M
