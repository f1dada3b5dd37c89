"""Single members (one beam, one pier) for checking the element discretization.

FE eigenfrequencies of a member on classical supports, and the analytical
Euler-Bernoulli values they must approach (Blevins 1979, Table 8-1).  Hz.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from . import elements
from .eigen import lowest_frequencies


def fe_bending_frequencies(EI: float, mu: float, length: float, n_el: int,
                           supports: str, n_modes: int) -> NDArray:
    """Lowest bending eigenfrequencies (Hz) of an FE member.

    supports: 'simply-supported' (w = 0 at both ends) or 'cantilever'
    (w = phi = 0 at s = 0).  mu = rho A in kg/m, EI in N m^2.
    """
    Ke, Me = elements.bending(EI, mu, length / n_el)
    K, M = elements.assemble_chain(Ke, Me, n_el)
    n = K.shape[0]
    if supports == "simply-supported":
        fixed = [0, n - 2]
    elif supports == "cantilever":
        fixed = [0, 1]
    else:
        raise ValueError(f"supports = {supports!r}; use 'simply-supported' or 'cantilever'")
    keep = np.setdiff1d(np.arange(n), fixed)
    return lowest_frequencies(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], n_modes)


def fe_rod_frequencies(stiff: float, inertia: float, length: float, n_el: int,
                       n_modes: int) -> NDArray:
    """Fixed-free bar (stiff = EA, inertia = rho A) or shaft (GJ, rho I_p), Hz."""
    Ke, Me = elements.bar(stiff, inertia, length / n_el)
    K, M = elements.assemble_chain(Ke, Me, n_el)
    return lowest_frequencies(K[1:, 1:], M[1:, 1:], n_modes)


def simply_supported_frequencies(EI: float, mu: float, length: float, n_modes: int) -> NDArray:
    """f_n = (n pi / L)^2 sqrt(EI / mu) / (2 pi), Hz (Blevins 1979)."""
    n = np.arange(1, n_modes + 1)
    return (n * np.pi / length) ** 2 * np.sqrt(EI / mu) / (2 * np.pi)


def cantilever_roots(n_modes: int) -> NDArray:
    """Roots beta_n L of 1 + cos(x) cosh(x) = 0 (1.8751, 4.6941, 7.8548, ...)."""
    f = lambda x: np.cos(x) + 1.0 / np.cosh(x)  # same roots, no overflow  # noqa: E731
    # one root within 0.5 of each (2n - 1) pi / 2, where cos changes sign
    # (1/cosh x is below 0.61 there, smaller than |cos| at the bracket ends)
    return np.array([brentq(f, (2 * n - 1) * np.pi / 2 - 0.5, (2 * n - 1) * np.pi / 2 + 0.5,
                            xtol=1e-15)
                     for n in range(1, n_modes + 1)])


def cantilever_frequencies(EI: float, mu: float, length: float, n_modes: int) -> NDArray:
    """f_n = (beta_n L)^2 sqrt(EI / (mu L^4)) / (2 pi), Hz (Blevins 1979)."""
    b = cantilever_roots(n_modes)
    return b**2 * np.sqrt(EI / (mu * length**4)) / (2 * np.pi)


def rod_fixed_free_frequencies(stiff: float, inertia: float, length: float,
                               n_modes: int) -> NDArray:
    """f_n = (2n - 1) c / (4 L), c = sqrt(stiff / inertia), Hz."""
    n = np.arange(1, n_modes + 1)
    return (2 * n - 1) * np.sqrt(stiff / inertia) / (4 * length)
