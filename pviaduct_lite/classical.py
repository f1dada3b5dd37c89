"""Classical single-span reference solutions (moving force, moving mass, sprung mass).

Independent reference for the frequency-domain periodic-viaduct model: every
result here comes from the analytic modal series of one simply supported
Euler-Bernoulli span or from time integration of that modal model.  No finite
element of this package is used (only numpy and scipy are imported).

Model (Frýba 1999, ch. 1, §1.1, eq. (1.1), with the external viscous damping
2 mu omega_b w_t replaced by Kelvin-Voigt material damping E (1 + c d/dt))::

    EI (w'''' + c w_t'''') + mu w_tt = f(t) delta(x - v t),   0 <= v t <= L,
    w(0, t) = w(L, t) = w''(0, t) = w''(L, t) = 0,  beam at rest at t = 0.

With w(x, t) = sum_n q_n(t) phi_n(x), phi_n(x) = sin(n pi x / L) (modal mass
mu L / 2), the modal equations are

    q_n'' + c omega_n^2 q_n' + omega_n^2 q_n = (2 / (mu L)) f(t) phi_n(v t),
    omega_n = (n pi / L)^2 sqrt(EI / mu),

so mode n has the damping ratio zeta_n = c omega_n / 2, which grows like n^2:
the low modes are underdamped and, for any c > 0, the high modes are
critically damped or overdamped (Frýba's §1.3.3-1.3.5 distinguish the same
three regimes for his mode-independent omega_b).

Contents
--------
:func:`moving_force`
    Constant force F (Frýba ch. 1), closed-form modal series, during the
    crossing and in the free vibration afterwards; w is positive in the
    direction of F.
:func:`moving_mass`
    Rigid mass M in rigid contact (or through a contact spring k_c), weight
    M g, time integration of the coupled modal model; w positive DOWN.
:func:`moving_sprung_mass`
    Two-mass sprung vehicle (MSS) in rigid wheel contact; w positive DOWN.
:func:`moving_mass_spans`, :func:`moving_sprung_mass_spans`
    The same vehicles crossing a row of identical, decoupled spans, each at
    rest on entry, the vehicle state carried from span to span; the result
    of the last span and its distance from the periodic steady state.
:func:`static_deflection`, :func:`natural_frequencies`,
:func:`speed_parameter`, :func:`moving_force_modal`
    Helpers (closed forms).

Units are SI throughout: m, s, kg, N, N m^2, N/m, N s/m.

References
----------
L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed.,
Thomas Telford, London, 1999; ch. 1 "Simply supported beam subjected to a
moving constant force" (§1.1 formulation, §1.2 solution, §1.3 special cases,
§1.4.1 effect of speed, §1.4.3 moving mass).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

__all__ = [
    "natural_frequencies",
    "speed_parameter",
    "static_deflection",
    "moving_force_modal",
    "moving_force",
    "moving_mass",
    "moving_sprung_mass",
    "moving_mass_spans",
    "moving_sprung_mass_spans",
]

#: |z| below which sinh(z)/z is summed as a Taylor series (error < 1e-17).
_SERIES_RADIUS = 0.5
#: points x modes evaluated at once by :func:`moving_force` (memory bound).
_BLOCK = 2 ** 20


# --------------------------------------------------------------------- checks
def _positive(name: str, value: Any) -> float:
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} = {value!r} is outside the allowed range 0 < {name} < inf")
    return x


def _nonneg(name: str, value: Any) -> float:
    x = float(value)
    if not (math.isfinite(x) and x >= 0.0):
        raise ValueError(f"{name} = {value!r} is outside the allowed range 0 <= {name} < inf")
    return x


def _finite(name: str, value: Any) -> float:
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {value!r} is outside the allowed range -inf < {name} < inf")
    return x


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or int(value) != value or int(value) < 1:
        raise ValueError(f"{name} = {value!r} is outside the allowed range: integer {name} >= 1")
    return int(value)


def _beam(L: Any, EI: Any, mu: Any, v: Any, c: Any) -> tuple[float, float, float, float, float]:
    return (_positive("L", L), _positive("EI", EI), _positive("mu", mu),
            _positive("v", v), _nonneg("c", c))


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
    N = _count("n_modes", n_modes)
    L, EI, mu = _positive("L", L), _positive("EI", EI), _positive("mu", mu)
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
    v = _positive("v", v)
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
    L, EI, F = _positive("L", L), _positive("EI", EI), _finite("F", F)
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


def _free_modal(q0: NDArray, p0: NDArray, omega: NDArray, zeta: NDArray,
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
    L, EI, mu, v, c = _beam(L, EI, mu, v, c)
    F = _finite("F", F)
    N = _count("n_modes", n_modes)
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
    L, EI, mu, v, c = _beam(L, EI, mu, v, c)
    N = _count("n_modes", n_modes)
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


# ------------------------------------------------- moving mass / sprung mass
class _Beam:
    """Modal data of the span and the mode shapes at the contact point x = v t."""

    def __init__(self, L: float, EI: float, mu: float, v: float, c: float, N: int) -> None:
        self.L, self.v, self.c, self.N = L, v, c, N
        self.k = np.arange(1, N + 1) * np.pi / L            # n pi / L, 1/m
        self.omega = natural_frequencies(N, L=L, EI=EI, mu=mu)
        self.zeta = 0.5 * c * self.omega
        self.mb = 0.5 * mu * L                               # modal mass, kg
        self.K = self.omega ** 2                             # q'' = -K q - C q' + ...
        self.C = c * self.omega ** 2

    def shapes(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """phi_n(vt), phi_n'(vt), phi_n''(vt); zero when the contact is off the span."""
        t = np.asarray(t, float)
        xc = self.v * t
        on = ((xc >= 0) & (xc <= self.L))[..., None]
        arg = xc[..., None] * self.k
        phi = np.where(on, np.sin(arg), 0.0)
        dphi = np.where(on, self.k * np.cos(arg), 0.0)
        return phi, dphi, -self.k ** 2 * phi


