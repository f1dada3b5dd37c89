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

#: the polish's tolerance (:func:`polish_root`): 1e-3 rad/s or 0.5 % of the growth
#: rate, whichever is larger.  The window's own error is about 1e-3 1/s (64 s against
#: 128 s, the stability chapter), the truncation's at N = 30 about 10 % of the growth
#: (from N / 2 to N), the time-domain check's tolerance 20 %: a step of 0.5 % is
#: a twentieth of the truncation's, and the iterate returned lies closer still
POLISH_TOL, POLISH_REL = 1e-3, 5e-3


#: Muller's tolerance at the count's truncation (relative, above 1 rad/s): its root
#: starts the polish at N, which moves it by per cent (the truncation), and is compared
#: with the polished one (a 20 % rule).  Muller's order 1.84 puts the returned iterate
#: far closer than its last step: from the count's Muller at the paper's example, a
#: step of 5e-4 returns an iterate 5e-7 from the root
COUNT_TOL = 1e-3

#: two roots reached closer than this fraction of Omega_1 are one root reached twice
DISTINCT = 1e-3

#: the secant's first iterate stands without its evaluation only where its step is
#: below this many tolerances (:func:`secant_root`); the verdict's mode is then taken
#: within as many tolerances of the root
ACCEPT_STEPS = 5


def polish_tolerance(scale: float) -> float:
    """The secant's tolerance of :func:`polish_root` (rad/s) for a growth ``scale`` (1/s)."""
    return max(POLISH_TOL, POLISH_REL * abs(scale))


def refine_root(fv, model: str, sigma0: complex, step: float = 0.3,
                tol: float = 1e-8, max_iter: int = 30,
                start: tuple[list, list] | None = None) -> complex:
    """A root of D near ``sigma0`` by Muller's method (D is analytic below the real
    axis), from sigma0 +- step and sigma0 + 0.2 i step, or from ``start`` (three
    points and D there, e.g. of the counting line); raises ValueError if it does not
    converge, leaves the lower half-plane or goes deeper than :data:`MAX_GROWTH`.
    It returns the next iterate once the step to it is shorter than ``tol`` relative
    (to max(1, |sigma|)), without evaluating D there (Muller's order 1.84 makes that
    step a bound of the error)."""
    return muller(fv, model, sigma0, step, tol, max_iter, start)[0]


def muller(fv, model: str, sigma0: complex, step: float = 0.3, tol: float = 1e-8,
           max_iter: int = 30, start: tuple[list, list] | None = None
           ) -> tuple[complex, complex, complex]:
    """:func:`refine_root`, with the slope D'(root) and the half curvature D''(root) / 2
    of Muller's last parabola (the start of a polish at another truncation,
    :func:`polish_root`)."""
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
        if abs(dx) < tol * max(1.0, abs(new)):
            return new, b + 2 * a * dx, a
        x, f = [x[1], x[2], new], [f[1], f[2], fv.characteristic(model, new)]
    raise ValueError(f"Muller's iteration from {sigma0:.6g} did not converge in {max_iter} steps")


def secant_root(fv, model: str, sigma0: complex, h: float,
                tol: float = 1e-3, max_iter: int = 12,
                slope: complex | None = None, curvature: float | None = None) -> complex:
    """A root of D near a good estimate ``sigma0`` by the secant method from sigma0 and
    sigma0 + h, or, given ``slope`` (D' at sigma0 of a nearby function, e.g. the root's
    at a coarser truncation: Muller's last parabola), from sigma0 and the Newton step
    sigma0 - D(sigma0) / slope, which lands within the slope's relative error of the
    step (the polish of a root found at a coarser truncation, two evaluations fewer
    than Muller's start); ValueError if it does not converge or leaves the lower
    half-plane.  Once the next step is shorter than ``tol`` (rad/s) it returns that
    next iterate, not evaluated: the secant converges superlinearly, so the step
    bounds the error of the last evaluated iterate, and the next is closer still.
    The polish's tolerance is :func:`polish_tolerance` (:data:`POLISH_TOL`: a growth
    rate to 1e-3 1/s, a frequency to 2e-4 Hz, or 0.5 % of the growth).

    ``curvature`` (|D'' / 2 D'| near the root, 1/(rad/s), e.g. of the coarser
    truncation) lets the first secant iterate x2 stand without its evaluation: the
    secant's error is e2 = |D'' / 2 D'| e0 e1 to leading order (e0, e1 the errors of the
    two evaluated points, about |x2 - x0| and |x2 - x1|), and x2 is returned where that
    estimate lies below tol / 2 and the step |x2 - x1| below 5 tol (a curvature off by
    a factor of ten cannot then pass an iterate worse than 5 tol)."""
    x0 = complex(sigma0)
    f0 = fv.characteristic(model, x0)
    x1 = x0 + h
    if slope is not None and slope != 0:
        newton = x0 - f0 / complex(slope)
        # a step no longer than the growth itself (the truncation moves it by per cent)
        short = abs(newton - x0) <= max(abs(x0.imag), 50 * abs(h))
        if 0 < -newton.imag <= MAX_GROWTH and short:
            x1 = newton
    f1 = fv.characteristic(model, x1)
    for _ in range(max_iter):
        if f1 == f0:
            return x1
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if not 0 < -x2.imag <= MAX_GROWTH:
            raise ValueError(f"the secant iteration from {sigma0:.6g} left the range "
                             f"-{MAX_GROWTH:g} <= Im sigma < 0 ({x2:.6g}): no growing "
                             "root there")
        if abs(x2 - x1) < tol:
            return x2
        if (curvature is not None and abs(x2 - x1) < ACCEPT_STEPS * tol
                and curvature * abs(x2 - x0) * abs(x2 - x1) < 0.5 * tol):
            return x2
        curvature = None           # the estimate serves the first iterate only
        x0, f0, x1, f1 = x1, f1, x2, fv.characteristic(model, x2)
    raise ValueError(f"the secant iteration from {sigma0:.6g} did not converge in "
                     f"{max_iter} steps")


def polish_root(fv, model: str, sigma0: complex, scale: float,
                slope: complex | None = None, curvature: float | None = None) -> complex:
    """A root of D near ``sigma0``, a root of a coarser setting (``slope``, ``curvature``:
    D' and |D'' / 2 D'| there at that setting): the secant method (:func:`secant_root`,
    a first step 0.02 ``scale`` rad/s without a slope), and where it fails (D turning
    fast enough near the root to throw the secant off) Muller's iteration from the
    same start."""
    try:
        return secant_root(fv, model, sigma0, h=0.02 * scale, slope=slope,
                           curvature=curvature, tol=polish_tolerance(scale))
    except ValueError:
        return refine_root(fv, model, sigma0, step=0.1 * scale, tol=1e-5)
