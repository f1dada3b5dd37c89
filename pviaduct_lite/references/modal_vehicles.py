"""Moving mass and moving sprung mass on one span: time integration of the modal model.

The beam is the simply supported Kelvin-Voigt span of :mod:`.moving_force`
(modal coordinates q_n, modes phi_n(x) = sin(n pi x / L), modal mass
m_b = mu L / 2), but the load is now a vehicle whose inertia is coupled to
the beam at the contact point x = v t:

- a rigid mass M (weight M g) in rigid contact, z(t) = w(vt, t), or on a
  contact spring k_c (:func:`moving_mass`; the inertia of a moving mass is
  treated approximately in Frýba 1999, §1.4.3);
- a two-mass sprung vehicle (MSS): wheel mass M_w in rigid contact, springs
  k_I and k_II with the damper eta_v parallel to k_II, body mass M_v
  (:func:`moving_sprung_mass`).

**Sign convention: w, all vehicle displacements and all forces are positive
DOWNWARD (direction of gravity); the weight is the only excitation.**  Rigid
contact makes the mass matrix m_b I + M phi phi^T time dependent; its
rank-one structure is inverted exactly at every step (Sherman-Morrison), so
the contact force ::

    f = (M g - M r - M phi.a0) / (1 + M |phi|^2 / m_b),
    r = 2 v phi'.q' + v^2 phi''.q,   a0 = -c omega^2 q' - omega^2 q,

contains the convective terms of d^2/dt^2 w(vt, t) without approximation.
The linear time-varying state equations y' = A(t) y + b(t) are integrated with
scipy's stiff solvers and the exact Jacobian A(t); after the exit the beam
vibrates freely in closed form (``moving_force.free_modal``).

**Contents**

:func:`moving_mass`
    Rigid mass M in rigid contact (or through a contact spring k_c).
:func:`moving_sprung_mass`
    Two-mass sprung vehicle (MSS) in rigid wheel contact.
``mass_crossing``, ``sprung_mass_crossing``
    The same, also returning the vehicle state at the exit of the span (for
    the rows of spans of :mod:`.span_chains`).

Units are SI throughout: m, s, kg, N, N m^2, N/m, N s/m.

References
----------
L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed.,
Thomas Telford, London, 1999; §1.4.3 (moving mass) of ch. 1.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from .modal_beam import (beam_atol, entry_state, integrate, modal_block, row_dot, setup,
                         with_free_vibration)
from .validation import nonneg, positive

__all__ = [
    "moving_mass",
    "moving_sprung_mass",
]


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
        At the default 1e-9 the realistic crossing (see :func:`.modal_beam.beam_atol`) is
        reproduced to ~1e-9 in w and ~3e-7 M g in f by a run at rtol = 1e-12
        (and BDF, LSODA and Radau agree).
    method : {"BDF", "LSODA", "Radau"}
        solve_ivp method (see :func:`.modal_beam.integrate`; Radau is much slower with
        rigid contact).
    vehicle_state : mapping, optional
        State of the mass at entry (the beam is always at rest and undeformed
        then).  Finite k_c: ``{"z": ..., "zdot": ...}``, displacement from
        the static position on a rigid support (m) and velocity (m/s), both
        positive down, e.g. the exit state of the previous span
        (:func:`.span_chains.moving_mass_spans`); default None = static
        equilibrium at rest, ``z = zdot = 0``.  Rigid contact: the mass has no state of its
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
    return mass_crossing(L=L, EI=EI, mu=mu, v=v, c=c, M=M, g=g, k_c=k_c, n_modes=n_modes,
                         dt=dt, t_end=t_end, rtol=rtol, method=method,
                         vehicle_state=vehicle_state)[0]


def mass_crossing(*, L, EI, mu, v, c, M, g, k_c, n_modes, dt, t_end, rtol, method,
                  vehicle_state) -> tuple[dict[str, NDArray], dict[str, float]]:
    """:func:`moving_mass` and the vehicle state at the last on-span sample (exit)."""
    M = positive("M", M)
    g = nonneg("g", g)
    k_c = float(k_c)
    if not (k_c > 0 and not math.isnan(k_c)):
        raise ValueError(f"k_c = {k_c!r} is outside the allowed range 0 < k_c <= inf")
    beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref = setup(
        L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, M * g)
    v, mb, Kd, Cd = beam.v, beam.mb, beam.K, beam.C
    rigid = math.isinf(k_c)
    keys = () if rigid else ("z", "zdot")
    state0 = entry_state(vehicle_state, keys, "rigid contact (k_c = inf)" if rigid
                            else "a contact spring")
    n = 2 * N if rigid else 2 * N + 2
    iq, ip = slice(0, N), slice(N, 2 * N)
    A0 = modal_block(beam, N, n)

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

    atol = beam_atol(beam, w_ref, p_ref, rtol, n)
    if not rigid:
        atol[2 * N] = rtol * min(w_ref, M * g / k_c) if g > 0 else rtol * w_ref
        atol[2 * N + 1] = rtol * p_ref
    y0 = np.zeros(n)
    y0[2 * N:] = state0                   # the beam is at rest and undeformed at entry
    Y = integrate(A_of_t, b_of_t, y0, grid_on, atol, rtol, method)
    exit_state = dict(zip(keys, (float(y) for y in Y[-1, 2 * N:])))
    q, p = Y[:, iq], Y[:, ip]
    phi, dphi, ddphi = beam.shapes(grid_on)
    w = row_dot(phi, q)
    wdot = row_dot(phi, p) + v * row_dot(dphi, q)
    if rigid:
        gam = 1.0 / (1.0 + M * row_dot(phi, phi) / mb)
        r = 2 * v * row_dot(dphi, p) + v ** 2 * row_dot(ddphi, q)
        phia0 = -row_dot(phi, Kd * q + Cd * p)
        f = gam * (M * g - M * r - M * phia0)
    else:
        z = Y[:, 2 * N]
        f = M * g + k_c * (z - w)
    out: dict[str, NDArray] = {"t": grid_on, "f": f, "w": w, "wdot": wdot, "q": q, "qdot": p}
    vehicle = ["w", "wdot"]
    if not rigid:
        out["z"], out["zdot"] = z, Y[:, 2 * N + 1]
        vehicle += ["z", "zdot"]
    return with_free_vibration(out, beam, T, grid_on, grid_after, vehicle), exit_state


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
    L, EI, mu, v, c : float
        The span and its material, as in :func:`moving_mass`.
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
        equilibrium at rest, all zero.  See
        :func:`.span_chains.moving_sprung_mass_spans`.

    Returns
    -------
    dict
        ``t``, ``x``, ``f`` (contact force on the beam, N), ``w`` (= z_w, the
        beam deflection under the wheel, m), ``wdot`` (= z_w', m/s),
        ``w_mid``, ``q``, ``qdot`` as in :func:`moving_mass`, plus ``f_V``
        (suspension force including the preload M_v g, N), ``z_v`` and
        ``zdot_v`` (body displacement and velocity).
    """
    return sprung_mass_crossing(L=L, EI=EI, mu=mu, v=v, c=c, M_w=M_w, M_v=M_v, k_I=k_I,
                                k_II=k_II, eta_v=eta_v, g=g, n_modes=n_modes, dt=dt,
                                t_end=t_end, rtol=rtol, method=method,
                                vehicle_state=vehicle_state)[0]


