"""Command line, installed as the console script ``pviaduct`` (the same as ``python -m
pviaduct_lite``; ``pviaduct --version``): ``pviaduct
{bands,seismic,example,timedomain,stability} --json FILE [--param NAME=VALUE ...]``
(``example`` also ``[--setting converged|paper]``) and
``pviaduct sweep --grid NAME=START:STOP:COUNT
... --out DIR [--workers N] [--scheduler ADDR] [--setting converged|paper]``."""

from __future__ import annotations

import argparse
import sys
from typing import Any, Sequence

import numpy as np

from ..files.jsonio import complex_pair, complex_pairs, write_json
from ..model.parameters import ParameterError, Parameters


def _params(args: argparse.Namespace) -> Parameters:
    return Parameters.paper().with_strings(args.param or [])


def cmd_bands(args: argparse.Namespace) -> dict:
    from ..periodic.bands import band_structure
    from ..periodic.cell import build_cell

    p = _params(args)
    E = p.E_inf if args.E is None else args.E
    if not E > 0:
        raise ParameterError(f"--E = {E} must be a real modulus > 0 Pa")
    b = band_structure(build_cell(p, args.plane), n_k=args.n_k, n_bands=args.n_bands, E=E)
    return {"plane": args.plane, "E": E, "kL": b.kL.tolist(),
            "frequencies_Hz": b.f.tolist(),
            "pass_bands_Hz": [list(x) for x in b.pass_bands()],
            "stop_bands_Hz": [list(x) for x in b.stop_bands()],
            "parameters": p.as_dict()}


def cmd_seismic(args: argparse.Namespace) -> dict:
    from ..model.planes import PLANES
    from ..periodic.rayleigh import seismic_trace
    from ..periodic.seismic import seismic_response

    p = _params(args)
    trace = seismic_trace(p)
    w = trace.wave
    out: dict[str, Any] = {"c_S": w.c_S, "c_P": w.c_P, "c_R": w.c_R, "chi_R": w.chi_R,
                           "k_s": trace.k}
    for plane, spec in PLANES.items():
        r = seismic_response(p, plane, trace)
        q = spec.transverse
        out[plane] = {
            "quantity": q,
            "midspan_displacement": complex_pair(r.beam_local(p.L / 2, q)[0]),
            "joint_relative": complex_pairs(r.joint()),
        }
    out["parameters"] = p.as_dict()
    return out


def cmd_example(args: argparse.Namespace) -> dict:
    """The paper's example (chapter 7): the paper's parameters with ``--path`` and
    ``--eps``, or a named setting of the sweep (``--setting``, chapter 9) whose
    parameters and numerics ``--param``, ``--path`` and ``--eps`` then change."""
    from ..studies.claims import setting
    from ..studies.example import run_example, to_json

    if args.setting is None:
        p, path, eps = _params(args), "samples", 0.0
    else:
        base, numerics = setting(args.setting)
        p, path, eps = base.with_strings(args.param or []), numerics.path, numerics.eps
    path = path if args.path is None else args.path
    eps = eps if args.eps is None else args.eps
    if eps < 0:
        raise ParameterError(f"--eps = {eps} must be >= 0 (1/s)")
    out = to_json(run_example(p, eps=eps, path=path))
    out["setting"] = args.setting
    out["path"] = path
    return out


def cmd_timedomain(args: argparse.Namespace) -> dict:
    from ..time_domain.comparison import CHECK_DEFAULTS, compare_with_periodic

    p = Parameters.paper().replace(**CHECK_DEFAULTS).with_strings(args.param or [])
    if args.spans < 5:
        raise ParameterError(f"--spans = {args.spans} must be >= 5 (spans to compare after "
                             "the entry transient)")
    out: dict[str, Any] = {}
    for plane in (("in", "out") if args.plane == "both" else (args.plane,)):
        runs = [compare_with_periodic(p, plane, n_spans=args.spans,
                                      spans=[args.spans - 3, args.spans - 2],
                                      steps_per_sample=s, absorbing_spans=args.absorbing,
                                      periodic={"path": args.path})
                for s in (args.steps_per_sample, 2 * args.steps_per_sample)]
        out[plane] = {"steps_per_sample": {str(args.steps_per_sample): runs[0].as_dict(),
                                           str(2 * args.steps_per_sample): runs[1].as_dict()},
                      "extrapolated": runs[0].extrapolated(runs[1]).as_dict()}
    out["parameters"] = p.as_dict()
    return out


