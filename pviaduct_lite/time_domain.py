"""The whole coupled problem in the time domain: a finite viaduct integrated step by step.

An independent check of the periodic (Floquet/Fourier) route that shares with it only
the element matrices and the spring table:

* **Structure.**  ``n_spans`` spans on ``n_spans + 1`` piers, every node numbered
  globally and every spring of Table 2 between its own two nodes
  (:func:`~pviaduct_lite.references.brute_force.assemble_spans`); the two free beam
  ends carry only their bearing springs, as in chapter 4's finite viaducts.  Real
  matrices; the ends may absorb (mass-proportional damping growing quadratically
  over the first and last ``absorbing_spans`` spans) so that waves leaving the middle
  do not come back.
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
  factorization of the structure (no refactorization as the vehicle moves).
* **Time integration.**  Newmark's average-acceleration rule (Newmark 1959; beta_N =
  1/4, gamma_N = 1/2: unconditionally stable, second order, no numerical damping) for
  the structure and the vehicle, the trapezoidal rule for the internal variables.

Several *columns* run at once through the same factorization: each has its own
vehicle model (or none) and its own seismic phase phi; a cosine (phi = 0) and a sine
(phi = -pi/2) run give the real and imaginary parts of the complex amplitude the
periodic method computes for e^{i omega t}.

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

from . import elements
from .parameters import ParameterError, Parameters
from .planes import get_plane
from .rayleigh import SeismicTrace, seismic_trace
from .references.brute_force import SpanChain, assemble_spans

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

    @property
    def length(self) -> float:
        """n_spans L, m: the vehicle runs on 0 <= x < length."""
        return self.n_spans * self.p.L

    def beam_dof(self, span: int, node: int, dof: str) -> int:
        """Global index of ``dof`` at beam node ``node`` of span ``span``."""
        return self.chain.net.beam(span, node) + get_plane(self.plane).index(dof)

    def contact_vector(self, x: float) -> tuple[NDArray, NDArray, NDArray]:
        """The four dofs and Hermite weights of the transverse beam displacement at x (m):
        w(x) = weights . u[dofs] (the same weights give the consistent nodal forces), and
        the weights of its slope dw/dx.  A point within 1e-9 of an element length of a
        node belongs to the element that starts there (a joint is the next span's A)."""
        p, pl = self.p, get_plane(self.plane)
        h = p.L / p.n_beam
        i = int(np.floor(x / h + 1e-9))                 # element counted from x = 0
        if not 0 <= i < self.n_spans * p.n_beam:
            raise ValueError(f"x = {x} m is not on the viaduct (0 <= x < {self.length} m)")
        span, e = divmod(i, p.n_beam)
        N, dN, _ = elements.hermite(np.array([max(x - i * h, 0.0)]), h, pl.beam.sign)
        b0, b1 = self.chain.net.beam(span, e), self.chain.net.beam(span, e + 1)
        iw, ip = pl.index(pl.beam.w), pl.index(pl.beam.phi)
        return np.array([b0 + iw, b0 + ip, b1 + iw, b1 + ip]), N[0], dN[0]


def finite_viaduct(p: Parameters, plane: str, n_spans: int, absorbing_spans: int = 0,
                   absorbing_rate: float = 2.0) -> FiniteViaduct:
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
    """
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
    ch = assemble_spans(p, plane, n_spans, ring=False, E=p.E_inf, extra_pier=True)
    C = sp.csr_matrix(ch.M.shape)
    if absorbing_spans:
        # the damping rate of every node from its x: beams by their node, piers by theirs
        rate = np.zeros(ch.net.n)
        zone = absorbing_spans * p.L
        total = n_spans * p.L
        h = p.L / p.n_beam

        def c_of(x: float) -> float:
            d = max(zone - x, x - (total - zone), 0.0)
            return absorbing_rate * (d / zone) ** 2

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
                         K_s=ch.K_s, M=ch.M, C=C, absorbing_spans=absorbing_spans)


# ------------------------------------------------------------------ result
@dataclass
class Column:
    """One run of the batch: a vehicle model (or None) and the seismic phase phi, rad."""

    model: str | None
    phase: float


@dataclass
class TimeDomainResult:
    """Histories of a batch of runs (SI units).

    ``t`` (s) every step; per column ``force`` (N, on the viaduct along the plane's
    transverse axis, 0 while the vehicle is off the viaduct), ``contact`` (m, the beam's
    transverse displacement under the vehicle), ``x`` (m, the vehicle's position, NaN
    off the viaduct), and ``probe`` (m, the transverse displacement of the probed beam
    nodes, one row per step).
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
             absorbing_rate: float = 2.0, probe_span: int | None = None,
             trace: SeismicTrace | None = None,
             viaduct: FiniteViaduct | None = None) -> TimeDomainResult:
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
    """
    pl = get_plane(plane)
    with_vehicle = any(c.model for c in columns)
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
    vd = viaduct or finite_viaduct(p, plane, n_spans, absorbing_spans, absorbing_rate)
    ch = vd.chain
    n_all = ch.net.n
    free, bases = ch.free, ch.bases
    k_enter = int(round(t_enter / dt))
    t_enter = k_enter * dt
    n_steps = int(math.ceil(t_end / dt))
    t = np.arange(n_steps + 1) * dt

    # Zener internal variables, trapezoidal rule: xi1 = A xi0 + B (u0 + u1)
    cz = 1.0 - p.beta
    A = (2 * p.eta - dt) / (2 * p.eta + dt)
    B = dt / (2 * p.eta + dt)
    Kp = (vd.K_s + (1.0 - cz * B) * vd.K_inf).tocsr()
    c_m, c_d = 4.0 / dt**2, 2.0 / dt             # Newmark's factors on M and C
    S_all = (c_m * vd.M + c_d * vd.C + Kp).tocsr()
    S = S_all[free][:, free].tocsc()
    lu = spla.splu(S)
    M_ff, C_ff = vd.M[free][:, free].tocsr(), vd.C[free][:, free].tocsr()
    M_fb, Kp_fb = vd.M[free][:, bases].tocsr(), Kp[free][:, bases].tocsr()
    Kinf_f = vd.K_inf[free].tocsr()
    pos = -np.ones(n_all, int)
    pos[free] = np.arange(len(free))

    # seismic base motion per column: Re(G_b e^{i(omega t + phi)}) ramped
    x_piers = np.array(ch.piers, float) * p.L
    G = trace.base_at(plane, x_piers).reshape(-1)             # (3 n_piers,), bases order
    phases = np.array([c.phase for c in columns])
    omega = trace.omega
    ncol = len(columns)

    def base_state(tt: float) -> tuple[NDArray, NDArray, NDArray]:
        r, dr, d2r = ramp(tt, t_ramp)
        e = G[:, None] * np.exp(1j * (omega * tt + phases))[None, :]
        g, dg, d2g = e.real, (1j * omega * e).real, (-omega**2 * e).real
        return r * g, dr * g + r * dg, d2r * g + 2 * dr * dg + r * d2g

    u = np.zeros((n_all, ncol)); v = np.zeros_like(u); a = np.zeros_like(u); xi = np.zeros_like(u)

    # vehicles
    veh = [vehicle_dofs(p, c.model) if c.model else None for c in columns]
    kc = p.k_c
    Wg = {}
    kappa = np.zeros(ncol)          # the vehicle condensed on the contact: kappa n n^T
    for i, vh in enumerate(veh):
        if vh is not None:
            Dv = c_m * vh.M + c_d * vh.C + vh.K
            Dv[0, 0] += kc
            Dinv = np.linalg.inv(Dv)
            kappa[i] = kc * (1.0 - kc * Dinv[0, 0])
            Wg[i] = dict(Dinv=Dinv,
                         W=(-p.g * np.diag(vh.M) if (p.include_weight and plane == "in")
                            else np.zeros(vh.n)),
                         z=np.zeros(vh.n), zd=np.zeros(vh.n), zdd=np.zeros(vh.n))
    active_cols = [i for i in range(ncol) if veh[i] is not None]

    # probe: the transverse dof of every beam node of the probed span
    probe_span = n_spans // 2 if probe_span is None else int(probe_span)
    probe_nodes = np.arange(p.n_beam + 1)
    probe_idx = np.array([vd.beam_dof(probe_span, j, pl.transverse) for j in probe_nodes])
    probe = np.zeros((n_steps + 1, len(probe_nodes), ncol))
    force = np.zeros((n_steps + 1, ncol))
    contact = np.zeros((n_steps + 1, ncol))
    xs = np.full(n_steps + 1, np.nan)

    ub, vb, ab = base_state(0.0)
    u[bases], v[bases], a[bases] = ub, vb, ab
    on_prev = False
    for k in range(1, n_steps + 1):
        tk = t[k]
        ub1, vb1, ab1 = base_state(tk)
        uf0, vf0, af0 = u[free], v[free], a[free]
        hm, hc = newmark_history(uf0, vf0, af0, dt)
        rhs = (M_ff @ hm + C_ff @ hc + cz * (Kinf_f @ (A * xi + B * u))
               - M_fb @ ab1 - Kp_fb @ ub1)
        x = p.v * (tk - t_enter)
        on = k >= k_enter and 0.0 <= x < vd.length
        if on and active_cols:
            dofs, wts, dwts = vd.contact_vector(x)
            nf = np.zeros(len(free))
            nf[pos[dofs]] = wts
            if not on_prev:
                # entry: each body starts on the beam in static equilibrium, moving with it
                w0 = wts @ u[dofs]
                wd0 = wts @ v[dofs] + p.v * (dwts @ u[dofs])     # d/dt w(x(t), t)
                for i in active_cols:
                    st = Wg[i]
                    Kt = veh[i].K.copy()
                    Kt[0, 0] += kc
                    zs = np.linalg.solve(Kt, st["W"])           # static offsets (weight)
                    st["z"] = w0[i] + zs
                    st["zd"] = np.full(veh[i].n, wd0[i])
                    st["zdd"] = np.zeros(veh[i].n)
            radd = np.zeros(ncol)
            for i in active_cols:
                st, vh = Wg[i], veh[i]
                zm, zc = newmark_history(st["z"], st["zd"], st["zdd"], dt)
                st["q"] = vh.M @ zm + vh.C @ zc + st["W"]
                radd[i] = kc * (st["Dinv"][0] @ st["q"])
            sol = lu.solve(np.column_stack([rhs + nf[:, None] * radd[None, :], nf]))
            Y, wv = sol[:, :ncol], sol[:, ncol]
            nY = nf @ Y
            uf1 = Y - (kappa * nY / (1.0 + kappa * (nf @ wv)))[None, :] * wv[:, None]
            nu = nf @ uf1
            for i in active_cols:
                st, vh = Wg[i], veh[i]
                z1 = st["Dinv"] @ st["q"] + kc * nu[i] * st["Dinv"][:, 0]
                zdd1, zd1 = newmark_update(z1, st["z"], st["zd"], st["zdd"], dt)
                st["z"], st["zd"], st["zdd"] = z1, zd1, zdd1
                force[k, i] = kc * (z1[0] - nu[i])
            contact[k] = nu
            xs[k] = x
        else:
            uf1 = lu.solve(rhs)
        on_prev = on
        af1, vf1 = newmark_update(uf1, uf0, vf0, af0, dt)
        u_new = u.copy()
        u_new[free], u_new[bases] = uf1, ub1
        xi = A * xi + B * (u + u_new)
        u = u_new
        v[free], v[bases] = vf1, vb1
        a[free], a[bases] = af1, ab1
        probe[k] = u[probe_idx]
    return TimeDomainResult(viaduct=vd, trace=trace, columns=list(columns), dt=dt, t=t,
                            t_enter=t_enter, x=xs, force=force, contact=contact,
                            probe_span=probe_span, probe_nodes=probe_nodes, probe=probe,
                            steps_per_sample=steps_per_sample)


# ------------------------------------------------------------------ the end-to-end check
#: the material and contact of the check: a Zener solid whose loss peaks near 2 Hz (so
#: that the ramp's transients die within seconds) and a stiff linear contact spring
CHECK_DEFAULTS: dict[str, float] = {"alpha": 1.0, "beta": 0.5, "eta": 0.1, "k_c": 1.0e9}


def compare_with_periodic(p: Parameters, plane: str, n_spans: int = 25,
                          spans: list[int] | None = None, steps_per_sample: int = 4,
                          t_enter: float = 4.0, t_ramp: float = 2.0, eps: float = 0.05,
                          path: str = "samples", absorbing_spans: int = 0) -> dict:
    """Both vehicles crossing the finite viaduct under the wave, against the periodic method.

    A cosine and a sine run of each vehicle give the complex force and displacement
    under it at the periodic method's 60 samples of every span crossed; span m is
    compared with the periodic result times the quasi-periodic factor e^{i psi' m T}
    (the periodic run starts the vehicle at xi0 = -v t_enter, as the time domain does).
    Returns per model and span the largest and mean difference relative to the
    largest periodic value, and the change from the previous span through the same
    factor (the decay of the entry transient); SI units.
    """
    from .coupling import vehicle_response

    cols = [Column(m, ph) for m in ("mass", "mss") for ph in (0.0, -math.pi / 2)]
    spans = list(range(1, n_spans - 1)) if spans is None else list(spans)
    if not spans or min(spans) < 0 or max(spans) >= n_spans:
        raise ValueError(f"spans = {spans} must lie in 0 .. n_spans - 1 = {n_spans - 1}")
    t_end = t_enter + (max(spans) + 1) * p.L / p.v + 0.01
    r = simulate(p, plane, n_spans, cols, t_end=t_end, t_enter=t_enter, t_ramp=t_ramp,
                 steps_per_sample=steps_per_sample, absorbing_spans=absorbing_spans)
    per = vehicle_response(p.replace(xi0=-p.v * r.t_enter), plane, eps=eps, path=path)
    factor = np.exp(1j * per.psi_dot * p.L / p.v)
    out: dict = {"plane": plane, "n_spans": n_spans, "dt": r.dt, "t_enter": r.t_enter,
                 "x": per.x.tolist(), "models": {}}
    for i, m in enumerate(("mass", "mss")):
        rows, prev = [], None
        for s in spans:
            idx, _ = r.samples(s)
            got = {q: r.complex_pair(getattr(r, q)[idx], 2 * i, 2 * i + 1)
                   for q in ("force", "contact")}
            ref = {"force": per.models[m].force * factor**s,
                   "contact": per.models[m].displacement * factor**s}
            row = {"span": s}
            for q in ("force", "contact"):
                d = np.abs(got[q] - ref[q]) / np.abs(ref[q]).max()
                row[f"{q}_max"], row[f"{q}_mean"] = float(d.max()), float(d.mean())
            row["transient"] = (float(np.abs(got["force"] - prev * factor).max()
                                      / np.abs(got["force"]).max()) if prev is not None
                                else math.nan)
            prev = got["force"]
            rows.append(row)
        out["models"][m] = rows
    return out
