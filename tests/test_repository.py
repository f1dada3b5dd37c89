"""The repository stands alone and its book is readable: two lint checks.

* No tracked file points outside the repository (a user who clones it has only what
  is in it; the model reading lives in ``book/model.md``).
* No code line of a notebook is wider than the book's code block (about 85
  characters at a common screen width; 80 leaves a margin), so nothing is cut.
"""

import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WIDTH = 80


def tracked_files() -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / f for f in out]


def test_no_reference_outside_the_repository():
    # spelled in pieces, so that this file does not match itself
    needles = ("../" + "shared", "shared" + "/paper", "MODEL" + ".md")
    hits = []
    for path in tracked_files():
        if path.suffix not in {".py", ".md", ".ipynb", ".json", ".yml", ".toml", ".bib", ".cfg",
                               ".txt", ""} or not path.is_file():
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        hits += [f"{path.relative_to(ROOT)}: {n}" for n in needles if n in text]
    assert not hits, hits


def test_notebook_code_fits_the_page():
    long = []
    for path in sorted(ROOT.glob("notebooks/*.ipynb")) + sorted(ROOT.glob("book/*.ipynb")):
        for i, cell in enumerate(json.loads(path.read_text())["cells"]):
            if cell["cell_type"] != "code":
                continue
            for line in "".join(cell["source"]).splitlines():
                if len(line) > WIDTH:
                    long.append(f"{path.name} cell {i}: {len(line)} > {WIDTH}: {line[:40]}...")
    assert not long, "\n".join(long)