def _time_grid(T: float, t_end: float, dt: float | None) -> tuple[NDArray, NDArray]:
    """Output times on the span [0, min(T, t_end)] and after it (T, t_end].

    The crossing is cut into an even number of equal intervals no longer than
    dt (default T/400), so t = T/2 (vehicle at midspan) and t = T are samples.
    """
    t_on = min(T, t_end)
    if dt is None:
        dt = T / 400.0
    m = max(2, math.ceil(t_on / dt - 1e-9))
    m += m % 2
    grid_on = np.linspace(0.0, t_on, m + 1)
    if t_end > T:
        m2 = max(1, math.ceil((t_end - T) / dt - 1e-9))
        grid_after = np.linspace(T, t_end, m2 + 1)[1:]
    else:
        grid_after = np.empty(0)
    return grid_on, grid_after


def _integrate(A_of_t, b_of_t, y0: NDArray, t_grid: NDArray, atol: NDArray,
               rtol: float, method: str = "BDF") -> NDArray:
    """Integrate the linear time-varying system y' = A(t) y + b(t) (scipy solve_ivp).

    The exact Jacobian A(t) is supplied.  Default BDF (variable order 1-5):
    the Kelvin-Voigt damping makes the high modes stiff (eigenvalues down to
    -c omega_N^2), and with rigid contact the stiff part of A(t) turns with
    the contact point (the added mass M phi phi^T couples into omega_n^2);
    scipy's Radau keeps one Jacobian per step for its three stages, its
    simplified Newton iteration then converges only for tiny steps (~50x
    slower at 60 modes), while BDF has one implicit stage per step.  BDF,
    LSODA and Radau converge to the same solution (tested at 20 modes).
    """
    sol = solve_ivp(lambda t, y: A_of_t(t) @ y + b_of_t(t), (t_grid[0], t_grid[-1]), y0,
                    method=method, t_eval=t_grid, rtol=rtol, atol=atol,
                    jac=lambda t, y: A_of_t(t))
    if not sol.success:  # pragma: no cover - tolerances are validated upstream
        raise RuntimeError(f"time integration failed: {sol.message}")
    return sol.y.T


def _references(beam: _Beam, weight: float, EI: float) -> tuple[float, float]:
    """Displacement and velocity scales w_ref, w_ref omega_ref for the tolerances."""
    L = beam.L
    w_ref = weight * L ** 3 / (48 * EI) if weight > 0 else 1e-6 * L
    return w_ref, w_ref * max(beam.omega[0], math.pi * beam.v / L)


def _beam_atol(beam: _Beam, w_ref: float, p_ref: float, rtol: float, n: int) -> NDArray:
    """Absolute tolerances: q_n to rtol w_ref / n^2, q_n' to rtol p_ref / n.

    The contact force contains the modal elastic and damping forces
    m_b omega_n^2 (q_n + c q_n') with omega_n ~ n^2, so a uniform tolerance
    lets the (small, n^-4) high modes spoil f.  The exponents are a measured
    compromise: at rtol = 1e-9 the realistic crossing (L = 32 m, v = 100 m/s,
    M = 1.75e5 kg, 60 modes) matches an rtol = 1e-12 run to 6e-10 in w and
    2e-7 of the weight in f; n^-4, n^-3 is 100x more accurate and 3x slower.
    """
    N = beam.N
    m = np.arange(1, N + 1, dtype=float)
    atol = np.full(n, rtol * w_ref)
    atol[:N] = rtol * w_ref / m ** 2
    atol[N:2 * N] = rtol * p_ref / m
    return atol


def _after_exit(beam: _Beam, q: NDArray, p: NDArray, T: float, grid_after: NDArray):
    """Free vibration of the beam once the vehicle has left (closed form)."""
    tau = (grid_after - T)[:, None]
    return _free_modal(q, p, beam.omega, beam.zeta, tau)


def _check_rtol(rtol: float) -> float:
    rtol = _positive("rtol", rtol)
    if not 1e-13 <= rtol <= 1e-3:
        raise ValueError(f"rtol = {rtol!r} is outside the allowed range 1e-13 <= rtol <= 1e-3")
    return rtol


_METHODS = ("BDF", "LSODA", "Radau")


