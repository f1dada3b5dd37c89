"""The kicked free vibration's fit (pviaduct_lite.time_domain.free_vibration): the growth
rate, frequency and verdict recovered from force histories of known form, sampled as
the time domain samples them.  The run itself (the finite viaduct kicked) is checked
against the periodic method's roots in the stability chapter."""

import numpy as np
import pytest

from pviaduct_lite.time_domain.free_vibration import fit_kicked

T, N_S, STEPS = 0.32, 60, 4            # span time (s), samples per span, steps per sample
DT = T / (N_S * STEPS)
SPANS = 34


def _history(g: float, f_hz: float, floor: float = 0.0):
    t = np.arange((SPANS + 1) * N_S * STEPS + 1) * DT
    force = 1e4 * np.exp(g * t) * np.cos(2 * np.pi * f_hz * t + 0.3)
    force += floor * np.cos(2 * np.pi * 1.7 * f_hz * t)
    idx = [(s * N_S + np.arange(N_S)) * STEPS for s in range(SPANS)]
    return force, idx


def test_a_growing_history_gives_its_growth_rate_and_frequency():
    """e^{g t} cos(2 pi f t): g to 1 % (the three-span mean square of a pure
    exponential has the slope g exactly; the cosine's beat leaves a ripple), f within
    the spectrum's resolution 1 / duration (16 spans: 0.2 Hz)."""
    force, idx = _history(0.2, 8.42)
    r = fit_kicked("mass", force, idx, DT, T, first=SPANS // 2)
    assert r.verdict == "grows"
    assert r.growth_rate == pytest.approx(0.2, rel=1e-2)
    assert abs(r.frequency - 8.42) < 1.0 / ((SPANS - 2 - SPANS // 2) * T)
    assert r.multiplier == pytest.approx(np.exp(0.2 * T), rel=1e-3)


def test_a_decay_onto_a_floor_is_decays_and_a_flat_one_unclear():
    """A decay onto a floor (what the absorbing zones let back, 2 % of the kick) over
    the fitted spans: 'decays'; no decay at all: neither."""
    force, idx = _history(-0.5, 8.42, floor=200.0)
    assert fit_kicked("mss", force, idx, DT, T, first=SPANS // 2).verdict == "decays"
    force, idx = _history(0.0, 8.42)
    assert fit_kicked("mss", force, idx, DT, T, first=SPANS // 2).verdict == "unclear"


def test_bad_fit_ranges_are_named():
    force, idx = _history(0.2, 8.42)
    with pytest.raises(ValueError, match="first = 30 must be in 1"):
        fit_kicked("mass", force, idx, DT, T, first=30)
