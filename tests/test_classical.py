"""Classical single-span references (Frýba 1999, ch. 1): moving force, mass, sprung mass.

Moving force: quasi-static limit, Frýba's undamped special cases (alpha = 0.5
and the resonance alpha = 1), every damping regime, and an independent
brute-force integration of the same modal equations with scipy's solve_ivp.
Moving mass / sprung mass: slow-speed limit, vanishing mass, stiff-spring and
stiff-contact limits, and the impulse-momentum balance of the contact force.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from pviaduct_lite import classical as cl

# realistic span and vehicle (SI)
L, EI, MU = 32.0, 4e10 * 1.6875, 2700 * 9.0
C_KV, V, G = 1e-3, 100.0, 9.81
M_V = 1.5552e5
M_W = M_V / 8
K_I = K_II = 2e7
ETA_V = 1e5
BEAM = dict(L=L, EI=EI, mu=MU)
T = L / V                                        # crossing time, s
W = (M_V + M_W) * G                              # vehicle weight, N
W1 = cl.natural_frequencies(1, **BEAM)[0]        # rad/s
V_CR = W1 * L / math.pi                          # Frýba's critical speed 2 f_1 L


def w_static_mid(F):
    """F L^3 / (48 EI): Frýba's v_0."""
    return F * L ** 3 / (48 * EI)


def rel(a, b):
    """max |a - b| / max |b|."""
    return np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b))


def daf(v, c, n_modes=200):
    """max_t w(L/2, t) / v_0 for a unit moving force, grid search then refinement."""
    t = np.linspace(0.0, 2 * L / v, 2001)
    w = cl.moving_force(L / 2, t, **BEAM, v=v, c=c, n_modes=n_modes)
    i = int(np.argmax(w))
    res = minimize_scalar(lambda s: -cl.moving_force(L / 2, s, **BEAM, v=v, c=c,
                                                      n_modes=n_modes),
                          bounds=(t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]),
                          method="bounded", options={"xatol": 1e-12})
    return -res.fun / w_static_mid(1.0), res.x


def brute_modal(v, c, n_modes, t, method):
    """The modal equations q'' + c w^2 q' + w^2 q = (2/(mu L)) sin(n pi v t/L) on [0, T],
    free afterwards, integrated numerically (solve_ivp, rtol 1e-10)."""
    om = cl.natural_frequencies(n_modes, **BEAM)
    n = np.arange(1, n_modes + 1)
    T_ = L / v
    J = np.block([[np.zeros((n_modes, n_modes)), np.eye(n_modes)],
                  [-np.diag(om ** 2), -np.diag(c * om ** 2)]])

    def rhs(s, y, on):
        load = 2.0 / (MU * L) * np.sin(n * np.pi * v * s / L) if on else 0.0 * n
        return J @ y + np.concatenate([0.0 * n, load])

    kw = dict(method=method, rtol=1e-10, atol=1e-18)
    if method != "DOP853":
        kw["jac"] = J
    t_on, t_off = t[t < T_], t[t >= T_]
    s1 = solve_ivp(rhs, (0.0, T_), np.zeros(2 * n_modes), args=(True,),
                   t_eval=np.append(t_on, T_), **kw)
    s2 = solve_ivp(rhs, (T_, t[-1]), s1.y[:, -1], args=(False,), t_eval=t_off, **kw)
    assert s1.success and s2.success
    return np.concatenate([s1.y[:n_modes, :-1].T, s2.y[:n_modes].T])


# ----------------------------------------------------------------- helpers
def test_helpers_and_static_series():
    om = cl.natural_frequencies(3, **BEAM)
    assert_allclose(om, np.array([1, 4, 9]) * (math.pi / L) ** 2 * math.sqrt(EI / MU), rtol=1e-15)
    assert cl.speed_parameter(V_CR, **BEAM) == pytest.approx(1.0, rel=1e-15)
    # closed form vs the static modal series sum 2F/(mu L w_n^2) sin sin (n^-4)
    a, x = 0.3 * L, np.linspace(0, L, 9)
    om = cl.natural_frequencies(400, **BEAM)
    k = np.arange(1, 401) * math.pi / L
    series = (2 / (MU * L * om ** 2) * np.sin(k * a) * np.sin(x[:, None] * k)).sum(-1)
    assert_allclose(cl.static_deflection(x, a, L=L, EI=EI), series,
                    rtol=0, atol=1e-8 * series.max())
    assert (cl.static_deflection(L / 2, L / 2, L=L, EI=EI, F=3.0)
            == pytest.approx(w_static_mid(3.0), rel=1e-14))


