"""Counting the roots of the characteristic function D below a line (issue 17, chapter
10): the argument principle along Im sigma = -eps over one period of Re sigma, with
the roots found on the way divided out.

D (:class:`~pviaduct_lite.periodic.stability.FreeVibration`) is periodic in Re sigma
with period Omega_1 = 2 pi v / L and tends to 1 deep below the axis, so minus its
winding along the line counts its roots below.  The winding is read off samples of
the line, which must resolve the turns of log D; a root near the line turns it fast.
Two remedies, both exact for the count:

* *Divide the root out.*  Muller's iteration from the line's points about a fast
  interval reaches the root r that turns it; the periodic factor
  g_r(sigma) = 1 - e^{-i (sigma - r) T} (T = L / v) has the same zero in every period
  and tends to 1 deep below, so D / g_r turns slowly there and winds by one turn less
  where r lies below the line (none where it lies above).  The count is then the
  divided roots below the line plus minus the winding of D / prod g_r.  The mirror
  -conj(r) of a real system is divided out with it (to the truncation's asymmetry).
  A divided point that is no root leaves a pole of D / prod g_r that the argument
  principle counts with the opposite sign: the count stays exact, whatever the
  estimates, wherever the samples resolve D / prod g_r.
* *Refine the line* by halving the fast intervals (a root within Muller's tolerance of
  the line, or none reached).

SI units (rad/s, 1/s).
"""

from __future__ import annotations

import numpy as np

from .rigid_path import deflation, periodic_factor
from .roots import COUNT_TOL, DISTINCT, muller

#: a reached root closer to the line than this fraction of eps is not divided out:
#: which side it lies on is then the refined line's to tell (Muller's step at its
#: tolerance, COUNT_TOL, is up to some 1e-2 rad/s, its iterate far closer)
NEAR_LINE = 0.05

#: Muller iterations from one fast interval of the count (each one evaluation of D
#: off the line, two to three times a line point's cost) before it is left to
#: refinement
COUNT_MULLER_ITER = 5

#: Muller starts from a fast interval only once the line has been halved there this
#: many times: on the first samples (spacing Omega_1 / 11) a root 0.06 1/s under the
#: line turns the phase within one interval, and a parabola through three points so
#: far apart does not find it (the paper's example, out-of-plane: six evaluations
#: lost per attempt); two halvings bring the spacing down to a few times that depth
MIN_HALVINGS = 2


def periodic_distance(a: complex, b: complex, period: float) -> float:
    """|a - b| with Re taken modulo ``period`` (rad/s)."""
    dx = (a.real - b.real) % period
    return float(np.hypot(min(dx, period - dx), a.imag - b.imag))


class _Divided:
    """g D / prod g_r (the rigid-path deflation g, the divided roots r) as a
    characteristic for Muller's iteration."""

    def __init__(self, fv, roots):
        self.fv, self.roots = fv, list(roots)
        self.T = fv.p.L / fv.p.v

    def factor(self, model, sigma):
        """g / prod g_r at sigma."""
        return deflation(self.fv.p, model, sigma) / periodic_factor(self.T, self.roots, sigma)

    def characteristic(self, model, sigma):
        return complex(self.fv.characteristic(model, sigma) * self.factor(model, sigma))


