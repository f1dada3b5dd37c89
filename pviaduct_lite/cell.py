"""One cell of the periodic viaduct: assembly and Floquet reduction.

Cell n = pier n at x = nL plus beam n on [nL, (n+1)L] (MODEL.md "Conventions").
Beam nodes j = 0..n_beam at x = j L / n_beam (node 0 = A_n, node n_beam = B_n);
pier nodes m = 0..n_pier at height z = m L_d / n_pier above the base (node 0 =
base, node n_pier = P_n, the pier top, at the level of the beam axis).

Each plane has three degrees of freedom per node (MODEL.md "Members"):

========  ====================  =====================================
plane     nodal dofs            members
========  ====================  =====================================
``in``    u_x, u_z, theta_y     beam: bar u_x, bending u_z-theta_y;
                                pier: bar u_z, bending u_x-theta_y
``out``   u_y, theta_x, theta_z beam: torsion theta_x, bending u_y-theta_z;
                                pier: torsion theta_z, bending u_y-theta_x
========  ====================  =====================================

Rotations are physical (right-hand rule about the global axes), so the springs
that tie a beam rotation to a pier rotation act on the same quantity.

Springs (Table 2) act at the top of pier n and tie B_{n-1} <-> A_n (beam-beam),
B_{n-1} <-> P_n (left bearing) and A_n <-> P_n (right bearing), each dof to the
same dof.  In cell 0, B_{-1} is a *ghost* node; the Floquet condition
u(x - L) = e^{+ikL} u(x) (response to e^{-ikx} loading) gives u_{B_{-1}} =
e^{ikL} u_{B_0}.  With T = [I; e^{ikL} P] the reduced stiffness is

    K(k) = T^H K_ext T = s(omega) K_el + K_0 + e^{ikL} C + e^{-ikL} C^T,

where only the springs depend on k, and the Floquet-reduced dynamic stiffness
of the cell is D(omega, k) = s(omega) K_el + K_0 + e^{ikL} C + e^{-ikL} C^T
- omega^2 M, with s = E(omega)/E_ref (Brillouin 1953; Mead 1996).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from . import elements
from .material import Modulus, cole_cole_modulus
from .parameters import Parameters
from .sections import Section, beam_section, circle_section

Plane = Literal["in", "out"]
PLANES: tuple[str, str] = ("in", "out")
DOF_NAMES: dict[str, tuple[str, str, str]] = {
    "in": ("ux", "uz", "ry"),
    "out": ("uy", "rx", "rz"),
}
# transverse displacement under the vehicle and the direction of its force
TRANSVERSE: dict[str, str] = {"in": "uz", "out": "uy"}

# (axial-type dof, bending w, bending phi, sign of phi = sign * dw/ds, kind of axial)
_BEAM = {"in": ("ux", "uz", "ry", -1.0, "bar"), "out": ("rx", "uy", "rz", +1.0, "torsion")}
_PIER = {"in": ("uz", "ux", "ry", +1.0, "bar"), "out": ("rz", "uy", "rx", -1.0, "torsion")}


def check_plane(plane: str) -> str:
    """Validate a plane name ('in' or 'out')."""
    if plane not in PLANES:
        raise ValueError(f"plane = {plane!r} is not allowed; use 'in' or 'out'")
    return plane


def springs(p: Parameters, plane: str) -> dict[str, dict[str, float]]:
    """Spring stiffnesses of Table 2 per tie and dof (MODEL.md's mapping).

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
        ``p``.  G = E / (2 (1 + nu)).
    E_ref : float, optional
        Reference modulus of ``K_el`` (default ``p.E_inf``).
    """
    check_plane(plane)
    modulus = cole_cole_modulus(p) if modulus is None else modulus
    E_ref = p.E_inf if E_ref is None else float(E_ref)
    G_ref = E_ref / (2.0 * (1.0 + p.nu))
    bs, ps = beam_section(p.w_b, p.h_b), circle_section(p.R_d)
    n = 3 * (p.n_beam + 1 + p.n_pier + 1)
    rows: list[NDArray] = []
    cols: list[NDArray] = []
    kv: list[NDArray] = []
    mv: list[NDArray] = []
    names = DOF_NAMES[plane]

    def add(idx: NDArray, Ke: NDArray, Me: NDArray) -> None:
        r, c = np.meshgrid(idx, idx, indexing="ij")
        rows.append(r.ravel()); cols.append(c.ravel())
        kv.append(Ke.ravel()); mv.append(Me.ravel())

    def member(first_node_dof: int, n_el: int, length: float, sec: Section,
               spec: tuple[str, str, str, float, str], bend_I: float) -> None:
        ax, w, phi, sign, kind = spec
        h = length / n_el
        if kind == "bar":
            Ka, Ma = elements.bar(E_ref * sec.A, p.rho * sec.A, h)
        else:
            Ka, Ma = elements.torsion(G_ref * sec.J, p.rho * sec.I_p, h)
        Kb, Mb = elements.bending(E_ref * bend_I, p.rho * sec.A, h, sign)
        ia, iw, ip = names.index(ax), names.index(w), names.index(phi)
        for e in range(n_el):
            n0 = first_node_dof + 3 * e
            n1 = n0 + 3
            add(np.array([n0 + ia, n1 + ia]), Ka, Ma)
            add(np.array([n0 + iw, n0 + ip, n1 + iw, n1 + ip]), Kb, Mb)

    beam_I = bs.I_bend_in if plane == "in" else bs.I_bend_out
    pier_I = ps.I_bend_in if plane == "in" else ps.I_bend_out
    member(0, p.n_beam, p.L, bs, _BEAM[plane], beam_I)
    member(3 * (p.n_beam + 1), p.n_pier, p.L_d, ps, _PIER[plane], pier_I)
    r, c = np.concatenate(rows), np.concatenate(cols)
    K_el = sp.csr_matrix((np.concatenate(kv), (r, c)), shape=(n, n))
    M = sp.csr_matrix((np.concatenate(mv), (r, c)), shape=(n, n))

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
                beam_section=bs, pier_section=ps, modulus=modulus)
