"""The time step of the structure: Newmark's rule with the Zener solid's internal variables.

* **Time integration.**  Newmark's average-acceleration rule (Newmark 1959; beta_N =
  1/4, gamma_N = 1/2: unconditionally stable, second order, no numerical damping) for
  the structure and the vehicle (:func:`newmark_update`, :func:`newmark_history`).
* **Material.**  The Zener solid, Cole-Cole with alpha = 1,
  E(omega) = E_inf [1 - (1 - beta)/(1 + i omega eta)], is exact in the time domain with
  one internal variable per dof: the element forces are K_inf (u - (1 - beta) xi) with
  eta xi' + xi = u, so that xi = u/(1 + i omega eta) in a harmonic state; the
  trapezoidal rule integrates xi (:func:`zener_trapezoid`).  The springs are lossless,
  as in the periodic model.
* **Seismic input.**  Multi-support excitation: the base of pier n follows the real
  part of the Rayleigh-wave base motion of chapter 4, U e^{i(omega_s t - k_s n L + phi)},
  ramped in over ``t_ramp`` by the quintic smoothstep (continuous acceleration):
  :func:`ramp`, :class:`BaseMotion`.
* **The step.**  :class:`NewmarkZener` holds the state of the free dofs for every
  column, the effective matrix S = c_m M + c_d C + K' factorized once
  (:mod:`.solvers`) and one sparse operator that forms the known part of the step's
  load from the old state in one product; the vehicles (:mod:`.vehicle`,
  :mod:`~pviaduct_lite.time_domain.contact`) add their rank-one terms around its solve.

The module holds what makes the scheme second order and nothing of the vehicles, so
that a new excitation (a recorded earthquake) or a stability study of the scheme
touches this file alone.

SI units (m, s, kg, N, rad).  References: N. M. Newmark, "A method of computation for
structural dynamics", J. Eng. Mech. Div. ASCE 85 (1959) 67-94; T. J. R. Hughes, *The
Finite Element Method*, Dover 2000, ch. 9 (Newmark family, stability).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..model.parameters import Parameters
from ..periodic.rayleigh import SeismicTrace
from .solvers import factorize
from .viaduct import FiniteViaduct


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
    :func:`newmark_update`: a base-excited oscillator by the scheme of
    :func:`~pviaduct_lite.time_domain.driver.simulate`, for checks against its closed
    form.  Returns u at t = 0, dt, ..., n dt."""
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
    update as :class:`NewmarkZener` applies to every elastic dof."""
    A, B, c = zener_trapezoid(p.beta, p.eta, dt)
    xi = np.zeros_like(u, dtype=float)
    for k in range(1, len(u)):
        xi[k] = A * xi[k - 1] + B * (u[k - 1] + u[k])
    return u - c * xi


# ------------------------------------------------------------------ seismic input
def ramp(t: NDArray | float, t_ramp: float) -> tuple[NDArray, NDArray, NDArray]:
    """Quintic smoothstep r(t) = 10 s^3 - 15 s^4 + 6 s^5, s = t / t_ramp in [0, 1], and
    its first two time derivatives (r, r', r'' vanish at both ends but r = 1 after)."""
    s = np.clip(np.asarray(t, float) / t_ramp, 0.0, 1.0)
    r = s**3 * (10 - 15 * s + 6 * s**2)
    dr = 30 * s**2 * (1 - s) ** 2 / t_ramp
    d2r = 60 * s * (1 - s) * (1 - 2 * s) / t_ramp**2
    return r, dr, d2r


class BaseMotion:
    """The pier bases of every column: Re(G e^{i(omega t + phi)}) times :func:`ramp`.

    ``G`` are the base amplitudes of the trace at the piers (3 per pier, the bases'
    order), ``phases`` phi (rad) and ``shaken`` (1 or 0) one per column, ``t`` the
    step times (s); :meth:`at` gives the bases of a step, computed for
    :data:`CHUNK` steps at a time.
    """

    #: steps computed together
    CHUNK = 128

    def __init__(self, trace: SeismicTrace, plane: str, x_piers: NDArray,
                 phases: NDArray, shaken: NDArray, t_ramp: float, t: NDArray) -> None:
        self.G = trace.base_at(plane, x_piers).reshape(-1)[None, :, None]
        self.omega, self.t_ramp = trace.omega, t_ramp
        self._r = np.stack(ramp(t, t_ramp), axis=-1)
        self._e = np.asarray(shaken, float) * np.exp(
            1j * (trace.omega * np.asarray(t)[:, None] + np.asarray(phases, float)))
        self.select(None)

    def select(self, columns: NDArray | None) -> None:
        """Give the bases of these columns only (None: all)."""
        self._cols = slice(None) if columns is None else np.asarray(columns)
        self._chunk = -1

    def at(self, k: int) -> tuple[NDArray, NDArray]:
        """Displacement and acceleration of the bases at step k, shape (3 n_piers,
        columns)."""
        c, i = divmod(k, self.CHUNK)
        if c != self._chunk:
            ks = slice(c * self.CHUNK, (c + 1) * self.CHUNK)
            r, dr, d2r = (x[:, None, None] for x in self._r[ks].T)
            w = self.omega
            e = self.G * self._e[ks][:, self._cols][:, None, :]
            g, dg = e.real, -w * e.imag
            self._ub, self._ab = r * g, d2r * g + 2 * dr * dg + r * (-w**2 * g)
            self._chunk = c
        return self._ub[i], self._ab[i]


# ------------------------------------------------------------------ the step
def c_ordered(X: NDArray, out: NDArray) -> NDArray:
    """X (any layout, the shape of ``out``) copied into the C-ordered ``out``, column by
    column (faster than numpy's transposing copy for a few columns)."""
    if X.ndim == 1 or X.flags.c_contiguous:
        out[...] = X.reshape(out.shape)
    else:
        for j in range(out.shape[1]):
            out[:, j] = X[:, j]
    return out


def _sum_in_order(A: sp.csr_matrix, key: NDArray) -> None:
    """Store each row's entries of A in the order of key[column] (in place): a product
    A @ x then sums every row in that order."""
    r = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    o = np.lexsort((key[A.indices], r))
    A.indices, A.data = A.indices[o], A.data[o]
    A.has_sorted_indices = bool(np.all(np.diff(key) > 0))


class NewmarkZener:
    """The finite viaduct's free dofs stepped by Newmark's rule with Zener variables.

    Every column (run of the batch) is one column of the state arrays, on the free
    dofs in the solver's numbering (``free``: the band numbering for
    ``solver='banded'``, the assembly's for ``'splu'``): ``u``, ``a`` and
    g = 4/dt v + a (v = (g - a) dt/4 is not kept), and the bases' ``ub``.  A step is
    :meth:`load`, a solve of S d = r + (the vehicles' forces) with :meth:`solve` and
    :meth:`advance` to u_1 = u_0 + dt^2/4 g_0 + d.

    The step is Newmark's S u_1 = M (4/dt^2 u_0 + g_0) + C (2/dt u_0 + v_0) +
    c K_inf e_0 - (base terms), S = c_m M + c_d C + K' (c_m = 4/dt^2, c_d = 2/dt),
    written for the correction d to the predictor u_0 + g_0/c_m: with
    M = (S - c_d C - K')/c_m,

        S d = K_inf,f (c e_0 - s (u_0 + g_0/c_m)) - K_s (u_0 + g_0/c_m)
              - dt/4 C (g_0 + a_0) - (base terms),

    the same equation in exact arithmetic.  Two things follow: the load needs no
    product with the mass matrix (half the work of forming it), and the solve's
    relative round-off (~1e-12 here) falls on the small d rather than on u, while the
    residual of K' takes back what a previous step left out of equilibrium (in the
    form for u_1 the histories drift with the round-off of the factorization, ~1e-9
    of their largest value over a crossing; here ~1e-10).  The internal variables
    enter only as e = A xi + B u, the part of the new Zener force
    c K_inf (A xi_0 + B (u_0 + u_1)) known before the step (xi_1 = e_0 + B u_1, so
    e_1 = A e_0 + (1 + A) B u_1), and on the free dofs only as q = c e - s u
    (K' = K_s + s K_inf).
    """

    def __init__(self, vd: FiniteViaduct, dt: float, ncol: int,
                 solver: str = "banded") -> None:
        p, ch = vd.p, vd.chain
        self.dt, self.ncol = dt, ncol
        self.A, self.B, self.cz = zener_trapezoid(p.beta, p.eta, dt)
        self.s = 1.0 - self.cz * self.B
        self.free = vd.band_order() if solver == "banded" else ch.free
        order = np.concatenate([self.free, ch.bases])          # state rows: free, bases
        nf, nb, n = len(self.free), len(ch.bases), ch.net.n
        self.n_free = nf
        self.row = np.full(n, -1)
        self.row[order] = np.arange(n)
        pick = sp.csr_matrix((np.ones(n), (np.arange(n), order)), shape=(n, n))
        M, C, K_inf, K_s = ((pick @ X @ pick.T).tocsr()
                            for X in (vd.M, vd.C, vd.K_inf, vd.K_s))
        self.c_m, self.c_v = 4.0 / dt**2, 4.0 / dt
        self.S = (self.c_m * M + 2.0 / dt * C + (K_s + self.s * K_inf))[:nf, :nf].tocsr()
        self.factor = factorize(self.S, solver)
        self.solver, self._mass, self.M_ff = solver, None, M[:nf, :nf].tocsr()
        # r = -(K_s,ff/c_m + dt/4 C) g - dt/4 C a + K_inf,f k - K_s,f y - M_fb a_b,
        # k = [q - s g/c_m; c e_b - s u_b], y = [u; u_b]: one product with the
        # stacked Z = [g; a; k; y; a_b]
        C4 = 0.25 * dt * C[:nf, :nf]
        self.R = sp.hstack([-(K_s[:nf, :nf] / self.c_m + C4), -C4, K_inf[:nf],
                            -K_s[:nf], -M[:nf, nf:]]).tocsr()
        # each row summed in the assembly's order of the dofs whatever the numbering,
        # so that r is the same to the last bit in both (only the solves differ)
        rank = np.empty(n, int)
        rank[np.concatenate([ch.free, ch.bases])] = np.arange(n)
        rank = rank[order]
        _sum_in_order(self.R, np.concatenate([rank[:nf], nf + rank[:nf], 2 * nf + rank,
                                              2 * nf + n + rank, 2 * nf + 2 * n + rank[nf:]]))
        self._sizes = (nf, nf, n, n, nb)
        self._allocate(np.zeros((self.R.shape[1], ncol)), np.zeros((nb, ncol)),
                       np.zeros((nf, ncol)))

    def _allocate(self, Z: NDArray, e_b: NDArray, q: NDArray) -> None:
        """The stacked state Z = [g; a; k; y; a_b] and its views, the Zener variables
        (q, and e_b on the bases), and the work arrays, for Z's columns."""
        self.Z, self.e_b, self.q, self.ncol = Z, e_b, q, Z.shape[1]
        cuts = np.cumsum((0,) + self._sizes)
        g, a, k, y, ab = (Z[cuts[i]:cuts[i + 1]] for i in range(5))
        nf = self.n_free
        self.g, self.a, self._kf, self._kb, self._ab = g, a, k[:nf], k[nf:], ab
        self.u, self.ub = y[:nf], y[nf:]
        self._t = np.zeros((nf, self.ncol))
        self._t2 = np.zeros((nf, self.ncol))
        self._d = np.zeros((nf, self.ncol))

    def expand(self, index: NDArray) -> None:
        """Continue with the columns ``index`` of the present ones (a column that
        shared its state with others until now gets a copy of its own)."""
        self._allocate(*(np.ascontiguousarray(X[:, index])
                         for X in (self.Z, self.e_b, self.q)))

    def start(self, ub: NDArray) -> None:
        """At rest on the free dofs with the bases at ``ub`` (t = 0): e = B u."""
        self.ub[...] = ub
        self.e_b[...] = self.B * self.ub

    def rows(self, dofs: NDArray) -> NDArray:
        """The state rows of global dofs (free dofs only)."""
        return self.row[dofs]

    def velocity(self, rows: NDArray) -> NDArray:
        """v = (g - a) dt/4 at the state ``rows``."""
        return (self.g[rows] - self.a[rows]) / self.c_v

    def predicted(self, rows: NDArray) -> NDArray:
        """The predictor u_0 + dt^2/4 g_0 at the state ``rows`` (u_1 without d)."""
        return self.u[rows] + self.g[rows] / self.c_m

    def load(self, ub: NDArray, ab: NDArray) -> NDArray:
        """The known part r of the step's equation S d = r + f for the bases moving to
        ``ub`` with acceleration ``ab`` at the new time; shape (free dofs, columns).
        The bases are at ``ub`` from here on."""
        self.ub[...] = ub
        np.multiply(self.e_b, self.cz, out=self._kb)
        self._kb -= self.s * self.ub
        np.multiply(self.g, self.s / self.c_m, out=self._kf)
        np.subtract(self.q, self._kf, out=self._kf)
        self._ab[...] = ab
        return self.R @ self.Z

    def solve(self, B: NDArray) -> NDArray:
        """S^{-1} B (a Fortran-ordered array for the banded solvers)."""
        return self.factor.solve(B)

    def increment(self, r: NDArray) -> NDArray:
        """S^{-1} r as a C-ordered array (the layout of the state)."""
        return c_ordered(self.factor.solve(r), self._d)

    def advance(self, d: NDArray) -> None:
        """Newmark's update by the correction d (free dofs, C-ordered; the bases were
        moved by :meth:`load`): u_1 = u_0 + g_0/c_m + d, a_1 = 4/dt^2 (u_1 - u_0) - g_0
        = c_m d, v_1 = v_0 + dt/2 (a_0 + a_1) so g_1 = g_0 + a_0 + 3 a_1;
        q_1 = A q_0 + A s u_0 + b u_1 with b = c (1 + A) B - s; the bases'
        e_1 = A e_0 + (1 + A) B u_b."""
        t, t2, g, a, u, q, A = self._t, self._t2, self.g, self.a, self.u, self.q, self.A
        np.multiply(g, 1.0 / self.c_m, out=t)
        q *= A
        np.multiply(u, A * self.s, out=t2)
        q += t2
        u += t
        u += d
        np.multiply(u, self.cz * (1.0 + A) * self.B - self.s, out=t2)
        q += t2
        g += a
        np.multiply(d, self.c_m, out=a)
        np.multiply(a, 3.0, out=t2)
        g += t2
        self.e_b *= A
        self.e_b += (1.0 + A) * self.B * self.ub

    def accelerate(self, f: NDArray) -> None:
        """a += M_ff^{-1} f (and g with it, v unchanged): the accelerations restarted
        from equilibrium after a jump f of the nodal forces (the joint event of
        :mod:`~pviaduct_lite.time_domain.contact`)."""
        if self._mass is None:
            self._mass = factorize(self.M_ff, self.solver)
        da = c_ordered(self._mass.solve(f), self._t)
        self.a += da
        self.g += da
