"""The vehicle crossing the viaduct under the seismic wave: eqs. 7-11 assembled (chapter 6).

:func:`vehicle_response` computes, for one plane, the seismic contact motion,
the unit-load contact responses chi_j (shared by all vehicle models), their
Fourier coefficients along the path (s_k and c[j, k] of eq. 7), solves the
interaction of each vehicle model (:mod:`pviaduct_lite.periodic.interaction`) and
returns the force f(tau) on the viaduct and the total beam displacement under
the vehicle at the contact samples (x = xi(tau) over the cell's span).  The cell
and the seismic trace are built once per plane and shared.  SI units: N, m, s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .cell import Cell, build_cell
from .frequency_integral import ContactResponse, contact_responses
from .interaction import (Interaction, JointJump, jump_tail, sawtooth_coefficients,
                          solve_interaction)
from ..model.material import Modulus
from ..model.parameters import Parameters
from ..model.planes import check_plane
from .rayleigh import SeismicTrace, seismic_trace
from .receptance import MovingLoadCell
from .sampling import (fourier_samples, harmonics_for, path_coefficients, path_frequencies,
                       sampling, series, unit_path_coefficients)
from .seismic import CellResponse, seismic_response


@dataclass
class ModelResult:
    """One vehicle model in one plane: force on the viaduct and displacement under the vehicle."""

    interaction: Interaction
    force: NDArray            # f(tau_c), N
    displacement: NDArray     # total beam displacement under the vehicle, m
    vehicle_induced: NDArray  # sum_j f_j chi_j(tau_c), m
    acceleration: NDArray | None = None  # total deck acceleration under the vehicle, m/s^2


@dataclass
class PlaneResult:
    """All models of one plane, sharing the seismic and unit-load responses.

    Besides the time samples it carries the Fourier data of eq. 7 that every
    vehicle model of this plane shares: the harmonics ``j``, the seismic contact
    coefficients ``s_hat`` (m), the unit-load coefficients ``c[j, k]`` (m/N)
    and the frequencies ``omega_k`` = Omega_k + psi' the vehicle feels (rad/s).
    """

    plane: str
    x: NDArray
    t: NDArray
    trace: SeismicTrace
    seismic: NDArray          # seismic displacement under the vehicle, m
    contact: ContactResponse
    j: NDArray
    s_hat: NDArray
    c: NDArray
    omega_k: NDArray
    cell_response: CellResponse
    models: dict[str, ModelResult] = field(default_factory=dict)
    weight: dict[str, ModelResult] = field(default_factory=dict)
    path_contact: ContactResponse | None = None

    @property
    def seismic_acceleration(self) -> NDArray:
        """The wave's own deck acceleration at the contact samples, -omega_s^2 u_s, m/s^2
        (the beam point held fixed: the seismic field is harmonic in time)."""
        return -self.trace.omega**2 * self.seismic

    @property
    def psi_dot(self) -> float:
        """psi' = omega_s - k_s v, rad/s."""
        return self.trace.psi_dot

    def series(self, coeff: NDArray) -> NDArray:
        """e^{i psi' t} sum_k coeff_k e^{i Omega_k t} at the contact samples."""
        return series(coeff, self.j, self.t, self.psi_dot, self.trace.v, self.contact.L)

    def coefficients(self, values: NDArray) -> NDArray:
        """Fourier coefficients (harmonics ``j``) of samples along the path."""
        return fourier_samples(values, self.t, self.psi_dot, self.trace.v, self.contact.L,
                               self.j)


