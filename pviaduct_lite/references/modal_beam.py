"""The modal model shared by the vehicle integrators of :mod:`.modal_vehicles`.

The simply supported Kelvin-Voigt span of :mod:`.moving_force` in modal
coordinates q_n (modes phi_n(x) = sin(n pi x / L), modal mass m_b = mu L / 2): the
mode shapes at the contact point x = v t, the time grids on and after the span, the
stiff integration of the linear time-varying state equations y' = A(t) y + b(t)
(scipy's solve_ivp with the exact Jacobian), the tolerances scaled per mode, and the
beam's free vibration after the exit in closed form.  SI units: m, s, kg, N.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .moving_force import free_modal, natural_frequencies
from .validation import check_beam, check_method, check_rtol, check_times, count, finite

class ModalBeam:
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


def time_grid(T: float, t_end: float, dt: float | None) -> tuple[NDArray, NDArray]:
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


def integrate(A_of_t, b_of_t, y0: NDArray, t_grid: NDArray, atol: NDArray,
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


def scales(beam: ModalBeam, weight: float, EI: float) -> tuple[float, float]:
    """Displacement and velocity scales w_ref, w_ref omega_ref for the tolerances."""
    L = beam.L
    w_ref = weight * L ** 3 / (48 * EI) if weight > 0 else 1e-6 * L
    return w_ref, w_ref * max(beam.omega[0], math.pi * beam.v / L)


def beam_atol(beam: ModalBeam, w_ref: float, p_ref: float, rtol: float, n: int) -> NDArray:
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


def after_exit(beam: ModalBeam, q: NDArray, p: NDArray, T: float, grid_after: NDArray):
    """Free vibration of the beam once the vehicle has left (closed form)."""
    tau = (grid_after - T)[:, None]
    return free_modal(q, p, beam.omega, beam.zeta, tau)



def entry_state(vehicle_state: Mapping[str, float] | None, keys: tuple[str, ...],
                   case: str) -> NDArray:
    """Entry state of the vehicle as an array in the order ``keys`` (None: all zero)."""
    if vehicle_state is None:
        return np.zeros(len(keys))
    if not isinstance(vehicle_state, Mapping) or set(vehicle_state) != set(keys):
        given = sorted(vehicle_state) if isinstance(vehicle_state, Mapping) else vehicle_state
        raise ValueError(f"vehicle_state = {given!r} is outside the allowed range: with "
                         f"{case} a mapping with exactly the keys {keys}")
    return np.array([finite(f"vehicle_state[{k!r}]", vehicle_state[k]) for k in keys])


def setup(L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, weight):
    """Checks shared by the vehicle integrators; the beam, time grids and the
    modal part of the state matrix (states q, q' first, 2 N of them)."""
    L, EI, mu, v, c = check_beam(L, EI, mu, v, c)
    N = count("n_modes", n_modes)
    rtol = check_rtol(rtol)
    method = check_method(method)
    T = L / v
    t_end, dt = check_times(T, t_end, dt)
    beam = ModalBeam(L, EI, mu, v, c, N)
    grid_on, grid_after = time_grid(T, t_end, dt)
    w_ref, p_ref = scales(beam, weight, EI)
    return beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref


def modal_block(beam, N: int, n: int) -> NDArray:
    """State matrix (n x n) with the beam's modal equations in its first 2 N rows."""
    iq, ip = slice(0, N), slice(N, 2 * N)
    A0 = np.zeros((n, n))
    A0[iq, ip] = np.eye(N)
    A0[ip, iq] = -np.diag(beam.K)
    A0[ip, ip] = -np.diag(beam.C)
    return A0


def with_free_vibration(out, beam, T, grid_on, grid_after, vehicle_keys):
    """Append the beam's free vibration after the exit (vehicle entries NaN, f = 0),
    and x = v t, w_mid = w(L/2, t)."""
    if grid_after.size:
        qa, pa = after_exit(beam, out["q"][-1], out["qdot"][-1], T, grid_after)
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


def row_dot(a: NDArray, b: NDArray) -> NDArray:
    """Row-wise dot product of (nt, N) arrays."""
    return np.einsum("tn,tn->t", a, b)
