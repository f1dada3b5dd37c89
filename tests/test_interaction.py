"""Eqs. 4-11: the interaction of the moving mass and the MSS (chapter 6) and the example (chapter 7)."""

import json
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from pviaduct_lite import Parameters
from pviaduct_lite.periodic.coupling import vehicle_response
from pviaduct_lite.periodic.interaction import InteractionError, solve_interaction, suspension_compliance
from pviaduct_lite.model.planes import PLANES
from pviaduct_lite.periodic.rayleigh import seismic_trace
from pviaduct_lite.periodic.sampling import fourier_samples, harmonics_for, series

# a coarse frequency grid: the checks compare solutions computed on the same grid
P = Parameters.paper().replace(n_freq=3001)


@pytest.fixture(scope="module")
def system():
    r = vehicle_response(P, "in")
    # the Fourier data of eq. 7, carried by the result (s_k, c[j, k], omega_k)
    return r, r.j, r.omega_k, r.s_hat, r.c


def test_harmonics_for():
    assert_allclose(harmonics_for(29, 60), np.arange(-29, 30))
    assert_allclose(harmonics_for(30, 60), np.arange(-30, 30))   # the Nyquist harmonic once
    with pytest.raises(ValueError, match="n_harmonics = 31"):
        harmonics_for(31, 60)


def test_fourier_samples_roundtrip():
    # e^{i psi t} sum_k a_k e^{i Omega_k t} sampled and transformed back: exact for |k| < n/2
    j = np.arange(-29, 30)
    t = np.arange(60) * P.L / P.v / 60 + 0.013
    a = np.random.default_rng(2).standard_normal(len(j)) + 0j
    vals = series(a, j, t, -5.6, P.v, P.L)
    assert_allclose(fourier_samples(vals, t, -5.6, P.v, P.L, j), a, atol=1e-13)


def test_stiff_mss_is_a_moving_mass(system):
    # the two masses move together as k -> inf; the difference falls like 1/k
    _, j, wk, s_hat, c = system
    q = P.replace(k_c=3e8)
    fm = solve_interaction(q, "mass", j, c, s_hat, wk).f_hat
    d = [np.abs(solve_interaction(q.replace(k_I=k, k_II=k), "mss", j, c, s_hat, wk).f_hat - fm).max()
         / np.abs(fm).max() for k in (1e11, 1e13)]
    assert d[1] < 1e-4
    assert d[0] / d[1] == pytest.approx(100, rel=0.2)


def test_vanishing_mass_is_a_probe_of_the_seismic_acceleration(system):
    r, j, wk, s_hat, c = system
    a_s = series(-wk**2 * s_hat, j, r.t, r.psi_dot, P.v, P.L)
    errs = []
    for scale in (1e-3, 1e-4):
        q = P.replace(mass_ratio_v=P.mass_ratio_v * scale)
        f = series(solve_interaction(q, "mass", j, c, s_hat, wk).f_hat, j, r.t, r.psi_dot, P.v, P.L)
        errs.append(np.abs(f + q.M * a_s).max() / np.abs(q.M * a_s).max())
    # the error is the mass's own effect on the viaduct: proportional to M
    assert errs[0] / errs[1] == pytest.approx(10, rel=0.05)
    assert errs[1] < 1e-3