# ------------------------------------------------------------ moving force
@pytest.mark.parametrize("c", [0.0, C_KV])
def test_moving_force_quasi_static(c):
    v = 0.01                                       # alpha = 6e-5
    w = cl.moving_force(L / 2, L / (2 * v), **BEAM, v=v, c=c, F=2.0e5, n_modes=200)
    assert abs(w / w_static_mid(2.0e5) - 1) < 1e-4
    # anywhere under the load: the closed-form static deflection
    a = np.array([0.1, 0.37, 0.8]) * L
    w = cl.moving_force(a, a / v, **BEAM, v=v, c=c, n_modes=200)
    assert_allclose(w, cl.static_deflection(a, a, L=L, EI=EI),
                    rtol=0, atol=1e-4 * w_static_mid(1.0))


def test_undamped_alpha_half_fryba():
    v = 0.5 * V_CR
    d, t_max = daf(v, 0.0)
    # Frýba §1.4.1: the dynamic coefficient is about 1.7 at alpha = 0.5
    assert 1.69 < d < 1.72
    # one mode (Frýba §1.3.2): w/v_0 = (96/pi^4)(sin Wt - alpha sin w1 t)/(1 - alpha^2),
    # at alpha = 1/2 maximal at W t = 2 pi/3 (v t = 2L/3) with the value (96/pi^4) sqrt 3
    d1, t1 = daf(v, 0.0, n_modes=1)
    assert d1 == pytest.approx(96 / math.pi ** 4 * math.sqrt(3), rel=1e-10)
    assert v * t1 / L == pytest.approx(2 / 3, rel=1e-6)
    assert v * t_max / L == pytest.approx(2 / 3, abs=0.01)


def test_undamped_resonance_alpha_one():
    # alpha = 1, one mode: q = P (sin wt - wt cos wt) / (2 w^2); at exit w(L/2) = F L^3/(pi^3 EI)
    w_exit = cl.moving_force(L / 2, T * V / V_CR, **BEAM, v=V_CR, c=0.0, n_modes=1)
    assert w_exit == pytest.approx(L ** 3 / (math.pi ** 3 * EI), rel=1e-12)
    # continuous through the resonance (no 0/0 in the closed form)
    t = np.linspace(0, 3 * L / V_CR, 301)
    q0 = cl.moving_force_modal(t, **BEAM, v=V_CR, c=0.0, n_modes=3)
    for eps in (1e-7, -1e-7):
        q1 = cl.moving_force_modal(t * (1 - eps), **BEAM, v=V_CR * (1 + eps), c=0.0, n_modes=3)
        assert rel(q1, q0) < 1e-5


@pytest.mark.parametrize("v, c, n_modes, method", [
    (0.5 * V_CR, 0.0, 10, "DOP853"),     # undamped, Frýba's alpha = 0.5
    (V, C_KV, 20, "Radau"),              # modes 1-11 underdamped, 12-20 overdamped
])
def test_moving_force_brute_force(v, c, n_modes, method):
    zeta = 0.5 * c * cl.natural_frequencies(n_modes, **BEAM)
    if c > 0:
        assert zeta.min() < 1 < zeta.max()
    t = np.linspace(0.0, 2 * L / v, 241)            # crossing and free vibration
    q_num = brute_modal(v, c, n_modes, t, method)
    q = cl.moving_force_modal(t, **BEAM, v=v, c=c, n_modes=n_modes)
    for x in (L / 2, L / 4):
        phi = np.sin(np.arange(1, n_modes + 1) * math.pi * x / L)
        assert rel(q @ phi, q_num @ phi) < 1e-8
    assert rel(q[:, 0], q_num[:, 0]) < 1e-8
    # moving_force is that series
    w = cl.moving_force(L / 2, t, **BEAM, v=v, c=c, n_modes=n_modes)
    assert_allclose(w, q @ np.sin(np.arange(1, n_modes + 1) * math.pi / 2), rtol=1e-13, atol=1e-25)


