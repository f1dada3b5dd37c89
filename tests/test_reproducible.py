"""The verification hook PVIADUCT_PERTURB reaches every process that builds Parameters.

``make test`` runs nbval with ``PVIADUCT_PERTURB=1e-12`` (every float input moved by
1e-12, :mod:`pviaduct_lite.model.parameters`) against the unperturbed references: a
printed value made of round-off then fails on one machine.  That holds only if the
variable reaches the notebook kernels (children of nbval, which inherit its environment)
and the worker processes of chapter 9's Dask ``LocalCluster``: checked here.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pviaduct_lite.model.parameters import PERTURB_VARIABLE, Parameters

ROOT = Path(__file__).resolve().parents[1]


def test_make_test_runs_nbval_perturbed():
    recipe = (ROOT / "Makefile").read_text()
    lines = [ln for ln in recipe.splitlines() if "--nbval-lax" in ln]
    assert lines and all(re.search(rf"\b{PERTURB_VARIABLE}=1e-12\b", ln) for ln in lines)


def test_dask_workers_build_perturbed_parameters(monkeypatch):
    pytest.importorskip("distributed")
    from distributed import Client

    from pviaduct_lite.studies import sweep

    monkeypatch.setenv(PERTURB_VARIABLE, "1e-12")
    here = Parameters.paper()
    assert here.L != 32.0

    def probe(p):                  # pickled by value: runs in the worker process
        import os

        from pviaduct_lite.model.parameters import Parameters as P
        return os.environ.get("PVIADUCT_PERTURB"), P.paper().L, p.L

    cluster = sweep.local_cluster(1)
    try:
        with Client(cluster) as client:
            env, built, sent = client.submit(probe, here.replace(v=80.0)).result()
    finally:
        cluster.close()
    assert env == "1e-12"
    assert built == here.L                # built in the worker: the same perturbation
    assert sent == here.L                 # sent: not perturbed a second time
