"""Frequency-dependent complex moduli (Table 1 of the paper).

Convention: time factor e^{+i omega t}, so a lossy material has Im E(omega) > 0
for omega > 0 and E(-omega) = conj(E(omega)) (the modulus of a real material).
Every function returns E in Pa for an array of angular frequencies omega (rad/s).

A *modulus* in this package is any callable ``E(omega) -> complex array``; the
shear modulus follows from Poisson's ratio, G = E / (2 (1 + nu)).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

Modulus = Callable[[ArrayLike], NDArray[np.complex128]]


def cole_cole(omega: ArrayLike, E_inf: float, beta: float, alpha: float,
              eta: float) -> NDArray[np.complex128]:
    r"""Cole-Cole Young's modulus (Table 1; "The model" page, material).

    .. math:: E(\omega) = E_\infty\left[1 - \frac{1-\beta}{1 + (i\omega\eta)^\alpha}\right]

    with the principal branch of :math:`(i\omega\eta)^\alpha`, so that
    :math:`E(0) = \beta E_\infty`, :math:`E(\pm\infty) = E_\infty` and
    :math:`E(-\omega) = \overline{E(\omega)}`.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s (any sign, zero allowed).
    E_inf : float
        Modulus as omega -> infinity, Pa.
    beta : float
        E_0 / E_inf, in (0, 1].
    alpha : float
        Cole-Cole exponent, in (0, 1].
    eta : float
        Characteristic relaxation time, s.

    Returns
    -------
    ndarray of complex
        E(omega), Pa.

    References
    ----------
    Cole & Cole (1941); the paper, Table 1.
    """
    if not 0 < beta <= 1:
        raise ValueError(f"beta = {beta} is outside the allowed range 0 < beta <= 1")
    if not 0 < alpha <= 1:
        raise ValueError(f"alpha = {alpha} is outside the allowed range 0 < alpha <= 1")
    if not (E_inf > 0 and eta > 0):
        raise ValueError("E_inf and eta must be > 0")
    w = np.asarray(omega)
    # (i w eta)^alpha on the principal branch: for real w, |w eta|^alpha e^{i sign(w) pi alpha/2};
    # complex w (a shifted integration line, Im w < 0) stays on the same branch
    z = np.power(1j * w * eta + 0j, alpha)
    return E_inf * (1.0 - (1.0 - beta) / (1.0 + z))


def elastic(E: float) -> Modulus:
    """A real, frequency-independent modulus E (Pa)."""
    def modulus(omega: ArrayLike) -> NDArray[np.complex128]:
        return np.full(np.shape(omega), E, dtype=complex)
    return modulus


def kelvin_voigt(E: float, c: float) -> Modulus:
    """Kelvin-Voigt modulus E (1 + i omega c), c the retardation time in s."""
    def modulus(omega: ArrayLike) -> NDArray[np.complex128]:
        return E * (1.0 + 1j * np.asarray(omega) * c)
    return modulus


def cole_cole_modulus(p) -> Modulus:
    """The Cole-Cole modulus of a :class:`~pviaduct_lite.model.parameters.Parameters`."""
    def modulus(omega: ArrayLike) -> NDArray[np.complex128]:
        return cole_cole(omega, p.E_inf, p.beta, p.alpha, p.eta)
    return modulus


def shear_modulus(E: ArrayLike, nu: float) -> NDArray[np.complex128]:
    """G = E / (2 (1 + nu)) of an isotropic material (beam and pier alike)."""
    return np.asarray(E) / (2.0 * (1.0 + nu))


def loss_factor(E: ArrayLike) -> NDArray[np.float64]:
    """Loss factor Im E / Re E (positive for a passive material at omega > 0)."""
    E = np.asarray(E)
    return E.imag / E.real
