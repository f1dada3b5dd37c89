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
:func:`pviaduct_lite.time_domain.simulate` with ``contact='unilateral'`` lets the wheel
leave the beam.  SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters


@dataclass
class ContactLoss:
    """The linear model's contact force with the weight, one vehicle, in-plane (SI).

    ``x`` sample positions over the span (m), ``f_weight`` the weight family's force
    (N, real), ``f_seismic`` the seismic family's complex force at ``Gamma_a`` (N),
    ``Q`` the static wheel load (N)."""

    model: str
    x: NDArray
    f_weight: NDArray
    f_seismic: NDArray
    Gamma_a: float
    Q: float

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
        lifts the wheel)."""
        if self.weight_lifts:
            return 0.0
        return float(self.Gamma_a * np.min(-self.f_weight / np.abs(self.f_seismic)))

    def gamma_at(self, ratio: float) -> float:
        """Gamma_a (m) at which Delta Q / Q reaches ``ratio`` (e.g. a code's limit), 0 if
        the weight alone reaches it."""
        if not ratio > 0:
            raise ValueError(f"ratio = {ratio} must be > 0")
        room = ratio * self.Q - (self.Q + self.f_weight)          # >= |f_S| s allowed
        if np.min(room) <= 0:
            return 0.0
        return float(self.Gamma_a * np.min(room / np.abs(self.f_seismic)))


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
    fw = {m: (weight[m].f_weight if weight is not None else np.real(r.weight[m].force))
          for m in models}
    return {m: ContactLoss(model=m, x=r.x, f_weight=fw[m], f_seismic=r.models[m].force,
                           Gamma_a=p.Gamma_a, Q=static_wheel_load(p, m)) for m in models}


def unloading_ratio(force: NDArray, Q: float) -> float:
    """Delta Q / Q = max (Q + f) / Q of a contact-force history f (N on the viaduct,
    compression negative)."""
    return float(np.max(Q + np.asarray(force)) / Q)
