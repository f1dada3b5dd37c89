"""The time step's linear algebra: the band numbering, the factorizations and the two
solvers of the integrator, which must give the same histories."""

import numpy as np
import pytest
import scipy.sparse as sp

from pviaduct_lite import Parameters
from pviaduct_lite.time_domain.comparison import CHECK_DEFAULTS, coupled_columns
from pviaduct_lite.time_domain.driver import Column, simulate
from pviaduct_lite.time_domain.integrator import NewmarkZener
from pviaduct_lite.time_domain.solvers import (BandedCholesky, BandedLU, SparseLU,
                                               factorize, half_bandwidth)
from pviaduct_lite.time_domain.viaduct import finite_viaduct

P = Parameters.paper().replace(**CHECK_DEFAULTS)
HISTORIES = ("force", "contact", "probe", "wheel")


def largest_difference(a, b) -> float:
    """The largest difference of all histories, relative to each history's largest value."""
    return max(float(np.nanmax(np.abs(getattr(a, q) - getattr(b, q)))
                     / np.nanmax(np.abs(getattr(b, q)))) for q in HISTORIES)


def crossing(plane, contact, solver="banded", change=0.0):
    """Both vehicles (cosine and sine runs) on 4 spans under a strong wave (amplitude
    changed by the relative ``change``) and the weight, across two joints; the
    histories are scaled back by 1 + change."""
    p = P.replace(include_weight=True, Gamma_a=0.05 * (1 + change))
    r = simulate(p, plane, 4, coupled_columns(), t_end=0.3 + 2.2 * p.L / p.v,
                 t_enter=0.3, contact=contact, solver=solver)
    for q in HISTORIES:
        setattr(r, q, getattr(r, q) / (1 + change))
    return r


@pytest.mark.parametrize("plane", ["in", "out"])
@pytest.mark.parametrize("contact", ["bilateral", "unilateral"])
def test_banded_and_superlu_steps_give_the_same_histories(plane, contact):
    """The banded Cholesky in the band numbering and SuperLU in the assembly's, on a
    crossing with two joint events and, unilateral in-plane, wheels in flight: the
    histories agree to 1e-10 of their largest value in-plane.  Out-of-plane the
    histories themselves carry ~1e-9 of round-off (the lateral modes on the lossless
    bearings near f_s keep what each step's round-off adds): changing the wave's
    amplitude by 1e-15 moves them by as much, whatever the solver, and the two solvers
    agree to within three times that."""
    r = {s: crossing(plane, contact, s) for s in ("banded", "splu")}
    on = ~np.isnan(r["splu"].x)
    assert r["splu"].x[on].max() > 2 * P.L                      # two joints crossed
    if contact == "unilateral" and plane == "in":
        assert (r["splu"].force[on] == 0).sum() > 10              # the wheels fly
    d = largest_difference(r["banded"], r["splu"])
    if plane == "in":
        assert d < 1e-10
    else:
        floor = largest_difference(crossing(plane, contact, "splu", 1e-15), r["splu"])
        assert 1e-10 < floor < 1e-8 and d < 3 * floor


def test_a_column_does_not_depend_on_its_companions():
    """A run alone and the same run within a batch (the columns share the factorization
    and, until the vehicles enter, one state per wave; the vehicles are stepped as one
    block-diagonal system) give the same histories, to the round-off that the contact
    force k_c (z - w) carries (1e-10 of its largest value)."""
    kw = dict(t_end=0.3 + 1.2 * P.L / P.v, t_enter=0.3)
    alone = simulate(P, "in", 3, [Column("mss", -np.pi / 2)], **kw)
    batch = simulate(P, "in", 3, coupled_columns(), **kw)
    for q in HISTORIES:
        a, b = getattr(alone, q)[..., 0], getattr(batch, q)[..., 3]
        k0 = int(round(0.3 / alone.dt))                       # the vehicles enter
        np.testing.assert_array_equal(b[:k0], a[:k0])
        assert np.nanmax(np.abs(b - a)) < 1e-9 * np.nanmax(np.abs(a))


@pytest.mark.parametrize("plane, ends", [("in", "piers"), ("out", "piers"),
                                         ("in", "abutments")])
def test_band_numbering_covers_the_free_dofs_with_a_narrow_band(plane, ends):
    vd = finite_viaduct(P, plane, 7, ends=ends)
    order = vd.band_order()
    np.testing.assert_array_equal(np.sort(order), vd.chain.free)
    A = (abs(vd.K_inf) + abs(vd.K_s) + abs(vd.M)).tocsr()
    assert half_bandwidth(A[vd.chain.free][:, vd.chain.free]) > 400   # the assembly's
    assert half_bandwidth(A[order][:, order]) <= 12


def test_the_step_matrix_is_factorized_by_banded_cholesky():
    """S = c_m M + c_d C + K' is symmetric positive definite: the banded Cholesky; its
    triangular kernel (SciPy's SuperLU one, or LAPACK's) solves to round-off."""
    vd = finite_viaduct(P, "in", 5, absorbing_spans=1)
    st = NewmarkZener(vd, 1e-3, 2)
    assert isinstance(st.factor, BandedCholesky)
    b = np.random.default_rng(0).standard_normal((st.n_free, 3))
    x = st.factor.solve(b)
    assert np.abs(st.S @ x - b).max() < 1e-12 * np.abs(b).max()
    np.testing.assert_allclose(st.factor._superlu(b), st.factor._lapack(b), rtol=1e-12,
                               atol=1e-12 * np.abs(x).max())


def test_a_matrix_that_is_not_positive_definite_falls_back_to_banded_lu():
    rng = np.random.default_rng(1)
    n = 40
    A = sp.diags([rng.standard_normal(n - 1), rng.standard_normal(n) * 3 - 1,
                  rng.standard_normal(n - 1)], [-1, 0, 1]).tocsr()
    A = (A + A.T).tocsr()
    A[0, 0] = -5.0                                   # symmetric, indefinite
    f = factorize(A, "banded")
    assert isinstance(f, BandedLU)
    b = rng.standard_normal(n)
    np.testing.assert_allclose(A @ f.solve(b), b, atol=1e-10)
    assert isinstance(factorize(A, "splu"), SparseLU)
    with pytest.raises(ValueError, match="solver = 'dense'"):
        factorize(A, "dense")
