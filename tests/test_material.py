"""Complex moduli: Cole-Cole limits, symmetry, passivity, Zener limit, dispersion."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from pviaduct_lite.model import material
from pviaduct_lite.model.parameters import Parameters

EPS = np.finfo(float).eps
P = Parameters.paper()
EI, BETA, ALPHA, ETA = P.E_inf, P.beta, P.alpha, P.eta
W = np.logspace(-3, 9, 241)            # positive angular frequencies, rad/s


def cc(w, beta=BETA, alpha=ALPHA):
    return material.cole_cole(w, EI, beta, alpha, ETA)


def test_static_limit():
    # E(0) = E_inf (1 - (1 - beta)): two roundings of O(eps) each
    assert_allclose(cc(0.0), BETA * EI, rtol=4 * EPS)
    assert np.imag(cc(0.0)) == 0.0


def test_high_frequency_limit():
    w = 1e12
    E = cc(w)
    # |1 + z| >= |z| since Re z > 0, so |E - E_inf| <= E_inf (1-beta)/(w eta)^alpha exactly
    bound = EI * (1 - BETA) / (w * ETA) ** ALPHA
    assert abs(E - EI) <= bound
    # leading term -E_inf (1-beta)/z; next term is relatively 1/|z| (= 2.4 % here)
    z = (1j * w * ETA) ** ALPHA
    lead = -EI * (1 - BETA) / z
    assert abs((E - EI) - lead) <= abs(lead) / (abs(z) - 1)


def test_conjugate_symmetry():
    # principal branch: (-i w eta)^alpha = conj((i w eta)^alpha); only round-off differs
    assert_allclose(cc(-W), np.conj(cc(W)), rtol=1e-14)


def test_passive_loss():
    # e^{+i w t}: dissipation <=> Im E > 0 for w > 0
    assert np.all(np.imag(cc(W)) > 0)
    assert np.all(material.loss_factor(cc(W)) > 0)


def test_loss_peak_at_omega_eta_one():
    # Im[-1/(1+r e^{ia})] is extremal at r = 1 for every alpha, with
    # Im E = E_inf (1-beta)/2 tan(pi alpha/4) there; formula and code differ by round-off
    E1 = cc(1.0 / ETA)
    assert_allclose(E1.imag, EI * (1 - BETA) / 2 * np.tan(np.pi * ALPHA / 4), rtol=1e-13)
    assert np.all(np.imag(cc(W)) <= E1.imag * (1 + 1e-14))


def test_zener_limit():
    # alpha = 1: standard linear solid (E_0 + i w eta E_inf)/(1 + i w eta)
    zener = (BETA * EI + 1j * W * ETA * EI) / (1 + 1j * W * ETA)
    assert_allclose(cc(W, alpha=1.0), zener, rtol=1e-14)   # two algebraic forms, round-off only
    # Zener loss factor x(1-beta)/(beta + x^2), x = w eta, peaks at x = sqrt(beta)
    # with (1-beta)/(2 sqrt(beta))
    w_pk = np.sqrt(BETA) / ETA
    assert_allclose(material.loss_factor(cc(w_pk, alpha=1.0)),
                    (1 - BETA) / (2 * np.sqrt(BETA)), rtol=1e-13)


def test_beta_one_is_elastic():
    # beta = 1: no relaxation, E = E_inf at every frequency, exactly
    assert_allclose(cc(W, beta=1.0), EI, rtol=0, atol=0)


def test_scalar_and_array():
    e = cc(2.0 * np.pi * 3.0)
    assert np.ndim(e) == 0 and np.iscomplexobj(e)
    arr = cc(W[:5])
    assert arr.shape == (5,)
    assert_allclose(arr, [cc(w) for w in W[:5]], rtol=0)
    assert cc(np.ones((2, 3))).shape == (2, 3)


def test_storage_modulus_increases_with_frequency():
    # Kramers-Kronig: positive loss <=> storage modulus rising with |w|
    # (d/dr Re 1/(1 + r e^{ia}) = -(cos a + 2r + r^2 cos a)/den^2 < 0)
    Ere = np.real(cc(W))
    assert np.all(np.diff(Ere) > 0)
    assert_allclose(np.real(cc(-W)), Ere, rtol=1e-14)
    assert BETA * EI < Ere[0] and Ere[-1] < EI


def test_elastic_and_kelvin_voigt():
    E = material.elastic(3.0e10)
    assert_allclose(E(W), 3.0e10, rtol=0)
    assert np.iscomplexobj(E(W)) and np.ndim(E(1.0)) == 0
    kv = material.kelvin_voigt(3.0e10, 2e-3)
    assert_allclose(kv(W), 3.0e10 + 1j * 3.0e10 * 2e-3 * W, rtol=1e-15)
    assert_allclose(kv(-W), np.conj(kv(W)), rtol=0)
    assert np.all(kv(W).imag > 0)


def test_cole_cole_modulus_of_parameters():
    """The modulus of the paper's Parameters against closed forms written out by hand
    (Table 1: E_inf = 40 GPa, beta = 0.58, alpha = 0.18, eta = 1 ms): E(0) = beta E_inf
    = 23.2 GPa, and at omega eta = 1, (i omega eta)^alpha = cos(pi alpha/2) + i sin(pi alpha/2)
    (principal branch), so E = E_inf [1 - (1 - beta) / (1 + e^{i pi alpha/2})]."""
    E = material.cole_cole_modulus(P)
    assert E(0.0) == pytest.approx(0.58 * 4.0e10, rel=1e-15)
    z = complex(math.cos(math.pi * 0.18 / 2), math.sin(math.pi * 0.18 / 2))
    ref = 4.0e10 * (1 - 0.42 / (1 + z))
    # two roundings of the same complex power: 1e-15
    assert_allclose(E(1.0 / 1e-3), ref, rtol=1e-14)


def test_shear_modulus():
    assert_allclose(material.shear_modulus(2.4e10, 0.2), 1.0e10, rtol=1e-15)


@pytest.mark.parametrize("beta, alpha", [(0.0, 0.5), (1.5, 0.5), (-0.1, 0.5),
                                         (0.5, 0.0), (0.5, 1.5), (0.5, -1.0)])
def test_invalid_beta_alpha(beta, alpha):
    with pytest.raises(ValueError):
        material.cole_cole(1.0, EI, beta, alpha, ETA)


@pytest.mark.parametrize("E_inf, eta", [(0.0, 1e-3), (4e10, 0.0), (-1.0, 1e-3)])
def test_invalid_scale(E_inf, eta):
    with pytest.raises(ValueError):
        material.cole_cole(1.0, E_inf, BETA, ALPHA, eta)