def _check_method(method: str) -> str:
    if method not in _METHODS:
        raise ValueError(f"method = {method!r} is outside the allowed range {_METHODS}")
    return method


def _check_times(T: float, t_end: float | None, dt: float | None) -> tuple[float, float | None]:
    t_end = T if t_end is None else _positive("t_end", t_end)
    if dt is not None:
        dt = _positive("dt", dt)
        if dt > T / 2:
            raise ValueError(f"dt = {dt!r} is outside the allowed range "
                             f"0 < dt <= L/(2 v) = {T / 2:g}")
    return t_end, dt


def _vehicle_state(vehicle_state: Mapping[str, float] | None, keys: tuple[str, ...],
                   case: str) -> NDArray:
    """Entry state of the vehicle as an array in the order ``keys`` (None: all zero)."""
    if vehicle_state is None:
        return np.zeros(len(keys))
    if not isinstance(vehicle_state, Mapping) or set(vehicle_state) != set(keys):
        given = sorted(vehicle_state) if isinstance(vehicle_state, Mapping) else vehicle_state
        raise ValueError(f"vehicle_state = {given!r} is outside the allowed range: with "
                         f"{case} a mapping with exactly the keys {keys}")
    return np.array([_finite(f"vehicle_state[{k!r}]", vehicle_state[k]) for k in keys])


def moving_mass(*, L: float, EI: float, mu: float, v: float, c: float, M: float,
                g: float = 9.81, k_c: float = np.inf, n_modes: int = 60,
                dt: float | None = None, t_end: float | None = None,
                rtol: float = 1e-9, method: str = "BDF",
                vehicle_state: Mapping[str, float] | None = None
                ) -> dict[str, NDArray[np.float64]]:
    """Rigid mass M (weight M g) crossing the span, with its inertia coupled to the beam.

    **Sign convention: w, z and all forces are positive DOWNWARD (direction
    of gravity).**  The beam starts at rest and undeformed; the mass enters
    at x = 0 at t = 0 with zero vertical velocity, in static equilibrium on a
    rigid support (a contact spring k_c, if any, is pre-compressed by M g).

    Rigid contact (k_c = inf), the mass follows the beam, z(t) = w(vt, t):

        M z'' = M g - f,
        z'' = sum_n [phi_n q_n'' + 2 v phi_n' q_n' + v^2 phi_n'' q_n]   (phi at x = v t),
        q_n'' + c omega_n^2 q_n' + omega_n^2 q_n = f phi_n(vt) / m_b,  m_b = mu L / 2,

    i.e. the mass system (m_b I + M phi phi^T) q'' = ..., time dependent
    through x = v t, with the convective terms of d^2/dt^2 w(vt, t) (cf.
    Frýba 1999, §1.4.3, the approximate treatment of the inertia of a moving
    mass).  It is solved
    exactly at every step: the mass matrix is a rank-one update of m_b I, so

        f = (M g - M r - M phi.a0) / (1 + M |phi|^2 / m_b),   q'' = a0 + phi f / m_b,

    with a0 = -c omega^2 q' - omega^2 q and r = 2 v phi'.q' + v^2 phi''.q
    (Sherman-Morrison; no approximation).  Finite k_c: the mass is a separate
    degree of freedom z (from its static position), f = M g + k_c (z - w(vt, t)),
    M z'' = M g - f.

    Parameters
    ----------
    L, EI, mu, v : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), speed (m/s), > 0.
    c : float
        Kelvin-Voigt retardation time of the beam, s, >= 0.
    M : float
        Moving mass, kg, > 0.
    g : float
        Gravity, m/s^2, >= 0 (the only excitation).
    k_c : float
        Contact stiffness, N/m, > 0; ``np.inf`` = rigid contact.
    n_modes : int
        Number of beam modes, >= 1.
    dt : float, optional
        Output sampling interval, s, 0 < dt <= L/(2v); the crossing is cut
        into an even number of equal intervals <= dt (default L/(400 v)), so
        t = L/(2v) is a sample.  The integrator is adaptive (``method``).
    t_end : float, optional
        Last output time, s, > 0; default L/v.  For t > L/v the mass has
        left and the beam vibrates freely (closed-form modal free vibration).
    rtol : float
        Relative tolerance of the integrator, 1e-13..1e-3 (absolute
        tolerances are set from the static deflection scale times rtol).
        At the default 1e-9 the realistic crossing (see ``_beam_atol``) is
        reproduced to ~1e-9 in w and ~3e-7 M g in f by a run at rtol = 1e-12
        (and BDF, LSODA and Radau agree).
    method : {"BDF", "LSODA", "Radau"}
        solve_ivp method (see ``_integrate``; Radau is much slower with
        rigid contact).
    vehicle_state : mapping, optional
        State of the mass at entry (the beam is always at rest and undeformed
        then).  Finite k_c: ``{"z": ..., "zdot": ...}``, displacement from
        the static position on a rigid support (m) and velocity (m/s), both
        positive down, e.g. the exit state of the previous span
        (:func:`moving_mass_spans`); default None = static equilibrium at
        rest, ``z = zdot = 0``.  Rigid contact: the mass has no state of its
        own (z = w(0, 0) = 0 and z' = d/dt w(vt, t) = 0 at entry onto a span
        at rest), so only None or an empty mapping is allowed.

    Returns
    -------
    dict
        ``t`` (s), ``x`` = v t (m), ``f`` contact force on the beam (N,
        positive down; 0 after exit), ``w`` beam deflection under the mass
        w(vt, t) (m, positive down; NaN after exit), ``wdot`` its total
        time derivative d/dt w(vt, t) (m/s; NaN after exit), ``w_mid`` =
        w(L/2, t) (m), ``q`` and ``qdot`` modal coordinates and velocities
        (shape (nt, n_modes)); with finite k_c also ``z`` and ``zdot``,
        displacement (from its static position) and velocity of the mass
        (positive down; NaN after exit).
    """
    return _moving_mass(L=L, EI=EI, mu=mu, v=v, c=c, M=M, g=g, k_c=k_c, n_modes=n_modes,
                        dt=dt, t_end=t_end, rtol=rtol, method=method,
                        vehicle_state=vehicle_state)[0]


