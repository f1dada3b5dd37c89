"""Vehicles on a row of decoupled spans, pviaduct_lite.references.span_chains.

The carried vehicle state, the affine span-to-span map and its geometric
convergence to the periodic steady state.
"""

import math

import numpy as np
import pytest
from numpy.typing import NDArray
from numpy.testing import assert_allclose
from scipy.integrate import simpson

from _references_common import C_KV, V, G, M_V, M_W, K_I, K_II, ETA_V, BEAM, T, W, rel
from pviaduct_lite.references import modal_vehicles as mv, span_chains as sc


# ------------------------------------------- a row of identical, decoupled spans
SPRUNG = dict(**BEAM, v=V, M_w=M_W, M_v=M_V, k_I=K_I, k_II=K_II)
KEYS = ("z_v", "zdot_v", "d")
FAST = dict(n_modes=10, dt=T / 40)                # the vehicle needs few beam modes


def affine_span_map(kw, chain=sc.moving_sprung_mass_spans, keys=KEYS,
                    scale=(1e-2, 1e-1, 1e-2)):
    """One span as the affine map of the entry state s, e.g. (z_v, z_v', d) (superposition).

    The beam starts from rest on every span, so exit state = Phi s + b and
    contact force f(t) = f_b(t) + G(t) s; Phi and G from runs with g = 0
    and one unit entry state each, b and f_b from the run from equilibrium
    (returned last: the first span of a chain).
    """
    base = chain(n_spans=1, **kw)
    f_b, b = base["f"], np.array([base["vehicle_state_exit"][k] for k in keys])
    G, Phi = [], []
    for i, s in enumerate(scale):
        state = dict.fromkeys(keys, 0.0)
        state[keys[i]] = s
        r = chain(n_spans=1, **{**kw, "g": 0.0}, vehicle_state=state)
        G.append(r["f"] / s)
        Phi.append([r["vehicle_state_exit"][k] / s for k in keys])
    return np.array(Phi).T, b, f_b, np.array(G).T, base


def predicted_periodicity(Phi, b, f_b, G, n_spans):
    """periodicity_history for spans 2..n_spans from the affine map (from equilibrium)."""
    s_prev, s, h = np.zeros_like(b), b, []
    for _ in range(2, n_spans + 1):                  # span k enters with s_(k-1)
        h.append(np.abs(G @ (s - s_prev)).max() / np.abs(f_b + G @ s).max())
        s_prev, s = s, Phi @ s + b
    return np.array(h)


def test_chain_without_damper_is_the_fast_damper_limit():
    # Replaces the comparison of a one-span chain with the single-span function (the same
    # call) and of periodicity with its own formula.  eta_v = 0 carries (z_v, z_v') only,
    # eta_v > 0 also the node state d; as eta_v -> 0 the node follows at once and the
    # second chain must tend to the first (limit case), span 2 included.
    kw = dict(**SPRUNG, c=C_KV, **FAST)
    s0 = sc.moving_sprung_mass_spans(n_spans=2, **kw, eta_v=0.0)
    s1 = sc.moving_sprung_mass_spans(n_spans=2, **kw, eta_v=1.0)   # node relaxes at 4e7 1/s
    # the node lags by tau = eta_v / (k_I + k_II) = 2.5e-8 s: omega tau < 4e-5 of the
    # dynamic force (0.14 W here) up to the highest beam mode (1.6e3 rad/s), so < 1e-5 W
    assert np.abs(s0["f"] - s1["f"]).max() < 1e-5 * W
    assert np.abs(s0["f_V"] - s1["f_V"]).max() < 1e-5 * W
    assert rel(s0["w"], s1["w"]) < 1e-5              # w responds to f: the same 1e-5
    # the carried body state is driven by that dynamic force: 1e-5 W / 0.14 W < 1e-4
    for k in ("z_v", "zdot_v"):
        assert s0["vehicle_state_exit"][k] == pytest.approx(s1["vehicle_state_exit"][k],
                                                            rel=1e-4)
    # the carried state changes span 2 by ~0.13 of max f (periodicity); that change,
    # known to 2e-5 W (1e-5 W per span), agrees to 2e-5 / 0.13 < 2e-4
    assert s0["periodicity"] == pytest.approx(s1["periodicity"], rel=2e-4)