def sprung_mass_crossing(*, L, EI, mu, v, c, M_w, M_v, k_I, k_II, eta_v, g, n_modes, dt,
                         t_end, rtol, method, vehicle_state
                         ) -> tuple[dict[str, NDArray], dict[str, float]]:
    """:func:`moving_sprung_mass` and the vehicle state at the last on-span sample (exit)."""
    M_w, M_v = positive("M_w", M_w), positive("M_v", M_v)
    k_I, k_II = positive("k_I", k_I), positive("k_II", k_II)
    eta_v = nonneg("eta_v", eta_v)
    g = nonneg("g", g)
    beam, N, rtol, method, T, grid_on, grid_after, w_ref, p_ref = setup(
        L, EI, mu, v, c, n_modes, rtol, method, t_end, dt, (M_w + M_v) * g)
    v, mb, Kd, Cd = beam.v, beam.mb, beam.K, beam.C
    internal = eta_v > 0
    keys = ("z_v", "zdot_v", "d") if internal else ("z_v", "zdot_v")
    state0 = entry_state(vehicle_state, keys,
                            "eta_v > 0" if internal else "eta_v = 0 (d is not a state)")
    k_s = k_I * k_II / (k_I + k_II)
    n = 2 * N + 2 + (1 if internal else 0)
    iq, ip = slice(0, N), slice(N, 2 * N)
    iz, izd, idd = 2 * N, 2 * N + 1, 2 * N + 2
    A0 = modal_block(beam, N, n)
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

    atol = beam_atol(beam, w_ref, p_ref, rtol, n)
    atol[izd] = rtol * p_ref
    if internal:
        atol[idd] = rtol * min(w_ref, M_v * g / k_I) if g > 0 else rtol * w_ref
    y0 = np.zeros(n)
    y0[2 * N:] = state0                   # the beam is at rest and undeformed at entry
    Y = integrate(A_of_t, b_of_t, y0, grid_on, atol, rtol, method)
    exit_state = dict(zip(keys, (float(y) for y in Y[-1, 2 * N:])))
    q, p = Y[:, iq], Y[:, ip]
    z_v, zd_v = Y[:, iz], Y[:, izd]
    phi, dphi, ddphi = beam.shapes(grid_on)
    w = row_dot(phi, q)
    wdot = row_dot(phi, p) + v * row_dot(dphi, q)
    f_V = M_v * g + (k_I * Y[:, idd] if internal else k_s * (z_v - w))
    gam = 1.0 / (1.0 + M_w * row_dot(phi, phi) / mb)
    r = 2 * v * row_dot(dphi, p) + v ** 2 * row_dot(ddphi, q)
    phia0 = -row_dot(phi, Kd * q + Cd * p)
    f = gam * (M_w * g + f_V - M_w * r - M_w * phia0)
    out: dict[str, NDArray] = {"t": grid_on, "f": f, "w": w, "q": q, "qdot": p,
                               "f_V": f_V, "z_v": z_v, "zdot_v": zd_v, "wdot": wdot}
    vehicle = ("w", "wdot", "f_V", "z_v", "zdot_v")
    return with_free_vibration(out, beam, T, grid_on, grid_after, vehicle), exit_state

