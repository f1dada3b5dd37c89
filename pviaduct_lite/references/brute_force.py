"""Brute-force models of many spans assembled without the Floquet transform.

Independent checks of :mod:`pviaduct_lite.cell` and :mod:`pviaduct_lite.floquet`
(chapters 3 and 4):
these functions number every node of every span globally and add each spring
of Table 2 between its own two nodes, so the Floquet reduction (ghost node,
phase e^{ikL}) is not used anywhere.  Only the element blocks of the members
(:func:`~pviaduct_lite.cell.member_blocks`) and the spring table are shared.

* :func:`ring_eigenfrequencies`: N spans closed into a ring (B_{N-1} tied to
  A_0 and P_0), real modulus.  Its eigenfrequencies are the Floquet bands at
  k = 2 pi m/(N L), m = 0..N-1 (Bloch's theorem on a finite periodic ring).
* :func:`finite_viaduct_seismic`: N_s spans in a row, pier bases phased
  e^{-i k_s n L}, complex modulus; its middle span approaches the cell's
  Floquet response as N_s grows (the end disturbances decay).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ..cell import member_blocks, springs
from ..eigen import lowest_frequencies
from ..material import Modulus, cole_cole_modulus
from ..parameters import Parameters
from ..planes import check_plane, get_plane
from ..rayleigh import SeismicTrace, seismic_trace


class _Chain:
    """Global numbering: span n has beam nodes (n, 0..n_b) and pier nodes (n, 0..n_d)."""

    def __init__(self, p: Parameters, n_spans: int, extra_pier: bool) -> None:
        self.p, self.N = p, n_spans
        self.per = 3 * (p.n_beam + 1 + p.n_pier + 1)
        self.n = self.per * n_spans + (3 * (p.n_pier + 1) if extra_pier else 0)

    def beam(self, n: int, j: int) -> int:
        return self.per * n + 3 * j

    def pier(self, n: int, m: int) -> int:
        if n == self.N:   # the extra pier closing a finite viaduct
            return self.per * self.N + 3 * m
        return self.per * n + 3 * (self.p.n_beam + 1) + 3 * m


def _assemble(p: Parameters, plane: str, n_spans: int, ring: bool, E: complex,
              extra_pier: bool = False):
    """Global K (at modulus E) and M, spring list handled explicitly."""
    pl = get_plane(plane)
    net = _Chain(p, n_spans, extra_pier)
    r_, c_, k_, m_ = [], [], [], []

    def put(idx, Ke, Me):
        rr, cc = np.meshgrid(idx, idx, indexing="ij")
        r_.append(rr.ravel()); c_.append(cc.ravel()); k_.append(np.ravel(Ke)); m_.append(np.ravel(Me))

    piers = list(range(n_spans + (1 if extra_pier else 0)))
    for n in range(n_spans):
        for blk in member_blocks(p, pl, pl.beam, E, lambda j, n=n: net.beam(n, j)):
            put(*blk)
    for n in piers:
        for blk in member_blocks(p, pl, pl.pier, E, lambda m, n=n: net.pier(n, m)):
            put(*blk)
    ks = springs(p, plane)

    def tie(a, b, kdict):
        for i, d in enumerate(pl.dofs):
            kk = kdict[d]
            put([a + i, b + i], kk * np.array([[1.0, -1.0], [-1.0, 1.0]]), np.zeros((2, 2)))

    for n in piers:
        P = net.pier(n, p.n_pier)
        left = n - 1 if n > 0 else (n_spans - 1 if ring else None)
        if left is not None:
            Bl = net.beam(left, p.n_beam)
            tie(Bl, P, ks["lp"])
            if n < n_spans:
                tie(Bl, net.beam(n, 0), ks["bb"])
        if n < n_spans:
            tie(net.beam(n, 0), P, ks["rp"])
    r, c = np.concatenate(r_), np.concatenate(c_)
    K = sp.csr_matrix((np.concatenate(k_).astype(complex), (r, c)), shape=(net.n, net.n))
    M = sp.csr_matrix((np.concatenate(m_), (r, c)), shape=(net.n, net.n))
    bases = np.concatenate([net.pier(n, 0) + np.arange(3) for n in piers])
    return K, M, net, bases, piers


def ring_eigenfrequencies(p: Parameters, plane: str, n_spans: int, n_modes: int,
                          E: float | None = None) -> NDArray:
    """Lowest ``n_modes`` eigenfrequencies (Hz) of a closed ring of ``n_spans`` spans,
    fixed pier bases, real modulus E (default E_inf); dense generalized eigh."""
    check_plane(plane)
    if n_spans < 1:
        raise ValueError("n_spans must be >= 1")
    E = p.E_inf if E is None else E
    K, M, net, bases, _ = _assemble(p, plane, n_spans, ring=True, E=E)
    free = np.setdiff1d(np.arange(net.n), bases)
    Kf = K[free][:, free].real.tocsc()
    Mf = M[free][:, free].tocsc()
    return lowest_frequencies(Kf, Mf, n_modes)


def finite_viaduct_seismic(p: Parameters, plane: str, n_spans: int,
                           trace: SeismicTrace | None = None,
                           modulus: Modulus | None = None) -> tuple[NDArray, "_Chain", int]:
    """Response of a finite viaduct of ``n_spans`` spans (n_spans + 1 piers) to the wave.

    Pier n (n = 0..n_spans) has its base at x = nL moving as
    u_g e^{-i k_s n L}; beams are tied by the springs of Table 2; the two free
    beam ends carry only their bearing springs.  ``trace`` is the wave along the
    viaduct (default that of ``p``).  Returns the global complex amplitudes, the
    numbering, and the index n_mid of the middle span, shifted so that beam
    n_mid starts at x = 0 (its base phase is 1).
    """
    check_plane(plane)
    if n_spans < 1 or n_spans % 2 == 0:
        raise ValueError(f"n_spans = {n_spans} must be an odd integer >= 1")
    trace = seismic_trace(p) if trace is None else trace
    w = trace.omega
    modulus = cole_cole_modulus(p) if modulus is None else modulus
    E = complex(modulus(w))
    K, M, net, bases, piers = _assemble(p, plane, n_spans, ring=False, E=E, extra_pier=True)
    D = (K - w**2 * M).tocsc()
    n_mid = n_spans // 2
    ug = np.concatenate([trace.base_at(plane, (n - n_mid) * p.L) for n in piers])
    free = np.setdiff1d(np.arange(net.n), bases)
    u = np.zeros(net.n, complex)
    u[bases] = ug
    u[free] = spla.spsolve(D[free][:, free], -D[free][:, bases] @ ug)
    return u, net, n_mid


def ring_forced_response(p: Parameters, plane: str, n_spans: int, m: int, omega: float,
                         u_base: NDArray, modulus: Modulus | None = None) -> NDArray:
    """Forced response of a closed ring of ``n_spans`` spans whose pier bases move as
    u_base e^{-i k n L}, k = 2 pi m / (n_spans L), complex modulus at omega.

    On the ring this base motion is exactly Floquet-periodic, so span 0 must equal
    the Floquet cell response at the same (omega, k) for any omega, pass bands
    included.  Returns the complex amplitudes of span 0's dofs in the cell's
    numbering (beam nodes, then pier nodes).
    """
    check_plane(plane)
    modulus = cole_cole_modulus(p) if modulus is None else modulus
    E = complex(modulus(omega))
    K, M, net, bases, piers = _assemble(p, plane, n_spans, ring=True, E=E)
    D = (K - omega**2 * M).tocsc()
    k = 2 * np.pi * m / (n_spans * p.L)
    ug = np.concatenate([np.asarray(u_base, complex) * np.exp(-1j * k * n * p.L) for n in piers])
    free = np.setdiff1d(np.arange(net.n), bases)
    u = np.zeros(net.n, complex)
    u[bases] = ug
    u[free] = spla.spsolve(D[free][:, free], -D[free][:, bases] @ ug)
    return u[: net.per]
