"""The command line writes what the issue asks for and fails clearly on bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from pviaduct_lite import Parameters
from pviaduct_lite.periodic.cell import build_cell
from pviaduct_lite.periodic.seismic import seismic_response


def run(*args):
    return subprocess.run([sys.executable, "-m", "pviaduct_lite", *args],
                          capture_output=True, text=True)


def test_seismic_json_matches_the_api(tmp_path):
    out = tmp_path / "s.json"
    r = run("seismic", "--json", str(out), "--param", "f_s=2.5")
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    p = Parameters.paper().replace(f_s=2.5)
    # the wave against the soil of Table 1 by hand: c_S = sqrt(mu/rho) = 70.71 m/s, and
    # c_R/c_S the root in (0, 1) of the rationalized Rayleigh cubic (nu_s = 0.4: g2 = 1/6);
    # the root finder and the cubic agree to 1e-12 (test_rayleigh)
    g2 = (1 - 2 * 0.4) / (2 * (1 - 0.4))
    r = np.roots([1.0, -8.0, 24.0 - 16.0 * g2, -16.0 * (1.0 - g2)])
    xi = np.sqrt(r[(abs(r.imag) < 1e-12) & (r.real > 0) & (r.real < 1)].real[0])
    assert d["c_S"] == pytest.approx(np.sqrt(1e7 / 2000), rel=1e-15)
    assert d["c_R"] == pytest.approx(xi * np.sqrt(1e7 / 2000), rel=1e-12)
    assert d["k_s"] == pytest.approx(2 * np.pi * 2.5 / d["c_R"] * np.cos(np.pi / 6), rel=1e-14)
    # the response is the library's (the CLI only serializes it; its physics is tested in
    # test_seismic): the same numbers from a call in this process
    for plane, q in (("in", "uz"), ("out", "uy")):
        z = seismic_response(p, plane).beam_local(p.L / 2, q)[0]
        assert d[plane]["midspan_displacement"] == pytest.approx([z.real, z.imag], rel=1e-12)
    assert d["parameters"]["f_s"] == 2.5


def test_bands_json(tmp_path):
    out = tmp_path / "b.json"
    r = run("bands", "--plane", "out", "--json", str(out), "--n-k", "3", "--n-bands", "4")
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text())
    assert np.allclose(d["kL"], [0, np.pi / 2, np.pi])
    f = np.array(d["frequencies_Hz"])
    assert f.shape == (3, 4) and np.all(np.diff(f, axis=1) >= 0)
    # the lowest out-of-plane band at k = 0 from the library directly
    from pviaduct_lite.periodic.bands import floquet_eigenfrequencies
    f0 = floquet_eigenfrequencies(build_cell(Parameters.paper(), "out"), 0.0, 4)
    assert np.allclose(f[0], f0, rtol=1e-9)


@pytest.mark.parametrize("args, needle", [
    (("--param", "k_bb_uy=-3"), "k_bb_uy"),
    (("--param", "beta=0"), "0 < beta <= 1"),
    (("--param", "nonsense=1"), "unknown parameter 'nonsense'"),
    (("--param", "L"), "NAME=VALUE"),
])
def test_bad_parameters_fail_with_a_clear_message(tmp_path, args, needle):
    r = run("seismic", "--json", str(tmp_path / "x.json"), *args)
    assert r.returncode == 2
    assert needle in r.stderr
    assert not (tmp_path / "x.json").exists()


def test_the_jump_path_refuses_the_rigid_contact(tmp_path):
    # the paper's rigid contact has no bounded force at a stepping joint (chapter 11)
    r = run("example", "--json", str(tmp_path / "x.json"), "--path", "jump")
    assert r.returncode == 2 and "k_c finite" in r.stderr
    assert not (tmp_path / "x.json").exists()


@pytest.mark.parametrize("args, needle", [
    (("--param", "alpha=0.18"), "alpha = 0.18 is outside the allowed range alpha = 1"),
    (("--param", "k_c=inf"), "k_c = inf"),
    (("--spans", "3"), "--spans = 3"),
])
def test_timedomain_bad_input_is_named(tmp_path, args, needle):
    r = run("timedomain", "--json", str(tmp_path / "t.json"), *args)
    assert r.returncode == 2 and needle in r.stderr, r.stderr
    assert not (tmp_path / "t.json").exists()


def _comparison(block):
    """The Comparison of the last span of a JSON block (the CLI's as_dict)."""
    from pviaduct_lite.time_domain.comparison import Comparison

    def z(pairs):
        return np.array([complex(*p) for p in pairs])[None, :]

    last = block["last_span"]
    return Comparison(
        plane=block["plane"], n_spans=block["n_spans"], spans=block["spans"][-1:],
        dt=block["dt"], x=np.array(block["x"]), factor=1.0,
        td={m: {q: z(last[m][q]["time_domain"]) for q in last[m]} for m in last},
        periodic={m: {q: z(last[m][q]["periodic"]) for q in last[m]} for m in last},
        rows={}, seconds=block["seconds"])


def test_timedomain_writes_the_check_and_its_extrapolation(tmp_path):
    """A small run (7 spans, a coarse frequency grid with a wide window): the JSON holds
    both steps and the extrapolation, and the extrapolation is the library's
    (Comparison.extrapolated, whose answer is checked by hand below) of the two steps it
    writes, coarse to fine."""
    out = tmp_path / "t.json"
    r = run("timedomain", "--json", str(out), "--spans", "7",
            "--param", "n_freq=3001")
    assert r.returncode == 0, r.stderr
    d = json.loads(out.read_text(),            # strict JSON: no NaN or Infinity
                   parse_constant=lambda c: pytest.fail(f"non-JSON constant {c}"))["in"]
    coarse, fine = d["steps_per_sample"]["4"], d["steps_per_sample"]["8"]
    ex = d["extrapolated"]
    assert coarse["spans"] == fine["spans"] == ex["spans"] == [4, 5]
    assert fine["dt"] == pytest.approx(coarse["dt"] / 2, rel=1e-15) and ex["dt"] == 0.0
    # JSON floats round-trip exactly and the operations are elementwise: bit for bit
    again = _comparison(coarse).extrapolated(_comparison(fine)).as_dict()
    assert again["last_span"] == ex["last_span"]
    for m in ("mass", "mss"):
        c, f, e = (np.array(b["last_span"][m]["force"]["time_domain"])
                   for b in (coarse, fine, ex))
        assert not np.allclose(e, f, rtol=1e-6) and not np.allclose(e, c, rtol=1e-6)
        assert len(ex["agreement"][m]) == 2


def test_extrapolation_removes_a_second_order_error_exactly():
    """A hand-solved point of Comparison.extrapolated: time-domain samples that are the
    periodic ones plus C dt^2 (the scheme's leading error) extrapolate to the periodic
    ones, so the agreement and the transient rows of the extrapolation vanish; an
    error C dt (first order) is not removed."""
    from pviaduct_lite.time_domain.comparison import Comparison

    rng = np.random.default_rng(3)
    spans, factor = [4, 5], np.exp(0.7j)
    base = {m: {q: rng.normal(size=60) + 1j * rng.normal(size=60)
                for q in ("force", "contact")} for m in ("mass", "mss")}
    # the periodic rows moved span to span by the quasi-periodic factor
    per = {m: {q: np.array([b * factor**s for s in spans]) for q, b in base[m].items()}
           for m in base}
    err = {m: {q: rng.normal(size=(2, 60)) for q in base[m]} for m in base}

    def run_at(dt, power):
        td = {m: {q: per[m][q] + 0.3 * err[m][q] * (dt / 1e-3) ** power for q in per[m]}
              for m in per}
        return Comparison(plane="in", n_spans=7, spans=spans, dt=dt,
                          x=np.linspace(0, 32, 60), factor=factor, td=td, periodic=per, rows={},
                          seconds={"time_domain": 1.0, "periodic": 0.5})

    e = run_at(1e-3, 2).extrapolated(run_at(5e-4, 2))
    for m in per:
        for q in per[m]:
            # (4 (P + E/4) - (P + E)) / 3 = P: round-off of |E| ~ 1 -> 1e-15
            np.testing.assert_allclose(e.td[m][q], per[m][q], rtol=0, atol=1e-14)
        for row in e.rows[m]:
            assert row["force_max"] < 1e-14 and row["contact_max"] < 1e-14
        assert e.rows[m][1]["transient"] < 1e-14
    assert e.dt == 0.0 and e.seconds == {"time_domain": 2.0, "periodic": 1.0}
    first = run_at(1e-3, 1).extrapolated(run_at(5e-4, 1))        # leaves E/3
    assert first.rows["mss"][0]["force_max"] > 0.01
    with pytest.raises(ValueError, match="half the time step"):
        run_at(1e-3, 2).extrapolated(run_at(1e-3, 2))


@pytest.mark.parametrize("args", [
    ("example", "--json", "{out}", "--param", "n_harmonics=0"),
    ("sweep", "--out", "{dir}", "--grid", "n_harmonics=0:2:3", "--workers", "1"),
    ("sweep", "--out", "{dir}", "--grid", "f_s=1:2:2", "--param", "n_harmonics=0",
     "--workers", "1"),
])
def test_no_harmonic_is_a_named_error(tmp_path, args):
    """N = 0 (the mean alone) is not a series of the path: the command stops before any
    work, naming n_harmonics and its allowed range, and writes nothing."""
    out, folder = tmp_path / "e.json", tmp_path / "sweep"
    r = run(*(a.format(out=out, dir=folder) for a in args))
    assert r.returncode == 2, r.stderr
    assert "n_harmonics = 0 is outside the allowed range integer n_harmonics >= 1" in r.stderr
    assert not out.exists() and not (folder / "points").exists()


def test_stability_writes_a_verdict_per_vehicle_and_plane(tmp_path):
    """The tiny model (N = 3 at both stages, windows of 64 s against 1 / eps =
    2.5 s): one record per vehicle and plane with the issue's fields, equal to
    periodic.crossing_stability's own answer; a line on or above the axis is a named
    error."""
    from pviaduct_lite.interfaces.cli import main
    from pviaduct_lite.periodic.crossing_stability import (StabilitySetting,
                                                           crossing_stability)

    tiny = ["--param", "n_beam=12", "--param", "n_pier=4", "--param", "n_freq=601",
            "--param", "n_harmonics=3", "--param", "k_c=3e8"]
    out = tmp_path / "s.json"
    assert main(["stability", "--json", str(out), "--plane", "out", "--eps", "0.4",
                 *tiny]) == 0
    d = json.loads(out.read_text())
    p = Parameters.paper().with_strings([a for a in tiny if a != "--param"])
    ref = crossing_stability(p, "out", setting=StabilitySetting(eps=0.4))["mss"]
    for m in ("mass", "mss"):
        rec = d[m]["out"]
        assert rec["verdict"] in ("stable", "unstable", "undecided")
        assert {"stable", "multiplier", "growth_rate", "frequency"} <= rec.keys()
        assert rec["multiplier"] >= 1.0
    assert d["mss"]["out"]["verdict"] == ref.verdict
    assert d["mss"]["out"]["multiplier"] == pytest.approx(ref.multiplier, rel=1e-12)
    assert main(["stability", "--json", str(out), "--eps", "0", *tiny]) == 2


def test_example_takes_a_named_setting_with_params_on_top(tmp_path):
    """``example --setting converged``: the sweep's converged base (k_c = 3e8 N/m, the
    joint's jump as an unknown on the jump grid, dt_elements = 1, eps = 0.3 1/s) with
    ``--param`` on top, the force that of the API at those inputs; ``--setting paper``:
    the rigid contact and the DFT of the samples; ``--path`` overrides a setting's own
    (a small mesh: 12 beam and 4 pier elements, N = 3, 1001 frequencies)."""
    from pviaduct_lite.studies.claims import CONVERGED_NUMERICS, PAPER_NUMERICS
    from pviaduct_lite.studies.example import run_example

    small = [a for kv in ("n_beam=12", "n_pier=4", "n_harmonics=3", "n_freq=1001")
             for a in ("--param", kv)]
    conv = tmp_path / "c.json"
    r = run("example", "--json", str(conv), "--setting", "converged", "--param", "k_c=1e9",
            *small)
    assert r.returncode == 0, r.stderr
    d = json.loads(conv.read_text())
    assert (d["setting"], d["path"], d["eps"]) == ("converged", "jump",
                                                   CONVERGED_NUMERICS.eps)
    assert d["parameters"]["k_c"] == 1e9 and d["parameters"]["n_freq"] == 1001
    assert d["parameters"]["dt_elements"] == 1
    p = Parameters.paper().replace(k_c=1e9, n_beam=12, n_pier=4, n_harmonics=3, n_freq=1001,
                                   dt_elements=1)
    ex = run_example(p, eps=CONVERGED_NUMERICS.eps, path="jump")
    got = np.array([complex(*z) for z in d["mass"]["in"]["force"]])
    np.testing.assert_allclose(got, ex.planes["in"].models["mass"].force, rtol=1e-12)
    paper = tmp_path / "p.json"
    r = run("example", "--json", str(paper), "--setting", "paper", *small)
    assert r.returncode == 0, r.stderr
    d = json.loads(paper.read_text())
    assert (d["path"], d["eps"], d["parameters"]["k_c"]) == ("samples", PAPER_NUMERICS.eps,
                                                             "inf")
    r = run("example", "--json", str(paper), "--setting", "paper", "--path", "integral",
            *small)
    assert r.returncode == 0 and json.loads(paper.read_text())["path"] == "integral"
    r = run("example", "--json", str(tmp_path / "x.json"), "--setting", "fast")
    assert r.returncode == 2 and "--setting" in r.stderr