def vehicle_response(p: Parameters, plane: str, models: tuple[str, ...] = ("mass", "mss"),
                     modulus: Modulus | None = None, eps: float = 0.0,
                     contact: ContactResponse | None = None,
                     cell: Cell | None = None, trace: SeismicTrace | None = None,
                     path: str = "samples", acceleration: bool = False) -> PlaneResult:
    """Interaction force and displacement under the vehicle, one plane (eqs. 7-11).

    Parameters
    ----------
    p : Parameters
        All inputs; ``n_harmonics`` sets N, ``include_weight`` adds the weight family
        (in-plane only: the weight acts along -z).
    plane : {'in', 'out'}
    models : tuple of {'mass', 'mss'}
    modulus : callable, optional
        E(omega), default Cole-Cole (ignored if ``cell`` is given).
    eps : float
        Exponential window of the frequency integral, 1/s (0 = the paper's DFT).
    contact : ContactResponse, optional
        Reuse unit-load contact responses (same p but for k_c or the vehicle; a
        superset of the harmonics is allowed, as for a study in N).
    cell : Cell, optional
        The assembled cell of this plane (built here once otherwise).
    trace : SeismicTrace, optional
        The seismic wave along the viaduct (default that of ``p``).
    path : {'samples', 'integral', 'jump'}
        How the path's Fourier coefficients s_k, c[j, k] are taken: 'samples' is the
        paper's DFT of the 60 contact samples; 'integral' integrates the interpolated
        path over the span, the sample just before the joint included
        (:func:`~pviaduct_lite.periodic.sampling.path_coefficients`), so that the step
        the path makes at every joint does not alias; the force is then k_c (z - w) from
        the smooth motion z of the body in contact (a series) and the exact displacement
        w under it, instead of the force's own series (which overshoots at the step).
        'jump' is 'integral' with the force's jump at the joint as one more unknown
        (:class:`~pviaduct_lite.periodic.interaction.JointJump`; a finite k_c only; chapter
        11): the beam's response to the jump's sawtooth is exact at every harmonic, the
        unit responses' coefficients are taken without their own harmonic
        (:func:`~pviaduct_lite.periodic.sampling.unit_path_coefficients`), and the force
        is k_c (z - w) with the jump's harmonics beyond N in the wheel's motion z.
    acceleration : bool
        Also the deck acceleration under the vehicle (``ModelResult.acceleration``):
        the wave's -omega_s^2 u_s plus sum_j f_j d^2 chi_j/dt^2 at the fixed beam point
        (a ``contact`` given must then carry ``chi_tt``).
    """
    check_plane(plane)
    if path not in ("samples", "integral", "jump"):
        raise ValueError(f"path = {path!r}; use 'samples' (the paper's DFT), 'integral' "
                         "or 'jump'")
    if path == "jump" and not np.isfinite(p.k_c):
        raise ValueError("path = 'jump' needs a contact spring, k_c finite (N/m): with a "
                         "rigid contact the wheel would have to follow the beam's step at "
                         "the joint, which no bounded force does (chapter 11)")
    trace = seismic_trace(p) if trace is None else trace
    cell = build_cell(p, plane, modulus) if cell is None else cell
    units = _UnitLoads(p, plane, cell, trace, path, eps, acceleration, contact)
    pc = units.path
    cr = seismic_response(p, plane, trace, cell=cell)
    x, t = units.contact.x, units.contact.t
    us = cr.beam_local(x, cell.spec.transverse) * np.exp(1j * trace.omega * t)
    s_hat = pc.coefficients(us, trace.psi_dot, units.j)
    c = pc.unit_coefficients(units.contact.chi, trace.psi_dot, units.j).T  # c[j, k]
    # the joint's jump from both ends of the span, before the end sample is dropped
    jump = (_joint_jump(p, pc, units.contact, units.j, trace.psi_dot, us)
            if units.jump else None)
    contact = units.contact
    if pc.has_end:                 # the results at the paper's 60 samples
        x, t, us = x[:-1], t[:-1], us[:-1]
        contact = contact.samples(len(x))
    omega_k = path_frequencies(units.j, p.v, p.L) + trace.psi_dot
    out = PlaneResult(plane=plane, x=x, t=t, trace=trace, seismic=us, contact=contact,
                      j=units.j, s_hat=s_hat, c=c, omega_k=omega_k, cell_response=cr,
                      path_contact=units.contact)
    for m in models:
        it = solve_interaction(p, m, units.j, c, s_hat, omega_k, jump=jump)
        induced = _induced(it, contact.chi, contact.chi_jump)
        w = us + induced
        if jump is None:
            force = pc.force_samples(it.f_hat, s_hat + c.T @ it.f_hat, w, out.series)
        else:
            w_hat = s_hat + c.T @ it.smooth + it.jump * jump.c_s
            force = _jump_force(p, m, out.series, out.t, out.psi_dot, it, w_hat, w)
        accel = (out.seismic_acceleration
                 + _induced(it, contact.chi_tt, contact.chi_jump_tt)
                 if acceleration else None)
        out.models[m] = ModelResult(it, force, w, induced, accel)
    if units.with_weight:
        out.weight.update(_weight_family(p, models, units, t))
    return out


