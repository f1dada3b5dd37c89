"""One cell of the periodic viaduct: assembly and Floquet reduction.

Cell n = pier n at x = nL plus beam n on [nL, (n+1)L] ("The model" page).
Beam nodes j = 0..n_beam at x = j L / n_beam (node 0 = A_n, node n_beam = B_n);
pier nodes m = 0..n_pier at height z = m L_d / n_pier above the base (node 0 =
base, node n_pier = P_n, the pier top, at the level of the beam axis).

Each plane has three degrees of freedom per node; which member carries which
is described once in :mod:`pviaduct_lite.model.planes` ("The model" page).

Rotations are physical (right-hand rule about the global axes), so the springs
that tie a beam rotation to a pier rotation act on the same quantity.

Springs (Table 2) act at the top of pier n and tie B_{n-1} <-> A_n (beam-beam),
B_{n-1} <-> P_n (left bearing) and A_n <-> P_n (right bearing), each dof to the
same dof ("The model" page, spring table).  In cell 0, B_{-1} is a *ghost* node; the Floquet condition
u(x - L) = e^{+ikL} u(x) (response to e^{-ikx} loading) gives u_{B_{-1}} =
e^{ikL} u_{B_0}.  With T = [I; e^{ikL} P] the reduced stiffness is

    K(k) = T^H K_ext T = s(omega) K_el + K_0 + e^{ikL} C + e^{-ikL} C^T,

where only the springs depend on k, and the Floquet-reduced dynamic stiffness
of the cell is D(omega, k) = s(omega) K_el + K_0 + e^{ikL} C + e^{-ikL} C^T
- omega^2 M, with s = E(omega)/E_ref (Brillouin 1953; Mead 1996).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..model.material import Modulus, cole_cole_modulus
from ..model.parameters import Parameters
from ..model.planes import DOF_NAMES, Member, Plane, check_plane, get_plane
from ..model.sections import Section

def springs(p: Parameters, plane: str) -> dict[str, dict[str, float]]:
    """Spring stiffnesses of Table 2 per tie and dof (the spring table of "The model").

    Returns ``{"bb": {dof: k}, "lp": {...}, "rp": {...}}``: beam-beam
    B_{n-1}-A_n, left bearing B_{n-1}-P_n, right bearing A_n-P_n.
    """
    check_plane(plane)
    return {tie: {d: getattr(p, f"k_{tie}_{d}") for d in DOF_NAMES[plane]}
            for tie in ("bb", "lp", "rp")}


@dataclass
class Cell:
    """Assembled matrices of one cell in one plane (SI units).

    Attributes
    ----------
    K_el : sparse (n, n)
        Element stiffness at the reference modulus ``E_ref`` (real).
    M : sparse (n, n)
        Consistent mass.
    K0, C : sparse (n, n)
        Spring stiffness, K_spring(k) = K0 + e^{ikL} C + e^{-ikL} C^T.
    """

    params: Parameters
    plane: str
    E_ref: float
    K_el: sp.csr_matrix
    M: sp.csr_matrix
    K0: sp.csr_matrix
    C: sp.csr_matrix
    beam_section: Section
    pier_section: Section
    modulus: Modulus = field(repr=False)

    # ---------------------------------------------------------- numbering
    @property
    def spec(self) -> Plane:
        """The plane's dofs and members (:mod:`pviaduct_lite.model.planes`)."""
        return get_plane(self.plane)

    @property
    def n_beam(self) -> int:
        return self.params.n_beam

    @property
    def n_pier(self) -> int:
        return self.params.n_pier

    @property
    def ndof(self) -> int:
        return 3 * (self.n_beam + 1 + self.n_pier + 1)

    def beam_dof(self, node: int | NDArray, name: str) -> NDArray:
        """Index of dof ``name`` at beam node(s) ``node``."""
        return 3 * np.asarray(node) + DOF_NAMES[self.plane].index(name)

    def pier_dof(self, node: int | NDArray, name: str) -> NDArray:
        """Index of dof ``name`` at pier node(s) ``node`` (0 = base)."""
        return 3 * (self.n_beam + 1 + np.asarray(node)) + DOF_NAMES[self.plane].index(name)

    @property
    def base(self) -> NDArray:
        """The three dofs of the pier base, in DOF_NAMES order."""
        return self.pier_dof(0, DOF_NAMES[self.plane][0]) + np.arange(3)

    @property
    def free(self) -> NDArray:
        """All dofs but the pier base."""
        return np.setdiff1d(np.arange(self.ndof), self.base)

    @property
    def boundary(self) -> NDArray:
        """Dofs touched by springs: A_0 (beam node 0), B_0 (beam node n_beam), P_0."""
        first = DOF_NAMES[self.plane][0]
        return np.concatenate([self.beam_dof(0, first) + np.arange(3),
                               self.beam_dof(self.n_beam, first) + np.arange(3),
                               self.pier_dof(self.n_pier, first) + np.arange(3)])

    @property
    def interior(self) -> NDArray:
        """Dofs touched only by elements (neither springs nor the pier base)."""
        return np.setdiff1d(self.free, self.boundary)

    # ------------------------------------------------------------ matrices
    def scale(self, omega: float | NDArray) -> NDArray:
        """s(omega) = E(omega) / E_ref, the factor on K_el."""
        return np.asarray(self.modulus(omega)) / self.E_ref

    def spring_stiffness(self, k: float) -> sp.csr_matrix:
        """Floquet-reduced spring stiffness K0 + e^{ikL} C + e^{-ikL} C^T (complex;
        k may be complex, e.g. on a shifted frequency line)."""
        ph = np.exp(1j * k * self.params.L)
        return (self.K0 + ph * self.C + (1.0 / ph) * self.C.T).tocsr()

    def stiffness(self, k: float, E: float | complex | None = None) -> sp.csr_matrix:
        """Floquet-reduced stiffness K(k) with modulus E (default E_ref)."""
        s = 1.0 if E is None else E / self.E_ref
        return (s * self.K_el + self.spring_stiffness(k)).tocsr()

    def dynamic_stiffness(self, omega: float, k: float) -> sp.csr_matrix:
        """D(omega, k) = s(omega) K_el + K_spring(k) - omega^2 M (all dofs)."""
        return (self.scale(omega) * self.K_el + self.spring_stiffness(k)
                - omega**2 * self.M).tocsr()