def cmd_stability(args: argparse.Namespace) -> dict:
    """The least stable free vibration per vehicle and plane
    (periodic.crossing_stability: counted at N/2, polished at N)."""
    from ..periodic.crossing_stability import StabilitySetting, crossing_stability

    p = _params(args)
    setting = StabilitySetting(eps=args.eps, window=args.window,
                               count_window=args.count_window)
    out: dict[str, Any] = {"mass": {}, "mss": {}}
    for plane in (("in", "out") if args.plane == "both" else (args.plane,)):
        for m, r in crossing_stability(p, plane, setting=setting, path=args.path).items():
            out[m][plane] = r.as_dict()
    out["setting"] = setting.as_dict()
    out["parameters"] = p.as_dict()
    return out


def cmd_sweep(args: argparse.Namespace) -> int:
    """The claim map's sweep (chapter 9): writes OUT/grid.nc and OUT/sweep.json."""
    from pathlib import Path

    from ..studies.claims import setting
    from ..studies.sweep import parse_grid, run_sweep

    grid = parse_grid(args.grid or [])
    base, numerics = setting(args.setting)
    base = base.with_strings(args.param or [])
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers = {args.workers} must be >= 1")
    r = run_sweep(base, grid, args.out, numerics=numerics, workers=args.workers,
                  scheduler=args.scheduler, progress=not args.no_progress)
    summary = {"grid": {k: list(v) for k, v in grid.items()}, "setting": args.setting,
               "numerics": numerics.as_dict(), "points": int(r.dataset["failed"].size),
               "computed": r.computed, "cached": r.cached,
               "failed": [{"coords": f.coords, "error": f.error} for f in r.failures],
               "seconds": r.seconds, "grid_file": str(r.path),
               "parameters": base.as_dict()}
    write_json(str(Path(args.out) / "sweep.json"), summary)
    print(f"wrote {r.path}: {summary['points']} points, {r.computed} computed, "
          f"{r.cached} cached, {len(r.failures)} failed, {r.seconds:.1f} s")
    return 0 if r.complete else 1


