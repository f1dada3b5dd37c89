"""Benchmark: ``python -m pviaduct_lite.bench [--repeat N]``.

Measures, on this machine, the time to form and solve the Floquet-reduced cell
system at one (omega, k), per plane: the banded solver (:class:`FloquetSolver`)
and the sparse-LU reference, with 1 and with 61 load vectors sharing one
matrix.  Writes ``bench_output/bench.json`` and ``bench_output/bench.png``.
Timing is the median of ``repeat`` runs (wall clock, perf_counter).
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from .cell import TRANSVERSE, build_cell
from .floquet import FloquetSolver, solve_sparse
from .parameters import Parameters
from .paths import output_dir


def _median_time(fn, repeat: int) -> float:
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def run(repeat: int = 300) -> dict:
    p = Parameters.paper()
    omega, k = 2 * np.pi * 3.0, 0.245
    rng = np.random.default_rng(0)
    out: dict = {"machine": platform.processor() or platform.machine(),
                 "python": platform.python_version(), "numpy": np.__version__,
                 "omega": omega, "k": k, "repeat": repeat, "planes": {}}
    for plane in ("in", "out"):
        cell = build_cell(p, plane)
        s = FloquetSolver(cell)
        f1 = np.zeros(cell.ndof)
        f1[cell.beam_dof(37, TRANSVERSE[plane])] = 1.0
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
    args = ap.parse_args()
    result = run(args.repeat)
    d = output_dir("bench_output")
    (d / "bench.json").write_text(json.dumps(result, indent=1))
    plot(result, d / "bench.png")
    for plane, r in result["planes"].items():
        print(f"{ {'in': 'in-plane', 'out': 'out-of-plane'}[plane]}: {r['ndof']} dofs, half-bandwidth {r['bandwidth']}; "
              f"form+factor {1e3 * r['banded_form_factor_s']:.3f} ms, "
              f"form+solve 1 load {1e3 * r['banded_form_solve_1_s']:.3f} ms, "
              f"61 loads {1e3 * r['banded_form_solve_61_s']:.3f} ms "
              f"(solve only {1e3 * r['banded_solve_61_factored_s']:.3f} ms); "
              f"sparse LU {1e3 * r['sparse_form_solve_1_s']:.3f} ms; "
              f"max rel. difference {r['relative_difference']:.1e}")
    print(f"wrote {d / 'bench.json'} and {d / 'bench.png'}")


if __name__ == "__main__":
    main()