def build_cell(p: Parameters, plane: str, modulus: Modulus | None = None,
               E_ref: float | None = None) -> Cell:
    """Assemble one cell (120 beam + 16 pier elements by default) in one plane.

    Parameters
    ----------
    p : Parameters
        Model inputs.
    plane : {'in', 'out'}
        In-plane (x-z) or out-of-plane problem.
    modulus : callable, optional
        Complex Young's modulus E(omega) in Pa; default the Cole-Cole modulus of
        ``p``.  G = E / (2 (1 + nu)) (:func:`~pviaduct_lite.model.material.shear_modulus`).
    E_ref : float, optional
        Reference modulus of ``K_el`` (default ``p.E_inf``).
    """
    pl = get_plane(plane)
    modulus = cole_cole_modulus(p) if modulus is None else modulus
    E_ref = p.E_inf if E_ref is None else float(E_ref)
    n = 3 * (p.n_beam + 1 + p.n_pier + 1)
    rows: list[NDArray] = []
    cols: list[NDArray] = []
    kv: list[NDArray] = []
    mv: list[NDArray] = []

    def add(idx: NDArray, Ke: NDArray, Me: NDArray) -> None:
        r, c = np.meshgrid(idx, idx, indexing="ij")
        rows.append(r.ravel()); cols.append(c.ravel())
        kv.append(Ke.ravel()); mv.append(Me.ravel())

    for member, first in ((pl.beam, 0), (pl.pier, 3 * (p.n_beam + 1))):
        for idx, Ke, Me in member_blocks(p, pl, member, E_ref,
                                         lambda e, first=first: first + 3 * e):
            add(idx, Ke, Me)
    r, c = np.concatenate(rows), np.concatenate(cols)
    K_el = sp.csr_matrix((np.concatenate(kv), (r, c)), shape=(n, n))
    M = sp.csr_matrix((np.concatenate(mv), (r, c)), shape=(n, n))
    names = pl.dofs

    # springs on the extended dofs: cell dofs 0..n-1 plus ghost B_{-1} at n..n+2
    A = 0
    B = 3 * p.n_beam
    P = 3 * (p.n_beam + 1 + p.n_pier)
    G = n
    ks = springs(p, plane)
    sr, sc, sv = [], [], []
    for tie, (a, b) in {"bb": (G, A), "lp": (G, P), "rp": (A, P)}.items():
        for i, d in enumerate(names):
            kk = ks[tie][d]
            ia, ib = a + i, b + i
            sr += [ia, ia, ib, ib]; sc += [ia, ib, ia, ib]; sv += [kk, -kk, -kk, kk]
    Kext = sp.csr_matrix((sv, (sr, sc)), shape=(n + 3, n + 3))
    Pm = sp.csr_matrix((np.ones(3), (np.arange(3), B + np.arange(3))), shape=(3, n))
    Kcc, Kcg, Kgg = Kext[:n, :n], Kext[:n, n:], Kext[n:, n:]
    K0 = (Kcc + Pm.T @ Kgg @ Pm).tocsr()
    C = (Kcg @ Pm).tocsr()
    return Cell(params=p, plane=plane, E_ref=E_ref, K_el=K_el, M=M, K0=K0, C=C,
                beam_section=pl.beam.section(p), pier_section=pl.pier.section(p),
                modulus=modulus)


def member_blocks(p: Parameters, pl: Plane, member: Member, E: complex, node_dof):
    """The element blocks of one member: (dof indices, K_e, M_e) per element and kind.

    ``node_dof(i)`` gives the index of the first dof of the member's node i (its
    three dofs follow in the plane's order); E is the modulus of the stiffness, Pa.
    Shared by the cell and the many-span brute-force models.
    """
    Ka, Ma, Kb, Mb = member.element_matrices(p, E)
    ia, iw, ip = pl.index(member.axial), pl.index(member.w), pl.index(member.phi)
    for e in range(member.n_elements(p)):
        a, b = node_dof(e), node_dof(e + 1)
        yield np.array([a + ia, b + ia]), Ka, Ma
        yield np.array([a + iw, a + ip, b + iw, b + ip]), Kb, Mb
