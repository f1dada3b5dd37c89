"""Wheel unloading and the contact-loss threshold of the linear model."""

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
    assert static_wheel_load(p, "mass") == pytest.approx((p.M_v + p.M_w) * p.g)
    Q = 1.0e6
    assert unloading_ratio([-Q, -0.3 * Q, -1.5 * Q], Q) == pytest.approx(0.7)
    with pytest.raises(ValueError, match="model = 'bike'"):
        static_wheel_load(p, "bike")
