"""Argument checks shared by the reference modules.

Each check returns the validated value (converted to ``float`` or ``int``
where it is a number) and raises ``ValueError`` naming the argument, its value
and the allowed range, so that a bad input to a reference fails at once and
says why.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = [
    "positive",
    "nonneg",
    "finite",
    "count",
    "check_beam",
    "check_rtol",
    "METHODS",
    "check_method",
    "check_times",
]


def positive(name: str, value: Any) -> float:
    """``float(value)``, required finite and > 0."""
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} = {value!r} is outside the allowed range 0 < {name} < inf")
    return x


def nonneg(name: str, value: Any) -> float:
    """``float(value)``, required finite and >= 0."""
    x = float(value)
    if not (math.isfinite(x) and x >= 0.0):
        raise ValueError(f"{name} = {value!r} is outside the allowed range 0 <= {name} < inf")
    return x


def finite(name: str, value: Any) -> float:
    """``float(value)``, required finite."""
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {value!r} is outside the allowed range -inf < {name} < inf")
    return x


def count(name: str, value: Any) -> int:
    """``int(value)`` for an integral value >= 1 (not a bool)."""
    if isinstance(value, bool) or int(value) != value or int(value) < 1:
        raise ValueError(f"{name} = {value!r} is outside the allowed range: integer {name} >= 1")
    return int(value)


def check_beam(L: Any, EI: Any, mu: Any, v: Any,
               c: Any) -> tuple[float, float, float, float, float]:
    """Span L, bending stiffness EI, mass per length mu, speed v (all > 0) and
    Kelvin-Voigt retardation time c (>= 0), as floats."""
    return (positive("L", L), positive("EI", EI), positive("mu", mu),
            positive("v", v), nonneg("c", c))


def check_rtol(rtol: float) -> float:
    """Relative tolerance of the time integration, 1e-13 <= rtol <= 1e-3."""
    rtol = positive("rtol", rtol)
    if not 1e-13 <= rtol <= 1e-3:
        raise ValueError(f"rtol = {rtol!r} is outside the allowed range 1e-13 <= rtol <= 1e-3")
    return rtol


#: the solve_ivp methods allowed for the time integration.
METHODS = ("BDF", "LSODA", "Radau")


def check_method(method: str) -> str:
    """One of :data:`METHODS`."""
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is outside the allowed range {METHODS}")
    return method


def check_times(T: float, t_end: float | None, dt: float | None) -> tuple[float, float | None]:
    """Last output time (default the crossing time T) and the output interval
    (None or 0 < dt <= T/2)."""
    t_end = T if t_end is None else positive("t_end", t_end)
    if dt is not None:
        dt = positive("dt", dt)
        if dt > T / 2:
            raise ValueError(f"dt = {dt!r} is outside the allowed range "
                             f"0 < dt <= L/(2 v) = {T / 2:g}")
    return t_end, dt
