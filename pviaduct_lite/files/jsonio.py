"""JSON output of the command line: complex numbers as [re, im] pairs, inf as a string."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def complex_pairs(z: ArrayLike) -> list[list[float]]:
    """[[re, im], ...] of a complex array (one pair per element, flattened)."""
    return [[float(a.real), float(a.imag)] for a in np.atleast_1d(np.asarray(z, complex)).ravel()]


def complex_pair(z: complex) -> list[float]:
    """[re, im] of one complex number."""
    return complex_pairs(z)[0]


def write_json(path: str | Path, payload: dict[str, Any]) -> None:
    """Write ``payload``; non-finite floats of its ``parameters`` (k_c = inf) become strings."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    clean = {k: ({n: (str(v) if isinstance(v, float) and not math.isfinite(v) else v)
                  for n, v in val.items()} if k == "parameters" else val)
             for k, val in payload.items()}
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(clean, fh, indent=1)
