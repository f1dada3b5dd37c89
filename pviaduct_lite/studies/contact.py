"""Where the linear model's permanent contact ends: wheel unloading and contact loss.

The periodic method (chapters 5-7) keeps the vehicle on the beam whatever the force:
the contact spring may come out pulling.  With the weight included the linear contact
force on the viaduct (N, along +z; a compression is negative) over the span is

    f(x, t) = f_W(x) + Re(f_S(x) e^{i psi' t} ...)   (x = v t modulo L)

with f_W the weight family (the same in every span) and f_S the seismic family at the
amplitude Gamma_a (proportional to it).  From span to span the seismic part turns by
e^{i psi' T}, so over the crossing of many spans it takes every phase: the smallest
compression at x is -f_W(x) - |f_S(x)|.  With Q the static wheel load (M g for the
moving mass, (M_w + M_v) g for the MSS) the wheel unloading ratio is

    Delta Q / Q = max_x (Q + f_W(x) + |f_S(x)|) / Q,

and the contact opens (Delta Q / Q >= 1) from the amplitude

    Gamma_a* = Gamma_a min_x (-f_W(x)) / |f_S(x)|,

or at any amplitude if the weight alone makes f_W > 0 somewhere (the vehicle bouncing
off the joint steps).  Past Gamma_a* the linear model is no longer the physical one:
:func:`pviaduct_lite.time_domain.driver.simulate` with ``contact='unilateral'`` lets the wheel
leave the beam.  Where the seismic force vanishes (|f_S(x)| round-off, or the whole
family when the wave does not excite the plane) no amplitude reaches the contact limit
there: the ratio is inf, never a NaN or a ratio of round-off (:func:`vanishes`).  SI units.

**What "vanishes" means** (here and in the claim map, :mod:`pviaduct_lite.studies.claims`).
A quantity that is zero by the physics is computed as round-off, and a ratio or a
statistic of round-off is not reproducible: it changes with the BLAS, the processor and
any 1e-12 change of an input.  Two cases occur:

* a plane the wave does not reach: out-of-plane at theta_s = 0 or 180 deg, its
  pier-base motion chi_R Gamma_a sin theta_s is 0 or 1e-16 Gamma_a;
* a difference of two motions that are equal by symmetry: the joint step A_1 - B_0 at
  theta_s = 90 deg, where every pier moves in phase and the symmetric cell's two ends
  move alike.  Its round-off is that of the ends' motion times the condition number of
  the cell's dynamic stiffness, which grows with the mesh: measured over f_s = 0.05-20 Hz
  in both planes, at most 1e-8 of the ends' motion with the paper's 120 beam elements,
  1e-7 with 240 and 6e-7 with 480.

A quantity vanishes when it is at most ``VANISHING`` = 1e-6 of its natural scale:
Gamma_a for the pier-base motion, the ends' motion for a joint's relative motion, the
largest value along the span for a force over x.  That is above the round-off at the
meshes the book uses (two decades at the paper's) and below anything a map or a check
resolves: a joint step of 1e-6 of the deck's motion (10 nm at Gamma_a = 10 mm, against
the 2 mm limit) is an azimuth within 0.01 deg of broadside at 0.5 Hz, within 1e-6 deg at
10 Hz.  A vanishing quantity is an exact zero: a limit it would reach is never reached
(inf), and it is left out of minima and medians of the amplitudes
(:func:`pviaduct_lite.studies.claims.reached_from`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.parameters import Parameters

#: the relative size below which a computed quantity is round-off of zero (module
#: docstring): |q| <= VANISHING * scale
VANISHING = 1e-6


def vanishes(value: ArrayLike, scale: ArrayLike) -> NDArray | bool:
    """True where ``|value| <= VANISHING * scale`` (module docstring): the quantity is
    zero by the physics and what the computation left of it is round-off."""
    out = np.abs(np.asarray(value)) <= VANISHING * np.asarray(scale)
    return bool(out) if out.ndim == 0 else out


def plane_excited(r) -> bool:
    """False where the wave does not reach the plane of the
    :class:`~pviaduct_lite.periodic.coupling.PlaneResult` ``r``: its pier-base motion
    vanishes relative to Gamma_a (out-of-plane at theta_s = 0 or 180 deg)."""
    return not vanishes(np.abs(r.trace.base(r.plane)).max(), r.trace.Gamma_a)


def _amplitude_ratio(room: NDArray, force: NDArray) -> NDArray:
    """room / |force| where the force is there, inf where it vanishes (room > 0)."""
    a = np.abs(force)
    there = ~vanishes(a, a.max(initial=0.0))      # all False for a force that is all zero
    out = np.full(np.shape(room), np.inf)
    np.divide(room, a, out=out, where=there)
    return out


@dataclass
class ContactLoss:
    """The linear model's contact force with the weight, one vehicle, in-plane (SI).

    ``x`` sample positions over the span (m), ``f_weight`` the weight family's force
    (N, real), ``f_seismic`` the seismic family's complex force at ``Gamma_a`` (N),
    ``Q`` the static wheel load (N).  Build it from a plane's result with
    :meth:`from_plane`.  Where |f_S(x)| vanishes against its largest value along the
    span the wave never opens the contact at that x (inf); a family that is round-off
    everywhere cannot tell itself from a small one, so :meth:`from_plane` makes it
    exact zeros where the wave does not excite the plane."""

    model: str
    x: NDArray
    f_weight: NDArray
    f_seismic: NDArray
    Gamma_a: float
    Q: float

    @classmethod
    def from_plane(cls, r, p: Parameters, model: str,
                   f_weight: NDArray | None = None) -> "ContactLoss":
        """The contact of ``model`` from an in-plane
        :class:`~pviaduct_lite.periodic.coupling.PlaneResult` ``r`` of the parameters ``p``
        (its weight family, or ``f_weight`` from a previous result of the same viaduct,
        vehicle and speed).  A plane the wave does not excite (its pier-base motion
        vanishes relative to Gamma_a) has no seismic force: exact zeros."""
        if f_weight is None:
            if not r.weight:
                raise ValueError("the run has no weight family (include_weight=True)")
            f_weight = np.real(r.weight[model].force)
        f_seismic = r.models[model].force
        if not plane_excited(r):
            f_seismic = np.zeros_like(f_seismic)
        return cls(model=model, x=r.x, f_weight=f_weight, f_seismic=f_seismic,
                   Gamma_a=p.Gamma_a, Q=static_wheel_load(p, model))

    def unloading(self, Gamma_a: float | None = None) -> float:
        """Delta Q / Q at the amplitude Gamma_a (m; default that of the run)."""
        s = 1.0 if Gamma_a is None else Gamma_a / self.Gamma_a
        return float(np.max(self.Q + self.f_weight + s * np.abs(self.f_seismic)) / self.Q)

    @property
    def weight_lifts(self) -> bool:
        """True if the weight family alone pulls somewhere (contact lost without a wave)."""
        return bool(np.max(self.f_weight) >= 0.0)

    @property
    def gamma_star(self) -> float:
        """Gamma_a at which the linear contact force first pulls, m (0 if the weight alone
        lifts the wheel; inf if the seismic force vanishes everywhere)."""
        if self.weight_lifts:
            return 0.0
        return float(self.Gamma_a * np.min(_amplitude_ratio(-self.f_weight, self.f_seismic)))

    def gamma_at(self, ratio: float) -> float:
        """Gamma_a (m) at which Delta Q / Q reaches ``ratio`` (e.g. a code's limit), 0 if
        the weight alone reaches it, inf if the seismic force vanishes everywhere."""
        if not ratio > 0:
            raise ValueError(f"ratio = {ratio} must be > 0")
        room = ratio * self.Q - (self.Q + self.f_weight)          # >= |f_S| s allowed
        if np.min(room) <= 0:
            return 0.0
        return float(self.Gamma_a * np.min(_amplitude_ratio(room, self.f_seismic)))


def static_wheel_load(p: Parameters, model: str) -> float:
    """Q = M g (moving mass) or (M_w + M_v) g (MSS), N: the same total mass."""
    if model not in ("mass", "mss"):
        raise ValueError(f"model = {model!r}; use 'mass' or 'mss'")
    return (p.M if model == "mass" else p.M_w + p.M_v) * p.g


def linear_contact_loss(p: Parameters, models: tuple[str, ...] = ("mass", "mss"),
                        weight: dict[str, "ContactLoss"] | None = None,
                        **options) -> dict[str, ContactLoss]:
    """The periodic method's in-plane contact force with the weight for each of
    ``models``, from one set of unit-load responses (``options`` of
    :func:`~pviaduct_lite.periodic.coupling.vehicle_response`).  The weight family depends on
    neither the wave nor its amplitude: ``weight`` (a previous result for the same
    viaduct, vehicle and speed) reuses it.  Returns model -> ContactLoss."""
    from ..periodic.coupling import vehicle_response

    r = vehicle_response(p.replace(include_weight=weight is None), "in",
                         models=tuple(models), **options)
    return {m: ContactLoss.from_plane(r, p, m, None if weight is None else weight[m].f_weight)
            for m in models}


def unloading_ratio(force: NDArray, Q: float) -> float:
    """Delta Q / Q = max (Q + f) / Q of a contact-force history f (N on the viaduct,
    compression negative)."""
    return float(np.max(Q + np.asarray(force)) / Q)