def main(argv: Sequence[str] | None = None) -> int:
    from .. import __version__

    ap = argparse.ArgumentParser(prog="pviaduct",
                                 description="Periodic viaduct under a Rayleigh wave (SI units); "
                                             "also run as python -m pviaduct_lite.")
    ap.add_argument("--version", action="version", version=f"pviaduct-lite {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--json", required=True, metavar="FILE", help="output JSON file")
    common.add_argument("--param", action="append", metavar="NAME=VALUE",
                        help="override a parameter (repeatable), e.g. --param f_s=2.0")
    b = sub.add_parser("bands", parents=[common], help="band structure (Hz vs kL)")
    b.add_argument("--plane", choices=["in", "out"], required=True)
    b.add_argument("--E", type=float, default=None, help="real modulus in Pa (default E_inf)")
    b.add_argument("--n-k", type=int, default=41, help="wavenumbers over kL in [0, pi]")
    b.add_argument("--n-bands", type=int, default=10, help="bands per wavenumber")
    sub.add_parser("seismic", parents=[common], help="seismic response of the cell")
    e = sub.add_parser("example", parents=[common],
                       help="the paper's numerical example: both vehicles, both planes")
    e.add_argument("--setting", choices=["converged", "paper"], default=None,
                   help="a named setting of the sweep (chapter 9): converged (k_c = 3e8 "
                        "N/m, the joint's jump as an unknown on chapter 11's jump grid: "
                        "120 samples per span, eps = 0.3 1/s, 12001 frequencies) or "
                        "paper (the rigid contact and the 60-sample DFT, 8001 "
                        "frequencies); --param, --path and --eps apply on top")
    e.add_argument("--path", choices=["samples", "integral", "jump"], default=None,
                   help="path coefficients: the paper's DFT of the samples (default), "
                        "the integrated path (chapter 8), or the integrated path with "
                        "the force's jump at the joint as an unknown (chapter 11; a "
                        "finite k_c)")
    e.add_argument("--eps", type=float, default=None,
                   help="exponential window of the frequency integral, 1/s (default 0, "
                        "the paper; a setting's own with --setting)")
    td = sub.add_parser("timedomain", parents=[common],
                        help="finite viaduct in the time domain against the periodic method "
                             "(defaults: alpha=1, beta=0.5, eta=0.1 s, k_c=1e9 N/m)")
    td.add_argument("--spans", type=int, default=25, help="spans of the finite viaduct")
    td.add_argument("--plane", choices=["in", "out", "both"], default="in")
    td.add_argument("--steps-per-sample", type=int, default=4,
                    help="time steps per contact sample (dt = 2 h / v / this)")
    td.add_argument("--path", choices=["samples", "integral", "jump"], default="integral",
                    help="path coefficients of the periodic method (the paper's: samples)")
    td.add_argument("--absorbing", type=int, default=0,
                    help="absorbing spans at each end (out-of-plane pass bands)")
    st = sub.add_parser("stability", parents=[common],
                        help="where a steady crossing exists: the least stable free "
                             "vibration of each vehicle (growth per span)")
    st.add_argument("--plane", choices=["in", "out", "both"], default="both")
    st.add_argument("--eps", type=float, default=0.1,
                    help="resolution, 1/s: growth slower than this is not told from decay")
    st.add_argument("--window", type=float, default=64.0,
                    help="window n_freq dt of the polish at N, s (replaces n_freq here; "
                         ">= 6 / eps)")
    st.add_argument("--count-window", type=float, default=64.0,
                    help="window of the root count at N/2, s (>= 6 / eps)")
    st.add_argument("--path", choices=["samples", "integral"], default="integral",
                    help="path coefficients of the unit loads (chapter 6)")
    sw = sub.add_parser("sweep", help="the claim map's sweep on Dask (chapter 9): a labelled "
                                      "grid in OUT/grid.nc, points cached in OUT/points")
    sw.add_argument("--grid", action="append", metavar="NAME=START:STOP:COUNT[:log]",
                    help="a swept parameter (repeatable), e.g. --grid f_s=0.5:10:20 or "
                         "--grid k_c=1e8:1e10:5:log or --grid v=40,100,140")
    sw.add_argument("--out", required=True, metavar="DIR", help="the sweep's folder")
    sw.add_argument("--workers", type=int, default=None,
                    help="LocalCluster worker processes (default: one per core)")
    sw.add_argument("--scheduler", default=None, metavar="ADDR",
                    help="a running Dask scheduler, e.g. tcp://HOST:8786 (no LocalCluster)")
    sw.add_argument("--setting", choices=["converged", "paper"], default="converged",
                    help="converged: k_c = 3e8 N/m, the joint's jump as an unknown on "
                         "the jump grid (chapter 11); paper: rigid contact, the 60-sample "
                         "DFT")
    sw.add_argument("--param", action="append", metavar="NAME=VALUE",
                    help="override a parameter of the base point (repeatable)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.command == "sweep":
        try:
            return cmd_sweep(args)
        except (ParameterError, ValueError, ModuleNotFoundError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
    try:
        payload = {"bands": cmd_bands, "seismic": cmd_seismic, "example": cmd_example,
                   "timedomain": cmd_timedomain,
                   "stability": cmd_stability}[args.command](args)
    except (ParameterError, ValueError, np.linalg.LinAlgError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    write_json(args.json, payload)
    print(f"wrote {args.json}")
    return 0