def _setup(L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, weight):
    """Checks shared by the vehicle integrators; the beam, time grids and the
    modal part of the state matrix (states q, q' first, 2 N of them)."""
    L, EI, mu, v, c = _beam(L, EI, mu, v, c)
    N = _count("n_modes", n_modes)
    rtol = _check_rtol(rtol)
    method = _check_method(method)
    T = L / v
    t_end, dt = _check_times(T, t_end, dt)
    beam = _Beam(L, EI, mu, v, c, N)
    grid_on, grid_after = _time_grid(T, t_end, dt)
    w_ref, p_ref = _references(beam, weight, EI)
    return beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref


def _modal_block(beam, N: int, n: int) -> NDArray:
    """State matrix (n x n) with the beam's modal equations in its first 2 N rows."""
    iq, ip = slice(0, N), slice(N, 2 * N)
    A0 = np.zeros((n, n))
    A0[iq, ip] = np.eye(N)
    A0[ip, iq] = -np.diag(beam.K)
    A0[ip, ip] = -np.diag(beam.C)
    return A0


def _with_free_vibration(out, beam, T, grid_on, grid_after, vehicle_keys):
    """Append the beam's free vibration after the exit (vehicle entries NaN, f = 0),
    and x = v t, w_mid = w(L/2, t)."""
    if grid_after.size:
        qa, pa = _after_exit(beam, out["q"][-1], out["qdot"][-1], T, grid_after)
        nan = np.full(grid_after.size, np.nan)
        out["t"] = np.concatenate([grid_on, grid_after])
        out["f"] = np.concatenate([out["f"], np.zeros(grid_after.size)])
        out["q"] = np.concatenate([out["q"], qa])
        out["qdot"] = np.concatenate([out["qdot"], pa])
        for key in vehicle_keys:
            out[key] = np.concatenate([out[key], nan])
    out["x"] = beam.v * out["t"]
    out["w_mid"] = out["q"] @ np.sin(beam.k * beam.L / 2)
    return out


def _dot(a: NDArray, b: NDArray) -> NDArray:
    """Row-wise dot product of (nt, N) arrays."""
    return np.einsum("tn,tn->t", a, b)


