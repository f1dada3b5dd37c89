"""Rayleigh wave of the homogeneous elastic half-space (the seismic input).

Speeds in m/s.  With z up, the half-space z <= 0 and the time factor
e^{i(omega t - k x)}, the free-surface motion of a Rayleigh wave is
u_z = Gamma_a, u_h = +i chi_R Gamma_a (retrograde ellipse), where u_h is the
horizontal displacement along the propagation direction ("The model" page).

References: Viktorov (1967), ch. 1; Graff (1975), sec. 6.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..model.parameters import Parameters


@dataclass(frozen=True)
class RayleighWave:
    """Wave speeds (m/s) and free-surface amplitude ratio of the half-space."""

    c_S: float
    c_P: float
    c_R: float
    chi_R: float

    @property
    def xi(self) -> float:
        """c_R / c_S."""
        return self.c_R / self.c_S


def body_wave_speeds(mu: float, nu: float, rho: float) -> tuple[float, float]:
    """Shear and compression wave speeds c_S = sqrt(mu/rho),
    c_P = c_S sqrt(2(1 - nu)/(1 - 2 nu)), m/s."""
    if not (mu > 0 and rho > 0 and -1 < nu < 0.5):
        raise ValueError("need mu > 0, rho > 0 and -1 < nu < 0.5")
    c_S = math.sqrt(mu / rho)
    return c_S, c_S * math.sqrt(2 * (1 - nu) / (1 - 2 * nu))


def rayleigh_function(xi: float | np.ndarray, gamma2: float) -> float | np.ndarray:
    r"""Rayleigh's function R(xi) = (2 - xi^2)^2 - 4 sqrt(1 - xi^2) sqrt(1 - gamma^2 xi^2),

    xi = c/c_S, gamma^2 = c_S^2/c_P^2; its root in (0, 1) is c_R/c_S.
    """
    xi = np.asarray(xi, dtype=float)
    return (2 - xi**2) ** 2 - 4 * np.sqrt(1 - xi**2) * np.sqrt(1 - gamma2 * xi**2)


def rayleigh_speed(c_S: float, c_P: float) -> float:
    """Exact Rayleigh speed: the root of R(c/c_S) in (0, c_S), m/s.

    R(xi)/xi^2 -> -2(1 - gamma^2) < 0 as xi -> 0 and R(1) = 1 > 0, so the
    bracket (0, 1) holds exactly one sign change; Brent's method finds it to
    machine precision.
    """
    g2 = (c_S / c_P) ** 2
    f = lambda x: float(rayleigh_function(x, g2)) / x**2  # noqa: E731
    xi = brentq(f, 1e-6, 1.0, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    return xi * c_S


def viktorov_speed(c_S: float, nu: float) -> float:
    """Viktorov's approximation c_R ~ c_S (0.87 + 1.12 nu)/(1 + nu) (Viktorov 1967)."""
    return c_S * (0.87 + 1.12 * nu) / (1 + nu)


def surface_ratio(c_R: float, c_S: float, c_P: float) -> float:
    r"""chi_R = |u_h / u_z| at the free surface.

    From the potentials phi = A e^{qz}, psi = B e^{sz} (q = k sqrt(1 - c_R^2/c_P^2),
    s = k sqrt(1 - c_R^2/c_S^2)) and sigma_xz = 0 at z = 0:

    .. math:: \chi_R = \frac{2 - \xi^2}{2\sqrt{1 - \gamma^2\xi^2}}, \quad \xi = c_R/c_S

    (the Rayleigh equation has been used to simplify the ratio).
    """
    xi2 = (c_R / c_S) ** 2
    g2 = (c_S / c_P) ** 2
    return (2 - xi2) / (2 * math.sqrt(1 - g2 * xi2))


def surface_motion_from_potentials(c_R: float, c_S: float, c_P: float) -> complex:
    """u_h/u_z at the surface, computed independently of :func:`surface_ratio`.

    Builds the 2x2 traction-free system (sigma_zz = sigma_xz = 0 at z = 0) for
    the amplitudes (A, B) of phi = A e^{qz}, psi = B e^{sz}, u_x = phi_x - psi_z,
    u_z = phi_z + psi_x, with d/dx -> -ik and d/dz -> q or s, takes its null
    vector (SVD) and evaluates u_x = -ik A - s B, u_z = q A - ik B at z = 0.
    Returns the complex ratio u_x/u_z, expected +i chi_R.  Units cancel
    (k = 1 rad/m, mu = 1 Pa, lambda = mu (c_P^2/c_S^2 - 2)).
    """
    k, mu = 1.0, 1.0
    q = k * math.sqrt(1 - (c_R / c_P) ** 2)
    s = k * math.sqrt(1 - (c_R / c_S) ** 2)
    lam = mu * ((c_P / c_S) ** 2 - 2)
    dux_dx = np.array([-k**2, 1j * k * s])        # coefficients of (A, B)
    duz_dz = np.array([q**2, -1j * k * s])
    dux_dz = np.array([-1j * k * q, -s**2])
    duz_dx = np.array([-1j * k * q, -k**2])
    traction = np.array([lam * (dux_dx + duz_dz) + 2 * mu * duz_dz, mu * (dux_dz + duz_dx)])
    _, _, vh = np.linalg.svd(traction)
    A, B = vh[-1].conj()
    ux = -1j * k * A - s * B
    uz = q * A - 1j * k * B
    return complex(ux / uz)


