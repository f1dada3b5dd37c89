"""Where a steady crossing exists: the stability verdict per vehicle and plane (issue 17).

The root search of :mod:`~pviaduct_lite.periodic.stability` in two stages, because one
evaluation of the characteristic function D costs a frequency integral and its cost
grows as (window) x N^3 (n_freq = window / dt, 2N + 1 harmonics, 2N samples per span):

1. *Count* the roots below the line Im sigma = -eps at a coarse setting: N_c = N / 2
   harmonics and a window of ``count_window`` seconds (eps x window >= 6).  The count
   is topological (the winding of D), so it stands a few per cent of error in D
   wherever D stays away from zero on the line; where it does not the line is
   refined, and where refinement does not resolve it the verdict is 'undecided'.
   Muller's iteration reaches the counted roots at the same setting.  Where this does
   not decide (a winding that is no count, roots not reached, or not confirmed by the
   polish), the count is done again at N.
2. *Polish* the least stable root at the user's N (``n_harmonics``, the paper's 30)
   and a window of ``window`` seconds: the growth rate, the multiplier and the
   frequency reported are those.

A vehicle whose frequency on its contact lies above N_c v / L (the MSS's wheel on a
stiff contact at a low speed) is 'undecided': the count's truncation holds no harmonic
of its motion, and the comparison of the two truncations, the verdict's check in N
(:data:`~pviaduct_lite.periodic.stability.MAX_TRUNCATION_CHANGE`), needs both.  Where
it lay between N_c v / L and N v / L the time-domain check found growth that the
kicked runs do not show (the stability chapter's note).

Both vehicle models share every integral (the unit-load coefficients do not depend
on the vehicle).  The window replaces ``n_freq`` here: the forced response's window
(320 s at the paper's n_freq) is longer than a free vibration growing faster than
eps needs; the book's stability chapter studies both settings' convergence.

SI units: s, 1/s, rad/s.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..model.parameters import ParameterError, Parameters
from ..model.planes import check_plane
from .rigid_path import rigid_path_frequencies
from .stability import FreeVibration, LeastStable, least_stable_of

MODELS = ("mass", "mss")

#: the least eps x window (both in SI): the trapezoidal frequency sum's error near a
#: wave damped by eps alone is of order e^(-eps window), 2e-3 here.  With eps = 0.05
#: 1/s and a 43 s window (2.1) the paper's material at 3e8 N/m and 100 m/s ripples
#: along the line with the frequency step, deep enough that the count follows the
#: sampling (no root refining the line alone, two dividing the roots out: the
#: stability chapter), where eps = 0.1 1/s and 64 s count the pair that the polish
#: confirms (growth 0.16 1/s) either way
MIN_EPS_WINDOW = 6.0

#: why a rigid contact gets no verdict (the stability chapter shows it)
RIGID_REASON = ("a rigid contact (k_c = inf): the body in contact rides the beam, and "
                "M omega_k^2 c[k, k] grows along the harmonics (the beam's local "
                "receptance falls only as omega^-3/2), so the truncated Hill determinant "
                "has no limit in N; the joint's step would need an impulse.  Decide it "
                "with the wheel's contact spring k_c")


@dataclass(frozen=True)
class StabilitySetting:
    """Numerics of the verdict (SI).

    eps : float
        Depth of the counting line below the real axis, 1/s: growth slower than eps
        (a multiplier below e^{eps L / v} per span, 1.032 at the paper's 100 m/s) is
        not told from decay.
    n_points : int
        Initial samples of the counting line over one period Omega_1 = 2 pi v / L.
    count_window, window : float
        The frequency integral's window n_freq dt, s, of the count and of the polish;
        each at least ``MIN_EPS_WINDOW`` / eps.
    count_harmonics : int or None
        N of the count (None: half the polish's N, at least 5).
    """

    eps: float = 0.1
    n_points: int = 12
    count_window: float = 64.0
    window: float = 64.0
    count_harmonics: int | None = None

    def __post_init__(self) -> None:
        if not (self.eps > 0 and math.isfinite(self.eps)):
            raise ParameterError(f"eps = {self.eps} is outside the allowed range "
                                 "0 < eps < inf (1/s)")
        if self.n_points < 8:
            raise ParameterError(f"n_points = {self.n_points} is outside the allowed "
                                 "range n_points >= 8")
        for name in ("count_window", "window"):
            w = getattr(self, name)
            if not (w > 0 and self.eps * w >= MIN_EPS_WINDOW):
                raise ParameterError(
                    f"{name} = {w} s is outside the allowed range {name} >= "
                    f"{MIN_EPS_WINDOW:g} / eps = {MIN_EPS_WINDOW / self.eps:.4g} s: the "
                    "frequency sum's error near a lightly damped wave is of order "
                    "e^(-eps window), and the count needs it small")
        if self.count_harmonics is not None and self.count_harmonics < 1:
            raise ParameterError(f"count_harmonics = {self.count_harmonics} is outside "
                                 "the allowed range count_harmonics >= 1")

    def as_dict(self) -> dict:
        return asdict(self)


def free_vibration_numerics(p: Parameters, n_harmonics: int, window: float) -> Parameters:
    """``p`` with the numerics of a free-vibration integral: N = ``n_harmonics`` on the
    coarsest sampling that holds them (dt_elements the largest divisor of n_beam with
    n_beam / dt_elements >= 2N samples per span) and n_freq the odd number of points
    whose window n_freq dt is at least ``window`` seconds."""
    N = int(n_harmonics)
    if not 1 <= 2 * N <= p.n_beam:
        raise ParameterError(f"n_harmonics = {N} is outside the allowed range "
                             f"1 <= n_harmonics <= n_beam / 2 = {p.n_beam // 2}")
    dte = max(d for d in range(1, p.n_beam + 1)
              if p.n_beam % d == 0 and p.n_beam // d >= 2 * N)
    dt = dte * (p.L / p.n_beam) / p.v
    n = max(int(math.ceil(window / dt)), 2 * (p.n_beam // dte) + 1)
    n += 1 - n % 2
    return p.replace(n_harmonics=N, dt_elements=dte, n_freq=n)


def crossing_stability(p: Parameters, plane: str, models=MODELS,
                       setting: StabilitySetting | None = None,
                       path: str = "integral") -> dict[str, LeastStable]:
    """The least stable free vibration of each vehicle model in ``plane`` (the two
    stages of the module doc): {model: LeastStable}."""
    check_plane(plane)
    setting = StabilitySetting() if setting is None else setting
    models = tuple(models)
    bad = [m for m in models if m not in MODELS]
    if bad:
        raise ValueError(f"model = {bad[0]!r}; use one of {MODELS}")
    if not math.isfinite(p.k_c):
        return {m: LeastStable("undecided", None, 0.0, 1.0, float("nan"), -1, setting.eps,
                               [], reason=RIGID_REASON) for m in models}
    N = p.n_harmonics
    Nc = min(setting.count_harmonics or max(5, N // 2), N)
    top = {m: float(np.max(np.abs(rigid_path_frequencies(p, m).real), initial=0.0))
           for m in models}
    om1 = 2 * np.pi * p.v / p.L
    # both truncations must hold the vehicle's own frequencies: the count's and the
    # polish's, whose comparison is the verdict's check in N
    held = {m: top[m] <= Nc * om1 for m in models}
    out = {m: LeastStable("undecided", None, 0.0, 1.0, float("nan"), -1, setting.eps, [],
                          reason=_beyond(p, m, top[m], Nc)) for m in models if not held[m]}
    fine = FreeVibration.build(free_vibration_numerics(p, N, setting.window), plane, path)
    counted = tuple(m for m in models if held[m])
    if counted:
        coarse = FreeVibration.build(free_vibration_numerics(p, Nc, setting.count_window),
                                     plane, path) if Nc < N else fine
        out.update(least_stable_of(coarse, counted, setting.eps, setting.n_points,
                                   polish=fine))
    again = tuple(m for m in counted if Nc < N and out[m].verdict == "undecided")
    if again:
        # the count at N / 2 did not decide (a winding that is no count, roots not
        # reached or not confirmed at N): count again at N, on the count's window
        mid = fine if setting.count_window == setting.window else FreeVibration.build(
            free_vibration_numerics(p, N, setting.count_window), plane, path)
        for m, r in least_stable_of(mid, again, setting.eps, setting.n_points,
                                    polish=fine).items():
            if r.verdict == "undecided":
                r.reason = (f"counted at N = {Nc} and again at N = {N}: "
                            f"{out[m].reason}; at N = {N}: {r.reason}")
            out[m] = r
    return {m: out[m] for m in models}


def _beyond(p: Parameters, model: str, top: float, Nc: int) -> str:
    return (f"the {model}'s highest frequency on its contact, {top / (2 * np.pi):.1f} Hz "
            f"(on a rigid path), lies above the top harmonic of the count's truncation, "
            f"N_c v / L = {Nc * p.v / p.L:.1f} Hz (N_c = {Nc}): the verdict and its check "
            "in N need both truncations to hold that motion (raise n_harmonics, at most "
            "n_beam / 2)")
