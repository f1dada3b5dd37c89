"""Roots of the characteristic function D of :mod:`~pviaduct_lite.periodic.stability`
(issue 17, chapter 10): Muller's method from three points, the secant method from a
good estimate, and the polish of a root found at a coarser truncation.

``fv`` is any object with ``characteristic(model, sigma)`` (a
:class:`~pviaduct_lite.periodic.stability.FreeVibration`); sigma in rad/s, growth
rates in 1/s.
"""

from __future__ import annotations

import numpy as np

#: the fastest growth a root search follows (1/s): a multiplier e^{20 L / v} per span,
#: far beyond any crossing's; an iterate below it has left the physics (and further
#: down the window's factor e^{eps t} overflows)
MAX_GROWTH = 20.0


def refine_root(fv, model: str, sigma0: complex, step: float = 0.3,
                tol: float = 1e-8, max_iter: int = 30,
                start: tuple[list, list] | None = None) -> complex:
    """A root of D near ``sigma0`` by Muller's method (D is analytic below the real
    axis), from sigma0 +- step and sigma0 + 0.2 i step, or from ``start`` (three
    points and D there, e.g. of the counting line); raises ValueError if it does not
    converge, leaves the lower half-plane or goes deeper than :data:`MAX_GROWTH`."""
    if start is None:
        x = [complex(sigma0) + step, complex(sigma0) - step, complex(sigma0) + 0.2j * step]
        f = [fv.characteristic(model, s) for s in x]
    else:
        x, f = [complex(z) for z in start[0]], [complex(z) for z in start[1]]
    for _ in range(max_iter):
        h1, h2 = x[1] - x[0], x[2] - x[1]
        d1, d2 = (f[1] - f[0]) / h1, (f[2] - f[1]) / h2
        a = (d2 - d1) / (h2 + h1)
        b = a * h2 + d2
        disc = np.sqrt(b * b - 4 * a * f[2])
        den = b + disc if abs(b + disc) >= abs(b - disc) else b - disc
        dx = -2 * f[2] / den
        new = x[2] + dx
        if not new.imag < 0:
            raise ValueError(f"Muller's iteration from {sigma0:.6g} left the lower half-plane "
                             f"({new:.6g}): no growing root there")
        if -new.imag > MAX_GROWTH:
            raise ValueError(f"Muller's iteration from {sigma0:.6g} went below "
                             f"Im sigma = -{MAX_GROWTH:g} 1/s ({new:.6g})")
        x, f = [x[1], x[2], new], [f[1], f[2], fv.characteristic(model, new)]
        if abs(dx) < tol * max(1.0, abs(new)):
            return new
    raise ValueError(f"Muller's iteration from {sigma0:.6g} did not converge in {max_iter} steps")


def secant_root(fv, model: str, sigma0: complex, h: float,
                tol: float = 1e-3, max_iter: int = 12) -> complex:
    """A root of D near a good estimate ``sigma0`` by the secant method from sigma0 and
    sigma0 + h (two evaluations fewer than Muller's start: the polish of a root found
    at a coarser truncation); ValueError if it does not converge or leaves the lower
    half-plane.  It returns the last evaluated iterate once the next step is shorter
    than ``tol`` (rad/s): the secant converges superlinearly, so that step bounds the
    iterate's error.  1e-3 rad/s (a growth rate to 1e-3 1/s, a frequency to 2e-4 Hz) is
    the window's error of the polish (1e-3 1/s at 64 s against 128 s) and a fiftieth of the
    truncation's in N (the stability chapter)."""
    x0, x1 = complex(sigma0), complex(sigma0) + h
    f0, f1 = fv.characteristic(model, x0), fv.characteristic(model, x1)
    for _ in range(max_iter):
        if f1 == f0:
            return x1
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if not 0 < -x2.imag <= MAX_GROWTH:
            raise ValueError(f"the secant iteration from {sigma0:.6g} left the range "
                             f"-{MAX_GROWTH:g} <= Im sigma < 0 ({x2:.6g}): no growing "
                             "root there")
        if abs(x2 - x1) < tol:
            return x1              # evaluated (its coefficients kept), within tol of x2
        x0, f0, x1, f1 = x1, f1, x2, fv.characteristic(model, x2)
    raise ValueError(f"the secant iteration from {sigma0:.6g} did not converge in "
                     f"{max_iter} steps")


def polish_root(fv, model: str, sigma0: complex, scale: float) -> complex:
    """A root of D near ``sigma0``, a root of a coarser setting: the secant method with
    a step 0.02 ``scale`` (rad/s), and where it fails (D turning fast enough near the
    root to throw the secant off) Muller's iteration from the same start."""
    try:
        return secant_root(fv, model, sigma0, h=0.02 * scale)
    except ValueError:
        return refine_root(fv, model, sigma0, step=0.1 * scale, tol=1e-5)
