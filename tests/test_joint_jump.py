"""The joint's jump as an unknown (issue 18): the sawtooth load, its coefficients, the
demodulated path coefficients and the jump-corrected interaction (path 'jump')."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from pviaduct_lite import Parameters
from pviaduct_lite.periodic.cell import build_cell
from pviaduct_lite.periodic.coupling import vehicle_response
from pviaduct_lite.periodic.frequency_integral import contact_responses
from pviaduct_lite.periodic.interaction import jump_tail, sawtooth_coefficients
from pviaduct_lite.periodic.joint_load import JointLoad
from pviaduct_lite.periodic.rayleigh import seismic_trace
from pviaduct_lite.periodic.receptance import MovingLoadCell
from pviaduct_lite.periodic.sampling import path_frequencies, series, unit_path_coefficients

P = Parameters.paper().replace(n_freq=2001)


@pytest.mark.parametrize("plane", ["in", "out"])
def test_joint_load_equals_banded_fe_solve(plane):
    # the loads e^{-ikx} and x e^{-ikx} (x local to each cell) by the particular solution
    # and its boundary correction, against the banded FE solve of their consistent nodal
    # loads: round-off of the same two solves as the harmonics' receptance (1e-5 there,
    # whose worst case is the static k = 0 pair, included here as (0, 0))
    mlc = MovingLoadCell(build_cell(P, plane), stride=2, with_end=True)
    jl = JointLoad(mlc)
    om = np.array([0.0, 2.0, 18.85 - 0.3j, -60.0, 450.0 - 0.05j])
    k0 = np.array([0.0, -0.2, 0.24 - 0.003j, 1.1, 4.0])
    h0, h1 = jl.receptance(mlc.frequency_part(om), k0)
    for b in range(len(om)):
        d0, d1 = jl.direct(om[b], k0[b])
        assert np.abs(h0[b] - d0).max() <= 1e-5 * np.abs(d0).max()
        assert np.abs(h1[b] - d1).max() <= 1e-5 * np.abs(d1).max()


def test_joint_load_keeps_its_digits_near_a_free_wave():
    # at low frequency and small k_0 the free uniform chain nearly has the wave e^{-ik_0x}:
    # the particular solution of x e^{-ikx} applies A^{-1} twice and loses digits as
    # (size / |det A|)^2 against its boundary correction (5e-4 relative at 0.28 Hz, the
    # weight family out of plane, before such pairs went to the banded FE solve below
    # JOINT_TOL); over the weight family's lowest frequencies the error is now within
    # eps / JOINT_TOL^2 = 2.5e-7, bounded here by 1e-6
    mlc = MovingLoadCell(build_cell(P, "out"), stride=2, with_end=True)
    jl = JointLoad(mlc)
    om = 2 * np.pi * np.linspace(-3.0, 3.0, 241) - 0.3j
    k0 = om / P.v                                                  # psi' = 0
    h0, h1 = jl.receptance(mlc.frequency_part(om), k0)
    worst = 0.0
    for b in range(len(om)):
        d0, d1 = jl.direct(om[b], k0[b])
        worst = max(worst, np.abs(h0[b] - d0).max() / np.abs(d0).max(),
                    np.abs(h1[b] - d1).max() / np.abs(d1).max())
    assert worst <= 1e-6, worst


def test_sawtooth_coefficients_and_the_bodys_tail():
    # S(tau) = 1/2 - tau/T: its coefficients integrated numerically, and the body's motion
    # under it (Newton, M z'' = -S at psi' = 0) summed over all harmonics: the closed
    # form (T^2 / 6M) B_3(tau / T), B_3(x) = x^3 - 3x^2/2 + x/2
    T, M = P.L / P.v, 2.0e4
    tau = (np.arange(4000) + 0.5) * T / 4000
    k = np.arange(-6, 7)
    num = ((0.5 - tau / T)[None, :] * np.exp(-1j * np.outer(path_frequencies(k, P.v, P.L),
                                                            tau))).mean(axis=1)
    assert_allclose(sawtooth_coefficients(k, 0.0, P.v, P.L), num, atol=1e-7)
    j = np.arange(-5, 6)
    sig = sawtooth_coefficients(j, 0.0, P.v, P.L)
    om = path_frequencies(j, P.v, P.L)
    inner = series(np.where(j == 0, 0, sig / (M * np.where(j == 0, 1, om) ** 2)), j, tau,
                   0.0, P.v, P.L)
    z = inner + jump_tail(j, tau, 0.0, 0.0, P.v, P.L, M)
    x = tau / T
    # the sum stops at |k| = TAIL_HARMONICS: the rest is 1 / (2 zeta(3) K^2) of the motion
    # (3e-8 at K = 4000); the bound 1e-8 T^2/M is 1.2e-6 of the motion's peak (B_3 / 6 <= 0.008)
    assert_allclose(z, T**2 / (6 * M) * (x**3 - 1.5 * x**2 + 0.5 * x), rtol=0,
                    atol=1e-8 * T**2 / M)


def test_sawtooth_response_is_the_sum_of_all_harmonics():
    # chi_S = sum_j sigma_j chi_j: the partial sums over |j| <= J approach it as 1/J
    # (the sawtooth's coefficients fall as 1/j); a wrong chi_S would leave a floor
    p = P.replace(dt_elements=1, xi0=5.0)
    psi = seismic_trace(p).psi_dot
    j = np.arange(-90, 91)
    cr, = contact_responses(p, "in", [(j, psi, False)], eps=0.3, with_end=True, jump=True)
    sig = sawtooth_coefficients(j, -p.xi0 / p.v, p.v, p.L)
    err = {}
    for J in (45, 90):
        m = np.abs(j) <= J
        err[J] = np.abs(cr.chi[:, m] @ sig[m] - cr.chi_jump).max() / np.abs(cr.chi_jump).max()
    assert err[90] < 1e-2
    assert 1.7 < err[45] / err[90] < 2.3


def test_unit_path_coefficients_are_exact_for_a_modulated_quadratic():
    # chi_j = e^{i (psi' + Omega_j) t} q_j(t), q_j quadratic: the interpolant is exact,
    # so c[k, j] is the integral of q_j e^{-i (Omega_k - Omega_j) t} in closed form
    p = P
    T = p.L / p.v
    t = np.linspace(0.0, T, 61)
    j = np.arange(-30, 31)
    psi = 7.3
    rng = np.random.default_rng(4)
    a, b, c = (rng.standard_normal(len(j)) for _ in range(3))
    q = a[None, :] + b[None, :] * (t[:, None] / T) + c[None, :] * (t[:, None] / T) ** 2
    chi = q * np.exp(1j * np.outer(t, psi + path_frequencies(j, p.v, p.L)))
    got = unit_path_coefficients(chi, t, psi, p.v, p.L, j)
    # (1/T) int_0^T (t/T)^n e^{-2 pi i m t/T} dt: 1, 1/2, 1/3 at m = 0; else
    # n = 1: i/(2 pi m); n = 2: i/(2 pi m) + 1/(2 pi^2 m^2)
    m = j[:, None] - j[None, :]
    mm = np.where(m == 0, 1, m)
    i1 = np.where(m == 0, 0.5, 1j / (2 * np.pi * mm))
    i2 = np.where(m == 0, 1 / 3, 1j / (2 * np.pi * mm) + 1 / (2 * np.pi**2 * mm**2))
    ref = np.where(m == 0, 1.0, 0.0) * a[None, :] + i1 * b[None, :] + i2 * c[None, :]
    assert_allclose(got, ref, rtol=0, atol=1e-12)


def test_jump_path_needs_a_contact_spring():
    with pytest.raises(ValueError, match="k_c finite"):
        vehicle_response(P, "in", eps=0.3, path="jump")


@pytest.fixture(scope="module")
def stiff():
    # in-plane at k_c = 1e9 N/m on 120 samples per span: one set of unit-load responses
    # (N = 60) for every N and both paths
    p = P.replace(k_c=1.0e9, dt_elements=1, n_freq=8001, n_harmonics=60)
    cell = build_cell(p, "in")
    tr = seismic_trace(p)
    cr, = contact_responses(p, "in", [(np.arange(-60, 60), tr.psi_dot, False)], eps=0.3,
                            cell_solver=MovingLoadCell(cell, stride=1, with_end=True),
                            jump=True)
    return {(path, N): vehicle_response(p.replace(n_harmonics=N), "in", eps=0.3, contact=cr,
                                        cell=cell, trace=tr, path=path)
            for path in ("integral", "jump") for N in (30, 60)}


def test_the_jump_converges_fast_in_n(stiff):
    # from N = 30 to 60 the jump-corrected force moves by 3.4e-4 (mass) and 5e-3 (MSS)
    # of its largest value, the integrated path's by 1.3e-3 and 5e-2 (chapter 11); the
    # bounds sit at about 2x the measured changes, and the uncorrected MSS above them
    def change(path, m, q):
        a, b = (getattr(stiff[path, N].models[m], q) for N in (30, 60))
        return np.abs(a - b)[1:].max() / np.abs(b).max()

    assert change("jump", "mass", "force") < 1e-3
    assert change("jump", "mss", "force") < 1e-2
    assert change("jump", "mss", "displacement") < 4e-3
    assert change("integral", "mss", "force") > 3e-2


def test_jump_grid_keeps_the_window_and_doubles_the_band():
    from pviaduct_lite.periodic.sampling import sampling
    from pviaduct_lite.studies.stiff_contact import jump_grid

    g = jump_grid(P)
    a, b = sampling(P), sampling(g)
    assert b.samples_per_span == 2 * a.samples_per_span
    # 2 n_freq - 1 points on half the step: the window (2 n_freq - 1) dt / 2
    assert_allclose(b.period, a.period * (1 - 0.5 / P.n_freq), rtol=1e-12)
    assert_allclose(b.omega.max() * b.dt, np.pi * (1 - 1 / g.n_freq), rtol=1e-12)
    with pytest.raises(ValueError, match="even dt_elements"):
        jump_grid(g)


def test_the_weights_jump_is_real_and_carries_the_weight():
    # the weight is a real load on a real structure: with the harmonic set symmetric,
    # the jump and the force must come out real (a wrong phase of sigma_k or of chi_S
    # would leave an imaginary part of the jump's size); the mean force is the weight
    p = P.replace(n_freq=4001, k_c=1e9, include_weight=True, dt_elements=1)
    r = vehicle_response(p, "in", eps=0.3, path="jump")
    for m, body in (("mass", p.M), ("mss", p.M_w + p.M_v)):
        it = r.weight[m].interaction
        Q = body * p.g
        assert abs(it.jump.imag) < 1e-9 * abs(it.jump)
        assert np.abs(r.weight[m].force.imag).max() < 1e-9 * np.abs(r.weight[m].force).max()
        assert_allclose(it.f_hat[it.j == 0].real, -Q, rtol=1e-12)
