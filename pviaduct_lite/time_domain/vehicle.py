"""The vehicles of the time domain: their own dofs and their condensation on the contact.

A moving mass, or the MSS, on a linear contact spring k_c (finite) under the body in
contact (eqs. 4-6 of the paper).  Over a step the vehicle's own equations are
linear in the beam's displacement under it, nu: with Newmark's rule
D z_1 = q + k_c nu e_0 (D = c_m M_v + c_d C_v + K_v + k_c e_0 e_0^T, q the old
state's share, e_0 the body in contact), so z_1 = D^{-1} q + k_c nu D^{-1} e_0 and the
contact force on the beam, k_c (z_1,0 - nu), is kappa (nu* - nu) with
kappa = k_c (1 - k_c (D^{-1})_00): condensed on the contact, the vehicle adds the
rank-one term kappa n n^T to the structure's matrix (solved in
:mod:`~pviaduct_lite.time_domain.contact`).

:class:`Vehicles` holds every vehicle of a batch (one per column that carries one) as
one block-diagonal system, so that a step of all of them is a handful of small array
operations whatever the number of columns; inside an absorbing zone their bodies are
damped like the structure there (rate times their mass), so that their own entry
transient dies in the zone too.

SI units (m, s, kg, N).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .integrator import newmark_update

#: the smallest number of time steps per period of the contact oscillation
STEPS_PER_CONTACT_PERIOD = 20

#: the vehicle models with dofs of their own
VEHICLE_MODELS = ("mass", "mss")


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


class Vehicles:
    """The vehicles of a batch, condensed on their contact springs, stepped together.

    ``columns`` are the batch columns that carry a vehicle (models ``'mass'`` or
    ``'mss'``), ``contact`` the index of each one's body in contact among the stacked
    dofs ``z`` (``zd``, ``zdd`` its velocities and accelerations).
    """

    def __init__(self, p: Parameters, plane: str, models: list, dt: float) -> None:
        self.columns = np.array([i for i, m in enumerate(models) if m in VEHICLE_MODELS],
                                int)
        own = [vehicle_dofs(p, models[i]) for i in self.columns]
        sizes = [v.n for v in own]
        self.contact = np.cumsum([0] + sizes)[:-1].astype(int)
        self.owner = np.repeat(np.arange(len(own)), sizes)   # vehicle of each dof
        self.M, self.C0, self.K = (sla.block_diag(*[getattr(v, a) for v in own])
                                   if own else np.zeros((0, 0)) for a in ("M", "C", "K"))
        weight = p.include_weight and plane == "in"
        self.W = -p.g * np.diag(self.M) if weight else np.zeros(len(self.owner))
        self.kc, self.dt = p.k_c, dt
        self.c_m, self.c_d = 4.0 / dt**2, 2.0 / dt
        n = len(self.owner)
        self.z, self.zd, self.zdd = np.zeros(n), np.zeros(n), np.zeros(n)
        self.rate = None
        self.condense(0.0)

    def __len__(self) -> int:
        return len(self.columns)

    def condense(self, rate: float) -> None:
        """The step matrices with the bodies damped at ``rate`` (1/s) times their mass:
        D^{-1} off the beam (``D_free``) and on the contact spring (``D_on``), kappa."""
        if rate == self.rate:
            return
        self.rate = rate
        self.C = self.C0 + rate * self.M
        D = self.c_m * self.M + self.c_d * self.C + self.K
        self.D_free = np.linalg.inv(D)
        D[self.contact, self.contact] += self.kc
        self.D_on = np.linalg.inv(D)
        self.kappa = self.kc * (1.0 - self.kc * self.D_on[self.contact, self.contact])
        # D_on[:, 0] of each vehicle, dof by dof: the response to its contact
        self.d_contact = self.D_on[np.arange(len(self.owner)), self.contact[self.owner]]
        # D^{-1} q on and off the beam from [z; z'; z''] in one product: q = M (c_m z +
        # 4/dt z' + z'') + C (c_d z + z') + W (newmark_history)
        H = np.hstack([self.c_m * self.M + self.c_d * self.C,
                       4.0 / self.dt * self.M + self.C, self.M])
        self._P = np.vstack([self.D_on @ H, self.D_free @ H])
        self._PW = np.concatenate([self.D_on @ self.W, self.D_free @ self.W])

    def enter(self, w0: NDArray, wd0: NDArray, kick: float) -> None:
        """Each body on the beam (displacement w0, velocity wd0 under it, one per
        vehicle) in static equilibrium under the weight, moving with it (+ ``kick``)."""
        Kt = self.K.copy()
        Kt[self.contact, self.contact] += self.kc
        self.z = w0[self.owner] + np.linalg.solve(Kt, self.W)
        self.zd = wd0[self.owner] + kick
        self.zdd = np.zeros(len(self.owner))

    def predict(self) -> None:
        """The old state's share q of the step, and D^{-1} q on and off the beam."""
        Dq = self._P @ np.concatenate([self.z, self.zd, self.zdd]) + self._PW
        self.q_on, self.q_free = Dq[:len(self.owner)], Dq[len(self.owner):]

    def pull(self, engaged: NDArray) -> NDArray:
        """k_c (D^{-1} q)_0 of each vehicle on its spring (0 in flight): the force its
        old state puts on the beam at the contact, N."""
        return np.where(engaged, self.kc * self.q_on[self.contact], 0.0)

    def positions(self, nu: NDArray, engaged: NDArray) -> NDArray:
        """The new dofs z_1 for the beam displacements nu under the vehicles."""
        on = self.q_on + self.kc * nu[self.owner] * self.d_contact
        return np.where(engaged[self.owner], on, self.q_free)

    def advance(self, z1: NDArray) -> None:
        """Newmark's update of the vehicles to z1."""
        self.zdd, self.zd = newmark_update(z1, self.z, self.zd, self.zdd, self.dt)
        self.z = z1

    def forces(self, nu: NDArray, engaged: NDArray) -> NDArray:
        """The contact forces on the beam, k_c (z_0 - nu), 0 in flight, N."""
        return np.where(engaged, self.kc * (self.z[self.contact] - nu), 0.0)

    def jolt(self, df: NDArray) -> None:
        """The body in contact's acceleration after a jump df of its contact force."""
        self.zdd[self.contact] -= df / np.diag(self.M)[self.contact]
