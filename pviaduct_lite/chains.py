"""Exact condensation of uniform element chains, vectorised over many frequencies.

A member of n identical two-node elements with element dynamic stiffness
Z(omega) = s(omega) K_e - omega^2 M_e (blocks Z11, Z12, Z21, Z22 of size d)
condenses exactly onto its two end nodes.  Adding one element to the right of
a super-element [[P_n, Q_n], [Q_n^T, R_n]] and eliminating the shared node
(X = (R_n + Z11)^{-1}):

    P_{n+1} = P_n - Q_n X Q_n^T,  Q_{n+1} = -Q_n X Z12,  R_{n+1} = Z22 - Z21 X Z12.

This is block Gaussian elimination of the chain in its natural order, the
impedance (Riccati) form that stays stable where transfer matrices are not.
For given end displacements (u_0, u_n) the displacement of interior node c is

    u_c = -(R_c + P_{n-c})^{-1} (Q_c^T u_0 + Q_{n-c} u_n),

because the chain is uniform: its right part of n - c elements is again
[[P_{n-c}, Q_{n-c}], [., R_{n-c}]].  Arrays carry a leading frequency axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass
class SuperElements:
    """Blocks of the super-elements of 1..n elements: arrays (B, n, d, d);
    index m - 1 holds the super-element of m elements."""

    P: NDArray
    Q: NDArray
    R: NDArray

    def full(self, m: int) -> NDArray:
        """(B, 2d, 2d) end-to-end dynamic stiffness of m elements."""
        P, Q, R = self.P[:, m - 1], self.Q[:, m - 1], self.R[:, m - 1]
        return np.concatenate([np.concatenate([P, Q], -1),
                               np.concatenate([np.swapaxes(Q, -1, -2), R], -1)], -2)

    def interior_shapes(self, nodes: NDArray, n: int) -> NDArray:
        """(B, len(nodes), d, 2d): u_c = T_c [u_0; u_n] for interior nodes 0 < c < n."""
        nodes = np.asarray(nodes)
        if np.any(nodes <= 0) or np.any(nodes >= n):
            raise ValueError("interior nodes must satisfy 0 < c < n")
        Rc = self.R[:, nodes - 1]
        Pr = self.P[:, n - nodes - 1]
        Qc = self.Q[:, nodes - 1]
        Qr = self.Q[:, n - nodes - 1]
        rhs = np.concatenate([np.swapaxes(Qc, -1, -2), Qr], -1)
        return -np.linalg.solve(Rc + Pr, rhs)


# --- small-matrix algebra with the matrix indices first: (d, d, B) -------------------
# numpy's batched linalg calls LAPACK once per 2x2 matrix; writing the 2x2 (and 1x1)
# algebra out on whole frequency arrays is ~10x faster and exact.

def _mul(A: NDArray, B: NDArray) -> NDArray:
    """Product of (d, d, ...) by (d, d, ...) matrices, d = 1 or 2 written out."""
    d = A.shape[0]
    if d == 1:
        return A * B
    if d == 2:
        return np.stack([
            np.stack([A[0, 0] * B[0, 0] + A[0, 1] * B[1, 0], A[0, 0] * B[0, 1] + A[0, 1] * B[1, 1]]),
            np.stack([A[1, 0] * B[0, 0] + A[1, 1] * B[1, 0], A[1, 0] * B[0, 1] + A[1, 1] * B[1, 1]]),
        ])
    return np.einsum("ik...,kj...->ij...", A, B)


def _inv(A: NDArray) -> NDArray:
    if A.shape[0] == 1:
        return 1.0 / A
    if A.shape[0] != 2:
        raise ValueError("only 1x1 and 2x2 blocks")
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    return np.stack([np.stack([A[1, 1], -A[0, 1]]), np.stack([-A[1, 0], A[0, 0]])]) / det


def _T(A: NDArray) -> NDArray:
    return np.swapaxes(A, 0, 1)


def sweep_every(Zc: NDArray, n: int, every: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Super-elements of m = every, 2 every, ..., n elements, component-first (d, d, B).

    Returns P, Q, R of shape (n // every, d, d, B) (index i <-> m = every (i + 1))
    and the full (2d, 2d, B) end stiffness of n elements.  Zc: element (2d, 2d, B).
    """
    d = Zc.shape[0] // 2
    Z11, Z12, Z21, Z22 = Zc[:d, :d], Zc[:d, d:], Zc[d:, :d], Zc[d:, d:]
    P, Q, R = Z11, Z12, Z22
    if n % every:
        raise ValueError(f"every = {every} must divide n = {n}")
    keep = n // every
    Ps = np.empty((keep,) + Z11.shape, complex)
    Qs, Rs = np.empty_like(Ps), np.empty_like(Ps)
    for m in range(1, n):
        X = _inv(R + Z11)
        QX = _mul(Q, X)
        P = P - _mul(QX, _T(Q))
        Q = -_mul(QX, Z12)
        R = Z22 - _mul(_mul(Z21, X), Z12)
        if (m + 1) % every == 0:
            i = (m + 1) // every - 1
            Ps[i], Qs[i], Rs[i] = P, Q, R
    if every == 1:                      # the loop below starts at two elements
        Ps[0], Qs[0], Rs[0] = Z11, Z12, Z22
    full = np.concatenate([np.concatenate([P, Q], 1), np.concatenate([_T(Q), R], 1)], 0)
    return Ps, Qs, Rs, full


