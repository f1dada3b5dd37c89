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
[[P_{n-c}, Q_{n-c}], [., R_{n-c}]].  Arrays are component-first, (d, d, B) with the
B frequencies last, and the 1x1 and 2x2 block algebra is written out.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


# --- small-matrix algebra with the matrix indices first: (d, d, B) -------------------
# numpy's batched linalg calls LAPACK once per 2x2 matrix; writing the 2x2 (and 1x1)
# algebra out on whole frequency arrays is ~10x faster and exact.

def _mul(A: NDArray, B: NDArray) -> NDArray:
    """Product of (d, d, ...) by (d, d, ...) matrices, d = 1 or 2 written out."""
    d = A.shape[0]
    if d == 1:
        return A * B
    if d == 2:
        out = np.empty(np.broadcast_shapes(A.shape, B.shape), np.result_type(A, B))
        for i in range(2):
            for j in range(2):
                np.multiply(A[i, 0], B[0, j], out=out[i, j])
                out[i, j] += A[i, 1] * B[1, j]
        return out
    return np.einsum("ik...,kj...->ij...", A, B)


def _inv(A: NDArray) -> NDArray:
    if A.shape[0] == 1:
        return 1.0 / A
    if A.shape[0] != 2:
        raise ValueError("only 1x1 and 2x2 blocks")
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    out = np.empty_like(A, dtype=np.result_type(A, det))
    np.divide(A[1, 1], det, out=out[0, 0])
    np.divide(A[0, 0], det, out=out[1, 1])
    np.divide(-A[0, 1], det, out=out[0, 1])
    np.divide(-A[1, 0], det, out=out[1, 0])
    return out


def _T(A: NDArray) -> NDArray:
    return np.swapaxes(A, 0, 1)


def _blocks(Zc: NDArray):
    d = Zc.shape[0] // 2
    return Zc[:d, :d], Zc[:d, d:], Zc[d:, :d], Zc[d:, d:]


def _add_element(P: NDArray, Q: NDArray, R: NDArray, Zc: NDArray):
    """Super-element of m elements plus one element on the right (module docstring)."""
    Z11, Z12, Z21, Z22 = _blocks(Zc)
    X = _inv(R + Z11)
    QX = _mul(Q, X)
    return P - _mul(QX, _T(Q)), -_mul(QX, Z12), Z22 - _mul(_mul(Z21, X), Z12)


def _full(P: NDArray, Q: NDArray, R: NDArray) -> NDArray:
    return np.concatenate([np.concatenate([P, Q], 1), np.concatenate([_T(Q), R], 1)], 0)


def sweep_every(Zc: NDArray, n: int, every: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Super-elements of m = every, 2 every, ..., n elements, component-first (d, d, B).

    Returns P, Q, R of shape (n // every, d, d, B) (index i <-> m = every (i + 1))
    and the full (2d, 2d, B) end stiffness of n elements.  Zc: element (2d, 2d, B).
    """
    if n % every:
        raise ValueError(f"every = {every} must divide n = {n}")
    P, Q, R = _blocks(Zc)[0], _blocks(Zc)[1], _blocks(Zc)[3]
    Ps = np.empty((n // every,) + P.shape, complex)
    Qs, Rs = np.empty_like(Ps), np.empty_like(Ps)
    if every == 1:
        Ps[0], Qs[0], Rs[0] = P, Q, R
    for m in range(2, n + 1):                 # m elements after this step
        P, Q, R = _add_element(P, Q, R, Zc)
        if m % every == 0:
            Ps[m // every - 1], Qs[m // every - 1], Rs[m // every - 1] = P, Q, R
    return Ps, Qs, Rs, _full(P, Q, R)


def end_stiffness_c(Zc: NDArray, n: int) -> NDArray:
    """(2d, 2d, B) end stiffness of n identical elements, component-first: by repeated
    doubling (a chain of 2m elements is two chains of m), log2(n) steps."""
    if n < 1:
        raise ValueError(f"n = {n} must be >= 1")
    out = None                                # the chain of the bits of n so far
    power = Zc                                # the chain of 2^b elements
    while True:
        if n & 1:
            out = power if out is None else _join(out, power)
        n >>= 1
        if not n:
            return out
        power = _join(power, power)


def _join(left: NDArray, right: NDArray) -> NDArray:
    """The chain ``left`` followed by the chain ``right`` (both full (2d, 2d, B))."""
    P, Q, _, R = _blocks(left)
    return _full(*_add_element(P, Q, R, right))
