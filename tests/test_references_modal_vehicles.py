"""Moving mass and sprung mass on one span, pviaduct_lite.references.modal_vehicles.

Slow-speed limit, vanishing mass, stiff-spring and stiff-contact limits, and the
impulse-momentum balance of the contact force.
"""

import numpy as np
import pytest

from _references_common import (L, EI, MU, C_KV, V, G, M_V, M_W, K_I, K_II, ETA_V, BEAM, T, W, rel,
                                w_static_mid)
from pviaduct_lite.references import moving_force as mf, modal_vehicles as mv


# ---------------------------------------------------- moving (sprung) mass
@pytest.fixture(scope="module")
def mm():
    """Rigid moving mass M = M_v + M_w, realistic crossing."""
    return mv.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W)


@pytest.fixture(scope="module")
def mss():
    return mv.moving_sprung_mass(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=K_I,
                                 k_II=K_II, eta_v=ETA_V)


def test_slow_speed_static_limit():
    # alpha = 0.003; c = 1e-2 s damps the entry transient of the mass-loaded
    # first mode within the crossing (the quasi-static limit does not depend on c)
    v, c = 0.5, 1e-2
    r = mv.moving_mass(**BEAM, v=v, c=c, M=M_V + M_W)
    s = mv.moving_sprung_mass(**BEAM, v=v, c=c, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II,
                              eta_v=ETA_V)
    for out in (r, s):
        i = out["t"].size // 2
        assert out["x"][i] == pytest.approx(L / 2, rel=1e-12)
        assert np.abs(out["f"] / W - 1).max() < 1e-4
        assert abs(out["w"][i] / w_static_mid(W) - 1) < 1e-4
        ws = mf.static_deflection(out["x"], out["x"], L=L, EI=EI, F=W)
        assert np.abs(out["w"] - ws).max() < 1e-3 * w_static_mid(W)
    assert np.abs(s["f_V"] / (M_V * G) - 1).max() < 1e-4


def test_small_mass_is_a_moving_force():
    M = 1e-4 * MU * L
    r = mv.moving_mass(**BEAM, v=V, c=C_KV, M=M, t_end=2 * T)
    on = r["t"] <= T
    wf = mf.moving_force(r["x"][on], r["t"][on], **BEAM, v=V, c=C_KV, F=M * G, n_modes=60)
    assert rel(r["w"][on], wf) < 1e-3
    assert np.abs(r["f"][on] / (M * G) - 1).max() < 1e-3
    # free vibration after the exit (closed form from the exit state)
    wm = mf.moving_force(L / 2, r["t"], **BEAM, v=V, c=C_KV, F=M * G, n_modes=60)
    assert rel(r["w_mid"], wm) < 1e-3
    assert np.all(r["f"][~on] == 0) and np.all(np.isnan(r["w"][~on]))


def test_stiff_contact_spring_is_rigid_contact(mm):
    r11 = mv.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e11)
    r = mv.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e12)
    err = rel(r["w"], mm["w"])
    assert err < 1e-4
    assert rel(r11["w"], mm["w"]) / err == pytest.approx(10, rel=0.05)    # O(1/k_c)
    # f: after the fast initial contact transient of the rigid model (~1e-3 s)
    late = r["t"] > 0.05 * T
    assert np.abs(r["f"] - mm["f"])[late].max() < 5e-3 * W
    # the contact spring compresses by (f - M g)/k_c only (z[0] == 0, the initial state,
    # is no longer asserted: it holds by construction)
    assert np.abs(r["z"] - r["w"]).max() < W / 1e12


def test_stiff_suspension_is_a_moving_mass(mm):
    s = mv.moving_sprung_mass(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=1e12, k_II=1e12,
                              eta_v=ETA_V)
    assert rel(s["w"], mm["w"]) < 1e-4
    assert rel(s["w_mid"], mm["w_mid"]) < 1e-4
    late = s["t"] > 0.05 * T
    assert np.abs(s["f"] - mm["f"])[late].max() / W < 1e-2
    assert rel(s["z_v"], mm["w"]) < 5e-4              # the body rides with the wheel


def test_force_balance_over_the_crossing(mm, mss):
    # impulse-momentum: int_0^T f dt = W T - sum M_i z_i'(T) (vehicle from rest)
    for out, momentum in ((mm, (M_V + M_W) * mm["wdot"][-1]),
                          (mss, M_W * mss["wdot"][-1] + M_V * mss["zdot_v"][-1])):
        impulse = np.trapezoid(out["f"], out["t"])
        assert impulse == pytest.approx(W * T - momentum, rel=1e-4)
        assert np.mean(out["f"]) == pytest.approx(W, rel=0.1)     # close to the weight
    # (f[0] = W and f_V[0] = M_v g at entry were removed: they are the initial state,
    # equilibrium on the support, and hold by construction)
    # the vehicle's inertia changes the response, the suspension filters it
    assert np.abs(mm["f"] / W - 1).max() > np.abs(mss["f"] / W - 1).max()
    assert 1.0 < mss["w_mid"].max() / w_static_mid(W) < mm["w_mid"].max() / w_static_mid(W)


def test_no_damper_means_springs_in_series(mss):
    kw = dict(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II)
    s0 = mv.moving_sprung_mass(**kw, eta_v=0.0)
    s1 = mv.moving_sprung_mass(**kw, eta_v=1.0)      # node relaxes at 4e7 1/s
    assert np.abs(s0["f"] - s1["f"]).max() < 1e-5 * W
    assert np.abs(s0["f_V"] - s1["f_V"]).max() < 1e-5 * W
    assert rel(s0["w"], s1["w"]) < 1e-6
    assert rel(s0["w"], mss["w"]) > 1e-4          # the damper does matter


def test_integrators_agree():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, n_modes=20, rtol=1e-10)
    ref = mv.moving_mass(**kw)                        # BDF
    for method in ("LSODA", "Radau"):
        r = mv.moving_mass(**kw, method=method)
        assert rel(r["w"], ref["w"]) < 1e-7
        assert np.abs(r["f"] - ref["f"]).max() < 1e-5 * W


def test_moving_mass_argument_errors():
    kw = dict(**BEAM, v=V, c=C_KV)
    with pytest.raises(ValueError, match=r"k_c = 0.*0 < k_c <= inf"):
        mv.moving_mass(**kw, M=1.0, k_c=0.0)
    with pytest.raises(ValueError, match=r"M = -1.*0 < M"):
        mv.moving_mass(**kw, M=-1.0)
    with pytest.raises(ValueError, match=r"dt = 1.*0 < dt <= L/\(2 v\)"):
        mv.moving_mass(**kw, M=1.0, dt=1.0)
    with pytest.raises(ValueError, match=r"rtol = 0.1 .*1e-13 <= rtol <= 1e-3"):
        mv.moving_mass(**kw, M=1.0, rtol=0.1)
    with pytest.raises(ValueError, match=r"method = 'RK45'"):
        mv.moving_mass(**kw, M=1.0, method="RK45")
    with pytest.raises(ValueError, match=r"eta_v = -1.*0 <= eta_v"):
        mv.moving_sprung_mass(**kw, M_w=1.0, M_v=1.0, k_I=1.0, k_II=1.0, eta_v=-1.0)
    with pytest.raises(ValueError, match=r"k_II = inf"):
        mv.moving_sprung_mass(**kw, M_w=1.0, M_v=1.0, k_I=1.0, k_II=np.inf, eta_v=1.0)
