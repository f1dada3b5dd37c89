"""A stiff contact: the periodic method with and without the joint's jump (chapter 11).

Two studies of the interaction force and the displacement under the vehicle, in-plane
by default:

* :func:`n_study`: the change with the truncation N at several contact springs, both
  paths ('integral', the converged one before chapter 11, and 'jump', the joint's jump
  as an unknown) from one set of unit-load responses, against the jump-corrected result
  at the largest N;
* :func:`time_domain_check`: each variant against the time-domain solver at dt -> 0
  (two steps, Richardson), chapter 8's independent check.

:func:`jump_grid` is the grid the jump needs: the contact samples at every beam node and
the frequency band of eq. 3 doubled (chapter 11 says why).  SI units.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ..model.parameters import Parameters
from ..periodic.cell import build_cell
from ..periodic.coupling import PlaneResult, vehicle_response
from ..periodic.frequency_integral import contact_responses
from ..periodic.rayleigh import seismic_trace
from ..periodic.receptance import MovingLoadCell
from ..periodic.sampling import harmonics_for, sampling

MODELS = ("mass", "mss")
PATHS = ("integral", "jump")


def jump_grid(p: Parameters) -> Parameters:
    """The jump-corrected method's grid from ``p``'s: half the step (dt_elements / 2: 120
    contact samples per span from the paper's 60) and 2 n_freq - 1 frequencies (odd, as
    the grid is symmetric), so that the frequency step and the window n_freq dt stay
    within 1 / (2 n_freq) of ``p``'s; the band pi / dt doubles (188 Hz at 100 m/s)."""
    if p.dt_elements % 2:
        raise ValueError(f"dt_elements = {p.dt_elements}: the jump grid halves the step, "
                         "so it needs an even dt_elements")
    return p.replace(dt_elements=p.dt_elements // 2, n_freq=2 * (p.n_freq - 1) + 1)


def every(r: PlaneResult, step: int) -> PlaneResult:
    """``r`` at every ``step``-th contact sample (a result on 120 samples per span
    compared with one on 60): force and displacement of each model."""
    models = {m: replace(v, force=v.force[::step], displacement=v.displacement[::step])
              for m, v in r.models.items()}
    return replace(r, x=r.x[::step], t=r.t[::step], models=models)


def change(a: PlaneResult, b: PlaneResult, model: str) -> tuple[float, float]:
    """(force, displacement): the largest |a - b| over the samples but the one at the
    joint (where the force steps), relative to the largest |b|."""
    fa, fb = a.models[model].force, b.models[model].force
    wa, wb = a.models[model].displacement, b.models[model].displacement
    return (float(np.abs(fa - fb)[1:].max() / np.abs(fb).max()),
            float(np.abs(wa - wb)[1:].max() / np.abs(wb).max()))


@dataclass
class NStudy:
    """The truncation study: ``results[path, k_c, N]`` (PlaneResult) and the change of each
    against ``results['jump', k_c, max N]`` (:meth:`error`); ``seconds`` of the unit-load
    responses and of all the solves."""

    plane: str
    kc_values: list[float]
    N_values: list[int]
    results: dict
    seconds: dict

    def error(self, path: str, kc: float, N: int, model: str) -> tuple[float, float]:
        ref = self.results["jump", kc, max(self.N_values)]
        return change(self.results[path, kc, N], ref, model)


def n_study(p: Parameters, kc_values: list[float], N_values: list[int], eps: float,
            plane: str = "in") -> NStudy:
    """Both paths at every k_c (N/m) and N of the lists, on ``p``'s grid (which must allow
    the largest N), from one set of unit-load responses with the sawtooth's."""
    t0 = time.perf_counter()
    n_max = max(N_values)
    big = p.replace(n_harmonics=n_max)
    j = harmonics_for(n_max, sampling(big).samples_per_span)
    cell = build_cell(p, plane)
    trace = seismic_trace(p)
    cr, = contact_responses(big, plane, [(j, trace.psi_dot, False)], eps=eps,
                            cell_solver=MovingLoadCell(cell, stride=p.dt_elements,
                                                       with_end=True), jump=True)
    t1 = time.perf_counter()
    results = {(path, kc, N): vehicle_response(p.replace(k_c=kc, n_harmonics=N), plane,
                                               eps=eps, contact=cr, cell=cell, trace=trace,
                                               path=path)
               for path in PATHS for kc in kc_values for N in N_values}
    return NStudy(plane, list(kc_values), list(N_values), results,
                  {"unit_loads": t1 - t0, "solves": time.perf_counter() - t1})


def time_domain_check(p: Parameters, variants: dict[str, tuple[Parameters, str]],
                      steps_per_sample: tuple[int, int], eps: float, n_spans: int = 13,
                      plane: str = "in") -> tuple[dict, dict]:
    """Each periodic variant against the time domain at dt -> 0.

    ``p`` is the check's point (chapter 8's material, a finite k_c); ``variants`` maps a
    label to (parameters, path) of the periodic method (their xi0 is set to the time
    domain's crossing; a variant on 120 samples is compared at every other one).  The time
    domain runs at the two steps (the second half the first) and is extrapolated by
    Richardson's rule (second order).  Returns ({label: Comparison}, seconds per run and
    per variant).
    """
    from ..time_domain import comparison as tc
    from ..time_domain import driver as td

    s0, s1 = steps_per_sample
    if s1 != 2 * s0:
        raise ValueError(f"steps_per_sample = {steps_per_sample}: the second must be twice "
                         "the first (Richardson's rule)")
    spans = tc.check_window(n_spans, 0, list(range(n_spans - 5, n_spans - 1)))
    t_end = 2.0 + (n_spans - 1) * p.L / p.v + 0.01
    seconds, runs = {}, []
    for s in steps_per_sample:
        t = time.perf_counter()
        runs.append(td.simulate(p, plane, n_spans, tc.coupled_columns(MODELS), t_end=t_end,
                                t_enter=2.0, steps_per_sample=s))
        seconds[f"time domain {s}"] = time.perf_counter() - t
    out = {}
    for label, (q, path) in variants.items():
        t = time.perf_counter()
        per = vehicle_response(q.replace(xi0=-q.v * runs[0].t_enter), plane, eps=eps,
                               path=path, trace=runs[0].trace)
        seconds[label] = time.perf_counter() - t
        step = sampling(q).samples_per_span // sampling(p).samples_per_span
        if step > 1:
            per = every(per, step)
        c0, c1 = (tc.compare(r, per, spans) for r in runs)
        out[label] = c0.extrapolated(c1)
    return out, seconds
