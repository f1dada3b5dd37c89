"""The time-domain run: a batch of columns integrated together, and its histories.

:func:`simulate` checks the inputs, builds the finite viaduct (:mod:`.viaduct`), the
structure's step (:mod:`.integrator`), the vehicles (:mod:`.vehicle`) and their
contact (:mod:`~pviaduct_lite.time_domain.contact`), and steps them; it holds no
physics of its own.  The module is named for its role rather than after
:func:`simulate`, so that importing it (``from pviaduct_lite.time_domain import
driver``) is never mistaken for the function.  Columns of one wave share one state
until the vehicles enter (:func:`same_wave`, :func:`integrate`): until then they are
one run.

Several *columns* run at once through the same factorization: each has its own
vehicle model (or none) and its own seismic phase phi; a cosine (phi = 0) and a sine
(phi = -pi/2) run give the real and imaginary parts of the complex amplitude the
periodic method computes for e^{i omega t} (:mod:`.comparison`).

SI units (m, s, kg, N, rad).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import ParameterError, Parameters
from ..model.planes import get_plane
from ..periodic.rayleigh import SeismicTrace, seismic_trace
from .contact import Crossing, contact_track
from .integrator import BaseMotion, NewmarkZener
from .solvers import SOLVERS
from .vehicle import (STEPS_PER_CONTACT_PERIOD, VEHICLE_MODELS, Vehicles,
                      contact_frequency)
from .viaduct import FiniteViaduct, finite_viaduct

#: what a column carries: no vehicle, a constant force -M g, the moving mass, the MSS
COLUMN_MODELS = (None, "force", "mass", "mss")


@dataclass
class Column:
    """One run of the batch: a vehicle model (one of :data:`COLUMN_MODELS`) and the
    seismic phase phi, rad (cos(omega t + phi) at the pier of x = 0)."""

    model: str | None
    phase: float
    seismic: bool = True         # False: no wave in this column (the vehicle alone)


@dataclass
class TimeDomainResult:
    """Histories of a batch of runs (SI units).

    ``t`` (s) every step; per column ``force`` (N, on the viaduct along the plane's
    transverse axis, 0 while the vehicle is off the viaduct), ``contact`` (m, the beam's
    transverse displacement under the vehicle), ``x`` (m, the vehicle's position, NaN
    off the viaduct), ``wheel`` (m, the displacement of the body in contact, NaN off
    the viaduct and for columns without a vehicle), and ``probe`` (m, the transverse
    displacement of the probed beam nodes, one row per step).
    """

    viaduct: FiniteViaduct
    trace: SeismicTrace
    columns: list[Column]
    dt: float
    t: NDArray
    t_enter: float
    x: NDArray
    force: NDArray
    contact: NDArray
    wheel: NDArray
    probe_span: int
    probe_nodes: NDArray
    probe: NDArray
    steps_per_sample: int

    def samples(self, span: int) -> tuple[NDArray, NDArray]:
        """Step indices and positions of the contact samples over span ``span``: the
        periodic method's sample points x = span L + c dt_elements L / n_beam."""
        p = self.viaduct.p
        n_s = p.n_beam // p.dt_elements
        k0 = int(round(self.t_enter / self.dt))
        idx = k0 + (span * n_s + np.arange(n_s)) * self.steps_per_sample
        if idx[-1] >= len(self.t):
            raise ValueError(f"span {span} is not crossed within the simulated time")
        return idx, self.x[idx]

    def complex_pair(self, values: NDArray, cos_col: int, sin_col: int) -> NDArray:
        """values[:, cos] + i values[:, sin]: the complex amplitude times e^{i omega t}
        recovered from a cosine and a sine run."""
        return values[..., cos_col] + 1j * values[..., sin_col]


def min_steps_per_sample(p: Parameters) -> int:
    """The fewest time steps per contact sample that give the contact oscillation
    (:func:`~pviaduct_lite.time_domain.vehicle.contact_frequency`) its
    :data:`~pviaduct_lite.time_domain.vehicle.STEPS_PER_CONTACT_PERIOD` steps per period."""
    dx = p.dt_elements * p.L / p.n_beam
    return math.ceil(dx / p.v * contact_frequency(p) * STEPS_PER_CONTACT_PERIOD
                     / (2 * math.pi))


