"""Steady-state response of the infinite viaduct to the harmonic Rayleigh wave (eqs. 1-2).

The base of pier n moves as u_g e^{i(omega_s t - k_s n L)} (the trace of the
Rayleigh wave, :class:`~pviaduct_lite.periodic.rayleigh.SeismicTrace`), so the
response is Floquet-periodic with k = k_s: Phi^(n) = Phi e^{-i k_s n L} (eq. 2),
and one cell solve D(omega_s, k_s) u = -D_fg u_g gives it everywhere.
Displacements in m, rotations in rad, forces in N, moments in N m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model import elements
from .cell import Cell, build_cell
from .floquet import FloquetSolver
from ..model.material import Modulus, shear_modulus
from ..model.parameters import Parameters
from ..model.planes import check_plane
from .rayleigh import SeismicTrace, seismic_trace


@dataclass
class CellResponse:
    """Complex amplitudes u (all cell dofs) of a Floquet response e^{i omega t}, wavenumber k."""

    cell: Cell
    u: NDArray
    omega: float
    k: float

    # -------------------------------------------------------------- helpers
    def _locate(self, x: NDArray, length: float, n_el: int) -> tuple[NDArray, NDArray]:
        h = length / n_el
        e = np.clip(np.floor(x / h).astype(int), 0, n_el - 1)
        return e, x - e * h

    def _member(self, which: str, s: ArrayLike, quantity: str) -> NDArray:
        c, p = self.cell, self.cell.params
        mem = c.spec.member(which)
        length, n_el = mem.length(p), mem.n_elements(p)
        dof = c.beam_dof if which == "beam" else c.pier_dof
        sec = c.beam_section if which == "beam" else c.pier_section
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if np.any(s < -1e-12 * length) or np.any(s > length * (1 + 1e-12)):
            raise ValueError(f"position outside the {which} (0 .. {length} m)")
        e, t = self._locate(s, length, n_el)
        h = length / n_el
        ax, w, phi, sign, kind = mem.axial, mem.w, mem.phi, mem.sign, mem.axial_kind
        Es = complex(c.modulus(self.omega))
        if quantity in (w, phi, "moment", "shear"):
            idx = np.stack([dof(e, w), dof(e, phi), dof(e + 1, w), dof(e + 1, phi)], -1)
            N, dN, d2N = elements.hermite(t, h, sign)
            ue = self.u[idx]
            if quantity == w:
                return np.sum(N * ue, -1)
            if quantity == phi:
                return sign * np.sum(dN * ue, -1)
            I = mem.bending_inertia(sec)
            if quantity == "moment":       # M = E I w'' (sagging positive for w up)
                return Es * I * np.sum(d2N * ue, -1)
            # V = dM/ds = E I w''' of the cubic: constant in an element
            d3 = np.array([12 / h**3, sign * 6 / h**2, -12 / h**3, sign * 6 / h**2])
            return Es * I * (ue @ d3)
        if quantity in (ax, "axial"):
            idx = np.stack([dof(e, ax), dof(e + 1, ax)], -1)
            N, dN = elements.linear(t, h)
            ue = self.u[idx]
            if quantity == ax:
                return np.sum(N * ue, -1)
            stiff = Es * sec.A if kind == "bar" else shear_modulus(Es, p.nu) * sec.J
            return stiff * np.sum(dN * ue, -1)   # N = EA u' or T = GJ theta'
        known = (w, phi, ax, "moment", "shear", "axial")
        raise ValueError(f"quantity = {quantity!r} is not available on the {which} "
                         f"in plane {c.plane!r}; choose from {known}")

    # ------------------------------------------------------------------ API
    def beam(self, x: ArrayLike, quantity: str) -> NDArray:
        """Beam quantity at global position(s) x (m), any span.

        ``quantity``: a dof name of the plane ('uz', 'ry', 'ux' in-plane;
        'uy', 'rz', 'rx' out-of-plane), 'moment' (E I w''), 'shear' (E I w'''),
        or 'axial' (E A u' in-plane; G J theta_x' = torque out-of-plane).
        x in [nL, (n+1)L) belongs to beam n: u(x) = e^{-iknL} u_0(x - nL).
        """
        x = np.atleast_1d(np.asarray(x, dtype=float))
        L = self.cell.params.L
        n = np.floor(x / L)
        return np.exp(-1j * self.k * n * L) * self._member("beam", x - n * L, quantity)

    def beam_local(self, s: ArrayLike, quantity: str) -> NDArray:
        """Beam quantity of the cell's own beam at s in [0, L] (both ends included)."""
        return self._member("beam", s, quantity)

    def pier(self, z: ArrayLike, quantity: str) -> NDArray:
        """Pier quantity of the cell's pier at height z in [0, L_d] above the base
        (dof names of the plane, 'moment', 'shear', 'axial')."""
        return self._member("pier", z, quantity)

    def node(self, name: str) -> NDArray:
        """The 3 dofs (DOF_NAMES order) of 'A' (beam node 0), 'B' (beam end) or 'P' (pier top)."""
        c = self.cell
        first = c.spec.dofs[0]
        i = {"A": c.beam_dof(0, first), "B": c.beam_dof(c.n_beam, first),
             "P": c.pier_dof(c.n_pier, first), "G": c.pier_dof(0, first)}[name]
        return self.u[i + np.arange(3)]

    def joint(self) -> NDArray:
        """Relative motion across the joint at pier 1: A_1 - B_0 (3 dofs).

        A_1 = e^{-ikL} A_0 (Floquet), so the step/kink is e^{-ikL} u_A - u_B.
        """
        return np.exp(-1j * self.k * self.cell.params.L) * self.node("A") - self.node("B")


def seismic_response(p: Parameters, plane: str, trace: SeismicTrace | None = None,
                     modulus: Modulus | None = None, cell: Cell | None = None,
                     solver: FloquetSolver | None = None) -> CellResponse:
    """Steady-state response of the cell to the Rayleigh wave (eqs. 1-2).

    Parameters
    ----------
    p : Parameters
        Inputs; the wave is given by f_s, theta_s, Gamma_a and the soil data.
    plane : {'in', 'out'}
    trace : SeismicTrace, optional
        The wave along the viaduct (default :func:`~pviaduct_lite.periodic.rayleigh.seismic_trace`
        of ``p``); its omega and k_s = (omega/c_R) cos theta_s are the Floquet pair.
    modulus : callable, optional
        Complex Young's modulus E(omega) (default Cole-Cole); ignored if a cell
        or solver is given.
    cell : Cell, optional
        The assembled cell of this plane (built once per run and shared).
    solver : FloquetSolver, optional
        Reused solver (its cell fixes p's geometry and modulus).
    """
    check_plane(plane)
    trace = seismic_trace(p) if trace is None else trace
    if solver is None:
        solver = FloquetSolver(cell if cell is not None else build_cell(p, plane, modulus))
    u = solver.solve(trace.omega, trace.k, None, trace.base(plane))
    return CellResponse(cell=solver.cell, u=u, omega=trace.omega, k=trace.k)


def midspan_sweep(p: Parameters, plane: str, f: ArrayLike,
                  modulus: Modulus | None = None) -> NDArray:
    """Complex transverse midspan displacement (m) of the cell's beam for each
    seismic frequency in ``f`` (Hz), the wave's direction and amplitude fixed."""
    cell = build_cell(p, plane, modulus)
    solver = FloquetSolver(cell)
    q = cell.spec.transverse
    trace = seismic_trace(p)
    return np.array([seismic_response(p, plane, trace.at(2 * np.pi * fi), solver=solver)
                     .beam_local(p.L / 2, q)[0] for fi in np.asarray(f, float)])
