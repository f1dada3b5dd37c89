"""Command line: ``python -m pviaduct_lite {bands,seismic} --json FILE [--param NAME=VALUE ...]``."""

from __future__ import annotations

import argparse
import sys
from typing import Any, Sequence

import numpy as np

from .jsonio import complex_pair, complex_pairs, write_json
from .parameters import ParameterError, Parameters


def _params(args: argparse.Namespace) -> Parameters:
    return Parameters.paper().with_strings(args.param or [])


def cmd_bands(args: argparse.Namespace) -> dict:
    from .bands import band_structure
    from .cell import build_cell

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
    from .planes import PLANES
    from .rayleigh import seismic_trace
    from .seismic import seismic_response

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
    from .example import run_example, to_json

    p = _params(args)
    if args.eps < 0:
        raise ParameterError(f"--eps = {args.eps} must be >= 0 (1/s)")
    return to_json(run_example(p, eps=args.eps))


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pviaduct_lite",
                                 description="Periodic viaduct under a Rayleigh wave (SI units).")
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
    e.add_argument("--eps", type=float, default=0.0,
                   help="exponential window of the frequency integral, 1/s (0 = the paper)")
    args = ap.parse_args(argv)
    try:
        payload = {"bands": cmd_bands, "seismic": cmd_seismic,
                   "example": cmd_example}[args.command](args)
    except (ParameterError, ValueError, np.linalg.LinAlgError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    write_json(args.json, payload)
    print(f"wrote {args.json}")
    return 0