def time_step(p: Parameters, columns: list[Column], steps_per_sample: int,
              contact: str = "bilateral") -> float:
    """The time step dt = (dt_elements L / n_beam) / v / steps_per_sample (s), after
    the checks of the inputs it depends on: the columns' models, the contact law, a
    finite contact spring and at least
    :data:`~pviaduct_lite.time_domain.vehicle.STEPS_PER_CONTACT_PERIOD` steps per
    period of the contact oscillation."""
    for c in columns:
        if c.model not in COLUMN_MODELS:
            raise ValueError(f"Column model = {c.model!r} is not allowed; use one of "
                             f"{COLUMN_MODELS}")
    if contact not in ("bilateral", "unilateral"):
        raise ValueError(f"contact = {contact!r}; use 'bilateral' or 'unilateral'")
    with_vehicle = any(c.model in VEHICLE_MODELS for c in columns)
    if with_vehicle and not math.isfinite(p.k_c):
        raise ParameterError(
            "k_c = inf is outside the allowed range 0 < k_c < inf of the time-domain solver: "
            "rigid contact has no finite contact frequency; give a contact spring")
    if steps_per_sample < 1:
        raise ValueError(f"steps_per_sample = {steps_per_sample} must be an integer >= 1")
    dx = p.dt_elements * p.L / p.n_beam
    dt = dx / p.v / steps_per_sample
    w_c = contact_frequency(p) if with_vehicle else 0.0
    if with_vehicle and dt > 2 * math.pi / w_c / STEPS_PER_CONTACT_PERIOD:
        need = min_steps_per_sample(p)
        raise ValueError(
            f"dt = {dt:.3g} s is too large for the contact frequency {w_c / 2 / math.pi:.3g} Hz "
            f"(sqrt(k_c/M_w)): at least {STEPS_PER_CONTACT_PERIOD} steps per period are needed; "
            f"use steps_per_sample >= {need}")
    return dt


