"""Receptance of the cell's beam to distributed harmonic loads e^{i(omega t - k x)} (chapter 5).

This is h(x, k, omega) of eq. 3 at the contact nodes, for many frequencies and
many wavenumbers k_j = k_0 - 2 pi j / L at once (all j share e^{-ik_jL} =
e^{-ik_0L}, hence one Floquet matrix).  It is an exact reorganisation of the
FE solve of :mod:`pviaduct_lite.periodic.floquet` (tested against it):

1. *Particular solution.*  On the uniform beam mesh every interior node of the
   bending chain obeys Z21 u_{n-1} + (Z22 + Z11) u_n + Z12 u_{n+1} = b_n, and
   the consistent load of e^{-ikx} is b_n = e^{-ikx_n} beta(k).  So
   u_n = e^{-ikx_n} U with A(k) U = beta(k),
   A = Z21 e^{ikh} + Z11 + Z22 + Z12 e^{-ikh}: the response of the infinite
   uniform FE beam, one 2x2 solve per (omega, k).
2. *Boundary correction.*  The particular solution violates only the equations
   of the 9 boundary dofs (beam ends A, B and pier top P, where the springs and
   the Floquet phase act).  The correction w solves D w = r with r on those dofs
   only: w_b = S^{-1} r_b with S the exact condensation of the cell onto them
   (uniform chains condensed by :mod:`pviaduct_lite.periodic.chains`), and inside the beam
   w_c = T_c [w_A; w_B].
3. *Output.*  u(x_c) = e^{-ik x_c} U + T_c w_b.

Units: loads are N/m per unit amplitude, displacements m (or rad).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from . import chains
from ..model import elements
from .cell import Cell
from .floquet import FloquetSolver

_GAUSS = np.polynomial.legendre.leggauss(24)


def load_moments(k: NDArray, h: float, sign: float) -> NDArray:
    """g(k) = int_0^h N(s)^T e^{-iks} ds for the Hermite element: (..., 4).

    24-point Gauss-Legendre: exact to round-off for |k h| < 8 (the integrand is a
    cubic times e^{-iks}); callers keep |k h| below that.
    """
    k = np.asarray(k)
    if np.any(np.abs(k) * h > 8):
        raise ValueError(f"|k h| = {np.abs(k).max() * h:.3g} > 8: the load wavelength is "
                         "shorter than the beam elements resolve")
    xg, wg = _GAUSS
    s = 0.5 * h * (xg + 1)
    N, _, _ = elements.hermite(s, h, sign)              # (24, 4)
    e = np.exp(-1j * k[..., None] * s)                    # (..., 24)
    return 0.5 * h * np.einsum("...g,g,gi->...i", e, wg, N)


def load_moments_harmonics(k0: NDArray, j: NDArray, L: float, h: float, sign: float) -> NDArray:
    """:func:`load_moments` for k_j = k0 - 2 pi j / L, as (4, B, J) matrix products.

    e^{-i k_j s} = e^{-i k0 s} e^{2 pi i j s / L} separates, so the Gauss sum is a
    (B x 24) by (24 x J) product per shape function instead of B J 24 exponentials.
    """
    k0 = np.asarray(k0)
    jj = np.asarray(j)
    kmax = np.max(np.abs(k0)) + 2 * np.pi * np.max(np.abs(jj)) / L
    if kmax * h > 8:
        raise ValueError(f"|k h| up to {kmax * h:.3g} > 8: the load wavelength is shorter "
                         "than the beam elements resolve")
    xg, wg = _GAUSS
    s = 0.5 * h * (xg + 1)
    N, _, _ = elements.hermite(s, h, sign)                 # (24, 4)
    left = np.exp(-1j * np.outer(k0, s))                    # (B, 24)
    right = np.exp(2j * np.pi * np.outer(s, jj) / L)        # (24, J)
    return np.stack([(left * (0.5 * h * wg * N[:, i])) @ right for i in range(4)])


class MovingLoadCell:
    """Vectorised receptance of the cell's beam to e^{-ikx} loads (see module doc).

    Where the 2x2 particular-solution matrix A(k, omega) is singular to within
    ``singular_tol`` (|det A| < tol max|A|^2) that pair is solved by the banded
    FE solver instead, so the result is exact everywhere.

    Parameters
    ----------
    cell : Cell
        Assembled cell of one plane; its modulus gives s(omega).
    stride : int
        Contact nodes are beam nodes 0, stride, 2 stride, ... < n_beam.
    with_end : bool
        Also the beam's last node (x = L, the left side B_0 of the next joint), so that
        a quantity along the path is known at both ends of the span.
    """

    singular_tol = 1e-10

    def __init__(self, cell: Cell, stride: int = 2, with_end: bool = False) -> None:
        p = cell.params
        if stride < 1 or p.n_beam % stride:
            raise ValueError(f"stride = {stride} must divide n_beam = {p.n_beam}")
        self.cell, self.p, self.stride = cell, p, stride
        pl = cell.spec
        beam, pier = pl.beam, pl.pier
        self.h = beam.element_length(p)
        self.sign = beam.sign
        self.Ka, self.Ma, self.Kb, self.Mb = beam.element_matrices(p, cell.E_ref)
        self.Kpa, self.Mpa, self.Kpb, self.Mpb = pier.element_matrices(p, cell.E_ref)
        # positions in the 9 boundary dofs [A(3), B(3), P(3)] (the plane's dof order)
        self.A_bend = np.array([pl.index(beam.w), pl.index(beam.phi)])
        self.B_bend = 3 + self.A_bend
        self.A_ax, self.B_ax = pl.index(beam.axial), 3 + pl.index(beam.axial)
        self.P_bend = 6 + np.array([pl.index(pier.w), pl.index(pier.phi)])
        self.P_ax = 6 + pl.index(pier.axial)
        b = cell.boundary
        self.K0_bb = cell.K0[b][:, b].toarray()
        self.C_bb = cell.C[b][:, b].toarray()
        # the right-hand side's columns of U at A and e^{-ik0L} U at B (:meth:`_solve`):
        # -(Ksp[:, A] + e^{-ik0L} Ksp[:, B]), Ksp = K0 + e^{ik0L} C + e^{-ik0L} C^T, as
        # the constant parts of 1, e^{ik0L}, e^{-ik0L}, e^{-2ik0L}
        K0, C = self.K0_bb, self.C_bb
        A, B = self.A_bend, self.B_bend
        self._u_columns = (K0[:, A] + C[:, B], C[:, A], C.T[:, A] + K0[:, B], C.T[:, B])
        self._c_nonzero = np.nonzero(C)
        self.with_end = bool(with_end)
        # beam nodes under the vehicle: node 0, the interior ones, and (with_end) node n_beam
        self.contacts = np.arange(0, p.n_beam + (1 if with_end else 0), stride)
        self.interior = slice(1, len(self.contacts) - (1 if with_end else 0))
        self.x = self.contacts * self.h
        self._direct_solver = None
        #: frequency parts kept (most recent first) for a later call on the same
        #: frequencies (:meth:`frequency_part`); 0 keeps none
        self.keep_parts = 0
        self._parts: list[tuple[tuple, dict]] = []

    # ---------------------------------------------------------------- parts
    def frequency_part(self, omega: NDArray) -> dict:
        """Everything that depends on omega only (not on k), component-first arrays.

        S0 (B, 9, 9): the elements condensed onto the boundary dofs plus the cell's
        own boundary springs K0_bb (the Floquet coupling C_bb is the wavenumber's);
        T0 (4, C-1, B): the interior contacts' transverse displacement from the beam's
        end dofs [A (w, phi), B (w, phi)];
        Z (4, 4, B): the beam element's dynamic stiffness.
        """
        omega = np.atleast_1d(np.asarray(omega))
        key = (omega.shape, omega.dtype.str, hash(omega.tobytes()))
        for k, part in self._parts:
            if k == key and np.array_equal(part["omega"], omega):
                return part
        part = self._frequency_part(omega)
        if self.keep_parts:
            self._parts = [(key, part)] + self._parts[:self.keep_parts - 1]
        return part

    def _frequency_part(self, omega: NDArray) -> dict:
        s = np.asarray(self.cell.scale(omega), complex).reshape(omega.shape)
        p = self.p
        w2 = omega**2

        def Z(K, M):
            return s * K[:, :, None] - w2 * M[:, :, None]

        Zb = Z(self.Kb, self.Mb)
        Ps, Qs, Rs, Sb = chains.sweep_every(Zb, p.n_beam, self.stride)
        # stored index i <-> m = stride (i + 1) elements; contact c = stride q has a
        # left part of c elements (index q - 1) and a right part of n - c (index Q - q - 1)
        q = self.contacts[self.interior] // self.stride
        Q = p.n_beam // self.stride
        # u_c = -(R_c + P_{n-c})^{-1} (Q_c^T u_0 + Q_{n-c} u_n) (chains): only its
        # transverse row is wanted, the first row (x0, x1) of the 2 x 2 inverse
        lq, rq = q - 1, Q - q - 1
        m00 = Rs[lq, 0, 0] + Ps[rq, 0, 0]                # (C-1, B)
        m01 = Rs[lq, 0, 1] + Ps[rq, 0, 1]
        m11 = Rs[lq, 1, 1] + Ps[rq, 1, 1]
        m10 = Rs[lq, 1, 0] + Ps[rq, 1, 0]
        det = m00 * m11 - m01 * m10
        x0, x1 = m11 / det, -m01 / det
        T0 = -np.stack([x0 * Qs[lq, 0, 0] + x1 * Qs[lq, 0, 1],
                        x0 * Qs[lq, 1, 0] + x1 * Qs[lq, 1, 1],
                        x0 * Qs[rq, 0, 0] + x1 * Qs[rq, 1, 0],
                        x0 * Qs[rq, 0, 1] + x1 * Qs[rq, 1, 1]])   # (4, C-1, B)
        Sa = chains.end_stiffness_c(Z(self.Ka, self.Ma), p.n_beam)
        Spb = chains.end_stiffness_c(Z(self.Kpb, self.Mpb), p.n_pier)
        Spa = chains.end_stiffness_c(Z(self.Kpa, self.Mpa), p.n_pier)
        S = np.zeros((9, 9, len(omega)), complex)
        bend = np.concatenate([self.A_bend, self.B_bend])
        S[bend[:, None], bend[None, :]] += Sb
        axd = np.array([self.A_ax, self.B_ax])
        S[axd[:, None], axd[None, :]] += Sa
        S[self.P_bend[:, None], self.P_bend[None, :]] += Spb[2:, 2:]   # base clamped
        S[self.P_ax, self.P_ax] += Spa[1, 1]
        S0 = np.ascontiguousarray(np.moveaxis(S, -1, 0)) + self.K0_bb[None]
        return {"omega": omega, "S0": S0, "T0": T0, "Z": Zb}

    def _solve(self, fp: dict, k0: NDArray, j: NDArray):
        """Particular amplitudes U (2, B, J) and the boundary corrections wb (4, B, J)
        on the beam's end dofs [A (w, phi), B (w, phi)]."""
        h, L = self.h, self.p.L
        k0 = np.asarray(k0)
        kj = k0[:, None] - 2 * np.pi * np.asarray(j)[None, :] / L      # (B, J)
        Zb = fp["Z"][:, :, :, None]                                     # (4, 4, B, 1)
        Z11, Z12, Z21, Z22 = Zb[:2, :2], Zb[:2, 2:], Zb[2:, :2], Zb[2:, 2:]
        g = load_moments_harmonics(k0, j, L, h, self.sign)              # (4, B, J)
        # e^{i k_j h} = e^{i k0 h} e^{-2 pi i j h / L}: an outer product of exponentials
        jh = 2 * np.pi * np.asarray(j) * h / L
        e = np.outer(np.exp(1j * k0 * h), np.exp(-1j * jh))             # (B, J)
        e_inv = np.outer(np.exp(-1j * k0 * h), np.exp(1j * jh))
        A = Z21 * e + (Z11 + Z22) + Z12 * e_inv                         # (2, 2, B, J)
        beta = g[:2] + e * g[2:]
        # the infinite uniform beam has no response to e^{-ikx} where e^{-ikx} is
        # one of its free waves (exactly: k = 0 at omega = 0, a uniform static load
        # on an unsupported beam); such (omega, k) are solved directly instead
        det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
        size = np.abs(A[0, 0] * A[1, 1]) + np.abs(A[0, 1] * A[1, 0])
        bad = np.abs(det) <= self.singular_tol * size                    # (B, J)
        if bad.any():
            det = np.where(bad, 1.0, det)
        # U = A^{-1} beta, the 2x2 inverse written out
        U = np.stack([A[1, 1] * beta[0] - A[0, 1] * beta[1],
                      A[0, 0] * beta[1] - A[1, 0] * beta[0]]) / det
        U[:, bad] = 0.0
        eL = np.exp(-1j * k0 * L)                                        # (B,)
        # the residual forces on the end dofs: rA = g_A - (Z11 + Z12 e^-1) U at A and
        # e^{-ik0L} (e g_B - (Z21 e + Z22) U) at B; the two matrices sum to A and
        # A U = beta = g_A + e g_B, so the second is -e^{-ik0L} rA
        rA = g[:2] - np.stack([(Z11[0, 0] + Z12[0, 0] * e_inv) * U[0]
                               + (Z11[0, 1] + Z12[0, 1] * e_inv) * U[1],
                               (Z11[1, 0] + Z12[1, 0] * e_inv) * U[0]
                               + (Z11[1, 1] + Z12[1, 1] * e_inv) * U[1]])
        ph = 1.0 / eL                                                   # e^{ik0L}
        # the right-hand side r is [rA; rB] on the beam's end dofs minus Ksp up, up
        # nonzero on those dofs only (U at A, e^{-ik0L} U at B): r = R [rA; rB; U]
        # with R (9 x 6) per frequency, so w_b = (S^{-1} R) [rA; rB; U] costs one
        # solve with 6 right-hand sides, whatever the number of harmonics; and the
        # output needs w_b on the beam's end dofs only.  With rB = -e^{-ik0L} rA,
        # w_b = (X_A - e^{-ik0L} X_B) rA + X_U U, two products of width 2
        # Ksp = K0 + e^{ik0L} C + e^{-ik0L} C^T: the columns of U at A and of
        # e^{-ik0L} U at B are constant 9 x 2 matrices times 1, e^{ik0L}, e^{-ik0L}
        # and e^{-2ik0L}; S adds the coupling on C's nonzero entries only
        R = np.zeros((len(k0), 9, 6), complex)
        R[:, self.A_bend, [0, 1]] = 1.0
        R[:, self.B_bend, [2, 3]] = 1.0
        K1, KC, KE, KE2 = self._u_columns
        R[:, :, 4:] = -(K1 + ph[:, None, None] * KC + eL[:, None, None] * KE
                        + (eL * eL)[:, None, None] * KE2)
        S = fp["S0"].copy()                                              # (B, 9, 9)
        r_nz, c_nz = self._c_nonzero
        cv = self.C_bb[r_nz, c_nz]
        S[:, r_nz, c_nz] += ph[:, None] * cv
        S[:, c_nz, r_nz] += eL[:, None] * cv
        X = np.linalg.solve(S, R)[:, np.concatenate([self.A_bend, self.B_bend])]
        Xr = np.moveaxis(X[:, :, :2] - eL[:, None, None] * X[:, :, 2:4], 0, -1)
        Xu = np.moveaxis(X[:, :, 4:], 0, -1)                             # (4, 2, B)
        wb = np.empty((4,) + U.shape[1:], complex)                       # (4, B, J)
        for d in range(4):
            np.multiply(Xr[d, 0][:, None], rA[0], out=wb[d])
            wb[d] += Xr[d, 1][:, None] * rA[1]
            wb[d] += Xu[d, 0][:, None] * U[0]
            wb[d] += Xu[d, 1][:, None] * U[1]
        wb[:, bad] = 0.0
        return kj, U, wb, bad

    def direct(self, omega: float, k: float) -> NDArray:
        """Transverse displacement at the contact nodes by the banded FE solve (reference)."""
        if self._direct_solver is None:
            self._direct_solver = FloquetSolver(self.cell)
        u = self._direct_solver.solve(omega, k, self.load_vector(k))
        return u[self.cell.beam_dof(self.contacts, self.cell.spec.transverse)]

    def receptance(self, fp: dict, k0: NDArray, j: NDArray) -> NDArray:
        """Transverse displacement at the contact nodes under e^{-ik_jx}, k_j = k0 - 2 pi j/L.

        Parameters
        ----------
        fp : dict
            :meth:`frequency_part` of the frequencies (length B).
        k0 : array (B,)
            Wavenumber of harmonic 0 at each frequency, rad/m.
        j : array (J,)
            Harmonic indices.

        Returns
        -------
        array (B, C, J)
            h(x_c, k_j, omega) at the contact nodes x_c (m per N/m of load).
        """
        kj, U, wb, bad = self._solve(fp, k0, j)
        T0 = fp["T0"]                                                 # (4, C-1, B)
        out = np.empty((kj.shape[0], len(self.contacts), kj.shape[1]), complex)
        out[:, 0] = U[0] + wb[0]
        xc = self.x[self.interior]
        out[:, self.interior] = (np.exp(-1j * kj[:, None, :] * xc[None, :, None])
                                 * U[0][:, None, :] + np.einsum("ecb,ebj->bcj", T0, wb))
        if self.with_end:          # e^{-i k_j L} = e^{-i k_0 L}: every harmonic alike
            out[:, -1] = np.exp(-1j * np.asarray(k0) * self.p.L)[:, None] * U[0] \
                + wb[2]
        for b, i in zip(*np.nonzero(bad)):
            out[b, :, i] = self.direct(fp["omega"][b], kj[b, i])
        return out

    def accumulate(self, fp: dict, k0: NDArray, j: NDArray, weights: NDArray | list[NDArray],
                   load_phase: NDArray | None = None) -> NDArray | list[NDArray]:
        """sum_b weights[b, c] load_phase[b, j] h(x_c, k_j(b), omega_b): (C, J).

        The frequency integral of eq. 3 at the contact nodes without forming the
        (B, C, J) array: every term is a (C x B) by (B x J) matrix product.  A list
        of weight arrays (e.g. the displacement's and the acceleration's) shares one
        solve and returns one (C, J) array per weight array.
        """
        kj, U, wb, bad = self._solve(fp, k0, j)
        if load_phase is not None:
            U = U * load_phase
            wb = wb * load_phase
        many = isinstance(weights, (list, tuple))
        out = [self._weighted(fp, k0, j, kj, U, wb, bad, np.asarray(W), load_phase)
               for W in (weights if many else [weights])]
        return out if many else out[0]

    def _weighted(self, fp, k0, j, kj, U, wb, bad, W, load_phase):
        """One weighted sum of :meth:`accumulate` (W of shape (B, C))."""
        L = self.p.L
        xc = self.x
        jj = np.asarray(j)
        E0 = np.exp(-1j * np.asarray(k0)[:, None] * xc[None, :])      # (B, C)
        out = ((W * E0).T @ U[0]) * np.exp(2j * np.pi * jj[None, :] * xc[:, None] / L)
        out[0] += W[:, 0] @ wb[0]
        if self.with_end:
            out[-1] += W[:, -1] @ wb[2]
        T0 = fp["T0"]                                                 # (4, C-1, B)
        inner = self.interior
        Wt = np.ascontiguousarray(W[:, inner].T)                        # (C-1, B)
        for e in range(4):
            out[inner] += (Wt * T0[e]) @ wb[e]
        for b, i in zip(*np.nonzero(bad)):
            lp = 1.0 if load_phase is None else load_phase[b, i]
            out[:, i] += W[b] * lp * self.direct(fp["omega"][b], kj[b, i])
        return out

    # ------------------------------------------------------------ reference
    def load_vector(self, k: float) -> NDArray:
        """Consistent nodal load of e^{-ikx} on the beam (all cell dofs), for checks."""
        c = self.cell
        w, phi = c.spec.beam.w, c.spec.beam.phi
        f = np.zeros(c.ndof, complex)
        g = load_moments(np.array([k]), self.h, self.sign)[0]
        for e in range(self.p.n_beam):
            ph = np.exp(-1j * k * e * self.h)
            idx = [c.beam_dof(e, w), c.beam_dof(e, phi), c.beam_dof(e + 1, w), c.beam_dof(e + 1, phi)]
            f[idx] += ph * g
        return f
