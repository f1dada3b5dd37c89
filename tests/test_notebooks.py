"""Every chapter re-runs with non-default, small parameters (the SMOKE table below).

Each notebook's own assertions (its checks against analytical, classical and
brute-force references) must hold at this size too.  The runs, executed once and
committed, are nbval's reference: the notebooks in
``tests/notebook_outputs`` keep the printed output of the cells tagged
``nbval-check-output`` (the key figures of each chapter), and the nbval step of
``make test`` re-executes them and compares those outputs (sanitized by
``tests/nbval_sanitize.cfg``), so a change of a result fails the tests.  A test here
checks that each copy is today's chapter with the SMOKE parameters injected, so nbval's
run is the chapter's smoke run (and a stale copy fails).  After a
deliberate change of a result, ``make nbval-reference`` rewrites them (this file's
``write_reference``) and the diff shows the changed numbers.
"""

import json
import sys
from pathlib import Path

import pytest

papermill = pytest.importorskip("papermill")

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "notebook_outputs"

SMOKE = {
    "01_cole_cole": {"beta": 0.5, "alpha": 0.3},
    "02_elements": {"n_beam": 60, "n_pier": 8, "n_modes": 3},
    "03_cell_floquet": {"n_k": 7, "n_bands": 4, "ring_spans": 3, "ring_modes": 10},
    "04_seismic": {"f_s": 3.5, "sweep_points": 15, "out_long_spans": [61]},
    "05_moving_loads": {"n_freq": 3001, "harmonics": [0, 3], "eps_window": 0.5,
                        "convergence_grid": [1501, 3001, 6001]},
    # checks (a), (b), (e) compare two solutions on one grid: any grid; check (d) against
    # the classical spans needs a window that outlasts their free vibration, which the
    # exponential window gives on a short grid (the same tolerance holds, chapter 6)
    "06_interaction": {"n_freq": 3001, "eps_window": 0.5, "grid_values": [6001, 12001],
                       "N_values": [5, 10, 20, 25, 29, 30], "check_n_freq": 3001,
                       "weight_n_freq": 3001, "weight_eps": 0.5},
    "07_example": {"n_freq": 3001, "n_harmonics": 30, "eps_converged": 0.5, "v": 80.0},
    # the time domain at its size (the checks' tolerances are those of the book); fewer
    # spans, truncations and frequencies
    # chapter 8's smoke run is the end-to-end test: the in-plane check at its full 13
    # spans and the out-of-plane checks at their full 41 and 61 spans (where the twin
    # is first asserted within 1 %: a shorter viaduct would make them vacuous); fewer
    # truncations of the stiff contact and twins
    "08_time_domain": {"N_values": [10, 20], "twin_spans": [11]},
    # 8.1's threshold check needs the book's 9 spans of the unilateral run (on 5 the
    # entry transient moves the force at the critical sample by more than the margin,
    # on 9 by a third of it)
    "08b_beyond": {"n_spans": 9, "f_values": [3.0], "abut_spans": 6, "abut_long": 9},
    # the claim map at its corners: the engine on a LocalCluster, the grid check of one
    # point, the k_c* boundary (1e8 below it, 1e10 above) and the broadside joint step
    "09_claim_map": {"n_f": 2, "n_theta": 2, "n_v": 2, "n_kc": 2, "paper_beside": False},
    # the stability chapter's checks at their size (the kicked runs' 40 spans with their
    # zones) at one unstable and one stable point of the map, which holds them; no map
    # of the paper's material, two truncations and the two longest windows
    "10_stability": {"N_values": [15, 30], "windows": [85.0, 128.0], "paper_map": False,
                     "map_v": [80.0, 100.0], "map_kc": [3e8],
                     "td_points": [["out", 3e8, 100.0, ["mass", "mss"]],
                                   ["out", 3e8, 80.0, ["mass"]]]},
    # the stiff contact: the truncation study at the check's contact and 1e10, three N;
    # the time-domain check at its full 13 spans and steps (the goal's bound is asserted
    # there: a coarser step's extrapolation is not within it) with one truncation
    "11_stiff_contact": {"kc_values": [1e9, 1e10], "N_values": [10, 30, 60],
                         "N_check": [30]},
}


def _cells(nb: dict) -> list[tuple[str, str]]:
    return [(c["cell_type"], "".join(c["source"])) for c in nb["cells"]
            if "injected-parameters" not in c.get("metadata", {}).get("tags", [])]


@pytest.mark.parametrize("name", sorted(SMOKE))
def test_reference_copy_is_the_chapter_at_the_smoke_parameters(name):
    """nbval re-executes tests/notebook_outputs: each copy must be today's chapter, cell
    for cell, with SMOKE's parameters injected, so that nbval's run is the chapter's own
    smoke run (a separate papermill run of the same notebook would test nothing more)."""
    chapter = json.loads((ROOT / "notebooks" / f"{name}.ipynb").read_text())
    ref = json.loads((REFERENCE / f"{name}.ipynb").read_text())
    assert _cells(ref) == _cells(chapter), (
        f"tests/notebook_outputs/{name}.ipynb is stale: run "
        f"`python tests/test_notebooks.py --write-reference {name}`")
    injected = [c for c in ref["cells"]
                if "injected-parameters" in c.get("metadata", {}).get("tags", [])]
    assert len(injected) == 1
    values: dict = {}
    exec("".join(injected[0]["source"]), {}, values)
    assert values == SMOKE[name]


def test_bad_parameter_stops_the_notebook_with_its_name(tmp_path):
    from papermill.exceptions import PapermillExecutionError

    # (written outside papermill_runs/smoke, which nbval re-runs)
    with pytest.raises(PapermillExecutionError, match="beta = 1.5 is outside the allowed range"):
        papermill.execute_notebook(str(ROOT / "notebooks" / "01_cole_cole.ipynb"),
                                   str(tmp_path / "bad_01.ipynb"), parameters={"beta": 1.5},
                                   kernel_name="python3", progress_bar=False)


def write_reference(names: list[str] | None = None) -> None:
    """Execute every chapter (or those ``names``) at the smoke parameters into
    ``tests/notebook_outputs``, keeping only the outputs nbval compares (stream text of
    tagged cells)."""
    REFERENCE.mkdir(parents=True, exist_ok=True)
    for name in sorted(names or SMOKE):
        path = REFERENCE / f"{name}.ipynb"
        papermill.execute_notebook(str(ROOT / "notebooks" / f"{name}.ipynb"), str(path),
                                   parameters=SMOKE[name], cwd=str(ROOT / "notebooks"),
                                   kernel_name="python3", progress_bar=False)
        nb = json.loads(path.read_text())
        for cell in nb["cells"]:
            for key in ("execution", "papermill"):      # run times: not results
                cell.get("metadata", {}).pop(key, None)
            if cell["cell_type"] != "code":
                continue
            keep = "nbval-check-output" in cell.get("metadata", {}).get("tags", [])
            cell["outputs"] = [o for o in cell.get("outputs", [])
                               if keep and o.get("output_type") == "stream"]
            if "injected-parameters" in cell.get("metadata", {}).get("tags", []):
                cell["id"] = "injected-parameters"      # a stable id: diffs show results only
        nb["metadata"].pop("papermill", None)
        path.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n")
        print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__" and sys.argv[1:2] == ["--write-reference"]:
    write_reference(sys.argv[2:] or None)      # e.g. --write-reference 08_time_domain