@pytest.mark.parametrize("model", ["mass", "mss"])
@pytest.mark.parametrize("k_c", [np.inf, 3e8])
def test_newton_pointwise(system, model, k_c):
    # the solved series satisfies Newton's law at every sample (all 60 harmonics used)
    r, j, wk, s_hat, c = system
    q = P.replace(k_c=k_c)
    it = solve_interaction(q, model, j, c, s_hat, wk)
    f = series(it.f_hat, j, r.t, r.psi_dot, P.v, P.L)
    w = r.seismic + r.contact.chi @ it.f_hat
    z = w + (0 if np.isinf(k_c) else f / k_c)
    zdd = series(-wk**2 * fourier_samples(z, r.t, r.psi_dot, P.v, P.L, j), j, r.t, r.psi_dot, P.v, P.L)
    if model == "mass":
        res = q.M * zdd + f
    else:
        g = series(it.g_hat, j, r.t, r.psi_dot, P.v, P.L)
        res = q.M_w * zdd - (g - f)          # lower mass: M_w z_w'' = g - f
        # upper mass: z_v = g/(M_v w^2) per harmonic, and z_v - z_w = C g
        zv = it.g_hat / (q.M_v * wk**2)
        zw = fourier_samples(z, r.t, r.psi_dot, P.v, P.L, j)
        assert_allclose(zv - zw, suspension_compliance(q, wk) * it.g_hat,
                        atol=1e-10 * np.abs(zw).max())
    assert np.abs(res).max() < 1e-9 * np.abs(f).max()


