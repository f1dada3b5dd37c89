"""Parameter sweeps on a Dask cluster, cached point by point, returned as a labelled grid.

A sweep is the outer product of a few parameters' values (:func:`parse_grid`) around a
base :class:`~pviaduct_lite.model.parameters.Parameters`.  Each point is a pure function of
its complete parameters and the solver settings (:class:`~pviaduct_lite.studies.claims.Numerics`):
by default :func:`pviaduct_lite.studies.claims.claim_point`.  :func:`run_sweep`

* validates every point before any work (a bad name, an empty range or a value outside
  a parameter's allowed range stops it with a :class:`~pviaduct_lite.model.parameters.ParameterError` naming it);
* looks each point up in the cache ``OUT/points/<key>.json``, the key being the SHA-256
  of the point's parameters, its numerics and the numerics hash of the code
  (:mod:`pviaduct_lite.files.provenance`, the hash that guards the book's cache), so that a
  changed numerics never serves a stale point and an interrupted sweep resumes;
* sends the missing points to Dask distributed: a ``LocalCluster`` of single-threaded
  worker processes (one per core, BLAS threads pinned to 1) or a running scheduler
  by address (``tcp://HOST:8786``), writing each result atomically as it arrives;
* shows a progress bar of points done, cached and failed; a failed point is reported
  with its parameters and error and does not stop the others;
* returns and saves the grid as an ``xarray.Dataset`` (dims: the swept parameters,
  one variable per quantity, units in the attributes; failed points are NaN and
  flagged in the variable ``failed``) in netCDF (``OUT/grid.nc``), which
  ``xarray.open_dataset`` reads back.

SI units throughout (``theta_s`` in degrees), as in :mod:`pviaduct_lite.model.parameters`.
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
import json
import math
import os
import tempfile
import time
import traceback
import uuid
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .claims import CONVERGED_NUMERICS, Numerics, check_point, claim_point, quantity_names
from ..model.parameters import META, ParameterError, Parameters
from ..files.provenance import numerics_hash

#: the BLAS/OpenMP thread variables pinned to 1 in every worker process
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


# ------------------------------------------------------------------------ grid
def parse_axis(text: str) -> tuple[str, list[float]]:
    """One ``--grid`` item: ``NAME=START:STOP:COUNT`` (linear, ends included),
    ``NAME=START:STOP:COUNT:log`` (geometric) or ``NAME=V1,V2,...``."""
    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or not name or not spec.strip():
        raise ParameterError(f"--grid {text!r}: use NAME=START:STOP:COUNT[:log] or "
                             "NAME=V1,V2,...")
    try:
        if ":" in spec:
            parts = spec.split(":")
            log = len(parts) == 4 and parts[3].strip() == "log"
            if len(parts) not in (3, 4) or (len(parts) == 4 and not log):
                raise ValueError
            a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
            if n < 1:
                raise ParameterError(f"--grid {name}: COUNT = {n} is an empty range "
                                     "(COUNT >= 1)")
            if log and not (a > 0 and b > 0):
                raise ParameterError(f"--grid {name}: a geometric range needs "
                                     f"START, STOP > 0 (got {a}, {b})")
            values = (np.geomspace(a, b, n) if log else np.linspace(a, b, n)).tolist()
        else:
            values = [float(v) for v in spec.split(",") if v.strip()]
    except ParameterError:
        raise
    except ValueError:
        raise ParameterError(f"--grid {text!r}: use NAME=START:STOP:COUNT[:log] or "
                             "NAME=V1,V2,... with numbers") from None
    if not values:
        raise ParameterError(f"--grid {name}: no values (an empty range)")
    return name, values


def parse_grid(items: Sequence[str]) -> dict[str, list[float]]:
    """The swept axes from ``--grid`` items, in the order given (names unique)."""
    grid: dict[str, list[float]] = {}
    for item in items:
        name, values = parse_axis(item)
        if name in grid:
            raise ParameterError(f"--grid {name} is given twice")
        grid[name] = values
    if not grid:
        raise ParameterError("a sweep needs at least one --grid NAME=...")
    return grid


def check_grid(base: Parameters, grid: Mapping[str, Sequence[float]],
               numerics: Numerics) -> list[Parameters]:
    """Every point of the grid as validated Parameters (row-major, first axis slowest).

    Raises ParameterError naming the first bad axis or value: an unknown or
    non-numeric name, an empty axis, repeated values, a value outside the
    parameter's range or a point whose sampling or N is inconsistent."""
    numeric = {f.name for f in fields(Parameters) if f.name != "include_weight"}
    for name, values in grid.items():
        if name not in {f.name for f in fields(Parameters)}:
            raise ParameterError(f"--grid {name}: not a parameter of the model "
                                 "(see `python -m pviaduct_lite example --help` and the "
                                 "parameter table of the book)")
        if name not in numeric:
            raise ParameterError(f"--grid {name}: only numeric parameters can be swept")
        if len(values) == 0:
            raise ParameterError(f"--grid {name}: no values (an empty range)")
        if len(set(values)) != len(values):
            raise ParameterError(f"--grid {name}: repeated values {list(values)}")
        for v in values:
            base.replace(**{name: v})          # the parameter's own range, named
    points = []
    names = list(grid)
    for combo in itertools.product(*(grid[n] for n in names)):
        p = base.replace(**dict(zip(names, combo)))
        check_point(p, numerics)
        points.append(p)
    return points