def count_line(fv, models, eps: float, n_points: int = 12, max_points: int = 400,
               divide: bool = True) -> dict:
    """The count of :func:`~pviaduct_lite.periodic.stability.windings` with the roots
    reached on the way (module doc).  Per model (count, sigma on the line, g D there,
    the reached roots below the line with D' and |D'' / 2 D'| there from Muller's last
    parabola, [(r, (D'(r), |D'' / 2 D'|(r)))]), or the reason (str) why its count is
    not decided; the reached roots come first, then the mirrors divided out with
    them.  ``divide=False``: refinement only."""
    if not eps > 0:
        raise ValueError(f"eps = {eps} must be > 0 (1/s)")
    models = tuple(models)
    om1 = 2 * np.pi * fv.p.v / fv.p.L
    T = fv.p.L / fv.p.v
    sr = list(np.linspace(0.0, om1, n_points))
    spacing = om1 / (n_points - 1) / 2 ** MIN_HALVINGS
    d = {m: list(x) for m, x in _on_line(fv, models, sr, eps).items()}
    found: dict[str, list] = {m: [] for m in models}       # (r, slope, reached)
    tried: dict[str, list] = {m: [] for m in models}       # Re sigma of tried intervals
    why: dict[str, str] = {}
    while True:
        coarse: set[int] = set()
        divided = False
        for m in models:
            if m in why:
                continue
            arr = np.array(d[m]) / periodic_factor(T, [f[0] for f in found[m]],
                                               np.array(sr) - 1j * eps)
            if not np.all(np.isfinite(arr)) or np.any(arr == 0):
                why[m] = (f"D vanishes or is not finite on the line Im sigma = -{eps:g}: "
                          "a root lies on it within its resolution (move the line)")
                continue
            # |Delta log D| between neighbours, its phase and its modulus: a root close
            # to the line shows as a turn of the phase or as a dip of |D| (the phase
            # turn can be offset by the deflation's own), either must be resolved
            steps = np.abs(np.log(arr[1:] / arr[:-1]))
            fast = [int(i) for i in np.argsort(-steps) if steps[i] > np.pi / 2]
            coarse.update(fast)
            if divide and fast and not divided:
                fine = [i for i in fast if sr[i + 1] - sr[i] < 1.01 * spacing]
                divided = _divide(fv, m, eps, sr, arr, fine, found[m], tried[m], om1)
        if divided:
            continue
        if not coarse:
            break
        if len(sr) + len(coarse) > max_points:
            for m in models:
                why.setdefault(m, f"the phase of D along Im sigma = -{eps:g} is not "
                                  f"resolved with {max_points} points: a root lies "
                                  "within the line's resolution (move the line)")
            break
        idx = sorted(coarse)
        mids = [0.5 * (sr[i] + sr[i + 1]) for i in idx]
        new = _on_line(fv, models, mids, eps)
        for n, i in enumerate(idx[::-1]):
            sr.insert(i + 1, mids[len(idx) - 1 - n])
            for m in models:
                d[m].insert(i + 1, new[m][len(idx) - 1 - n])
    out: dict = {}
    for m in models:
        if m in why:
            out[m] = why[m]
            continue
        # the roots reached first, then the mirrors (estimates to the truncation's
        # asymmetry): the count's reached roots in that order
        below = [(r, s) for r, s, hit in sorted(found[m], key=lambda f: not f[2])
                 if r.imag < -eps]
        d_arr = np.array(d[m])
        dd = d_arr / periodic_factor(T, [f[0] for f in found[m]], np.array(sr) - 1j * eps)
        turns = np.sum(np.angle(dd[1:] / dd[:-1])) / (2 * np.pi)
        count = int(round(-turns)) + len(below)
        if abs(turns - round(turns)) > 0.1 or count < 0:
            out[m] = (f"the winding {turns:.3f} along Im sigma = -{eps:g} is not a "
                      "count (a non-negative integer): D is not periodic in Re sigma "
                      "at this truncation, or the frequency sum is not converged on "
                      "the line (raise n_harmonics, or the window against 1 / eps)")
            continue
        out[m] = (count, np.array(sr) - 1j * eps, d_arr, below)
    return out


def _divide(fv, m, eps, sr, arr, fast, found, tried, om1) -> bool:
    """Muller from the line's points about the fastest untried interval of model m; a
    root reached (not within NEAR_LINE eps of the line) and its mirror join ``found``.
    True if the line's values changed (a root divided out)."""
    n = len(sr) - 1
    for i in fast:
        if any(sr[i] <= x <= sr[i + 1] for x in tried):
            continue
        tried.append(0.5 * (sr[i] + sr[i + 1]))
        # three points about the interval, the smaller |D| last (Muller steps from it)
        third = i - 1 if i > 0 else i + 2
        if i + 2 <= n and (i == 0 or abs(arr[i + 2]) < abs(arr[i - 1])):
            third = i + 2
        pts = sorted([i, i + 1], key=lambda q: -abs(arr[q]))
        near = [third] + pts
        start = ([sr[q] - 1j * eps for q in near], [arr[q] for q in near])
        divided = _Divided(fv, [f[0] for f in found])
        try:
            r, slope, half = muller(divided, m, complex(sr[near[-1]], -eps),
                                    tol=COUNT_TOL, max_iter=COUNT_MULLER_ITER,
                                    start=start)
        except ValueError:
            continue
        if abs(r.imag + eps) < NEAR_LINE * eps:
            continue
        r = complex(r.real % om1, r.imag)
        if any(periodic_distance(r, f[0], om1) < DISTINCT * om1 for f in found):
            continue
        # the slope and curvature of D itself: Muller ran on F = h D, h = g / prod g_r,
        # so at the root D' = F' / h and D'' / 2 D' = F'' / 2 F' - h' / h
        def h(z):
            return complex(divided.factor(m, z))
        dz = 1e-6 * max(1.0, abs(r))
        log_dh = (h(r + dz) - h(r - dz)) / (2 * dz * h(r))
        d1 = complex(slope / h(r))
        curv = float(abs(half / slope - log_dh))
        found.append((r, (d1, curv), True))
        mirror = complex(-r.real % om1, r.imag)
        if periodic_distance(mirror, r, om1) > 1e-2 * om1:
            # D(-conj s) = conj D(s): D'(mirror) = -conj D'(r), the same |D'' / 2 D'|
            found.append((mirror, (-d1.conjugate(), curv), False))
        return True
    return False


def _on_line(fv, models, re_sigma, eps) -> dict[str, list[complex]]:
    """g D of every model at sigma = re_sigma - i eps (one integral where fv shares it)."""
    sig = np.asarray(re_sigma, float) - 1j * eps
    d = fv.characteristics_of(models, list(sig))
    return {m: list(np.asarray(d[m]) * deflation(fv.p, m, sig)) for m in models}
