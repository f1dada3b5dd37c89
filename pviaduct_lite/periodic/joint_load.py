"""The beam's response to a load that steps at every joint (the force's jump, chapter 11).

With a contact spring the force on the viaduct jumps at every joint (the beam under
the wheel steps there).  Its periodic part is then a smooth function plus J times the
sawtooth S(tau) = 1/2 - tau / T on 0 < tau < T (jump +1 at the joint crossing), whose
Fourier coefficients are 1 / (2 pi i k) (k != 0) and 0: closed form, but decaying only
as 1/k.  This module gives the contact response to the sawtooth's moving load with all
its harmonics at once.  At a frequency omega of eq. 3 the moving load
delta(x - xi(t)) e^{i psi' t} S(t - t_0) (t_0 = -xi0 / v the crossing of the joint at
x = 0) is the distributed load

    (1/v) e^{i k_0 xi0} e^{-i k_0 x} S(x / v),   k_0 = (omega - psi') / v,

on the whole viaduct: a Floquet load of wavenumber k_0 whose profile in every cell is
the line 1/2 - x / L (x local to the cell, 0 <= x < L).  The responses to e^{-ik_0x}
(harmonic 0 of :mod:`~pviaduct_lite.periodic.receptance`) and to x e^{-ik_0x} are both
exact on the FE mesh:

* on the uniform beam chain the consistent load of x e^{-ikx} is
  b_n = e^{-ikx_n} (x_n beta + a), beta = g0_A + e g0_B, a = g1_A + e (g1_B - h g0_B),
  e = e^{ikh}, g_m = int_0^h N(s) s^m e^{-iks} ds;
* the chain operator maps e^{-ikx_n} x_n V to e^{-ikx_n} (x_n A V + i A' V),
  A' = dA/dk = i h (Z21 e - Z12 / e), so the particular solution is
  u_n = e^{-ikx_n} (x_n U + W) with A U = beta and A W = a - i A' U;
* the boundary dofs are corrected as for the harmonics (the same condensed S), with
  the residuals at A and B now computed separately (the load is not Floquet-periodic
  within the cell: it steps at the joint).

Units: loads N/m per unit amplitude, displacements m.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..model import elements
from .floquet import FloquetSolver
from .receptance import MovingLoadCell, load_moments

_GAUSS = np.polynomial.legendre.leggauss(24)

#: below this ratio abs(det A) / (abs(A00 A11) + abs(A01 A10)) the pair (omega, k_0) is
#: solved by the banded FE solve: the particular solution of x e^{-ikx} applies A^{-1}
#: twice, so its cancellation against the boundary correction loses digits as the square
#: of the inverse ratio (measured against the FE solve: 5e-4 relative at a ratio of 3e-7,
#: the weight family's lowest frequencies out of plane); at 3e-5 the loss is at most about
#: eps / 9e-10 = 2.5e-7
JOINT_TOL = 3e-5


def first_moments(k: NDArray, h: float, sign: float) -> NDArray:
    """g1(k) = int_0^h N(s)^T s e^{-iks} ds for the Hermite element: (..., 4).

    24-point Gauss-Legendre as :func:`~pviaduct_lite.periodic.receptance.load_moments`
    (the integrand is a quartic times e^{-iks}; |k h| <= 8 is checked there).
    """
    k = np.asarray(k)
    xg, wg = _GAUSS
    s = 0.5 * h * (xg + 1)
    N, _, _ = elements.hermite(s, h, sign)
    e = np.exp(-1j * k[..., None] * s)
    return 0.5 * h * np.einsum("...g,g,g,gi->...i", e, wg, s, N)


def _mul(M: NDArray, x: NDArray) -> NDArray:
    """(2, 2, B) matrices times (2, B) vectors, per frequency."""
    return np.einsum("ijb,jb->ib", M, x)


class JointLoad:
    """Contact responses to the loads e^{-ik_0x} and x e^{-ik_0x} (x local to each cell)
    on the cell of a :class:`~pviaduct_lite.periodic.receptance.MovingLoadCell`.

    The sawtooth profile 1/2 - x/L of the joint's jump is :meth:`sawtooth`.
    """

    def __init__(self, mlc: MovingLoadCell) -> None:
        self.mlc = mlc
        self._direct = None
        self._element_dofs = None

    def receptance(self, fp: dict, k0: NDArray) -> tuple[NDArray, NDArray]:
        """(h0, h1), each (B, C): the transverse displacement at the contact nodes under
        e^{-ik_0x} and under x e^{-ik_0x}, x in [0, L) in every cell, m per N/m."""
        m = self.mlc
        h, L = m.h, m.p.L
        k0 = np.asarray(k0, complex)
        Z = fp["Z"]                                                    # (4, 4, B)
        Z11, Z12, Z21, Z22 = Z[:2, :2], Z[:2, 2:], Z[2:, :2], Z[2:, 2:]
        g0 = np.moveaxis(load_moments(k0, h, m.sign), -1, 0)           # (4, B)
        g1 = np.moveaxis(first_moments(k0, h, m.sign), -1, 0)
        e = np.exp(1j * k0 * h)
        A = Z21 * e + Z11 + Z22 + Z12 / e                              # (2, 2, B)
        dA = 1j * h * (Z21 * e - Z12 / e)
        beta = g0[:2] + e * g0[2:]
        a = g1[:2] + e * (g1[2:] - h * g0[2:])
        det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
        size = np.abs(A[0, 0] * A[1, 1]) + np.abs(A[0, 1] * A[1, 0])
        bad = np.abs(det) <= JOINT_TOL * size
        det = np.where(bad, 1.0, det)

        def solve2(rhs):
            return np.stack([A[1, 1] * rhs[0] - A[0, 1] * rhs[1],
                             A[0, 0] * rhs[1] - A[1, 0] * rhs[0]]) / det

        U = solve2(beta)
        W = solve2(a - 1j * _mul(dA, U))
        eL = np.exp(-1j * k0 * L)
        ph = 1.0 / eL
        # the residual forces on the boundary dofs of both loads, one solve with the
        # cell's condensed S (the Floquet springs Ksp act on the particular solution)
        Ksp = (m.K0_bb[None] + ph[:, None, None] * m.C_bb[None]
               + eL[:, None, None] * m.C_bb.T[None])
        r = np.zeros((len(k0), 9, 2), complex)
        for i, (Ua, Ub, ra, rb) in enumerate(
                self._residuals(U, W, g0, g1, e, eL, Z11, Z12, Z21, Z22)):
            r[:, m.A_bend, i] += ra.T
            r[:, m.B_bend, i] += rb.T
            r[:, :, i] -= (np.einsum("bij,jb->bi", Ksp[:, :, m.A_bend], Ua)
                           + np.einsum("bij,jb->bi", Ksp[:, :, m.B_bend], Ub))
        S = fp["S0"] + (Ksp - m.K0_bb[None])
        wb = np.linalg.solve(S, r)[:, np.concatenate([m.A_bend, m.B_bend])]   # (B, 4, 2)
        wb0, wb1 = wb[..., 0].T, wb[..., 1].T                           # (4, B) each
        xc = m.x[m.interior]
        T0 = fp["T0"]
        ex = np.exp(-1j * np.outer(k0, xc))                            # (B, C-1)
        h0 = np.empty((len(k0), len(m.contacts)), complex)
        h1 = np.empty_like(h0)
        h0[:, 0] = U[0] + wb0[0]
        h1[:, 0] = W[0] + wb1[0]
        h0[:, m.interior] = ex * U[0][:, None] + np.einsum("ecb,eb->bc", T0, wb0)
        h1[:, m.interior] = (ex * (xc[None, :] * U[0][:, None] + W[0][:, None])
                             + np.einsum("ecb,eb->bc", T0, wb1))
        if m.with_end:
            h0[:, -1] = eL * U[0] + wb0[2]
            h1[:, -1] = eL * (L * U[0] + W[0]) + wb1[2]
        for b in np.nonzero(bad)[0]:
            h0[b], h1[b] = self.direct(fp["omega"][b], k0[b])
        return h0, h1

    def _residuals(self, U, W, g0, g1, e, eL, Z11, Z12, Z21, Z22):
        """Per load (e^{-ikx}, then x e^{-ikx}): the particular solution at the end dofs
        A (x = 0) and B (x = L) and the residual forces of the cell's elements there."""
        h, L = self.mlc.h, self.mlc.p.L
        mul = _mul
        # e^{-ikx}: u_n = e^{-ikx_n} U
        ra = g0[:2] - mul(Z11, U) - mul(Z12, U / e)
        rb = eL * (e * g0[2:] - mul(Z21, e * U) - mul(Z22, U))
        yield U, eL * U, ra, rb
        # x e^{-ikx}: u_n = e^{-ikx_n} (x_n U + W); node 1 at x = h, node n-1 at L - h
        ra = g1[:2] - mul(Z11, W) - mul(Z12, (h * U + W) / e)
        rb = eL * (e * ((L - h) * g0[2:] + g1[2:]) - mul(Z21, e * ((L - h) * U + W))
                   - mul(Z22, L * U + W))
        yield W, eL * (L * U + W), ra, rb

    def sawtooth(self, fp: dict, k0: NDArray) -> NDArray:
        """(B, C): the contact nodes' displacement under e^{-ik_0x} (1/2 - x/L)."""
        h0, h1 = self.receptance(fp, k0)
        return 0.5 * h0 - h1 / self.mlc.p.L

    # ------------------------------------------------------------ reference
    def load_vector(self, k: complex, power: int | None = None) -> NDArray:
        """Consistent nodal load of x^power e^{-ikx} (x local to the cell, power 0 or 1);
        power None: both, as the columns of an (ndof, 2) array."""
        m, c = self.mlc, self.mlc.cell
        if self._element_dofs is None:
            w, phi = c.spec.beam.w, c.spec.beam.phi
            el = np.arange(m.p.n_beam)
            self._element_dofs = np.stack([c.beam_dof(el, w), c.beam_dof(el, phi),
                                           c.beam_dof(el + 1, w), c.beam_dof(el + 1, phi)],
                                          axis=1)                           # (E, 4)
        kk = np.array([k])
        g0 = load_moments(kk, m.h, m.sign)[0]
        g1 = first_moments(kk, m.h, m.sign)[0]
        x0 = np.arange(m.p.n_beam) * m.h
        ph = np.exp(-1j * k * x0)[:, None]
        f = np.zeros((c.ndof, 2), complex)
        np.add.at(f[:, 0], self._element_dofs, ph * g0[None, :])
        np.add.at(f[:, 1], self._element_dofs, ph * (x0[:, None] * g0[None, :] + g1[None, :]))
        return f if power is None else f[:, power]

    def direct(self, omega: complex, k: complex) -> tuple[NDArray, NDArray]:
        """(h0, h1) at the contact nodes by the banded FE solve (one factorization)."""
        if self._direct is None:
            self._direct = FloquetSolver(self.mlc.cell)
        c = self.mlc.cell
        dofs = c.beam_dof(self.mlc.contacts, c.spec.transverse)
        u = self._direct.solve(omega, k, self.load_vector(k))[dofs]
        return u[:, 0], u[:, 1]
