"""Time response of the infinite viaduct to the unit moving load components (eq. 3).

The j-th unit moving load component is F_j(x, t) = delta(x - xi(t)) e^{i psi(t)} e^{i Omega_j t}
with xi = xi0 + v t, psi = omega_s t - k_s xi, Omega_j = 2 pi j v / L.  Its
space-time transform is 2 pi e^{i(k - k_s) xi0} delta(omega - Omega_j - k v - psi'),
so (eq. 3)

    chi_j(x, t) = 1/(2 pi v) int e^{i(k_j - k_s) xi0} h(x, k_j, omega) e^{i omega t} d omega,
    k_j = (omega - Omega_j - psi') / v = k_0 - 2 pi j / L,

h being the response to the distributed load e^{i(omega t - k x)}
(:mod:`pviaduct_lite.moving_load`).  The integral is the paper's DFT: n_freq
points omega_m = m d_omega, |m| <= (n_freq - 1)/2, d_omega = 2 pi / (n_freq dt),
dt = dt_elements (L / n_beam) / v; the time response is periodic with period
2 pi / d_omega (320 s on the paper's grid).

Optionally the integrand is evaluated on the line omega - i eps ("exponential
window"): the integral then gives chi e^{-eps t} and is multiplied back by
e^{eps t}; the periodic images are damped by e^{-eps 2 pi / d_omega}.

SI units: s, rad/s, m, and the response per unit load amplitude (m/N).
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
import multiprocessing

import numpy as np
from numpy.typing import NDArray

from .cell import build_cell, check_plane
from .material import Modulus
from .moving_load import MovingLoadCell
from .parameters import ParameterError, Parameters


@dataclass(frozen=True)
class Sampling:
    """Frequency grid and time step of the frequency integral (SI)."""

    dt: float
    n_freq: int
    d_omega: float
    samples_per_span: int

    @property
    def omega(self) -> NDArray:
        m = np.arange(self.n_freq) - (self.n_freq - 1) // 2
        return m * self.d_omega

    @property
    def period(self) -> float:
        """2 pi / d_omega: the period of the computed time response, s."""
        return 2 * np.pi / self.d_omega


def sampling(p: Parameters) -> Sampling:
    """The paper's sampling: dt = time to pass ``dt_elements`` beam elements."""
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


@dataclass
class ContactResponse:
    """chi_j at the moving contact point during the passage of the cell's span.

    ``chi[c, i]`` is the response (m/N) at beam node x[c] (m) at time t[c] =
    (x[c] - xi0)/v (s), to harmonic j[i]; psi_dot = psi' (rad/s).
    """

    x: NDArray
    t: NDArray
    j: NDArray
    chi: NDArray
    psi_dot: float
    v: float
    L: float

    @property
    def n_samples(self) -> int:
        return len(self.x)

    def omega_m(self, m: NDArray) -> NDArray:
        """Omega_m = 2 pi m v / L, rad/s."""
        return 2 * np.pi * np.asarray(m) * self.v / self.L

    def fourier(self) -> tuple[NDArray, NDArray]:
        """Fourier coefficients along the path: chi_j(xi(t), t) = e^{i psi' t} sum_m c[i, m] e^{i Omega_m t}.

        From the n_s samples of one passage (quasi-periodicity makes one passage
        enough): m = -n_s/2 .. n_s/2 - 1 (numpy.fft order shifted).  Returns
        (m, c) with c of shape (J, n_s).
        """
        n = self.n_samples
        t = self.t
        base = self.chi * np.exp(-1j * self.psi_dot * t)[:, None]      # periodic in t, period T
        # t = t0 + c T/n; the DFT needs samples from t0: c_m = (1/n) sum base e^{-i Omega_m t}
        m = np.fft.fftshift(np.fft.fftfreq(n, 1.0 / n)).astype(int)
        E = np.exp(-1j * self.omega_m(m)[None, :] * t[:, None])        # (n, M)
        return m, (base.T @ E) / n


_JOBS: dict = {}


def _integrate(key: int, lo: int, hi: int) -> NDArray:
    """Frequency blocks lo..hi of one contact_response job (runs in a worker)."""
    mlc, p, j, psi_dot, k_s, eps, t, omega, batch = _JOBS[key]
    acc = np.zeros((len(t), len(j)), complex)
    scale = (omega[1] - omega[0]) / (2 * np.pi * p.v)
    for s0 in range(lo, hi, batch):
        w = omega[s0:min(s0 + batch, hi)]
        we = w - 1j * eps if eps else w            # the integration line
        fp = mlc.frequency_part(we)
        k0 = (we - psi_dot) / p.v
        kj = k0[:, None] - 2 * np.pi * j[None, :] / p.L
        phase = np.exp(1j * (kj - k_s) * p.xi0) if p.xi0 else None
        W = scale * np.exp(1j * np.outer(w, t) + eps * t[None, :])
        try:
            acc += mlc.accumulate(fp, k0, j, W, phase)
        except np.linalg.LinAlgError as err:
            raise np.linalg.LinAlgError(
                f"the Floquet cell is singular at a frequency of [{w[0]:.6g}, {w[-1]:.6g}] rad/s "
                f"for psi' = {psi_dot:.6g} rad/s and v = {p.v:g} m/s: an undamped free wave of the "
                "viaduct moves with the load (a critical speed); use a lossy modulus, eps > 0, "
                f"or change v or f_s ({err})") from None
    return acc


