"""Stability as a quantity of a sweep point (issue 17): per vehicle and plane, whether
the crossing is stable, its multiplier per span, growth rate and frequency.

The verdict does not depend on the wave (f_s, theta_s, Gamma_a), the weight or the
vehicle's start xi0, so a map over the wave's parameters holds one verdict per
vehicle data and speed: :func:`stability_quantities` keeps the last verdicts of a
process (a Dask worker computes each once).  SI units.
"""

from __future__ import annotations

import functools
import math

from ..model.parameters import Parameters
from ..model.planes import PLANES
from ..periodic.crossing_stability import MODELS, StabilitySetting, crossing_stability

#: name -> (unit, meaning), with the suffix _{model}_{plane}
STABILITY_QUANTITIES: dict[str, tuple[str, str]] = {
    "stable": ("-", "1 stable, 0 unstable, NaN undecided (the crossing's free vibration)"),
    "multiplier": ("-", "largest Floquet multiplier |e^{i sigma L / v}| per span"),
    "growth_rate": ("1/s", "growth rate -Im sigma of the least stable motion"),
    "frequency": ("Hz", "dominant frequency of the least stable motion (NaN if stable)"),
}

#: the fields the verdict is independent of, set to the paper's values in the memo key
#: (the frequency grid is the verdict's own: free_vibration_numerics)
_IRRELEVANT = ("f_s", "theta_s", "Gamma_a", "xi0", "include_weight", "n_freq",
               "dt_elements")


def stability_names() -> dict[str, tuple[str, str]]:
    """Every stability quantity of a point: {name_model_plane: (unit, meaning)}."""
    return {f"{n}_{m}_{pl}": (u, f"{d}; {m}, {pl}-plane")
            for n, (u, d) in STABILITY_QUANTITIES.items() for m in MODELS for pl in PLANES}


def stability_quantities(p: Parameters, setting: StabilitySetting | None = None,
                         path: str = "integral") -> dict[str, float]:
    """The quantities of :func:`stability_names` at ``p`` (floats; NaN where undefined)."""
    setting = StabilitySetting() if setting is None else setting
    paper = Parameters.paper()
    key = p.replace(**{n: getattr(paper, n) for n in _IRRELEVANT}) \
        if any(getattr(p, n) != getattr(paper, n) for n in _IRRELEVANT) else p
    return dict(_memo(key, setting, path))


@functools.lru_cache(maxsize=64)
def _memo(p: Parameters, setting: StabilitySetting, path: str) -> tuple:
    out: dict[str, float] = {}
    for plane in PLANES:
        for m, r in crossing_stability(p, plane, setting=setting, path=path).items():
            undecided = r.verdict == "undecided"
            out[f"stable_{m}_{plane}"] = math.nan if undecided else float(r.stable)
            out[f"multiplier_{m}_{plane}"] = math.nan if undecided else r.multiplier
            out[f"growth_rate_{m}_{plane}"] = math.nan if undecided else r.growth_rate
            out[f"frequency_{m}_{plane}"] = r.frequency if r.verdict == "unstable" \
                else math.nan
    return tuple(out.items())


def stability_path(path: str) -> str:
    """The path rule of the stability verdict under a forced crossing with ``path``: the
    free vibration has no form with the joint's jump yet, so under 'jump' (chapter 11)
    its determinant takes the integrated path; 'integral' and 'samples' are their own."""
    return "integral" if path == "jump" else path


def stability_point(p: Parameters, numerics=None) -> dict[str, float]:
    """A sweep point of stability alone (the book's v x k_c maps): the quantities of
    :func:`stability_names`, with the path rule of ``numerics`` (a
    :class:`~pviaduct_lite.studies.claims.Numerics`, through :func:`stability_path`;
    default 'integral').  Pass it to
    :func:`~pviaduct_lite.studies.sweep.run_sweep` as ``point`` with
    ``quantities=stability_names()``."""
    return stability_quantities(p, path="integral" if numerics is None
                                else stability_path(numerics.path))


def attach_stability(ds, stab):
    """The grid ``ds`` (an ``xarray.Dataset`` of claim points) with the stability
    quantities of the stability grid ``stab`` (of :func:`stability_point`, over the
    parameters the verdict depends on: a single point for a map over the wave, or an
    axis ``ds`` shares, such as v or k_c), broadcast over ``ds``'s dims."""
    out = ds.copy()
    s = stab.squeeze(drop=True)
    for name in stability_names():
        out[name] = s[name].broadcast_like(ds["failed"])
    return out
