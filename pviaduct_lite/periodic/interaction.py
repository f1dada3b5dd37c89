"""Vehicle-viaduct interaction: moving mass and moving mass-spring system (eqs. 4-11).

All quantities of the seismic family carry e^{i psi' t} and are Fourier series
in Omega_k = 2 pi k v / L along the path (the contact point crosses one span per
T = L/v); omega_k = Omega_k + psi' is the frequency of harmonic k as the
vehicle feels it.  With f_k the force on the viaduct (positive along +z
in-plane, +y out-of-plane), the contact displacement is

    w_k = s_k + sum_j c[j, k] f_j        (eq. 7, 11)

with s_k the seismic contact displacement and c[j, k] the k-th coefficient of
the contact response to the unit load component j (:mod:`pviaduct_lite.periodic.frequency_integral`;
the assembly of eqs. 7-11 is :mod:`pviaduct_lite.periodic.coupling`).
A linearised contact spring k_c (default rigid) adds z_k = w_k + f_k / k_c for
the body in contact.  Newton's law, accelerations being total time
derivatives along the path (d^2/dt^2 -> -omega_k^2)::

    moving mass (eqs. 4, 8):   f_k - M omega_k^2 z_k = 0
    MSS (eqs. 5, 6, 9, 10):    f_k - g_k - M_w omega_k^2 z_k = 0,
                               g_k (1 - M_v omega_k^2 C_k) - M_v omega_k^2 z_k = 0,

g_k the spring force on the lower mass and C_k = 1/k_I + 1/(k_II + i eta_v omega_k)
the suspension compliance (lower spring in series with the upper spring and its
parallel damper).  The paper's eq. 10 writes (Omega_j + psi')^2 where its own
index is k: the derivation gives omega_k = Omega_k + psi' (the typo is fixed
here).  An external force on the bodies (the weight) enters the right-hand side.

With a contact spring the force steps at every joint; :class:`JointJump` makes that
step one more unknown with the closed-form sawtooth shape (chapter 11).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .sampling import path_frequencies


class InteractionError(np.linalg.LinAlgError):
    """The truncated interaction system is singular or too ill-conditioned."""


@dataclass
class Interaction:
    """Solution of one vehicle model in one plane (SI units).

    With the joint's jump (:class:`JointJump`) ``f_hat`` holds the force's coefficients
    |k| <= N with the sawtooth's part included (f_k = f~_k + J sigma_k) and ``jump``
    the force's jump J at the joint (N); the force's harmonics above N are J sigma_k.
    """

    model: str
    j: NDArray            # harmonics
    f_hat: NDArray        # force coefficients on the viaduct, N
    g_hat: NDArray | None  # MSS spring force on the lower mass, N
    omega_k: NDArray      # Omega_k + psi', rad/s
    condition: float      # 2-norm condition number of the solved system
    jump: complex | None = None   # the force's jump at the joint, N (periodic part)
    smooth: NDArray | None = None  # f~_k: the coefficients without the sawtooth, N


@dataclass
class JointJump:
    """The data of the joint's jump as one more unknown of eqs. 7-11 (chapter 11).

    The force's periodic part is sum_k f~_k e^{i Omega_k t} + J S(t - t_0), S the
    sawtooth 1/2 - tau/T with jump +1 at the joint crossing t_0 = -xi0/v.  Its
    beam displacement under the vehicle is J chi_S, whose path coefficients are
    ``c_s``; ``sigma`` are S's own coefficients.  The extra equation is the wheel's
    continuity across the joint: z = w + f/k_c does not step, so J = -k_c [w], with
    [a] = a(t_0+) - a(t_0-) the jump of a periodic part; ``d_chi`` = [chi_j],
    ``d_s`` = [chi_S] and ``d_seismic`` = [u_s] (m/N and m).
    """

    sigma: NDArray
    c_s: NDArray
    d_chi: NDArray
    d_s: complex
    d_seismic: complex


def sawtooth_coefficients(j: NDArray, t0: float, v: float, L: float) -> NDArray:
    """sigma_k = e^{-i Omega_k t_0} / (2 pi i k), sigma_0 = 0: the coefficients of
    S(t - t_0), S = 1/2 - tau/T on (0, T), in the basis e^{i Omega_k t}."""
    j = np.asarray(j)
    nz = np.where(j == 0, 1, j)
    return np.where(j == 0, 0.0, 1.0 / (2j * np.pi * nz)) * np.exp(
        -2j * np.pi * j * v / L * t0)


#: the harmonics |k| <= TAIL_HARMONICS of the wheel's part of the jump beyond N
#: (:func:`jump_tail`); its terms fall as 1/k^3, so what is left out is (N / 4000)^2 of
#: the tail (6e-5 at N = 30) and 1 / (2 zeta(3) 4000^2) = 3e-8 of the body's whole
#: motion under the sawtooth
TAIL_HARMONICS = 4000


def jump_tail(j: NDArray, t: NDArray, t0: float, psi_dot: float, v: float, L: float,
              mass: float) -> NDArray:
    """The body's displacement per unit jump from the sawtooth's harmonics beyond those
    solved: e^{i psi' t} sum_{k not in j} sigma_k e^{i Omega_k t} / (mass omega_k^2),
    omega_k = Omega_k + psi' (Newton's law for the body in contact, m/N; the smooth
    part's harmonics beyond j, which fall faster, are left out)."""
    j = np.asarray(j)
    k = np.arange(-TAIL_HARMONICS, TAIL_HARMONICS + 1)
    k = k[(k < j.min()) | (k > j.max())]
    Om = path_frequencies(k, v, L)
    a = sawtooth_coefficients(k, t0, v, L) / (mass * (Om + psi_dot) ** 2)
    t = np.asarray(t, float)
    return np.exp(1j * psi_dot * t) * (np.exp(1j * np.outer(t, Om)) @ a)


def suspension_compliance(p: Parameters, omega: NDArray) -> NDArray:
    """C(omega) = 1/k_I + 1/(k_II + i eta_v omega), m/N: the lower spring in series with
    the upper spring and its parallel damper (eqs. 5-6; "The model" page)."""
    return 1.0 / p.k_I + 1.0 / (p.k_II + 1j * p.eta_v * np.asarray(omega))


def interaction_matrix(p: Parameters, model: str, c: NDArray, omega_k: NDArray) -> NDArray:
    """The matrix of the truncated interaction system (eqs. 7-11; see
    :func:`solve_interaction` for the equations): (J, J) for the moving mass, (2J, 2J)
    for the MSS (force and suspension force).  ``c[j, k]`` (m/N) are the unit-load
    coefficients and ``omega_k`` (rad/s, complex allowed) the frequencies the vehicle
    feels; c = 0 gives the vehicle on a rigid path."""
    J = len(omega_k)
    w2 = np.asarray(omega_k) ** 2
    comp = 0.0 if not np.isfinite(p.k_c) else 1.0 / p.k_c
    R = np.asarray(c).T + comp * np.eye(J)
    if model == "mass":
        return np.eye(J) - p.M * w2[:, None] * R
    if model == "mss":
        Cs = suspension_compliance(p, omega_k)
        Mw, Mv = p.M_w, p.M_v
        I = np.eye(J)
        return np.block([[I - Mw * w2[:, None] * R, -I],
                         [-Mv * w2[:, None] * R, np.diag(1 - Mv * w2 * Cs)]])
    raise ValueError(f"model = {model!r}; use 'mass' or 'mss'")


def solve_interaction(p: Parameters, model: str, j: NDArray, c: NDArray, s: NDArray,
                      omega_k: NDArray, gravity: float = 0.0,
                      max_condition: float = 1e12,
                      jump: JointJump | None = None) -> Interaction:
    """Solve the truncated interaction system for the force coefficients.

    Parameters
    ----------
    p : Parameters
        Vehicle data (M_v, M_w, k_I, k_II, eta_v, k_c).
    model : {'mass', 'mss'}
    j : array (J,)
        Harmonic indices (k runs over the same set).
    c : array (J, J)
        c[j, k]: coefficient k of the contact response to unit component j, m/N.
    s : array (J,)
        Coefficients of the seismic contact displacement, m (zeros for the weight family).
    omega_k : array (J,)
        Omega_k + psi', rad/s.
    gravity : float
        Acceleration of gravity along the plane's transverse axis, m/s^2 (-g
        in-plane for the weight family, else 0): each body carries a constant
        force (its mass) x gravity, harmonic k = 0.
    max_condition : float
        Larger condition numbers raise :class:`InteractionError`.
    jump : JointJump, optional
        Solve for the force's jump at the joint too (a finite k_c only): the unknowns
        are f~_k and J, the equations those below for |k| <= N with f = f~ + J sigma and
        z = s + c^T f~ + J c_s + f / k_c, and the wheel's continuity, scaled by k_c:
        (1 + k_c [chi_S]) J + k_c [chi]^T f~ = -k_c [u_s].

    Notes
    -----
    The systems solved, with z = s + R f, R = c^T + I / k_c and w2 = omega_k^2::

        moving mass, M z'' = -f + M a_g:           f - M w2 R f = M w2 s + M a_g d_k0
        MSS, lower  M_w z_w'' = g - f + M_w a_g:   f - g - M_w w2 R f = M_w w2 s + M_w a_g d_k0
             upper  M_v z_v'' = -g + M_v a_g, z_v - z_w = C g:
                    g (1 - M_v w2 C) - M_v w2 R f = M_v w2 s + M_v a_g d_k0
    """
    j = np.asarray(j)
    J = len(j)
    A = interaction_matrix(p, model, c, omega_k)
    w2 = np.asarray(omega_k) ** 2
    d0 = (j == 0).astype(float)
    s = np.asarray(s, complex)
    if model == "mass":
        rhs = p.M * w2 * s + p.M * gravity * d0
    else:
        Mw, Mv = p.M_w, p.M_v
        rhs = np.concatenate([Mw * w2 * s + Mw * gravity * d0,
                              Mv * w2 * s + Mv * gravity * d0])
    if jump is not None:
        A, rhs = _with_jump(p, model, A, rhs, w2, jump)
    cond = float(np.linalg.cond(A))
    if not np.isfinite(cond) or cond > max_condition:
        raise InteractionError(
            f"the {model} interaction system is singular (condition number {cond:.3g} > "
            f"{max_condition:g}): a harmonic omega_k = Omega_k + psi' sits on a resonance of "
            "the vehicle on the viaduct; change v or f_s")
    x = np.linalg.solve(A, rhs)
    if jump is not None:
        Jf, x = x[-1], x[:-1]
        smooth = x[:J].copy()
        x[:J] = x[:J] + Jf * jump.sigma
        g = None if model == "mass" else x[J:]
        return Interaction(model, j, x[:J], g, np.asarray(omega_k), cond, Jf, smooth)
    if model == "mass":
        return Interaction("mass", j, x, None, np.asarray(omega_k), cond)
    return Interaction("mss", j, x[:J], x[J:], np.asarray(omega_k), cond)


def _with_jump(p: Parameters, model: str, A: NDArray, rhs: NDArray, w2: NDArray,
               jump: JointJump) -> tuple[NDArray, NDArray]:
    """The system of :func:`solve_interaction` with the joint's jump J as the last
    unknown (see there): its column and the continuity row."""
    if not np.isfinite(p.k_c):
        raise ValueError("the joint's jump needs a contact spring (k_c finite): with a "
                         "rigid contact the wheel would have to follow the beam's step, "
                         "which no bounded force does (chapter 11)")
    J = len(w2)
    z = jump.c_s + jump.sigma / p.k_c        # the wheel's motion per unit J
    if model == "mass":
        col = jump.sigma - p.M * w2 * z
        row = p.k_c * jump.d_chi
    else:
        col = np.concatenate([jump.sigma - p.M_w * w2 * z, -p.M_v * w2 * z])
        row = np.concatenate([p.k_c * jump.d_chi, np.zeros(J)])
    n = A.shape[0]
    out = np.zeros((n + 1, n + 1), complex)
    out[:n, :n] = A
    out[:n, n] = col
    out[n, :n] = row
    out[n, n] = 1.0 + p.k_c * jump.d_s
    return out, np.concatenate([rhs, [-p.k_c * jump.d_seismic]])