def _moving_mass(*, L, EI, mu, v, c, M, g, k_c, n_modes, dt, t_end, rtol, method,
                 vehicle_state) -> tuple[dict[str, NDArray], dict[str, float]]:
    """:func:`moving_mass` and the vehicle state at the last on-span sample (exit)."""
    M = _positive("M", M)
    g = _nonneg("g", g)
    k_c = float(k_c)
    if not (k_c > 0 and not math.isnan(k_c)):
        raise ValueError(f"k_c = {k_c!r} is outside the allowed range 0 < k_c <= inf")
    beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref = _setup(
        L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, M * g)
    v, mb, Kd, Cd = beam.v, beam.mb, beam.K, beam.C
    rigid = math.isinf(k_c)
    keys = () if rigid else ("z", "zdot")
    state0 = _vehicle_state(vehicle_state, keys, "rigid contact (k_c = inf)" if rigid
                            else "a contact spring")
    n = 2 * N if rigid else 2 * N + 2
    iq, ip = slice(0, N), slice(N, 2 * N)
    A0 = _modal_block(beam, N, n)

    if rigid:
        def parts(t):
            phi, dphi, ddphi = beam.shapes(t)
            gam = 1.0 / (1.0 + M * phi @ phi / mb)
            # f = gam * (M g + df_dq . q + df_dp . p)
            df_dq = gam * M * (phi * Kd - v ** 2 * ddphi)
            df_dp = gam * M * (phi * Cd - 2 * v * dphi)
            return phi, gam, df_dq, df_dp

        def A_of_t(t):
            phi, gam, df_dq, df_dp = parts(t)
            A = A0.copy()
            A[ip, iq] += np.outer(phi, df_dq) / mb
            A[ip, ip] += np.outer(phi, df_dp) / mb
            return A

        def b_of_t(t):
            phi, gam, _, _ = parts(t)
            b = np.zeros(n)
            b[ip] = phi * gam * M * g / mb
            return b
    else:
        iz, izd = 2 * N, 2 * N + 1

        def A_of_t(t):
            phi, _, _ = beam.shapes(t)
            A = A0.copy()
            # f - M g = k_c (z - phi.q)
            A[ip, iq] -= k_c * np.outer(phi, phi) / mb
            A[ip, iz] += k_c * phi / mb
            A[iz, izd] = 1.0
            A[izd, iz] = -k_c / M
            A[izd, iq] = k_c * phi / M
            return A

        def b_of_t(t):
            phi, _, _ = beam.shapes(t)
            b = np.zeros(n)
            b[ip] = phi * M * g / mb
            return b

    atol = _beam_atol(beam, w_ref, p_ref, rtol, n)
    if not rigid:
        atol[2 * N] = rtol * min(w_ref, M * g / k_c) if g > 0 else rtol * w_ref
        atol[2 * N + 1] = rtol * p_ref
    y0 = np.zeros(n)
    y0[2 * N:] = state0                   # the beam is at rest and undeformed at entry
    Y = _integrate(A_of_t, b_of_t, y0, grid_on, atol, rtol, method)
    exit_state = dict(zip(keys, (float(y) for y in Y[-1, 2 * N:])))
    q, p = Y[:, iq], Y[:, ip]
    phi, dphi, ddphi = beam.shapes(grid_on)
    w = _dot(phi, q)
    wdot = _dot(phi, p) + v * _dot(dphi, q)
    if rigid:
        gam = 1.0 / (1.0 + M * _dot(phi, phi) / mb)
        r = 2 * v * _dot(dphi, p) + v ** 2 * _dot(ddphi, q)
        phia0 = -_dot(phi, Kd * q + Cd * p)
        f = gam * (M * g - M * r - M * phia0)
    else:
        z = Y[:, 2 * N]
        f = M * g + k_c * (z - w)
    out: dict[str, NDArray] = {"t": grid_on, "f": f, "w": w, "wdot": wdot, "q": q, "qdot": p}
    vehicle = ["w", "wdot"]
    if not rigid:
        out["z"], out["zdot"] = z, Y[:, 2 * N + 1]
        vehicle += ["z", "zdot"]
    return _with_free_vibration(out, beam, T, grid_on, grid_after, vehicle), exit_state


def moving_sprung_mass(*, L: float, EI: float, mu: float, v: float, c: float, M_w: float,
                       M_v: float, k_I: float, k_II: float, eta_v: float, g: float = 9.81,
                       n_modes: int = 60, dt: float | None = None,
                       t_end: float | None = None,
                       rtol: float = 1e-9, method: str = "BDF",
                       vehicle_state: Mapping[str, float] | None = None
                       ) -> dict[str, NDArray[np.float64]]:
    """Two-mass sprung vehicle (MSS) crossing the span, wheel in rigid contact.

    **Sign convention: w, all displacements and all forces are positive
    DOWNWARD (direction of gravity); forces in springs are compressions.**

    Vehicle, bottom to top: wheel (lower) mass M_w on the beam, z_w = w(vt, t);
    lower spring k_I; a massless internal node z_i; upper spring k_II in
    parallel with the damper eta_v; body (upper) mass M_v, z_v.  All
    displacements are measured from the static equilibrium on a rigid
    support, where both suspension elements carry the preload M_v g.  Hence
    the suspension force (compression, the same in both elements because the
    node has no mass)

        f_V = M_v g + k_I (z_i - z_w) = M_v g + k_II (z_v - z_i) + eta_v (z_v' - z_i'),

    and the equations integrated (phi at x = v t, m_b = mu L / 2) are

        M_v z_v'' = M_v g - f_V,
        M_w z_w'' = M_w g + f_V - f,    z_w'' = phi.q'' + 2 v phi'.q' + v^2 phi''.q,
        q'' = -c omega^2 q' - omega^2 q + phi f / m_b,
        d' = z_v' - z_w' + [k_II (z_v - z_w - d) - k_I d] / eta_v,

    with the first-order internal state d = z_i - z_w (so f_V = M_v g + k_I d;
    z_w' = phi.q' + v phi'.q).  The last line is the node equilibrium solved
    for z_i'.  The rigid wheel contact is eliminated exactly (rank-one mass
    system, as in :func:`moving_mass`):
    f = (M_w g + f_V - M_w r - M_w phi.a0) / (1 + M_w |phi|^2 / m_b).
    For eta_v = 0 the node is algebraic: the springs act in series,
    f_V = M_v g + k_s (z_v - z_w), k_s = k_I k_II / (k_I + k_II), and d is
    not a state.  The vehicle enters at t = 0 at rest in this equilibrium;
    the beam is at rest and undeformed.  For k_I, k_II -> inf the vehicle
    becomes the moving mass M_w + M_v of :func:`moving_mass` (tested).

    Parameters
    ----------
    L, EI, mu, v : float
        Span (m), bending stiffness (N m^2), mass per length (kg/m), speed (m/s), > 0.
    c : float
        Kelvin-Voigt retardation time of the beam, s, >= 0.
    M_w, M_v : float
        Lower (wheel/bogie) and upper (body) masses, kg, > 0.
    k_I, k_II : float
        Lower and upper spring stiffnesses, N/m, > 0 and finite.
    eta_v : float
        Damper parallel to k_II, N s/m, >= 0.
    g : float
        Gravity, m/s^2, >= 0 (the only excitation).
    n_modes : int
        Number of beam modes, >= 1.
    dt : float, optional
        Output sampling interval, s (see :func:`moving_mass`).
    t_end : float, optional
        Last output time, s, default L/v; after the exit only the beam's free
        vibration is computed (vehicle entries NaN, f = 0).
    rtol : float
        Relative tolerance of the integrator, 1e-13..1e-3.
    method : {"BDF", "LSODA", "Radau"}
        solve_ivp method.
    vehicle_state : mapping, optional
        State of the vehicle at entry, in the variables above (the beam is
        always at rest and undeformed then, so the wheel enters with
        z_w = z_w' = 0): ``{"z_v": ..., "zdot_v": ..., "d": ...}`` for
        eta_v > 0, ``{"z_v": ..., "zdot_v": ...}`` for eta_v = 0 (m, m/s,
        positive down, from the static equilibrium on a rigid support; d =
        z_i - z_w, so f_V = M_v g + k_I d at entry).  Default None = that
        equilibrium at rest, all zero.  See :func:`moving_sprung_mass_spans`.

    Returns
    -------
    dict
        ``t``, ``x``, ``f`` (contact force on the beam, N), ``w`` (= z_w, the
        beam deflection under the wheel, m), ``wdot`` (= z_w', m/s),
        ``w_mid``, ``q``, ``qdot`` as in :func:`moving_mass`, plus ``f_V``
        (suspension force including the preload M_v g, N), ``z_v`` and
        ``zdot_v`` (body displacement and velocity).
    """
    return _moving_sprung_mass(L=L, EI=EI, mu=mu, v=v, c=c, M_w=M_w, M_v=M_v, k_I=k_I,
                               k_II=k_II, eta_v=eta_v, g=g, n_modes=n_modes, dt=dt,
                               t_end=t_end, rtol=rtol, method=method,
                               vehicle_state=vehicle_state)[0]