def test_carried_state_enters_the_next_span():
    kw = dict(**SPRUNG, c=C_KV, eta_v=ETA_V, **FAST)
    r = sc.moving_sprung_mass_spans(n_spans=3, **kw)
    p = sc.moving_sprung_mass_spans(n_spans=2, **kw)              # span 2, before the joint
    s = p["vehicle_state_exit"]
    assert all(abs(val) > 0 for val in s.values())
    # (the entry values w = w' = q = 0, f_V = M_v g + k_I d, f = M_w g + f_V and the
    # equality of the entry state with s were removed: they are the beam's rest state and
    # the code's own formulas; the joint is checked from both sides instead)
    # the suspension force is continuous through the joint (neither the node nor the
    # wheel, z_w = 0 on the support, jumps); rel 1e-14: the same state, one multiply-add
    assert r["f_V"][0] == pytest.approx(p["f_V"][-1], rel=1e-14)
    # body displacement over spans 2 and 3 = integral of its velocity (Simpson, 40
    # intervals per span); 1e-4: (omega dt)^4/180 < 1e-6 for the body (8 rad/s), the
    # suspension passes some beam-frequency content (measured 7e-6); a lost z_v would be
    # ~1 relative
    dz = simpson(p["zdot_v"], x=p["t"]) + simpson(r["zdot_v"], x=r["t"])
    assert dz == pytest.approx(r["z_v"][-1] - p["z_v"][0], rel=1e-4)
    # momentum over spans 2 and 3, the joint included: the joint takes the wheel's momentum
    # M_w wdot(T) and the wheel enters each span at rest; 3e-4 as below (trapezoid,
    # dt = T/40), i.e. 330 N s against the body's carried momentum M_v z_v' = 9e3 N s
    impulse = np.trapezoid(p["f"], p["t"]) + np.trapezoid(r["f"], r["t"]) + M_W * p["wdot"][-1]
    momentum = M_W * r["wdot"][-1] + M_V * (r["zdot_v"][-1] - p["zdot_v"][0])
    assert impulse == pytest.approx(2 * W * T - momentum, rel=3e-4)
    # impulse-momentum over the last span: the wheel enters at rest, the body does not
    impulse = np.trapezoid(r["f"], r["t"])
    momentum = M_W * r["wdot"][-1] + M_V * (r["zdot_v"][-1] - r["zdot_v"][0])
    assert impulse == pytest.approx(W * T - momentum, rel=3e-4)      # trapezoid, dt = T/40


def test_strongly_damped_suspension_converges_geometrically():
    # a 30x stronger damper: zeta ~ 0.2 of the body on a rigid support (about the
    # largest this spring pair allows; the damper is in series with k_I)
    kw = dict(**SPRUNG, c=2e-3, eta_v=3e6, **FAST)
    Phi, b, f_b, G_t, _ = affine_span_map(kw)
    rho = np.abs(np.linalg.eigvals(Phi)).max()
    assert 0.45 < rho < 0.6
    r8 = sc.moving_sprung_mass_spans(n_spans=8, **kw)
    h = r8["periodicity_history"]                    # spans 2..8
    h_pred = predicted_periodicity(Phi, b, f_b, G_t, 8)
    # chain and superposition from single spans, all at rtol 1e-9, agree to ~1e-8
    # (measured); 1e-5 is still far below the change of h from span to span (> 40 %)
    assert_allclose(h, h_pred, rtol=1e-5)
    # the reported periodicity is the change into the last span, by superposition (replaces
    # periodicity == history[-1] and a 4-span chain against history[2], equal by
    # construction); rtol as for the history
    assert r8["periodicity"] == pytest.approx(h_pred[-1], rel=1e-5)
    # geometric: an order of magnitude in 4 spans, at the rate of the span map
    assert np.all(np.diff(h) < 0)
    assert h[-1] < 0.1 * h[2]
    assert (h[-1] / h[2]) ** 0.25 == pytest.approx(rho, rel=0.2)
    assert np.all(np.abs(h[2:] / h[1:-1] / rho - 1) < 0.25)


#: the realistic row of spans (c = 2e-3 s): spans crossed directly in the test
N_CHAIN = 60


def suspension_multipliers(eta_v: float) -> NDArray:
    """The span-to-span multipliers e^{s T} of the MSS on a rigid path, by hand.

    With the wheel held (z_w = 0), the massless node between k_I and (k_II || eta_v)
    gives (k_I + k_II + eta_v s) Z_i = (k_II + eta_v s) Z_v, and the body
    M_v s^2 Z_v = -k_I Z_i, so the roots s of the cubic

        eta_v M_v s^3 + M_v (k_I + k_II) s^2 + eta_v k_I s + k_I k_II = 0

    are the body mode (a complex pair) and the node's decay (real, fast).
    """
    s = np.roots([eta_v * M_V, M_V * (K_I + K_II), eta_v * K_I, K_I * K_II])
    return np.exp(s * T)


def test_span_map_on_a_rigid_path_is_the_suspension_cubic():
    """The carried vehicle state against the characteristic polynomial of the body on a
    rigid path: as the beam stiffens the span map's eigenvalues tend to e^{s T} of
    :func:`suspension_multipliers`, to first order in the beam's compliance (the
    vehicle's force deflects the beam by F L^3 / (48 EI), against F / k_s in the
    suspension: k_s L^3 / (48 EI) = 1e-6 at EI x 1e5), ten times closer per decade."""
    ref = np.sort_complex(suspension_multipliers(ETA_V))
    dev = []
    for stiffer in (1e4, 1e5):
        kw = dict(**{**SPRUNG, "EI": BEAM["EI"] * stiffer}, c=2e-3, eta_v=ETA_V, **FAST)
        Phi, *_ = affine_span_map(kw)
        dev.append(np.abs(np.sort_complex(np.linalg.eigvals(Phi)) - ref).max())
    k_s = K_I * K_II / (K_I + K_II)
    assert dev[1] < 2 * k_s * BEAM["L"] ** 3 / (48 * BEAM["EI"] * 1e5)
    assert dev[0] / dev[1] == pytest.approx(10, rel=0.2)