def test_singular_system_is_reported(system):
    # an undamped suspension resonance on harmonic k makes row k of the MSS
    # system vanish when the vehicle does not touch the viaduct (c = 0, s = 0)
    _, j, wk, s_hat, c = system
    q = P.replace(eta_v=0.0)
    k_eff = 1 / (1 / q.k_I + 1 / q.k_II)
    w_res = np.sqrt(k_eff / q.M_v)
    wk2 = wk.copy()
    wk2[len(j) // 2] = w_res
    with pytest.raises(InteractionError, match="singular"):
        solve_interaction(q, "mss", j, 0 * c, s_hat, wk2)


def test_example_cli_small(tmp_path):
    """The CLI's payload obeys Newton's law for the moving mass: from the written force
    and displacement samples alone, M z'' + f = 0 at every sample (z'' by the path series
    of the 60 samples, exact for the 60 harmonics the run used); and it holds the
    harmonics it says."""
    out = tmp_path / "ex.json"
    r = subprocess.run([sys.executable, "-m", "pviaduct_lite", "example", "--json", str(out),
                        "--param", "n_freq=1201", "--param", "n_harmonics=30"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    q = P.replace(n_freq=1201)
    assert d["parameters"]["n_freq"] == 1201
    x = np.array(d["x"])
    t = x / q.v
    for plane in ("in", "out"):
        j = np.array(d["mass"][plane]["harmonics"])
        assert_allclose(j, np.arange(-30, 30))
        f = np.array(d["mass"][plane]["force"]) @ [1, 1j]
        w = np.array(d["mass"][plane]["displacement"]) @ [1, 1j]
        psi = seismic_trace(q).psi_dot
        wk = 2 * np.pi * j * q.v / q.L + psi
        zdd = series(-wk**2 * fourier_samples(w, t, psi, q.v, q.L, j), j, t, psi, q.v, q.L)
        # the same tolerance as test_newton_pointwise: round-off of two 60-point transforms
        assert np.abs(q.M * zdd + f).max() < 1e-9 * np.abs(f).max(), plane
    assert set(d["joint"]["in"]) == {"ux", "uz", "ry"}


def test_example_cli_rejects_bad_input(tmp_path):
    for arg, needle in (("v=0", "v = 0.0"), ("n_harmonics=31", "n_harmonics = 31"),
                        ("n_freq=101", "n_freq = 101")):
        r = subprocess.run([sys.executable, "-m", "pviaduct_lite", "example", "--json",
                            str(tmp_path / "x.json"), "--param", arg], capture_output=True, text=True)
        assert r.returncode == 2 and needle in r.stderr, (arg, r.stderr)


@pytest.fixture(scope="module")
def weight_on_decoupled_spans():
    """The weight family of both vehicles on decoupled simply supported spans
    (Kelvin-Voigt c = 2e-3 s), and the span data of the classical references."""
    from pviaduct_lite.references.limits import decoupled_spans
    from pviaduct_lite.model.material import kelvin_voigt

    c = 2e-3
    q = decoupled_spans(Parameters.paper().replace(n_freq=15001, include_weight=True),
                        bearing=1e14, pier_radius=40.0)
    r = vehicle_response(q, "in", modulus=kelvin_voigt(q.E_inf, c))
    bs = PLANES["in"].beam.section(q)
    span = dict(L=q.L, EI=q.E_inf * bs.I_bend_in, mu=q.rho * bs.A, v=q.v, c=c, g=q.g,
                dt=q.L / q.v / 60)
    return q, r, span


def test_weight_on_decoupled_spans_matches_the_classical_moving_mass(weight_on_decoupled_spans):
    # with the weight as its own harmonic family (psi' = 0) on decoupled simply
    # supported spans, the periodic steady state of a rigidly attached mass is the
    # single-span solution from rest: each span is at rest when the mass arrives
    # and the mass has no state of its own.  The classical reference integrates the
    # modal equations in time (pviaduct_lite.references.modal_vehicles, w positive downward).
    # Tolerance: the support flexibility (~1e-5) and the N = 30 truncation of the
    # force series, whose impulses at the kinks of the path are smeared (~1e-3).
    from pviaduct_lite.references import modal_vehicles

    q, r, span = weight_on_decoupled_spans
    cm = modal_vehicles.moving_mass(**span, M=q.M, n_modes=60)
    w_classical = -np.interp(r.x, cm["x"], cm["w"])          # to z up
    w = r.weight["mass"].displacement
    assert np.abs(w.imag).max() < 1e-9 * np.abs(w_classical).max()   # a real load
    assert np.abs(w.real - w_classical).max() < 3e-3 * np.abs(w_classical).max()
    # and the mean contact force is the weight
    assert np.mean(r.weight["mass"].force.real) == pytest.approx(-q.M * q.g, rel=2e-2)


def test_weight_on_decoupled_spans_matches_the_classical_mss_steady_state(
        weight_on_decoupled_spans):
    # the MSS carries its own state from span to span: its periodic steady state on a
    # row of decoupled spans is the classical span started from the fixed point of the
    # span-to-span map (references.span_chains.moving_sprung_mass_periodic).  The wheel mass is small,
    # so the kinks' impulses are 9x smaller than for the moving mass and the N = 29
    # truncation costs ~1e-4: 1e-3 (a span from rest instead differs by ~5 %).
    from pviaduct_lite.references import span_chains

    q, r, span = weight_on_decoupled_spans
    cl = span_chains.moving_sprung_mass_periodic(**span, M_w=q.M_w, M_v=q.M_v, k_I=q.k_I,
                                               k_II=q.k_II, eta_v=q.eta_v, n_modes=30)
    w_cl = -np.interp(r.x, cl["x"], cl["w"])
    w = r.weight["mss"].displacement.real
    assert np.abs(w - w_cl).max() < 1e-3 * np.abs(w_cl).max()
    # suspension force: classical f_V is a compression (positive down) = -g_hat series
    it = r.weight["mss"].interaction
    g = series(it.g_hat, it.j, r.t, 0.0, q.v, q.L).real
    fV = -np.interp(r.x, cl["x"], cl["f_V"])
    assert np.abs(g - fV).max() < 1e-3 * np.abs(fV).max()


def test_one_run_builds_each_cell_once_and_solves_rayleigh_once(monkeypatch):
    """The run of both planes assembles one cell per plane and solves the Rayleigh
    equation once (the trace is built once and passed down)."""
    from pviaduct_lite.periodic import cell, rayleigh
    from pviaduct_lite.studies import example

    calls = {"cells": 0, "rayleigh": 0}
    springs, speed = cell.springs, rayleigh.rayleigh_speed

    def count_springs(*a, **k):
        calls["cells"] += 1
        return springs(*a, **k)

    def count_speed(*a, **k):
        calls["rayleigh"] += 1
        return speed(*a, **k)

    monkeypatch.setattr(cell, "springs", count_springs)
    monkeypatch.setattr(rayleigh, "rayleigh_speed", count_speed)
    example.run_example(P.replace(n_freq=601, n_harmonics=5))
    assert calls == {"cells": 2, "rayleigh": 1}


@pytest.mark.parametrize("plane", ["in", "out"])
def test_an_earlier_start_is_a_shift_of_time(plane):
    """Starting the vehicle one span earlier (xi0 = -L) shifts the whole steady state by
    T = L/v in time: at the same positions every quantity is the old one times the
    seismic phase e^{i omega_s T} (time invariance of the harmonically forced system).
    The time-domain solver (pviaduct_lite.time_domain) exposed that xi0 != 0 once broke this; 1e-9 is
    round-off of the two frequency integrals."""
    q = P.replace(k_c=3e8)
    a = vehicle_response(q, plane)
    b = vehicle_response(q.replace(xi0=-q.L), plane)
    fac = np.exp(1j * q.omega_s * q.L / q.v)
    for m in ("mass", "mss"):
        for what in ("force", "displacement"):
            x, y = getattr(a.models[m], what), getattr(b.models[m], what)
            assert np.abs(y - fac * x).max() < 1e-9 * np.abs(x).max(), (m, what)


def test_path_coefficients_of_a_step():
    """A path that steps at the joint: g(t) = t/T on one passage (a sawtooth), whose
    exact coefficients are i/(2 pi k) (k != 0) and 1/2.  Integration of the piecewise
    quadratic interpolant is exact for it; the 60-sample DFT aliases (its k = 29
    coefficient is off by more than 50 %)."""
    from pviaduct_lite.periodic.sampling import path_coefficients

    T = P.L / P.v
    t = np.linspace(0.0, T, 61)
    j = np.arange(-30, 30)
    exact = np.where(j == 0, 0.5, 1j / (2 * np.pi * np.where(j == 0, 1, j)))
    a = path_coefficients(t / T, t, 0.0, P.v, P.L, j)
    assert_allclose(a, exact, atol=1e-13)
    d = fourier_samples(t[:-1] / T, t[:-1], 0.0, P.v, P.L, j)
    assert abs(d[j == 29][0] / exact[j == 29][0] - 1) > 0.5


def test_integral_path_on_decoupled_spans_matches_the_classical_moving_mass(
        weight_on_decoupled_spans):
    """The path's coefficients by integration (the span's end sample included) give
    the weight family of the moving mass as well as the paper's DFT does: within the
    same 3e-3 of the classical single span from rest (measured 1.5e-3 against 1.2e-3;
    with rigid contact the force series carries the kinks' impulses either way)."""
    from pviaduct_lite.model.material import kelvin_voigt
    from pviaduct_lite.references import modal_vehicles

    q, _, span = weight_on_decoupled_spans
    r = vehicle_response(q, "in", modulus=kelvin_voigt(q.E_inf, span["c"]), path="integral",
                         models=("mass",))
    cm = modal_vehicles.moving_mass(**span, M=q.M, n_modes=60)
    w_classical = -np.interp(r.x, cm["x"], cm["w"])
    w = r.weight["mass"].displacement
    assert len(r.x) == 60
    assert np.abs(w.real - w_classical).max() < 3e-3 * np.abs(w_classical).max()


def test_samples_path_ignores_an_end_sample():
    """Contact responses computed with the span's end sample give the paper's DFT result
    unchanged when the path is taken from the 60 samples (the end is not a 61st sample)."""
    from pviaduct_lite.periodic.frequency_integral import contact_response
    from pviaduct_lite.periodic.sampling import harmonics_for

    q = P.replace(k_c=3e8)
    r0 = vehicle_response(q, "in")
    j = harmonics_for(q.n_harmonics, 60)
    ce = contact_response(q, "in", j, r0.psi_dot, with_end=True)
    r1 = vehicle_response(q, "in", contact=ce)
    for m in ("mass", "mss"):
        assert_allclose(r1.models[m].force, r0.models[m].force, rtol=1e-12)
