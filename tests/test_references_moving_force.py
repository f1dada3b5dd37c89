"""Closed-form moving constant force (Frýba 1999, ch. 1), pviaduct_lite.references.moving_force.

Quasi-static limit, Frýba's undamped special cases (alpha = 0.5 and the
resonance alpha = 1), every damping regime, and an independent brute-force
integration of the same modal equations with scipy's solve_ivp.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from _references_common import L, EI, MU, C_KV, V, BEAM, T, F1, W1, V_CR, rel, w_static_mid
from pviaduct_lite.model import members
from pviaduct_lite.references import moving_force as mf


def daf(v, c, n_modes=200):
    """max_t w(L/2, t) / v_0 for a unit moving force, grid search then refinement."""
    t = np.linspace(0.0, 2 * L / v, 2001)
    w = mf.moving_force(L / 2, t, **BEAM, v=v, c=c, n_modes=n_modes)
    i = int(np.argmax(w))
    res = minimize_scalar(lambda s: -mf.moving_force(L / 2, s, **BEAM, v=v, c=c,
                                                      n_modes=n_modes),
                          bounds=(t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]),
                          method="bounded", options={"xatol": 1e-12})
    return -res.fun / w_static_mid(1.0), res.x


def brute_modal(v, c, n_modes, t, method):
    """The modal equations q'' + c w^2 q' + w^2 q = (2/(mu L)) sin(n pi v t/L) on [0, T],
    free afterwards, integrated numerically (solve_ivp, rtol 1e-10)."""
    om = mf.natural_frequencies(n_modes, **BEAM)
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
    om = mf.natural_frequencies(3, **BEAM)
    # Blevins' f_1 = (pi/(2 L^2)) sqrt(EI/mu), worked out by hand for this span (F1);
    # rel 1e-14: a handful of roundings of 1.1e-16 each
    assert om[0] / (2 * math.pi) == pytest.approx(F1, rel=1e-14)
    # FE eigen-solve, 40 cubic Hermite elements with consistent mass: Rayleigh-Ritz lies
    # above the exact frequencies by (n pi h / L)^4 / 1440 to leading order (2.6e-8 for
    # n = 1, 2.1e-6 for n = 3), so this resolves om_n to ~1e-10 (n = 1) .. 2e-8 (n = 3)
    n_el, n = 40, np.arange(1, 4)
    fe = 2 * math.pi * members.fe_bending_frequencies(EI, MU, L, n_el, "simply-supported", 3)
    # rtol 0.01: the next order is smaller by O((n pi h / L)^2) <= 0.06, measured <= 0.16 %
    assert_allclose(fe / om - 1, (n * math.pi / n_el) ** 4 / 1440, rtol=0.01)
    # Frýba's alpha = v / v_cr, v_cr = 2 f_1 L = 625 pi / 12 m/s by hand (V_CR), so at
    # v = 100 m/s alpha = 1200 / (625 pi) = 1.92 / pi; rel 1e-14: a handful of roundings
    assert mf.speed_parameter(V_CR, **BEAM) == pytest.approx(1.0, rel=1e-14)
    assert mf.speed_parameter(V, **BEAM) == pytest.approx(1.92 / math.pi, rel=1e-14)
    # closed form vs the static modal series sum 2F/(mu L w_n^2) sin sin (n^-4)
    a, x = 0.3 * L, np.linspace(0, L, 9)
    om = mf.natural_frequencies(400, **BEAM)
    k = np.arange(1, 401) * math.pi / L
    series = (2 / (MU * L * om ** 2) * np.sin(k * a) * np.sin(x[:, None] * k)).sum(-1)
    assert_allclose(mf.static_deflection(x, a, L=L, EI=EI), series,
                    rtol=0, atol=1e-8 * series.max())
    assert (mf.static_deflection(L / 2, L / 2, L=L, EI=EI, F=3.0)
            == pytest.approx(w_static_mid(3.0), rel=1e-14))


# ------------------------------------------------------------ moving force
@pytest.mark.parametrize("c", [0.0, C_KV])
def test_moving_force_quasi_static(c):
    v = 0.01                                       # alpha = 6e-5
    w = mf.moving_force(L / 2, L / (2 * v), **BEAM, v=v, c=c, F=2.0e5, n_modes=200)
    assert abs(w / w_static_mid(2.0e5) - 1) < 1e-4
    # anywhere under the load: the closed-form static deflection
    a = np.array([0.1, 0.37, 0.8]) * L
    w = mf.moving_force(a, a / v, **BEAM, v=v, c=c, n_modes=200)
    assert_allclose(w, mf.static_deflection(a, a, L=L, EI=EI),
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
    w_exit = mf.moving_force(L / 2, T * V / V_CR, **BEAM, v=V_CR, c=0.0, n_modes=1)
    assert w_exit == pytest.approx(L ** 3 / (math.pi ** 3 * EI), rel=1e-12)
    # continuous through the resonance (no 0/0 in the closed form)
    t = np.linspace(0, 3 * L / V_CR, 301)
    q0 = mf.moving_force_modal(t, **BEAM, v=V_CR, c=0.0, n_modes=3)
    for eps in (1e-7, -1e-7):
        q1 = mf.moving_force_modal(t * (1 - eps), **BEAM, v=V_CR * (1 + eps), c=0.0, n_modes=3)
        assert rel(q1, q0) < 1e-5


@pytest.mark.parametrize("v, c, n_modes, method", [
    (0.5 * V_CR, 0.0, 10, "DOP853"),     # undamped, Frýba's alpha = 0.5
    (V, C_KV, 20, "Radau"),              # modes 1-11 underdamped, 12-20 overdamped
])
def test_moving_force_brute_force(v, c, n_modes, method):
    zeta = 0.5 * c * mf.natural_frequencies(n_modes, **BEAM)
    if c > 0:
        assert zeta.min() < 1 < zeta.max()
    t = np.linspace(0.0, 2 * L / v, 241)            # crossing and free vibration
    q_num = brute_modal(v, c, n_modes, t, method)
    q = mf.moving_force_modal(t, **BEAM, v=v, c=c, n_modes=n_modes)
    for x in (L / 2, L / 4):
        phi = np.sin(np.arange(1, n_modes + 1) * math.pi * x / L)
        assert rel(q @ phi, q_num @ phi) < 1e-8
    assert rel(q[:, 0], q_num[:, 0]) < 1e-8
    # moving_force itself against the brute force, x and t broadcast to a (3, nt) grid
    # (replaces a comparison with its own modal sum); 1e-8 as for the modal sums above:
    # solve_ivp at rtol 1e-10 (measured agreement 2e-11), far below any modelling error
    x = np.array([L / 2, L / 4, 0.9 * L])[:, None]
    w = mf.moving_force(x, t, **BEAM, v=v, c=c, n_modes=n_modes)
    assert rel(w, np.sin(np.arange(1, n_modes + 1) * math.pi * x / L) @ q_num.T) < 1e-8


def test_critical_and_overdamped_modes_are_continuous():
    om = mf.natural_frequencies(3, **BEAM)
    c_crit = 2 / om[2]                               # zeta_3 = 1 (to rounding)
    t = np.linspace(0, 2 * T, 201)
    q0 = mf.moving_force_modal(t, **BEAM, v=V, c=c_crit, n_modes=3)
    for f in (1 + 1e-9, 1 - 1e-9, 1 + 1e-6):
        q1 = mf.moving_force_modal(t, **BEAM, v=V, c=c_crit * f, n_modes=3)
        assert rel(q1[:, 2], q0[:, 2]) < 10 * abs(f - 1) + 1e-12
    q_num = brute_modal(V, c_crit, 3, t, "Radau")
    assert rel(q0[:, 2], q_num[:, 2]) < 1e-8
    # strongly overdamped high mode (zeta ~ 320): quasi-static, finite, decays after exit
    q = mf.moving_force_modal(t, **BEAM, v=V, c=C_KV, n_modes=200)[:, -1]
    assert np.all(np.isfinite(q))
    qs = 2 / (MU * L * mf.natural_frequencies(200, **BEAM)[-1] ** 2)
    assert np.abs(q).max() < 1.01 * qs and abs(q[-1]) < 1e-6 * qs


def test_damping_reduces_the_maximum():
    for alpha in (0.25, 0.5, 1.0):
        d = [daf(alpha * V_CR, c, n_modes=60)[0] for c in (0.0, C_KV, 3 * C_KV)]
        assert d[0] > d[1] > d[2] > 1.0


def test_free_vibration_after_exit():
    t = T + np.array([-1e-9, 0.0, 1e-9])
    w = mf.moving_force(L / 2, t, **BEAM, v=V, c=C_KV)
    assert np.ptp(w) < 1e-6 * abs(w[1])
    # undamped: after exit mode 1 is periodic with 2 pi / w1
    per = 2 * math.pi / W1
    s = T + 0.1 * per + per * np.arange(4)
    q = mf.moving_force_modal(s, **BEAM, v=V, c=0.0, n_modes=2)[:, 0]
    assert_allclose(q, q[0], rtol=1e-10)
    # damped: it decays; no response before entry
    q = mf.moving_force_modal([T + 0.5, T + 200.0], **BEAM, v=V, c=C_KV, n_modes=5)
    assert np.abs(q[1]).max() < 1e-6 * np.abs(q[0]).max()
    assert mf.moving_force(0.3 * L, -1.0, **BEAM, v=V, c=C_KV) == 0.0
    # (the shape-only check of the broadcasting of x and t was removed: the broadcast
    # result is compared with the brute force in test_moving_force_brute_force)


def test_moving_force_argument_errors():
    with pytest.raises(ValueError, match=r"x .*0 <= x <= L"):
        mf.moving_force(L + 1, 0.1, **BEAM, v=V, c=C_KV)
    with pytest.raises(ValueError, match=r"c = -1.*0 <= c"):
        mf.moving_force(1.0, 0.1, **BEAM, v=V, c=-1)
    with pytest.raises(ValueError, match=r"v = 0.*0 < v"):
        mf.moving_force(1.0, 0.1, **BEAM, v=0, c=C_KV)
    with pytest.raises(ValueError, match=r"n_modes = 0.*integer n_modes >= 1"):
        mf.moving_force(1.0, 0.1, **BEAM, v=V, c=C_KV, n_modes=0)
    with pytest.raises(ValueError, match=r"EI = -1"):
        mf.natural_frequencies(2, L=L, EI=-1, mu=MU)
