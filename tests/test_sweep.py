"""The sweep engine (pviaduct_lite.studies.sweep): a complete labelled grid, a cache that serves
unchanged points and nothing stale, resumption after a kill, failed points reported,
bit-for-bit agreement with the serial point function, clear errors on bad grids, and
the installed wheel's command line and worker against a separately started scheduler.

Every point here is the tiny model (12 beam + 4 pier elements, 601 frequencies, N = 3),
~0.1-0.3 s; one LocalCluster of 2 workers serves the in-process sweeps."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")
xr = pytest.importorskip("xarray")
cloudpickle = pytest.importorskip("cloudpickle")

from pviaduct_lite.studies import sweep  # noqa: E402
from pviaduct_lite.studies.claims import Numerics, claim_point, quantity_names  # noqa: E402
from pviaduct_lite.model.parameters import ParameterError, Parameters  # noqa: E402
from pviaduct_lite.files.provenance import numerics_hash  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# the converged setting's contact and jump grid (dt_elements = 1) on a tiny mesh
TINY = dict(n_beam=12, n_pier=4, n_freq=601, n_harmonics=3, k_c=3e8, dt_elements=1)
BASE = Parameters.paper().replace(**TINY)
NUMERICS = Numerics(eps=0.3, path="jump")     # = claims.CONVERGED_NUMERICS
TINY_ARGS = [a for k, v in TINY.items() if k != "k_c" for a in ("--param", f"{k}={v}")]
PINNED = {v: "1" for v in sweep.THREAD_VARIABLES}
# the grid of the first run: theta_s first and descending, so neither sorting nor the
# order of Parameters' fields can pass for the order given
GRID = {"theta_s": [60.0, 30.0], "f_s": [1.0, 2.5, 3.0]}

# the workers unpickle this module's point functions by value (it is not importable there)
cloudpickle.register_pickle_by_value(sys.modules[__name__])


def _env(**extra) -> dict:
    env = dict(os.environ, MPLBACKEND="Agg", **PINNED, **extra)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    return env


def _cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "pviaduct_lite", "sweep", *args],
                          capture_output=True, text=True, env=_env(), cwd=ROOT, **kw)


def _same(a, b) -> bool:
    """Equal bit for bit, NaN equal to NaN."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


#: the tiny model's MSS verdicts (undecided: NaN, see below)
_UNDECIDED = {f"{n}_mss_{pl}" for n in ("stable", "multiplier", "growth_rate", "frequency")
              for pl in ("in", "out")}


def _finite_where_defined(ds, q: str) -> bool:
    """Every value of ``q`` finite, except the frequency of a crossing that is not
    unstable, which is NaN by definition (there is no growing motion), and a verdict
    that is undecided (NaN): the tiny model's N = 3 does not hold the MSS's wheel on
    its contact (20 Hz, above N v / L = 9.4 Hz), so its verdict is undecided."""
    v = np.asarray(ds[q].values, float)
    if q in _UNDECIDED:
        return bool(np.isnan(v).all())
    if q.startswith("frequency_"):
        stable = np.asarray(ds["stable_" + q[len("frequency_"):]].values, float)
        return bool((np.isnan(v) == (stable != 0)).all())
    return bool(np.isfinite(v).all())


def _cache_files(out: Path) -> list[Path]:
    return sorted(f for f in (out / "points").glob("*.json") if not f.name.startswith("."))


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait(timeout=30)


