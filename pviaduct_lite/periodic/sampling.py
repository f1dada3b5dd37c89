"""Sampling of the moving contact: time step, frequency grid, harmonics, path series (chapters 5-6).

The vehicle crosses one span in T = L / v; the paper samples the contact point
every ``dt_elements`` beam elements, dt = dt_elements (L / n_beam) / v, which
gives n_s = n_beam / dt_elements samples per span (60 on the paper's mesh).
Along the path every quantity of the seismic family is quasi-periodic,

    a(t) = e^{i psi' t} sum_k a_k e^{i Omega_k t},   Omega_k = 2 pi k v / L,     (eqs. 7-11)

and the n_s samples of one passage fix the coefficients a_k for |k| <= N with
2N + 1 <= n_s (the Nyquist harmonic once when 2N = n_s).  The frequency
integral of eq. 3 runs over the DFT grid omega_m = m d_omega, d_omega =
2 pi / (n_freq dt).  SI units: s, rad/s, m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.parameters import ParameterError, Parameters


@dataclass(frozen=True)
class Sampling:
    """Frequency grid and time step of the frequency integral (SI)."""

    dt: float
    n_freq: int
    d_omega: float
    samples_per_span: int

    @property
    def omega(self) -> NDArray:
        """The grid omega_m = m d_omega, |m| <= (n_freq - 1)/2, rad/s."""
        m = np.arange(self.n_freq) - (self.n_freq - 1) // 2
        return m * self.d_omega

    @property
    def period(self) -> float:
        """2 pi / d_omega: the period of the computed time response, s."""
        return 2 * np.pi / self.d_omega


def sampling(p: Parameters) -> Sampling:
    """The paper's sampling: dt = time to pass ``dt_elements`` beam elements (Section III)."""
    if p.n_beam % p.dt_elements:
        raise ParameterError(
            f"dt_elements = {p.dt_elements} must divide n_beam = {p.n_beam} "
            "(the contact point is sampled at beam nodes)")
    n_s = p.n_beam // p.dt_elements
    dt = p.dt_elements * (p.L / p.n_beam) / p.v
    # the DFT window n_freq dt must hold at least two passages of a span, or the
    # periodic images of the response overlap the passage itself
    n_min = 2 * n_s + 1
    if p.n_freq < n_min:
        raise ParameterError(
            f"n_freq = {p.n_freq} is too few frequency points for dt = {dt:.4g} s: "
            f"the time window n_freq dt must cover two span passages, n_freq >= {n_min}")
    return Sampling(dt=dt, n_freq=p.n_freq, d_omega=2 * np.pi / (p.n_freq * dt),
                    samples_per_span=n_s)


def harmonics_for(n_harmonics: int, n_samples: int) -> NDArray:
    """Harmonic indices j used with ``n_samples`` contact samples per span.

    |j| <= N while 2N + 1 <= n_samples; N = n_samples/2 (the paper: N = 30 with
    60 samples) uses the n_samples harmonics -N..N-1 a DFT of n_samples samples
    resolves (the Nyquist harmonic once).  Larger N is an error.
    """
    N = int(n_harmonics)
    if N < 0:
        raise ValueError(f"n_harmonics = {N} must be >= 0")
    if 2 * N + 1 <= n_samples:
        return np.arange(-N, N + 1)
    if 2 * N == n_samples:
        return np.arange(-N, N)
    raise ValueError(
        f"n_harmonics = {N} is larger than the {n_samples} contact samples per span allow "
        f"(N <= {n_samples // 2}); sample more often (smaller dt_elements) or lower N")


def path_frequencies(j: ArrayLike, v: float, L: float) -> NDArray:
    """Omega_j = 2 pi j v / L: the frequencies of the span-periodic harmonics, rad/s."""
    return 2 * np.pi * np.asarray(j) * v / L


def _without_phase(values: ArrayLike, t: NDArray, psi_dot: float) -> NDArray:
    """values e^{-i psi' t}: the span-periodic part, samples along the first axis."""
    values = np.asarray(values)
    return values * np.exp(-1j * psi_dot * t).reshape((len(t),) + (1,) * (values.ndim - 1))


def fourier_samples(values: ArrayLike, t: NDArray, psi_dot: float, v: float, L: float,
                    j: NDArray) -> NDArray:
    """Coefficients a_k (k in j) with values(t) = e^{i psi' t} sum_k a_k e^{i Omega_k t}.

    ``values`` has the n samples of one passage along its first axis (at the
    times t = t0 + c T/n); trailing axes are transformed together.
    """
    n = len(t)
    base = _without_phase(values, t, psi_dot)
    E = np.exp(-1j * path_frequencies(j, v, L)[None, :] * t[:, None])     # (n, K)
    return (E.T @ base) / n


