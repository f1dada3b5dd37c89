"""The contact between the vehicles and the beam, step by step.

* **The track.**  The vehicle's position is known before the run (x = v (t - t_enter)),
  so :func:`contact_track` computes for every step at once whether the vehicle is on
  the viaduct, at a joint, the four beam dofs and Hermite weights under it
  (:meth:`~pviaduct_lite.time_domain.viaduct.FiniteViaduct.contact_vectors`) and the
  absorbing zones' damping rate there.
* **The coupled solve.**  Each vehicle, condensed on its contact (:mod:`.vehicle`),
  adds kappa n n^T to the structure's matrix S, n the Hermite weights; the
  Sherman-Morrison formula, (S + kappa n n^T)^{-1} r = y - kappa (n.y)/(1 + kappa n.w) w
  with y = S^{-1} r and w = S^{-1} n, solves it with the one factorization of S: one
  solve with the columns' loads and n side by side per step (no refactorization as
  the vehicle moves), and the same w serves every column.
* **The contact law.**  Bilateral (the linear model of the periodic method) or
  unilateral: a spring that would pull lets go, a wheel in flight that would
  penetrate lands; the switch is resolved within the step (one more combination of
  the same two solutions, no new solve).
* **The joint event.**  At a joint the path steps and the contact force jumps: the
  step ends on the span before (B) and the contact then moves to the next span's A
  at t_k^+.  Displacements and velocities are continuous, but the accelerations
  restart from equilibrium with the new contact, M_ff da = f+ n+ - f- n-,
  M_w dz_w'' = -(f+ - f-), so that Newmark's trapezoid never averages across the jump
  (which would make it first order).

SI units (m, s, N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .integrator import NewmarkZener, c_ordered
from .vehicle import Vehicles
from .viaduct import FiniteViaduct


@dataclass
class Track:
    """The contact of every step k (SI units): ``on`` the vehicle is on the viaduct,
    ``x`` its position (m, NaN off), ``joint`` the step ends on an inner joint;
    ``rows``, ``w``, ``dw`` the state rows (:class:`~.integrator.NewmarkZener`),
    Hermite weights and slope weights (1/m) under it (at a joint: of the span before),
    ``rows_next``, ``w_next`` those of the next span at a joint; ``rate`` the
    absorbing damping rate there, 1/s."""

    on: NDArray
    x: NDArray
    joint: NDArray
    rows: NDArray
    w: NDArray
    dw: NDArray
    rows_next: NDArray
    w_next: NDArray
    rate: NDArray


def contact_track(vd: FiniteViaduct, step: NewmarkZener, t: NDArray, t_enter: float,
                  k_enter: int) -> Track:
    """The :class:`Track` of a vehicle entering span 0 at step ``k_enter`` (time
    ``t_enter``, s) and moving at v over the steps at times ``t`` (s)."""
    x = vd.p.v * (t - t_enter)
    on = (np.arange(len(t)) >= k_enter) & (x >= 0.0) & (x < vd.length)
    x = np.where(on, x, np.nan)
    joint = on & vd.at_joint(np.nan_to_num(x))
    n = len(t)
    rows, rows_next = np.zeros((n, 4), int), np.zeros((n, 4), int)
    w, dw, w_next = np.zeros((n, 4)), np.zeros((n, 4)), np.zeros((n, 4))
    for side, mask in (("right", on & ~joint), ("left", joint)):
        if mask.any():
            d, w[mask], dw[mask] = vd.contact_vectors(x[mask], side)
            rows[mask] = step.rows(d)
    if joint.any():
        d, w_next[joint], _ = vd.contact_vectors(x[joint], "right")
        rows_next[joint] = step.rows(d)
    rate = np.zeros(n)
    rate[on] = vd.damping_rate(x[on])
    return Track(on=on, x=x, joint=joint, rows=rows, w=w, dw=dw, rows_next=rows_next,
                 w_next=w_next, rate=rate)


class Crossing:
    """The vehicles (and constant forces) of a batch crossing the viaduct.

    ``loads`` are the constant forces of the columns without dofs of their own (N,
    -M g for ``Column('force', ...)``, else 0); the histories ``force`` (N),
    ``contact`` (m) and ``wheel`` (m), one row per step and one column per batch
    column, are filled in as the steps go.
    """

    def __init__(self, step: NewmarkZener, vehicles: Vehicles, track: Track,
                 loads: NDArray, unilateral: bool, kick: float, v: float) -> None:
        self.step, self.veh, self.track = step, vehicles, track
        self.loads, self.unilateral, self.kick, self.v = loads, unilateral, kick, v
        n, ncol = len(track.on), len(loads)
        self.force = np.zeros((n, ncol))
        self.contact = np.zeros((n, ncol))
        self.wheel = np.full((n, ncol), np.nan)
        self.engaged = np.ones(ncol, bool)
        self.force[track.on] = loads
        self._B = np.zeros((step.n_free, ncol + 1), order="F")
        self._F = np.zeros((step.n_free, ncol), order="F")
        self._d = np.zeros((step.n_free, ncol))

    def solve(self, k: int, r: NDArray) -> NDArray:
        """The structure's correction d of step k (the vehicle on the viaduct) from
        the known load r (:meth:`~.integrator.NewmarkZener.load`); steps the vehicles
        and records the step."""
        tr, veh, st = self.track, self.veh, self.step
        rows, w = tr.rows[k], tr.w[k]
        if not tr.on[k - 1]:
            self._enter(rows, w, tr.dw[k])
        if len(veh):
            veh.condense(tr.rate[k])
            veh.predict()
        B = self._B
        B[:, :-1] = r
        B[:, -1] = 0.0
        B[rows, -1] = w
        X = st.solve(B)
        Y, wv = X[:, :-1], X[:, -1]
        nX = w @ X[rows]
        sums = (nX[:-1], nX[-1], w @ st.predicted(rows))   # n.Y, n.w, nu*
        coef, nu, z1 = self._combine(*sums)
        if self.unilateral and len(veh):
            # a spring that would pull lets go; a wheel in flight that would
            # penetrate lands (the switch is resolved within the step)
            on = self.engaged[veh.columns]
            gap = z1[veh.contact] - nu[veh.columns]
            flip = np.where(on, gap > 0, gap < 0)
            if flip.any():
                self.engaged[veh.columns] = on ^ flip
                coef, nu, z1 = self._combine(*sums)
        if len(veh):
            veh.advance(z1)
            on = self.engaged[veh.columns]
            self.force[k, veh.columns] = veh.forces(nu[veh.columns], on)
            self.wheel[k, veh.columns] = veh.z[veh.contact]
        self.contact[k] = nu
        F = self._F                                # d = y + coef w, Y's layout
        np.multiply(wv[:, None], coef[None, :], out=F)
        F += Y
        return c_ordered(F, self._d)

    def _enter(self, rows: NDArray, w: NDArray, dw: NDArray) -> None:
        """Entry: each body starts on the beam in static equilibrium, moving with it."""
        st, veh = self.step, self.veh
        u = st.u[rows]
        w0 = w @ u
        wd0 = w @ st.velocity(rows) + self.v * (dw @ u)          # d/dt w(x(t), t)
        self.engaged[:] = True
        if len(veh):
            veh.enter(w0[veh.columns], wd0[veh.columns], self.kick)

    def _combine(self, nY: NDArray, nw: float, nu0: NDArray
                 ) -> tuple[NDArray, NDArray, NDArray]:
        """Sherman-Morrison for the engaged vehicles from n.Y (Y = S^{-1} r), n.w
        (w = S^{-1} n) and the predicted beam displacement nu0 under the vehicles (the
        structure's u_0 + dt^2/4 g_0): the correction d = Y + coef w, the new beam
        displacement under the vehicles and the vehicles' new dofs.  A vehicle on its
        spring loads the beam with pull - kappa nu (:mod:`.vehicle`):
        (S + kappa n n^T) d = r + (pull - kappa nu0) n."""
        veh = self.veh
        f, kap = self.loads.copy(), np.zeros(len(self.loads))
        if len(veh):
            on = self.engaged[veh.columns]
            kap[veh.columns] = np.where(on, veh.kappa, 0.0)
            f[veh.columns] = veh.pull(on) - kap[veh.columns] * nu0[veh.columns]
        ny = nY + f * nw                           # n.y of y = S^{-1} (r + f n)
        coef = f - kap * ny / (1.0 + kap * nw)
        nu = nu0 + nY + coef * nw                  # n.(u_0 + g_0/c_m + d)
        z1 = veh.positions(nu[veh.columns], self.engaged[veh.columns]) if len(veh) \
            else None
        return coef, nu, z1

    def joint(self, k: int, u1: NDArray) -> None:
        """The joint event at the end of step k (u1 the structure's new displacement)."""
        tr, veh = self.track, self.veh
        rows2, w2 = tr.rows_next[k], tr.w_next[k]
        nu2 = w2 @ u1[rows2]
        f_old = self.force[k].copy()
        f_new = f_old.copy()
        if len(veh):
            on = self.engaged[veh.columns]
            f_new[veh.columns] = np.where(on, veh.forces(nu2[veh.columns], on),
                                          f_old[veh.columns])
            veh.jolt(f_new[veh.columns] - f_old[veh.columns])
        self.force[k] = f_new
        self.contact[k] = nu2
        F = np.zeros((self.step.n_free, len(f_new)))
        F[rows2] += w2[:, None] * f_new[None, :]
        F[tr.rows[k]] -= tr.w[k][:, None] * f_old[None, :]
        self.step.accelerate(F)
