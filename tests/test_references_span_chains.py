"""Vehicles on a row of decoupled spans, pviaduct_lite.references.span_chains.

The carried vehicle state, the affine span-to-span map and its geometric
convergence to the periodic steady state.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from _references_common import C_KV, V, G, M_V, M_W, K_I, K_II, ETA_V, BEAM, T, W
from pviaduct_lite.references import modal_vehicles as mv, span_chains as sc


# ------------------------------------------- a row of identical, decoupled spans
SPRUNG = dict(**BEAM, v=V, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II)
KEYS = ("z_v", "zdot_v", "d")
FAST = dict(n_modes=10, dt=T / 40)                # the vehicle needs few beam modes


def affine_span_map(kw, scale=(1e-2, 1e-1, 1e-2)):
    """One span as the affine map of the entry state s = (z_v, z_v', d) (superposition).

    The beam starts from rest on every span, so exit state = Phi s + b and
    contact force f(t) = f_b(t) + G(t) s; Phi and G from three runs with g = 0
    and one unit entry state each, b and f_b from the run from equilibrium.
    """
    r = sc.moving_sprung_mass_spans(n_spans=1, **kw)
    f_b, b = r["f"], np.array([r["vehicle_state_exit"][k] for k in KEYS])
    G, Phi = [], []
    for i, s in enumerate(scale):
        state = dict.fromkeys(KEYS, 0.0)
        state[KEYS[i]] = s
        r = sc.moving_sprung_mass_spans(n_spans=1, **{**kw, "g": 0.0}, vehicle_state=state)
        G.append(r["f"] / s)
        Phi.append([r["vehicle_state_exit"][k] / s for k in KEYS])
    return np.array(Phi).T, b, f_b, np.array(G).T


def predicted_periodicity(Phi, b, f_b, G, n_spans):
    """periodicity_history for spans 2..n_spans from the affine map (from equilibrium)."""
    s_prev, s, h = np.zeros(3), b, []
    for _ in range(2, n_spans + 1):                  # span k enters with s_(k-1)
        h.append(np.abs(G @ (s - s_prev)).max() / np.abs(f_b + G @ s).max())
        s_prev, s = s, Phi @ s + b
    return np.array(h)


@pytest.mark.parametrize("eta_v", [ETA_V, 0.0])
def test_one_span_chain_is_the_single_span(eta_v):
    kw = dict(**SPRUNG, c=C_KV, eta_v=eta_v, **FAST)
    single = mv.moving_sprung_mass(**kw)
    chain = sc.moving_sprung_mass_spans(n_spans=1, **kw)
    for key, val in single.items():
        assert np.array_equal(chain[key], val), key
    assert math.isnan(chain["periodicity"]) and chain["periodicity_history"].shape == (0,)
    keys = KEYS if eta_v > 0 else KEYS[:2]
    assert tuple(chain["vehicle_state_exit"]) == keys
    assert chain["vehicle_state_exit"]["z_v"] == single["z_v"][-1]
    # the carried state is the entry state of the next span, in the same variables
    chain2 = sc.moving_sprung_mass_spans(n_spans=2, **kw)
    nxt = mv.moving_sprung_mass(**kw, vehicle_state=chain["vehicle_state_exit"])
    for key, val in nxt.items():
        assert np.array_equal(chain2[key], val), key
    assert chain2["periodicity"] == pytest.approx(
        np.abs(nxt["f"] - single["f"]).max() / np.abs(nxt["f"]).max(), rel=1e-15)


def test_carried_state_enters_the_next_span():
    kw = dict(**SPRUNG, c=C_KV, eta_v=ETA_V, **FAST)
    r = sc.moving_sprung_mass_spans(n_spans=3, **kw)
    s = sc.moving_sprung_mass_spans(n_spans=2, **kw)["vehicle_state_exit"]
    assert all(abs(val) > 0 for val in s.values())
    # at entry: span at rest, wheel at z_w = 0 with z_w' = 0, body and node carried over
    assert r["w"][0] == 0 and r["wdot"][0] == 0 and np.all(r["q"][0] == 0)
    assert r["z_v"][0] == s["z_v"] and r["zdot_v"][0] == s["zdot_v"]
    assert r["f_V"][0] == pytest.approx(M_V * G + K_I * s["d"], rel=1e-14)
    assert r["f"][0] == pytest.approx(M_W * G + r["f_V"][0], rel=1e-14)
    # impulse-momentum over the last span: the wheel enters at rest, the body does not
    impulse = np.trapezoid(r["f"], r["t"])
    momentum = M_W * r["wdot"][-1] + M_V * (r["zdot_v"][-1] - r["zdot_v"][0])
    assert impulse == pytest.approx(W * T - momentum, rel=3e-4)      # trapezoid, dt = T/40


def test_strongly_damped_suspension_converges_geometrically():
    # a 30x stronger damper: zeta ~ 0.2 of the body on a rigid support (about the
    # largest this spring pair allows; the damper is in series with k_I)
    kw = dict(**SPRUNG, c=2e-3, eta_v=3e6, **FAST)
    Phi, b, f_b, G_t = affine_span_map(kw)
    rho = np.abs(np.linalg.eigvals(Phi)).max()
    assert 0.45 < rho < 0.6
    r8 = sc.moving_sprung_mass_spans(n_spans=8, **kw)
    r4 = sc.moving_sprung_mass_spans(n_spans=4, **kw)
    h = r8["periodicity_history"]                    # spans 2..8
    assert r4["periodicity"] == h[2] and r8["periodicity"] == h[-1]
    assert_allclose(h, predicted_periodicity(Phi, b, f_b, G_t, 8), rtol=1e-5)
    # geometric: an order of magnitude in 4 spans, at the rate of the span map
    assert np.all(np.diff(h) < 0)
    assert h[-1] < 0.1 * h[2]
    assert (h[-1] / h[2]) ** 0.25 == pytest.approx(rho, rel=0.2)
    assert np.all(np.abs(h[2:] / h[1:-1] / rho - 1) < 0.25)


#: the realistic row of spans (c = 2e-3 s): spans crossed directly in the test
N_CHAIN = 60


def test_realistic_row_of_spans_periodic_steady_state():
    kw = dict(**SPRUNG, c=2e-3, eta_v=ETA_V, n_modes=20, dt=T / 40)
    Phi, b, f_b, G_t = affine_span_map(kw)
    lam = np.linalg.eigvals(Phi)
    rho = np.abs(lam).max()
    # on the bridge the body mode decays with zeta ~ 0.027 (0.010 on a rigid support),
    # i.e. by 0.935 per span
    w_body = np.abs(np.log(lam[np.argmax(np.abs(lam))])) / T
    assert -math.log(rho) / T / w_body == pytest.approx(0.027, abs=0.003)
    assert rho == pytest.approx(0.935, abs=0.003)
    # spans needed until the periodicity measure is < 1e-6: 179 (a direct
    # 220-span chain with 30 modes gives 179 too, and 10 to 60 modes agree)
    h_pred = predicted_periodicity(Phi, b, f_b, G_t, 300)
    n_needed = 2 + int(np.argmax(h_pred < 1e-6))
    assert 170 <= n_needed <= 190
    # the largest direct chain affordable here follows that prediction
    r = sc.moving_sprung_mass_spans(n_spans=N_CHAIN, **kw)
    h = r["periodicity_history"]
    assert_allclose(h, h_pred[:N_CHAIN - 1], rtol=1e-4)
    assert 1e-3 < r["periodicity"] < 1e-2
    # the fixed point s* = (I - Phi)^-1 b is the periodic steady state: from it the
    # chain repeats itself at once, and the vehicle's momentum is periodic
    s_star = dict(zip(KEYS, np.linalg.solve(np.eye(3) - Phi, b)))
    p = sc.moving_sprung_mass_spans(n_spans=2, **kw, vehicle_state=s_star)
    assert p["periodicity"] < 1e-6
    exit_state = np.array([p["vehicle_state_exit"][k] for k in KEYS])
    assert_allclose(exit_state, list(s_star.values()), rtol=1e-6)
    # weight x period = impulse on the span + the joint's impulse on the wheel
    impulse = np.trapezoid(p["f"], p["t"]) + M_W * p["wdot"][-1]
    assert impulse == pytest.approx(W * T, rel=3e-4)


def test_moving_mass_rigid_contact_chain_repeats_the_single_span():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, n_modes=20, dt=T / 40)
    single = mv.moving_mass(**kw)
    for n in (1, 3):
        chain = sc.moving_mass_spans(n_spans=n, **kw)
        for key, val in single.items():
            assert np.array_equal(chain[key], val), key
        assert chain["vehicle_state_exit"] == {}
    assert chain["periodicity"] == 0.0
    assert np.array_equal(chain["periodicity_history"], [0.0, 0.0])
    with pytest.raises(ValueError, match=r"vehicle_state .*rigid contact"):
        mv.moving_mass(**kw, vehicle_state={"z": 0.0, "zdot": 0.0})


def test_moving_mass_contact_spring_carries_its_state():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e8, n_modes=10, dt=T / 40)
    one = sc.moving_mass_spans(n_spans=1, **kw)
    single = mv.moving_mass(**kw)
    for key, val in single.items():
        assert np.array_equal(one[key], val), key
    s = one["vehicle_state_exit"]
    assert tuple(s) == ("z", "zdot") and s["z"] == single["z"][-1]
    two = sc.moving_mass_spans(n_spans=2, **kw)
    nxt = mv.moving_mass(**kw, vehicle_state=s)
    for key, val in nxt.items():
        assert np.array_equal(two[key], val), key
    assert two["z"][0] == s["z"] and two["w"][0] == 0
    assert two["f"][0] == pytest.approx((M_V + M_W) * G + 1e8 * s["z"], rel=1e-14)
    assert 1e-3 < two["periodicity"] < 1


def test_spans_argument_errors():
    kw = dict(**SPRUNG, c=C_KV, eta_v=ETA_V)
    with pytest.raises(ValueError, match=r"n_spans = 0.*integer n_spans >= 1"):
        sc.moving_sprung_mass_spans(n_spans=0, **kw)
    with pytest.raises(ValueError,
                       match=r"vehicle_state = \['z_v'\].*keys \('z_v', 'zdot_v', 'd'\)"):
        mv.moving_sprung_mass(**kw, vehicle_state={"z_v": 0.0})
    with pytest.raises(ValueError, match=r"eta_v = 0 .*keys \('z_v', 'zdot_v'\)"):
        mv.moving_sprung_mass(**{**kw, "eta_v": 0.0}, vehicle_state=dict.fromkeys(KEYS, 0.0))
    with pytest.raises(ValueError, match=r"vehicle_state\['d'\] = nan"):
        mv.moving_sprung_mass(**kw, vehicle_state={"z_v": 0, "zdot_v": 0, "d": np.nan})
    with pytest.raises(ValueError, match=r"vehicle_state = \(0, 0\).*a contact spring"):
        sc.moving_mass_spans(n_spans=2, **BEAM, v=V, c=C_KV, M=1.0, k_c=1e6,
                             vehicle_state=(0, 0))