def _group_gone(pgid: int, seconds: float = 15.0) -> bool:
    """Whether no live process (a zombie awaiting its reaper does not count) is left
    in the process group ``pgid`` within ``seconds``."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        ps = subprocess.run(["ps", "-o", "stat=", "-g", str(pgid)], capture_output=True,
                            text=True).stdout.split()
        if all(st.startswith("Z") for st in ps):
            return True
        time.sleep(0.1)
    return False


@pytest.fixture(scope="module")
def client():
    cluster = sweep.local_cluster(2)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def first(client, tmp_path_factory):
    out = tmp_path_factory.mktemp("first")
    return out, sweep.run_sweep(BASE, GRID, out, numerics=NUMERICS, client=client,
                                progress=False)


# ---------------------------------------------------------------- the grid
def test_grid_is_complete_and_labelled(first):
    out, r = first
    n = math.prod(len(v) for v in GRID.values())
    assert (r.computed, r.cached, r.failures, r.complete) == (n, 0, [], True)
    assert len(_cache_files(out)) == n
    for ds in (r.dataset, xr.open_dataset(out / "grid.nc")):
        assert list(ds["failed"].dims) == list(GRID)
        assert list(ds.sizes) == list(GRID)
        for name, values in GRID.items():
            assert ds[name].values.tolist() == values
            assert ds[name].attrs["units"] == {"theta_s": "deg", "f_s": "Hz"}[name]
        assert set(ds.data_vars) == set(quantity_names()) | {"failed"}
        for q, (unit, _) in quantity_names().items():
            assert ds[q].dims == tuple(GRID)
            assert ds[q].attrs["units"] == unit
            assert _finite_where_defined(ds, q), q      # theta_s != 0: nothing NaN
        assert int(ds["failed"].sum()) == 0
        assert json.loads(ds.attrs["failures"]) == []
        assert ds.attrs["numerics_hash"] == numerics_hash()
        assert json.loads(ds.attrs["base_parameters"])["n_beam"] == 12
    back = xr.open_dataset(out / "grid.nc")
    for q in quantity_names():
        assert _same(back[q].values, r.dataset[q].values), q
    back.close()
    # a value of the grid is the one of its own coordinates (not a neighbour's)
    d = json.loads(next(iter(_cache_files(out))).read_text())
    c = {k: d["parameters"][k] for k in GRID}
    got = r.dataset.sel(c)
    assert all(_same(got[q].item(), np.nan if d["values"][q] is None else d["values"][q])
               for q in quantity_names())


def test_second_run_computes_nothing(first, client):
    out, r = first
    again = sweep.run_sweep(BASE, GRID, out, numerics=NUMERICS, client=client, progress=False)
    assert (again.computed, again.cached) == (0, r.computed)
    for q in quantity_names():
        assert _same(again.dataset[q].values, r.dataset[q].values)
    # nothing is started when every point is cached: no client, no scheduler address
    third = sweep.run_sweep(BASE, GRID, out, numerics=NUMERICS, scheduler="tcp://0.0.0.0:9",
                            progress=False)
    assert (third.computed, third.cached) == (0, r.computed)


def test_changed_code_hash_or_numerics_recomputes_everything(first, client, tmp_path):
    out, r = first
    n = r.computed
    # the folder's cache as it is, under a different numerics hash of the code
    (tmp_path / "points").mkdir()
    for f in _cache_files(out):
        (tmp_path / "points" / f.name).write_text(f.read_text())
    other = sweep.run_sweep(BASE, GRID, tmp_path, numerics=NUMERICS, client=client,
                            progress=False, code_hash="different")
    assert (other.computed, other.cached) == (n, 0)
    assert len(_cache_files(tmp_path)) == 2 * n
    assert other.dataset.attrs["numerics_hash"] == "different"
    # the same point function, so the same values (the hash only guards the cache)
    for q in quantity_names():
        assert _same(other.dataset[q].values, r.dataset[q].values)
    # a changed window is another point too
    eps = sweep.run_sweep(BASE, GRID, tmp_path, numerics=Numerics(eps=0.31), client=client,
                          progress=False)
    assert (eps.computed, eps.cached) == (n, 0)
    # and the original hash still finds its own points
    back = sweep.run_sweep(BASE, GRID, tmp_path, numerics=NUMERICS, client=client,
                           progress=False)
    assert (back.computed, back.cached) == (0, n)


# ------------------------------------------------------------ failed point
class DeliberateFailure(RuntimeError):
    pass


def failing_point(p: Parameters, numerics: Numerics) -> dict[str, float]:
    if p.f_s == 2.0:
        raise DeliberateFailure(f"no solution at f_s = {p.f_s} Hz")
    return claim_point(p, numerics)


def test_failed_point_is_reported_and_others_complete(client, tmp_path):
    grid = {"f_s": [1.0, 2.0, 3.0], "theta_s": [45.0]}
    r = sweep.run_sweep(BASE, grid, tmp_path, numerics=NUMERICS, client=client,
                        progress=False, point=failing_point)
    assert not r.complete
    assert (r.computed, r.cached, len(r.failures)) == (2, 0, 1)
    f = r.failures[0]
    assert f.coords == {"f_s": 2.0, "theta_s": 45.0}
    assert "DeliberateFailure" in f.error and "no solution at f_s = 2.0 Hz" in f.error
    for ds in (r.dataset, xr.open_dataset(tmp_path / "grid.nc")):
        assert ds["failed"].values[:, 0].tolist() == [0, 1, 0]
        assert json.loads(ds.attrs["failures"]) == [{"coords": f.coords, "error": f.error}]
        for q in quantity_names():
            v = ds[q].values[:, 0]
            d0, d1 = ds[q].dims
            assert math.isnan(v[1]), q
            assert _finite_where_defined(ds.isel({d0: [0, 2], d1: [0]}), q), q
    # the failed point is not cached: a rerun without the failure computes it alone
    # (on the same client, whose scheduler has just seen the same task fail)
    assert len(_cache_files(tmp_path)) == 2
    again = sweep.run_sweep(BASE, grid, tmp_path, numerics=NUMERICS, client=client,
                            progress=False)
    assert (again.computed, again.cached, again.failures) == (1, 2, [])
    assert int(again.dataset["failed"].sum()) == 0
    for q in quantity_names():
        assert _finite_where_defined(again.dataset, q), q
        assert _same(again.dataset[q].values[[0, 2]], r.dataset[q].values[[0, 2]])


def short_point(p: Parameters, numerics: Numerics) -> dict[str, float]:
    q = claim_point(p, numerics)
    if p.f_s == 3.0:
        del q["joint_step_in"]                     # a point function that forgets one
    return q


def test_missing_quantity_is_a_failure_not_a_nan(client, tmp_path):
    grid = {"f_s": [1.0, 3.0], "theta_s": [45.0]}
    r = sweep.run_sweep(BASE, grid, tmp_path, numerics=NUMERICS, client=client,
                        progress=False, point=short_point)
    assert (r.computed, len(r.failures)) == (1, 1)
    assert r.failures[0].coords == {"f_s": 3.0, "theta_s": 45.0}
    assert "no value for joint_step_in" in r.failures[0].error
    assert r.dataset["failed"].values[:, 0].tolist() == [0, 1]
    # a cache file that lacks a quantity is not a hit: it is computed again
    (f,) = _cache_files(tmp_path)
    doc = json.loads(f.read_text())
    del doc["values"]["accel_max_mss_in"]
    f.write_text(json.dumps(doc))
    again = sweep.run_sweep(BASE, grid, tmp_path, numerics=NUMERICS, client=client,
                            progress=False)
    assert (again.computed, again.cached, again.failures) == (2, 0, [])
    assert np.isfinite(again.dataset["accel_max_mss_in"].values).all()


# ---------------------------------------------------------------- bit for bit
SERIAL = """
import json, sys
from pviaduct_lite.studies.claims import (Numerics, claim_point, claim_quantities,
                                  harmonic_check)
