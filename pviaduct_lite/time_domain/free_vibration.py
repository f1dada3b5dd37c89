"""The vehicle's kicked free vibration on the finite viaduct: the time domain's verdict
on the stability of a crossing (issue 17; the independent check of
:mod:`pviaduct_lite.periodic.crossing_stability`).

No wave, no weight: every vehicle body gets a small transverse velocity ``kick`` at
its entry on span 0 and the coupled system runs free (:func:`~.driver.simulate`). On a
periodic viaduct a free motion repeats from span to span times the Floquet multiplier,
so the root-mean-square contact force per span, r_s, behaves as e^{g s T} (T = L / v)
once the entry's transient has passed.  The growth rate g is the least-squares slope of
log r_s against the time s T over the spans from ``first`` on (default the second half
of the crossing; the last two spans are left out, the last meets the end beam), the
mean square taken over three neighbouring spans (a real motion is a Floquet mode and its
conjugate: their cross term makes a single span's rms beat).  The dominant
frequency is the peak of the force's spectrum over those spans (Hann window).

The finite viaduct's free ends reflect the waves the vehicle radiates; a decaying run
therefore ends on a floor set by the reflections, not on zero.  The verdict is
'grows' where g > ``g_min`` and the last spans' force exceeds the first span's,
'decays' where the last spans' median is below a fifth of the first span's, and
'unclear' otherwise.  SI units (s, 1/s, Hz, N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .driver import Column, simulate


@dataclass
class KickedRun:
    """One vehicle's kicked free vibration (SI)."""

    model: str
    rms: NDArray            # rms contact force per span, N
    growth_rate: float      # fitted g, 1/s
    frequency: float        # dominant frequency of the force over the fitted spans, Hz
    verdict: str            # 'grows', 'decays' or 'unclear'
    first: int              # first span of the fit

    @property
    def multiplier(self) -> float:
        """e^{g T} per span (T = L / v), from the fitted growth rate."""
        return float(np.exp(self.growth_rate * self._T))

    _T: float = 0.0


def kicked_runs(p: Parameters, plane: str, models=("mass", "mss"), n_spans: int = 35,
                kick: float = 0.01, first: int | None = None, g_min: float = 0.02,
                steps_per_sample: int = 4) -> dict[str, KickedRun]:
    """Kick every vehicle of ``models`` at its entry (``kick`` m/s) on a viaduct of
    ``n_spans`` spans without wave and weight, and fit the growth of its force."""
    if n_spans < 8:
        raise ValueError(f"n_spans = {n_spans} must be >= 8 (a transient and a fit)")
    if not kick > 0:
        raise ValueError(f"kick = {kick} must be > 0 (m/s)")
    T = p.L / p.v
    r = simulate(p, plane, n_spans, [Column(m, 0.0, seismic=False) for m in models],
                 t_end=0.5 + (n_spans - 1) * T, t_enter=0.5, kick=kick,
                 steps_per_sample=steps_per_sample)
    spans = n_spans - 1
    first = spans // 2 if first is None else int(first)
    if not 1 <= first <= spans - 4:
        raise ValueError(f"first = {first} must leave at least 4 spans to fit")
    out = {}
    for i, m in enumerate(models):
        f = r.force[:, i]
        rms = np.array([np.sqrt(np.mean(f[r.samples(s)[0]] ** 2)) for s in range(spans)])
        # three spans together for the fit: a real motion is a Floquet mode and its
        # conjugate, whose cross term makes the one-span rms beat at 2 Re(sigma)
        ms = rms ** 2
        smooth = np.sqrt(np.convolve(ms, np.ones(3) / 3, mode="same"))
        s = np.arange(first, spans - 2)
        g = float(np.polyfit(s * T, np.log(smooth[s]), 1)[0])
        lo, hi = r.samples(first)[0][0], r.samples(spans - 2)[0][-1]
        seg = f[lo:hi + 1] * np.hanning(hi + 1 - lo)
        spec = np.abs(np.fft.rfft(seg))
        freq = float(np.fft.rfftfreq(len(seg), r.dt)[int(np.argmax(spec[1:])) + 1])
        tail = rms[-5:]
        if g > g_min and tail.max() > rms[0]:
            verdict = "grows"
        elif np.median(tail) < rms[0] / 5:
            verdict = "decays"
        else:
            verdict = "unclear"
        out[m] = KickedRun(m, rms, g, freq, verdict, first, T)
    return out
