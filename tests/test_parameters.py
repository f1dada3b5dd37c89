"""Parameters: defaults equal data/paper.json, replace(), validation, derived values."""

import json
import math
from pathlib import Path

import pytest
from numpy.testing import assert_allclose

from pviaduct_lite.model.parameters import ParameterError, Parameters

JSON = Path(__file__).resolve().parents[1] / "data" / "paper.json"


@pytest.fixture(scope="module")
def paper():
    return Parameters.paper()


@pytest.fixture(scope="module")
def raw():
    """The JSON file read independently of the package (no _coerce)."""
    with open(JSON, encoding="utf-8") as fh:
        return json.load(fh)["parameters"]


def test_paper_values_equal_json(paper, raw):
    d = paper.as_dict()
    assert set(d) == set(raw)
    for name, meta in raw.items():
        v = meta["value"]
        if isinstance(v, str):          # "inf" is the only string in the file
            v = float(v)
        if isinstance(v, bool):
            assert d[name] is v, name
        else:
            # the JSON numbers are decimal literals, parsed the same way: bit-equal
            assert d[name] == v, name
            assert type(d[name]) is (int if isinstance(v, int) else float), name


def test_paper_key_values(paper):
    # a few values typed in from the paper's Tables 1-2 and Section III
    assert (paper.L, paper.w_b, paper.h_b, paper.R_d, paper.L_d) == (32.0, 6.0, 1.5, 1.5, 12.0)
    assert (paper.n_beam, paper.n_pier) == (120, 16)
    assert (paper.E_inf, paper.beta, paper.alpha, paper.eta) == (4.0e10, 0.58, 0.18, 1.0e-3)
    assert (paper.k_lp_uz, paper.k_bb_ry, paper.v) == (5.0e8, 1.0e7, 100.0)
    assert math.isinf(paper.k_c)


def test_replace_one_field(paper):
    q = paper.replace(v=80.0)
    assert q.v == 80.0
    a, b = q.as_dict(), paper.as_dict()
    assert {n for n in a if a[n] != b[n]} == {"v"}
    assert paper.v == 100.0                       # the original is unchanged (frozen)


def test_replace_coerces_integers(paper):
    q = paper.replace(n_beam=60.0)
    assert q.n_beam == 60 and isinstance(q.n_beam, int)


@pytest.mark.parametrize("name, value, rng", [
    ("L", 0.0, "0 < L < inf"),
    ("L", -32.0, "0 < L < inf"),
    ("w_b", 0.0, "0 < w_b < inf"),
    ("h_b", -1.5, "0 < h_b < inf"),
    ("R_d", 0.0, "0 < R_d < inf"),
    ("L_d", -12.0, "0 < L_d < inf"),
    ("rho", 0.0, "0 < rho < inf"),
    ("rho", -2700.0, "0 < rho < inf"),
    ("L", math.nan, "0 < L < inf"),
    ("n_beam", 0, "even integer n_beam >= 2"),
    ("n_beam", 121, "even integer n_beam >= 2"),
    ("n_pier", 0, "integer n_pier >= 1"),
    ("k_bb_ux", -1.0, "0 <= k_bb_ux < inf"),
    ("k_lp_uz", math.inf, "0 <= k_lp_uz < inf"),
    ("k_bb_ux", math.inf, "0 <= k_bb_ux < inf"),
    ("beta", 0.0, "0 < beta <= 1"),
    ("beta", 1.5, "0 < beta <= 1"),
    ("alpha", 0.0, "0 < alpha <= 1"),
    ("alpha", 1.5, "0 < alpha <= 1"),
    ("nu", 0.5, "-1 < nu < 0.5"),
])
def test_out_of_range_raises_with_name_and_range(paper, name, value, rng):
    with pytest.raises(ParameterError) as info:
        paper.replace(**{name: value})
    msg = str(info.value)
    assert name in msg and rng in msg, msg


@pytest.mark.parametrize("name", ["beta", "alpha"])
def test_unit_interval_upper_end_accepted(paper, name):
    assert getattr(paper.replace(**{name: 1.0}), name) == 1.0


def test_zero_stiffness_accepted(paper):
    assert paper.replace(k_bb_ux=0.0).k_bb_ux == 0.0


def test_unknown_field_named(paper):
    with pytest.raises(ParameterError) as info:
        paper.replace(span=30.0)
    assert "'span'" in str(info.value)


def test_non_numeric_string(paper):
    with pytest.raises(ParameterError) as info:
        paper.replace(L="long")
    msg = str(info.value)
    assert "L" in msg and "'long'" in msg and "0 < L < inf" in msg


def test_bool_is_not_a_number(paper):
    with pytest.raises(ParameterError):
        paper.replace(L=True)


def test_non_integer_mesh_rejected(paper):
    with pytest.raises(ParameterError) as info:
        paper.replace(n_beam=2.5)
    assert "n_beam" in str(info.value)


def test_with_strings(paper):
    q = paper.with_strings(["v=80", " n_beam = 60 "])
    assert q.v == 80.0 and q.n_beam == 60
    with pytest.raises(ParameterError) as info:
        paper.with_strings(["v"])
    assert "'v'" in str(info.value)
    with pytest.raises(ParameterError):
        paper.with_strings(["v=fast"])


def test_from_mapping_missing(paper):
    d = paper.as_dict()
    del d["L"]
    with pytest.raises(ParameterError) as info:
        Parameters.from_mapping(d)
    assert "L" in str(info.value)


def test_derived_masses(paper):
    # Section III: M_b = rho w_b h_b L = 2700 * 6 * 1.5 * 32 = 7.776e5 kg;
    # only float round-off separates the product from the decimal value
    assert_allclose(paper.span_mass, 7.776e5, rtol=1e-15)
    assert_allclose(paper.M_v, 7.776e5 / 5, rtol=1e-15)
    assert_allclose(paper.M_w, 7.776e5 / 5 / 8, rtol=1e-15)
    assert_allclose(paper.M, 7.776e5 / 5 * (1 + 1 / 8), rtol=1e-15)
    assert_allclose(paper.omega_s, 2 * math.pi * 3.0, rtol=1e-15)
