"""The paper's numerical example (Section III): both vehicles, both planes, and its findings.

:func:`run_example` computes the interaction force f(tau) and the total beam
displacement under the vehicle at the contact samples x = xi(tau) over the
cell's span for the moving mass and the MSS, in-plane and out-of-plane; the
unit-load responses are shared by both vehicle models.  :func:`findings` turns
the paper's verbal claims into numbers.  SI units.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..periodic.cell import build_cell
from ..periodic.coupling import PlaneResult, vehicle_response
from .contact import plane_excited
from ..files.jsonio import complex_pair, complex_pairs
from ..model.parameters import Parameters
from ..model.planes import DOF_NAMES, PLANES
from ..periodic.rayleigh import SeismicTrace, seismic_trace


@dataclass
class Example:
    """Both planes of one run: the parameters, the window eps (1/s), the seismic trace,
    the per-plane results, the relative joint motion A_1 - B_0 per plane (m, rad),
    the wall time (s) and the path rule ('samples' or 'integral')."""

    params: Parameters
    eps: float
    trace: SeismicTrace
    planes: dict[str, PlaneResult]
    joint: dict[str, NDArray]
    seconds: float
    path: str = "samples"

    @property
    def x(self) -> NDArray:
        return self.planes["in"].x


def run_example(p: Parameters, eps: float = 0.0, path: str = "samples",
                acceleration: bool = False) -> Example:
    """Section III at the size given by ``p`` (default: the paper's).

    eps > 0 evaluates the frequency integral with the exponential window
    (the converged alternative of chapter 5); k_c = inf is the paper's rigid contact;
    ``path`` the path coefficients ('samples', the paper's DFT; 'integral', the
    integrated path that chapter 8's time-domain check confirms); ``acceleration``
    adds the deck acceleration under the vehicle (chapter 9).
    """
    t0 = time.perf_counter()
    trace = seismic_trace(p)                     # the Rayleigh equation, solved once
    planes = {plane: vehicle_response(p, plane, eps=eps, cell=build_cell(p, plane), trace=trace,
                                      path=path, acceleration=acceleration)
              for plane in PLANES}
    joint = {plane: planes[plane].cell_response.joint() for plane in PLANES}
    return Example(params=p, eps=eps, trace=trace, planes=planes, joint=joint,
                   seconds=time.perf_counter() - t0, path=path)


def variation(a: NDArray) -> float:
    """How much |a| changes along the span: max - min of the modulus (same unit as a)."""
    m = np.abs(a)
    return float(m.max() - m.min())


def relative_variation(a: NDArray) -> float:
    """(max - min) / mean of the modulus along the span (-)."""
    m = np.abs(a)
    return float((m.max() - m.min()) / m.mean())


def model_comparison(r: PlaneResult) -> dict[str, float]:
    """The moving mass against the MSS in one plane (floats): the ratios mass / MSS of
    the mean, rms and largest modulus of the force over the span and of the mean
    displacement under the vehicle, the smallest pointwise force ratio, the fraction of
    positions where the mass's displacement is the larger, and how much |f| and |w|
    change along the span (max - min: per model, relative to the mean, and the ratio
    mass / MSS).  The one implementation of these comparisons (the findings below and
    the claim map's :func:`pviaduct_lite.studies.claims.comparisons`).

    Where the wave does not excite the plane
    (:func:`~pviaduct_lite.studies.contact.plane_excited`: out-of-plane at theta_s = 0
    or 180 deg) every response is zero or round-off of it: the ratios and fractions
    are NaN and the variations exactly 0.
    """
    fm = np.abs(r.models["mass"].force)
    fs = np.abs(r.models["mss"].force)
    wm = np.abs(r.models["mass"].displacement)
    ws = np.abs(r.models["mss"].displacement)
    ratios = ("force_ratio_mean", "force_ratio_rms", "force_ratio_max",
              "force_ratio_pointwise_min", "disp_ratio_mean", "disp_fraction_mass_higher",
              "force_variation_ratio", "disp_variation_ratio",
              "force_relative_variation_mass", "force_relative_variation_mss",
              "disp_relative_variation_mass", "disp_relative_variation_mss")
    if not plane_excited(r):
        out = {k: float("nan") for k in ratios}
        out.update({f"{q}_variation_{m}": 0.0 for q in ("force", "disp")
                    for m in ("mass", "mss")})
        return out
    return {"force_ratio_mean": float(fm.mean() / fs.mean()),
            "force_ratio_rms": float(np.sqrt(np.mean(fm**2)) / np.sqrt(np.mean(fs**2))),
            "force_ratio_max": float(fm.max() / fs.max()),
            "force_ratio_pointwise_min": float((fm / fs).min()),
            "disp_ratio_mean": float(wm.mean() / ws.mean()),
            "disp_fraction_mass_higher": float(np.mean(wm > ws)),
            "force_variation_ratio": float(np.ptp(fm) / np.ptp(fs)),
            "disp_variation_ratio": float(np.ptp(wm) / np.ptp(ws)),
            "force_variation_mass": variation(fm),
            "force_variation_mss": variation(fs),
            "force_relative_variation_mass": relative_variation(fm),
            "force_relative_variation_mss": relative_variation(fs),
            "disp_variation_mass": variation(wm),
            "disp_variation_mss": variation(ws),
            "disp_relative_variation_mass": relative_variation(wm),
            "disp_relative_variation_mss": relative_variation(ws)}


#: the comparisons that :func:`findings` reports, in its order
FINDING_QUANTITIES = (
    "force_ratio_mean", "force_ratio_max", "force_ratio_pointwise_min",
    "force_variation_mass", "force_variation_mss", "force_relative_variation_mass",
    "force_relative_variation_mss", "disp_ratio_mean", "disp_fraction_mass_higher",
    "disp_variation_mass", "disp_variation_mss", "disp_relative_variation_mass",
    "disp_relative_variation_mss")


def findings(ex: Example) -> dict:
    """The paper's findings as numbers, each with a verdict.

    (1) The moving-mass force is larger than the MSS force (ratio of moduli, mean and
    maximum over the span) and (2) changes more along x (max - min of its modulus;
    the relative change is reported beside it); (3) the in-plane displacement under
    the moving mass is always higher (fraction of positions where |w_mass| > |w_mss|);
    (4) the out-of-plane one at most positions.
    """
    out: dict = {}
    for plane in ("in", "out"):
        c = model_comparison(ex.planes[plane])
        out[plane] = {k: c[k] for k in FINDING_QUANTITIES}
        o = out[plane]
        o["holds_force_larger"] = bool(o["force_ratio_mean"] > 1 and o["force_ratio_max"] > 1)
        o["holds_force_varies_more"] = bool(o["force_variation_mass"] > o["force_variation_mss"])
        o["holds_disp_higher"] = bool(o["disp_fraction_mass_higher"] == 1.0 if plane == "in"
                                      else o["disp_fraction_mass_higher"] > 0.5)
        o["holds_disp_varies_more"] = bool(o["disp_variation_mass"] > o["disp_variation_mss"])
    return out


def to_json(ex: Example) -> dict:
    """The payload of ``python -m pviaduct_lite example`` (see the CLI)."""
    pay: dict = {"parameters": ex.params.as_dict(), "eps": ex.eps,
                 "x": [float(v) for v in ex.x]}
    for m in ("mass", "mss"):
        pay[m] = {}
        for plane in ("in", "out"):
            r = ex.planes[plane]
            mr = r.models[m]
            pay[m][plane] = {"force": complex_pairs(mr.force),
                             "displacement": complex_pairs(mr.displacement),
                             "coefficients": complex_pairs(mr.interaction.f_hat),
                             "harmonics": [int(j) for j in mr.interaction.j]}
    pay["joint"] = {plane: {n: complex_pair(v) for n, v in zip(DOF_NAMES[plane], ex.joint[plane])}
                    for plane in PLANES}
    pay["findings"] = findings(ex)
    pay["seconds"] = ex.seconds
    return pay
