"""Benchmark: ``python -m pviaduct_lite.interfaces.bench [--repeat N] [--skip-example] [--skip-time-domain]
[--skip-sweep] [--skip-stability]``.

Measures, on this machine:

1. the time to form and solve the Floquet-reduced cell system at one (omega, k),
   per plane: the banded solver (:class:`FloquetSolver`) and the sparse-LU
   reference, with 1 and with 61 load vectors sharing one matrix (median of
   ``repeat`` runs);
2. the paper-size example (both vehicles, both planes) in a fresh process: wall
   time and peak resident memory;
3. the speed-up of the vectorised unit-load computation over the straightforward
   method (one sparse solve per frequency and per harmonic), both run in the same
   process on the same reduced frequency grid, and their agreement;
4. the time-domain check (:mod:`pviaduct_lite.time_domain`, 13 spans, both vehicles,
   cosine and sine runs) against the periodic method for the same result, each in a
   fresh process: wall time, peak memory, ratio; and the time step side by side in one
   fresh process (:mod:`pviaduct_lite.time_domain.benchmark`): ms per step of the banded Cholesky, of
   SuperLU (``solver='splu'``) and of the step before the sub-package (from the git
   history), their ratios and the largest difference of the histories
   (``bench_output/bench_time_domain.png``).
5. the sweep engine (:mod:`pviaduct_lite.studies.sweep`) at the converged setting: one point
   in a fresh process, points per second with 1 and 2 LocalCluster workers, the
   cluster start, the cache-hit cost of a rerun and each worker's peak memory
   (``bench_output/bench_sweep.png``).
6. the stability verdict per plane, by stage (:mod:`~pviaduct_lite.interfaces.bench_stability`,
   ``bench_output/bench_stability.png``).

Writes ``bench_output/bench.json`` and ``bench_output/bench.png``.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

from ..periodic.cell import build_cell
from ..periodic.floquet import FloquetSolver, solve_sparse
from ..model.parameters import Parameters
from ..files.paths import output_dir
from ..model.planes import PLANES
from ..periodic.rayleigh import seismic_trace


def _median_time(fn, repeat: int) -> float:
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def run(repeat: int = 300) -> dict:
    p = Parameters.paper()
    trace = seismic_trace(p)            # the seismic (omega_s, k_s) of the paper's example
    omega, k = trace.omega, trace.k
    rng = np.random.default_rng(0)
    out: dict = {"machine": platform.processor() or platform.machine(),
                 "python": platform.python_version(), "numpy": np.__version__,
                 "omega": omega, "k": k, "repeat": repeat, "planes": {}}
    for plane, spec in PLANES.items():
        cell = build_cell(p, plane)
        s = FloquetSolver(cell)
        f1 = np.zeros(cell.ndof)
        f1[cell.beam_dof(37, spec.transverse)] = 1.0
        f61 = rng.standard_normal((cell.ndof, 61))
        lu = s.factor(omega, k)
        rhs61 = f61[s.dofs].astype(complex)
        res = {
            "ndof": cell.ndof, "bandwidth": s.bandwidth,
            "banded_form_factor_s": _median_time(lambda: s.factor(omega, k), repeat),
            "banded_form_solve_1_s": _median_time(lambda: s.solve(omega, k, f1), repeat),
            "banded_solve_61_factored_s": _median_time(lambda: s.solve_factored(lu, rhs61), repeat),
            "banded_form_solve_61_s": _median_time(lambda: s.solve(omega, k, f61), repeat),
            "sparse_form_solve_1_s": _median_time(lambda: solve_sparse(cell, omega, k, f1),
                                                  max(20, repeat // 10)),
        }
        u_b, u_s = s.solve(omega, k, f1), solve_sparse(cell, omega, k, f1)
        res["relative_difference"] = float(np.abs(u_b - u_s).max() / np.abs(u_s).max())
        out["planes"][plane] = res
    return out


def run_example_child() -> None:
    """Run the paper-size example and print wall time and peak RSS (child process)."""
    import resource

    from ..studies.example import run_example

    t0 = time.perf_counter()
    run_example(Parameters.paper())
    sec = time.perf_counter() - t0
    # Linux reports KiB; the whole computation runs in this one process
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(json.dumps({"seconds": sec, "peak_rss_bytes": own}))


def example_cost() -> dict:
    """Wall time and peak memory of the full example, measured in a fresh process."""
    import subprocess
    import sys

    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c",
                          "from pviaduct_lite.interfaces.bench import run_example_child; run_example_child()"],
                         capture_output=True, text=True, check=True)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["process_seconds"] = time.perf_counter() - t0
    return res


def run_time_domain_child(what: str, n_spans: int) -> None:
    """One side of chapter 8's in-plane check, both vehicles (child process):
    ``what`` = 'time' (the finite viaduct, cosine and sine runs at 4 and 8 steps per
    sample, whose extrapolation chapter 8 compares), 'periodic' (window eps = 0.05/s,
    integrated path) or 'step' (the time step side by side,
    :func:`~pviaduct_lite.time_domain.benchmark.step_comparison`)."""
    import resource

    from ..periodic.coupling import vehicle_response
    from ..time_domain.comparison import CHECK_DEFAULTS, coupled_columns
    from ..time_domain.driver import simulate

    p = Parameters.paper().replace(**CHECK_DEFAULTS)
    t_enter = 2.0
    t0 = time.perf_counter()
    if what == "step":
        from ..time_domain.benchmark import step_comparison

        print(json.dumps(step_comparison(n_spans)))
        return
    if what == "time":
        for spp in (4, 8):
            simulate(p, "in", n_spans, coupled_columns(),
                     t_end=t_enter + (n_spans - 1) * p.L / p.v, t_enter=t_enter,
                     steps_per_sample=spp)
    else:
        vehicle_response(p.replace(xi0=-p.v * t_enter), "in", eps=0.05, path="integral")
    sec = time.perf_counter() - t0
    print(json.dumps({"seconds": sec,
                      "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))


def time_domain_cost(n_spans: int = 13) -> dict:
    """The time-domain check against the periodic method for the same result (both
    vehicles, in-plane, every span's 60 samples), each in a fresh process: wall time,
    peak memory and their ratio; and the time step's
    :func:`~pviaduct_lite.time_domain.benchmark.step_comparison`."""
    import subprocess
    import sys

    out: dict = {"n_spans": n_spans}
    for what in ("time", "periodic", "step"):
        r = subprocess.run([sys.executable, "-c",
                            "from pviaduct_lite.interfaces.bench import run_time_domain_child; "
                            f"run_time_domain_child({what!r}, {n_spans})"],
                           capture_output=True, text=True, check=True)
        out[what] = json.loads(r.stdout.strip().splitlines()[-1])
    out["time_over_periodic"] = out["time"]["seconds"] / out["periodic"]["seconds"]
    return out


def plot_step(st: dict, path) -> None:
    """ms per step of each time step of the step comparison."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    label = {"banded": "banded Cholesky", "splu": "SuperLU (solver='splu')",
             "previous": "before the sub-package"}
    names = list(st["ms_per_step"])
    fig, ax = plt.subplots(figsize=(6.5, 2.6))
    ax.barh([label.get(k, k) for k in names], [st["ms_per_step"][k] for k in names])
    for i, k in enumerate(names):
        ax.text(st["ms_per_step"][k], i, f" {st['ms_per_step'][k]:.2f} ms "
                f"({st['speedup_over'][k]:.2f} x banded)", va="center", fontsize=8)
    ax.set_xlabel("wall time per step [ms]")
    ax.set_title(f"time domain, {st['n_spans']} spans, both vehicles, cosine and sine",
                 fontsize=9)
    ax.set_xlim(0, 1.6 * max(st["ms_per_step"].values()))
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def speedup(n_freq_reduced: int = 41, n_freq_fast: int = 4001) -> dict:
    """Vectorised eq. 3 against one sparse solve per frequency and per harmonic.

    Both evaluate the same frequency sum at the contact samples for the 60
    harmonics of the paper, in-plane, on ``n_freq_reduced`` frequencies spread
    over the paper's grid; returns the time per frequency of each and the
    extrapolation to the full size (60001 frequencies, two planes).  The
    vectorised method is timed on ``n_freq_fast`` frequencies (it works in
    blocks; a block of 41 would time its fixed overhead), and both are compared
    on the ``n_freq_reduced`` common frequencies.
    """
    from ..periodic.receptance import MovingLoadCell
    from ..periodic.sampling import harmonics_for, sampling

    p = Parameters.paper()
    grid = sampling(p)
    om = grid.omega[np.linspace(0, p.n_freq - 1, n_freq_reduced).astype(int)]
    psi = seismic_trace(p).psi_dot          # psi' of the paper's example, rad/s
    j = harmonics_for(p.n_harmonics, grid.samples_per_span)
    cell = build_cell(p, "in")
    mlc = MovingLoadCell(cell, stride=p.dt_elements)
    t_c = mlc.x / p.v
    k0 = (om - psi) / p.v
    W = np.exp(1j * np.outer(om, t_c))
    fast = mlc.accumulate(mlc.frequency_part(om), k0, j, W)
    om_f = grid.omega[np.linspace(0, p.n_freq - 1, n_freq_fast).astype(int)]
    t0 = time.perf_counter()
    mlc.accumulate(mlc.frequency_part(om_f), (om_f - psi) / p.v, j,
                   np.exp(1j * np.outer(om_f, t_c)))
    t_fast = time.perf_counter() - t0
    t0 = time.perf_counter()
    slow = np.zeros_like(fast)
    dofs = cell.beam_dof(mlc.contacts, PLANES["in"].transverse)
    for b, w in enumerate(om):
        for i, jj in enumerate(j):
            k = k0[b] - 2 * np.pi * jj / p.L
            u = solve_sparse(cell, w, k, mlc.load_vector(k))
            slow[:, i] += W[b] * u[dofs]
    t_slow = time.perf_counter() - t0
    per_fast, per_slow = t_fast / len(om_f), t_slow / len(om)
    return {"n_freq_reduced": n_freq_reduced, "harmonics": len(j),
            "fast_s_per_frequency": per_fast, "straightforward_s_per_frequency": per_slow,
            "speedup": per_slow / per_fast,
            "straightforward_full_size_estimate_s": per_slow * p.n_freq * 2,
            "relative_difference": float(np.abs(fast - slow).max() / np.abs(slow).max())}


