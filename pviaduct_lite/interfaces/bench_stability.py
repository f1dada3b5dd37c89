"""Benchmark of the stability verdict: ``python -m pviaduct_lite.interfaces.bench_stability
[--out DIR]`` (also run by ``python -m pviaduct_lite.interfaces.bench``).

For a few points of the book's stability chapter (chapter 8's check material), the wall
time of :func:`~pviaduct_lite.periodic.crossing_stability.crossing_stability` for one
plane and both vehicles (they share every integral), split by stage: the counting line
(its evaluations of D share the cell's frequency part), Muller's iterations at the
count's setting, and the polish at N.  Each stage's evaluations are counted.  Each point
runs ``--repeats`` times (3): the wall time reported is the median, with the range (a
shared machine's times move by some 20 % from run to run); the stages are the last
run's.  Writes ``DIR/bench_stability.json`` and ``DIR/bench_stability.png``.  Seconds,
on this machine.
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter

import numpy as np

from ..files.paths import output_dir
from ..model.parameters import Parameters
from ..periodic import stability as st
from ..periodic.crossing_stability import crossing_stability
from ..time_domain.comparison import CHECK_DEFAULTS

#: (label, plane, k_c N/m, v m/s) at the check's material
POINTS = [("out 3e8 N/m 100 m/s (mass unstable)", "out", 3e8, 100.0),
          ("out 1e8 N/m 130 m/s (mass unstable)", "out", 1e8, 130.0),
          ("out 3e8 N/m 80 m/s (stable)", "out", 3e8, 80.0),
          ("in 3e8 N/m 100 m/s (stable)", "in", 3e8, 100.0)]


def stability_cost(repeats: int = 3) -> list[dict]:
    """Per point: seconds (median of ``repeats`` runs, and all of them) and the last
    run's evaluations and seconds of each stage, and the verdicts."""
    rows = []
    for label, plane, kc, v in POINTS:
        runs = [_one_point(plane, kc, v) for _ in range(max(1, repeats))]
        row = runs[-1]
        times = sorted(r["seconds"] for r in runs)
        row.update(label=label, seconds=float(np.median(times)), runs=times)
        rows.append(row)
    return rows


def _one_point(plane: str, kc: float, v: float) -> dict:
    """One run of one point: its seconds, the stages' evaluations and seconds."""
    original = st.FreeVibration.coefficients_on_line
    calls: Counter = Counter()
    secs: Counter = Counter()
    fine_harmonics = []

    def timed(self, sigmas, _orig=original, _calls=calls, _secs=secs,
              _fine=fine_harmonics):
        t0 = time.perf_counter()
        out = _orig(self, sigmas)
        stage = ("line" if len(sigmas) > 1 else          # a count (or recount)
                 "polish" if self.p.n_harmonics == _fine[0] else "muller")
        _calls[stage] += len(sigmas)
        _secs[stage] += time.perf_counter() - t0
        return out

    p = Parameters.paper().replace(**CHECK_DEFAULTS).replace(k_c=kc, v=v)
    fine_harmonics.append(p.n_harmonics)
    st.FreeVibration.coefficients_on_line = timed
    try:
        t0 = time.perf_counter()
        r = crossing_stability(p, plane)
        total = time.perf_counter() - t0
    finally:
        st.FreeVibration.coefficients_on_line = original
    return {"seconds": total,
            "stages": {k: {"evaluations": calls[k], "seconds": secs[k]}
                       for k in ("line", "muller", "polish")},
            "verdicts": {m: x.verdict for m, x in r.items()},
            "growth_rate": {m: x.growth_rate for m, x in r.items()}}


def plot(rows: list[dict], path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    left = [0.0] * len(rows)
    for stage, color in (("line", "C0"), ("muller", "C1"), ("polish", "C2")):
        w = [r["stages"][stage]["seconds"] for r in rows]
        n = [r["stages"][stage]["evaluations"] for r in rows]
        ax.barh(range(len(rows)), w, left=left, color=color,
                label=f"{stage} (evaluations of D: {', '.join(map(str, n))})")
        left = [a + b for a, b in zip(left, w)]
    ax.set_yticks(range(len(rows)), [r["label"] for r in rows], fontsize=8)
    ax.axvline(5.0, color="k", ls=":", label="issue 17's 5 s (one plane, both vehicles)")
    for i, r in enumerate(rows):
        ax.plot(r["runs"], [i] * len(r["runs"]), "k|", ms=12)
    ax.set_xlabel("wall time, one plane, both vehicles [s] (bars: last run; |: each run)")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.4, -0.18), ncol=2)
    ax.set_title("Stability verdict: time by stage")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="bench_output", metavar="DIR")
    ap.add_argument("--repeats", type=int, default=3, help="runs per point (median)")
    args = ap.parse_args(argv)
    rows = stability_cost(args.repeats)
    d = output_dir(args.out)
    (d / "bench_stability.json").write_text(json.dumps(rows, indent=1))
    plot(rows, d / "bench_stability.png")
    for r in rows:
        print(f"stability, {r['label']}: {r['seconds']:.1f} s (median; "
              f"{r['runs'][0]:.1f}-{r['runs'][-1]:.1f} s; last run: " + ", ".join(
            f"{k} {v['evaluations']} in {v['seconds']:.1f} s" for k, v in r["stages"].items())
            + ") " + ", ".join(f"{m} {v}" for m, v in r["verdicts"].items()))
    print(f"wrote {d / 'bench_stability.json'} and {d / 'bench_stability.png'}")
    return {"points": rows}


if __name__ == "__main__":
    main()
