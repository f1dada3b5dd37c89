"""The cost of the time step, measured side by side with the solver it replaced.

:func:`step_comparison` runs chapter 8's in-plane crossing with the banded Cholesky
in the band numbering (``solver='banded'``, the default of
:func:`~pviaduct_lite.time_domain.driver.simulate`), with SuperLU in the assembly's
numbering (``solver='splu'``) and, when the git history is at hand, with the step as
it was before this sub-package (:data:`PREVIOUS_STEP`: one module, the step for u_1
with SuperLU and per-step Python work), in turn and in one process: ms per step of
each, the ratios and the largest difference of the histories.
:mod:`pviaduct_lite.interfaces.bench` runs it in a fresh process and writes it to
``bench_output/bench.json`` and ``bench_time_domain.png``.  A module of its own so
that the bench's record of the step stays next to the step.
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from ..model.parameters import Parameters

#: the time step before the sub-package (issue 14): commit and file in the git history
PREVIOUS_STEP = ("3ed6dc3", "pviaduct_lite/time_domain/__init__.py")

#: the histories compared
HISTORIES = ("force", "contact", "probe", "wheel")


def previous_simulate():
    """``simulate`` of :data:`PREVIOUS_STEP`, loaded from the git history as a module of
    this package (None if the history is not at hand)."""
    import importlib.util
    import subprocess
    import sys
    import tempfile

    try:
        src = subprocess.run(["git", "show", ":".join(PREVIOUS_STEP)], capture_output=True,
                             text=True, check=True, cwd=Path(__file__).parents[2]).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    path = Path(tempfile.mkdtemp()) / "previous_step.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location(f"{__package__}._previous", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module                 # its dataclasses look themselves up
    spec.loader.exec_module(module)
    return module.simulate


def largest_difference(a, b) -> float:
    """The largest difference of the histories of two runs, relative to the largest
    value of each history of ``b``."""
    return max(float(np.nanmax(np.abs(getattr(a, q) - getattr(b, q)))
                     / np.nanmax(np.abs(getattr(b, q)))) for q in HISTORIES)


def step_comparison(n_spans: int = 13, repeat: int = 3) -> dict:
    """The time step side by side: chapter 8's in-plane crossing (both vehicles, cosine
    and sine runs, 4 steps per sample, entry at 2 s) with each solver in turn,
    ``repeat`` times.  Returns the steps, the banded factorization (free dofs,
    half-bandwidth, triangular kernel), ms per step of each (the fastest of its runs,
    the whole call over its steps: assembly and factorization included), each one's
    time over the banded one's, and the largest difference of the histories from
    SuperLU's (:func:`largest_difference`)."""
    from .comparison import CHECK_DEFAULTS, coupled_columns
    from .driver import simulate
    from .integrator import NewmarkZener

    p = Parameters.paper().replace(**CHECK_DEFAULTS)
    kw = dict(t_end=2.0 + (n_spans - 1) * p.L / p.v, t_enter=2.0, steps_per_sample=4)
    runs = {"banded": partial(simulate, solver="banded"),
            "splu": partial(simulate, solver="splu"), "previous": previous_simulate()}
    best, res = {}, {}
    for _ in range(repeat):
        for name, sim in runs.items():
            if sim is not None:
                t0 = time.perf_counter()
                res[name] = sim(p, "in", n_spans, coupled_columns(), **kw)
                best[name] = min(best.get(name, np.inf), time.perf_counter() - t0)
    steps = len(res["banded"].t) - 1
    st = NewmarkZener(res["banded"].viaduct, res["banded"].dt, 1)
    return {"n_spans": n_spans, "steps": steps, "repeat": repeat,
            "banded": {"factorization": st.factor.kind, "free_dofs": st.n_free,
                       "half_bandwidth": st.factor.kd,
                       "triangular_kernel": getattr(st.factor, "kernel", None)},
            "ms_per_step": {k: 1e3 * v / steps for k, v in best.items()},
            "speedup_over": {k: v / best["banded"] for k, v in best.items()},
            "largest_difference_from_splu": {k: largest_difference(r, res["splu"])
                                             for k, r in res.items() if k != "splu"}}