def test_critical_and_overdamped_modes_are_continuous():
    om = cl.natural_frequencies(3, **BEAM)
    c_crit = 2 / om[2]                               # zeta_3 = 1 (to rounding)
    t = np.linspace(0, 2 * T, 201)
    q0 = cl.moving_force_modal(t, **BEAM, v=V, c=c_crit, n_modes=3)
    for f in (1 + 1e-9, 1 - 1e-9, 1 + 1e-6):
        q1 = cl.moving_force_modal(t, **BEAM, v=V, c=c_crit * f, n_modes=3)
        assert rel(q1[:, 2], q0[:, 2]) < 10 * abs(f - 1) + 1e-12
    q_num = brute_modal(V, c_crit, 3, t, "Radau")
    assert rel(q0[:, 2], q_num[:, 2]) < 1e-8
    # strongly overdamped high mode (zeta ~ 320): quasi-static, finite, decays after exit
    q = cl.moving_force_modal(t, **BEAM, v=V, c=C_KV, n_modes=200)[:, -1]
    assert np.all(np.isfinite(q))
    qs = 2 / (MU * L * cl.natural_frequencies(200, **BEAM)[-1] ** 2)
    assert np.abs(q).max() < 1.01 * qs and abs(q[-1]) < 1e-6 * qs


def test_damping_reduces_the_maximum():
    for alpha in (0.25, 0.5, 1.0):
        d = [daf(alpha * V_CR, c, n_modes=60)[0] for c in (0.0, C_KV, 3 * C_KV)]
        assert d[0] > d[1] > d[2] > 1.0


def test_free_vibration_after_exit():
    t = T + np.array([-1e-9, 0.0, 1e-9])
    w = cl.moving_force(L / 2, t, **BEAM, v=V, c=C_KV)
    assert np.ptp(w) < 1e-6 * abs(w[1])
    # undamped: after exit mode 1 is periodic with 2 pi / w1
    per = 2 * math.pi / W1
    s = T + 0.1 * per + per * np.arange(4)
    q = cl.moving_force_modal(s, **BEAM, v=V, c=0.0, n_modes=2)[:, 0]
    assert_allclose(q, q[0], rtol=1e-10)
    # damped: it decays; no response before entry
    q = cl.moving_force_modal([T + 0.5, T + 200.0], **BEAM, v=V, c=C_KV, n_modes=5)
    assert np.abs(q[1]).max() < 1e-6 * np.abs(q[0]).max()
    assert cl.moving_force(0.3 * L, -1.0, **BEAM, v=V, c=C_KV) == 0.0
    # broadcasting of x and t
    assert cl.moving_force(np.linspace(0, L, 5)[:, None], np.linspace(0, 2 * T, 7), **BEAM,
                           v=V, c=C_KV, n_modes=20).shape == (5, 7)


def test_moving_force_argument_errors():
    with pytest.raises(ValueError, match=r"x .*0 <= x <= L"):
        cl.moving_force(L + 1, 0.1, **BEAM, v=V, c=C_KV)
    with pytest.raises(ValueError, match=r"c = -1.*0 <= c"):
        cl.moving_force(1.0, 0.1, **BEAM, v=V, c=-1)
    with pytest.raises(ValueError, match=r"v = 0.*0 < v"):
        cl.moving_force(1.0, 0.1, **BEAM, v=0, c=C_KV)
    with pytest.raises(ValueError, match=r"n_modes = 0.*integer n_modes >= 1"):
        cl.moving_force(1.0, 0.1, **BEAM, v=V, c=C_KV, n_modes=0)
    with pytest.raises(ValueError, match=r"EI = -1"):
        cl.natural_frequencies(2, L=L, EI=-1, mu=MU)


