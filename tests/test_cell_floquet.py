"""Cell assembly, Floquet reduction, the two solvers and the band structure."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from pviaduct_lite.periodic import bands, floquet
from pviaduct_lite.references import brute_force
from pviaduct_lite.periodic.cell import build_cell, springs
from pviaduct_lite.model.planes import DOF_NAMES
from pviaduct_lite.model.parameters import Parameters

EPS = np.finfo(float).eps
P = Parameters.paper()
PLANES = ["in", "out"]
SPRING_NAMES = [f"k_{t}_{d}" for t in ("bb", "lp", "rp") for d in ("ux", "uz", "ry", "rx", "uy", "rz")]


@pytest.fixture(scope="module")
def cells():
    return {pl: build_cell(P, pl) for pl in PLANES}


@pytest.fixture(scope="module")
def solvers(cells):
    return {pl: floquet.FloquetSolver(cells[pl]) for pl in PLANES}


def dense(A):
    return A.toarray()


# ------------------------------------------------------------------ matrices
@pytest.mark.parametrize("plane", PLANES)
def test_matrices_symmetric(cells, plane):
    c = cells[plane]
    for A in (c.K_el, c.M, c.K0):
        A = dense(A)
        assert np.isrealobj(A)
        # assembled by summing the same (symmetric) element entries: exact symmetry
        assert_allclose(A, A.T, rtol=0, atol=0)
    for kL in (0.0, 0.3, 1.0, np.pi, 2.5):
        Ks = dense(c.spring_stiffness(kL / P.L))
        assert_allclose(Ks, Ks.conj().T, rtol=0, atol=1e-15 * np.abs(Ks).max())


@pytest.mark.parametrize("plane", PLANES)
def test_brillouin_periodicity_and_time_reversal(cells, plane):
    c = cells[plane]
    for kL in (0.2, 1.3, 2.9):
        k = kL / P.L
        K = dense(c.stiffness(k))
        scale = np.abs(dense(c.spring_stiffness(k))).max()
        # e^{i(k + 2pi/L)L} = e^{ikL} up to ~eps * |kL + 2pi| rounding of the phase
        assert_allclose(dense(c.stiffness(k + 2 * np.pi / P.L)), K, rtol=0, atol=1e-14 * scale)
        assert_allclose(dense(c.stiffness(-k)), K.conj(), rtol=0, atol=1e-15 * scale)
        # only the springs depend on k: the element part is unchanged
        assert_allclose(dense(c.stiffness(k) - c.spring_stiffness(k)), dense(c.K_el), rtol=0, atol=0)


@pytest.mark.parametrize("plane", PLANES)
def test_spring_stiffness_against_hand_built_ties(cells, plane):
    """K_spring(k) rebuilt by hand from Table 2 and the Floquet rule u_{B_-1} = e^{ikL} u_{B_0}."""
    c = cells[plane]
    k = 0.77 / P.L
    ph = np.exp(1j * k * P.L)
    ks = springs(P, plane)
    n = c.ndof
    K = np.zeros((n, n), complex)
    for i, d in enumerate(DOF_NAMES[plane]):
        A, B, Pt = c.beam_dof(0, d), c.beam_dof(P.n_beam, d), c.pier_dof(P.n_pier, d)
        # tie between dof a (coefficient ca of the cell dof) and dof b: energy k |ca u_a - u_b|^2
        for (a, ca), b, kk in (((B, ph), A, ks["bb"][d]), ((B, ph), Pt, ks["lp"][d]),
                               ((A, 1.0), Pt, ks["rp"][d])):
            v = np.zeros(n, complex)
            v[a] += ca
            v[b] -= 1.0
            K += kk * np.outer(v.conj(), v)
    assert_allclose(dense(c.spring_stiffness(k)), K, rtol=0, atol=1e-15 * np.abs(K).max())


@pytest.mark.parametrize("plane, dofs", [("in", ["ux", "uz"]), ("out", ["uy"])])
def test_total_mass(cells, plane, dofs):
    c = cells[plane]
    names = DOF_NAMES[plane]
    expected = P.rho * (c.beam_section.A * P.L + c.pier_section.A * P.L_d)
    assert_allclose(expected, P.rho * (6.0 * 1.5 * 32.0 + np.pi * 1.5**2 * 12.0), rtol=1e-15)
    for d in dofs:
        t = np.zeros(c.ndof)
        t[names.index(d)::3] = 1.0          # every node, beam and pier
        # translational dof of bars and bending elements: 1^T M 1 = mu * length exactly
        assert_allclose(t @ (c.M @ t), expected, rtol=1e-13)


@pytest.mark.parametrize("plane", PLANES)
def test_numbering(cells, plane):
    c = cells[plane]
    assert c.ndof == 3 * (P.n_beam + 1 + P.n_pier + 1)
    parts = [c.base, c.boundary, c.interior]
    assert sum(len(x) for x in parts) == c.ndof
    assert_allclose(np.sort(np.concatenate(parts)), np.arange(c.ndof), rtol=0)
    # dofs touched by springs are exactly the boundary: rows of K0 and C outside it vanish
    touched = np.unique(np.concatenate([c.K0.tocoo().row, c.C.tocoo().row, c.C.tocoo().col]))
    assert set(touched) <= set(c.boundary)


# ------------------------------------------------------------------- solvers
@pytest.fixture(scope="module")
def rng():
    return np.random.default_rng(20240607)


@pytest.mark.parametrize("plane", PLANES)
def test_banded_solver_equals_sparse_lu(cells, solvers, rng, plane):
    c, s = cells[plane], solvers[plane]
    w, k = 2 * np.pi * 3.3, 1.1 / P.L
    f = rng.standard_normal(c.ndof) + 1j * rng.standard_normal(c.ndof)
    ub = rng.standard_normal(3) + 1j * rng.standard_normal(3)
    F = rng.standard_normal((c.ndof, 3))
    Df = dense(c.dynamic_stiffness(w, k))[np.ix_(c.free, c.free)]
    # two backward-stable LUs of D: they differ by <= cond(D) eps (cond measured: 1.4e8 in-plane,
    # 5.4e9 out-of-plane -> 3e-8 / 1.2e-6); the difference is round-off, not error
    tol = np.linalg.cond(Df) * EPS
    for args in ((f, None), (None, ub), (f, ub), (F, None), (F, ub)):
        u1, u2 = s.solve(w, k, *args), floquet.solve_sparse(c, w, k, *args)
        assert u1.shape == u2.shape
        assert_allclose(u1, u2, rtol=0, atol=tol * np.abs(u2).max())
        ug = np.zeros(3) if args[1] is None else args[1]
        assert_allclose(u1[c.base], ug if u1.ndim == 1 else np.repeat(ug[:, None], u1.shape[1], 1),
                        rtol=0, atol=0)


@pytest.mark.parametrize("plane", PLANES)
def test_residual(cells, solvers, rng, plane):
    c, s = cells[plane], solvers[plane]
    w, k = 2 * np.pi * 1.7, 2.6 / P.L
    f = rng.standard_normal(c.ndof) + 1j * rng.standard_normal(c.ndof)
    ub = rng.standard_normal(3)
    u = s.solve(w, k, f, ub)
    D = c.dynamic_stiffness(w, k)
    r = (D @ u - f)[c.free]
    # banded LU with partial pivoting is backward stable: ||r|| ~ (bandwidth) eps ||D|| ||u||;
    # 3 * half-bandwidth 9 ~ 27 -> 1e-14 is a generous bound (observed 5e-17)
    assert np.linalg.norm(r, np.inf) <= 1e-14 * spla.norm(D, np.inf) * np.linalg.norm(u, np.inf)


def test_solver_scales_with_modulus(cells):
    # the solve must use s(omega) = E(omega)/E_ref: compare with a cell whose modulus is
    # a real constant equal to E(omega) at this frequency (pure round-off difference)
    from pviaduct_lite.model.material import cole_cole_modulus, elastic
    w, k = 2 * np.pi * 3.0, 0.5 / P.L
    E_w = complex(cole_cole_modulus(P)(w))
    c_el = build_cell(P, "in", modulus=elastic(E_w.real))
    u_cc = floquet.FloquetSolver(cells["in"]).solve(w, k, None, np.array([0, 0.01, 0]))
    u_el = floquet.FloquetSolver(c_el).solve(w, k, None, np.array([0, 0.01, 0]))
    # the imaginary part of E changes the response: both must differ from each other...
    assert np.abs(u_cc - u_el).max() > 1e-3 * np.abs(u_cc).max()
    # ...and the elastic one equals a direct dense solve with E = Re E(w) put in by hand
    D = (E_w.real / P.E_inf) * dense(c_el.K_el) + dense(c_el.spring_stiffness(k)) - w**2 * dense(c_el.M)
    fr, g = c_el.free, c_el.base
    ref = np.linalg.solve(D[np.ix_(fr, fr)], -D[np.ix_(fr, g)] @ np.array([0, 0.01, 0]))
    assert_allclose(u_el[fr], ref, rtol=0, atol=1e-7 * np.abs(ref).max())   # cond 1.4e8 * eps = 3e-8


# --------------------------------------------------------------------- bands
@pytest.mark.parametrize("plane", PLANES)
@pytest.mark.parametrize("N", [3, 4])
def test_ring_equals_floquet_union(cells, plane, N):
    """Bloch's theorem on a ring of N spans, assembled globally without the Floquet reduction."""
    n = 20
    ring = brute_force.ring_eigenfrequencies(P, plane, N, n)
    fl = np.sort(np.concatenate([bands.floquet_eigenfrequencies(cells[plane], 2 * np.pi * m / (N * P.L), n)
                                 for m in range(N)]))[:n]
    # same discretization, so only round-off separates them: rounding the element entries
    # (~eps * 12 E I_z/h^3 = 0.15 N/m out-of-plane, 0.01 N/m in-plane) against the 1e7 springs
    # that carry the low modes gives ~1.5e-8 / 1e-9 relative; 1e-7 covers both planes
    assert_allclose(ring, fl, rtol=1e-7)


