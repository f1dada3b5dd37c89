"""The claim map's point quantities (pviaduct_lite.studies.claims) against independent computations.

* the deck acceleration chi_tt of the frequency integral against a second difference
  in time of the fixed-point response (response_at), all frequencies kept;
* the convergence check in N (a subset of the run's harmonics) against a separate run
  at the lower N;
* the zero-Doppler azimuth: the vehicle feels psi' = 0 there;
* the wheel-hop stiffness: the wheel-hop frequency equals the highest path harmonic;
* the moduli, rms and fractions of a point against their definitions on the run.

The tiny model (12 beam + 4 pier elements) keeps each test below a few seconds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from pviaduct_lite.studies import claims
from pviaduct_lite.periodic import frequency_integral
from pviaduct_lite.studies.example import run_example
from pviaduct_lite.model.parameters import ParameterError, Parameters
from pviaduct_lite.periodic.sampling import sampling

TINY = Parameters.paper().replace(n_beam=12, n_pier=4, n_freq=601, n_harmonics=3, k_c=3e8)
NUM = claims.Numerics(eps=0.3, path="integral")


def test_deck_acceleration_is_the_second_time_derivative(monkeypatch):
    # every frequency of the grid kept: chi_tt is then d^2/dt^2 of the same discrete
    # integral that response_at evaluates at a fixed node (plain grid, eps = 0)
    monkeypatch.setattr(frequency_integral, "ACCELERATION_BAND_HZ", math.inf)
    p = TINY.replace(n_freq=1201)
    psi = 2 * np.pi * 1.3
    j = np.array([-1, 0, 2])
    cr = frequency_integral.contact_response(p, "in", j, psi, acceleration=True)
    c = 3                                    # an interior contact node
    x, t = cr.x[c], cr.t[c]
    h = 2e-4                                 # s; error (omega_max h)^2 / 12 ~ 1e-3 at most
    for i, jj in enumerate(j):
        u = frequency_integral.response_at(p, "in", int(jj), psi, x, t + h * np.arange(-1, 2))
        assert_allclose(u[1], cr.chi[c, i], rtol=1e-10)
        fd = (u[0] - 2 * u[1] + u[2]) / h**2
        # the spectrum reaches pi/dt = 589 rad/s: (589 h)^2 / 12 = 1.2e-3 relative at most
        assert abs(fd - cr.chi_tt[c, i]) <= 2e-3 * np.abs(cr.chi_tt[:, i]).max()


def test_band_limit_keeps_the_displacement_and_cuts_the_acceleration(monkeypatch):
    # the 30 Hz band of EN 1990 A2 changes the acceleration integral only: the
    # displacement is the same integral, and a band above the grid's top (pi/dt) keeps all;
    # the paper's 120 beam elements put the top at 94 Hz (the tiny mesh's is 9.4 Hz)
    args = (TINY.replace(n_beam=120), "in", np.array([0, 1]), 1.0)
    banded = frequency_integral.contact_response(*args, acceleration=True, eps=0.3)
    monkeypatch.setattr(frequency_integral, "ACCELERATION_BAND_HZ", 1e3)
    full = frequency_integral.contact_response(*args, acceleration=True, eps=0.3)
    monkeypatch.setattr(frequency_integral, "ACCELERATION_BAND_HZ", math.inf)
    same = frequency_integral.contact_response(*args, acceleration=True, eps=0.3)
    assert np.array_equal(banded.chi, full.chi)
    assert np.array_equal(full.chi_tt, same.chi_tt)        # 1 kHz > pi/dt / 2 pi = 94 Hz
    assert not np.allclose(banded.chi_tt, full.chi_tt, rtol=1e-3)


def test_convergence_check_equals_a_separate_run_at_the_lower_n():
    p = TINY.replace(n_beam=24, n_harmonics=6)
    ex = run_example(p.replace(include_weight=True), eps=0.3, path="integral",
                     acceleration=True)
    low = claims.harmonic_check(ex, 4)
    sep = run_example(p.replace(n_harmonics=4), eps=0.3, path="integral",
                      acceleration=True)
    for plane in ("in", "out"):
        ref = claims.comparisons(sep.planes[plane])
        for k, v in ref.items():
            assert_allclose(low[plane][k], v, rtol=1e-10, atol=1e-12)
        for m in ("mass", "mss"):
            assert_allclose(low[plane][f"accel_max_{m}"],
                            np.abs(sep.planes[plane].models[m].acceleration).max(),
                            rtol=1e-10)


def test_point_quantities_follow_their_definitions():
    q = claims.claim_point(TINY.replace(f_s=2.0, theta_s=40.0), NUM)
    assert set(q) == set(claims.quantity_names())
    ex = run_example(TINY.replace(f_s=2.0, theta_s=40.0, include_weight=True), eps=0.3,
                     path="integral", acceleration=True)
    for plane in ("in", "out"):
        r = ex.planes[plane]
        fm, fs = (np.abs(r.models[m].force) for m in ("mass", "mss"))
        wm, ws = (np.abs(r.models[m].displacement) for m in ("mass", "mss"))
        assert_allclose(q[f"force_ratio_mean_{plane}"], fm.sum() / fs.sum(), rtol=1e-13)
        assert_allclose(q[f"force_ratio_rms_{plane}"],
                        np.linalg.norm(fm) / np.linalg.norm(fs), rtol=1e-13)
        assert q[f"disp_fraction_mass_higher_{plane}"] == np.count_nonzero(wm > ws) / wm.size
        a = r.models["mss"].acceleration
        assert_allclose(q[f"accel_max_mss_{plane}"], np.abs(a).max(), rtol=1e-14)
        # the wave's own part: -omega_s^2 times the seismic displacement
        assert_allclose(q[f"accel_max_seismic_{plane}"],
                        ex.trace.omega**2 * np.abs(r.seismic).max(), rtol=1e-14)
        it = r.models["mass"].interaction
        k = int(np.argmax(np.abs(it.f_hat)))
        assert_allclose(q[f"felt_freq_mass_{plane}"], abs(it.omega_k[k]) / (2 * np.pi),
                        rtol=1e-14)
    assert 0 <= q["gamma_star_mss"] and q["unloading_mss"] > 0


def test_zero_doppler_azimuth_freezes_the_wave():
    p = Parameters.paper()
    th = claims.zero_doppler_azimuth(p)
    assert 0 < th < 90
    assert abs(claims.felt_frequencies(p.replace(theta_s=th), np.array([0]))[0]) < 1e-12
    # harmonic k is felt at k v / L there
    f = claims.felt_frequencies(p.replace(theta_s=th), np.arange(-2, 3))
    assert_allclose(f, np.arange(-2, 3) * p.v / p.L, atol=1e-12)
    # slower than the Rayleigh wave: never frozen
    assert math.isnan(claims.zero_doppler_azimuth(p.replace(v=40.0)))


def test_wheel_hop_stiffness_puts_the_hop_on_the_last_harmonic():
    p = Parameters.paper()
    for n in (20, 30):
        kc = claims.wheel_hop_stiffness(p, n)
        hop = claims.vehicle_frequencies(p.replace(k_c=kc)).mss_wheel_hop
        assert_allclose(hop, n * p.v / p.L, rtol=1e-12)
    f = claims.vehicle_frequencies(p.replace(k_c=3e8))
    # the body on the two springs in series, the wheel held: sqrt(k/M_v)/2pi
    k_series = p.k_I * p.k_II / (p.k_I + p.k_II)
    assert_allclose(f.mss_bounce, math.sqrt(k_series / p.M_v) / (2 * math.pi), rtol=1e-14)
    assert math.isinf(claims.vehicle_frequencies(p).mass_contact)     # rigid contact


def test_numerics_and_point_checks_name_the_problem():
    with pytest.raises(ParameterError, match="eps"):
        claims.Numerics(eps=-1.0)
    with pytest.raises(ParameterError, match="path"):
        claims.Numerics(path="spline")
    with pytest.raises(ParameterError, match="check_harmonics"):
        claims.check_point(TINY, claims.Numerics(check_harmonics=3))
    n_s = sampling(TINY).samples_per_span
    with pytest.raises(ParameterError, match="n_harmonics"):
        claims.check_point(TINY.replace(n_harmonics=n_s), NUM)
    with pytest.raises(ParameterError, match="setting"):
        claims.setting("fast")


def test_span_frequency_is_blevins_with_the_modulus_at_that_frequency():
    p = Parameters.paper()
    from pviaduct_lite.model.sections import beam_section
    sec = beam_section(p.w_b, p.h_b)

    def closed(E):
        return (math.pi / p.L) ** 2 * math.sqrt(E * sec.I_bend_in / (p.rho * sec.A)) / (2 * math.pi)

    # beta = 1: E_0 = E_inf, an elastic beam
    assert_allclose(claims.span_frequency(p.replace(beta=1.0)), closed(p.E_inf), rtol=1e-13)
    f = claims.span_frequency(p)
    assert closed(p.beta * p.E_inf) < f < closed(p.E_inf)       # E_0 < Re E < E_inf
    from pviaduct_lite.model.material import cole_cole_modulus
    E = float(np.real(cole_cole_modulus(p)(np.array([2 * math.pi * f]))[0]))
    assert_allclose(f, closed(E), rtol=1e-10)                      # the fixed point


def test_unloading_limit_amplitude_reaches_the_limit():
    q = claims.claim_point(TINY.replace(f_s=2.0, theta_s=40.0), NUM)
    ex = run_example(TINY.replace(f_s=2.0, theta_s=40.0, include_weight=True), eps=0.3,
                     path="integral", acceleration=True)
    r = ex.planes["in"]
    from pviaduct_lite.studies.contact import ContactLoss, static_wheel_load
    for m in ("mass", "mss"):
        loss = ContactLoss(model=m, x=r.x, f_weight=np.real(r.weight[m].force),
                           f_seismic=r.models[m].force, Gamma_a=TINY.Gamma_a,
                           Q=static_wheel_load(TINY, m))
        plane = ContactLoss.from_plane(r, ex.params, m)          # what claim_point uses
        assert plane.gamma_at(claims.UNLOADING_LIMIT) == loss.gamma_at(claims.UNLOADING_LIMIT)
        g = q[f"gamma_limit_{m}"]
        if g > 0:
            assert_allclose(loss.unloading(g), claims.UNLOADING_LIMIT, rtol=1e-12)
        else:
            assert loss.unloading(0.0) >= claims.UNLOADING_LIMIT


def test_reached_from_never_where_a_quantity_vanishes():
    """Gamma_a limit / value, inf where the value is 0 (vanished), NaN kept; the smallest
    and the median over the points that reach the limit only."""
    r = claims.reached_from([0.0, 1e-3, 4e-3, math.nan], 2e-3, 0.01)
    assert_allclose(r.amplitudes[1:3], [0.02, 0.005], rtol=1e-15)
    assert r.amplitudes[0] == math.inf and math.isnan(r.amplitudes[3])
    assert (r.smallest, r.median, r.reached, r.never) == (0.005, 0.0125, 2, 1)
    # amplitudes given directly (gamma_limit_*): 0 = the weight alone, inf = never
    g = claims.reached_from([0.0, 3e-3, math.inf], None, 0.01)
    assert (g.smallest, g.median, g.reached, g.never) == (0.0, 1.5e-3, 2, 1)
    none = claims.reached_from([0.0, 0.0], 2e-3, 0.01)
    assert math.isnan(none.smallest) and math.isnan(none.median) and none.never == 2
    with pytest.raises(ValueError, match="limit"):
        claims.reached_from([1.0], 0.0, 0.01)


def test_what_vanishes_is_an_exact_zero_and_stays_so_when_perturbed(monkeypatch):
    """The joint step at broadside and a plane the wave does not reach (theta_s = 0, 180)
    are exact zeros / NaN, not round-off; the summary of the amplitudes at which the joint
    step reaches 2 mm over broadside and an oblique wave does not change when every input
    moves by 1e-12 (PVIADUCT_PERTURB), where the old quotient of round-off did."""
    from pviaduct_lite.model.parameters import PERTURB_VARIABLE

    def points():
        return {th: claims.claim_point(TINY.replace(theta_s=th, f_s=2.0), NUM)
                for th in (0.0, 30.0, 90.0, 180.0)}

    monkeypatch.delenv(PERTURB_VARIABLE, raising=False)
    q = points()
    assert q[90.0]["joint_step_in"] == 0.0 and q[90.0]["joint_step_out"] == 0.0
    assert q[90.0]["joint_kink_in"] > 0 and q[30.0]["joint_step_in"] > 0
    for th in (0.0, 180.0):
        assert q[th]["force_ratio_mean_in"] > 0 and q[th]["joint_step_in"] > 0
        for n in claims.PLANE_QUANTITIES:
            v = q[th][f"{n}_out"]
            assert v == 0.0 or math.isnan(v), (th, n, v)
        assert math.isnan(q[th]["force_ratio_mean_out"]) and q[th]["accel_max_mss_out"] == 0
    r = claims.reached_from([q[30.0]["joint_step_in"], q[90.0]["joint_step_in"]], 2e-3,
                            TINY.Gamma_a)
    assert r.never == 1 and r.reached == 1 and r.median == r.smallest
    monkeypatch.setenv(PERTURB_VARIABLE, "1e-12")
    qp = points()
    assert qp[90.0]["joint_step_in"] == 0.0
    rp = claims.reached_from([qp[30.0]["joint_step_in"], qp[90.0]["joint_step_in"]], 2e-3,
                             TINY.Gamma_a)
    assert f"{rp.median:.6e} {rp.never}" == f"{r.median:.6e} {r.never}"
    for th in q:
        for n, v in q[th].items():
            if not math.isnan(v):
                # a quantity of the model moves by ~ 1e-12 (its condition number at
                # most 1e6 here); a dN is a difference of two such
                assert v == pytest.approx(qp[th][n], rel=1e-6, abs=1e-9), (th, n)


def test_one_implementation_of_the_mass_mss_comparisons():
    """The claim map's comparisons and the chapter-7 findings are the same numbers
    (example.model_comparison), bit for bit."""
    from pviaduct_lite.studies.example import findings, model_comparison

    ex = run_example(TINY.replace(f_s=2.0, theta_s=40.0), eps=0.3, path="integral")
    fd = findings(ex)
    for plane in ("in", "out"):
        c = model_comparison(ex.planes[plane])
        assert claims.comparisons(ex.planes[plane]) == {k: c[k] for k in claims.COMPARISONS}
        for k, v in fd[plane].items():
            if not k.startswith("holds"):
                assert v == c[k], k
        fm = np.abs(ex.planes[plane].models["mass"].force)
        fs = np.abs(ex.planes[plane].models["mss"].force)
        assert c["force_ratio_pointwise_min"] == (fm / fs).min()
        assert c["force_variation_ratio"] == pytest.approx(np.ptp(fm) / np.ptp(fs),
                                                           rel=1e-15)