def _moving_sprung_mass(*, L, EI, mu, v, c, M_w, M_v, k_I, k_II, eta_v, g, n_modes, dt,
                        t_end, rtol, method, vehicle_state
                        ) -> tuple[dict[str, NDArray], dict[str, float]]:
    """:func:`moving_sprung_mass` and the vehicle state at the last on-span sample (exit)."""
    M_w, M_v = _positive("M_w", M_w), _positive("M_v", M_v)
    k_I, k_II = _positive("k_I", k_I), _positive("k_II", k_II)
    eta_v = _nonneg("eta_v", eta_v)
    g = _nonneg("g", g)
    beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref = _setup(
        L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, (M_w + M_v) * g)
    v, mb, Kd, Cd = beam.v, beam.mb, beam.K, beam.C
    internal = eta_v > 0
    keys = ("z_v", "zdot_v", "d") if internal else ("z_v", "zdot_v")
    state0 = _vehicle_state(vehicle_state, keys,
                            "eta_v > 0" if internal else "eta_v = 0 (d is not a state)")
    k_s = k_I * k_II / (k_I + k_II)
    n = 2 * N + 2 + (1 if internal else 0)
    iq, ip = slice(0, N), slice(N, 2 * N)
    iz, izd, idd = 2 * N, 2 * N + 1, 2 * N + 2
    A0 = _modal_block(beam, N, n)
    A0[iz, izd] = 1.0

    def fV_row(phi):
        """Row vector: f_V - M_v g as a linear function of the state."""
        row = np.zeros(n)
        if internal:
            row[idd] = k_I
        else:
            row[iz] = k_s
            row[iq] = -k_s * phi
        return row

    def A_of_t(t):
        phi, dphi, ddphi = beam.shapes(t)
        gam = 1.0 / (1.0 + M_w * phi @ phi / mb)
        fv = fV_row(phi)
        # f - gam (M_w g + M_v g) = gam (f_V - M_v g) + gam M_w (-r - phi.a0)
        frow = gam * fv
        frow[iq] += gam * M_w * (phi * Kd - v ** 2 * ddphi)
        frow[ip] += gam * M_w * (phi * Cd - 2 * v * dphi)
        A = A0.copy()
        A[ip, :] += np.outer(phi, frow) / mb
        A[izd, :] -= fv / M_v
        if internal:
            # d' = z_v' - (phi.q' + v phi'.q) + [k_II (z_v - phi.q - d) - k_I d] / eta_v
            A[idd, izd] += 1.0
            A[idd, ip] -= phi
            A[idd, iq] -= v * dphi + k_II * phi / eta_v
            A[idd, iz] += k_II / eta_v
            A[idd, idd] -= (k_I + k_II) / eta_v
        return A

    def b_of_t(t):
        phi, _, _ = beam.shapes(t)
        gam = 1.0 / (1.0 + M_w * phi @ phi / mb)
        b = np.zeros(n)
        b[ip] = phi * gam * (M_w + M_v) * g / mb
        return b

    atol = _beam_atol(beam, w_ref, p_ref, rtol, n)
    atol[izd] = rtol * p_ref
    if internal:
        atol[idd] = rtol * min(w_ref, M_v * g / k_I) if g > 0 else rtol * w_ref
    y0 = np.zeros(n)
    y0[2 * N:] = state0                   # the beam is at rest and undeformed at entry
    Y = _integrate(A_of_t, b_of_t, y0, grid_on, atol, rtol, method)
    exit_state = dict(zip(keys, (float(y) for y in Y[-1, 2 * N:])))
    q, p = Y[:, iq], Y[:, ip]
    z_v, zd_v = Y[:, iz], Y[:, izd]
    phi, dphi, ddphi = beam.shapes(grid_on)
    w = _dot(phi, q)
    wdot = _dot(phi, p) + v * _dot(dphi, q)
    f_V = M_v * g + (k_I * Y[:, idd] if internal else k_s * (z_v - w))
    gam = 1.0 / (1.0 + M_w * _dot(phi, phi) / mb)
    r = 2 * v * _dot(dphi, p) + v ** 2 * _dot(ddphi, q)
    phia0 = -_dot(phi, Kd * q + Cd * p)
    f = gam * (M_w * g + f_V - M_w * r - M_w * phia0)
    out: dict[str, NDArray] = {"t": grid_on, "f": f, "w": w, "q": q, "qdot": p,
                               "f_V": f_V, "z_v": z_v, "zdot_v": zd_v, "wdot": wdot}
    vehicle = ("w", "wdot", "f_V", "z_v", "zdot_v")
    return _with_free_vibration(out, beam, T, grid_on, grid_after, vehicle), exit_state


