"""The finite viaduct of the time domain: its matrices, its numbering and its contact.

This module is the *structure* and nothing that moves in time: what the integrator
(:mod:`.integrator`) steps and what the vehicles (:mod:`.vehicle`) touch.

* **Structure.**  ``n_spans`` spans on ``n_spans + 1`` piers, every node numbered
  globally and every spring of Table 2 between its own two nodes
  (:func:`~pviaduct_lite.references.brute_force.assemble_spans`); the two free beam
  ends carry only their bearing springs on the end piers, as in chapter 4's finite
  viaducts, or sit on rigid abutments that move with the ground (``ends``).  Real
  matrices; the ends may absorb (mass-proportional damping growing quadratically
  over the first and last ``absorbing_spans`` spans) so that waves leaving the
  middle do not come back.  :func:`harmonic_response` is the same finite viaduct in
  the frequency domain.
* **Band numbering.**  The assembly numbers span by span, each beam's 121 nodes and
  then its pier's, so that a pier top is ~137 nodes from the beam start it carries
  (half-bandwidth ~460 dofs).  :meth:`FiniteViaduct.band_order` renumbers the free
  dofs by reverse Cuthill-McKee: the numbering then runs along the viaduct with each
  pier's nodes interleaved with the beam nodes near it, a half-bandwidth of 9 dofs
  and a thin profile, and the effective matrix of the time step factorizes as a
  band (:mod:`.solvers`).
* **Contact.**  :meth:`FiniteViaduct.contact_vectors` gives the four beam dofs and
  Hermite weights of the transverse displacement under the vehicle (the same weights
  give the consistent nodal forces), for one position or a whole crossing at once.

SI units (m, s, kg, N, rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ..model import elements
from ..model.parameters import ParameterError, Parameters
from ..model.planes import get_plane
from ..periodic.rayleigh import SeismicTrace, seismic_trace
from ..references.brute_force import SpanChain, assemble_spans


def zone_rate(x: float | NDArray, length: float, zone: float, rate: float):
    """Damping rate (1/s) at x of absorbing zones of length ``zone`` at both ends of
    0 <= x <= length: rate (d / zone)^2 at the depth d into a zone, 0 between them."""
    d = np.maximum(np.maximum(zone - np.asarray(x, float), x - (length - zone)), 0.0)
    r = rate * (d / zone) ** 2
    return float(r) if np.ndim(r) == 0 else r


@dataclass
class FiniteViaduct:
    """Real matrices of a finite viaduct for the time domain (one plane).

    ``K_inf`` are the elements at E_inf, ``K_s`` the springs, ``M`` the mass, ``C`` the
    absorbing damping of the end zones (zero elsewhere); ``chain`` the numbering.
    """

    p: Parameters
    plane: str
    n_spans: int
    chain: SpanChain
    K_inf: sp.csr_matrix
    K_s: sp.csr_matrix
    M: sp.csr_matrix
    C: sp.csr_matrix
    absorbing_spans: int
    ends: str = "piers"
    absorbing_rate: float = 0.0

    def damping_rate(self, x: float | NDArray):
        """The absorbing zones' mass-proportional damping rate at x (m), 1/s:
        rate (d / (a L))^2 at the depth d into a zone of a spans, 0 between them
        (x may be an array)."""
        if not self.absorbing_spans:
            return 0.0 if np.ndim(x) == 0 else np.zeros(np.shape(x))
        return zone_rate(x, self.length, self.absorbing_spans * self.p.L,
                         self.absorbing_rate)

    @property
    def length(self) -> float:
        """n_spans L, m: the vehicle runs on 0 <= x < length."""
        return self.n_spans * self.p.L

    def beam_dof(self, span: int, node: int, dof: str) -> int:
        """Global index of ``dof`` at beam node ``node`` of span ``span``."""
        return self.chain.net.beam(span, node) + get_plane(self.plane).index(dof)

    def contact_vectors(self, x: NDArray, side: str = "right"
                        ) -> tuple[NDArray, NDArray, NDArray]:
        """:meth:`contact_vector` at every position of the array ``x`` (m): dofs,
        weights and slope weights, each of shape (len(x), 4)."""
        p, pl = self.p, get_plane(self.plane)
        x = np.asarray(x, float)
        h = p.L / p.n_beam
        i = np.floor(x / h + 1e-9).astype(int)          # element counted from x = 0
        if side == "left":
            i = np.where((i > 0) & (np.abs(x - i * h) <= 1e-9 * h), i - 1, i)
        off = (i < 0) | (i >= self.n_spans * p.n_beam)
        if off.any():
            raise ValueError(f"x = {x[off][0]} m is not on the viaduct "
                             f"(0 <= x < {self.length} m)")
        span, e = np.divmod(i, p.n_beam)
        N, dN, _ = elements.hermite(np.clip(x - i * h, 0.0, h), h, pl.beam.sign)
        b0, b1 = self.chain.net.beam(span, e), self.chain.net.beam(span, e + 1)
        iw, ip = pl.index(pl.beam.w), pl.index(pl.beam.phi)
        return np.stack([b0 + iw, b0 + ip, b1 + iw, b1 + ip], axis=-1), N, dN

    def contact_vector(self, x: float, side: str = "right"
                       ) -> tuple[NDArray, NDArray, NDArray]:
        """The four dofs and Hermite weights of the transverse beam displacement at x (m):
        w(x) = weights . u[dofs] (the same weights give the consistent nodal forces), and
        the weights of its slope dw/dx.  A point within 1e-9 of an element length of a
        node belongs to the element that starts there (a joint is the next span's A),
        or with ``side='left'`` to the element that ends there (a joint is the B end
        of the span before)."""
        dofs, N, dN = self.contact_vectors(np.array([x], float), side)
        return dofs[0], N[0], dN[0]

    def at_joint(self, x: float | NDArray):
        """True if x (m) is an inner joint (n L, 0 < n < n_spans) to 1e-9 elements
        (x may be an array)."""
        p = self.p
        n = np.round(np.asarray(x, float) / p.L)
        out = (0 < n) & (n < self.n_spans) & (np.abs(x - n * p.L) <= 1e-9 * p.L / p.n_beam)
        return bool(out) if np.ndim(out) == 0 else out

    def band_order(self) -> NDArray:
        """The free dofs (global indices) in the banded numbering: the reverse
        Cuthill-McKee order of the free dofs' graph (an edge wherever an element or a
        spring joins two dofs), which runs along the viaduct with each pier's nodes
        interleaved with the beam nodes near it: a half-bandwidth of 9 dofs and a thin
        profile (the Cholesky factor of the step's matrix has ~4 nonzeros per column)
        whatever the number of spans."""
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        free = self.chain.free
        graph = (abs(self.K_inf) + abs(self.K_s) + abs(self.M)).tocsr()[free][:, free]
        return free[reverse_cuthill_mckee(graph.tocsr(), symmetric_mode=True)]


def finite_viaduct(p: Parameters, plane: str, n_spans: int, absorbing_spans: int = 0,
                   absorbing_rate: float = 10.0, ends: str = "piers") -> FiniteViaduct:
    """Assemble the finite viaduct of the time domain.

    Parameters
    ----------
    p : Parameters
        Inputs; the material must be a Zener solid (``alpha = 1``).
    plane : {'in', 'out'}
    n_spans : int
        Spans, on n_spans + 1 piers.
    absorbing_spans : int
        Spans at each end with mass-proportional damping c(x) = rate (d / (a L))^2,
        d the distance into the zone: waves entering the ends die there.
    absorbing_rate : float
        The largest damping rate c at the very ends, 1/s.
    ends : {'piers', 'abutments'}
        ``'piers'``: the free ends of the first and last beam sit on piers 0 and
        n_spans through their bearing springs (chapter 4's finite viaducts);
        ``'abutments'``: they sit on rigid abutments moving with the ground.
    """
    if ends not in ("piers", "abutments"):
        raise ValueError(f"ends = {ends!r}; use 'piers' or 'abutments'")
    if p.alpha != 1.0:
        raise ParameterError(
            f"alpha = {p.alpha} is outside the allowed range alpha = 1 of the time-domain "
            "solver: only the Zener solid (Cole-Cole with alpha = 1) has an exact "
            "internal-variable form")
    if n_spans < 1:
        raise ValueError(f"n_spans = {n_spans} must be >= 1")
    if not 0 <= 2 * absorbing_spans < n_spans:
        raise ValueError(f"absorbing_spans = {absorbing_spans} must be >= 0 and leave spans "
                         f"between the two zones (2 absorbing_spans < n_spans = {n_spans})")
    ch = assemble_spans(p, plane, n_spans, ring=False, E=p.E_inf, extra_pier=True,
                        abutments=ends == "abutments")
    C = sp.csr_matrix(ch.M.shape)
    if absorbing_spans:
        # the damping rate of every node from its x: beams by their node, piers by theirs
        rate = np.zeros(ch.net.n)
        zone, total, h = absorbing_spans * p.L, n_spans * p.L, p.L / p.n_beam
        for n in range(n_spans):
            for j in range(p.n_beam + 1):
                rate[ch.net.beam(n, j) + np.arange(3)] = zone_rate(
                    n * p.L + j * h, total, zone, absorbing_rate)
        for n in ch.piers:
            for m in range(p.n_pier + 1):
                rate[ch.net.pier(n, m) + np.arange(3)] = zone_rate(
                    n * p.L, total, zone, absorbing_rate)
        rate[ch.bases] = 0.0
        D = sp.diags(np.sqrt(rate))
        C = (D @ ch.M @ D).tocsr()
    return FiniteViaduct(p=p, plane=plane, n_spans=n_spans, chain=ch, K_inf=ch.K_el.tocsr(),
                         K_s=ch.K_s, M=ch.M, C=C, absorbing_spans=absorbing_spans,
                         ends=ends, absorbing_rate=absorbing_rate)


def harmonic_response(vd: FiniteViaduct, trace: SeismicTrace | None = None) -> NDArray:
    """The steady state of the same finite viaduct under the wave, in the frequency domain.

    (K_s + E(omega)/E_inf K_inf - omega^2 M + i omega C) u = 0 on the free dofs with the
    pier bases prescribed, E the Cole-Cole modulus of the parameters (the Zener solid
    at alpha = 1).  The time domain's seismic steady state must reach it to the error
    of the time step whatever the ends reflect; its middle span differs from the
    infinite viaduct by what the ends do.  Complex amplitudes of every dof (m, rad)
    for e^{i omega t}.
    """
    from ..model.material import cole_cole_modulus

    p = vd.p
    trace = seismic_trace(p) if trace is None else trace
    w = trace.omega
    ch = vd.chain
    E = complex(cole_cole_modulus(p)(w))
    D = (vd.K_s + (E / p.E_inf) * vd.K_inf - w**2 * vd.M + 1j * w * vd.C).tocsr()
    ug = trace.base_at(vd.plane, np.array(ch.piers, float) * p.L).reshape(-1)
    u = np.zeros(ch.net.n, complex)
    u[ch.bases] = ug
    f = ch.free
    u[f] = spla.spsolve(D[f][:, f].tocsc(), -(D[f][:, ch.bases] @ ug))
    return u
