"""The vehicle's kicked free vibration on the finite viaduct: the time domain's verdict
on the stability of a crossing (issue 17; the independent check of
:mod:`pviaduct_lite.periodic.crossing_stability`).

No wave, no weight: every vehicle body gets a small transverse velocity ``kick`` at
its entry on span 0 and the coupled system runs free (:func:`~.driver.simulate`). On a
periodic viaduct a free motion repeats from span to span times the Floquet multiplier,
so the root-mean-square contact force per span, r_s, behaves as e^{g s T} (T = L / v)
once the entry's transient has passed.  The growth rate g is the least-squares slope of
log r_s against the time s T over the undamped spans from ``first`` on (the last two
before the far zone left out), the mean square taken over three neighbouring spans (a real motion is a Floquet mode and its
conjugate: their cross term makes a single span's rms beat).  The dominant
frequency is the peak of the force's spectrum over those spans (Hann window).

A free end reflects the waves the vehicle radiates back onto it; on a free-ended
viaduct a crossing that the infinite viaduct holds stable then grows once the first
reflection returns (the stability chapter shows it at 80 m/s).  So the run has
absorbing end zones, and the fit runs over the undamped spans between them.  The
verdict is 'grows' where g > ``g_min`` and the last spans' force exceeds the fit's
start, 'decays' where g < -``g_min`` or the last spans' median is below a fifth of the
start (a floor of what the zones let back), and 'unclear' otherwise.  SI units (s, 1/s,
Hz, N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .driver import Column, min_steps_per_sample, simulate


@dataclass
class KickedRun:
    """One vehicle's kicked free vibration (SI)."""

    model: str
    rms: NDArray            # rms contact force per span, N
    growth_rate: float      # fitted g, 1/s
    frequency: float        # dominant frequency of the force over the fitted spans, Hz
    verdict: str            # 'grows', 'decays' or 'unclear'
    first: int              # first span of the fit
    span_time: float        # T = L / v, s

    @property
    def multiplier(self) -> float:
        """e^{g T} per span, from the fitted growth rate."""
        return float(np.exp(self.growth_rate * self.span_time))


def kicked_runs(p: Parameters, plane: str, models=("mass", "mss"), n_spans: int = 40,
                kick: float = 0.01, absorbing_spans: int = 8, first: int | None = None,
                g_min: float = 0.02,
                steps_per_sample: int | None = None) -> dict[str, KickedRun]:
    """Kick every vehicle of ``models`` at its entry (``kick`` m/s) on a viaduct of
    ``n_spans`` spans without wave and weight, and fit the growth of its force.

    ``absorbing_spans`` at each end (chapter 8's zones, rate 10) keep the waves the
    vehicle radiates from coming back: without them a free end reflects them onto the
    vehicle, which then grows where the infinite viaduct's crossing is stable (chapter
    10 shows it).  The vehicle enters in the first zone, where its kick is damped, and
    the fit runs over the undamped spans from ``first`` (default two spans after the
    zone) to the last before the far zone.  ``steps_per_sample`` defaults to 4, or
    to the least that gives the time step its 20 steps per contact period (a stiff
    contact)."""
    z = int(absorbing_spans)
    if z < 0 or n_spans - 2 * z < 8:
        raise ValueError(f"n_spans = {n_spans} and absorbing_spans = {z} must leave at "
                         "least 8 undamped spans (n_spans - 2 absorbing_spans >= 8)")
    if not kick > 0:
        raise ValueError(f"kick = {kick} must be > 0 (m/s)")
    spans = n_spans - z - 1                 # spans crossed, up to the far zone
    first = (z + 2 if z else spans // 2) if first is None else int(first)
    if not 1 <= first <= spans - 6:
        raise ValueError(f"first = {first} must be in 1 ... {spans - 6} (at least 4 "
                         "spans to fit)")
    T = p.L / p.v
    if steps_per_sample is None:
        steps_per_sample = max(4, min_steps_per_sample(p))
    r = simulate(p, plane, n_spans, [Column(m, 0.0, seismic=False) for m in models],
                 t_end=0.5 + spans * T, t_enter=0.5, kick=kick, absorbing_spans=z,
                 absorbing_rate=10.0, steps_per_sample=steps_per_sample)
    idx = [r.samples(s)[0] for s in range(spans)]
    return {m: fit_kicked(m, r.force[:, i], idx, r.dt, T, first, g_min)
            for i, m in enumerate(models)}


def fit_kicked(model: str, force: NDArray, span_samples: list[NDArray], dt: float,
               T: float, first: int, g_min: float = 0.02) -> KickedRun:
    """The growth rate, frequency and verdict of one force history (N) whose contact
    samples over span s are the steps ``span_samples[s]``, fitted from span ``first``
    to the last but two (see the module doc)."""
    spans = len(span_samples)
    if not 1 <= first <= spans - 6:
        raise ValueError(f"first = {first} must be in 1 ... {spans - 6} (at least 4 "
                         "spans to fit)")
    rms = np.array([np.sqrt(np.mean(force[i] ** 2)) for i in span_samples])
    # three spans together for the fit: a real motion is a Floquet mode and its
    # conjugate, whose cross term makes the one-span rms beat at 2 Re(sigma)
    smooth = np.sqrt(np.convolve(rms ** 2, np.ones(3) / 3, mode="same"))
    s = np.arange(first, spans - 2)
    g = float(np.polyfit(s * T, np.log(smooth[s]), 1)[0])
    lo, hi = span_samples[first][0], span_samples[spans - 2][-1]
    seg = force[lo:hi + 1] * np.hanning(hi + 1 - lo)
    spec = np.abs(np.fft.rfft(seg))
    freq = float(np.fft.rfftfreq(len(seg), dt)[int(np.argmax(spec[1:])) + 1])
    start, tail = smooth[first], rms[-5:]
    if g > g_min and tail.max() > start:
        verdict = "grows"
    elif g < -g_min or np.median(tail) < start / 5:
        verdict = "decays"
    else:
        verdict = "unclear"
    return KickedRun(model, rms, g, freq, verdict, first, T)
