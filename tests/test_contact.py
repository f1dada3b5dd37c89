"""Wheel unloading and the contact-loss threshold of the linear model."""

import math

import numpy as np
import pytest

from pviaduct_lite import Parameters
from pviaduct_lite.studies.contact import ContactLoss, static_wheel_load, unloading_ratio


def loss(fw, fs, gamma=0.01, Q=1.0e6):
    x = np.linspace(0, 32, len(fw), endpoint=False)
    return ContactLoss("mss", x, np.asarray(fw, float), np.asarray(fs, complex), gamma, Q)


def test_threshold_is_where_the_least_compression_reaches_zero():
    """f = f_W + Re(f_S e^{i phi}) over every phase: the least compression at x is
    -f_W - |f_S|; at Gamma* the unloading ratio is exactly 1 (the spring just pulls)."""
    c = loss([-1.0e6, -0.8e6, -1.2e6], [0.2e6, 0.4e6j, -0.1e6])
    assert c.gamma_star == pytest.approx(0.01 * 2.0)          # -(-0.8)/0.4 at x_1
    assert c.unloading(c.gamma_star) == pytest.approx(1.0)
    assert c.unloading() == pytest.approx((1.0e6 - 0.8e6 + 0.4e6) / 1.0e6)
    # dQ/Q = 0.6: Q + f_W + s |f_S| <= 0.6 Q at every x
    g = c.gamma_at(0.6)
    assert c.unloading(g) == pytest.approx(0.6)


def test_weight_alone_lifting_gives_zero_threshold():
    c = loss([-1.0e6, 0.1e6], [0.1e6, 0.1e6])
    assert c.weight_lifts and c.gamma_star == 0.0 and c.gamma_at(0.6) == 0.0


def test_static_wheel_load_and_history_ratio():
    p = Parameters.paper()
    assert static_wheel_load(p, "mass") == pytest.approx(static_wheel_load(p, "mss"))
    # by hand: (155520 + 19440) kg x 9.81 m/s^2 (Section III's masses)
    assert static_wheel_load(p, "mass") == pytest.approx(1716357.6, rel=1e-12)
    Q = 1.0e6
    assert unloading_ratio([-Q, -0.3 * Q, -1.5 * Q], Q) == pytest.approx(0.7)
    with pytest.raises(ValueError, match="model = 'bike'"):
        static_wheel_load(p, "bike")


def test_a_vanishing_seismic_force_is_never_reached_and_gives_no_nan():
    """Where |f_S| vanishes (round-off, or exactly 0) no amplitude reaches the limit there:
    the ratio is inf at that x (no NaN, no warning), and the threshold is the minimum over
    the other positions (a force vanishes against its largest value along the span); a
    seismic force that is zero everywhere is never reached."""
    import warnings

    from pviaduct_lite.studies.contact import VANISHING, vanishes

    with warnings.catch_warnings():
        warnings.simplefilter("error")              # a 0/0 or x/0 would warn
        c = loss([-1.0e6, -0.8e6, -1.2e6], [0.2e6, 0.0, 1e-3 * VANISHING * 0.2e6])
        assert c.gamma_star == pytest.approx(0.01 * 1.0e6 / 0.2e6)   # x_0 only
        assert c.gamma_at(0.6) == pytest.approx(0.01 * 0.6e6 / 0.2e6)
        none = loss([-1.0e6, -0.8e6], [0.0, 0.0])
        assert none.gamma_star == math.inf and none.gamma_at(0.6) == math.inf
        assert none.unloading() == pytest.approx(0.2)
        lifts = loss([-1.0e6, 0.1e6], [0.0, 0.0])
        assert lifts.gamma_star == 0.0 and lifts.gamma_at(0.6) == 0.0
    assert vanishes(1e-7, 1.0) and not vanishes(1e-5, 1.0)
    assert list(vanishes(np.array([0.0, 1e-12, 1.0]), 1.0)) == [True, True, False]


def test_from_plane_is_the_contact_of_a_run():
    """ContactLoss.from_plane (used by the claim map and linear_contact_loss) holds the
    run's forces, the amplitude and the static load; with the weight of a previous result
    the same contact."""
    from pviaduct_lite.periodic.coupling import vehicle_response
    from pviaduct_lite.studies.contact import linear_contact_loss

    p = Parameters.paper().replace(n_beam=12, n_pier=4, n_freq=601, n_harmonics=3,
                                   k_c=3e8, include_weight=True)
    r = vehicle_response(p, "in", eps=0.3, path="integral")
    both = linear_contact_loss(p, eps=0.3, path="integral")
    for m in ("mass", "mss"):
        c = ContactLoss.from_plane(r, p, m)
        assert np.array_equal(c.f_weight, np.real(r.weight[m].force))
        assert np.array_equal(c.f_seismic, r.models[m].force)
        assert (c.Gamma_a, c.Q, c.model) == (p.Gamma_a, static_wheel_load(p, m), m)
        assert np.array_equal(both[m].f_seismic, c.f_seismic)
        assert both[m].gamma_star == c.gamma_star
        again = ContactLoss.from_plane(r, p, m, f_weight=both[m].f_weight)
        assert again.gamma_at(0.6) == c.gamma_at(0.6)
    with pytest.raises(ValueError, match="weight"):
        ContactLoss.from_plane(vehicle_response(p.replace(include_weight=False), "in",
                                                eps=0.3), p, "mss")