def simulate(p: Parameters, plane: str, n_spans: int, columns: list[Column],
             t_end: float, t_enter: float, t_ramp: float = 2.0,
             steps_per_sample: int = 4, absorbing_spans: int = 0,
             absorbing_rate: float = 10.0, probe_span: int | None = None,
             trace: SeismicTrace | None = None,
             viaduct: FiniteViaduct | None = None, contact: str = "bilateral",
             ends: str = "piers", kick: float = 0.0,
             solver: str = "banded") -> TimeDomainResult:
    """Integrate the finite viaduct with the wave and the vehicles of ``columns``.

    Parameters
    ----------
    p : Parameters
        Inputs (alpha = 1; a finite contact spring k_c; v, the vehicle data, the wave).
    plane : {'in', 'out'}
    n_spans : int
        Spans of the finite viaduct.
    columns : list of Column
        The runs integrated together (one factorization).
    t_end : float
        Simulated time, s.
    t_enter : float
        Time at which the vehicle enters span 0 at x = 0, s (rounded to a step).
    t_ramp : float
        Duration of the smooth ramp of the seismic input, s.
    steps_per_sample : int
        Time steps per contact sample: dt = (dt_elements L / n_beam) / v / steps_per_sample.
    absorbing_spans, absorbing_rate
        Absorbing end zones (see :func:`~pviaduct_lite.time_domain.viaduct.finite_viaduct`).
    probe_span : int, optional
        Span whose beam nodes are recorded (default the middle span).
    trace : SeismicTrace, optional
        The wave (default that of ``p``).
    viaduct : FiniteViaduct, optional
        A prebuilt viaduct (same p, plane, n_spans).
    contact : {'bilateral', 'unilateral'}
        ``'bilateral'``: the contact spring also pulls (the linear model of the
        periodic method); ``'unilateral'``: it only pushes, the wheel leaves the beam
        when the spring would pull and lands when it would penetrate.
    ends : {'piers', 'abutments'}
        How the two end beams are held (see
        :func:`~pviaduct_lite.time_domain.viaduct.finite_viaduct`).
    kick : float
        An extra velocity (m/s) of every vehicle body at the entry, along the plane's
        transverse axis: with no wave (``Column(..., seismic=False)``) the vehicle then
        vibrates freely on the viaduct, which shows whether that motion decays (a
        stable crossing) or grows.
    solver : {'banded', 'splu'}
        The factorization of the step's matrix (:mod:`~pviaduct_lite.time_domain.solvers`):
        banded Cholesky in the band numbering (default) or SuperLU in the assembly's;
        the histories agree to round-off.
    """
    pl = get_plane(plane)
    dt = time_step(p, columns, steps_per_sample, contact)
    if t_ramp <= 0 or t_end <= 0:
        raise ValueError("t_ramp and t_end must be > 0 s")
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r}; use one of {SOLVERS}")
    trace = seismic_trace(p) if trace is None else trace
    vd = viaduct or finite_viaduct(p, plane, n_spans, absorbing_spans, absorbing_rate, ends)
    k_enter = int(round(t_enter / dt))
    t_enter = k_enter * dt
    n_steps = int(math.ceil(t_end / dt))
    t = np.arange(n_steps + 1) * dt
    shared = same_wave(columns)
    step = NewmarkZener(vd, dt, shared.max() + 1, solver)
    base = BaseMotion(trace, plane, np.array(vd.chain.piers, float) * p.L,
                      [c.phase for c in columns], [float(c.seismic) for c in columns],
                      t_ramp, t)
    crossing = None
    if any(c.model is not None for c in columns):
        loads = np.array([-p.M * p.g if c.model == "force" else 0.0 for c in columns])
        crossing = Crossing(step, Vehicles(p, plane, [c.model for c in columns], dt),
                            contact_track(vd, step, t, t_enter, k_enter), loads,
                            contact == "unilateral", kick, p.v)
    probe_span = n_spans // 2 if probe_span is None else int(probe_span)
    probe_nodes = np.arange(p.n_beam + 1)
    probe_rows = step.rows(np.array([vd.beam_dof(probe_span, j, pl.transverse)
                                     for j in probe_nodes]))
    probe = integrate(step, base, crossing, t, probe_rows, shared)
    if crossing is None:                          # no vehicle: nothing touches the beam
        force = np.zeros((n_steps + 1, len(columns)))
        crossing = SimpleNamespace(force=force, contact=force.copy(),
                                   wheel=np.full_like(force, np.nan),
                                   track=SimpleNamespace(x=np.full(n_steps + 1, np.nan)))
    return TimeDomainResult(viaduct=vd, trace=trace, columns=list(columns), dt=dt, t=t,
                            t_enter=t_enter, x=crossing.track.x, force=crossing.force,
                            contact=crossing.contact, wheel=crossing.wheel,
                            probe_span=probe_span, probe_nodes=probe_nodes, probe=probe,
                            steps_per_sample=steps_per_sample)


def same_wave(columns: list[Column]) -> NDArray:
    """For each column, the index of its wave (phase and whether it is shaken) among
    the batch's distinct waves, in order of appearance: columns of one wave are the
    same run until the vehicles enter (:func:`integrate`)."""
    waves = [(c.phase, c.seismic) for c in columns]
    distinct = list(dict.fromkeys(waves))
    return np.array([distinct.index(w) for w in waves])


def integrate(step: NewmarkZener, base: BaseMotion, crossing: Crossing | None,
              t: NDArray, probe_rows: NDArray, shared: NDArray) -> NDArray:
    """Step the structure (and the crossing, if any) over the times ``t`` from rest;
    returns the displacements of the state rows ``probe_rows`` at every step.

    ``shared[i]`` is the column of ``step`` that carries batch column i until the
    crossing starts (the columns of one wave are one run until then, to the last bit);
    there every column gets its own (:meth:`~.integrator.NewmarkZener.expand`).
    """
    ncol = len(shared)
    probe = np.zeros((len(t), len(probe_rows), ncol))
    on = crossing.track.on if crossing is not None else np.zeros(len(t), bool)
    joint = crossing.track.joint if crossing is not None else on
    k_on = int(np.argmax(on)) if on.any() else len(t)
    base.select([int(np.flatnonzero(shared == j)[0]) for j in range(step.ncol)])
    step.start(base.at(0)[0])
    for k in range(1, len(t)):
        if k == k_on:
            step.expand(shared)
            base.select(None)
            shared = np.arange(ncol)
        r = step.load(*base.at(k))
        step.advance(crossing.solve(k, r) if on[k] else step.increment(r))
        if joint[k]:
            crossing.joint(k, step.u)
        probe[k] = step.u[probe_rows][:, shared]
    return probe
