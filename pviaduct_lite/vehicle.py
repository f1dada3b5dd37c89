"""The vehicle crossing the viaduct under the seismic wave: eqs. 7-11 assembled.

:func:`vehicle_response` computes, for one plane, the seismic contact motion,
the unit-load contact responses chi_j (shared by all vehicle models), solves the
interaction of each model and returns the force f(tau) on the viaduct and the
total beam displacement under the vehicle at the contact samples (x = xi(tau)
over the cell's span).  SI units: N, m, s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .cell import TRANSVERSE, build_cell, check_plane
from .interaction import Interaction, harmonics_for, solve_interaction
from .material import Modulus
from .moving_load import MovingLoadCell
from .parameters import Parameters
from .rayleigh import rayleigh_wave
from .seismic import CellResponse, seismic_response
from .unit_loads import ContactResponse, contact_response


@dataclass
class ModelResult:
    """One vehicle model in one plane: force on the viaduct and displacement under the vehicle."""

    interaction: Interaction
    force: NDArray          # f(tau_c), N
    displacement: NDArray   # total beam displacement under the vehicle, m
    vehicle_induced: NDArray  # sum_j f_j chi_j(tau_c), m


@dataclass
class PlaneResult:
    """All models of one plane, sharing the seismic and unit-load responses."""

    plane: str
    x: NDArray
    t: NDArray
    psi_dot: float
    k_s: float
    seismic: NDArray          # seismic displacement under the vehicle, m
    contact: ContactResponse
    models: dict[str, ModelResult] = field(default_factory=dict)
    weight: dict[str, ModelResult] = field(default_factory=dict)
    cell_response: CellResponse | None = None


def fourier_samples(values: NDArray, t: NDArray, psi_dot: float, v: float, L: float,
                     j: NDArray) -> NDArray:
    """Coefficients a_k (k in j) with values(t) = e^{i psi' t} sum_k a_k e^{i Omega_k t}."""
    n = len(t)
    base = np.asarray(values) * np.exp(-1j * psi_dot * t)
    E = np.exp(-1j * (2 * np.pi * np.asarray(j) * v / L)[None, :] * t[:, None])
    return base @ E / n


def series(coeff: NDArray, j: NDArray, t: NDArray, psi_dot: float, v: float, L: float) -> NDArray:
    """e^{i psi' t} sum_k coeff_k e^{i Omega_k t}."""
    Om = 2 * np.pi * np.asarray(j) * v / L
    return np.exp(1j * psi_dot * t) * (np.exp(1j * np.outer(t, Om)) @ coeff)


def vehicle_response(p: Parameters, plane: str, models: tuple[str, ...] = ("mass", "mss"),
                     modulus: Modulus | None = None, eps: float = 0.0,
                     contact: ContactResponse | None = None,
                     cell_solver: MovingLoadCell | None = None) -> PlaneResult:
    """Interaction force and displacement under the vehicle, one plane (eqs. 7-11).

    Parameters
    ----------
    p : Parameters
        All inputs; ``n_harmonics`` sets N, ``include_weight`` adds the weight family
        (in-plane only: the weight acts along -z).
    plane : {'in', 'out'}
    models : tuple of {'mass', 'mss'}
    modulus : callable, optional
        E(omega), default Cole-Cole.
    eps : float
        Exponential window of the frequency integral, 1/s (0 = the paper's DFT).
    contact : ContactResponse, optional
        Reuse unit-load contact responses (must match p and the harmonics).
    """
    check_plane(plane)
    w = rayleigh_wave(p)
    k_s = p.omega_s / w.c_R * np.cos(np.radians(p.theta_s))
    psi = p.omega_s - k_s * p.v
    cell = build_cell(p, plane, modulus)
    mlc = cell_solver or MovingLoadCell(cell, stride=p.dt_elements)
    n_s = p.n_beam // p.dt_elements
    j = harmonics_for(p.n_harmonics, n_s)
    if contact is None:
        contact = contact_response(p, plane, j, psi, k_s, modulus, eps=eps, cell_solver=mlc)
    elif not np.array_equal(contact.j, j):
        # a superset computed once (e.g. for a study in N): keep the harmonics used
        pos = {jj: i for i, jj in enumerate(contact.j)}
        if any(jj not in pos for jj in j):
            raise ValueError("the given contact responses lack some of the harmonics j")
        idx = [pos[jj] for jj in j]
        contact = ContactResponse(x=contact.x, t=contact.t, j=j, chi=contact.chi[:, idx],
                                  psi_dot=contact.psi_dot, v=contact.v, L=contact.L)
    x, t = contact.x, contact.t
    cr = seismic_response(p, plane, modulus=modulus)
    us = cr.beam_local(x, TRANSVERSE[plane]) * np.exp(1j * p.omega_s * t)
    s_hat = fourier_samples(us, t, psi, p.v, p.L, j)
    c = np.stack([fourier_samples(contact.chi[:, i], t, psi, p.v, p.L, j)
                  for i in range(len(j))])                    # c[j, k]
    omega_k = 2 * np.pi * j * p.v / p.L + psi
    out = PlaneResult(plane=plane, x=x, t=t, psi_dot=psi, k_s=k_s, seismic=us,
                      contact=contact, cell_response=cr)
    for m in models:
        it = solve_interaction(p, m, j, c, s_hat, omega_k)
        induced = contact.chi @ it.f_hat
        out.models[m] = ModelResult(it, series(it.f_hat, j, t, psi, p.v, p.L),
                                    us + induced, induced)
    if p.include_weight and plane == "in":
        # the weight is real: keep the harmonic set symmetric (drop an unpaired
        # Nyquist harmonic) so that f_{-k} = conj f_k and the response is real
        jw = j if -j.min() == j.max() else j[j > j.min()]
        c0 = contact_response(p, plane, jw, 0.0, 0.0, modulus, eps=eps, cell_solver=mlc)
        cw = np.stack([fourier_samples(c0.chi[:, i], t, 0.0, p.v, p.L, jw)
                       for i in range(len(jw))])
        for m in models:
            it = solve_interaction(p, m, jw, cw, np.zeros(len(jw)), 2 * np.pi * jw * p.v / p.L,
                                   gravity=-p.g)
            induced = c0.chi @ it.f_hat
            out.weight[m] = ModelResult(it, series(it.f_hat, jw, t, 0.0, p.v, p.L),
                                        induced, induced)
    return out
