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


#: the package's layers, lowest first: a module imports only from its own layer and those
#: before it (the API page and the README list the same order)
LAYERS = ["files", "model", "periodic", "references", "time_domain", "studies", "interfaces"]


def _imported_layers(path: Path) -> set[str]:
    import ast

    rel = path.relative_to(ROOT / "pviaduct_lite").parts
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0:
                parts = (node.module or "").split(".")
                if parts[0] == "pviaduct_lite" and len(parts) > 1:
                    out.add(parts[1])
            else:
                base = list(rel[:-1])[: len(rel) - node.level] if node.level > 1 else list(rel[:-1])
                target = base + (node.module.split(".") if node.module else [])
                if target:
                    out.add(target[0])
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if parts[0] == "pviaduct_lite" and len(parts) > 1:
                    out.add(parts[1])
    return out


def test_package_layers_import_downwards_only():
    """Each sub-package imports only from itself and the layers below it, so that the
    folders show the architecture (no cycles between layers)."""
    pkg = ROOT / "pviaduct_lite"
    tops = {p.name for p in pkg.iterdir() if p.is_dir() and (p / "__init__.py").is_file()}
    assert tops == set(LAYERS), f"sub-packages {sorted(tops)} != layers {LAYERS}"
    loose = sorted(p.name for p in pkg.glob("*.py")
                   if p.name not in ("__init__.py", "__main__.py"))
    assert not loose, f"modules outside the layers: {loose}"
    bad = []
    for layer in LAYERS:
        allowed = set(LAYERS[: LAYERS.index(layer) + 1])
        for f in sorted((pkg / layer).rglob("*.py")):
            up = _imported_layers(f) - allowed - {"__init__", "__main__"}
            up = {u for u in up if u in LAYERS}
            if up:
                bad.append(f"{f.relative_to(ROOT)} imports {sorted(up)}")
    assert not bad, "\n".join(bad)


def test_modules_and_functions_are_small():
    """No module over 450 lines and no function over 100 (issue of the layout)."""
    import ast

    big = []
    for f in sorted((ROOT / "pviaduct_lite").rglob("*.py")):
        text = f.read_text()
        if text.count("\n") > 450:
            big.append(f"{f.relative_to(ROOT)}: {text.count(chr(10))} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > 100:
                    big.append(f"{f.relative_to(ROOT)}: {node.name} has {n} lines")
    assert not big, "\n".join(big)