from pviaduct_lite.studies.example import run_example
from pviaduct_lite.studies.stability_map import stability_quantities
from pviaduct_lite.model.parameters import Parameters
base, points = json.loads(sys.argv[1])
out = []
for c in points:
    p = Parameters.paper().replace(**base, **c)
    a = claim_point(p, Numerics(eps=0.3, path="jump"))
    ex = run_example(p.replace(include_weight=True), eps=0.3, path="jump",
                     acceleration=True)
    b = claim_quantities(ex, harmonic_check(ex, 2))
    # the verdict under the jump takes the integrated path (stability_path)
    b.update(stability_quantities(p, path="integral"))
    out.append({k: repr(v) for k, v in a.items()})
    assert {k: repr(v) for k, v in b.items()} == out[-1]
print(json.dumps(out))
"""


def test_grid_equals_the_serial_point_bit_for_bit(client, tmp_path):
    # theta_s = 0 included: there the out-of-plane ratios are NaN by design
    grid = {"f_s": [1.5, 4.0], "theta_s": [0.0, 75.0]}
    r = sweep.run_sweep(BASE, grid, tmp_path, numerics=NUMERICS, client=client,
                        progress=False)
    coords = [{"f_s": a, "theta_s": b} for a in grid["f_s"] for b in grid["theta_s"]]
    ref = subprocess.run([sys.executable, "-c", SERIAL, json.dumps([TINY, coords])],
                         capture_output=True, text=True, env=_env(), check=True, cwd=ROOT)
    serial = [{k: float(v) for k, v in d.items()} for d in json.loads(ref.stdout)]
    ds = xr.open_dataset(tmp_path / "grid.nc")
    nan_at_0 = set()
    for c, s in zip(coords, serial):
        for q in quantity_names():
            for got in (ds[q].sel(c).item(), r.dataset[q].sel(c).item()):
                assert got == s[q] or (math.isnan(got) and math.isnan(s[q])), (c, q, got, s[q])
            if math.isnan(s[q]) and not q.startswith("frequency_") and q not in _UNDECIDED:
                assert c["theta_s"] == 0.0, (c, q)
                nan_at_0.add(q)
    ds.close()
    # exactly the out-of-plane ratios (and their dN checks) at theta_s = 0, and the
    # frequency of the largest force harmonic where every harmonic vanishes (besides
    # the stability's frequency of a stable crossing, NaN by definition at every point)
    ratios = {"force_ratio_mean", "force_ratio_rms", "force_ratio_max", "disp_ratio_mean",
              "disp_fraction_mass_higher", "force_variation_ratio", "disp_variation_ratio"}
    assert nan_at_0 == ({f"{q}_out" for q in ratios}
                        | {f"dN_{q}_out" for q in ratios - {"disp_ratio_mean",
                                                            "disp_variation_ratio"}}
                        | {"dN_accel_max_mass_out", "dN_accel_max_mss_out"}
                        | {"felt_freq_mass_out", "felt_freq_mss_out"})


# ----------------------------------------------------------------- bad grids
@pytest.mark.parametrize("items, name, words", [
    (["nope=1:2:2"], "nope", "not a parameter"),
    (["f_s=1:3:0"], "f_s", "COUNT = 0"),
    (["theta_s=0,400"], "theta_s", "outside the allowed range"),
    (["v=-1,100"], "v", "outside the allowed range"),
    (["f_s=1,2,1"], "f_s", "repeated values"),
    (["f_s=1:3:2", "f_s=4"], "f_s", "given twice"),
    (["f_s=1:x:2"], "f_s", "NAME=START:STOP:COUNT"),
    (["include_weight=0,1"], "include_weight", "only numeric"),
    (["k_c=0:1e9:3:log"], "k_c", "geometric"),
])
def test_bad_grid_names_the_parameter(items, name, words, tmp_path, capsys):
    with pytest.raises(ParameterError) as err:
        sweep.check_grid(BASE, sweep.parse_grid(items), NUMERICS)
    assert name in str(err.value) and words in str(err.value)
    # the command line (in this process: the subprocess is test_bad_point_and_workers...):
    # exit code 2, the message on stderr, before any work
    from pviaduct_lite.interfaces.cli import main
    out = tmp_path / "out"
    args = [a for it in items for a in ("--grid", it)]
    rc = main(["sweep", *args, "--out", str(out), "--workers", "1", "--no-progress",
               *TINY_ARGS])
    cap = capsys.readouterr()
    assert rc == 2, (rc, cap.out, cap.err)
    assert cap.err.startswith("error: ") and name in cap.err and words in cap.err
    assert cap.out == ""
    assert not (out / "points").exists() and not (out / "grid.nc").exists()


def test_bad_point_and_workers_fail_before_work(tmp_path):
    with pytest.raises(ParameterError, match="n_harmonics"):
        sweep.check_grid(BASE, {"n_harmonics": [1.0]}, NUMERICS)     # lower N = 0
    with pytest.raises(ParameterError, match="n_beam"):
        sweep.check_grid(BASE, {"n_beam": [12.5]}, NUMERICS)
    with pytest.raises(ParameterError, match="at least one --grid"):
        sweep.parse_grid([])
    for bad, words in ((["--workers", "0"], "--workers = 0"),
                       (["--grid", "theta_s=400"], "theta_s = 400.0 is outside")):
        r = _cli("--grid", "f_s=1,2", *bad, "--out", str(tmp_path), "--no-progress",
                 *TINY_ARGS, timeout=60)
        assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
        assert r.stderr.startswith("error: ") and words in r.stderr, r.stderr
        assert not (tmp_path / "points").exists() and not (tmp_path / "grid.nc").exists()


# ------------------------------------------------------------- kill, resume
def test_killed_sweep_resumes_from_its_cache(client, tmp_path):
    out = tmp_path / "out"
    slow = dict(TINY, n_freq=4001)       # ~0.4 s a point
    base = BASE.replace(n_freq=4001)
    grid = {"f_s": [1.0, 1.5, 2.0, 2.5, 3.0, 3.5], "theta_s": [20.0, 70.0]}
    n = 12
    proc = subprocess.Popen(
        [sys.executable, "-m", "pviaduct_lite", "sweep", "--grid", "f_s=1:3.5:6",
         "--grid", "theta_s=20,70", "--out", str(out), "--workers", "2", "--no-progress",
         *[a for k, v in slow.items() if k != "k_c" for a in ("--param", f"{k}={v}")]],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), cwd=ROOT,
        start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        while len(_cache_files(out)) < 3:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the sweep wrote no points in 90 s"
            time.sleep(0.02)
    finally:
        _kill_group(proc)
    # the whole group is gone (the LocalCluster's nannies and workers too)
    assert _group_gone(proc.pid), subprocess.run(
        ["ps", "-o", "pid,stat,cmd", "-g", str(proc.pid)], capture_output=True, text=True).stdout
    files = _cache_files(out)
    before = len(files)
    assert 3 <= before < n, before
    assert not (out / "grid.nc").exists()
    for f in files:                       # every visible cache file is whole
        assert set(json.loads(f.read_text())["values"]) == set(quantity_names())
    # a torn write under a missing point's own name is not taken for a result
    points = sweep.check_grid(base, grid, NUMERICS)
    keys = [sweep.point_key(p, NUMERICS, numerics_hash()) for p in points]
    present = {f.stem for f in files}
    assert present <= set(keys)
    missing = [k for k in keys if k not in present]
    torn = out / "points" / f"{missing[0]}.json"
    torn.write_text(files[0].read_text()[:200])
    r = sweep.run_sweep(base, grid, out, numerics=NUMERICS, client=client, progress=False)
    assert (r.cached, r.computed, r.failures) == (before, n - before, [])
    for q in quantity_names():
        assert _finite_where_defined(r.dataset, q), q
    files = _cache_files(out)
    assert {f.stem for f in files} == set(keys)
    for f in files:
        assert set(json.loads(f.read_text())["values"]) == set(quantity_names())
    again = sweep.run_sweep(base, grid, out, numerics=NUMERICS, client=client, progress=False)
    assert (again.cached, again.computed) == (n, 0)


# --------------------------------------------------- a separate scheduler
def test_wheel_worker_and_client_against_a_running_scheduler(client, wheel_env, tmp_path):
    """Scale-out as on a cluster (issue 16): the scheduler, the worker and the command
    line are those of the wheel's environment (tests/conftest.py), started outside the
    checkout; the grid they compute equals the LocalCluster's bit for bit."""
    sched_file = tmp_path / "scheduler.json"
    env = dict(wheel_env.env, **PINNED)
    procs = []
    try:
        procs.append(subprocess.Popen(
            [wheel_env.bin("dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(sched_file)],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp_path,
            start_new_session=True))
        deadline = time.monotonic() + 60
        while not sched_file.exists() or not sched_file.read_text().strip():
            assert procs[0].poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen(
            [wheel_env.bin("dask"), "worker", "--scheduler-file", str(sched_file),
             "--nthreads", "1", "--nworkers", "1", "--no-dashboard"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp_path,
            start_new_session=True))
        with distributed.Client(address, timeout=30) as c:
            c.wait_for_workers(1, timeout=60)
            # the worker's BLAS is pinned like the LocalCluster's, and its package is
            # the wheel's, not the checkout's
            envs = c.run(lambda: [os.environ.get(v) for v in sweep.THREAD_VARIABLES])
            assert list(envs.values()) == [["1"] * 3]
            where = c.run(lambda: __import__("pviaduct_lite").__file__)
            assert all(w.startswith(str(wheel_env.root)) for w in where.values()), where
        out = tmp_path / "remote"
        r = subprocess.run(
            [wheel_env.bin("pviaduct"), "sweep", "--scheduler", address, "--grid",
             "f_s=1.5,3.5", "--grid", "theta_s=40", "--out", str(out), "--no-progress",
             *TINY_ARGS], capture_output=True, text=True, env=env, cwd=tmp_path,
            timeout=120)
        assert r.returncode == 0, r.stderr
        summary = json.loads((out / "sweep.json").read_text())
        assert (summary["points"], summary["computed"], summary["cached"]) == (2, 2, 0)
        assert summary["failed"] == []
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGTERM)
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                _kill_group(p)
            except ProcessLookupError:
                pass
    grid = {"f_s": [1.5, 3.5], "theta_s": [40.0]}
    local = sweep.run_sweep(BASE, grid, tmp_path / "local", numerics=NUMERICS,
                            client=client, progress=False)
    remote = xr.open_dataset(out / "grid.nc")
    assert list(remote["failed"].dims) == ["f_s", "theta_s"]
    assert remote["f_s"].values.tolist() == grid["f_s"]
    assert int(remote["failed"].sum()) == 0
    for q in quantity_names():
        assert _finite_where_defined(remote, q), q
        assert _same(remote[q].values, local.dataset[q].values), q
    remote.close()
