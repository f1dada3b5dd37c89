"""Brute-force models of many spans assembled without the Floquet transform.

Independent checks of :mod:`pviaduct_lite.periodic.cell` and :mod:`pviaduct_lite.periodic.floquet`
(chapters 3 and 4):
these functions number every node of every span globally and add each spring
of Table 2 between its own two nodes, so the Floquet reduction (ghost node,
phase e^{ikL}) is not used anywhere.  Only the element blocks of the members
(:func:`~pviaduct_lite.periodic.cell.member_blocks`) and the spring table are shared.

* :func:`ring_eigenfrequencies`: N spans closed into a ring (B_{N-1} tied to
  A_0 and P_0), real modulus.  Its eigenfrequencies are the Floquet bands at
  k = 2 pi m/(N L), m = 0..N-1 (Bloch's theorem on a finite periodic ring).
* :func:`finite_viaduct_seismic`: N_s spans in a row, pier bases phased
  e^{-i k_s n L}, complex modulus; its middle span approaches the cell's
  Floquet response as N_s grows (the end disturbances decay).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ..periodic.cell import member_blocks, springs
from ..model.eigen import lowest_frequencies
from ..model.material import Modulus, cole_cole_modulus
from ..model.parameters import Parameters
from ..model.planes import check_plane, get_plane
from ..periodic.rayleigh import SeismicTrace, seismic_trace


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


@dataclass
class SpanChain:
    """Matrices of many spans numbered globally (SI units).

    ``K_el`` holds the elements at the modulus E of the assembly, ``K_s`` the springs of
    Table 2 (real, lossless), ``M`` the consistent mass; ``bases`` are the pier-base dofs
    (three per pier, in the plane's order) and ``piers`` the pier indices, pier n at x = nL.
    """

    K_el: sp.csr_matrix
    K_s: sp.csr_matrix
    M: sp.csr_matrix
    net: _Chain
    bases: NDArray
    piers: list[int]

    @property
    def K(self) -> sp.csr_matrix:
        """Elements plus springs."""
        return (self.K_el + self.K_s).tocsr()

    @property
    def free(self) -> NDArray:
        """All dofs but the pier bases."""
        return np.setdiff1d(np.arange(self.net.n), self.bases)


def assemble_spans(p: Parameters, plane: str, n_spans: int, ring: bool, E: complex,
                   extra_pier: bool = False, abutments: bool = False) -> SpanChain:
    """Assemble ``n_spans`` spans, each spring of Table 2 added between its own two nodes.

    ``ring`` closes the chain (B_{N-1} tied to A_0 and P_0); ``extra_pier`` adds pier N
    under the free end B_{N-1} of an open chain (a finite viaduct on N + 1 piers).
    ``abutments`` (open chain with the extra pier only) seats the two end beams on
    rigid abutments: A_0 and B_{N-1} are tied by their bearing springs to the ground
    (the base node of pier 0 and of pier N) instead of to a pier top; the two end
    piers then stand free, tied to nothing but the ground.
    """
    if abutments and (ring or not extra_pier):
        raise ValueError("abutments need an open chain with its extra pier "
                         "(ring=False, extra_pier=True)")
    pl = get_plane(plane)
    net = _Chain(p, n_spans, extra_pier)
    r_, c_, k_, m_ = [], [], [], []
    sr, sc, sv = [], [], []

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
            sr.extend([a + i, a + i, b + i, b + i]); sc.extend([a + i, b + i, a + i, b + i])
            sv.extend([kk, -kk, -kk, kk])

    ends = (0, n_spans) if abutments else ()
    for n in piers:
        P = net.pier(n, 0 if n in ends else p.n_pier)    # an abutment: the ground
        left = n - 1 if n > 0 else (n_spans - 1 if ring else None)
        if left is not None:
            Bl = net.beam(left, p.n_beam)
            tie(Bl, P, ks["lp"])
            if n < n_spans:
                tie(Bl, net.beam(n, 0), ks["bb"])
        if n < n_spans:
            tie(net.beam(n, 0), P, ks["rp"])
    r, c = np.concatenate(r_), np.concatenate(c_)
    dtype = complex if np.iscomplexobj(E) else float
    K_el = sp.csr_matrix((np.concatenate(k_).astype(dtype), (r, c)), shape=(net.n, net.n))
    K_s = sp.csr_matrix((np.asarray(sv, float), (sr, sc)), shape=(net.n, net.n))
    M = sp.csr_matrix((np.concatenate(m_), (r, c)), shape=(net.n, net.n))
    bases = np.concatenate([net.pier(n, 0) + np.arange(3) for n in piers])
    return SpanChain(K_el=K_el, K_s=K_s, M=M, net=net, bases=bases, piers=piers)


def ring_eigenfrequencies(p: Parameters, plane: str, n_spans: int, n_modes: int,
                          E: float | None = None) -> NDArray:
    """Lowest ``n_modes`` eigenfrequencies (Hz) of a closed ring of ``n_spans`` spans,
    fixed pier bases, real modulus E (default E_inf); dense generalized eigh."""
    check_plane(plane)
    if n_spans < 1:
        raise ValueError("n_spans must be >= 1")
    E = p.E_inf if E is None else E
    ch = assemble_spans(p, plane, n_spans, ring=True, E=float(E))
    free = ch.free
    Kf = ch.K[free][:, free].real.tocsc()
    Mf = ch.M[free][:, free].tocsc()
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
    ch = assemble_spans(p, plane, n_spans, ring=False, E=E, extra_pier=True)
    net, bases = ch.net, ch.bases
    D = (ch.K - w**2 * ch.M).tocsc()
    n_mid = n_spans // 2
    ug = np.concatenate([trace.base_at(plane, (n - n_mid) * p.L) for n in ch.piers])
    free = ch.free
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
    ch = assemble_spans(p, plane, n_spans, ring=True, E=E)
    net, bases = ch.net, ch.bases
    D = (ch.K - omega**2 * ch.M).tocsc()
    k = 2 * np.pi * m / (n_spans * p.L)
    ug = np.concatenate([np.asarray(u_base, complex) * np.exp(-1j * k * n * p.L) for n in ch.piers])
    free = ch.free
    u = np.zeros(net.n, complex)
    u[bases] = ug
    u[free] = spla.spsolve(D[free][:, free], -D[free][:, bases] @ ug)
    return u[: net.per]
