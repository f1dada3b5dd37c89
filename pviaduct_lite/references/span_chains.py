"""Vehicles crossing a row of identical, decoupled spans; the periodic steady state.

The limit of the periodic viaduct without coupling between the spans: the
vehicle of :mod:`.modal_vehicles` crosses n_spans simply supported spans one
after the other at constant speed v, each span at rest and undeformed when
the vehicle arrives.  Only the vehicle's own state (body displacement and
velocity, and the internal suspension node for a damper, or the mass on a
contact spring) is handed on from the exit of one span to the entry of the
next; the wheel's velocity jumps at the joint, where the support takes the
wheel's momentum as an impulse.

Because the beam restarts from rest on every span, one span maps the entry
state s_k of the vehicle affinely to its exit state,

    s_(k+1) = Phi s_k + b,

and the chain converges geometrically, at the spectral radius of Phi per
span, to the fixed point s* = (I - Phi)^-1 b: the periodic steady state in
which every span sees the same crossing.  The distance from it is measured by
the relative change of the contact force between consecutive spans.

**Contents**

:func:`moving_mass_spans`, :func:`moving_sprung_mass_spans`
    The chain of spans crossed one by one: the result of the last span, the
    change from the previous span (``periodicity``) and the exit state.
:func:`moving_sprung_mass_periodic`
    The sprung vehicle started directly from the fixed point s*.

:func:`~pviaduct_lite.references.modal_vehicles.moving_mass` and :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass` in the docstrings below are
the single-span functions of :mod:`.modal_vehicles`.  Units are SI throughout:
m, s, kg, N, N m^2, N/m, N s/m.

References
----------
Single-span model: L. Frýba, *Vibration of Solids and Structures under Moving
Loads*, 3rd ed., Thomas Telford, London, 1999, ch. 1 (see
:mod:`.moving_force` and :mod:`.modal_vehicles`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .modal_vehicles import mass_crossing, sprung_mass_crossing
from .validation import count

__all__ = [
    "moving_mass_spans",
    "moving_sprung_mass_spans",
    "moving_sprung_mass_periodic",
]


def _chain(run, n_spans: Any, vehicle_state: Mapping[str, float] | None) -> dict[str, Any]:
    """Run ``run(entry_state) -> (out, exit_state)`` span after span; last span's dict.

    Adds ``periodicity`` (max_t |f_k - f_(k-1)| / max_t |f_k| between the last
    two spans; NaN for one span), ``periodicity_history`` (the same measure
    for spans 2..n_spans, shape (n_spans - 1,)) and ``vehicle_state_exit``.
    """
    n_spans = count("n_spans", n_spans)
    state = vehicle_state
    history: list[float] = []
    f_prev = None
    for _ in range(n_spans):
        out, state = run(state)
        f = out["f"]
        if f_prev is not None:
            change, scale = np.max(np.abs(f - f_prev)), np.max(np.abs(f))
            history.append(float(change / scale) if scale > 0 else
                           (0.0 if change == 0 else math.inf))
        f_prev = f
    out["periodicity"] = history[-1] if history else math.nan
    out["periodicity_history"] = np.array(history)
    out["vehicle_state_exit"] = state
    return out


def moving_sprung_mass_spans(*, n_spans: int, L: float, EI: float, mu: float, v: float,
                             c: float, M_w: float, M_v: float, k_I: float, k_II: float,
                             eta_v: float, g: float = 9.81, n_modes: int = 60,
                             dt: float | None = None, rtol: float = 1e-9,
                             method: str = "BDF",
                             vehicle_state: Mapping[str, float] | None = None
                             ) -> dict[str, Any]:
    """Sprung vehicle crossing a row of identical, decoupled simply supported spans.

    **Sign convention as in :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass`: positive DOWNWARD.**

    The vehicle crosses n_spans spans one after the other at constant speed
    v.  The spans are not coupled (each is a separate simply supported beam
    of :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass`) and each is at rest and undeformed when
    the vehicle arrives.  The vehicle's own state, body displacement and
    velocity z_v, z_v' and, for eta_v > 0, the internal node state
    d = z_i - z_w, is carried over from the exit of one span to the entry of
    the next.  The wheel position is continuous at the joint (z_w = w = 0 at
    both supports) but its velocity jumps from v w_x(L, T) + w_t(L, T) (the
    exit value ``wdot[-1]``) to v w_x(0, 0) + w_t(0, 0) = 0, because the
    slope of the path changes: the joint (support) gives the wheel the
    impulse -M_w wdot[-1], which is not part of the contact force ``f``
    sampled on the spans.  z_v, z_v' and d are continuous through the joint
    (the node is massless, but z_i' stays finite, and z_w is continuous).

    The map from the vehicle state at one entry to the next is affine,
    s_(k+1) = Phi s_k + b (the beam starts from rest on every span), so the
    chain approaches the periodic steady state s* = (I - Phi)^-1 b
    geometrically, with the spectral radius of Phi per span (for the body
    mode about exp(-zeta_v omega_v L / v)); ``periodicity`` measures how far
    the last span still is from it.

    Parameters
    ----------
    n_spans : int
        Number of spans crossed, >= 1.
    L, EI, mu, v, c, M_w, M_v, k_I, k_II, eta_v, g, n_modes, dt, rtol, method
        As in :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass` (the same for every span).
    vehicle_state : mapping, optional
        Vehicle state at the entry of the first span (see
        :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass`); default None = static equilibrium at rest.

    Returns
    -------
    dict
        The dict of :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass` for the LAST span (``t``
        measured from its entry, 0 <= t <= L/v; ``x`` = v t on that span),
        plus ``periodicity``: max_t |f_n(t) - f_(n-1)(t)| / max_t |f_n(t)|
        over the output samples, the relative change of the contact force
        between the last two spans (NaN for n_spans = 1);
        ``periodicity_history``: that measure for spans k = 2..n_spans
        (shape (n_spans - 1,)); ``vehicle_state_exit``: the vehicle state at
        the exit of the last span, the entry state of a next span.
    """
    def run(state):
        return sprung_mass_crossing(L=L, EI=EI, mu=mu, v=v, c=c, M_w=M_w, M_v=M_v, k_I=k_I,
                                    k_II=k_II, eta_v=eta_v, g=g, n_modes=n_modes, dt=dt,
                                    t_end=None, rtol=rtol, method=method,
                                    vehicle_state=state)
    return _chain(run, n_spans, vehicle_state)


def moving_mass_spans(*, n_spans: int, L: float, EI: float, mu: float, v: float, c: float,
                      M: float, g: float = 9.81, k_c: float = np.inf, n_modes: int = 60,
                      dt: float | None = None, rtol: float = 1e-9, method: str = "BDF",
                      vehicle_state: Mapping[str, float] | None = None) -> dict[str, Any]:
    """Moving mass crossing a row of identical, decoupled simply supported spans.

    **Sign convention as in :func:`~pviaduct_lite.references.modal_vehicles.moving_mass`: positive DOWNWARD.**

    As :func:`moving_sprung_mass_spans`, for the mass of :func:`~pviaduct_lite.references.modal_vehicles.moving_mass`.
    With a finite contact spring k_c the mass's displacement and velocity
    z, z' are carried over from one span's exit to the next span's entry
    (the contact point z_w = w = 0 is continuous at the joint, its velocity
    jumps to 0; it is massless, so nothing is lost there).  With rigid contact
    (k_c = inf) the mass has no state of its own: it enters every span with
    z = z' = 0 and every span repeats the single-span result exactly
    (``periodicity`` = 0); its momentum M wdot[-1] at the exit is taken by
    the joint as an impulse that is not part of ``f``.

    Parameters
    ----------
    n_spans : int
        Number of spans crossed, >= 1.
    L, EI, mu, v, c, M, g, k_c, n_modes, dt, rtol, method
        As in :func:`~pviaduct_lite.references.modal_vehicles.moving_mass` (the same for every span).
    vehicle_state : mapping, optional
        State ``{"z", "zdot"}`` at the entry of the first span (finite k_c
        only); default None = static equilibrium at rest.

    Returns
    -------
    dict
        The dict of :func:`~pviaduct_lite.references.modal_vehicles.moving_mass` for the LAST span plus
        ``periodicity``, ``periodicity_history`` and ``vehicle_state_exit``
        as in :func:`moving_sprung_mass_spans` (for rigid contact the exit
        state is the empty dict).
    """
    def run(state):
        return mass_crossing(L=L, EI=EI, mu=mu, v=v, c=c, M=M, g=g, k_c=k_c, n_modes=n_modes,
                             dt=dt, t_end=None, rtol=rtol, method=method, vehicle_state=state)
    return _chain(run, n_spans, vehicle_state)


def moving_sprung_mass_periodic(**kw: Any) -> dict[str, NDArray[np.float64]]:
    """Periodic steady state of the MSS crossing a row of identical decoupled spans.

    Every span starts from rest, so one span maps the vehicle's entry state
    s = (z_v, z_v', d) affinely to its exit state, s_exit = Phi s + b
    (superposition of the linear span problem).  Phi and b come from four
    single-span runs (three unit entry states without gravity, one from
    equilibrium); the fixed point s* = (I - Phi)^{-1} b is the state the vehicle
    carries into every span in the steady state, and the span started from it is
    returned (the dict of :func:`moving_sprung_mass_spans`, one span).
    Keyword arguments: those of :func:`~pviaduct_lite.references.modal_vehicles.moving_sprung_mass` (eta_v > 0).
    """
    keys = ("z_v", "zdot_v", "d")
    if kw.get("eta_v", 0.0) <= 0:
        raise ValueError("eta_v must be > 0 for the three-state suspension map")
    r = moving_sprung_mass_spans(n_spans=1, **kw)
    b = np.array([r["vehicle_state_exit"][k] for k in keys])
    Phi = []
    for i, scale in enumerate((1e-2, 1e-1, 1e-2)):
        state = dict.fromkeys(keys, 0.0)
        state[keys[i]] = scale
        ri = moving_sprung_mass_spans(n_spans=1, **{**kw, "g": 0.0}, vehicle_state=state)
        Phi.append([ri["vehicle_state_exit"][k] / scale for k in keys])
    Phi = np.array(Phi).T
    s_star = dict(zip(keys, np.linalg.solve(np.eye(3) - Phi, b)))
    return moving_sprung_mass_spans(n_spans=1, **kw, vehicle_state=s_star)