# ----------------------------------------------------------------------- cache
def point_key(p: Parameters, numerics: Numerics, code_hash: str) -> str:
    """The cache key of a point: SHA-256 of its parameters, numerics and code hash."""
    doc = {"parameters": {k: _json_number(v) for k, v in p.as_dict().items()},
           "numerics": numerics.as_dict(), "numerics_hash": code_hash}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


def _json_number(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return repr(v)                           # 'inf', '-inf' or 'nan', strict JSON
    return v


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that a reader sees the old file or the new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _read_point(path: Path) -> dict[str, float] | None:
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    values = doc.get("values") if isinstance(doc, dict) else None
    if not isinstance(values, dict):
        return None                               # not a finished point: compute it
    return {k: (float(v) if v is not None else math.nan) for k, v in values.items()}


def _point_doc(p: Parameters, numerics: Numerics, code_hash: str,
               values: Mapping[str, float], seconds: float) -> str:
    return json.dumps({"parameters": {k: _json_number(v) for k, v in p.as_dict().items()},
                       "numerics": numerics.as_dict(), "numerics_hash": code_hash,
                       "seconds": seconds,
                       "values": {k: (v if math.isfinite(v) else None)
                                  for k, v in values.items()}}, indent=1)


# --------------------------------------------------------------------- workers
def _evaluate(point: Callable, p: Parameters, numerics: Numerics) -> tuple[dict, float]:
    """Run on a worker: the point's values and its wall time (s)."""
    t0 = time.perf_counter()
    values = point(p, numerics)
    return {k: float(v) for k, v in values.items()}, time.perf_counter() - t0


#: what the sweep imports besides the library: ``pip install "pviaduct-lite[sweep]"``
SWEEP_MODULES = ("dask", "distributed", "xarray", "tqdm")


def require_sweep_extra() -> None:
    """A clear error if the sweep's optional dependencies (the ``sweep`` extra) are
    missing, naming them and the command that installs them."""
    import importlib.util

    missing = [m for m in SWEEP_MODULES if importlib.util.find_spec(m) is None]
    if missing:
        raise ModuleNotFoundError(
            f"the sweep needs {', '.join(missing)}: install the extra with "
            '`pip install "pviaduct-lite[sweep]"`')


def local_cluster(workers: int | None = None):
    """A LocalCluster of single-threaded worker processes, one per core by default,
    with the BLAS/OpenMP threads of each pinned to 1 (no oversubscription)."""
    import dask
    from distributed import LocalCluster

    n = (os.cpu_count() or 1) if workers is None else int(workers)
    if n < 1:
        raise ParameterError(f"--workers = {workers} must be >= 1")
    env = {v: "1" for v in THREAD_VARIABLES}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": env,
                          "distributed.worker.daemon": False}):
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                            dashboard_address=":0", env=env, silence_logs=50)


