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


def test_paper_vehicle_and_numerics_typed_from_section_iii(paper):
    """Section III by hand (replaces a comparison of data/paper.json with itself): M_b
    = 7.776e5 kg, M_v = M_b / 5 = 155520 kg, M_w = M_v / 8 = 19440 kg, the moving mass
    M = M_v + M_w = 174960 kg, k_I = k_II = 2.0e7 N/m, eta_v = 1.0e5 N s/m, 60001
    frequency points, the DFT step of 2 beam elements, v = 100 m/s; Tables 1-2: rho =
    2.7e3 and rho_s = 2.0e3 kg/m^3, the beam-beam springs 5.0e7 N/m (in-plane axial and
    shear)."""
    assert (paper.M_v, paper.M_w, paper.M) == (155520.0, 19440.0, 174960.0)
    assert (paper.k_I, paper.k_II, paper.eta_v) == (2.0e7, 2.0e7, 1.0e5)
    assert (paper.n_freq, paper.dt_elements, paper.v) == (60001, 2, 100.0)
    assert (paper.rho, paper.rho_s) == (2.7e3, 2.0e3)
    assert (paper.k_bb_ux, paper.k_bb_uz) == (5.0e7, 5.0e7)


def test_every_default_is_read_from_the_data_file(paper, raw):
    """The package reads all its defaults from data/paper.json and nothing else: the same
    set of names, and the integer fields stay integers (a float n_beam would be a silent
    mesh change)."""
    d = paper.as_dict()
    assert set(d) == set(raw)
    for name, meta in raw.items():
        if isinstance(meta["value"], int) and not isinstance(meta["value"], bool):
            assert type(d[name]) is int, name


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


# --- n_harmonics: N >= 1 (the series needs a harmonic besides the mean) -------------------
@pytest.mark.parametrize("value", [0, -1])
def test_n_harmonics_below_one_is_named(paper, value):
    with pytest.raises(ParameterError) as info:
        paper.replace(n_harmonics=value)
    msg = str(info.value)
    assert "n_harmonics" in msg and "integer n_harmonics >= 1" in msg, msg
    assert paper.replace(n_harmonics=1).n_harmonics == 1


# --- the verification hook PVIADUCT_PERTURB ------------------------------------------------
from pviaduct_lite.model import parameters as pm  # noqa: E402


def _nominal(monkeypatch):
    monkeypatch.delenv(pm.PERTURB_VARIABLE, raising=False)
    return Parameters.paper()


def test_perturbation_is_off_when_unset_empty_or_zero(monkeypatch):
    ref = _nominal(monkeypatch).as_dict()
    for text in ("", "0", " 0.0 "):
        monkeypatch.setenv(pm.PERTURB_VARIABLE, text)
        assert Parameters.paper().as_dict() == ref


@pytest.mark.parametrize("delta", [1e-12, 1e-8])
def test_perturbation_moves_every_float_by_delta_and_keeps_the_rest(monkeypatch, delta):
    nominal = _nominal(monkeypatch)
    ref = nominal.as_dict()
    monkeypatch.setenv(pm.PERTURB_VARIABLE, repr(delta))
    p = Parameters.paper()
    got = p.as_dict()
    signs = set()
    for name, x in ref.items():
        y = got[name]
        assert type(y) is type(x), name
        if isinstance(x, (bool, int)) or x == 0 or math.isinf(x) or x in (1.0, 180.0):
            assert y == x, name                  # integers, flags, zeros, inf, bounds exact
            continue
        rel = y / x - 1
        # the stated relative size, to the rounding of one multiplication
        assert abs(abs(rel) - delta) <= 4 * 2.2e-16, (name, rel)
        signs.add(math.copysign(1.0, rel))
        # the sign is fixed per field: the same in a second construction
        assert Parameters.paper().as_dict()[name] == y
    assert signs == {-1.0, 1.0}
    # opposite signs on the two bearings: the cell's mirror symmetry is broken
    for d in ("ux", "uz", "ry", "rx", "uy", "rz"):
        a, b = got[f"k_lp_{d}"] / ref[f"k_lp_{d}"] - 1, got[f"k_rp_{d}"] / ref[f"k_rp_{d}"] - 1
        assert a * b < 0, d


def test_perturbation_respects_ranges_and_replace_perturbs_only_the_change(monkeypatch):
    nominal = _nominal(monkeypatch)
    monkeypatch.setenv(pm.PERTURB_VARIABLE, "1e-9")
    p = Parameters.paper()
    # a closed end of a range (a model switch) stays exact; an open end is never crossed
    q = p.replace(beta=1.0, alpha=1.0, theta_s=-180.0, nu=0.5 * (1 - 1e-10))
    assert (q.beta, q.alpha, q.theta_s) == (1.0, 1.0, -180.0)
    assert q.nu < 0.5 and abs(q.nu / (0.5 * (1 - 1e-10)) - 1) == pytest.approx(1e-9, rel=1e-6)
    # the sign that would leave the range is flipped (alpha and nu_s have s = +1)
    for name, value in (("alpha", 1 - 1e-10), ("nu_s", 0.5 - 1e-11)):
        y = getattr(p.replace(**{name: value}), name)
        assert pm._RULES[pm.SPEC[name]][0](y), name
        assert abs(y / value - 1 + 1e-9) < 1e-15, name             # (1 - delta), not 1 + delta
        assert abs(pm.perturbed_value(name, 0.3, 1e-9) / 0.3 - 1 - 1e-9) < 1e-15
    # replace: the new value is perturbed once, the others are not perturbed again
    r = p.replace(v=80.0)
    assert abs(abs(r.v / 80.0 - 1) - 1e-9) < 1e-15
    assert {n for n, x in r.as_dict().items() if x != p.as_dict()[n]} == {"v"}
    assert p.replace(v=80.0).replace(g=9.0).L == p.L != nominal.L


def test_perturbation_value_is_checked(monkeypatch):
    for text in ("lots", "-1e-12", "0.1", "nan"):
        monkeypatch.setenv(pm.PERTURB_VARIABLE, text)
        with pytest.raises(ParameterError, match="PVIADUCT_PERTURB"):
            Parameters.paper()