def free_free_roots(n):
    return np.array([brentq(lambda x: np.cos(x) - 1 / np.cosh(x), (j + 0.5) * np.pi - 0.5,
                            (j + 0.5) * np.pi + 0.5, xtol=1e-15) for j in range(1, n + 1)])


def cantilever(n):
    return np.array([brentq(lambda x: np.cos(x) + 1 / np.cosh(x), (j - 0.5) * np.pi - 0.5,
                            (j - 0.5) * np.pi + 0.5, xtol=1e-15) for j in range(1, n + 1)])


def test_free_free_roots_published():
    # Blevins (1979) Table 8-1: free-free beam, 1 - cos x cosh x = 0, to 8 digits
    assert_allclose(free_free_roots(5), [4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597],
                    rtol=0, atol=5e-7)


@pytest.mark.parametrize("plane", PLANES)
def test_no_springs_free_beam_plus_cantilever_pier(plane):
    """Every spring zero: the cell is a free-free beam beside a cantilever pier, for any k.
    Its spectrum is the union of classical members' frequencies (each with its FE error)."""
    q = P.replace(**{n: 0.0 for n in SPRING_NAMES})
    c = build_cell(q, plane)
    f = bands.floquet_eigenfrequencies(c, 0.37 / P.L, 18)
    E, rho, G = P.E_inf, P.rho, P.E_inf / (2 * (1 + P.nu))
    Ab, Ap = P.w_b * P.h_b, np.pi * P.R_d**2
    Iy, Iz = P.w_b * P.h_b**3 / 12, P.h_b * P.w_b**3 / 12
    Ipier = np.pi * P.R_d**4 / 4
    hb, hp = P.L / P.n_beam, P.L_d / P.n_pier
    m = 8
    j = np.arange(1, m + 1)
    bend = lambda b, EI, mu, L: b**2 * np.sqrt(EI / (mu * L**4)) / (2 * np.pi)  # noqa: E731
    ff, cr = free_free_roots(m), cantilever(m)
    fam = []      # (analytic frequency, FE error bound): Hermite (beta h)^4/1440, linear (kh)^2/24
    Ibeam = Iy if plane == "in" else Iz
    fam += [(bend(b, E * Ibeam, rho * Ab, P.L), (b / P.n_beam) ** 4 / 1440) for b in ff]
    fam += [(bend(b, E * Ipier, rho * Ap, P.L_d), (b / P.n_pier) ** 4 / 1440) for b in cr]
    if plane == "in":     # beam axial free-free, pier axial fixed-free
        c_b = c_p = np.sqrt(E / rho)
    else:                 # Saint-Venant torsion with rotary inertia rho I_p
        J = c.beam_section.J
        c_b = np.sqrt(G * J / (rho * (Iy + Iz)))
        c_p = np.sqrt(G / rho)                 # circle: J = I_p
    fam += [(jj * c_b / (2 * P.L), (jj * np.pi / P.n_beam) ** 2 / 24) for jj in j]
    fam += [((2 * jj - 1) * c_p / (4 * P.L_d), ((2 * jj - 1) * np.pi / (2 * P.n_pier)) ** 2 / 24) for jj in j]
    fam.sort()
    ex = np.array([a for a, _ in fam])[:15]
    bound = np.array([b for _, b in fam])[:15]
    # 3 rigid-body modes of the free beam: exactly 0 in exact arithmetic, round-off leaves
    # |omega^2| ~ eps * max K / m ~ 1e-6 rad^2/s^2 -> below 1e-3 Hz
    assert np.all(f[:3] < 1e-3)
    err = f[3:] / ex - 1
    assert np.all(err > 0)                           # Rayleigh-Ritz upper bounds
    assert np.all(err <= 1.05 * bound + 1e-9)        # leading FE error + round-off floor


