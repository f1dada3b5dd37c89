"""The vehicle's free vibration on the infinite periodic viaduct: where a steady crossing
exists (issue 17, chapter 10).

Without the wave and the weight, eqs. 7-11 are homogeneous.  On the periodic viaduct a
free vibration is a Floquet motion along the path: the force on the viaduct is

    f(tau) = e^{i sigma tau} sum_k f_k e^{i Omega_k tau},     Omega_k = 2 pi k v / L,

with a complex exponent sigma, and it repeats from span to span times e^{i sigma T},
T = L / v.  Its condition is the interaction system of eqs. 7-11 with psi' replaced by
sigma and no right-hand side, A(sigma) f = 0 (:func:`~.interaction.interaction_matrix`),
the unit-load coefficients c[j, k](sigma) being those of loads e^{i (sigma + Omega_j) tau}
(eq. 3 at a complex psi').  So sigma is a root of the infinite (Hill) determinant

    D(sigma) = det A(sigma) / det A_0(sigma),

normalised by the vehicle on a rigid path (A_0: c = 0), whose roots (the vehicle's own
frequencies, shifted by the harmonics) are real or, with the suspension's damper, above
the real axis.  With e^{i sigma t} a motion grows where Im sigma < 0, by the Floquet
multiplier |e^{i sigma T}| = e^{-Im sigma T} per span; there the causal unit-load
responses are analytic, and eq. 3 is evaluated on the line Im omega = Im sigma (the
exponential window of chapter 5, eps = -Im sigma, keeps the wavenumbers real).  A
window of n_freq dt seconds resolves growth rates down to a few times 1 / (n_freq dt).

:func:`characteristic` evaluates D; :func:`winding` (:func:`windings` for several
vehicle models along one line) counts its roots below a line Im sigma = -eps by the
argument principle over one period Omega_1 of Re sigma (D is periodic in Re sigma up to
the truncation in N), with the rigid-path poles removed
(:func:`~pviaduct_lite.periodic.rigid_path.deflation`) and the roots reached on the way
divided out (:mod:`~pviaduct_lite.periodic.counting`);
:func:`~pviaduct_lite.periodic.roots.refine_root` (Muller),
:func:`~pviaduct_lite.periodic.roots.secant_root` and
:func:`~pviaduct_lite.periodic.roots.polish_root` reach a root;
:func:`least_stable_of` turns the count and the roots into a verdict.  The verdict of a
crossing, with its numerics, is :mod:`~pviaduct_lite.periodic.crossing_stability`.

SI units (rad/s, 1/s, m, N).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..model.parameters import Parameters
from .cell import build_cell
from .counting import count_line, periodic_distance
from .frequency_integral import BATCH, contact_responses
from .interaction import interaction_matrix
from .receptance import MovingLoadCell
from .rigid_path import deflation, rigid_path_frequencies
from .roots import (ACCEPT_STEPS, COUNT_TOL, DISTINCT, MAX_GROWTH,  # noqa: F401 (API)
                    muller, polish_root, polish_tolerance, refine_root, secant_root)
from .sampling import fourier_samples, harmonics_for, path_coefficients, path_frequencies, sampling


@dataclass
class FreeVibration:
    """The unit-load solver of one plane and the harmonics of the free motion."""

    p: Parameters
    plane: str
    solver: MovingLoadCell
    j: NDArray
    path: str
    _last: tuple = field(default=(), repr=False, compare=False)

    @classmethod
    def build(cls, p: Parameters, plane: str, path: str = "integral") -> "FreeVibration":
        """The Floquet cell of ``plane`` and the harmonics of ``p.n_harmonics``; ``path``
        as in :func:`~.coupling.vehicle_response` ('integral' or 'samples')."""
        if path not in ("integral", "samples"):
            raise ValueError(f"path = {path!r}; use 'integral' or 'samples'")
        cell = build_cell(p, plane)
        solver = MovingLoadCell(cell, stride=p.dt_elements, with_end=True)
        # the frequency blocks of one line (Im sigma) are kept: a refinement of the
        # counting line, or a second call on it, reuses them
        solver.keep_parts = -(-p.n_freq // BATCH)
        j = harmonics_for(p.n_harmonics, sampling(p).samples_per_span)
        return cls(p, plane, solver, j, path)

    def coefficients(self, sigma: complex) -> NDArray:
        """c[j, k](sigma), m/N: coefficient k of the contact response to the growing unit
        load e^{i (sigma + Omega_j) tau} (eq. 3 on the line Im omega = Im sigma < 0)."""
        if self._last and self._last[0] == complex(sigma):
            return self._last[1]
        c = self.coefficients_on_line([sigma])[0]
        self._last = (complex(sigma), c)
        return c

    def coefficients_on_line(self, sigmas) -> list[NDArray]:
        """c[j, k] at several sigma of one line Im sigma = -eps: one frequency integral,
        the cell's frequency-only part shared by all of them."""
        sigmas = [complex(z) for z in sigmas]
        for z in sigmas:
            if not z.imag < 0:
                raise ValueError(f"sigma = {z:.6g} rad/s: Im sigma must be < 0 (a growing "
                                 "motion; the causal responses are analytic only there)")
        eps = -sigmas[0].imag
        if any(not np.isclose(-z.imag, eps, rtol=1e-12, atol=0.0) for z in sigmas):
            raise ValueError("coefficients_on_line: every sigma must share Im sigma")
        p = self.p
        crs = contact_responses(p, self.plane, [(self.j, z, False) for z in sigmas],
                                eps=eps, cell_solver=self.solver)
        out = []
        for z, cr in zip(sigmas, crs):
            if self.path == "integral":
                c = path_coefficients(cr.chi, cr.t, z, p.v, p.L, self.j)
            else:
                c = fourier_samples(cr.chi[:-1], cr.t[:-1], z, p.v, p.L, self.j)
            out.append(c.T)
        return out

    def characteristic(self, model: str, sigma: complex) -> complex:
        """D(sigma) = det A(sigma) / det A_0(sigma) of the vehicle ``model``."""
        return self._determinant(model, self.coefficients(sigma), complex(sigma))

    def characteristics(self, model: str, sigmas) -> list[complex]:
        """D at several sigma of one line (:meth:`coefficients_on_line`)."""
        return self.characteristics_of((model,), sigmas)[model]

    def characteristics_of(self, models, sigmas) -> dict[str, list[complex]]:
        """D of several vehicle models at the sigma of one line: the unit-load
        coefficients do not depend on the vehicle, so one integral serves all."""
        out: dict[str, list[complex]] = {m: [] for m in models}
        for z, c in zip(sigmas, self.coefficients_on_line(sigmas)):
            for m in models:
                out[m].append(self._determinant(m, c, complex(z)))
        return out

    def _determinant(self, model: str, c: NDArray, sigma: complex) -> complex:
        om = path_frequencies(self.j, self.p.v, self.p.L) + sigma
        A = interaction_matrix(self.p, model, c, om)
        A0 = interaction_matrix(self.p, model, np.zeros((len(om), len(om))), om)
        sign, logdet = np.linalg.slogdet(np.linalg.solve(A0, A))
        return complex(sign * np.exp(logdet))

    def mode(self, model: str, sigma: complex) -> tuple[NDArray, NDArray]:
        """The free motion at a root sigma: the frequencies sigma + Omega_k (rad/s) the
        vehicle feels and the force coefficients f_k (N, unit largest), the null vector
        of A(sigma) (its right singular vector of the smallest singular value)."""
        om = path_frequencies(self.j, self.p.v, self.p.L) + complex(sigma)
        A = interaction_matrix(self.p, model, self.coefficients(sigma), om)
        f = np.linalg.svd(A)[2][-1].conj()[:len(om)]
        return om, f / np.abs(f).max()


