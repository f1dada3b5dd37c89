"""Benchmark of the stiff contact (chapter 11): ``python -m pviaduct_lite.interfaces.bench_stiff
[--repeat N] [--k-c K] [--out DIR]``.

Times the periodic method for one plane and both vehicles (the interaction force and the
displacement under the vehicle, from the unit-load responses on) in three settings, at a
contact spring k_c (default 1e9 N/m), chapter 9's fast window (eps = 0.3 1/s, 8001
frequencies on 60 samples, 16001 on the jump grid):

* the converged path before chapter 11: the integrated path on 60 samples;
* the jump as an unknown on the same 60 samples;
* the jump on the jump grid (120 samples, twice the band: chapter 11's; the converged
  setting takes it with 12001 frequencies).

Median and range of ``repeat`` runs per plane, in this process (the cell is built in
each run).  Writes ``bench_stiff.json`` and ``bench_stiff.png`` to ``--out``.  SI units.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from ..files.paths import output_dir
from ..model.parameters import Parameters
from ..periodic.coupling import vehicle_response
from ..studies.stiff_contact import jump_grid


def settings(k_c: float) -> dict[str, tuple[Parameters, str]]:
    """The three settings (parameters, path) of the benchmark at the contact k_c (N/m)."""
    p = Parameters.paper().replace(k_c=k_c, n_freq=8001)
    return {"integral path, 60 samples": (p, "integral"),
            "jump, 60 samples": (p, "jump"),
            "jump, jump grid": (jump_grid(p), "jump")}


def run(repeat: int = 3, k_c: float = 1e9) -> dict:
    """Seconds per run, per setting and plane: {'median', 'min', 'max', 'runs'}."""
    out: dict = {"k_c": k_c, "repeat": repeat, "eps": 0.3, "planes": {}}
    for plane in ("in", "out"):
        rows = {}
        for label, (p, path) in settings(k_c).items():
            ts = []
            for _ in range(repeat):
                t = time.perf_counter()
                vehicle_response(p, plane, eps=0.3, path=path)
                ts.append(time.perf_counter() - t)
            rows[label] = {"median": float(np.median(ts)), "min": min(ts), "max": max(ts),
                           "runs": ts}
        out["planes"][plane] = rows
    return out


def plot(result: dict, path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.6))
    labels = list(next(iter(result["planes"].values())))
    x = np.arange(len(labels))
    for i, (plane, rows) in enumerate(result["planes"].items()):
        med = np.array([rows[k]["median"] for k in labels])
        lo = med - np.array([rows[k]["min"] for k in labels])
        hi = np.array([rows[k]["max"] for k in labels]) - med
        ax.bar(x + 0.38 * (i - 0.5), med, 0.36, yerr=[lo, hi], capsize=3,
               label={"in": "in-plane", "out": "out-of-plane"}[plane])
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("time per plane, both vehicles [s]")
    ax.set_title(f"periodic method at k_c = {result['k_c']:.0e} N/m (median and range of "
                 f"{result['repeat']} runs)", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--k-c", type=float, default=1e9, help="contact spring, N/m")
    ap.add_argument("--out", default="bench_output", metavar="DIR")
    args = ap.parse_args(argv)
    if args.repeat < 1 or not (np.isfinite(args.k_c) and args.k_c > 0):
        ap.error("--repeat >= 1 and a finite --k-c > 0 are required")
    result = run(args.repeat, args.k_c)
    d = output_dir(args.out)
    (d / "bench_stiff.json").write_text(json.dumps(result, indent=1))
    plot(result, d / "bench_stiff.png")
    for plane, rows in result["planes"].items():
        base = rows["integral path, 60 samples"]["median"]
        print(f"{plane}: " + "; ".join(
            f"{k} {v['median']:.2f} s ({v['min']:.2f}-{v['max']:.2f}, x{v['median'] / base:.1f})"
            for k, v in rows.items()))
    print(f"wrote {d / 'bench_stiff.json'} and {d / 'bench_stiff.png'}")
    return result


if __name__ == "__main__":
    main()