@dataclass
class Failure:
    """A point that raised: its swept values, the error and the traceback's last line."""

    coords: dict[str, float]
    error: str


@dataclass
class SweepResult:
    """What a sweep did: the grid (xarray.Dataset), the counts and the failures."""

    dataset: Any
    computed: int
    cached: int
    failures: list[Failure] = field(default_factory=list)
    seconds: float = 0.0
    path: Path | None = None

    @property
    def complete(self) -> bool:
        return not self.failures


def run_sweep(base: Parameters, grid: Mapping[str, Sequence[float]], out: str | Path,
              numerics: Numerics = CONVERGED_NUMERICS, workers: int | None = None,
              scheduler: str | None = None, client: Any = None, progress: bool = True,
              point: Callable = claim_point, quantities: Mapping[str, tuple] | None = None,
              code_hash: str | None = None) -> SweepResult:
    """Sweep ``grid`` around ``base`` and return the labelled grid (see the module).

    Parameters
    ----------
    base : Parameters
        Everything that is not swept.
    grid : mapping name -> values
        The swept parameters (SI; theta_s in degrees), in the order of the dims.
    out : path
        The sweep's folder: ``points/`` (the cache) and ``grid.nc``.
    numerics : Numerics
        The solver settings that are not parameters.
    workers, scheduler, client
        A LocalCluster of ``workers`` processes (default: one per core), or the
        scheduler at ``scheduler`` (``tcp://HOST:PORT``), or a ``distributed.Client``.
        Nothing is started if every point is cached.
    point : callable (Parameters, Numerics) -> dict of floats
        The function of a point (default :func:`pviaduct_lite.studies.claims.claim_point`).
    quantities : mapping name -> (unit, meaning), optional
        The variables of the grid (default :func:`pviaduct_lite.studies.claims.quantity_names`).
    code_hash : str, optional
        The numerics hash in the cache key (default the code's own). It covers the
        package's sources, so a ``point`` from elsewhere should pass a hash of its own
        code: the key does not otherwise tell two point functions apart.

    A cached point that lacks one of the ``quantities`` is computed again; a computed
    point that lacks one is reported as failed, so that no value is ever a silent NaN
    (NaN only where the point function itself returns it, as for a plane the wave
    does not excite).
    """
    require_sweep_extra()
    from tqdm.auto import tqdm

    t0 = time.perf_counter()
    out = Path(out)
    names = list(grid)
    values = {n: [float(v) for v in grid[n]] for n in names}
    points = check_grid(base, values, numerics)
    code_hash = numerics_hash() if code_hash is None else code_hash
    quantities = dict(quantity_names(numerics.stability) if quantities is None
                      else quantities)
    coords = [dict(zip(names, c)) for c in itertools.product(*(values[n] for n in names))]
    cache = out / "points"
    results: dict[int, dict[str, float]] = {}
    keys = [point_key(p, numerics, code_hash) for p in points]
    for i, k in enumerate(keys):
        hit = _read_point(cache / f"{k}.json")
        if hit is not None and set(quantities) <= set(hit):   # else: compute it again
            results[i] = hit
    cached = len(results)
    todo = [i for i in range(len(points)) if i not in results]
    failures: list[Failure] = []
    bar = tqdm(total=len(points), desc="sweep", unit="pt", disable=not progress,
               initial=cached)
    bar.set_postfix(done=0, cached=cached, failed=0)
    if todo:
        batch = _Batch(point, points, numerics, keys, coords, quantities, code_hash, cache)
        with _connected(client, scheduler, workers) as c:
            batch.run(c, todo, results, failures, bar, cached)
    bar.close()
    ds = _dataset(base, names, values, numerics, code_hash, quantities, results, failures,
                  coords)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "grid.nc"
    tmp = out / ".grid.nc.tmp"
    ds.to_netcdf(tmp, engine="scipy")
    os.replace(tmp, path)
    return SweepResult(dataset=ds, computed=len(todo) - len(failures), cached=cached,
                       failures=failures, seconds=time.perf_counter() - t0, path=path)


