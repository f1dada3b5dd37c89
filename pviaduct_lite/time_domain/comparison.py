"""The time domain against the periodic method: the end-to-end check of chapter 8.

A cosine and a sine run of each vehicle (:func:`coupled_columns`) give the complex
force and displacement under it at the periodic method's samples of every span
crossed; :func:`compare` sets them side by side with the periodic method's result
for the same crossing (:func:`periodic_counterpart`, or :func:`periodic_counterparts`
for several variants sharing one set of unit-load responses), span m against the
periodic result times the quasi-periodic factor e^{i psi' m T};
:meth:`Comparison.extrapolated` removes the step's error by Richardson's rule, and
:func:`truncation_estimate` measures the periodic side's truncation in N.
:func:`compare_with_periodic` does it all for one plane (``python -m pviaduct_lite
timedomain``).  The module is the only one of the sub-package that calls the periodic
method: the solver itself shares with it only the element matrices and the spring
table.

SI units (m, s, N, rad).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .driver import Column, TimeDomainResult, simulate

#: the material, suspension damper and contact of the check: a Zener solid whose loss
#: peaks near 1 Hz (so that the ramp's transients die within seconds), the MSS damper
#: eta_v = 3e6 N s/m that gives its body mode the largest damping this series
#: suspension allows (zeta = 0.21 at 1.5 Hz; the paper's 1e5 gives zeta = 0.01 and a
#: transient that lasts ~100 spans), and chapter 7's converged contact spring
CHECK_DEFAULTS: dict[str, float] = {"alpha": 1.0, "beta": 0.5, "eta": 0.1,
                                    "eta_v": 3.0e6, "k_c": 3.0e8}


def _agreement(td: dict, periodic: dict, spans: list[int], factor: complex) -> dict:
    """Per model and span: largest and mean |td - periodic| over the samples relative to
    the largest periodic value, for force and contact; and the change of the force from
    the previous compared span through the quasi-periodic factor, per span crossed."""
    rows: dict = {}
    for m in td:
        rows[m] = []
        for n, s in enumerate(spans):
            row: dict = {"span": s}
            for q in ("force", "contact"):
                ref = periodic[m][q][n]
                d = np.abs(td[m][q][n] - ref) / np.abs(ref).max()
                row[f"{q}_max"], row[f"{q}_mean"] = float(d.max()), float(d.mean())
            if n == 0:
                row["transient"] = math.nan
            else:
                gap = s - spans[n - 1]
                f1, f0 = td[m]["force"][n], td[m]["force"][n - 1]
                row["transient"] = float(np.abs(f1 - f0 * factor**gap).max()
                                         / np.abs(f1).max() / gap)
            rows[m].append(row)
    return rows


@dataclass
class Comparison:
    """Time domain against the periodic method under both vehicles, one plane (SI units).

    ``x`` are the 60 sample positions of a span (m, from its pier); per model
    ``td[model][q]`` and ``periodic[model][q]`` hold, for q = 'force' (N) and
    'contact' (m), one row of complex amplitudes per compared span (the periodic
    rows moved to that span by the quasi-periodic factor e^{i psi' m T}); ``rows``
    the agreement per span (largest and mean difference relative
    to the largest periodic value, and the change from the previous compared span
    through the same factor, per span crossed: the decay of the entry transient).
    """

    plane: str
    n_spans: int
    spans: list[int]
    dt: float
    x: NDArray
    factor: complex
    td: dict
    periodic: dict
    rows: dict
    seconds: dict

    def agreement(self, model: str, quantity: str) -> tuple[float, float]:
        """(largest, mean) relative difference over the samples of the last span."""
        r = self.rows[model][-1]
        return r[f"{quantity}_max"], r[f"{quantity}_mean"]

    def time_domain_result(self, per):
        """The periodic result ``per`` (a PlaneResult) with the time domain's force and
        displacement of the last compared span in place of its own, moved back to span 0
        by the quasi-periodic factor: whatever is computed from a periodic result (the
        findings of :func:`~pviaduct_lite.studies.example.model_comparison`) is then
        computed from the time domain.  The other fields (interaction, vehicle-induced
        part, acceleration) are the periodic ones and are not to be read."""
        from dataclasses import replace

        back = self.factor ** -self.spans[-1]
        models = {m: replace(per.models[m], force=self.td[m]["force"][-1] * back,
                             displacement=self.td[m]["contact"][-1] * back)
                  for m in self.td}
        return replace(per, models=models)

    def extrapolated(self, fine: "Comparison", order: int = 2) -> "Comparison":
        """Richardson's extrapolation of the time domain to dt -> 0 from this run and a
        run with half the step (the scheme's error ~ dt^order):
        td_0 = (2^order td_fine - td) / (2^order - 1); the periodic side is unchanged."""
        if not np.isclose(fine.dt * 2, self.dt) or fine.spans != self.spans:
            raise ValueError("the fine run must have half the time step and the same spans")
        r = 2.0**order
        td = {m: {q: (r * fine.td[m][q] - self.td[m][q]) / (r - 1) for q in self.td[m]}
              for m in self.td}
        return Comparison(plane=self.plane, n_spans=self.n_spans, spans=self.spans,
                          dt=0.0, x=self.x, factor=self.factor, td=td,
                          periodic=self.periodic,
                          rows=_agreement(td, self.periodic, self.spans, self.factor),
                          seconds={k: self.seconds[k] + fine.seconds[k]
                                   for k in self.seconds})

    def as_dict(self) -> dict:
        """JSON-friendly: the agreement rows (the first span's transient, which has no
        span before it, as None), the last span's samples as [re, im]."""
        from ..files.jsonio import complex_pairs

        last = {m: {q: {"time_domain": complex_pairs(self.td[m][q][-1]),
                        "periodic": complex_pairs(self.periodic[m][q][-1])}
                    for q in ("force", "contact")} for m in self.td}
        rows = {m: [{k: (None if isinstance(v, float) and math.isnan(v) else v)
                     for k, v in row.items()} for row in r] for m, r in self.rows.items()}
        return {"plane": self.plane, "n_spans": self.n_spans, "spans": self.spans,
                "dt": self.dt, "x": self.x.tolist(), "agreement": rows,
                "last_span": last, "seconds": self.seconds}


def vehicle_models(columns: list[Column]) -> tuple[str, ...]:
    """The vehicle models of a batch, each once, in column order."""
    return tuple(dict.fromkeys(c.model for c in columns if c.model in ("mass", "mss")))


def coupled_columns(models: tuple[str, ...] = ("mass", "mss")) -> list[Column]:
    """A cosine and a sine run of each vehicle model (columns 2 i and 2 i + 1)."""
    return [Column(m, ph) for m in models for ph in (0.0, -math.pi / 2)]


def check_window(n_spans: int, absorbing_spans: int, spans: list[int] | None) -> list[int]:
    """The compared spans (default every undamped span but the first and last), checked
    to lie between the absorbing zones."""
    lo, hi = absorbing_spans, n_spans - absorbing_spans        # undamped spans lo..hi-1
    spans = list(range(lo + 1, hi - 1)) if spans is None else sorted(int(s) for s in spans)
    if not spans or min(spans) < lo or max(spans) >= hi:
        raise ValueError(
            f"spans = {spans} is outside the comparison window {lo} .. {hi - 1} (the spans "
            f"between the absorbing zones of {n_spans} spans): use more spans")
    return spans


def periodic_counterpart(r: TimeDomainResult, plane: str, **options):
    """The periodic method for the same crossing: the vehicle at xi0 = -v t_enter, so that
    it passes the pier of x = 0 when the time domain's vehicle enters span 0
    (:func:`~pviaduct_lite.periodic.coupling.vehicle_response` with ``options``)."""
    from ..periodic.coupling import vehicle_response

    p = r.viaduct.p
    models = vehicle_models(r.columns)
    return vehicle_response(p.replace(xi0=-p.v * r.t_enter), plane, models=models,
                            trace=r.trace, **options)


def compare(r: TimeDomainResult, per, spans: list[int],
            seconds: dict | None = None) -> Comparison:
    """The time-domain run ``r`` of :func:`coupled_columns` against the periodic result
    ``per`` (:func:`periodic_counterpart`) at the samples of ``spans``."""
    p = r.viaduct.p
    factor = complex(np.exp(1j * per.psi_dot * p.L / p.v))
    models = vehicle_models(r.columns)       # columns 2 i, 2 i + 1 (coupled_columns)
    td, pr = {}, {}
    idx = np.array([r.samples(s)[0] for s in spans])              # (spans, samples)
    for i, m in enumerate(models):
        td[m], pr[m] = {}, {}
        for q, ref in (("force", per.models[m].force),
                       ("contact", per.models[m].displacement)):
            td[m][q] = r.complex_pair(getattr(r, q)[idx], 2 * i, 2 * i + 1)
            pr[m][q] = np.array([ref * factor**s for s in spans])
    return Comparison(plane=r.viaduct.plane, n_spans=r.viaduct.n_spans, spans=list(spans),
                      dt=r.dt, x=per.x, factor=factor, td=td, periodic=pr,
                      rows=_agreement(td, pr, list(spans), factor),
                      seconds=dict(seconds or {}))


def periodic_counterparts(r: TimeDomainResult, plane: str, variants: dict[str, dict],
                          eps: float = 0.05) -> dict:
    """The periodic counterpart of ``r`` in several variants sharing one set of
    unit-load responses (they depend on neither the contact spring, nor the vehicle,
    nor the path rule, nor N below the largest).

    ``variants`` maps a label to keyword changes: ``path`` ('integral', default,
    'samples' or 'jump'), ``n_harmonics`` (N), ``k_c`` (N/m); each is
    :func:`~pviaduct_lite.periodic.coupling.vehicle_response` with the window ``eps`` (1/s) for
    the crossing of ``r`` (the vehicle at xi0 = -v t_enter).  Returns label ->
    PlaneResult.
    """
    from ..periodic.cell import build_cell
    from ..periodic.coupling import vehicle_response
    from ..periodic.frequency_integral import contact_responses
    from ..periodic.receptance import MovingLoadCell
    from ..periodic.sampling import harmonics_for, sampling

    allowed = {"path", "n_harmonics", "k_c"}
    for label, v in variants.items():
        if set(v) - allowed:
            raise ValueError(f"variant {label!r}: {sorted(set(v) - allowed)} are not "
                             f"allowed; use {sorted(allowed)}")
    p0 = r.viaduct.p
    p = p0.replace(xi0=-p0.v * r.t_enter)
    n_max = max(v.get("n_harmonics", p.n_harmonics) for v in variants.values())
    big = p.replace(n_harmonics=n_max)
    cell = build_cell(p, plane)
    j = harmonics_for(n_max, sampling(big).samples_per_span)
    jump = any(v.get("path") == "jump" for v in variants.values())
    contact = contact_responses(big, plane, [(j, r.trace.psi_dot, False)], eps=eps,
                                cell_solver=MovingLoadCell(cell, stride=p.dt_elements,
                                                           with_end=True), jump=jump)[0]
    models = vehicle_models(r.columns)
    out = {}
    for label, v in variants.items():
        pv = p.replace(**{k: v[k] for k in ("n_harmonics", "k_c") if k in v})
        out[label] = vehicle_response(pv, plane, models=models, eps=eps, contact=contact,
                                      cell=cell, trace=r.trace,
                                      path=v.get("path", "integral"))
    return out


def truncation_estimate(coarse, fine, n_coarse: int, n_fine: int) -> dict:
    """The periodic method's truncation error at N = ``n_fine`` harmonics, estimated from
    its change since ``n_coarse`` on the rate of a Fourier series of a jump (chapter 8):
    with P_N = P_inf + c/N, |P_fine - P_inf| = |P_fine - P_coarse| n_coarse /
    (n_fine - n_coarse).  Largest over the samples, relative to the largest |P_fine|;
    ``coarse``, ``fine`` are results of :func:`periodic_counterparts` (one plane).
    Returns model -> {'force': e, 'contact': e}."""
    if not 0 < n_coarse < n_fine:
        raise ValueError(f"n_coarse = {n_coarse}, n_fine = {n_fine}: need 0 < n_coarse "
                         "< n_fine")
    out: dict = {}
    for m, fm in fine.models.items():
        cm = coarse.models[m]
        out[m] = {q: float(np.abs(getattr(fm, a) - getattr(cm, a)).max()
                           / np.abs(getattr(fm, a)).max() * n_coarse / (n_fine - n_coarse))
                  for q, a in (("force", "force"), ("contact", "displacement"))}
    return out


def compare_with_periodic(p: Parameters, plane: str, n_spans: int = 15,
                          spans: list[int] | None = None, steps_per_sample: int = 4,
                          t_enter: float = 2.0, t_ramp: float = 2.0,
                          absorbing_spans: int = 0, absorbing_rate: float = 10.0,
                          periodic: dict | None = None,
                          models: tuple[str, ...] = ("mass", "mss")) -> Comparison:
    """Both vehicles crossing the finite viaduct under the wave, against the periodic method.

    A cosine and a sine run of each vehicle give the complex force and displacement
    under it at the periodic method's samples of every span crossed; span m is
    compared with the periodic result times the quasi-periodic factor e^{i psi' m T}.

    Parameters
    ----------
    p : Parameters
        Inputs (alpha = 1, finite k_c); ``include_weight`` adds the weight to both.
    plane : {'in', 'out'}
    n_spans : int
        Spans of the finite viaduct.
    spans : list of int, optional
        Spans compared (:func:`check_window`).
    steps_per_sample, t_enter, t_ramp, absorbing_spans, absorbing_rate
        Time-domain settings (:func:`~pviaduct_lite.time_domain.driver.simulate`).
    periodic : dict, optional
        Keyword arguments of :func:`~pviaduct_lite.periodic.coupling.vehicle_response`
        (default the chapter-5 window eps = 0.05/s and the integrated path).
    models : tuple of {'mass', 'mss'}
    """
    import time

    spans = check_window(n_spans, absorbing_spans, spans)
    t_end = t_enter + (max(spans) + 1) * p.L / p.v + 0.01
    t0 = time.perf_counter()
    r = simulate(p, plane, n_spans, coupled_columns(models), t_end=t_end, t_enter=t_enter,
                 t_ramp=t_ramp, steps_per_sample=steps_per_sample,
                 absorbing_spans=absorbing_spans, absorbing_rate=absorbing_rate)
    t1 = time.perf_counter()
    per = periodic_counterpart(r, plane, **{"eps": 0.05, "path": "integral",
                                            **(periodic or {})})
    t2 = time.perf_counter()
    return compare(r, per, spans, {"time_domain": t1 - t0, "periodic": t2 - t1})