def rayleigh_wave(p: Parameters) -> RayleighWave:
    """c_S, c_P, c_R and chi_R of the paper's half-space (Table 1)."""
    c_S, c_P = body_wave_speeds(p.mu_s, p.nu_s, p.rho_s)
    c_R = rayleigh_speed(c_S, c_P)
    return RayleighWave(c_S=c_S, c_P=c_P, c_R=c_R, chi_R=surface_ratio(c_R, c_S, c_P))


@dataclass(frozen=True)
class SeismicTrace:
    """The Rayleigh wave as the viaduct sees it along x (chapter 4, "The model").

    Built once per run by :func:`seismic_trace` and passed to every solver that
    needs the seismic input, so the Rayleigh equation is solved once.

    Attributes
    ----------
    wave : RayleighWave
        Speeds and surface ratio of the half-space.
    omega : float
        Seismic angular frequency omega_s, rad/s.
    k : float
        Trace wavenumber along the viaduct, k_s = (omega_s / c_R) cos theta_s, rad/m.
    theta_s : float
        Azimuth of propagation, degrees (0 = along +x).
    Gamma_a : float
        Vertical free-surface amplitude, m.
    v : float
        Vehicle speed, m/s (for the phase rate psi' seen by the vehicle).
    """

    wave: RayleighWave
    omega: float
    k: float
    theta_s: float
    Gamma_a: float
    v: float

    @property
    def psi_dot(self) -> float:
        """psi' = omega_s - k_s v: the rate of the wave's phase at the moving contact, rad/s."""
        return self.omega - self.k * self.v

    def at(self, omega: float) -> "SeismicTrace":
        """The same wave (direction, amplitude, half-space) at another frequency, rad/s."""
        w = float(omega)
        if not (w > 0 and math.isfinite(w)):
            raise ValueError(f"omega = {w} is outside the allowed range 0 < omega < inf (rad/s)")
        k = w / self.wave.c_R * math.cos(math.radians(self.theta_s))
        return SeismicTrace(wave=self.wave, omega=w, k=k, theta_s=self.theta_s,
                            Gamma_a=self.Gamma_a, v=self.v)

    def base(self, plane: str) -> np.ndarray:
        """Complex amplitudes of the pier-base dofs of cell 0 (pier at x = 0).

        in-plane (u_x, u_z, theta_y) = (i chi_R Gamma_a cos theta_s, Gamma_a, 0);
        out-of-plane (u_y, theta_x, theta_z) = (i chi_R Gamma_a sin theta_s, 0, 0).
        The amplitudes do not depend on omega (a non-dispersive half-space).
        """
        th = math.radians(self.theta_s)
        uh = 1j * self.wave.chi_R * self.Gamma_a
        if plane == "in":
            return np.array([uh * math.cos(th), self.Gamma_a, 0.0], dtype=complex)
        if plane == "out":
            return np.array([uh * math.sin(th), 0.0, 0.0], dtype=complex)
        raise ValueError(f"plane = {plane!r} is not allowed; use 'in' or 'out'")

    def base_at(self, plane: str, x: float | np.ndarray) -> np.ndarray:
        """Base amplitudes of a pier at x (m): base(plane) e^{-i k_s x}, shape (..., 3)."""
        ph = np.exp(-1j * self.k * np.asarray(x, float))
        return ph[..., None] * self.base(plane)


def seismic_trace(p: Parameters, omega: float | None = None) -> SeismicTrace:
    """The trace of the Rayleigh wave of ``p`` along the viaduct (omega default 2 pi f_s)."""
    trace = SeismicTrace(wave=rayleigh_wave(p), omega=p.omega_s, k=math.nan,
                         theta_s=p.theta_s, Gamma_a=p.Gamma_a, v=p.v)
    return trace.at(p.omega_s if omega is None else omega)