@contextlib.contextmanager
def _connected(client: Any, scheduler: str | None, workers: int | None):
    """The client to submit to: the one given, one to ``scheduler``, or one to a
    LocalCluster of ``workers`` processes; what is started here is closed on exit."""
    if client is not None:
        yield client
        return
    from distributed import Client

    own_cluster = None if scheduler else local_cluster(workers)
    own_client = Client(scheduler) if scheduler else Client(own_cluster)
    try:
        yield own_client
    finally:
        own_client.close()
        if own_cluster is not None:
            own_cluster.close()


@dataclass
class _Batch:
    """The points of a sweep that are not cached, submitted to a Dask client."""

    point: Callable
    points: list[Parameters]
    numerics: Numerics
    keys: list[str]
    coords: list[dict[str, float]]
    quantities: dict[str, tuple]
    code_hash: str
    cache: Path

    def run(self, client: Any, todo: list[int], results: dict[int, dict[str, float]],
            failures: list[Failure], bar: Any, cached: int) -> None:
        """Compute the points ``todo`` into ``results`` (and the cache); a point that
        raises or lacks a quantity goes to ``failures`` and the others complete."""
        from distributed import as_completed

        # a task key of this run only: the scheduler serves a key it still holds
        # (an erred point of a previous run on the same client) without recomputing
        run = uuid.uuid4().hex[:8]
        futures = {client.submit(_evaluate, self.point, self.points[i], self.numerics,
                                 pure=False, key=f"point-{self.keys[i][:16]}-{i}-{run}"): i
                   for i in todo}
        done = 0
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                vals, seconds = fut.result()
                missing = sorted(set(self.quantities) - set(vals))
                if missing:
                    raise ValueError(f"the point function returned no value for "
                                     f"{', '.join(missing)}")
            except Exception as err:          # the point's own error: report, go on
                msg = "".join(traceback.format_exception_only(type(err), err)).strip()
                failures.append(Failure(coords=self.coords[i], error=msg))
                bar.write(f"point {self.coords[i]} failed: {msg}")
            else:
                results[i] = vals
                _write_atomic(self.cache / f"{self.keys[i]}.json",
                              _point_doc(self.points[i], self.numerics, self.code_hash,
                                         vals, seconds))
                done += 1
            bar.update(1)
            bar.set_postfix(done=done, cached=cached, failed=len(failures))


def _dataset(base: Parameters, names: list[str], values: dict[str, list[float]],
             numerics: Numerics, code_hash: str, quantities: dict[str, tuple],
             results: dict[int, dict[str, float]], failures: list[Failure],
             coords: list[dict[str, float]]):
    """The labelled grid: one variable per quantity (NaN where a point failed), the
    ``failed`` flag, the base parameters, numerics, hash and failures as attributes."""
    import xarray as xr

    n_points = len(coords)
    shape = tuple(len(values[n]) for n in names)
    data = {}
    for q, meta in quantities.items():
        a = np.full(n_points, np.nan)
        for i, r in results.items():
            a[i] = r.get(q, np.nan)
        data[q] = (names, a.reshape(shape), {"units": meta[0], "long_name": meta[1]})
    failed = np.zeros(n_points, np.int8)
    for fl in failures:
        failed[coords.index(fl.coords)] = 1
    data["failed"] = (names, failed.reshape(shape),
                      {"units": "-", "long_name": "1 where the point raised (its values NaN)"})
    ds = xr.Dataset(data, coords={n: (n, values[n], {"units": _unit(n)}) for n in names})
    ds.attrs.update({"base_parameters": json.dumps({k: _json_number(v) for k, v
                                                    in base.as_dict().items()}),
                     "numerics": json.dumps(numerics.as_dict()),
                     "numerics_hash": code_hash,
                     "failures": json.dumps([{"coords": f.coords, "error": f.error}
                                             for f in failures])})
    return ds

def _unit(name: str) -> str:
    """The SI unit of a parameter, from data/paper.json."""
    return str(META[name]["unit"])