def characteristic(p: Parameters, plane: str, model: str, sigma: complex,
                   path: str = "integral") -> complex:
    """D(sigma) of the vehicle ``model`` on the viaduct of ``p`` in ``plane`` (one-off;
    build a :class:`FreeVibration` to evaluate many sigma)."""
    return FreeVibration.build(p, plane, path).characteristic(model, sigma)


def winding(fv: FreeVibration, model: str, eps: float, n_points: int = 12,
            max_points: int = 400) -> tuple[int, NDArray, NDArray]:
    """The number of roots of D below the line Im sigma = -eps (growth faster than eps,
    1/s), by the argument principle over one period of Re sigma in [0, Omega_1): minus
    the winding of D along the line (the region below is on its right), the line deep
    below holding none.  The line is sampled at ``n_points``; where log D changes by
    more than pi/2 between neighbours, in its phase or its modulus (a root near the
    line turns the phase or dips |D| there), the root is divided out or the line
    refined (:func:`~pviaduct_lite.periodic.counting.count_line`; up to
    ``max_points``, else ValueError).  Returns (count, sigma on the line, g D there)."""
    out = windings(fv, (model,), eps, n_points, max_points)[model]
    if isinstance(out, str):
        raise ValueError(out)
    return out


def windings(fv: FreeVibration, models, eps: float, n_points: int = 12,
             max_points: int = 400) -> dict:
    """:func:`winding` of several vehicle models along one line, refined jointly (each
    new point serves them all), the roots reached on the way divided out
    (:func:`~pviaduct_lite.periodic.counting.count_line`).  Per model (count, sigma,
    g D), or the reason (str) why its count is not decided."""
    out = count_line(fv, models, eps, n_points, max_points)
    return {m: x if isinstance(x, str) else x[:3] for m, x in out.items()}


