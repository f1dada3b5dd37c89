"""The vehicle on a rigid path: its own frequencies, the poles of the characteristic
function of :mod:`~pviaduct_lite.periodic.stability` (issue 17, chapter 10).  SI units
(rad/s)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters


def rigid_path_frequencies(p: Parameters, model: str) -> NDArray:
    """The vehicle's own complex frequencies on a rigid path (rad/s, Re >= 0): the roots
    of det A_0 for one harmonic.  Moving mass on the contact spring: sqrt(k_c / M).
    MSS: with a = 1 - M_w w^2 / k_c, b = M_v w^2 / k_c and the suspension compliance
    C(w) = 1/k_I + 1/(k_II + i eta_v w), a (1 - M_v w^2 C) - b = 0, times
    k_I (k_II + i eta_v w) a polynomial of degree 5 in w (roots above the axis with a
    damper: free vibrations that decay).  A rigid contact (k_c = inf) leaves the moving
    mass none and the MSS its body on the suspension."""
    if model not in ("mass", "mss"):
        raise ValueError(f"model = {model!r}; use 'mass' or 'mss'")
    rigid = not np.isfinite(p.k_c)         # the body in contact rides the path
    if model == "mass":
        return np.array([], complex) if rigid else np.array([np.sqrt(p.k_c / p.M) + 0j])
    P = np.polynomial.Polynomial
    w = P([0.0, 1.0])
    a = P([1.0]) if rigid else 1 - p.M_w * w**2 / p.k_c
    b = P([0.0]) if rigid else p.M_v * w**2 / p.k_c
    s = p.k_II + 1j * p.eta_v * w                       # k_II + i eta_v w
    poly = a * (p.k_I * s - p.M_v * w**2 * (p.k_I + s)) - b * p.k_I * s
    roots = poly.roots()
    roots = roots[np.abs(roots) > 1e-9 * np.abs(roots).max()]
    return np.sort_complex(roots[roots.real > 0])


def periodic_factor(T: float, zeros, sigma) -> NDArray:
    """prod_r (1 - e^{-i (sigma - r) T}) over ``zeros`` r: periodic in Re sigma with
    period 2 pi / T, zero at every r + n 2 pi / T, tending to 1 deep below the axis
    (the deflation below, and the roots the count divides out,
    :mod:`~pviaduct_lite.periodic.counting`)."""
    sigma = np.asarray(sigma, complex)
    g = np.ones_like(sigma)
    for r in zeros:
        g = g * (1 - np.exp(-1j * (sigma - r) * T))
    return g


def deflation(p: Parameters, model: str, sigma) -> NDArray:
    """g(sigma) = prod_r (1 - e^{-i (sigma - p_r) T}) over the rigid-path frequencies
    p_r and their mirrors -conj(p_r) (:func:`rigid_path_frequencies`): zero at every
    p_r + n Omega_1, periodic in Re sigma, tending to 1 deep below the axis.  D has its
    poles there (det A_0 = 0), on or above the real axis; g D has none, turns slower
    along a line just below the axis, and winds as D does (g has no zero below)."""
    poles = [q for w in rigid_path_frequencies(p, model) for q in (w, -np.conj(w))]
    return periodic_factor(p.L / p.v, poles, sigma)
