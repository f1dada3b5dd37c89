"""Band structure of the periodic viaduct (free waves, fixed pier bases).

For a real modulus E the Floquet-reduced stiffness K(k) of
:mod:`pviaduct_lite.periodic.cell` is Hermitian and M real symmetric, so the free
waves e^{i(omega t - kx)} of the infinite viaduct satisfy

    K(k) phi = omega^2 M phi,   kL in [0, pi]  (first Brillouin zone; K(-k) = conj K(k)).

Each band n is the curve omega_n(k); a frequency covered by no band is in a
stop band (no wave propagates there).  Frequencies in Hz, wavenumbers in rad/m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import scipy.linalg as sla

from .cell import Cell
from ..model.eigen import lowest_frequencies


@dataclass(frozen=True)
class Bands:
    """Band structure: ``f[i, n]`` (Hz) of band n at ``kL[i]`` (rad)."""

    kL: NDArray
    f: NDArray
    E: float

    @property
    def ranges(self) -> NDArray:
        """(n_bands, 2): lowest and highest frequency of each band (pass bands), Hz."""
        return np.stack([self.f.min(axis=0), self.f.max(axis=0)], axis=1)

    def stop_bands(self) -> list[tuple[float, float]]:
        """Frequency gaps (Hz) between the union of the computed pass bands,
        from 0 Hz up to the top of the highest band computed."""
        r = self.ranges[np.argsort(self.ranges[:, 0])]
        gaps, top = [], 0.0
        for lo, hi in r:
            if lo > top:
                gaps.append((top, float(lo)))
            top = max(top, float(hi))
        return gaps

    def pass_bands(self) -> list[tuple[float, float]]:
        """Merged pass bands (Hz): the union of the band ranges."""
        r = self.ranges[np.argsort(self.ranges[:, 0])]
        merged: list[list[float]] = []
        for lo, hi in r:
            if merged and lo <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], float(hi))
            else:
                merged.append([float(lo), float(hi)])
        return [tuple(m) for m in merged]


def floquet_eigenfrequencies(cell: Cell, k: float, n_bands: int,
                             E: float | None = None) -> NDArray:
    """Lowest ``n_bands`` eigenfrequencies (Hz) of the cell at wavenumber k (rad/m),
    fixed pier base, real modulus E (default the cell's E_ref)."""
    if n_bands < 1:
        raise ValueError(f"n_bands = {n_bands} must be >= 1")
    fr = cell.free
    if n_bands > len(fr):
        raise ValueError(f"n_bands = {n_bands} exceeds the {len(fr)} free dofs of the cell")
    if E is not None and (np.iscomplexobj(E) or E <= 0):
        raise ValueError("the band structure needs a real modulus E > 0 (Pa)")
    K = cell.stiffness(k, E)[fr][:, fr]
    M = cell.M[fr][:, fr]
    return lowest_frequencies(K, M, n_bands)


def band_structure(cell: Cell, n_k: int = 41, n_bands: int = 10,
                   E: float | None = None) -> Bands:
    """Band structure over kL in [0, pi] with ``n_k`` points (Hz).

    Parameters
    ----------
    cell : Cell
        Assembled cell (either plane).
    n_k : int
        Number of wavenumbers, >= 2.
    n_bands : int
        Number of bands (lowest eigenfrequencies) per wavenumber.
    E : float, optional
        Real Young's modulus in Pa (default E_inf, the cell's E_ref).
    """
    if n_k < 2:
        raise ValueError(f"n_k = {n_k} must be >= 2")
    kL = np.linspace(0.0, np.pi, n_k)
    L = cell.params.L
    f = np.array([floquet_eigenfrequencies(cell, x / L, n_bands, E) for x in kL])
    return Bands(kL=kL, f=f, E=float(cell.E_ref if E is None else E))


#: kinetic-energy groups per plane: label -> (member, dof names)
ENERGY_GROUPS: dict[str, dict[str, tuple[str, tuple[str, ...]]]] = {
    "in": {"beam longitudinal": ("beam", ("ux",)), "beam vertical bending": ("beam", ("uz", "ry")),
           "pier axial": ("pier", ("uz",)), "pier bending": ("pier", ("ux", "ry"))},
    "out": {"beam torsion": ("beam", ("rx",)), "beam lateral bending": ("beam", ("uy", "rz")),
            "pier torsion": ("pier", ("rz",)), "pier bending": ("pier", ("uy", "rx"))},
}


def band_character(cell: Cell, k: float, n_bands: int, E: float | None = None
                   ) -> list[dict[str, float]]:
    """Share of each mode's kinetic energy per member motion (ENERGY_GROUPS), at k.

    Used to *name* bands (e.g. "beam vertical bending"): the eigenvectors of the
    dense Floquet problem are accurate enough for energy shares even where their
    eigenvalues are not (see :func:`~pviaduct_lite.model.eigen.lowest_frequencies`).
    """
    fr = cell.free
    K = cell.stiffness(k, E)[fr][:, fr].toarray()
    M = cell.M[fr][:, fr].toarray()
    _, V = sla.eigh(K, M, subset_by_index=[0, n_bands - 1])
    out = []
    pos = {d: i for i, d in enumerate(fr)}
    for j in range(n_bands):
        phi = V[:, j]
        shares = {}
        for label, (member, names) in ENERGY_GROUPS[cell.plane].items():
            nodes = np.arange((cell.n_beam if member == "beam" else cell.n_pier) + 1)
            dof = cell.beam_dof if member == "beam" else cell.pier_dof
            idx = [pos[d] for nm in names for d in np.atleast_1d(dof(nodes, nm)) if d in pos]
            shares[label] = float(np.real(phi[idx].conj() @ M[np.ix_(idx, idx)] @ phi[idx]))
        tot = sum(shares.values())
        out.append({kk: vv / tot for kk, vv in shares.items()})
    return out