#: the largest relative change of the growth rate from the count's truncation to the
#: polish's (N / 2 to N) that a verdict accepts: where the growth converges as 1/N (the
#: stability chapter) the change from N / 2 to N estimates the error left at N, and
#: the time-domain check asks for 20 %
MAX_TRUNCATION_CHANGE = 0.2


def multiplier(p: Parameters, sigma: complex) -> float:
    """|e^{i sigma T}| = e^{-Im sigma L / v}: the growth of the free motion per span."""
    return float(np.exp(-complex(sigma).imag * p.L / p.v))


@dataclass
class LeastStable:
    """The least stable free vibration of one vehicle and plane (SI units).

    ``verdict`` is 'stable' (no root below the line Im sigma = -``eps``), 'unstable'
    (roots below it; the most unstable found) or 'undecided' (the argument principle
    counts roots below the line that Muller's iteration did not reach, or a root lies
    on the line within its resolution: ``reason`` says which; ``count`` is then -1 if
    the line could not be resolved).  ``sigma`` is
    that root (rad/s; None if none), ``growth_rate`` -Im sigma (1/s; 0 if none),
    ``multiplier`` per span, ``frequency`` Re sigma / 2 pi (Hz, modulo v / L);
    ``count`` the roots below the line in one period, ``roots`` those reached."""

    verdict: str
    sigma: complex | None
    growth_rate: float
    multiplier: float
    frequency: float
    count: int
    eps: float
    roots: list[complex]
    reason: str = ""

    @property
    def stable(self) -> bool:
        return self.verdict == "stable"

    def as_dict(self) -> dict:
        """JSON-friendly: ``stable`` is true, false or None (undecided)."""
        return {"verdict": self.verdict,
                "stable": None if self.verdict == "undecided" else self.stable,
                "multiplier": self.multiplier, "growth_rate": self.growth_rate,
                "frequency": None if self.sigma is None else self.frequency,
                "sigma": None if self.sigma is None else [self.sigma.real, self.sigma.imag],
                "roots_below_line": self.count, "line_eps": self.eps,
                "reason": self.reason}


def least_stable(fv: FreeVibration, model: str, eps: float = 0.1, n_points: int = 12,
                 polish: FreeVibration | None = None) -> LeastStable:
    """:func:`least_stable_of` for one vehicle model."""
    return least_stable_of(fv, (model,), eps, n_points, polish)[model]


def least_stable_of(fv: FreeVibration, models, eps: float = 0.1, n_points: int = 12,
                    polish: FreeVibration | None = None) -> dict[str, LeastStable]:
    """Count the roots below Im sigma = -``eps`` (:func:`windings`, one line for all
    ``models``; the roots it divides out are reached) and reach the others by Muller's
    iteration from the line's local minima of |D| (deepest first) and from the
    vehicle's rigid-path frequencies moved into the period (put ``2 eps`` below the
    axis), until the counted number is reached.  With ``polish`` (a FreeVibration of
    the same viaduct at finer numerics) the least stable root is then refined there
    (:func:`~pviaduct_lite.periodic.roots.polish_root`, from the count's slope D'), and
    the verdict is that of the polished root: a
    growth it puts at or under ``eps`` is 'undecided' (the two truncations disagree
    about a root within the line's resolution).  ``eps`` is the resolution: a slower
    growth (multiplier below e^{eps T} per span) is not told from decay."""
    lines = count_line(fv, models, eps, n_points)
    return {m: _verdict(fv, m, eps, n_points, lines[m], polish) for m in models}