# ------------------------------------------------ a row of identical spans
def _chain(run, n_spans: Any, vehicle_state: Mapping[str, float] | None) -> dict[str, Any]:
    """Run ``run(entry_state) -> (out, exit_state)`` span after span; last span's dict.

    Adds ``periodicity`` (max_t |f_k - f_(k-1)| / max_t |f_k| between the last
    two spans; NaN for one span), ``periodicity_history`` (the same measure
    for spans 2..n_spans, shape (n_spans - 1,)) and ``vehicle_state_exit``.
    """
    n_spans = _count("n_spans", n_spans)
    state = vehicle_state
    history: list[float] = []
    f_prev = None
    for _ in range(n_spans):
        out, state = run(state)
        f = out["f"]
        if f_prev is not None:
            change, scale = np.max(np.abs(f - f_prev)), np.max(np.abs(f))
            history.append(float(change / scale) if scale > 0 else
                           (0.0 if change == 0 else math.inf))
        f_prev = f
    out["periodicity"] = history[-1] if history else math.nan
    out["periodicity_history"] = np.array(history)
    out["vehicle_state_exit"] = state
    return out


def moving_sprung_mass_spans(*, n_spans: int, L: float, EI: float, mu: float, v: float,
                             c: float, M_w: float, M_v: float, k_I: float, k_II: float,
                             eta_v: float, g: float = 9.81, n_modes: int = 60,
                             dt: float | None = None, rtol: float = 1e-9,
                             method: str = "BDF",
                             vehicle_state: Mapping[str, float] | None = None
                             ) -> dict[str, Any]:
    """Sprung vehicle crossing a row of identical, decoupled simply supported spans.

    **Sign convention as in :func:`moving_sprung_mass`: positive DOWNWARD.**

    The vehicle crosses n_spans spans one after the other at constant speed
    v.  The spans are not coupled (each is a separate simply supported beam
    of :func:`moving_sprung_mass`) and each is at rest and undeformed when
    the vehicle arrives.  The vehicle's own state, body displacement and
    velocity z_v, z_v' and, for eta_v > 0, the internal node state
    d = z_i - z_w, is carried over from the exit of one span to the entry of
    the next.  The wheel position is continuous at the joint (z_w = w = 0 at
    both supports) but its velocity jumps from v w_x(L, T) + w_t(L, T) (the
    exit value ``wdot[-1]``) to v w_x(0, 0) + w_t(0, 0) = 0, because the
    slope of the path changes: the joint (support) gives the wheel the
    impulse -M_w wdot[-1], which is not part of the contact force ``f``
    sampled on the spans.  z_v, z_v' and d are continuous through the joint
    (the node is massless, but z_i' stays finite, and z_w is continuous).

    The map from the vehicle state at one entry to the next is affine,
    s_(k+1) = Phi s_k + b (the beam starts from rest on every span), so the
    chain approaches the periodic steady state s* = (I - Phi)^-1 b
    geometrically, with the spectral radius of Phi per span (for the body
    mode about exp(-zeta_v omega_v L / v)); ``periodicity`` measures how far
    the last span still is from it.

    Parameters
    ----------
    n_spans : int
        Number of spans crossed, >= 1.
    L, EI, mu, v, c, M_w, M_v, k_I, k_II, eta_v, g, n_modes, dt, rtol, method
        As in :func:`moving_sprung_mass` (the same for every span).
    vehicle_state : mapping, optional
        Vehicle state at the entry of the first span (see
        :func:`moving_sprung_mass`); default None = static equilibrium at rest.

    Returns
    -------
    dict
        The dict of :func:`moving_sprung_mass` for the LAST span (``t``
        measured from its entry, 0 <= t <= L/v; ``x`` = v t on that span),
        plus ``periodicity``: max_t |f_n(t) - f_(n-1)(t)| / max_t |f_n(t)|
        over the output samples, the relative change of the contact force
        between the last two spans (NaN for n_spans = 1);
        ``periodicity_history``: that measure for spans k = 2..n_spans
        (shape (n_spans - 1,)); ``vehicle_state_exit``: the vehicle state at
        the exit of the last span, the entry state of a next span.
    """
    def run(state):
        return _moving_sprung_mass(L=L, EI=EI, mu=mu, v=v, c=c, M_w=M_w, M_v=M_v, k_I=k_I,
                                   k_II=k_II, eta_v=eta_v, g=g, n_modes=n_modes, dt=dt,
                                   t_end=None, rtol=rtol, method=method,
                                   vehicle_state=state)
    return _chain(run, n_spans, vehicle_state)


