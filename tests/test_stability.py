"""The vehicle's free vibration on the periodic viaduct (pviaduct_lite.periodic.stability,
issue 17, the building blocks): the characteristic function is analytic below the real
axis and tends to 1 where the contact is much softer than the viaduct.  The roots'
check against the time domain's kicked runs, and their convergence in N and in the
window, go with the stability chapter (slower than a unit test)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from pviaduct_lite import Parameters
from pviaduct_lite.periodic import stability as st
from pviaduct_lite.time_domain.comparison import CHECK_DEFAULTS

# the paper's mesh, the check's material, N = 10 and a window of T_w = 43 s (8001
# points).  The window resolves a growth eps where eps T_w is large enough: the two
# derivatives below differ by 1.5e-2 (mass) at eps T_w = 17 and by 9e-5 at 34 (eps = 0.8
# 1/s here, or 16001 points at 0.4 1/s), so the error falls roughly as e^(-eps T_w)
P = Parameters.paper().replace(**{**CHECK_DEFAULTS, "n_freq": 8001, "n_harmonics": 10})
S = 5.0 - 0.8j


@pytest.fixture(scope="module")
def fv():
    return st.FreeVibration.build(P, "out")


@pytest.mark.parametrize("model", ["mass", "mss"])
def test_characteristic_is_analytic_below_the_axis(fv, model):
    """Cauchy-Riemann: dD/dsigma along Re sigma and along Im sigma agree (central
    differences at h = 1e-3 rad/s, whose own error is ~1e-6; the window's measured
    9e-5, allowed 1e-3).  A
    mistake in how sigma enters (its real part alone in the wavenumber, the window on
    the wrong side, psi' left real in the path coefficients) breaks it at O(1)."""
    h = 1e-3
    d_re = (fv.characteristic(model, S + h) - fv.characteristic(model, S - h)) / (2 * h)
    d_im = (fv.characteristic(model, S + 1j * h)
            - fv.characteristic(model, S - 1j * h)) / (2j * h)
    assert abs(d_re) > 1e-2
    assert_allclose(d_im, d_re, rtol=1e-3)


def test_a_soft_contact_leaves_the_vehicle_on_its_spring():
    """k_c = 1e4 N/m against a viaduct compliance of order 1e-8 m/N at the contact:
    every entry of R = c^T + 1/k_c differs from the rigid path's by ~1e-4 relative, so
    D = det(A_0^-1 A) is 1 to ~1e-3 (J = 20 harmonics); at chapter 7's k_c it is not."""
    soft = P.replace(k_c=1e4)
    assert abs(st.characteristic(soft, "out", "mass", S) - 1) < 1e-2
    assert abs(st.characteristic(P, "out", "mass", S) - 1) > 0.1


def test_bad_inputs_are_named(fv):
    with pytest.raises(ValueError, match="Im sigma must be < 0"):
        fv.characteristic("mass", 3.0 + 0.1j)
    with pytest.raises(ValueError, match="model"):
        fv.characteristic("bus", 3.0 - 0.1j)
    with pytest.raises(ValueError, match="path"):
        st.FreeVibration.build(P, "out", path="dft")
    with pytest.raises(ValueError, match="eps"):
        st.winding(fv, "mass", 0.0)


class _OneRoot:
    """A characteristic with one root per period, D = 1 - e^{i (r - sigma) T}: periodic
    in Re sigma with Omega_1 = 2 pi / T, tending to 1 deep below the axis."""

    def __init__(self, root: complex):
        self.p, self.root = P, root
        self.T = P.L / P.v

    def characteristic(self, model, sigma):
        return 1 - np.exp(1j * (self.root - sigma) * self.T)

    def characteristics(self, model, sigmas):
        return [self.characteristic(model, z) for z in sigmas]

    def characteristics_of(self, models, sigmas):
        return {m: self.characteristics(m, sigmas) for m in models}

    def mode(self, model, sigma):           # one harmonic, the force at sigma itself
        return np.array([complex(sigma)]), np.array([1.0])


def test_winding_counts_the_roots_below_a_line_and_muller_finds_them():
    one = _OneRoot(3.0 - 0.5j)
    assert st.winding(one, "mass", 0.2)[0] == 1       # the root lies below -0.2
    assert st.winding(one, "mass", 1.0)[0] == 0       # and above -1
    assert_allclose(st.refine_root(one, "mass", 3.3 - 0.3j), 3.0 - 0.5j, atol=1e-9)
    assert_allclose(st.multiplier(P, 3.0 - 0.5j), np.exp(0.5 * P.L / P.v), rtol=1e-14)
    with pytest.raises(ValueError, match="lower half-plane"):
        st.refine_root(_OneRoot(3.0 + 0.5j), "mass", 3.0 - 0.05j, step=0.01)


def test_rigid_path_frequencies_by_hand():
    """Moving mass: sqrt(k_c / M).  MSS without its damper: the two-mass system (the
    lower mass on k_c, the upper on the series spring k_s = (1/k_I + 1/k_II)^-1), whose
    frequencies are the generalised eigenvalues of K, M written here; with the damper
    the roots leave the axis upwards (decay)."""
    assert_allclose(st.rigid_path_frequencies(P, "mass"), [np.sqrt(P.k_c / P.M)], rtol=1e-14)
    q = P.replace(eta_v=0.0)
    ks = 1 / (1 / q.k_I + 1 / q.k_II)
    K = np.array([[q.k_c + ks, -ks], [-ks, ks]])
    M = np.diag([q.M_w, q.M_v])
    exact = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    got = st.rigid_path_frequencies(q, "mss")
    assert_allclose(np.sort(got.real), exact, rtol=1e-9)
    assert np.all(np.abs(got.imag) < 1e-9 * np.abs(got))
    assert np.all(st.rigid_path_frequencies(P, "mss").imag > 0)
    # a rigid contact: the mass has no frequency of its own, the MSS keeps its body on
    # the suspension alone, sqrt(k_s / M_v) without the damper
    assert len(st.rigid_path_frequencies(P.replace(k_c=np.inf), "mass")) == 0
    body = st.rigid_path_frequencies(q.replace(k_c=np.inf), "mss")
    assert_allclose(body.real, [np.sqrt(ks / q.M_v)], rtol=1e-9)
    with pytest.raises(ValueError, match="model"):
        st.rigid_path_frequencies(P, "bus")


def test_least_stable_reaches_the_counted_roots():
    """The one-root characteristic: below a line above the root the root is counted and
    reached (verdict 'unstable', its multiplier); below a line under it, 'stable'."""
    one = _OneRoot(3.0 - 0.5j)
    r = st.least_stable(one, "mass", eps=0.2)
    assert r.verdict == "unstable" and r.count == 1
    # without a polish the root is the count's, to Muller's step at COUNT_TOL (its
    # iterate much closer: order 1.84)
    tol = st.COUNT_TOL * abs(3.0 - 0.5j)
    assert_allclose(r.sigma, 3.0 - 0.5j, atol=tol)
    assert_allclose(r.multiplier, np.exp(0.5 * P.L / P.v), rtol=tol * P.L / P.v)
    assert_allclose(r.frequency, 3.0 / (2 * np.pi), atol=tol / (2 * np.pi))
    assert st.least_stable(one, "mass", eps=1.0).verdict == "stable"


def test_a_root_on_the_line_is_undecided_and_says_why():
    """A root on the line: the phase of D turns by pi where no sampling of the line
    resolves it; the verdict is 'undecided' with the reason, never a guess.  A root
    1e-9 1/s below the line is resolved (the line is refined there) and counted."""
    r = st.least_stable(_OneRoot(3.0 - 0.2j), "mass", eps=0.2)
    assert r.verdict == "undecided" and r.as_dict()["stable"] is None
    assert "resolution" in r.reason
    r = st.least_stable(_OneRoot(3.0 - (0.2 + 1e-9) * 1j), "mass", eps=0.2)
    assert r.verdict == "unstable" and r.count == 1


def test_one_integral_for_a_line_equals_one_per_point(fv):
    """The sigma of one line share the cell's frequency part: the same D as one
    integral per point (to round-off), and a mixed line is a named error."""
    line = [2.0 - 0.8j, 7.5 - 0.8j, 13.0 - 0.8j]
    together = fv.characteristics("mss", line)
    apart = [fv.characteristic("mss", z) for z in line]
    assert_allclose(together, apart, rtol=1e-12)
    with pytest.raises(ValueError, match="share Im sigma"):
        fv.characteristics("mss", [2.0 - 0.8j, 3.0 - 0.4j])


def test_the_polish_decides_and_a_root_it_moves_over_the_line_is_undecided():
    """Counted and reached at the coarse stage, refined at the fine one: the verdict
    is the fine root's (the secant from the coarse root); where the fine stage puts
    the root between the line and the axis the verdict is 'undecided', not a guess."""
    coarse = _OneRoot(3.0 - 0.5j)
    r = st.least_stable(coarse, "mass", eps=0.2, polish=_OneRoot(3.03 - 0.47j))
    assert r.verdict == "unstable"
    # the secant stops when its next step is below 1e-3 rad/s and returns that next
    # iterate: within that step of the root, and closer (superlinear convergence)
    assert_allclose(r.sigma, 3.03 - 0.47j, atol=1e-3)
    assert_allclose(r.growth_rate, 0.47, atol=1e-3)
    r = st.least_stable(coarse, "mass", eps=0.2, polish=_OneRoot(3.0 - 0.1j))
    assert r.verdict == "undecided" and "resolution" in r.reason
    assert_allclose(st.secant_root(_OneRoot(3.0 - 0.5j), "mass", 3.2 - 0.4j, 0.01,
                                   tol=1e-8), 3.0 - 0.5j, atol=1e-7)


def test_a_growth_that_moves_more_than_its_tolerance_in_N_is_undecided():
    """Counted at N = 30 at a growth of 0.5 1/s and polished at N = 60 at 0.8 1/s (60 %):
    a series converging as 1/N has about that error left, so 'undecided' (with the
    reason), while 0.45 1/s (10 %) is a verdict."""
    coarse = _OneRoot(3.0 - 0.5j)
    far = _OneRoot(3.0 - 0.8j)
    far.p = P.replace(n_harmonics=60)
    r = st.least_stable(coarse, "mass", eps=0.2, polish=far)
    assert r.verdict == "undecided" and "not converged in N" in r.reason
    near = _OneRoot(3.0 - 0.45j)
    near.p = P.replace(n_harmonics=60)
    r = st.least_stable(coarse, "mass", eps=0.2, polish=near)
    assert r.verdict == "unstable"
    assert_allclose(r.growth_rate, 0.45, atol=1e-3)


def test_a_vehicle_frequency_above_the_count_harmonics_is_undecided():
    """The tiny model (N = 3, the count at N_c = 3): the MSS's wheel on its contact,
    about sqrt(k_c / M_w) / 2 pi = 20 Hz, lies above N_c v / L = 9.4 Hz, so its verdict is
    'undecided' with that reason, before any integral; the mass (3.8 Hz on the
    contact spring) gets the same verdict as when it is asked alone."""
    from pviaduct_lite.periodic.crossing_stability import crossing_stability

    tiny = Parameters.paper().replace(n_beam=12, n_pier=4, n_harmonics=3, k_c=3e8)
    both = crossing_stability(tiny, "out")
    assert both["mss"].verdict == "undecided"
    assert "count's truncation" in both["mss"].reason and "= 9.4 Hz" in both["mss"].reason
    alone = crossing_stability(tiny, "out", models=("mass",))["mass"]
    assert both["mass"].verdict == alone.verdict
    assert both["mass"].growth_rate == alone.growth_rate


def test_the_deflation_removes_the_rigid_path_poles_and_keeps_the_count():
    """g vanishes at the rigid-path frequency and its mirror (and every copy shifted by
    Omega_1), and tends to 1 deep below the axis, so g D winds as D does."""
    w = st.rigid_path_frequencies(P, "mass")[0]
    om1 = 2 * np.pi * P.v / P.L
    g = st.deflation(P, "mass", np.array([w, -w, w + 3 * om1, 5.0 - 40j]))
    assert_allclose(g[:3], 0.0, atol=1e-12)
    assert abs(g[3] - 1) < 1e-5                     # e^{-40 T} with T = 0.32 s
    assert_allclose(st.deflation(P.replace(k_c=np.inf), "mass", [5.0 - 1j]), [1.0])


def test_free_vibration_numerics_sample_the_harmonics_and_cover_the_window():
    from pviaduct_lite.model.parameters import ParameterError
    from pviaduct_lite.periodic.crossing_stability import (StabilitySetting,
                                                           free_vibration_numerics)
    for N, dte in ((30, 2), (15, 4), (25, 2), (60, 1), (5, 12)):
        q = free_vibration_numerics(P, N, 85.0)
        assert (q.n_harmonics, q.dt_elements) == (N, dte)
        dt = dte * P.L / P.n_beam / P.v
        assert q.n_freq % 2 == 1 and 85.0 <= q.n_freq * dt < 85.0 + 2 * dt
    with pytest.raises(ParameterError, match="n_harmonics = 61 is outside"):
        free_vibration_numerics(P, 61, 85.0)
    for bad in ({"eps": 0.0}, {"eps": -1.0}, {"window": 0.0}, {"n_points": 4},
                {"count_harmonics": 0}):
        with pytest.raises(ParameterError, match=f"{next(iter(bad))} = "):
            StabilitySetting(**bad)


def test_the_mode_is_the_null_vector_of_the_interaction_matrix():
    """At a root found on the tiny model, converged there to 1e-10 rad/s, the force
    coefficients f solve A f = 0 (|A f| / |A| below 1e-5 against 1e-2 for a random
    vector)."""
    from pviaduct_lite.periodic.crossing_stability import (StabilitySetting,
                                                           crossing_stability,
                                                           free_vibration_numerics)
    from pviaduct_lite.periodic.interaction import interaction_matrix
    from pviaduct_lite.periodic.sampling import path_frequencies

    tiny = Parameters.paper().replace(**{**CHECK_DEFAULTS, "n_beam": 12, "n_pier": 4,
                                         "n_harmonics": 3, "k_c": 1e8, "v": 130.0})
    r = crossing_stability(tiny, "out", models=("mass",))["mass"]
    assert r.verdict == "unstable", r.reason
    fv = st.FreeVibration.build(free_vibration_numerics(tiny, 3, StabilitySetting().window),
                                "out")
    root = st.secant_root(fv, "mass", r.sigma, 1e-3, tol=1e-10)
    assert abs(root - r.sigma) < 1e-3                 # the polish's tolerance
    om, f = fv.mode("mass", root)
    assert_allclose(om, path_frequencies(fv.j, tiny.v, tiny.L) + root)
    A = interaction_matrix(tiny, "mass", fv.coefficients(root), om)
    assert np.linalg.norm(A @ f) < 1e-5 * np.linalg.norm(A, 2)
    rand = np.random.default_rng(0).normal(size=len(f))
    assert np.linalg.norm(A @ rand) > 1e-2 * np.linalg.norm(A, 2) * np.linalg.norm(rand)


class _Roots(_OneRoot):
    """D = prod_r (1 - e^{i (r - sigma) T}): roots r (and their copies shifted by
    Omega_1), each the divided factor of the count; ``calls`` counts evaluations."""

    def __init__(self, roots):
        super().__init__(0j)
        self.roots, self.calls = list(roots), 0

    def characteristic(self, model, sigma):
        self.calls += 1
        return complex(np.prod([1 - np.exp(1j * (r - sigma) * self.T) for r in self.roots]))


def test_the_count_divides_out_the_roots_it_reaches_and_stays_exact():
    """A mirror pair 0.06 1/s below the line (as the paper's example out of plane) and a
    pair 0.05 1/s above it: dividing the reached roots out counts the same as refining
    alone, on fewer line points, and the pair below comes out reached.  A pair whose
    mirror is off by 0.3 rad/s (the divided mirror then no root) is still counted
    exactly, the argument principle counting the pole left behind with the opposite
    sign, and the roots reached come first."""
    from pviaduct_lite.periodic.counting import count_line

    om1 = 2 * np.pi * P.v / P.L
    r = 6.0 - 0.16j
    pair = _Roots([r, complex(om1 - r.real, r.imag), 11.0 - 0.05j, om1 - 11.0 - 0.05j])
    n_div, sig_div, _, below = count_line(pair, ("mass",), 0.1)["mass"]
    n_ref, sig_ref, _, none = count_line(pair, ("mass",), 0.1, divide=False)["mass"]
    assert n_div == n_ref == 2 and none == []
    assert len(sig_div) < len(sig_ref)
    reached = sorted((z for z, _ in below), key=lambda z: z.real)
    tol = st.COUNT_TOL * om1                 # Muller's step bound at |sigma| <= Omega_1
    assert_allclose(reached, [r, complex(om1 - r.real, r.imag)], atol=tol)
    off = _Roots([r, complex(om1 - r.real + 0.3, r.imag)])
    n_off, _, _, below_off = count_line(off, ("mass",), 0.1)["mass"]
    assert n_off == 2
    assert_allclose(sorted((z for z, _ in below_off[:2]), key=lambda z: z.real),
                    [r, complex(om1 - r.real + 0.3, r.imag)], atol=tol)
    assert count_line(off, ("mass",), 0.1, divide=False)["mass"][0] == 2
    # the verdict reaches both without a Muller iteration of its own
    v = st.least_stable(pair, "mass", eps=0.1)
    assert v.verdict == "unstable" and v.count == 2
    assert_allclose(v.growth_rate, 0.16, atol=tol)


def test_the_polish_from_the_count_slope_saves_evaluations():
    """The coarse root 3 - 0.5i, the fine one 3.03 - 0.47i: the Newton step with the
    coarse slope D'(3 - 0.5i) = i T starts the secant within a tenth of the move, so
    it reaches the fine root in fewer evaluations than the secant from a small step,
    to its tolerance."""
    from pviaduct_lite.periodic.roots import polish_root, polish_tolerance

    coarse, fine = 3.0 - 0.5j, 3.03 - 0.47j
    counts = {}
    for slope in (None, 1j * P.L / P.v):
        f = _Roots([fine])
        got = polish_root(f, "mass", coarse, scale=0.5, slope=slope)
        assert abs(got - fine) < polish_tolerance(0.5)
        counts[slope is None] = f.calls
    assert counts[False] < counts[True], counts
