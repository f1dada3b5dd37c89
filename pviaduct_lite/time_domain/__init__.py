"""The whole coupled problem in the time domain: a finite viaduct integrated step by step.

An independent check of the periodic (Floquet/Fourier) route that shares with it only
the element matrices and the spring table:

* **Structure.**  ``n_spans`` spans on ``n_spans + 1`` piers, every node numbered
  globally and every spring of Table 2 between its own two nodes
  (:func:`~pviaduct_lite.references.brute_force.assemble_spans`); the two free beam
  ends carry only their bearing springs on the end piers, as in chapter 4's finite
  viaducts, or sit on rigid abutments that move with the ground (``ends``).  Real
  matrices; the ends may absorb (mass-proportional damping growing quadratically
  over the first and last ``absorbing_spans`` spans, the vehicle's bodies damped at
  the same rate while inside) so that waves leaving the middle do not come back.
  :func:`harmonic_response` is the same finite viaduct in the frequency domain.
* **Material.**  The Zener solid, Cole-Cole with alpha = 1,
  E(omega) = E_inf [1 - (1 - beta)/(1 + i omega eta)], is exact in the time domain with
  one internal variable per dof: the element forces are K_inf (u - (1 - beta) xi) with
  eta xi' + xi = u, so that xi = u/(1 + i omega eta) in a harmonic state.  The
  springs are lossless, as in the periodic model.
* **Seismic input.**  Multi-support excitation: the base of pier n follows the real
  part of the Rayleigh-wave base motion of chapter 4, U e^{i(omega_s t - k_s n L + phi)},
  ramped in over ``t_ramp`` by the quintic smoothstep (continuous acceleration).
* **Vehicles.**  A moving mass, or the MSS, on a linear contact spring k_c (finite)
  under the body in contact; the contact point moves along the beam elements and acts
  through the Hermite shape functions (consistent nodal forces).  The vehicle's
  dofs are condensed onto the contact, which adds a rank-one term kappa n n^T to the
  structure's matrix; the Sherman-Morrison formula solves it with the one
  factorization of the structure (no refactorization as the vehicle moves).  At a
  joint the path steps and the contact force jumps: the step ends on the span before
  and the accelerations restart from equilibrium on the next (the joint event), so
  the scheme stays second order.  The contact is bilateral (the linear model of the
  periodic method) or unilateral (the wheel may leave the beam and land again).
* **Time integration.**  Newmark's average-acceleration rule (Newmark 1959; beta_N =
  1/4, gamma_N = 1/2: unconditionally stable, second order, no numerical damping) for
  the structure and the vehicle, the trapezoidal rule for the internal variables.

Several *columns* run at once through the same factorization: each has its own
vehicle model (or none) and its own seismic phase phi; a cosine (phi = 0) and a sine
(phi = -pi/2) run give the real and imaginary parts of the complex amplitude the
periodic method computes for e^{i omega t}.  :func:`compare` sets the two side by side
span by span (:func:`periodic_counterparts` runs the periodic method for the same
crossing), :meth:`Comparison.extrapolated` removes the step's error by Richardson's
rule; chapter 8 is the story.

SI units (m, s, kg, N, rad).  References: N. M. Newmark, "A method of computation for
structural dynamics", J. Eng. Mech. Div. ASCE 85 (1959) 67-94; T. J. R. Hughes, *The
Finite Element Method*, Dover 2000, ch. 9 (Newmark family, stability).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ..model import elements
from ..model.parameters import ParameterError, Parameters
from ..model.planes import get_plane
from ..periodic.rayleigh import SeismicTrace, seismic_trace
from ..references.brute_force import SpanChain, assemble_spans

#: the smallest number of time steps per period of the contact oscillation
STEPS_PER_CONTACT_PERIOD = 20


# ------------------------------------------------------------------ vehicles
@dataclass(frozen=True)
class VehicleDofs:
    """Mass, damping and stiffness of a vehicle's own dofs (dof 0 touches the beam
    through the contact spring), and the masses that carry the weight."""

    name: str
    M: NDArray
    C: NDArray
    K: NDArray

    @property
    def n(self) -> int:
        return self.M.shape[0]


def vehicle_dofs(p: Parameters, model: str) -> VehicleDofs:
    """The moving mass (one dof) or the MSS (z_w, d, z_v: lower mass, the node between
    k_I and the upper spring k_II with its parallel damper eta_v, upper mass), eqs. 4-6."""
    if model == "mass":
        return VehicleDofs("mass", np.array([[p.M]]), np.zeros((1, 1)), np.zeros((1, 1)))
    if model == "mss":
        M = np.diag([p.M_w, 0.0, p.M_v])
        K = np.array([[p.k_I, -p.k_I, 0.0],
                      [-p.k_I, p.k_I + p.k_II, -p.k_II],
                      [0.0, -p.k_II, p.k_II]])
        C = p.eta_v * np.array([[0.0, 0.0, 0.0], [0.0, 1.0, -1.0], [0.0, -1.0, 1.0]])
        return VehicleDofs("mss", M, C, K)
    raise ValueError(f"model = {model!r}; use 'mass' or 'mss'")


def contact_frequency(p: Parameters) -> float:
    """Highest natural frequency of a vehicle body on the contact spring over a rigid
    beam, rad/s: sqrt(k_c / M_w) (the bogie; the moving mass M is heavier)."""
    return math.sqrt(p.k_c / min(p.M, p.M_w))


# ------------------------------------------------------------------ Newmark
def newmark_update(u1: NDArray, u0: NDArray, v0: NDArray, a0: NDArray, dt: float
                   ) -> tuple[NDArray, NDArray]:
    """Acceleration and velocity at the new step from the new displacement, average
    acceleration (beta_N = 1/4, gamma_N = 1/2):
    a1 = 4/dt^2 (u1 - u0) - 4/dt v0 - a0,  v1 = v0 + dt/2 (a0 + a1)."""
    a1 = 4.0 / dt**2 * (u1 - u0) - 4.0 / dt * v0 - a0
    return a1, v0 + 0.5 * dt * (a0 + a1)


def newmark_history(u0: NDArray, v0: NDArray, a0: NDArray, dt: float
                    ) -> tuple[NDArray, NDArray]:
    """The old state's share of the new inertia and damping forces:
    M (4/dt^2 u0 + 4/dt v0 + a0) and C (2/dt u0 + v0) are M and C times these."""
    return 4.0 / dt**2 * u0 + 4.0 / dt * v0 + a0, 2.0 / dt * u0 + v0


def newmark_sdof(m: float, k: float, g, dt: float, n: int) -> NDArray:
    """m u'' + k (u - g(t)) = 0 from rest (u = u' = 0, a = k g(0)/m), ``n`` steps of
    :func:`newmark_update`: a base-excited oscillator by the scheme of :func:`simulate`,
    for checks against its closed form.  Returns u at t = 0, dt, ..., n dt."""
    u, v, a = np.zeros(1), np.zeros(1), np.array([k * g(0.0) / m])
    out = [0.0]
    S = 4.0 * m / dt**2 + k
    for i in range(1, n + 1):
        hm, _ = newmark_history(u, v, a, dt)
        u1 = (m * hm + k * g(i * dt)) / S
        a, v = newmark_update(u1, u, v, a, dt)
        u = u1
        out.append(float(u[0]))
    return np.array(out)


# ------------------------------------------------------------------ Zener solid
def zener_trapezoid(beta: float, eta: float, dt: float) -> tuple[float, float, float]:
    """The Zener solid's internal variable by the trapezoidal rule.

    The stress is sigma = E_inf (u - c xi) with c = 1 - beta and eta xi' + xi = u (so
    that sigma = E_inf [1 - (1 - beta)/(1 + i omega eta)] u in a harmonic state: the
    Cole-Cole modulus of chapter 1 at alpha = 1).  Trapezoid over a step:
    xi_1 = A xi_0 + B (u_0 + u_1), A = (2 eta - dt)/(2 eta + dt), B = dt/(2 eta + dt).
    Returns (A, B, c).
    """
    return (2 * eta - dt) / (2 * eta + dt), dt / (2 * eta + dt), 1.0 - beta


def zener_stress(p: Parameters, u: NDArray, dt: float) -> NDArray:
    """sigma / E_inf for a strain history u sampled every dt (s), from rest: the same
    update as :func:`simulate` applies to every elastic dof."""
    A, B, c = zener_trapezoid(p.beta, p.eta, dt)
    xi = np.zeros_like(u, dtype=float)
    for k in range(1, len(u)):
        xi[k] = A * xi[k - 1] + B * (u[k - 1] + u[k])
    return u - c * xi


# ------------------------------------------------------------------ ramp
def ramp(t: NDArray | float, t_ramp: float) -> tuple[NDArray, NDArray, NDArray]:
    """Quintic smoothstep r(t) = 10 s^3 - 15 s^4 + 6 s^5, s = t / t_ramp in [0, 1], and
    its first two time derivatives (r, r', r'' vanish at both ends but r = 1 after)."""
    s = np.clip(np.asarray(t, float) / t_ramp, 0.0, 1.0)
    r = s**3 * (10 - 15 * s + 6 * s**2)
    dr = 30 * s**2 * (1 - s) ** 2 / t_ramp
    d2r = 60 * s * (1 - s) * (1 - 2 * s) / t_ramp**2
    return r, dr, d2r


# ------------------------------------------------------------------ the model
def zone_rate(x: float, length: float, zone: float, rate: float) -> float:
    """Damping rate (1/s) at x of absorbing zones of length ``zone`` at both ends of
    0 <= x <= length: rate (d / zone)^2 at the depth d into a zone, 0 between them."""
    d = max(zone - x, x - (length - zone), 0.0)
    return rate * (d / zone) ** 2


@dataclass
class FiniteViaduct:
    """Real matrices of a finite viaduct for the time domain (one plane).

    ``K_inf`` are the elements at E_inf, ``K_s`` the springs, ``M`` the mass, ``C`` the
    absorbing damping of the end zones (zero elsewhere); ``chain`` the numbering.
    """

    p: Parameters
    plane: str
    n_spans: int
    chain: SpanChain
    K_inf: sp.csr_matrix
    K_s: sp.csr_matrix
    M: sp.csr_matrix
    C: sp.csr_matrix
    absorbing_spans: int
    ends: str = "piers"
    absorbing_rate: float = 0.0

    def damping_rate(self, x: float) -> float:
        """The absorbing zones' mass-proportional damping rate at x (m), 1/s:
        rate (d / (a L))^2 at the depth d into a zone of a spans, 0 between them."""
        if not self.absorbing_spans:
            return 0.0
        return zone_rate(x, self.length, self.absorbing_spans * self.p.L,
                         self.absorbing_rate)

    @property
    def length(self) -> float:
        """n_spans L, m: the vehicle runs on 0 <= x < length."""
        return self.n_spans * self.p.L

    def beam_dof(self, span: int, node: int, dof: str) -> int:
        """Global index of ``dof`` at beam node ``node`` of span ``span``."""
        return self.chain.net.beam(span, node) + get_plane(self.plane).index(dof)

    def contact_vector(self, x: float, side: str = "right"
                       ) -> tuple[NDArray, NDArray, NDArray]:
        """The four dofs and Hermite weights of the transverse beam displacement at x (m):
        w(x) = weights . u[dofs] (the same weights give the consistent nodal forces), and
        the weights of its slope dw/dx.  A point within 1e-9 of an element length of a
        node belongs to the element that starts there (a joint is the next span's A),
        or with ``side='left'`` to the element that ends there (a joint is the B end
        of the span before)."""
        p, pl = self.p, get_plane(self.plane)
        h = p.L / p.n_beam
        i = int(np.floor(x / h + 1e-9))                 # element counted from x = 0
        if side == "left" and i > 0 and abs(x - i * h) <= 1e-9 * h:
            i -= 1
        if not 0 <= i < self.n_spans * p.n_beam:
            raise ValueError(f"x = {x} m is not on the viaduct (0 <= x < {self.length} m)")
        span, e = divmod(i, p.n_beam)
        N, dN, _ = elements.hermite(np.array([min(max(x - i * h, 0.0), h)]), h,
                                    pl.beam.sign)
        b0, b1 = self.chain.net.beam(span, e), self.chain.net.beam(span, e + 1)
        iw, ip = pl.index(pl.beam.w), pl.index(pl.beam.phi)
        return np.array([b0 + iw, b0 + ip, b1 + iw, b1 + ip]), N[0], dN[0]

    def at_joint(self, x: float) -> bool:
        """True if x (m) is an inner joint (n L, 0 < n < n_spans) to 1e-9 elements."""
        p = self.p
        n = round(x / p.L)
        return 0 < n < self.n_spans and abs(x - n * p.L) <= 1e-9 * p.L / p.n_beam


def finite_viaduct(p: Parameters, plane: str, n_spans: int, absorbing_spans: int = 0,
                   absorbing_rate: float = 10.0, ends: str = "piers") -> FiniteViaduct:
    """Assemble the finite viaduct of the time domain.

    Parameters
    ----------
    p : Parameters
        Inputs; the material must be a Zener solid (``alpha = 1``).
    plane : {'in', 'out'}
    n_spans : int
        Spans, on n_spans + 1 piers.
    absorbing_spans : int
        Spans at each end with mass-proportional damping c(x) = rate (d / (a L))^2,
        d the distance into the zone: waves entering the ends die there.
    absorbing_rate : float
        The largest damping rate c at the very ends, 1/s.
    ends : {'piers', 'abutments'}
        ``'piers'``: the free ends of the first and last beam sit on piers 0 and
        n_spans through their bearing springs (chapter 4's finite viaducts);
        ``'abutments'``: they sit on rigid abutments moving with the ground.
    """
    if ends not in ("piers", "abutments"):
        raise ValueError(f"ends = {ends!r}; use 'piers' or 'abutments'")
    if p.alpha != 1.0:
        raise ParameterError(
            f"alpha = {p.alpha} is outside the allowed range alpha = 1 of the time-domain "
            "solver: only the Zener solid (Cole-Cole with alpha = 1) has an exact "
            "internal-variable form")
    if n_spans < 1:
        raise ValueError(f"n_spans = {n_spans} must be >= 1")
    if not 0 <= 2 * absorbing_spans < n_spans:
        raise ValueError(f"absorbing_spans = {absorbing_spans} must be >= 0 and leave spans "
                         f"between the two zones (2 absorbing_spans < n_spans = {n_spans})")
    ch = assemble_spans(p, plane, n_spans, ring=False, E=p.E_inf, extra_pier=True,
                        abutments=ends == "abutments")
    C = sp.csr_matrix(ch.M.shape)
    if absorbing_spans:
        # the damping rate of every node from its x: beams by their node, piers by theirs
        rate = np.zeros(ch.net.n)
        zone = absorbing_spans * p.L
        total = n_spans * p.L
        h = p.L / p.n_beam

        def c_of(x: float) -> float:
            return zone_rate(x, total, zone, absorbing_rate)

        for n in range(n_spans):
            for j in range(p.n_beam + 1):
                rate[ch.net.beam(n, j) + np.arange(3)] = c_of(n * p.L + j * h)
        for n in ch.piers:
            for m in range(p.n_pier + 1):
                rate[ch.net.pier(n, m) + np.arange(3)] = c_of(n * p.L)
        rate[ch.bases] = 0.0
        D = sp.diags(np.sqrt(rate))
        C = (D @ ch.M @ D).tocsr()
    return FiniteViaduct(p=p, plane=plane, n_spans=n_spans, chain=ch, K_inf=ch.K_el.tocsr(),
                         K_s=ch.K_s, M=ch.M, C=C, absorbing_spans=absorbing_spans,
                         ends=ends, absorbing_rate=absorbing_rate)


def harmonic_response(vd: FiniteViaduct, trace: SeismicTrace | None = None) -> NDArray:
    """The steady state of the same finite viaduct under the wave, in the frequency domain.

    (K_s + E(omega)/E_inf K_inf - omega^2 M + i omega C) u = 0 on the free dofs with the
    pier bases prescribed, E the Cole-Cole modulus of the parameters (the Zener solid
    at alpha = 1).  The time domain's seismic steady state must reach it to the error
    of the time step whatever the ends reflect; its middle span differs from the
    infinite viaduct by what the ends do.  Complex amplitudes of every dof (m, rad)
    for e^{i omega t}.
    """
    from ..model.material import cole_cole_modulus

    p = vd.p
    trace = seismic_trace(p) if trace is None else trace
    w = trace.omega
    ch = vd.chain
    E = complex(cole_cole_modulus(p)(w))
    D = (vd.K_s + (E / p.E_inf) * vd.K_inf - w**2 * vd.M + 1j * w * vd.C).tocsr()
    ug = trace.base_at(vd.plane, np.array(ch.piers, float) * p.L).reshape(-1)
    u = np.zeros(ch.net.n, complex)
    u[ch.bases] = ug
    f = ch.free
    u[f] = spla.spsolve(D[f][:, f].tocsc(), -(D[f][:, ch.bases] @ ug))
    return u


# ------------------------------------------------------------------ result
#: what a column carries: no vehicle, a constant force -M g, the moving mass, the MSS
COLUMN_MODELS = (None, "force", "mass", "mss")


@dataclass
class Column:
    """One run of the batch: a vehicle model (one of :data:`COLUMN_MODELS`) and the
    seismic phase phi, rad (cos(omega t + phi) at the pier of x = 0)."""

    model: str | None
    phase: float
    seismic: bool = True         # False: no wave in this column (the vehicle alone)


@dataclass
class TimeDomainResult:
    """Histories of a batch of runs (SI units).

    ``t`` (s) every step; per column ``force`` (N, on the viaduct along the plane's
    transverse axis, 0 while the vehicle is off the viaduct), ``contact`` (m, the beam's
    transverse displacement under the vehicle), ``x`` (m, the vehicle's position, NaN
    off the viaduct), ``wheel`` (m, the displacement of the body in contact, NaN off
    the viaduct and for columns without a vehicle), and ``probe`` (m, the transverse
    displacement of the probed beam nodes, one row per step).
    """

    viaduct: FiniteViaduct
    trace: SeismicTrace
    columns: list[Column]
    dt: float
    t: NDArray
    t_enter: float
    x: NDArray
    force: NDArray
    contact: NDArray
    wheel: NDArray
    probe_span: int
    probe_nodes: NDArray
    probe: NDArray
    steps_per_sample: int

    def samples(self, span: int) -> tuple[NDArray, NDArray]:
        """Step indices and positions of the contact samples over span ``span``: the
        periodic method's sample points x = span L + c dt_elements L / n_beam."""
        p = self.viaduct.p
        n_s = p.n_beam // p.dt_elements
        k0 = int(round(self.t_enter / self.dt))
        idx = k0 + (span * n_s + np.arange(n_s)) * self.steps_per_sample
        if idx[-1] >= len(self.t):
            raise ValueError(f"span {span} is not crossed within the simulated time")
        return idx, self.x[idx]

    def complex_pair(self, values: NDArray, cos_col: int, sin_col: int) -> NDArray:
        """values[:, cos] + i values[:, sin]: the complex amplitude times e^{i omega t}
        recovered from a cosine and a sine run."""
        return values[..., cos_col] + 1j * values[..., sin_col]


# ------------------------------------------------------------------ solver
def simulate(p: Parameters, plane: str, n_spans: int, columns: list[Column],
             t_end: float, t_enter: float, t_ramp: float = 2.0,
             steps_per_sample: int = 4, absorbing_spans: int = 0,
             absorbing_rate: float = 10.0, probe_span: int | None = None,
             trace: SeismicTrace | None = None,
             viaduct: FiniteViaduct | None = None, contact: str = "bilateral",
             ends: str = "piers", kick: float = 0.0) -> TimeDomainResult:
    """Integrate the finite viaduct with the wave and the vehicles of ``columns``.

    Parameters
    ----------
    p : Parameters
        Inputs (alpha = 1; a finite contact spring k_c; v, the vehicle data, the wave).
    plane : {'in', 'out'}
    n_spans : int
        Spans of the finite viaduct.
    columns : list of Column
        The runs integrated together (one factorization).
    t_end : float
        Simulated time, s.
    t_enter : float
        Time at which the vehicle enters span 0 at x = 0, s (rounded to a step).
    t_ramp : float
        Duration of the smooth ramp of the seismic input, s.
    steps_per_sample : int
        Time steps per contact sample: dt = (dt_elements L / n_beam) / v / steps_per_sample.
    absorbing_spans, absorbing_rate
        Absorbing end zones (see :func:`finite_viaduct`).
    probe_span : int, optional
        Span whose beam nodes are recorded (default the middle span).
    trace : SeismicTrace, optional
        The wave (default that of ``p``).
    viaduct : FiniteViaduct, optional
        A prebuilt viaduct (same p, plane, n_spans).
    contact : {'bilateral', 'unilateral'}
        ``'bilateral'``: the contact spring also pulls (the linear model of the
        periodic method); ``'unilateral'``: it only pushes, the wheel leaves the beam
        when the spring would pull and lands when it would penetrate.
    ends : {'piers', 'abutments'}
        How the two end beams are held (see :func:`finite_viaduct`).
    kick : float
        An extra velocity (m/s) of every vehicle body at the entry, along the plane's
        transverse axis: with no wave (``Column(..., seismic=False)``) the vehicle then
        vibrates freely on the viaduct, which shows whether that motion decays (a
        stable crossing) or grows.
    """
    pl = get_plane(plane)
    for c in columns:
        if c.model not in COLUMN_MODELS:
            raise ValueError(f"Column model = {c.model!r} is not allowed; use one of "
                             f"{COLUMN_MODELS}")
    if contact not in ("bilateral", "unilateral"):
        raise ValueError(f"contact = {contact!r}; use 'bilateral' or 'unilateral'")
    with_vehicle = any(c.model in ("mass", "mss") for c in columns)
    if with_vehicle and not math.isfinite(p.k_c):
        raise ParameterError(
            "k_c = inf is outside the allowed range 0 < k_c < inf of the time-domain solver: "
            "rigid contact has no finite contact frequency; give a contact spring")
    if steps_per_sample < 1:
        raise ValueError(f"steps_per_sample = {steps_per_sample} must be an integer >= 1")
    dx = p.dt_elements * p.L / p.n_beam
    dt = dx / p.v / steps_per_sample
    w_c = contact_frequency(p) if with_vehicle else 0.0
    if with_vehicle and dt > 2 * math.pi / w_c / STEPS_PER_CONTACT_PERIOD:
        need = math.ceil(dx / p.v * w_c * STEPS_PER_CONTACT_PERIOD / (2 * math.pi))
        raise ValueError(
            f"dt = {dt:.3g} s is too large for the contact frequency {w_c / 2 / math.pi:.3g} Hz "
            f"(sqrt(k_c/M_w)): at least {STEPS_PER_CONTACT_PERIOD} steps per period are needed; "
            f"use steps_per_sample >= {need}")
    if t_ramp <= 0 or t_end <= 0:
        raise ValueError("t_ramp and t_end must be > 0 s")
    trace = seismic_trace(p) if trace is None else trace
    vd = viaduct or finite_viaduct(p, plane, n_spans, absorbing_spans, absorbing_rate, ends)
    ch = vd.chain
    n_all = ch.net.n
    free, bases = ch.free, ch.bases
    k_enter = int(round(t_enter / dt))
    t_enter = k_enter * dt
    n_steps = int(math.ceil(t_end / dt))
    t = np.arange(n_steps + 1) * dt

    # Zener internal variables, trapezoidal rule: xi1 = A xi0 + B (u0 + u1)
    A, B, cz = zener_trapezoid(p.beta, p.eta, dt)
    Kp = (vd.K_s + (1.0 - cz * B) * vd.K_inf).tocsr()
    c_m, c_d = 4.0 / dt**2, 2.0 / dt             # Newmark's factors on M and C
    S_all = (c_m * vd.M + c_d * vd.C + Kp).tocsr()
    S = S_all[free][:, free].tocsc()
    lu = spla.splu(S)
    M_ff, C_ff = vd.M[free][:, free].tocsr(), vd.C[free][:, free].tocsr()
    lu_M = None                       # M_ff factorised at the first joint crossed
    # the base motion's forces on the free dofs in one product: [M_fb  Kp_fb] [a_b; u_b]
    base_f = sp.hstack([vd.M[free][:, bases], Kp[free][:, bases]]).tocsr()
    Kinf_f = vd.K_inf[free].tocsr()
    damped = C_ff.nnz > 0
    pos = -np.ones(n_all, int)
    pos[free] = np.arange(len(free))

    # seismic base motion per column: Re(G_b e^{i(omega t + phi)}) ramped
    x_piers = np.array(ch.piers, float) * p.L
    G = trace.base_at(plane, x_piers).reshape(-1)             # (3 n_piers,), bases order
    phases = np.array([c.phase for c in columns])
    shaken = np.array([1.0 if c.seismic else 0.0 for c in columns])
    omega = trace.omega
    ncol = len(columns)

    def base_state(tt: float) -> tuple[NDArray, NDArray, NDArray]:
        r, dr, d2r = ramp(tt, t_ramp)
        e = G[:, None] * (shaken * np.exp(1j * (omega * tt + phases)))[None, :]
        g, dg, d2g = e.real, (1j * omega * e).real, (-omega**2 * e).real
        return r * g, dr * g + r * dg, d2r * g + 2 * dr * dg + r * d2g

    # u on every dof (the internal variables need the bases too); v, a on the free dofs
    u = np.zeros((n_all, ncol))
    xi = np.zeros_like(u)
    vf = np.zeros((len(free), ncol))
    af = np.zeros_like(vf)

    # vehicles: each condensed on its contact, kappa n n^T on the structure
    veh = [vehicle_dofs(p, c.model) if c.model in ("mass", "mss") else None
           for c in columns]
    kc = p.k_c
    state: dict[int, dict] = {}
    kappa = np.zeros(ncol)

    def condense(i: int, rate: float) -> None:
        """The vehicle's step matrices; inside an absorbing zone its bodies are damped
        like the structure there (rate times their mass), so that the vehicle's own
        entry transient dies in the zone too."""
        vh, st = veh[i], state[i]
        st["C"] = vh.C + rate * vh.M
        Dv = c_m * vh.M + c_d * st["C"] + vh.K
        st["Dfree"] = np.linalg.inv(Dv)                  # the vehicle off the beam
        Dv[0, 0] += kc
        st["Dinv"] = np.linalg.inv(Dv)                   # ... and on its contact spring
        kappa[i] = kc * (1.0 - kc * st["Dinv"][0, 0])

    for i, vh in enumerate(veh):
        if vh is not None:
            state[i] = dict(W=(-p.g * np.diag(vh.M) if (p.include_weight and plane == "in")
                               else np.zeros(vh.n)),
                            z=np.zeros(vh.n), zd=np.zeros(vh.n), zdd=np.zeros(vh.n))
            condense(i, 0.0)
    rate_now = 0.0
    active_cols = [i for i in range(ncol) if veh[i] is not None]
    force_cols = [i for i, c in enumerate(columns) if c.model == "force"]
    unilateral = contact == "unilateral"
    engaged = np.ones(ncol, bool)

    # probe: the transverse dof of every beam node of the probed span
    probe_span = n_spans // 2 if probe_span is None else int(probe_span)
    probe_nodes = np.arange(p.n_beam + 1)
    probe_idx = np.array([vd.beam_dof(probe_span, j, pl.transverse) for j in probe_nodes])
    probe = np.zeros((n_steps + 1, len(probe_nodes), ncol))
    force = np.zeros((n_steps + 1, ncol))
    contact_w = np.zeros((n_steps + 1, ncol))
    wheel = np.full((n_steps + 1, ncol), np.nan)
    xs = np.full(n_steps + 1, np.nan)

    def solve_step(rhs: NDArray, nf: NDArray, on_mask: NDArray) -> tuple[NDArray, dict]:
        """The structure's new displacement and each vehicle's new dofs, with the
        vehicles of ``on_mask`` on their contact springs and the others in flight."""
        radd = np.zeros(ncol)
        for i in active_cols:
            if on_mask[i]:
                radd[i] = kc * (state[i]["Dinv"][0] @ state[i]["q"])
        sol = lu.solve(np.column_stack([rhs + nf[:, None] * radd[None, :], nf]))
        Y, wv = sol[:, :ncol], sol[:, ncol]
        kap = np.where(on_mask, kappa, 0.0)
        uf1 = Y - (kap * (nf @ Y) / (1.0 + kap * (nf @ wv)))[None, :] * wv[:, None]
        nu = nf @ uf1
        z_new = {}
        for i in active_cols:
            st = state[i]
            if on_mask[i]:
                z_new[i] = st["Dinv"] @ st["q"] + kc * nu[i] * st["Dinv"][:, 0]
            else:
                z_new[i] = st["Dfree"] @ st["q"]
        return uf1, z_new

    u[bases] = base_state(0.0)[0]
    uf = u[free]
    on_prev = False
    for k in range(1, n_steps + 1):
        tk = t[k]
        ub1, _, ab1 = base_state(tk)
        hm, hc = newmark_history(uf, vf, af, dt)
        rhs = M_ff @ hm + cz * (Kinf_f @ (A * xi + B * u)) - base_f @ np.vstack([ab1, ub1])
        if damped:
            rhs += C_ff @ hc
        x = p.v * (tk - t_enter)
        on = k >= k_enter and 0.0 <= x < vd.length
        joint = on and vd.at_joint(x)
        if on and (active_cols or force_cols):
            # the step that ends on a joint ends on the span before (B); the contact
            # then moves to the next span's A at t_k^+ (the event below)
            dofs, wts, dwts = vd.contact_vector(x, "left" if joint else "right")
            nf = np.zeros(len(free))
            nf[pos[dofs]] = wts
            for i in force_cols:                        # a constant force -M g
                rhs[:, i] += nf * (-p.M * p.g)
                force[k, i] = -p.M * p.g
            if not on_prev:
                # entry: each body starts on the beam in static equilibrium, moving with it
                w0 = wts @ u[dofs]
                wd0 = wts @ vf[pos[dofs]] + p.v * (dwts @ u[dofs])   # d/dt w(x(t), t)
                engaged[:] = True
                for i in active_cols:
                    st = state[i]
                    Kt = veh[i].K.copy()
                    Kt[0, 0] += kc
                    zs = np.linalg.solve(Kt, st["W"])           # static offsets (weight)
                    st["z"] = w0[i] + zs
                    st["zd"] = np.full(veh[i].n, wd0[i] + kick)
                    st["zdd"] = np.zeros(veh[i].n)
            rate = vd.damping_rate(x)
            if rate != rate_now:
                for i in active_cols:
                    condense(i, rate)
                rate_now = rate
            for i in active_cols:
                st, vh = state[i], veh[i]
                zm, zc = newmark_history(st["z"], st["zd"], st["zdd"], dt)
                st["q"] = vh.M @ zm + st["C"] @ zc + st["W"]
            uf1, z_new = solve_step(rhs, nf, engaged)
            if unilateral:
                # a spring that would pull lets go; a wheel in flight that would
                # penetrate lands (the switch is resolved within the step)
                gap = np.array([z_new[i][0] - nf @ uf1[:, i] if i in z_new else 0.0
                                for i in range(ncol)])
                flip = np.array([(engaged[i] and gap[i] > 0) or
                                 (not engaged[i] and gap[i] < 0) if i in z_new else False
                                 for i in range(ncol)])
                if flip.any():
                    engaged = engaged ^ flip
                    uf1, z_new = solve_step(rhs, nf, engaged)
            nu = nf @ uf1
            for i in active_cols:
                st = state[i]
                z1 = z_new[i]
                zdd1, zd1 = newmark_update(z1, st["z"], st["zd"], st["zdd"], dt)
                st["z"], st["zd"], st["zdd"] = z1, zd1, zdd1
                force[k, i] = kc * (z1[0] - nu[i]) if engaged[i] else 0.0
                wheel[k, i] = z1[0]
            contact_w[k] = nu
            xs[k] = x
        else:
            uf1 = lu.solve(rhs)
        on_prev = on
        af1, vf1 = newmark_update(uf1, uf, vf, af, dt)
        if joint and (active_cols or force_cols):
            # Joint event.  Displacements and velocities are continuous as the contact
            # steps from B_{n-1} to A_n, but the contact force jumps with the path
            # (k_c times the joint step): the accelerations restart from equilibrium
            # with the new contact, M_ff da = f+ n+ - f- n-, M_w dz_w'' = -(f+ - f-),
            # so that Newmark's trapezoid never averages across the jump (which
            # would make it first order).
            d2, w2, _ = vd.contact_vector(x, "right")
            n2 = np.zeros(len(free))
            n2[pos[d2]] = w2
            nu2 = n2 @ uf1
            f_old, f_new = force[k].copy(), force[k].copy()
            for i in active_cols:
                if engaged[i]:
                    f_new[i] = kc * (state[i]["z"][0] - nu2[i])
                    force[k, i] = f_new[i]
                    state[i]["zdd"][0] -= (f_new[i] - f_old[i]) / veh[i].M[0, 0]
            contact_w[k] = nu2
            if lu_M is None:
                lu_M = spla.splu(M_ff.tocsc())
            af1 = af1 + lu_M.solve(n2[:, None] * f_new[None, :] - nf[:, None] * f_old[None, :])
        xi *= A
        xi += B * u
        u[free], u[bases] = uf1, ub1
        xi += B * u
        uf, vf, af = uf1, vf1, af1
        probe[k] = u[probe_idx]
    return TimeDomainResult(viaduct=vd, trace=trace, columns=list(columns), dt=dt, t=t,
                            t_enter=t_enter, x=xs, force=force, contact=contact_w, wheel=wheel,
                            probe_span=probe_span, probe_nodes=probe_nodes, probe=probe,
                            steps_per_sample=steps_per_sample)


# ------------------------------------------------------------------ the end-to-end check
#: the material, suspension damper and contact of the check: a Zener solid whose loss
#: peaks near 1 Hz (so that the ramp's transients die within seconds), the MSS damper
#: eta_v = 3e6 N s/m that gives its body mode the largest damping this series
#: suspension allows (zeta = 0.21 at 1.5 Hz; the paper's 1e5 gives zeta = 0.01 and a
#: transient that lasts ~100 spans), and chapter 7's converged contact spring
CHECK_DEFAULTS: dict[str, float] = {"alpha": 1.0, "beta": 0.5, "eta": 0.1,
                                    "eta_v": 3.0e6, "k_c": 3.0e8}


def _agreement(td: dict, periodic: dict, spans: list[int], factor: complex) -> dict:
    """Per model and span: largest and mean |td - periodic| over the samples relative to
    the largest periodic value, for force and contact; and the change of the force from
    the previous compared span through the quasi-periodic factor, per span crossed."""
    rows: dict = {}
    for m in td:
        rows[m] = []
        for n, s in enumerate(spans):
            row: dict = {"span": s}
            for q in ("force", "contact"):
                ref = periodic[m][q][n]
                d = np.abs(td[m][q][n] - ref) / np.abs(ref).max()
                row[f"{q}_max"], row[f"{q}_mean"] = float(d.max()), float(d.mean())
            if n == 0:
                row["transient"] = math.nan
            else:
                gap = s - spans[n - 1]
                f1, f0 = td[m]["force"][n], td[m]["force"][n - 1]
                row["transient"] = float(np.abs(f1 - f0 * factor**gap).max()
                                         / np.abs(f1).max() / gap)
            rows[m].append(row)
    return rows


@dataclass
class Comparison:
    """Time domain against the periodic method under both vehicles, one plane (SI units).

    ``x`` are the 60 sample positions of a span (m, from its pier); per model
    ``td[model][q]`` and ``periodic[model][q]`` hold, for q = 'force' (N) and
    'contact' (m), one row of complex amplitudes per compared span (the periodic
    rows moved to that span by the quasi-periodic factor e^{i psi' m T}); ``rows``
    the agreement per span (largest and mean difference relative
    to the largest periodic value, and the change from the previous compared span
    through the same factor, per span crossed: the decay of the entry transient).
    """

    plane: str
    n_spans: int
    spans: list[int]
    dt: float
    x: NDArray
    factor: complex
    td: dict
    periodic: dict
    rows: dict
    seconds: dict

    def agreement(self, model: str, quantity: str) -> tuple[float, float]:
        """(largest, mean) relative difference over the samples of the last span."""
        r = self.rows[model][-1]
        return r[f"{quantity}_max"], r[f"{quantity}_mean"]

    def extrapolated(self, fine: "Comparison", order: int = 2) -> "Comparison":
        """Richardson's extrapolation of the time domain to dt -> 0 from this run and a
        run with half the step (the scheme's error ~ dt^order):
        td_0 = (2^order td_fine - td) / (2^order - 1); the periodic side is unchanged."""
        if not np.isclose(fine.dt * 2, self.dt) or fine.spans != self.spans:
            raise ValueError("the fine run must have half the time step and the same spans")
        r = 2.0**order
        td = {m: {q: (r * fine.td[m][q] - self.td[m][q]) / (r - 1) for q in self.td[m]}
              for m in self.td}
        return Comparison(plane=self.plane, n_spans=self.n_spans, spans=self.spans,
                          dt=0.0, x=self.x, factor=self.factor, td=td,
                          periodic=self.periodic,
                          rows=_agreement(td, self.periodic, self.spans, self.factor),
                          seconds={k: self.seconds[k] + fine.seconds[k]
                                   for k in self.seconds})

    def as_dict(self) -> dict:
        """JSON-friendly: the agreement rows (the first span's transient, which has no
        span before it, as None), the last span's samples as [re, im]."""
        from ..files.jsonio import complex_pairs

        last = {m: {q: {"time_domain": complex_pairs(self.td[m][q][-1]),
                        "periodic": complex_pairs(self.periodic[m][q][-1])}
                    for q in ("force", "contact")} for m in self.td}
        rows = {m: [{k: (None if isinstance(v, float) and math.isnan(v) else v)
                     for k, v in row.items()} for row in r] for m, r in self.rows.items()}
        return {"plane": self.plane, "n_spans": self.n_spans, "spans": self.spans,
                "dt": self.dt, "x": self.x.tolist(), "agreement": rows,
                "last_span": last, "seconds": self.seconds}


def vehicle_models(columns: list[Column]) -> tuple[str, ...]:
    """The vehicle models of a batch, each once, in column order."""
    return tuple(dict.fromkeys(c.model for c in columns if c.model in ("mass", "mss")))


def coupled_columns(models: tuple[str, ...] = ("mass", "mss")) -> list[Column]:
    """A cosine and a sine run of each vehicle model (columns 2 i and 2 i + 1)."""
    return [Column(m, ph) for m in models for ph in (0.0, -math.pi / 2)]


def check_window(n_spans: int, absorbing_spans: int, spans: list[int] | None) -> list[int]:
    """The compared spans (default every undamped span but the first and last), checked
    to lie between the absorbing zones."""
    lo, hi = absorbing_spans, n_spans - absorbing_spans        # undamped spans lo..hi-1
    spans = list(range(lo + 1, hi - 1)) if spans is None else sorted(int(s) for s in spans)
    if not spans or min(spans) < lo or max(spans) >= hi:
        raise ValueError(
            f"spans = {spans} is outside the comparison window {lo} .. {hi - 1} (the spans "
            f"between the absorbing zones of {n_spans} spans): use more spans")
    return spans


def periodic_counterpart(r: TimeDomainResult, plane: str, **options):
    """The periodic method for the same crossing: the vehicle at xi0 = -v t_enter, so that
    it passes the pier of x = 0 when the time domain's vehicle enters span 0
    (:func:`~pviaduct_lite.periodic.coupling.vehicle_response` with ``options``)."""
    from ..periodic.coupling import vehicle_response

    p = r.viaduct.p
    models = vehicle_models(r.columns)
    return vehicle_response(p.replace(xi0=-p.v * r.t_enter), plane, models=models,
                            trace=r.trace, **options)


def compare(r: TimeDomainResult, per, spans: list[int],
            seconds: dict | None = None) -> Comparison:
    """The time-domain run ``r`` of :func:`coupled_columns` against the periodic result
    ``per`` (:func:`periodic_counterpart`) at the samples of ``spans``."""
    p = r.viaduct.p
    factor = complex(np.exp(1j * per.psi_dot * p.L / p.v))
    models = vehicle_models(r.columns)       # columns 2 i, 2 i + 1 (coupled_columns)
    td, pr = {}, {}
    idx = np.array([r.samples(s)[0] for s in spans])              # (spans, samples)
    for i, m in enumerate(models):
        td[m], pr[m] = {}, {}
        for q, ref in (("force", per.models[m].force),
                       ("contact", per.models[m].displacement)):
            td[m][q] = r.complex_pair(getattr(r, q)[idx], 2 * i, 2 * i + 1)
            pr[m][q] = np.array([ref * factor**s for s in spans])
    return Comparison(plane=r.viaduct.plane, n_spans=r.viaduct.n_spans, spans=list(spans),
                      dt=r.dt, x=per.x, factor=factor, td=td, periodic=pr,
                      rows=_agreement(td, pr, list(spans), factor),
                      seconds=dict(seconds or {}))


def periodic_counterparts(r: TimeDomainResult, plane: str, variants: dict[str, dict],
                          eps: float = 0.05) -> dict:
    """The periodic counterpart of ``r`` in several variants sharing one set of
    unit-load responses (they depend on neither the contact spring, nor the vehicle,
    nor the path rule, nor N below the largest).

    ``variants`` maps a label to keyword changes: ``path`` ('integral', default, or
    'samples'), ``n_harmonics`` (N), ``k_c`` (N/m); each is
    :func:`~pviaduct_lite.periodic.coupling.vehicle_response` with the window ``eps`` (1/s) for
    the crossing of ``r`` (the vehicle at xi0 = -v t_enter).  Returns label ->
    PlaneResult.
    """
    from ..periodic.cell import build_cell
    from ..periodic.coupling import vehicle_response
    from ..periodic.frequency_integral import contact_response
    from ..periodic.receptance import MovingLoadCell
    from ..periodic.sampling import harmonics_for, sampling

    allowed = {"path", "n_harmonics", "k_c"}
    for label, v in variants.items():
        if set(v) - allowed:
            raise ValueError(f"variant {label!r}: {sorted(set(v) - allowed)} are not "
                             f"allowed; use {sorted(allowed)}")
    p0 = r.viaduct.p
    p = p0.replace(xi0=-p0.v * r.t_enter)
    n_max = max(v.get("n_harmonics", p.n_harmonics) for v in variants.values())
    big = p.replace(n_harmonics=n_max)
    cell = build_cell(p, plane)
    j = harmonics_for(n_max, sampling(big).samples_per_span)
    contact = contact_response(big, plane, j, r.trace.psi_dot, eps=eps,
                               cell_solver=MovingLoadCell(cell, stride=p.dt_elements,
                                                          with_end=True))
    models = vehicle_models(r.columns)
    out = {}
    for label, v in variants.items():
        pv = p.replace(**{k: v[k] for k in ("n_harmonics", "k_c") if k in v})
        out[label] = vehicle_response(pv, plane, models=models, eps=eps, contact=contact,
                                      cell=cell, trace=r.trace,
                                      path=v.get("path", "integral"))
    return out


def compare_with_periodic(p: Parameters, plane: str, n_spans: int = 15,
                          spans: list[int] | None = None, steps_per_sample: int = 4,
                          t_enter: float = 2.0, t_ramp: float = 2.0,
                          absorbing_spans: int = 0, absorbing_rate: float = 10.0,
                          periodic: dict | None = None,
                          models: tuple[str, ...] = ("mass", "mss")) -> Comparison:
    """Both vehicles crossing the finite viaduct under the wave, against the periodic method.

    A cosine and a sine run of each vehicle give the complex force and displacement
    under it at the periodic method's samples of every span crossed; span m is
    compared with the periodic result times the quasi-periodic factor e^{i psi' m T}.

    Parameters
    ----------
    p : Parameters
        Inputs (alpha = 1, finite k_c); ``include_weight`` adds the weight to both.
    plane : {'in', 'out'}
    n_spans : int
        Spans of the finite viaduct.
    spans : list of int, optional
        Spans compared (:func:`check_window`).
    steps_per_sample, t_enter, t_ramp, absorbing_spans, absorbing_rate
        Time-domain settings (:func:`simulate`).
    periodic : dict, optional
        Keyword arguments of :func:`~pviaduct_lite.periodic.coupling.vehicle_response`
        (default the chapter-5 window eps = 0.05/s and the integrated path).
    models : tuple of {'mass', 'mss'}
    """
    import time

    spans = check_window(n_spans, absorbing_spans, spans)
    t_end = t_enter + (max(spans) + 1) * p.L / p.v + 0.01
    t0 = time.perf_counter()
    r = simulate(p, plane, n_spans, coupled_columns(models), t_end=t_end, t_enter=t_enter,
                 t_ramp=t_ramp, steps_per_sample=steps_per_sample,
                 absorbing_spans=absorbing_spans, absorbing_rate=absorbing_rate)
    t1 = time.perf_counter()
    per = periodic_counterpart(r, plane, **{"eps": 0.05, "path": "integral",
                                            **(periodic or {})})
    t2 = time.perf_counter()
    return compare(r, per, spans, {"time_domain": t1 - t0, "periodic": t2 - t1})