def run_point_child() -> None:
    """One point of the claim map at the converged setting (chapter 9's ``claim_point``,
    paper-size model): wall time and peak RSS (child process, BLAS threads pinned)."""
    import resource

    from ..studies.claims import claim_point, setting

    p, numerics = setting("converged")
    t0 = time.perf_counter()
    claim_point(p, numerics)
    sec = time.perf_counter() - t0
    print(json.dumps({"seconds": sec,
                      "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))


def _peak_rss_bytes() -> int:
    """The peak RSS of the calling process (run on each Dask worker), bytes (Linux: KiB)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def sweep_cost(n_points: int = 8, repeat: int = 3, workers: tuple[int, ...] = (1, 2)) -> dict:
    """The sweep engine (:mod:`pviaduct_lite.studies.sweep`) at the converged setting, paper size.

    (a) one ``claim_point`` in a fresh process with the BLAS threads pinned to 1 (median
    of ``repeat``); (b) points per second of ``run_sweep`` on ``n_points`` points
    (f_s = 1, 2, ... Hz) with a LocalCluster of each number of ``workers``, from an empty
    cache, the cluster started (and timed) before the sweep; (c) a rerun of the same sweep,
    every point a cache hit, seconds per point; (d) each worker's peak RSS after the sweep.
    """
    import os
    import subprocess
    import sys
    import tempfile

    from distributed import Client

    from ..studies.claims import setting
    from ..studies.sweep import THREAD_VARIABLES, local_cluster, run_sweep

    env = dict(os.environ, **{v: "1" for v in THREAD_VARIABLES})
    runs = []
    for _ in range(repeat):
        r = subprocess.run([sys.executable, "-c",
                            "from pviaduct_lite.interfaces.bench import run_point_child; run_point_child()"],
                           capture_output=True, text=True, check=True, env=env)
        runs.append(json.loads(r.stdout.strip().splitlines()[-1]))
    base, numerics = setting("converged")
    grid = {"f_s": [float(f) for f in range(1, n_points + 1)]}
    out: dict = {"setting": "converged", "n_points": n_points, "grid": grid,
                 "cpu_count": os.cpu_count(),
                 "point": {"seconds_runs": [r["seconds"] for r in runs],
                           "seconds": float(np.median([r["seconds"] for r in runs])),
                           "peak_rss_bytes": max(r["peak_rss_bytes"] for r in runs)},
                 "workers": {}}
    for w in workers:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            cluster = local_cluster(w)
            client = Client(cluster)
            client.wait_for_workers(w)
            start = time.perf_counter() - t0
            try:
                r = run_sweep(base, grid, tmp, numerics=numerics, client=client, progress=False)
                rss = client.run(_peak_rss_bytes)
            finally:
                client.close()
                cluster.close()
            if not r.complete or r.computed != n_points:
                raise RuntimeError(f"sweep with {w} workers: {r.computed} computed, "
                                   f"failures {r.failures}")
            hit = run_sweep(base, grid, tmp, numerics=numerics, progress=False)
            assert hit.cached == n_points and hit.computed == 0
            on_worker = [json.loads(f.read_text())["seconds"]
                         for f in (Path(tmp) / "points").glob("*.json")]
        out["workers"][str(w)] = {
            "cluster_start_s": start, "sweep_s": r.seconds,
            "points_per_s": n_points / r.seconds,
            "points_per_s_with_start": n_points / (r.seconds + start),
            "worker_point_seconds_median": float(np.median(on_worker)),
            "cache_hit_rerun_s": hit.seconds,
            "cache_hit_s_per_point": hit.seconds / n_points,
            "worker_peak_rss_bytes": sorted(rss.values())}
    one = out["workers"][str(workers[0])]["points_per_s"]
    for w, d in out["workers"].items():
        d["speedup_over_1_worker"] = d["points_per_s"] / one
    out["serial_points_per_s"] = 1 / out["point"]["seconds"]
    return out


def plot_sweep(sw: dict, path) -> None:
    """Points per second of the sweep against the number of workers."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = np.array([int(k) for k in sw["workers"]])
    pps = np.array([d["points_per_s"] for d in sw["workers"].values()])
    pps_start = np.array([d["points_per_s_with_start"] for d in sw["workers"].values()])
    fig, ax = plt.subplots(figsize=(5, 3.4))
    ax.plot(w, pps, "o-", label="run_sweep (cluster already started)")
    ax.plot(w, pps_start, "s--", label="including the cluster start")
    ax.plot(w, pps[0] * w / w[0], "k:", lw=1, label="linear from 1 worker")
    ax.axhline(sw["serial_points_per_s"], color="C3", lw=1,
               label="1 / claim_point in a fresh process")
    ax.set_xticks(w)
    ax.set_xlabel("LocalCluster workers (1 thread each, BLAS pinned)")
    ax.set_ylabel("points per second [1/s]")
    ax.set_ylim(bottom=0)
    ax.set_title(f"claim-map sweep, converged setting, {sw['n_points']} points")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def plot(result: dict, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [("banded_form_factor_s", "banded: form + LU"),
            ("banded_form_solve_1_s", "banded: form + solve, 1 load"),
            ("banded_form_solve_61_s", "banded: form + solve, 61 loads"),
            ("sparse_form_solve_1_s", "sparse LU: form + solve, 1 load")]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    y = np.arange(len(keys))
    for i, plane in enumerate(("in", "out")):
        ax.barh(y + 0.2 * (1 - 2 * i), [1e3 * result["planes"][plane][k] for k, _ in keys],
                height=0.4, label=f"{plane}-plane")
    ax.axvline(1.0, color="k", ls="--", lw=1, label="1 ms target")
    ax.set_yticks(y, [t for _, t in keys])
    ax.set_xlabel("wall time per (omega, k) [ms]")
    ax.set_title("Floquet-reduced cell, 120 beam + 16 pier elements")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=300)
    ap.add_argument("--skip-example", action="store_true", help="skip the full example")
    ap.add_argument("--skip-time-domain", action="store_true",
                    help="skip the time-domain check's cost")
    ap.add_argument("--skip-sweep", action="store_true",
                    help="skip the sweep engine's cost (Dask LocalCluster, ~1-2 min)")
    ap.add_argument("--skip-stability", action="store_true", help="skip the verdict's cost")
    ap.add_argument("--out", default="bench_output", metavar="DIR",
                    help="folder of bench.json and the figures (default bench_output/ "
                         "under the working directory)")
    args = ap.parse_args()
    result = run(args.repeat)
    result["speedup"] = speedup()
    if not args.skip_example:
        result["example"] = example_cost()
    if not args.skip_time_domain:
        result["time_domain"] = time_domain_cost()
    if not args.skip_sweep:
        result["sweep"] = sweep_cost()
    if not args.skip_stability:          # prints its own lines, writes its figure
        from .bench_stability import main as stability_main
        result["stability"] = stability_main(["--out", args.out])
    d = output_dir(args.out)
    (d / "bench.json").write_text(json.dumps(result, indent=1))
    plot(result, d / "bench.png")
    if "sweep" in result:
        plot_sweep(result["sweep"], d / "bench_sweep.png")
    if "time_domain" in result:
        plot_step(result["time_domain"]["step"], d / "bench_time_domain.png")
    for plane, r in result["planes"].items():
        print(f"{ {'in': 'in-plane', 'out': 'out-of-plane'}[plane]}: {r['ndof']} dofs, half-bandwidth {r['bandwidth']}; "
              f"form+factor {1e3 * r['banded_form_factor_s']:.3f} ms, "
              f"form+solve 1 load {1e3 * r['banded_form_solve_1_s']:.3f} ms, "
              f"61 loads {1e3 * r['banded_form_solve_61_s']:.3f} ms "
              f"(solve only {1e3 * r['banded_solve_61_factored_s']:.3f} ms); "
              f"sparse LU {1e3 * r['sparse_form_solve_1_s']:.3f} ms; "
              f"max rel. difference {r['relative_difference']:.1e}")
    s = result["speedup"]
    print(f"eq. 3, in-plane, {s['harmonics']} harmonics: vectorised {1e3 * s['fast_s_per_frequency']:.3f} ms "
          f"per frequency, straightforward {1e3 * s['straightforward_s_per_frequency']:.1f} ms: "
          f"speed-up x{s['speedup']:.0f} (max rel. difference {s['relative_difference']:.1e}); the "
          f"straightforward method would take ~{s['straightforward_full_size_estimate_s'] / 3600:.1f} h at full size")
    if "example" in result:
        e = result["example"]
        print(f"full example (both vehicles, both planes, paper size): {e['seconds']:.1f} s wall, "
              f"peak memory {e['peak_rss_bytes'] / 2**20:.0f} MiB")
    if "time_domain" in result:
        e = result["time_domain"]
        print(f"time-domain check, in-plane, both vehicles, {e['n_spans']} spans: "
              f"{e['time']['seconds']:.1f} s, {e['time']['peak_rss_bytes'] / 2**20:.0f} MiB; "
              f"periodic method for the same result {e['periodic']['seconds']:.1f} s, "
              f"{e['periodic']['peak_rss_bytes'] / 2**20:.0f} MiB; "
              f"ratio x{e['time_over_periodic']:.2f}")
        st = e["step"]
        print("time step, ms per step: " + ", ".join(
            f"{k} {v:.3f} (x{st['speedup_over'][k]:.2f})" for k, v in st["ms_per_step"].items())
            + "; largest difference from SuperLU's histories: " + ", ".join(
            f"{k} {v:.1e}" for k, v in st["largest_difference_from_splu"].items()))
    if "sweep" in result:
        e = result["sweep"]
        rates = ", ".join(f"{k} worker(s) {v['points_per_s']:.2f} pt/s (start {v['cluster_start_s']:.1f} s, "
                          f"peak RSS {max(v['worker_peak_rss_bytes']) / 2**20:.0f} MiB)"
                          for k, v in e["workers"].items())
        hit = max(v["cache_hit_s_per_point"] for v in e["workers"].values())
        print(f"sweep, converged setting, {e['n_points']} points: one point {e['point']['seconds']:.2f} s "
              f"in a fresh process; {rates}; cache hit {1e3 * hit:.1f} ms per point "
              f"(figure {d / 'bench_sweep.png'})")
    print(f"wrote {d / 'bench.json'} and {d / 'bench.png'}")


if __name__ == "__main__":
    main()