@dataclass
class _PathRule:
    """How the path's Fourier coefficients and the force at the samples are taken
    (the ``path`` option of :func:`vehicle_response`)."""

    p: Parameters
    integral: bool
    has_end: bool
    t: NDArray                 # the contact samples' times, s (with the end, if given)
    demodulate: bool = False   # the unit responses by their own harmonic (path 'jump')

    @property
    def n(self) -> int:
        """Samples the coefficients use: with the span's end for the integral, the
        paper's DFT of the 60 samples otherwise (an end sample, if given, left out)."""
        return len(self.t) - 1 if self.has_end and not self.integral else len(self.t)

    def coefficients(self, values: NDArray, psi_dot: float, jj: NDArray) -> NDArray:
        take = path_coefficients if self.integral else fourier_samples
        return take(values[:self.n], self.t[:self.n], psi_dot, self.p.v, self.p.L, jj)

    def unit_coefficients(self, chi: NDArray, psi_dot: float, jj: NDArray) -> NDArray:
        """c[k, j] of the unit-load responses (columns j = jj): as :meth:`coefficients`,
        or (path 'jump') each column interpolated without its own harmonic
        (:func:`~pviaduct_lite.periodic.sampling.unit_path_coefficients`)."""
        if self.demodulate:
            return unit_path_coefficients(chi, self.t, psi_dot, self.p.v, self.p.L, jj)
        return self.coefficients(chi, psi_dot, jj)

    def force_samples(self, f_hat: NDArray, w_hat: NDArray, w: NDArray,
                      series_of) -> NDArray:
        """The force at the samples: its series, or (integral path, contact spring)
        k_c (z - w) with the body's smooth motion z_k = w_k + f_k / k_c as a series
        and the exact displacement w under it."""
        if self.integral and np.isfinite(self.p.k_c):
            return self.p.k_c * (series_of(w_hat + f_hat / self.p.k_c) - w)
        return series_of(f_hat)


class _UnitLoads:
    """The unit-load contact responses of one plane: the seismic family's (harmonics
    ``j`` about psi') and, with the weight, the weight family's (``jw`` about 0), over
    one frequency grid; or those given (a subset of their harmonics taken)."""

    def __init__(self, p: Parameters, plane: str, cell: Cell, trace: SeismicTrace,
                 path: str, eps: float, acceleration: bool,
                 contact: ContactResponse | None) -> None:
        integral = path in ("integral", "jump")
        self.jump = path == "jump"
        self.p, self.plane, self.eps, self.integral = p, plane, eps, integral
        self.j = harmonics_for(p.n_harmonics, sampling(p).samples_per_span)
        self.with_weight = p.include_weight and plane == "in"
        # the weight is real: keep the harmonic set symmetric (drop an unpaired
        # Nyquist harmonic) so that f_{-k} = conj f_k and the response is real
        j = self.j
        self.jw = j if -j.min() == j.max() else j[j > j.min()]
        self.mlc: MovingLoadCell | None = None
        self.cell = cell
        self.weight: ContactResponse | None = None
        if contact is None:
            self.mlc = MovingLoadCell(cell, stride=p.dt_elements, with_end=integral)
            requests = ([(j, trace.psi_dot, acceleration)]
                        + ([(self.jw, 0.0, False)] if self.with_weight else []))
            contact, *rest = contact_responses(p, plane, requests, eps=eps,
                                               cell_solver=self.mlc, jump=self.jump)
            self.weight = rest[0] if rest else None
        elif not np.array_equal(contact.j, j):
            contact = contact.select(j)
        if self.jump and (contact.chi_jump is None
                          or (acceleration and contact.chi_jump_tt is None)):
            raise ValueError("path = 'jump' needs contact responses with the sawtooth's "
                             "(contact_responses(..., jump=True), with the acceleration "
                             "if it is asked)")
        if acceleration and contact.chi_tt is None:
            raise ValueError("acceleration = True needs contact responses with chi_tt "
                             "(contact_response(..., acceleration=True))")
        has_end = bool(np.isclose(contact.x[-1], p.L))
        if integral and not has_end:
            raise ValueError("path = 'integral' needs contact responses with the span's "
                             "end (contact_response(..., with_end=True))")
        self.contact = contact
        self.path = _PathRule(p, integral, has_end, contact.t, demodulate=self.jump)

    def weight_responses(self) -> ContactResponse:
        """The weight family's unit-load responses (computed on first use)."""
        if self.weight is None:
            self.mlc = self.mlc or MovingLoadCell(self.cell, stride=self.p.dt_elements,
                                                  with_end=self.integral)
            self.weight = contact_responses(self.p, self.plane, [(self.jw, 0.0, False)],
                                            eps=self.eps, cell_solver=self.mlc,
                                            jump=self.jump)[0]
        return self.weight


