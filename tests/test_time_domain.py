"""The time-domain solver of the finite viaduct against the periodic method
and limits; its bad input."""

import numpy as np
import pytest

from pviaduct_lite import ParameterError, Parameters
from pviaduct_lite.planes import TRANSVERSE
from pviaduct_lite.seismic import seismic_response
from pviaduct_lite.time_domain import Column, ramp, simulate

# a Zener solid (Cole-Cole alpha = 1) whose loss peaks near 2 Hz, so that the ramp's
# transients die within a few seconds
P = Parameters.paper().replace(alpha=1.0, beta=0.5, eta=0.1, k_c=1e9)
SEISMIC = [Column(None, 0.0), Column(None, -np.pi / 2)]


def seismic_error(steps_per_sample: int, t: float = 8.0, n_spans: int = 11) -> float:
    """Largest difference of the middle span's transverse beam displacement from the
    periodic cell (relative to its largest value), at time t, in-plane."""
    r = simulate(P, "in", n_spans, SEISMIC, t_end=t, t_enter=1e3,
                 steps_per_sample=steps_per_sample)
    cr = seismic_response(P, "in")
    ref = cr.u[cr.cell.beam_dof(np.arange(P.n_beam + 1), TRANSVERSE["in"])]
    k = len(r.t) - 1
    X = (r.probe[k, :, 0] + 1j * r.probe[k, :, 1]) * np.exp(-1j * P.omega_s * r.t[k])
    X = X * np.exp(1j * cr.k * r.probe_span * P.L)       # to the cell's phase
    return float(np.abs(X - ref).max() / np.abs(ref).max())


def test_seismic_steady_state_is_the_periodic_cell_to_second_order_in_dt():
    """Seismic input only: after the ramp, the middle span of 11 spans moves as the
    Floquet cell (the in-plane end disturbances are below 1e-7 at 11 spans, chapter 4).
    What remains is the time step's: Newmark's average acceleration and the trapezoidal
    internal variable are second order, so halving dt divides it by ~4."""
    e4, e8 = seismic_error(4), seismic_error(8)
    assert e4 < 5e-4
    assert 3.0 < e4 / e8 < 5.0


def test_ramp_is_smooth():
    t = np.linspace(0, 2.0, 2001)
    r, dr, d2r = ramp(t, 2.0)
    assert r[0] == 0 and r[-1] == 1 and dr[0] == dr[-1] == 0 and d2r[0] == d2r[-1] == 0
    np.testing.assert_allclose(np.gradient(r, t), dr, atol=1e-5)


@pytest.mark.parametrize("change, needle", [
    (dict(alpha=0.5), "alpha = 0.5"),
    (dict(k_c=float("inf")), "k_c = inf"),
])
def test_bad_parameters_are_named(change, needle):
    with pytest.raises(ParameterError, match=needle):
        simulate(P.replace(**change), "in", 3, [Column("mass", 0.0)], t_end=0.1, t_enter=0.0)


def test_time_step_too_large_for_the_contact_is_named():
    with pytest.raises(ValueError, match="steps_per_sample >= "):
        simulate(P.replace(k_c=1e11), "in", 3, [Column("mss", 0.0)], t_end=0.1, t_enter=0.0)


def test_absorbing_zones_must_leave_a_middle():
    with pytest.raises(ValueError, match="absorbing_spans = 3"):
        simulate(P, "in", 5, SEISMIC, t_end=0.1, t_enter=0.0, absorbing_spans=3)