def workers() -> int:
    """Processes for the frequency integral: PVIADUCT_WORKERS, default 1.

    Measured on this 2-core machine (python -m pviaduct_lite.bench): the paper-size
    example takes 11.9 s in one process and 14.5 s with two forked workers (the
    blocks are memory-bound and OpenBLAS already threads the products), so one
    process is the default; the option stays for machines with more cores.
    """
    n = os.environ.get("PVIADUCT_WORKERS")
    if n is not None:
        if not n.isdigit() or int(n) < 1:
            raise ValueError(f"PVIADUCT_WORKERS = {n!r} must be an integer >= 1")
        return int(n)
    return 1


def contact_response(p: Parameters, plane: str, harmonics: NDArray, psi_dot: float,
                     k_s: float = 0.0, modulus: Modulus | None = None, eps: float = 0.0,
                     batch: int = 4000, cell_solver: MovingLoadCell | None = None
                     ) -> ContactResponse:
    """chi_j(xi(t), t) of eq. 3 while the vehicle crosses the cell's beam.

    Parameters
    ----------
    p : Parameters
        Model inputs (v, xi0, n_freq, dt_elements, mesh, material).
    plane : {'in', 'out'}
    harmonics : array of int
        The j of the load components.
    psi_dot : float
        psi' = omega_s - k_s v, rad/s (0 for a constant or weight load).
    k_s : float
        Seismic wavenumber in the phase e^{i(k_j - k_s) xi0}, rad/m.
    modulus : callable, optional
        E(omega) (default Cole-Cole); must accept complex omega if eps > 0.
    eps : float
        Exponential-window shift, 1/s (0 = the paper's plain DFT).
    batch : int
        Frequencies per vectorised block (memory ~ batch * 50 kB).
    """
    check_plane(plane)
    if eps < 0:
        raise ValueError(f"eps = {eps} must be >= 0 (1/s)")
    grid = sampling(p)
    j = np.atleast_1d(np.asarray(harmonics, int))
    mlc = cell_solver or MovingLoadCell(build_cell(p, plane, modulus), stride=p.dt_elements)
    x = mlc.x
    t = (x - p.xi0) / p.v
    omega = grid.omega
    key = id(mlc)
    _JOBS[key] = (mlc, p, j, psi_dot, k_s, eps, t, omega, batch)
    try:
        n_w = workers()
        n = len(omega)
        if n_w > 1 and n > 4 * batch:
            # the frequency sum splits into independent halves: one forked worker each
            # (fork: the workers inherit the job, nothing is pickled but two integers)
            cuts = np.linspace(0, n, n_w + 1).astype(int)
            ctx = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(max_workers=n_w, mp_context=ctx) as ex:
                parts = [ex.submit(_integrate, key, int(a), int(b)) for a, b in zip(cuts, cuts[1:])]
                acc = sum(f.result() for f in parts)
        else:
            acc = _integrate(key, 0, n)
    finally:
        _JOBS.pop(key, None)
    if not np.all(np.isfinite(acc)):
        raise np.linalg.LinAlgError(
            f"the frequency integral of eq. 3 is not finite (v = {p.v:g} m/s, psi' = "
            f"{psi_dot:.6g} rad/s): a load harmonic meets an undamped resonance of the cell")
    return ContactResponse(x=x, t=t, j=j, chi=acc, psi_dot=psi_dot, v=p.v, L=p.L)


def response_at(p: Parameters, plane: str, harmonic: int, psi_dot: float, x: float,
                t: NDArray, k_s: float = 0.0, modulus: Modulus | None = None,
                batch: int = 4000) -> NDArray:
    """chi_j(x, t) at a fixed beam node x (m, any span) for times t (s).

    The general form of eq. 3 (no moving observer): used to check the contact
    path and for time histories at fixed points.  x must be a beam node.
    """
    grid = sampling(p)
    mlc = MovingLoadCell(build_cell(p, plane, modulus), stride=1)
    h = p.L / p.n_beam
    n = int(np.floor(x / p.L + 1e-12))
    node = int(round((x - n * p.L) / h))
    if abs(x - n * p.L - node * h) > 1e-9 * p.L:
        raise ValueError(f"x = {x} m is not a beam node (spacing {h} m)")
    t = np.atleast_1d(np.asarray(t, float))
    acc = np.zeros(len(t), complex)
    omega = grid.omega
    scale = grid.d_omega / (2 * np.pi * p.v)
    for s0 in range(0, len(omega), batch):
        w = omega[s0:s0 + batch]
        fp = mlc.frequency_part(w)
        k0 = (w - psi_dot) / p.v
        kj = k0 - 2 * np.pi * harmonic / p.L
        H = mlc.receptance(fp, k0, np.array([harmonic]))[:, node, 0]   # (B,)
        H = H * np.exp(1j * (kj - k_s) * p.xi0) * np.exp(-1j * k0 * n * p.L)
        acc += scale * (np.exp(1j * np.outer(t, w)) @ H)
    return acc
