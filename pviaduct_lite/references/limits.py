"""Parameter sets for the limit cases the book checks against classical solutions.

``decoupled_spans`` turns the viaduct into a row of independent simply supported
spans: no beam-beam springs, no rotational bearing springs, very stiff vertical
(and lateral) bearings on very stiff piers.  The remaining flexibility of the
supports is measured by ``support_ratio`` = (span stiffness 48 EI / L^3) /
(stiffness of one support: bearing in series with the pier), which bounds the
relative difference to a rigidly supported span to first order.
"""

from __future__ import annotations

import math

from ..model.parameters import Parameters
from ..model.planes import get_plane


def decoupled_spans(p: Parameters, bearing: float = 1e13, pier_radius: float = 10.0) -> Parameters:
    """Independent simply supported spans (bearing stiffness in N/m, pier radius in m)."""
    zero = {f"k_bb_{d}": 0.0 for d in ("ux", "uz", "ry", "rx", "uy", "rz")}
    rot = {f"k_{s}_{d}": 0.0 for s in ("lp", "rp") for d in ("ry", "rz")}
    stiff = {f"k_{s}_{d}": bearing for s in ("lp", "rp") for d in ("uz", "uy")}
    return p.replace(**zero, **rot, **stiff, R_d=pier_radius)


def support_ratio(p: Parameters, plane: str = "in") -> float:
    """48 EI / L^3 over the series stiffness of a bearing and its pier (axial in-plane,
    cantilever bending 3 EI / L_d^3 out-of-plane); two bearings share each pier top."""
    pl = get_plane(plane)
    bs, ps = pl.beam.section(p), pl.pier.section(p)
    k_span = 48 * p.E_inf * pl.beam.bending_inertia(bs) / p.L**3
    if plane == "in":                      # the pier carries the bearing axially
        k_pier = p.E_inf * ps.A / p.L_d / 2
        k_bear = p.k_lp_uz
    else:                                  # ... or as a cantilever
        k_pier = 3 * p.E_inf * pl.pier.bending_inertia(ps) / p.L_d**3 / 2
        k_bear = p.k_lp_uy
    k_sup = 1.0 / (1.0 / k_bear + 1.0 / k_pier) if k_bear > 0 else 0.0
    return k_span / k_sup if k_sup > 0 else math.inf
