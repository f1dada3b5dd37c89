"""The two planes of the viaduct problem and what each member carries in them (chapter 3).

The viaduct's motion splits into two uncoupled problems ("The model" page):

========  ======================  ==========================================
plane     nodal dofs              members
========  ======================  ==========================================
``in``    u_x, u_z, theta_y       beam: bar u_x, bending u_z-theta_y;
                                  pier: bar u_z, bending u_x-theta_y
``out``   u_y, theta_x, theta_z   beam: torsion theta_x, bending u_y-theta_z;
                                  pier: torsion theta_z, bending u_y-theta_x
========  ======================  ==========================================

Rotations are physical (right-hand rule about the global axes); the bending
element works with phi = sign * dw/ds, the sign fixed by the member's
orientation (beam along +x, pier along +z).  This module is the one place where
a member's recipe (dof names, axial kind, bending inertia, sign, element
matrices) is written: the cell, the many-span brute-force models and the
moving-load receptance all call :meth:`Member.element_matrices`.
SI units: m, Pa, kg/m^3.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from numpy.typing import NDArray

from . import elements
from .material import shear_modulus
from .parameters import Parameters
from .sections import Section, beam_section, circle_section

PlaneName = Literal["in", "out"]


@dataclass(frozen=True)
class Member:
    """One member (beam or pier) in one plane.

    ``axial`` is the dof of the member's axial-type behaviour (a bar for
    ``axial_kind = 'bar'``, Saint-Venant torsion for ``'torsion'``); ``w`` and
    ``phi`` are its bending displacement and physical rotation, phi = sign dw/ds.
    """

    name: str
    plane: str
    axial: str
    axial_kind: str
    w: str
    phi: str
    sign: float

    def section(self, p: Parameters) -> Section:
        """The member's cross-section (rectangle w_b x h_b or circle R_d)."""
        return beam_section(p.w_b, p.h_b) if self.name == "beam" else circle_section(p.R_d)

    def length(self, p: Parameters) -> float:
        """Span L (beam) or pier height L_d, m."""
        return p.L if self.name == "beam" else p.L_d

    def n_elements(self, p: Parameters) -> int:
        """Elements along the member (n_beam or n_pier)."""
        return p.n_beam if self.name == "beam" else p.n_pier

    def element_length(self, p: Parameters) -> float:
        """h = length / n_elements, m."""
        return self.length(p) / self.n_elements(p)

    def bending_inertia(self, sec: Section) -> float:
        """Second moment of area of this plane's bending, m^4."""
        return sec.I_bend_in if self.plane == "in" else sec.I_bend_out

    def element_matrices(self, p: Parameters, E: complex
                         ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Element matrices (K_ax, M_ax, K_bend, M_bend) of one element at modulus E (Pa).

        Axial: bar E A or torsion G J with G = E / (2 (1 + nu)); bending E I with
        this plane's I; consistent masses rho A (rho I_p for torsion).
        """
        sec, h = self.section(p), self.element_length(p)
        if self.axial_kind == "bar":
            Ka, Ma = elements.bar(E * sec.A, p.rho * sec.A, h)
        else:
            Ka, Ma = elements.torsion(shear_modulus(E, p.nu) * sec.J, p.rho * sec.I_p, h)
        Kb, Mb = elements.bending(E * self.bending_inertia(sec), p.rho * sec.A, h, self.sign)
        return Ka, Ma, Kb, Mb


@dataclass(frozen=True)
class Plane:
    """Degrees of freedom and members of one plane."""

    name: str
    dofs: tuple[str, str, str]
    transverse: str          # displacement under the vehicle, direction of its force
    beam: Member
    pier: Member

    def index(self, dof: str) -> int:
        """Position of ``dof`` among the plane's three nodal dofs."""
        return self.dofs.index(dof)

    def member(self, name: str) -> Member:
        """'beam' or 'pier'."""
        if name not in ("beam", "pier"):
            raise ValueError(f"member = {name!r}; use 'beam' or 'pier'")
        return self.beam if name == "beam" else self.pier


PLANES: dict[str, Plane] = {
    "in": Plane("in", ("ux", "uz", "ry"), "uz",
                beam=Member("beam", "in", "ux", "bar", "uz", "ry", -1.0),
                pier=Member("pier", "in", "uz", "bar", "ux", "ry", +1.0)),
    "out": Plane("out", ("uy", "rx", "rz"), "uy",
                 beam=Member("beam", "out", "rx", "torsion", "uy", "rz", +1.0),
                 pier=Member("pier", "out", "rz", "torsion", "uy", "rx", -1.0)),
}

#: the plane's three nodal dofs, in the order of the cell's numbering
DOF_NAMES: dict[str, tuple[str, str, str]] = {k: v.dofs for k, v in PLANES.items()}
#: the displacement under the vehicle (and direction of its force) per plane
TRANSVERSE: dict[str, str] = {k: v.transverse for k, v in PLANES.items()}
#: typeset symbol and SI unit of each dof name (for printing; the names above are the keys)
DOF_SYMBOLS: dict[str, tuple[str, str]] = {
    "ux": ("u_x", "m"), "uy": ("u_y", "m"), "uz": ("u_z", "m"),
    "rx": ("theta_x", "rad"), "ry": ("theta_y", "rad"), "rz": ("theta_z", "rad"),
}
#: long names of the planes, for labels
PLANE_LABELS: dict[str, str] = {"in": "in-plane", "out": "out-of-plane"}


def get_plane(plane: str) -> Plane:
    """The :class:`Plane` named 'in' or 'out' (a clear error otherwise)."""
    if plane not in PLANES:
        raise ValueError(f"plane = {plane!r} is not allowed; use 'in' or 'out'")
    return PLANES[plane]


def check_plane(plane: str) -> str:
    """Validate a plane name ('in' or 'out') and return it."""
    return get_plane(plane).name
