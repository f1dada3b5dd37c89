"""Simply supported beam under a moving constant force: the closed-form modal series.

One simply supported Euler-Bernoulli span, independent of the finite elements
of the package (only numpy is used).  Model (Frýba 1999, ch. 1, §1.1,
eq. (1.1), with the external viscous damping 2 mu omega_b w_t replaced by
Kelvin-Voigt material damping E (1 + c d/dt))::

    EI (w + c w_t) + mu w_tt = f(t) delta(x - v t),   0 <= v t <= L,
    w(0, t) = w(L, t) = w''(0, t) = w''(L, t) = 0,  beam at rest at t = 0.

With w(x, t) = sum_n q_n(t) phi_n(x), phi_n(x) = sin(n pi x / L) (modal mass
mu L / 2), the modal equations are

    q_n'' + c omega_n^2 q_n' + omega_n^2 q_n = (2 / (mu L)) f(t) phi_n(v t),
    omega_n = (n pi / L)^2 sqrt(EI / mu),

so mode n has the damping ratio zeta_n = c omega_n / 2, which grows like n^2:
the low modes are underdamped and, for any c > 0, the high modes are
critically damped or overdamped (Frýba's §1.3.3-1.3.5 distinguish the same
three regimes for his mode-independent omega_b).  The same beam model is
integrated in time under moving vehicles in :mod:`.modal_vehicles`.

For a constant force f(t) = F the modal equations are solved exactly, from
rest, during the crossing 0 <= t <= L/v and in the free vibration afterwards,
by divided differences of s -> exp(s t) at the roots of the modal
characteristic polynomial; every damping regime and the undamped resonance
are covered by the same expression (see :func:`moving_force_modal`).

**Contents**

:func:`moving_force`
    Deflection w(x, t) under a constant force F (Frýba ch. 1); w is positive
    in the direction of F.
:func:`moving_force_modal`
    Its modal coordinates q_n(t).
:func:`natural_frequencies`, :func:`speed_parameter`, :func:`static_deflection`
    Closed-form helpers: omega_n, Frýba's alpha = v / v_cr, the static
    deflection under a point force.
``free_modal``
    Free vibration of the modal oscillators from a given state (also used
    after the vehicle's exit in :mod:`.modal_vehicles`).

Units are SI throughout: m, s, kg, N, N m^2.

References
----------
L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed.,
Thomas Telford, London, 1999; ch. 1 "Simply supported beam subjected to a
moving constant force" (§1.1 formulation, §1.2 solution, §1.3 special cases,
§1.4.1 effect of speed).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .validation import check_beam, count, finite, positive

__all__ = [
    "natural_frequencies",
    "speed_parameter",
    "static_deflection",
    "moving_force_modal",
    "moving_force",
]

#: |z| below which sinh(z)/z is summed as a Taylor series (error < 1e-17).
_SERIES_RADIUS = 0.5
#: points x modes evaluated at once by :func:`moving_force` (memory bound).
_BLOCK = 2 ** 20


# -------------------------------------------------------------------- helpers
def natural_frequencies(n_modes: int, *, L: float, EI: float, mu: float) -> NDArray[np.float64]:
    """Angular natural frequencies omega_n = (n pi / L)^2 sqrt(EI / mu), n = 1..n_modes.

    Parameters
    ----------
    n_modes : int
        Number of modes, >= 1.
    L, EI, mu : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), all > 0.

    Returns
    -------
    ndarray, shape (n_modes,)
        omega_n in rad/s (Frýba 1999, §1.2, the frequencies omega_(j) of the
        simply supported beam).
    """
    N = count("n_modes", n_modes)
    L, EI, mu = positive("L", L), positive("EI", EI), positive("mu", mu)
    n = np.arange(1, N + 1, dtype=float)
    return (n * np.pi / L) ** 2 * math.sqrt(EI / mu)


def speed_parameter(v: float, *, L: float, EI: float, mu: float) -> float:
    """Frýba's speed parameter alpha = v / (2 f_1 L) = Omega_1 / omega_1.

    Parameters
    ----------
    v : float
        Speed, m/s, > 0.
    L, EI, mu : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), all > 0.

    Returns
    -------
    float
        alpha = v / v_cr with the critical speed v_cr = 2 f_1 L = omega_1 L / pi
        (Frýba 1999, §1.1); alpha = 1 makes the load frequency Omega_1 = pi v / L
        resonate with the first mode.
    """
    v = positive("v", v)
    w1 = natural_frequencies(1, L=L, EI=EI, mu=mu)[0]
    return v * math.pi / (w1 * float(L))


def static_deflection(x: ArrayLike, a: ArrayLike, *, L: float, EI: float,
                      F: float = 1.0) -> NDArray[np.float64]:
    """Closed-form static deflection at x under a point force F at a (no series).

    Parameters
    ----------
    x, a : array_like
        Field point and load position, m, both in [0, L]; broadcast together.
    L, EI : float
        Span (m) and bending stiffness (N m^2), > 0.
    F : float
        Force, N; the deflection is positive in the direction of F.

    Returns
    -------
    ndarray
        w(x) = F b x (L^2 - b^2 - x^2) / (6 L EI) for x <= a (b = L - a), and
        the mirror image for x > a.  Under the load w(a) = F a^2 b^2 / (3 L EI);
        at midspan with a = L/2 this is F L^3 / (48 EI), Frýba's v_0
        (1999, §1.1 and the static case §1.3.1).
    """
    L, EI, F = positive("L", L), positive("EI", EI), finite("F", F)
    x, a = np.broadcast_arrays(np.asarray(x, float), np.asarray(a, float))
    for name, arr in (("x", x), ("a", a)):
        if np.any(~np.isfinite(arr)) or np.any(arr < 0) or np.any(arr > L):
            raise ValueError(f"{name} is outside the allowed range 0 <= {name} <= L = {L:g}")
    b = L - a
    left = F * b * x * (L ** 2 - b ** 2 - x ** 2) / (6 * L * EI)
    xr = L - x
    right = F * a * xr * (L ** 2 - a ** 2 - xr ** 2) / (6 * L * EI)
    return np.where(x <= a, left, right)


# ------------------------------------------------ divided differences of exp
def _sinhc(z: NDArray) -> NDArray:
    """sinh(z)/z by its Taylor series (use for |z| <= 0.5 only)."""
    u = z * z
    s = np.ones_like(z)
    for k in range(8, 0, -1):               # Horner in u: sum u^k / (2k+1)!
        s = 1.0 + s * u / ((2 * k) * (2 * k + 1))
    return s


def _dd1(a: NDArray, b: NDArray, t: NDArray) -> NDArray:
    """First divided difference of z -> exp(z t) at a, b (complex, Re <= 0, t >= 0).

    (e^{a t} - e^{b t}) / (a - b), and t e^{a t} when a = b.  For
    |a - b| t / 2 <= 0.5 it is t e^{(a+b) t / 2} sinhc((a - b) t / 2) (no
    cancellation); otherwise the quotient, whose rounding error is at most
    ~ 2 eps / |a - b| <= 4 eps t.
    """
    d = 0.5 * (a - b) * t
    small = np.abs(d) <= _SERIES_RADIUS
    with np.errstate(all="ignore"):
        near = t * np.exp(0.5 * (a + b) * t) * _sinhc(np.where(small, d, 0.0))
        far = (np.exp(a * t) - np.exp(b * t)) / (a - b)
    return np.where(small, near, far)


def _dd2(a: NDArray, b: NDArray, c: NDArray, t: NDArray) -> NDArray:
    """Second divided difference of z -> exp(z t) at a, b, c (any coincidences).

    Uses f[x, y, z] = (f[x, y] - f[y, z]) / (x - z) with (x, z) the pair of
    the three points farthest apart, so the denominator never vanishes unless
    all three coincide (never the case here: a = i Omega and the two roots
    b, c of s^2 + 2 zeta omega s + omega^2 cannot all be equal).
    """
    dab, dbc, dac = np.abs(a - b), np.abs(b - c), np.abs(a - c)
    case_ab = (dab >= dac) & (dab >= dbc)
    case_bc = ~case_ab & (dbc >= dac)
    x = np.where(case_bc, b, a)
    y = np.where(case_ab, c, np.where(case_bc, a, b))
    z = np.where(case_ab, b, c)
    return (_dd1(x, y, t) - _dd1(y, z, t)) / (x - z)


def _roots(omega: NDArray, zeta: NDArray) -> tuple[NDArray, NDArray]:
    """Roots s1, s2 of s^2 + 2 zeta omega s + omega^2, computed without cancellation.

    Underdamped: s = -zeta omega +- i omega sqrt(1 - zeta^2) (s2 = conj s1).
    Critical and overdamped: s1 = -omega / r (slow), s2 = -omega r (fast),
    r = zeta + sqrt(zeta^2 - 1) >= 1, so s1 s2 = omega^2 exactly in form.
    """
    omega = np.asarray(omega, float)
    zeta = np.asarray(zeta, float)
    under = zeta < 1.0
    wd = omega * np.sqrt(np.where(under, 1.0 - zeta ** 2, 0.0))
    r = zeta + np.sqrt(np.where(under, 0.0, zeta ** 2 - 1.0))
    r = np.where(under, 1.0, r)
    s1 = np.where(under, -zeta * omega + 1j * wd, -omega / r + 0j)
    s2 = np.where(under, -zeta * omega - 1j * wd, -omega * r + 0j)
    return s1, s2


def free_modal(q0: NDArray, p0: NDArray, omega: NDArray, zeta: NDArray,
               tau: NDArray) -> tuple[NDArray, NDArray]:
    """Free response of q'' + 2 zeta omega q' + omega^2 q = 0 from (q0, p0).

    q(tau) = q0 h'(tau) + (p0 + 2 zeta omega q0) h(tau),
    q'(tau) = p0 h'(tau) - omega^2 q0 h(tau),
    with the impulse response h = f[s1, s2] (divided difference of exp) and
    h' = s1 h + e^{s2 tau}; valid for every damping ratio.  ``tau`` has shape
    (nt, 1) and the modal arrays shape (n_modes,).
    """
    s1, s2 = _roots(omega, zeta)
    tau = np.maximum(tau, 0.0)
    h = _dd1(s1, s2, tau).real
    hd = (s1 * _dd1(s1, s2, tau) + np.exp(s2 * tau)).real
    q = q0 * hd + (p0 + 2 * zeta * omega * q0) * h
    p = p0 * hd - omega ** 2 * q0 * h
    return q, p


# -------------------------------------------------------------- moving force
def moving_force_modal(t: ArrayLike, *, L: float, EI: float, mu: float, v: float,
                       c: float, F: float = 1.0, n_modes: int = 200) -> NDArray[np.float64]:
    """Modal coordinates q_n(t) of the beam under a moving constant force.

    Exact solution, from rest, of

        q_n'' + c omega_n^2 q_n' + omega_n^2 q_n = P sin(Omega_n t) for 0 <= t <= T,

    and 0 afterwards, with P = 2 F / (mu L), Omega_n = n pi v / L, T = L / v
    (Frýba 1999, §1.2, the modal equations solved there with the Laplace-Carson
    transform; here with Kelvin-Voigt damping zeta_n = c omega_n / 2).

    Parameters
    ----------
    t : array_like
        Times, s, from the entry of the force at x = 0; any real (q = 0 for t <= 0).
    L, EI, mu, v : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), speed (m/s), > 0.
    c : float
        Kelvin-Voigt retardation time, s, >= 0 (0: undamped).
    F : float
        Force, N (any sign); q is positive in the direction of F.
    n_modes : int
        Number of modes, >= 1.

    Returns
    -------
    ndarray, shape t.shape + (n_modes,)
        q_n(t), m.

    Notes
    -----
    By Duhamel's integral with the impulse response h_n = f[s1, s2] (first
    divided difference of s -> e^{s t} at the roots s1, s2 of
    s^2 + c omega_n^2 s + omega_n^2),

        q_n(t) = P Im f[i Omega_n, s1, s2](t)          (0 <= t <= T),
        q_n(t) = P Im{F_n(t) - (-1)^n F_n(t - T)}      (t > T),

    with F_n(t) = f[i Omega_n, s1, s2](t), because the load sin(Omega_n t) on
    [0, T] is sin(Omega_n t) H(t) - (-1)^n sin(Omega_n (t - T)) H(t - T).
    The second divided difference is the particular plus homogeneous solution
    of the closed form in one expression that stays exact through every
    special case: underdamped, critically damped (s1 = s2) and overdamped
    modes, and undamped resonance Omega_n = omega_n, where it tends to
    P (sin w t - w t cos w t) / (2 w^2) (Frýba §1.3.2, alpha = 1).  It is
    evaluated without cancellation (see ``_dd1``, ``_dd2``).
    """
    L, EI, mu, v, c = check_beam(L, EI, mu, v, c)
    F = finite("F", F)
    N = count("n_modes", n_modes)
    t = np.asarray(t, float)
    if np.any(~np.isfinite(t)):
        raise ValueError("t is outside the allowed range: finite times -inf < t < inf")
    n = np.arange(1, N + 1)
    omega = natural_frequencies(N, L=L, EI=EI, mu=mu)
    zeta = 0.5 * c * omega
    s1, s2 = _roots(omega, zeta)
    a = 1j * n * np.pi * v / L
    P = 2.0 * F / (mu * L)
    T = L / v
    tt = t[..., None]
    on = np.clip(tt, 0.0, None)
    q = _dd2(a, s1, s2, on)
    after = tt > T
    if np.any(after):
        sign = np.where(n % 2 == 0, 1.0, -1.0)
        q = np.where(after, q - sign * _dd2(a, s1, s2, np.clip(tt - T, 0.0, None)), q)
    q = P * q.imag
    return np.where(tt > 0, q, 0.0)


def moving_force(x: ArrayLike, t: ArrayLike, *, L: float, EI: float, mu: float, v: float,
                 c: float, F: float = 1.0, n_modes: int = 200) -> NDArray[np.float64]:
    """Deflection of a simply supported beam under a constant force moving across it.

    The force F enters at x = 0 at t = 0 and moves at speed v; it is on the
    span for 0 <= t <= L/v and the beam vibrates freely afterwards (Frýba 1999,
    ch. 1: §1.1 eq. (1.1) with Kelvin-Voigt instead of external damping, §1.2
    series solution, §1.3 special cases; the dynamic coefficient of §1.4.1 is
    max_t w(L/2, t) / (F L^3 / (48 EI))).

    Parameters
    ----------
    x : array_like
        Positions along the span, m, 0 <= x <= L.
    t : array_like
        Times, s, from the entry of the force (w = 0 for t <= 0); broadcast
        with ``x``.
    L, EI, mu, v : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), speed (m/s), > 0.
    c : float
        Kelvin-Voigt retardation time, s, >= 0: modal damping ratio
        zeta_n = c omega_n / 2 (all damping regimes are handled exactly).
    F : float
        Force, N, default 1.  **w is positive in the direction of F.**
    n_modes : int
        Number of modes of the series, >= 1; the static part converges like
        n^-4 (truncation error of the midspan static deflection ~ 1/(6 N^3)
        relative).

    Returns
    -------
    ndarray
        w(x, t) = sum_n q_n(t) sin(n pi x / L), m, with the broadcast shape of
        ``x`` and ``t``; q_n from :func:`moving_force_modal`.
    """
    L, EI, mu, v, c = check_beam(L, EI, mu, v, c)
    N = count("n_modes", n_modes)
    x = np.asarray(x, float)
    if np.any(~np.isfinite(x)) or np.any(x < 0) or np.any(x > L):
        raise ValueError(f"x is outside the allowed range 0 <= x <= L = {L:g}")
    xb, tb = np.broadcast_arrays(x, np.asarray(t, float))
    shape = xb.shape
    xf, tf = xb.ravel(), tb.ravel()
    out = np.empty(xf.size)
    k = np.arange(1, N + 1) * np.pi / L
    step = max(1, _BLOCK // N)
    for i in range(0, xf.size, step):
        sl = slice(i, i + step)
        q = moving_force_modal(tf[sl], L=L, EI=EI, mu=mu, v=v, c=c, F=F, n_modes=N)
        out[sl] = np.einsum("pn,pn->p", np.sin(xf[sl, None] * k), q)
    return out.reshape(shape)

