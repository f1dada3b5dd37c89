"""The paper's findings at one point of the parameter space: the claim map's quantities (chapter 9).

A point is a complete :class:`~pviaduct_lite.model.parameters.Parameters` plus the solver
settings that are not parameters (:class:`Numerics`: the window eps of the frequency
integral, the path rule, the lower N of the convergence check).  :func:`claim_point`
runs the paper's example there (both vehicles, both planes, eqs. 3-11, with the weight
and the deck acceleration) and returns plain floats:

* the paper's comparisons, per plane: the mass/MSS ratios of the mean, rms and
  largest modulus of the interaction force over the span, the ratio of the mean
  displacement under the vehicle, the fraction of positions where the moving
  mass's displacement is the larger, and the ratios of how much the force and the
  displacement change along the span (max - min of the modulus);
* their change when N drops to ``Numerics.check_harmonics`` (``dN_*``): a
  quantity whose change is not small is not converged in N (with the paper's
  sampled path the largest force carries the Gibbs overshoot of the joint step);
* what an engineer checks: the largest deck acceleration under the vehicle
  (the wave and the vehicle's seismic family, up to 30 Hz, m/s^2; the weight's own
  moving-load acceleration is not in it) and the wave's own part, the step and the kink
  across a joint under the wave (m, rad), and in-plane, with the weight, the wheel
  unloading ratio Delta Q / Q, the amplitude Gamma_a* at which the linear
  contact would pull and the amplitude at which Delta Q / Q reaches EN 14363's 0.6
  (:mod:`pviaduct_lite.studies.contact`).

All amplitudes are moduli of the complex seismic family: over a crossing of many spans
its phase takes every value (:mod:`pviaduct_lite.studies.contact`), so the modulus is the
largest value the crossing reaches.  A quantity that vanishes by the physics is stored
as an exact zero, never as the round-off the computation leaves of it
(:func:`pviaduct_lite.studies.contact.vanishes`, at most 1e-6 of its scale): where the wave
does not excite a plane (out-of-plane at theta_s = 0 or 180 deg) its ratios, fractions
and frequencies are NaN and its amplitudes 0; the joint step at theta_s = 90 deg (every
pier in phase) is 0.  :func:`reached_from` turns a map of a check's quantity into the
wave amplitudes at which it reaches its limit: never (inf) where it vanishes, and
those points left out of the smallest and the median.  SI units.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from .contact import ContactLoss, plane_excited, vanishes
from ..periodic.coupling import PlaneResult, vehicle_response
from .example import Example, model_comparison, run_example
from ..model.parameters import ParameterError, Parameters
from ..model.planes import DOF_NAMES, PLANES, TRANSVERSE
from ..periodic.sampling import harmonics_for, sampling
from .stability_map import stability_names, stability_path, stability_quantities


@dataclass(frozen=True)
class Numerics:
    """Solver settings of a point that are not model parameters.

    eps: exponential window of the frequency integral (1/s, chapter 5); path: the
    path rule ('integral', confirmed by chapter 8, the paper's 'samples', or 'jump',
    chapter 11's joint jump as an unknown, a finite k_c only);
    check_harmonics: the lower N whose results give the ``dN_*`` convergence check
    (None: 2N/3 rounded down, 20 for the paper's N = 30); stability: whether a point
    also holds the crossing's stability (chapter 10; a map over the wave alone has one
    verdict for all its points, and may take it from one stability point instead).
    """

    eps: float = 0.3
    path: str = "integral"
    check_harmonics: int | None = None
    stability: bool = True

    def __post_init__(self) -> None:
        if not (math.isfinite(self.eps) and self.eps >= 0):
            raise ParameterError(f"eps = {self.eps} must be a finite window >= 0 (1/s)")
        if self.path not in ("integral", "samples", "jump"):
            raise ParameterError(f"path = {self.path!r}; use 'integral', 'samples' or "
                                 "'jump' (the joint's jump as an unknown, chapter 11)")
        c = self.check_harmonics
        if c is not None and (int(c) != c or c < 1):
            raise ParameterError(f"check_harmonics = {c} must be None or an integer >= 1")

    def lower_n(self, n_harmonics: int) -> int:
        """The N of the convergence check for a point with N = ``n_harmonics``."""
        return (2 * n_harmonics) // 3 if self.check_harmonics is None else self.check_harmonics

    def as_dict(self) -> dict:
        return asdict(self)


#: the converged setting: a contact spring with the joint's jump as an unknown, on the
#: jump grid that chapter 11's time-domain check confirms (120 contact samples per span,
#: dt_elements = 1, the band of eq. 3 to 188 Hz at v = 100 m/s) and chapter 9's fast
#: window eps = 0.3 1/s with 12001 frequencies (window n_freq dt = 32 s, eps T = 9.6: the
#: periodic images are damped by e^{-9.6} = 7e-5; against 32001 frequencies and eps =
#: 0.15 the ratios move by 1e-4 at most, with 8001 by 2e-3)
CONVERGED = {"k_c": 3.0e8, "n_freq": 12001, "dt_elements": 1}
CONVERGED_NUMERICS = Numerics(eps=0.3, path="jump")
#: the paper's model (rigid contact, the 60-sample DFT of the path) on chapter 9's fast
#: grid (60 samples per span, 8001 frequencies)
PAPER = {"k_c": math.inf, "n_freq": 8001}
PAPER_NUMERICS = Numerics(eps=0.3, path="samples")


def setting(name: str, p: Parameters | None = None) -> tuple[Parameters, Numerics]:
    """The parameters and numerics of a named setting: 'converged' or 'paper'.

    ``p`` (default the paper's parameters) supplies everything the setting leaves alone.
    """
    p = Parameters.paper() if p is None else p
    if name == "converged":
        return p.replace(**CONVERGED), CONVERGED_NUMERICS
    if name == "paper":
        return p.replace(**PAPER), PAPER_NUMERICS
    raise ParameterError(f"setting = {name!r}; use 'converged' or 'paper'")


def check_point(p: Parameters, numerics: Numerics) -> None:
    """The checks that need more than one field (sampling, N), before any work."""
    n_s = sampling(p).samples_per_span
    try:
        harmonics_for(p.n_harmonics, n_s)
    except ValueError as err:
        raise ParameterError(str(err)) from None
    n_low = numerics.lower_n(p.n_harmonics)
    if not 1 <= n_low < p.n_harmonics:
        raise ParameterError(f"check_harmonics = {n_low} must be >= 1 and below "
                             f"n_harmonics = {p.n_harmonics} (the N of the point)")


#: the wheel-unloading limit Delta Q / Q of EN 14363 (chapter 8, *Beyond the periodic method*)
UNLOADING_LIMIT = 0.6

# name -> (unit, meaning); per plane with the suffix _in / _out unless in-plane only
PLANE_QUANTITIES: dict[str, tuple[str, str]] = {
    "force_ratio_mean": ("-", "mean |f| over the span, moving mass / MSS"),
    "force_ratio_rms": ("-", "rms of |f| over the span, moving mass / MSS"),
    "force_ratio_max": ("-", "largest |f| over the span, moving mass / MSS (with the sampled "
                             "path it carries the Gibbs overshoot of the joint step)"),
    "disp_ratio_mean": ("-", "mean |w| under the vehicle, moving mass / MSS"),
    "disp_fraction_mass_higher": ("-", "fraction of positions where |w_mass| > |w_MSS|"),
    "force_variation_ratio": ("-", "max - min of |f| along the span, moving mass / MSS"),
    "disp_variation_ratio": ("-", "max - min of |w| under the vehicle, moving mass / MSS"),
    "force_mean_mass": ("N", "mean |f| of the moving mass"),
    "force_mean_mss": ("N", "mean |f| of the MSS"),
    "accel_max_mass": ("m/s^2", "largest deck acceleration under the moving mass (the wave "
                                "and the vehicle's seismic family, up to 30 Hz)"),
    "accel_max_mss": ("m/s^2", "largest deck acceleration under the MSS (the wave and the "
                               "vehicle's seismic family, up to 30 Hz)"),
    "accel_max_seismic": ("m/s^2", "largest deck acceleration of the wave alone under the path"),
    "felt_freq_mass": ("Hz", "|psi' + Omega_k| / 2 pi of the moving mass's largest force "
                             "harmonic: the frequency its force mostly has"),
    "felt_freq_mss": ("Hz", "|psi' + Omega_k| / 2 pi of the MSS's largest force harmonic"),
    "joint_step": ("m", "relative transverse displacement across a joint under the wave "
                        "(0 where it vanishes: at theta_s = 90 deg)"),
    "joint_kink": ("rad", "relative rotation across a joint under the wave"),
}
#: the quantities whose change from the check's lower N to N is reported (``dN_*``):
#: the difference of the ratios, the relative change of the accelerations
DN_DIFFERENCE = ("force_ratio_mean", "force_ratio_rms", "force_ratio_max",
                 "disp_fraction_mass_higher", "force_variation_ratio")
DN_RELATIVE = ("accel_max_mass", "accel_max_mss")
PLANE_QUANTITIES.update({f"dN_{n}": ("-", f"{n} at N minus at the check's lower N")
                         for n in DN_DIFFERENCE})
PLANE_QUANTITIES.update({f"dN_{n}": ("-", f"relative change of {n} from the lower N to N")
                         for n in DN_RELATIVE})
_WHO = {"mass": "the moving mass", "mss": "the MSS"}
IN_PLANE_QUANTITIES: dict[str, tuple[str, str]] = {
    **{f"unloading_{m}": ("-", f"wheel unloading Delta Q/Q of {w}, with the weight")
       for m, w in _WHO.items()},
    **{f"gamma_limit_{m}": ("m", f"Gamma_a at which {w}'s Delta Q/Q reaches 0.6 "
                                 "(EN 14363; 0: the weight alone)") for m, w in _WHO.items()},
    **{f"gamma_star_{m}": ("m", f"Gamma_a at which {w}'s linear contact pulls "
                                "(0: the weight alone)") for m, w in _WHO.items()},
}


def quantity_names(stability: bool = True) -> dict[str, tuple[str, str]]:
    """Every reported quantity: name -> (SI unit, meaning), in a fixed order; the
    stability's (:func:`~pviaduct_lite.studies.stability_map.stability_names`) unless
    ``stability`` is False (a point of ``Numerics(stability=False)``)."""
    out = {f"{n}_{plane}": u for plane in PLANES for n, u in PLANE_QUANTITIES.items()}
    out.update(IN_PLANE_QUANTITIES)
    if stability:
        out.update(stability_names())
    return out


def _ratio(a: float, b: float) -> float:
    """a / b, NaN where b = 0 (a quantity that vanished)."""
    return float(a / b) if b != 0 else math.nan


#: the comparisons of :func:`comparisons`, in the order of PLANE_QUANTITIES
COMPARISONS = ("force_ratio_mean", "force_ratio_rms", "force_ratio_max", "disp_ratio_mean",
               "disp_fraction_mass_higher", "force_variation_ratio", "disp_variation_ratio")


def comparisons(r: PlaneResult) -> dict[str, float]:
    """The paper's comparisons of the two vehicle models in one plane (floats; NaN
    where the wave does not excite the plane, as out-of-plane at theta_s = 0), from
    :func:`pviaduct_lite.studies.example.model_comparison`."""
    c = model_comparison(r)
    return {k: c[k] for k in COMPARISONS}


def dominant_frequency(it) -> float:
    """|omega_k| / 2 pi (Hz) of the harmonic k with the largest force coefficient
    |f_k| of an :class:`~pviaduct_lite.periodic.interaction.Interaction` (NaN if all vanish)."""
    a = np.abs(it.f_hat)
    if not a.max() > 0:
        return math.nan
    return float(abs(it.omega_k[int(np.argmax(a))]) / (2 * math.pi))


def _largest(a: NDArray | None) -> float:
    if a is None:
        raise ValueError("the run has no deck acceleration (run_example(..., acceleration=True))")
    return float(np.max(np.abs(a)))


def joint_motion(ex: Example, plane: str, i: int) -> float:
    """|A_1 - B_0| of the cell's dof ``i`` in ``plane`` (m or rad): the joint's relative
    motion under the wave, exactly 0 where it vanishes against the motion of the two
    ends it is the difference of (:func:`~pviaduct_lite.studies.contact.vanishes`: the
    step at theta_s = 90 deg)."""
    cr = ex.planes[plane].cell_response
    rel = float(abs(ex.joint[plane][i]))
    ends = max(abs(cr.node("A")[i]), abs(cr.node("B")[i]))
    return 0.0 if vanishes(rel, ends) else rel


def claim_quantities(ex: Example, check: dict[str, dict[str, float]] | None = None
                     ) -> dict[str, float]:
    """The quantities of :func:`quantity_names` from a run (``run_example`` with the
    weight and ``acceleration=True``); ``check`` the comparisons at the lower N, per
    plane (:func:`harmonic_check`)."""
    out: dict[str, float] = {}
    for plane in PLANES:
        r = ex.planes[plane]
        q = comparisons(r)
        excited = plane_excited(r)
        q["force_mean_mass"] = float(np.mean(np.abs(r.models["mass"].force)))
        q["force_mean_mss"] = float(np.mean(np.abs(r.models["mss"].force)))
        q["accel_max_mass"] = _largest(r.models["mass"].acceleration)
        q["accel_max_mss"] = _largest(r.models["mss"].acceleration)
        q["accel_max_seismic"] = float(np.max(np.abs(r.seismic_acceleration)))
        for m in ("mass", "mss"):
            q[f"felt_freq_{m}"] = dominant_frequency(r.models[m].interaction)
        names = DOF_NAMES[plane]
        for n, dof in (("joint_step", TRANSVERSE[plane]),
                       ("joint_kink", PLANES[plane].beam.phi)):
            q[n] = joint_motion(ex, plane, names.index(dof)) if excited else 0.0
        if not excited:
            for n in ("force_mean_mass", "force_mean_mss", "accel_max_mass",
                      "accel_max_mss", "accel_max_seismic"):
                q[n] = 0.0
            q["felt_freq_mass"] = q["felt_freq_mss"] = math.nan
        for n in DN_DIFFERENCE:
            q[f"dN_{n}"] = (q[n] - check[plane][n]) if check is not None else math.nan
        for n in DN_RELATIVE:
            q[f"dN_{n}"] = (1 - _ratio(check[plane][n], q[n])) if check is not None else math.nan
        out.update({f"{n}_{plane}": q[n] for n in PLANE_QUANTITIES})
    r = ex.planes["in"]
    for m in ("mass", "mss"):      # from_plane stops a run without the weight family
        loss = ContactLoss.from_plane(r, ex.params, m)
        out[f"unloading_{m}"] = loss.unloading()
        out[f"gamma_star_{m}"] = loss.gamma_star
        out[f"gamma_limit_{m}"] = loss.gamma_at(UNLOADING_LIMIT)
    return out


@dataclass(frozen=True)
class Reach:
    """Where over a map a check reaches its limit: the wave amplitude per point (m;
    inf where the quantity vanishes, so no amplitude reaches the limit; NaN where the
    point has no value), the smallest and the median of the finite ones (m; NaN if
    none), and how many points reach it and how many never do."""

    amplitudes: NDArray
    smallest: float
    median: float
    reached: int
    never: int


def reached_from(values, limit: float | None, Gamma_a: float) -> Reach:
    """The wave amplitudes at which a check reaches ``limit`` over a map (:class:`Reach`).

    ``values`` is the check's quantity at the points (the map's own amplitude
    ``Gamma_a``, m): a seismic quantity is proportional to the amplitude, so the limit
    is reached at Gamma_a limit / value; where the quantity vanishes (stored as an
    exact 0 by :func:`claim_quantities`, e.g. the joint step at theta_s = 90 deg) it
    is never reached (inf) and left out of the smallest and the median.  With
    ``limit=None`` the values are the amplitudes themselves (``gamma_limit_*``: the
    unloading is not proportional to Gamma_a, the weight's part stays).
    """
    v = np.asarray(values, float)
    if limit is None:
        g = v.copy()
    else:
        if not (limit > 0 and math.isfinite(limit)):
            raise ValueError(f"limit = {limit} must be finite and > 0")
        g = np.full(v.shape, np.inf)
        np.divide(Gamma_a * limit, np.abs(v), out=g, where=v != 0)
        g[np.isnan(v)] = np.nan
    finite = g[np.isfinite(g)]
    return Reach(amplitudes=g,
                 smallest=float(finite.min()) if finite.size else math.nan,
                 median=float(np.median(finite)) if finite.size else math.nan,
                 reached=int(finite.size), never=int(np.count_nonzero(np.isinf(g))))


def harmonic_check(ex: Example, n_check: int) -> dict[str, dict[str, float]]:
    """The comparisons of both planes at N = ``n_check`` from the run's own unit-load
    responses (a subset of its harmonics: nothing is integrated again)."""
    p = ex.params.replace(n_harmonics=n_check, include_weight=False)
    out = {}
    for plane in PLANES:
        r = ex.planes[plane]
        low = vehicle_response(p, plane, eps=ex.eps, contact=r.path_contact,
                               cell=r.cell_response.cell, trace=ex.trace, path=ex.path,
                               acceleration=r.path_contact.chi_tt is not None)
        out[plane] = comparisons(low)
        if r.path_contact.chi_tt is not None:
            for m in ("mass", "mss"):
                out[plane][f"accel_max_{m}"] = _largest(low.models[m].acceleration)
    return out


def claim_point(p: Parameters, numerics: Numerics = CONVERGED_NUMERICS) -> dict[str, float]:
    """One point of the claim map: the quantities of :func:`quantity_names` (floats, SI).

    A pure function of ``p`` and ``numerics``: the run is ``run_example`` with the
    weight included and the deck acceleration, exactly as a serial call would make it,
    and the crossing's stability per vehicle and plane
    (:func:`~pviaduct_lite.studies.stability_map.stability_quantities`, which the
    wave does not change: one verdict per vehicle data and speed in a process).
    """
    check_point(p, numerics)
    ex = run_example(p.replace(include_weight=True), eps=numerics.eps, path=numerics.path,
                     acceleration=True)
    out = claim_quantities(ex, harmonic_check(ex, numerics.lower_n(p.n_harmonics)))
    if numerics.stability:
        out.update(stability_quantities(p, path=stability_path(numerics.path)))
    return out


# ------------------------------------------------------- the map's explanations
@dataclass(frozen=True)
class VehicleFrequencies:
    """The vehicle's own frequencies on a rigid path (Hz).

    mss_bounce: the MSS body on its suspension, the wheel held by the path,
    (1/2 pi) sqrt(1 / (C M_v)), C = 1/k_I + 1/k_II; mss_wheel_hop: the MSS wheel on the
    contact spring and the lower spring, (1/2 pi) sqrt((k_c + k_I) / M_w); mass_contact:
    the moving mass on the contact spring, (1/2 pi) sqrt(k_c / M) (inf for rigid contact).
    """

    mss_bounce: float
    mss_wheel_hop: float
    mass_contact: float


def vehicle_frequencies(p: Parameters) -> VehicleFrequencies:
    """The frequencies of :class:`VehicleFrequencies` for ``p`` (Hz)."""
    two_pi = 2 * math.pi
    bounce = math.sqrt(1.0 / ((1 / p.k_I + 1 / p.k_II) * p.M_v)) / two_pi
    hop = math.sqrt((p.k_c + p.k_I) / p.M_w) / two_pi if math.isfinite(p.k_c) else math.inf
    contact = math.sqrt(p.k_c / p.M) / two_pi if math.isfinite(p.k_c) else math.inf
    return VehicleFrequencies(bounce, hop, contact)


def felt_frequencies(p: Parameters, k: NDArray) -> NDArray:
    """(psi' + Omega_k) / (2 pi): the frequencies of the harmonics k as the vehicle feels
    them (Hz), psi' = omega_s - k_s v, Omega_k = 2 pi k v / L (eqs. 7-11)."""
    from ..periodic.rayleigh import seismic_trace

    psi = seismic_trace(p).psi_dot
    return (psi + 2 * np.pi * np.asarray(k) * p.v / p.L) / (2 * np.pi)


def zero_doppler_azimuth(p: Parameters) -> float:
    """The azimuth (degrees) at which the vehicle rides the wave, psi' = 0:
    v cos theta_s = c_R, so theta* = arccos(c_R / v); NaN if v < c_R (never)."""
    from ..periodic.rayleigh import rayleigh_wave

    c_R = rayleigh_wave(p).c_R
    return math.degrees(math.acos(c_R / p.v)) if p.v >= c_R else math.nan


def span_frequency(p: Parameters) -> float:
    """The first vertical bending frequency (Hz) of one span simply supported,
    f = (pi/L)^2 sqrt(E I / mu) / 2 pi (Blevins 1979), with E the real part of the
    Cole-Cole modulus at that frequency (a fixed point, from E_inf)."""
    from ..model.material import cole_cole_modulus
    from ..model.members import simply_supported_frequencies
    from ..model.sections import beam_section

    sec = beam_section(p.w_b, p.h_b)
    E = cole_cole_modulus(p)
    f = float(simply_supported_frequencies(p.E_inf * sec.I_bend_in, p.rho * sec.A, p.L, 1)[0])
    for _ in range(20):
        Er = float(np.real(E(np.array([2 * math.pi * f]))[0]))
        f_new = float(simply_supported_frequencies(Er * sec.I_bend_in, p.rho * sec.A, p.L,
                                                   1)[0])
        if abs(f_new - f) < 1e-12 * f:
            break
        f = f_new
    return f_new


def wheel_hop_stiffness(p: Parameters, n_harmonics: int) -> float:
    """The contact stiffness (N/m) at which the MSS wheel-hop frequency reaches the
    highest path harmonic n v / L that N = ``n_harmonics`` resolves:
    k_c* = M_w (2 pi n v / L)^2 - k_I.  Above it the wheel's resonance lies outside
    the series, which then does not converge in N (chapter 9)."""
    return p.M_w * (2 * math.pi * n_harmonics * p.v / p.L) ** 2 - p.k_I