def _verdict(fv, model, eps, n_points, line, polish) -> LeastStable:
    if isinstance(line, str):          # a root on the line, or D not periodic
        return LeastStable("undecided", None, 0.0, 1.0, float("nan"), -1, eps, [],
                           reason=line)
    count, sig, d, reached = line
    if count == 0:
        return LeastStable("stable", None, 0.0, 1.0, float("nan"), 0, eps, [])
    slopes = _reach(fv, model, eps, n_points, count, sig, d, reached)
    roots = list(slopes)
    if not roots:
        return LeastStable("undecided", None, 0.0, 1.0, float("nan"), count, eps, [],
                           reason=f"{count} root(s) counted below Im sigma = -{eps:g} "
                                  "that no Muller iteration reached")
    best = min(roots, key=lambda z: z.imag)
    final = fv if polish is None else polish
    if polish is not None:
        counted = best
        try:
            best = polish_root(polish, model, best, scale=max(abs(best.imag), eps),
                               slope=slopes[best][0], curvature=slopes[best][1])
        except ValueError as err:
            return LeastStable("undecided", None, 0.0, 1.0, float("nan"), count, eps,
                               roots, reason=f"the root {best:.6g} counted at N = "
                               f"{fv.p.n_harmonics} is not found at N = "
                               f"{polish.p.n_harmonics}: {err}")
        if not -best.imag > eps:
            return LeastStable("undecided", None, 0.0, 1.0, float("nan"), count, eps,
                               roots, reason=f"the root counted below Im sigma = -{eps:g} "
                               f"lies at {best:.6g} at N = {polish.p.n_harmonics}: within "
                               "the line's resolution")
        n_c, n_f = fv.p.n_harmonics, polish.p.n_harmonics
        change = abs(best.imag - counted.imag) / abs(best.imag)
        if n_c < n_f and change > MAX_TRUNCATION_CHANGE:
            return LeastStable("undecided", None, 0.0, 1.0, float("nan"), count, eps,
                               roots, reason=f"the growth rate moves from "
                               f"{-counted.imag:.4g} 1/s at N = {n_c} to {-best.imag:.4g} "
                               f"1/s at N = {n_f} ({change:.0%}): not converged in N (a "
                               "series converging as 1/N has about that error left at "
                               f"N = {n_f}; a stiff contact, the joint's step)")
    # the mode's harmonics at the last sigma evaluated (its coefficients kept), where
    # that lies within the polish's last step of the root (the harmonic of the largest
    # force coefficient does not change over so short a step)
    last = getattr(final, "_last", ())
    near = ACCEPT_STEPS * polish_tolerance(max(abs(best.imag), eps))
    at = last[0] if last and abs(last[0] - best) < near else best
    om, f = final.mode(model, at)
    k = int(np.argmax(np.abs(f)))
    om1 = 2 * np.pi * fv.p.v / fv.p.L
    return LeastStable("unstable", best, float(-best.imag), multiplier(fv.p, best),
                       float(abs(om[k].real - at.real + best.real) / (2 * np.pi)),
                       count, eps,
                       [complex(z.real % om1, z.imag) for z in roots])


def _reach(fv, model, eps, n_points, count, sig, d, reached) -> dict[complex, tuple]:
    """Up to ``count`` distinct roots below the line, {root: (D', |D'' / 2 D'|) there at
    this setting}: those the count reached, then by Muller from the seeds."""
    om1 = 2 * np.pi * fv.p.v / fv.p.L
    roots: dict[complex, tuple] = dict(reached[:count])
    if len(roots) >= count:
        return roots
    a = np.abs(d)
    n = len(a) - 1              # the line's last point is its first moved by Omega_1
    minima = sorted((i for i in range(n) if a[i] <= a[i - 1 if i else n - 1]
                     and a[i] <= a[i + 1]), key=lambda i: a[i])
    rigid = [w.real % om1 for w in rigid_path_frequencies(fv.p, model)]
    # D itself on the line (the count's values carry the deflation factor g)
    d_line = np.asarray(d) / deflation(fv.p, model, sig)
    seeds = [(sig[i].real, i) for i in minima] + [(x, None) for x in rigid] \
        + [(om1 - x, None) for x in rigid]
    for r, i in seeds:
        if len(roots) >= count:
            break
        # from a minimum, first Muller from the line's three points about it (the
        # first point's two right neighbours: the line is periodic in Re sigma only up
        # to the truncation), no new evaluation to start; then (or else) from three new
        # points 2 eps below
        starts = [None]
        if i is not None:
            near = [i - 1, i + 1, i] if i > 0 else [2, 1, 0]
            starts.insert(0, ([sig[q] for q in near], [d_line[q] for q in near]))
        # to COUNT_TOL: a start for the polish at N
        found = None
        for start in starts:
            try:
                found = muller(fv, model, complex(r, -2 * eps),
                               step=0.1 * om1 / n_points, tol=COUNT_TOL, start=start)
                break
            except ValueError:
                continue
        if found is None:
            continue
        root, slope = complex(found[0].real % om1, found[0].imag), found[1]
        curv = float(abs(found[2] / slope))
        if root.imag < -eps and not any(periodic_distance(root, q, om1) < DISTINCT * om1
                                        for q in roots):
            roots[root] = (slope, curv)
            # the mirror -conj(root) of a real system (exact where the harmonics are
            # symmetric, to the truncation's asymmetry where 2N = n_s): same growth
            mirror = complex(-root.real % om1, root.imag)
            if len(roots) < count and periodic_distance(mirror, root, om1) > DISTINCT * om1:
                roots[mirror] = (-slope.conjugate(), curv)
    return roots