def test_isolated_cells_give_flat_bands():
    """k_bb = k_lp = 0: nothing ties B_{n-1} to cell n, each cell (pier + beam on its right
    bearing) is isolated, so the bands do not depend on k and equal the eigenfrequencies of
    a one-span ring assembled globally (brute_force), whose closing springs are then zero."""
    q = P.replace(**{n: 0.0 for n in SPRING_NAMES if n.startswith(("k_bb", "k_lp"))})
    for plane in PLANES:
        c = build_cell(q, plane)
        f0, fh, fp = (bands.floquet_eigenfrequencies(c, kL / P.L, 10) for kL in (0.0, np.pi / 2, np.pi))
        # identical matrices at every k (C = 0): only the eigensolver's noise, ~1e-13 observed
        assert_allclose(fh, f0, rtol=1e-9)
        assert_allclose(fp, f0, rtol=1e-9)
        ring = brute_force.ring_eigenfrequencies(q, plane, 1, 10)
        # same round-off argument as the ring test
        assert_allclose(ring, f0, rtol=1e-7)
    # and the coupled default has dispersive bands (the check above can tell them apart)
    c = build_cell(P, "in")
    f0, fp = (bands.floquet_eigenfrequencies(c, kL / P.L, 10) for kL in (0.0, np.pi))
    assert np.abs(fp / f0 - 1).max() > 1e-2