def _weight_family(p: Parameters, models: tuple[str, ...], units: _UnitLoads,
                   t: NDArray) -> dict[str, ModelResult]:
    """The weight's force and displacement under each vehicle (in-plane, psi' = 0)."""
    c0 = units.weight_responses()
    jw = units.jw
    cw = units.path.unit_coefficients(c0.chi, 0.0, jw).T
    chi0 = c0.chi[:len(t)]

    def weight_series(a: NDArray) -> NDArray:
        return series(a, jw, t, 0.0, p.v, p.L)

    jump = (_joint_jump(p, units.path, c0, jw, 0.0, np.zeros(len(c0.t)))
            if units.jump else None)
    cj = None if c0.chi_jump is None else c0.chi_jump[:len(t)]
    out = {}
    for m in models:
        it = solve_interaction(p, m, jw, cw, np.zeros(len(jw)),
                               path_frequencies(jw, p.v, p.L), gravity=-p.g, jump=jump)
        induced = _induced(it, chi0, cj)
        if jump is None:
            force = units.path.force_samples(it.f_hat, cw.T @ it.f_hat, induced,
                                             weight_series)
        else:
            w_hat = cw.T @ it.smooth + it.jump * jump.c_s
            force = _jump_force(p, m, weight_series, t, 0.0, it, w_hat, induced)
        out[m] = ModelResult(it, force, induced, induced)
    return out


def _joint_jump(p: Parameters, pc: "_PathRule", contact: ContactResponse, j: NDArray,
                psi_dot: float, seismic: NDArray) -> JointJump:
    """The joint's jump data (:class:`~pviaduct_lite.periodic.interaction.JointJump`)
    from the contact responses with the span's both ends (first and last sample)."""
    t = contact.t

    def step(a: NDArray) -> NDArray:
        """[a] = a(t_0+) - a(t_0-) of the periodic part a e^{-i psi' t}."""
        return a[0] * np.exp(-1j * psi_dot * t[0]) - a[-1] * np.exp(-1j * psi_dot * t[-1])

    return JointJump(sigma=sawtooth_coefficients(j, -p.xi0 / p.v, p.v, p.L),
                     c_s=pc.coefficients(contact.chi_jump, psi_dot, j),
                     d_chi=step(contact.chi), d_s=complex(step(contact.chi_jump)),
                     d_seismic=complex(step(seismic)))


def _induced(it: Interaction, chi: NDArray, chi_jump: NDArray | None) -> NDArray:
    """sum_j f_j chi_j: with the jump, the smooth part's harmonics and J chi_S."""
    if it.jump is None:
        return chi @ it.f_hat
    return chi @ it.smooth + it.jump * chi_jump


def _jump_force(p: Parameters, model: str, series_of, t: NDArray, psi_dot: float,
                it: Interaction, w_hat: NDArray, w: NDArray) -> NDArray:
    """The force at the samples with the joint's jump: k_c (z - w), w the displacement
    under the vehicle (exact: every harmonic of the force acts through chi_j and chi_S)
    and z the body's smooth motion, the series of z_k = w_k + f_k / k_c (|k| <= N) plus
    the jump's harmonics beyond N through Newton's law (:func:`~pviaduct_lite.periodic.
    interaction.jump_tail`; the body in contact is the whole mass, or the MSS's lower
    mass).  The smooth part's own series would converge as 1/N: the force has a kink at
    the joint besides its jump; z has neither."""
    body = p.M if model == "mass" else p.M_w
    tail = jump_tail(it.j, t, -p.xi0 / p.v, psi_dot, p.v, p.L, body)
    z = series_of(w_hat + it.f_hat / p.k_c) + it.jump * tail
    return p.k_c * (z - w)