def test_realistic_row_of_spans_periodic_steady_state():
    kw = dict(**SPRUNG, c=2e-3, eta_v=ETA_V, n_modes=20, dt=T / 40)
    Phi, b, f_b, G_t, _ = affine_span_map(kw)
    lam = np.linalg.eigvals(Phi)
    rho = np.abs(lam).max()
    # the body mode on the lossy bridge decays faster than on a rigid path, whose
    # multiplier the suspension's cubic gives by hand (zeta = 0.010 there): the
    # Kelvin-Voigt beam under the wheel adds damping, it never removes it (measured
    # 0.935 against 0.975; a lost coupling would give the rigid value, a wrong sign
    # growth)
    rho_rigid = np.abs(suspension_multipliers(ETA_V)).max()
    assert rho < rho_rigid - 0.02
    # the periodicity measure falls at the rate of the span map's spectral radius: the
    # spans until it is < 1e-6 follow from rho and the first span's measure (177.4 by
    # the rate, 179 counted; 2 spans of slack: the first whole span below 1e-6, and the
    # body pair's turn of arg(lambda) = 2.5 rad per span, which makes the measure fall
    # unevenly about its envelope rho^n)
    h_pred = predicted_periodicity(Phi, b, f_b, G_t, 300)
    n_needed = 2 + int(np.argmax(h_pred < 1e-6))
    n_rate = 2 + math.log(1e-6 / h_pred[0]) / math.log(rho)
    assert abs(n_needed - n_rate) <= 2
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


def test_moving_mass_rigid_contact_chain_repeats_the_first_span():
    # A rigidly attached mass has no state of its own: it enters every span with
    # z = w(0, 0) = 0 and z' = 0, so span 3 of a chain must repeat span 1 (replaces the
    # comparison with the single-span function, the same call).  Exact: the same initial
    # value problem, so any state handed on would show up as a difference.
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, n_modes=20, dt=T / 40)
    first = sc.moving_mass_spans(n_spans=1, **kw)
    third = sc.moving_mass_spans(n_spans=3, **kw)
    for key in ("t", "x", "f", "w", "wdot", "w_mid", "q", "qdot"):
        assert np.array_equal(third[key], first[key]), key
    assert third["vehicle_state_exit"] == {}
    # (periodicity == 0 was removed: for identical spans it is zero by its definition;
    # the physics, span 3 = span 1, is asserted above)
    with pytest.raises(ValueError, match=r"vehicle_state .*rigid contact"):
        mv.moving_mass(**kw, vehicle_state={"z": 0.0, "zdot": 0.0})


def test_moving_mass_contact_spring_carries_its_state():
    # Replaces comparisons with the single-span function (the same calls) and the entry
    # values z[0], w[0], f[0] (the initial state): superposition of single spans, and the
    # mass's momentum and displacement across the joint.
    kw = dict(**BEAM, v=V, c=C_KV, M=M_V + M_W, k_c=1e8, n_modes=10, dt=T / 40)
    M, keys = M_V + M_W, ("z", "zdot")
    Phi, b, f_b, G_t, one = affine_span_map(kw, chain=sc.moving_mass_spans, keys=keys,
                                            scale=(1e-2, 1e-1))
    two = sc.moving_mass_spans(n_spans=2, **kw)
    # span 2 enters with span 1's exit state b: f_2 = f_b + G b, exit Phi b + b; every run
    # at rtol 1e-9 (f to ~3e-7 W, moving_mass docstring; measured 7e-9 W here)
    assert np.abs(two["f"] - (f_b + G_t @ b)).max() < 1e-6 * W
    # the states to ~1e-8 relative at rtol 1e-9 (measured 5e-9)
    assert_allclose([two["vehicle_state_exit"][k] for k in keys], Phi @ b + b, rtol=1e-6)
    # a change of 0.75 max f, known to ~2e-6 W (1e-6 W per span): rel 1e-5
    assert two["periodicity"] == pytest.approx(
        predicted_periodicity(Phi, b, f_b, G_t, 2)[0], rel=1e-5)
    assert 1e-3 < two["periodicity"] < 1
    # across the joint (Simpson, 40 intervals per span; the contact spring is continuous
    # there, so no impulse): M z'(2T) = 2 M g T - int f dt and z(2T) = int z' dt from rest;
    # 2e-4: (omega dt)^4/180 = 8e-6 for the contact mode (24 rad/s), the net momentum being
    # 1/14 of the impulse (measured 2e-5); a lost z or z' would be ~1 relative
    impulse = simpson(one["f"], x=one["t"]) + simpson(two["f"], x=two["t"])
    assert M * two["zdot"][-1] == pytest.approx(2 * M * G * T - impulse, rel=2e-4)
    dz = simpson(one["zdot"], x=one["t"]) + simpson(two["zdot"], x=two["t"])
    assert two["z"][-1] == pytest.approx(dz, rel=2e-4)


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