# ---------------------------------------------------- moving (sprung) mass
@pytest.fixture(scope="module")
def mm():
    """Rigid moving mass M = M_v + M_w, realistic crossing."""
    return cl.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W)


@pytest.fixture(scope="module")
def mss():
    return cl.moving_sprung_mass(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=K_I,
                                 k_II=K_II, eta_v=ETA_V)


def test_slow_speed_static_limit():
    # alpha = 0.003; c = 1e-2 s damps the entry transient of the mass-loaded
    # first mode within the crossing (the quasi-static limit does not depend on c)
    v, c = 0.5, 1e-2
    r = cl.moving_mass(**BEAM, v=v, c=c, M=M_V + M_W)
    s = cl.moving_sprung_mass(**BEAM, v=v, c=c, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II,
                              eta_v=ETA_V)
    for out in (r, s):
        i = out["t"].size // 2
        assert out["x"][i] == pytest.approx(L / 2, rel=1e-12)
        assert np.abs(out["f"] / W - 1).max() < 1e-4
        assert abs(out["w"][i] / w_static_mid(W) - 1) < 1e-4
        ws = cl.static_deflection(out["x"], out["x"], L=L, EI=EI, F=W)
        assert np.abs(out["w"] - ws).max() < 1e-3 * w_static_mid(W)
    assert np.abs(s["f_V"] / (M_V * G) - 1).max() < 1e-4


def test_small_mass_is_a_moving_force():
    M = 1e-4 * MU * L
    r = cl.moving_mass(**BEAM, v=V, c=C_KV, M=M, t_end=2 * T)
    on = r["t"] <= T
    wf = cl.moving_force(r["x"][on], r["t"][on], **BEAM, v=V, c=C_KV, F=M * G, n_modes=60)
    assert rel(r["w"][on], wf) < 1e-3
    assert np.abs(r["f"][on] / (M * G) - 1).max() < 1e-3
    # free vibration after the exit (closed form from the exit state)
    wm = cl.moving_force(L / 2, r["t"], **BEAM, v=V, c=C_KV, F=M * G, n_modes=60)
    assert rel(r["w_mid"], wm) < 1e-3
    assert np.all(r["f"][~on] == 0) and np.all(np.isnan(r["w"][~on]))


def test_stiff_contact_spring_is_rigid_contact(mm):
    r11 = cl.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e11)
    r = cl.moving_mass(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e12)
    err = rel(r["w"], mm["w"])
    assert err < 1e-4
    assert rel(r11["w"], mm["w"]) / err == pytest.approx(10, rel=0.05)    # O(1/k_c)
    # f: after the fast initial contact transient of the rigid model (~1e-3 s)
    late = r["t"] > 0.05 * T
    assert np.abs(r["f"] - mm["f"])[late].max() < 5e-3 * W
    # the contact spring compresses by (f - M g)/k_c only
    assert r["z"][0] == 0 and np.abs(r["z"] - r["w"]).max() < W / 1e12


def test_stiff_suspension_is_a_moving_mass(mm):
    s = cl.moving_sprung_mass(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=1e12, k_II=1e12,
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
        assert out["f"][0] == pytest.approx(W, rel=1e-12)         # starts in equilibrium
    assert mss["f_V"][0] == pytest.approx(M_V * G, rel=1e-12)
    # the vehicle's inertia changes the response, the suspension filters it
    assert np.abs(mm["f"] / W - 1).max() > np.abs(mss["f"] / W - 1).max()
    assert 1.0 < mss["w_mid"].max() / w_static_mid(W) < mm["w_mid"].max() / w_static_mid(W)


def test_no_damper_means_springs_in_series(mss):
    kw = dict(**BEAM, v=V, c=C_KV, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II)
    s0 = cl.moving_sprung_mass(**kw, eta_v=0.0)
    s1 = cl.moving_sprung_mass(**kw, eta_v=1.0)      # node relaxes at 4e7 1/s
    assert np.abs(s0["f"] - s1["f"]).max() < 1e-5 * W
    assert np.abs(s0["f_V"] - s1["f_V"]).max() < 1e-5 * W
    assert rel(s0["w"], s1["w"]) < 1e-6
    assert rel(s0["w"], mss["w"]) > 1e-4          # the damper does matter


def test_integrators_agree():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, n_modes=20, rtol=1e-10)
    ref = cl.moving_mass(**kw)                        # BDF
    for method in ("LSODA", "Radau"):
        r = cl.moving_mass(**kw, method=method)
        assert rel(r["w"], ref["w"]) < 1e-7
        assert np.abs(r["f"] - ref["f"]).max() < 1e-5 * W