def moving_mass_spans(*, n_spans: int, L: float, EI: float, mu: float, v: float, c: float,
                      M: float, g: float = 9.81, k_c: float = np.inf, n_modes: int = 60,
                      dt: float | None = None, rtol: float = 1e-9, method: str = "BDF",
                      vehicle_state: Mapping[str, float] | None = None) -> dict[str, Any]:
    """Moving mass crossing a row of identical, decoupled simply supported spans.

    **Sign convention as in :func:`moving_mass`: positive DOWNWARD.**

    As :func:`moving_sprung_mass_spans`, for the mass of :func:`moving_mass`.
    With a finite contact spring k_c the mass's displacement and velocity
    z, z' are carried over from one span's exit to the next span's entry
    (the contact point z_w = w = 0 is continuous at the joint, its velocity
    jumps to 0; it is massless, so nothing is lost there).  With rigid contact
    (k_c = inf) the mass has no state of its own: it enters every span with
    z = z' = 0 and every span repeats the single-span result exactly
    (``periodicity`` = 0); its momentum M wdot[-1] at the exit is taken by
    the joint as an impulse that is not part of ``f``.

    Parameters
    ----------
    n_spans : int
        Number of spans crossed, >= 1.
    L, EI, mu, v, c, M, g, k_c, n_modes, dt, rtol, method
        As in :func:`moving_mass` (the same for every span).
    vehicle_state : mapping, optional
        State ``{"z", "zdot"}`` at the entry of the first span (finite k_c
        only); default None = static equilibrium at rest.

    Returns
    -------
    dict
        The dict of :func:`moving_mass` for the LAST span plus
        ``periodicity``, ``periodicity_history`` and ``vehicle_state_exit``
        as in :func:`moving_sprung_mass_spans` (for rigid contact the exit
        state is the empty dict).
    """
    def run(state):
        return _moving_mass(L=L, EI=EI, mu=mu, v=v, c=c, M=M, g=g, k_c=k_c, n_modes=n_modes,
                            dt=dt, t_end=None, rtol=rtol, method=method, vehicle_state=state)
    return _chain(run, n_spans, vehicle_state)


def moving_sprung_mass_periodic(**kw: Any) -> dict[str, NDArray[np.float64]]:
    """Periodic steady state of the MSS crossing a row of identical decoupled spans.

    Every span starts from rest, so one span maps the vehicle's entry state
    s = (z_v, z_v', d) affinely to its exit state, s_exit = Phi s + b
    (superposition of the linear span problem).  Phi and b come from four
    single-span runs (three unit entry states without gravity, one from
    equilibrium); the fixed point s* = (I - Phi)^{-1} b is the state the vehicle
    carries into every span in the steady state, and the span started from it is
    returned (the dict of :func:`moving_sprung_mass_spans`, one span).
    Keyword arguments: those of :func:`moving_sprung_mass` (eta_v > 0).
    """
    keys = ("z_v", "zdot_v", "d")
    if kw.get("eta_v", 0.0) <= 0:
        raise ValueError("eta_v must be > 0 for the three-state suspension map")
    r = moving_sprung_mass_spans(n_spans=1, **kw)
    b = np.array([r["vehicle_state_exit"][k] for k in keys])
    Phi = []
    for i, scale in enumerate((1e-2, 1e-1, 1e-2)):
        state = dict.fromkeys(keys, 0.0)
        state[keys[i]] = scale
        ri = moving_sprung_mass_spans(n_spans=1, **{**kw, "g": 0.0}, vehicle_state=state)
        Phi.append([ri["vehicle_state_exit"][k] / scale for k in keys])
    Phi = np.array(Phi).T
    s_star = dict(zip(keys, np.linalg.solve(np.eye(3) - Phi, b)))
    return moving_sprung_mass_spans(n_spans=1, **kw, vehicle_state=s_star)
