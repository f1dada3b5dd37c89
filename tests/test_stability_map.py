"""Stability as a sweep quantity (pviaduct_lite.studies.stability_map): one record per
vehicle and plane, the wave's parameters left out of the verdict (one computation per
vehicle data and speed), a rigid contact undecided."""

import math

import numpy as np

from pviaduct_lite import Parameters
from pviaduct_lite.periodic.crossing_stability import crossing_stability
from pviaduct_lite.studies import stability_map as sm
from pviaduct_lite.time_domain.comparison import CHECK_DEFAULTS

TINY = Parameters.paper().replace(**{**CHECK_DEFAULTS, "n_beam": 12, "n_pier": 4,
                                     "n_harmonics": 3, "k_c": 1e8, "v": 130.0})


def test_names_and_values_per_vehicle_and_plane():
    names = sm.stability_names()
    assert len(names) == 4 * 2 * 2
    q = sm.stability_quantities(TINY)
    assert set(q) == set(names)
    for m in ("mass", "mss"):
        for pl in ("in", "out"):
            r = crossing_stability(TINY, pl)[m]
            if r.verdict == "undecided":       # NaN, never a guess
                assert math.isnan(q[f"stable_{m}_{pl}"])
                assert math.isnan(q[f"multiplier_{m}_{pl}"])
                continue
            assert q[f"stable_{m}_{pl}"] == float(r.stable)
            assert q[f"growth_rate_{m}_{pl}"] == r.growth_rate
            assert math.isnan(q[f"frequency_{m}_{pl}"]) == (r.verdict != "unstable")
    assert q["stable_mass_out"] == 0.0 and q["multiplier_mass_out"] > 1.0


def test_the_wave_does_not_enter_the_verdict():
    """Another wave, weight and start give the same record, from the process's memo."""
    sm._memo.cache_clear()
    a = sm.stability_quantities(TINY)
    b = sm.stability_quantities(TINY.replace(f_s=7.0, theta_s=60.0, xi0=5.0,
                                             include_weight=True))
    assert a == b or all(x == y or (np.isnan(x) and np.isnan(y))
                         for x, y in zip(a.values(), b.values()))
    info = sm._memo.cache_info()
    assert (info.misses, info.hits) == (1, 1)


def test_a_rigid_contact_is_undecided():
    q = sm.stability_quantities(TINY.replace(k_c=math.inf))
    assert all(math.isnan(q[f"stable_{m}_{pl}"]) for m in ("mass", "mss")
               for pl in ("in", "out"))


def test_a_jump_point_takes_the_integrated_verdict():
    """The free vibration has no form with the joint's jump: a sweep or claim point with
    path 'jump' (the converged setting) gets the integrated path's verdict, not an
    error."""
    from pviaduct_lite.studies.claims import Numerics

    assert sm.stability_path("jump") == "integral"
    got = sm.stability_point(TINY, Numerics(path="jump"))
    want = {k: float(v) for k, v in sm.stability_quantities(TINY, path="integral").items()}
    assert set(got) == set(want)
    for k, v in want.items():
        assert got[k] == v or (math.isnan(v) and math.isnan(got[k])), k