def test_moving_mass_argument_errors():
    kw = dict(**BEAM, v=V, c=C_KV)
    with pytest.raises(ValueError, match=r"k_c = 0.*0 < k_c <= inf"):
        cl.moving_mass(**kw, M=1.0, k_c=0.0)
    with pytest.raises(ValueError, match=r"M = -1.*0 < M"):
        cl.moving_mass(**kw, M=-1.0)
    with pytest.raises(ValueError, match=r"dt = 1.*0 < dt <= L/\(2 v\)"):
        cl.moving_mass(**kw, M=1.0, dt=1.0)
    with pytest.raises(ValueError, match=r"rtol = 0.1 .*1e-13 <= rtol <= 1e-3"):
        cl.moving_mass(**kw, M=1.0, rtol=0.1)
    with pytest.raises(ValueError, match=r"method = 'RK45'"):
        cl.moving_mass(**kw, M=1.0, method="RK45")
    with pytest.raises(ValueError, match=r"eta_v = -1.*0 <= eta_v"):
        cl.moving_sprung_mass(**kw, M_w=1.0, M_v=1.0, k_I=1.0, k_II=1.0, eta_v=-1.0)
    with pytest.raises(ValueError, match=r"k_II = inf"):
        cl.moving_sprung_mass(**kw, M_w=1.0, M_v=1.0, k_I=1.0, k_II=np.inf, eta_v=1.0)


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
    r = cl.moving_sprung_mass_spans(n_spans=1, **kw)
    f_b, b = r["f"], np.array([r["vehicle_state_exit"][k] for k in KEYS])
    G, Phi = [], []
    for i, s in enumerate(scale):
        state = dict.fromkeys(KEYS, 0.0)
        state[KEYS[i]] = s
        r = cl.moving_sprung_mass_spans(n_spans=1, **{**kw, "g": 0.0}, vehicle_state=state)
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
    single = cl.moving_sprung_mass(**kw)
    chain = cl.moving_sprung_mass_spans(n_spans=1, **kw)
    for key, val in single.items():
        assert np.array_equal(chain[key], val), key
    assert math.isnan(chain["periodicity"]) and chain["periodicity_history"].shape == (0,)
    keys = KEYS if eta_v > 0 else KEYS[:2]
    assert tuple(chain["vehicle_state_exit"]) == keys
    assert chain["vehicle_state_exit"]["z_v"] == single["z_v"][-1]
    # the carried state is the entry state of the next span, in the same variables
    chain2 = cl.moving_sprung_mass_spans(n_spans=2, **kw)
    nxt = cl.moving_sprung_mass(**kw, vehicle_state=chain["vehicle_state_exit"])
    for key, val in nxt.items():
        assert np.array_equal(chain2[key], val), key
    assert chain2["periodicity"] == pytest.approx(
        np.abs(nxt["f"] - single["f"]).max() / np.abs(nxt["f"]).max(), rel=1e-15)


