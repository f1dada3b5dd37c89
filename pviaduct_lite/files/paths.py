"""Where the project's data and generated files live.

Paths are resolved from this file, not from the working directory, so that
nbval, papermill and the command line find them from any folder.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data"


def data_file(name: str) -> Path:
    """Path of a file in ``data/``; a clear error if the checkout lacks it."""
    path = DATA / name
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} not found: pviaduct_lite reads its defaults from the project's "
            "data/ folder; install the project in editable mode (pip install -e .)"
        )
    return path


def output_dir(name: str) -> Path:
    """A folder for generated files (benchmarks, runs), created on demand."""
    path = ROOT / name
    path.mkdir(parents=True, exist_ok=True)
    return path