def end_stiffness_c(Zc: NDArray, n: int) -> NDArray:
    """(2d, 2d, B) end stiffness of n identical elements, component-first."""
    d = Zc.shape[0] // 2
    Z11, Z12, Z21, Z22 = Zc[:d, :d], Zc[:d, d:], Zc[d:, :d], Zc[d:, d:]
    P, Q, R = Z11, Z12, Z22
    for _ in range(1, n):
        X = _inv(R + Z11)
        QX = _mul(Q, X)
        P = P - _mul(QX, _T(Q))
        Q = -_mul(QX, Z12)
        R = Z22 - _mul(_mul(Z21, X), Z12)
    return np.concatenate([np.concatenate([P, Q], 1), np.concatenate([_T(Q), R], 1)], 0)


def element_dynamic(Ke: NDArray, Me: NDArray, s: NDArray, omega: NDArray) -> NDArray:
    """Z = s K_e - omega^2 M_e for each frequency: (B, 2d, 2d)."""
    s = np.asarray(s)[:, None, None]
    w2 = (np.asarray(omega, float) ** 2)[:, None, None]
    return s * Ke[None] - w2 * Me[None]


def sweep(Z: NDArray, n: int) -> SuperElements:
    """Super-elements of 1..n identical elements with dynamic stiffness Z (B, 2d, 2d)."""
    B, dd, _ = Z.shape
    d = dd // 2
    Z11, Z12, Z21, Z22 = Z[:, :d, :d], Z[:, :d, d:], Z[:, d:, :d], Z[:, d:, d:]
    P = np.empty((B, n, d, d), complex)
    Q = np.empty_like(P)
    R = np.empty_like(P)
    P[:, 0], Q[:, 0], R[:, 0] = Z11, Z12, Z22
    for m in range(1, n):
        X = np.linalg.inv(R[:, m - 1] + Z11)
        QX = Q[:, m - 1] @ X
        P[:, m] = P[:, m - 1] - QX @ np.swapaxes(Q[:, m - 1], -1, -2)
        Q[:, m] = -QX @ Z12
        R[:, m] = Z22 - Z21 @ X @ Z12
    return SuperElements(P=P, Q=Q, R=R)


def end_stiffness(Z: NDArray, n: int) -> NDArray:
    """(B, 2d, 2d) end-to-end dynamic stiffness of n identical elements (no history kept)."""
    d = Z.shape[-1] // 2
    Z11, Z12, Z21, Z22 = Z[:, :d, :d], Z[:, :d, d:], Z[:, d:, :d], Z[:, d:, d:]
    P, Q, R = Z11.copy(), Z12.copy(), Z22.copy()
    for _ in range(1, n):
        X = np.linalg.inv(R + Z11)
        QX = Q @ X
        P = P - QX @ np.swapaxes(Q, -1, -2)
        Q = -QX @ Z12
        R = Z22 - Z21 @ X @ Z12
    return np.concatenate([np.concatenate([P, Q], -1),
                           np.concatenate([np.swapaxes(Q, -1, -2), R], -1)], -2)