@pytest.fixture(scope="module")
def band_in(cells):
    return bands.band_structure(cells["in"], n_k=9, n_bands=8)


def test_band_structure_shape_and_sorting(band_in):
    assert band_in.f.shape == (9, 8)
    assert_allclose(band_in.kL, np.linspace(0, np.pi, 9), rtol=0)
    assert np.all(np.diff(band_in.f, axis=1) >= 0)
    assert band_in.E == P.E_inf


def test_stop_and_pass_bands_complementary(band_in):
    sb, pb = band_in.stop_bands(), band_in.pass_bands()
    top = band_in.f.max()
    # stop and pass bands alternate and tile [0, top] without gaps or overlaps
    pieces = sorted([(a, b, "s") for a, b in sb] + [(a, b, "p") for a, b in pb])
    assert pieces[0][0] == 0.0 and pieces[-1][1] == top
    for (a1, b1, t1), (a2, b2, t2) in zip(pieces, pieces[1:]):
        assert b1 == a2 and t1 != t2
    assert all(a < b for a, b, _ in pieces)
    # independent membership test on a frequency grid, straight from the band ranges
    lo, hi = band_in.f.min(axis=0), band_in.f.max(axis=0)
    grid = np.linspace(0, top, 4001)[1:-1]      # interior points: no grid point hits an edge
    covered = np.array([np.any((lo <= x) & (x <= hi)) for x in grid])
    in_pass = np.array([any(a <= x <= b for a, b in pb) for x in grid])
    in_stop = np.array([any(a < x < b for a, b in sb) for x in grid])
    assert np.array_equal(covered, in_pass)
    assert np.array_equal(~covered, in_stop)


def test_bands_errors(cells):
    with pytest.raises(ValueError):
        bands.floquet_eigenfrequencies(cells["in"], 0.0, 0)
    with pytest.raises(ValueError):
        bands.floquet_eigenfrequencies(cells["in"], 0.0, 3, E=3e10 + 1e9j)
    with pytest.raises(ValueError):
        bands.band_structure(cells["in"], n_k=1)
    with pytest.raises(ValueError):
        build_cell(P, "side")