def series(coeff: ArrayLike, j: NDArray, t: NDArray, psi_dot: float, v: float,
           L: float) -> NDArray:
    """e^{i psi' t} sum_k coeff_k e^{i Omega_k t} at the times t (s)."""
    Om = path_frequencies(j, v, L)
    return np.exp(1j * psi_dot * t) * (np.exp(1j * np.outer(t, Om)) @ np.asarray(coeff))


_GAUSS16 = np.polynomial.legendre.leggauss(16)


def path_coefficients(values: ArrayLike, t: NDArray, psi_dot: float, v: float, L: float,
                      j: NDArray) -> NDArray:
    """Fourier coefficients along the path by integration, not by a DFT of the samples.

    a_k = (1/T) int_{t_0}^{t_0 + T} values(t) e^{-i psi' t} e^{-i Omega_k t} dt over one
    passage of the span, ``values`` given at the n + 1 equally spaced times
    t_0 .. t_0 + T (both ends of the span: the last sample is the value just before the
    joint, the first the value just after the previous one).  The samples are
    interpolated by quadratics on pairs of intervals (n even) and each panel integrated
    with 16 Gauss points, exact to round-off for |Omega_k| dt <= pi.  Unlike
    :func:`fourier_samples`, a quantity that steps at the joint (the path under the
    wave) does not alias its slowly decaying high harmonics into the low ones.
    ``values`` has the samples along its first axis; trailing axes go together.
    """
    W, T = _panel_weights(path_frequencies(j, v, L), t)
    # the smooth part values e^{-i psi' t} is interpolated
    return (W @ _without_phase(values, t, psi_dot)) / T


def _panel_weights(Om: NDArray, t: NDArray) -> tuple[NDArray, float]:
    """W (len(Om), n + 1) and T with int_{t_0}^{t_0 + T} q(t) e^{-i Om t} dt = W @ q(t_i) for
    the piecewise-quadratic interpolant q of the n + 1 samples (:func:`path_coefficients`)."""
    t = np.asarray(t, float)
    n = len(t) - 1
    if n < 2 or n % 2:
        raise ValueError(f"path_coefficients needs an even number of intervals, got {n}")
    dt = (t[-1] - t[0]) / n
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0):
        raise ValueError("path_coefficients needs equally spaced times")
    xg, wg = _GAUSS16
    s = 0.5 * (xg + 1.0)                                  # in [0, 1] over a panel of 2 dt
    # quadratic Lagrange basis on the panel's nodes s = 0, 1/2, 1
    basis = np.stack([2 * (s - 0.5) * (s - 1.0), -4 * s * (s - 1.0), 2 * s * (s - 0.5)])
    W = np.zeros((len(Om), n + 1), complex)
    for m in range(n // 2):
        tq = t[2 * m] + 2 * dt * s                        # the panel's Gauss points
        W[:, 2 * m:2 * m + 3] += (np.exp(-1j * np.outer(Om, tq)) * (wg * dt)) @ basis.T
    return W, n * dt


def unit_path_coefficients(chi: NDArray, t: NDArray, psi_dot: float | complex, v: float,
                           L: float, j: NDArray) -> NDArray:
    """:func:`path_coefficients` of the unit-load responses chi (n + 1, J), column i the
    response to harmonic j[i], at the harmonics k = j: (K, J).

    Each column is interpolated after removing its own harmonic, chi_j e^{-i(psi' +
    Omega_j) t}, and integrated against e^{-i(Omega_k - Omega_j) t}.  The response to
    the moving harmonic j is mostly e^{i(psi' + Omega_j) t} times a function that varies
    over the span (the load's own frequency, seen from the moving contact), so what is
    interpolated is smooth; interpolating chi_j e^{-i psi' t} itself would sample a
    harmonic of 2 samples per period at |j| = N = n/2.
    """
    j = np.asarray(j)
    t = np.asarray(t, float)
    d = j[:, None] - j[None, :]                           # k - j
    lo = d.min()
    W, T = _panel_weights(path_frequencies(np.arange(lo, d.max() + 1), v, L), t)
    g = _without_phase(chi, t, psi_dot) * np.exp(-1j * np.outer(t, path_frequencies(j, v, L)))
    return np.einsum("kjs,sj->kj", W[d - lo], g) / T