def test_carried_state_enters_the_next_span():
    kw = dict(**SPRUNG, c=C_KV, eta_v=ETA_V, **FAST)
    r = cl.moving_sprung_mass_spans(n_spans=3, **kw)
    s = cl.moving_sprung_mass_spans(n_spans=2, **kw)["vehicle_state_exit"]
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
    r8 = cl.moving_sprung_mass_spans(n_spans=8, **kw)
    r4 = cl.moving_sprung_mass_spans(n_spans=4, **kw)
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
    r = cl.moving_sprung_mass_spans(n_spans=N_CHAIN, **kw)
    h = r["periodicity_history"]
    assert_allclose(h, h_pred[:N_CHAIN - 1], rtol=1e-4)
    assert 1e-3 < r["periodicity"] < 1e-2
    # the fixed point s* = (I - Phi)^-1 b is the periodic steady state: from it the
    # chain repeats itself at once, and the vehicle's momentum is periodic
    s_star = dict(zip(KEYS, np.linalg.solve(np.eye(3) - Phi, b)))
    p = cl.moving_sprung_mass_spans(n_spans=2, **kw, vehicle_state=s_star)
    assert p["periodicity"] < 1e-6
    exit_state = np.array([p["vehicle_state_exit"][k] for k in KEYS])
    assert_allclose(exit_state, list(s_star.values()), rtol=1e-6)
    # weight x period = impulse on the span + the joint's impulse on the wheel
    impulse = np.trapezoid(p["f"], p["t"]) + M_W * p["wdot"][-1]
    assert impulse == pytest.approx(W * T, rel=3e-4)


def test_moving_mass_rigid_contact_chain_repeats_the_single_span():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, n_modes=20, dt=T / 40)
    single = cl.moving_mass(**kw)
    for n in (1, 3):
        chain = cl.moving_mass_spans(n_spans=n, **kw)
        for key, val in single.items():
            assert np.array_equal(chain[key], val), key
        assert chain["vehicle_state_exit"] == {}
    assert chain["periodicity"] == 0.0
    assert np.array_equal(chain["periodicity_history"], [0.0, 0.0])
    with pytest.raises(ValueError, match=r"vehicle_state .*rigid contact"):
        cl.moving_mass(**kw, vehicle_state={"z": 0.0, "zdot": 0.0})


def test_moving_mass_contact_spring_carries_its_state():
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e8, n_modes=10, dt=T / 40)
    one = cl.moving_mass_spans(n_spans=1, **kw)
    single = cl.moving_mass(**kw)
    for key, val in single.items():
        assert np.array_equal(one[key], val), key
    s = one["vehicle_state_exit"]
    assert tuple(s) == ("z", "zdot") and s["z"] == single["z"][-1]
    two = cl.moving_mass_spans(n_spans=2, **kw)
    nxt = cl.moving_mass(**kw, vehicle_state=s)
    for key, val in nxt.items():
        assert np.array_equal(two[key], val), key
    assert two["z"][0] == s["z"] and two["w"][0] == 0
    assert two["f"][0] == pytest.approx((M_V + M_W) * G + 1e8 * s["z"], rel=1e-14)
    assert 1e-3 < two["periodicity"] < 1


def test_spans_argument_errors():
    kw = dict(**SPRUNG, c=C_KV, eta_v=ETA_V)
    with pytest.raises(ValueError, match=r"n_spans = 0.*integer n_spans >= 1"):
        cl.moving_sprung_mass_spans(n_spans=0, **kw)
    with pytest.raises(ValueError,
                       match=r"vehicle_state = \['z_v'\].*keys \('z_v', 'zdot_v', 'd'\)"):
        cl.moving_sprung_mass(**kw, vehicle_state={"z_v": 0.0})
    with pytest.raises(ValueError, match=r"eta_v = 0 .*keys \('z_v', 'zdot_v'\)"):
        cl.moving_sprung_mass(**{**kw, "eta_v": 0.0}, vehicle_state=dict.fromkeys(KEYS, 0.0))
    with pytest.raises(ValueError, match=r"vehicle_state\['d'\] = nan"):
        cl.moving_sprung_mass(**kw, vehicle_state={"z_v": 0, "zdot_v": 0, "d": np.nan})
    with pytest.raises(ValueError, match=r"vehicle_state = \(0, 0\).*a contact spring"):
        cl.moving_mass_spans(n_spans=2, **BEAM, v=V, c=C_KV, M=1.0, k_c=1e6,
                             vehicle_state=(0, 0))
