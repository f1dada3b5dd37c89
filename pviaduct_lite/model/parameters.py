"""One place for every input of the model.

The defaults are the paper's numerical example (Tables 1 and 2, Section III) and
the defaults that the book's page "The model" adds where the paper is silent; they are read from
``data/paper.json`` and nowhere else.  All values are SI (m, kg, s, N, Pa, Hz),
except the wave azimuth ``theta_s`` which is in degrees.

>>> p = Parameters.paper()
>>> p.L
32.0
>>> q = p.replace(v=80.0)          # one field overridden, the rest the paper's
>>> Parameters.paper().replace(beta=1.5)
Traceback (most recent call last):
...
pviaduct_lite.model.parameters.ParameterError: beta = 1.5 is outside the allowed range 0 < beta <= 1 (Cole-Cole ratio E_0/E_inf)

**Verification hook** ``PVIADUCT_PERTURB``.  If this environment variable holds a
relative size delta (e.g. ``1e-12``), every construction of :class:`Parameters`
multiplies each finite, non-zero float field by (1 + delta s_i), s_i = +-1 a fixed sign
per field (the parity of the CRC-32 of its name: deterministic, and opposite for the
left and the right bearing's springs, so the mirror symmetry of the cell is broken at
the level delta), flipped where the perturbed value would leave the field's allowed
range.  Integers, booleans, zeros, infinities and a value on a closed end of its range
(alpha = 1, the Zener solid the time domain requires exactly; beta = 1, an elastic
material; theta_s = +-180) are left exact.  :meth:`Parameters.replace` perturbs only the fields it changes (the others are
perturbed already); a value passed to :meth:`Parameters.from_mapping` is perturbed as
given.

It is not a model input: it shows which outputs depend on round-off.  A result that
is a property of the model changes by about delta times its condition number and
prints the same to the digits a page shows; a result made of round-off (a ratio of two
quantities that vanish, a statistic over them, digits below a solve's round-off)
changes at a printed digit.  The environment reaches notebook kernels and the worker
processes of a Dask ``LocalCluster``, so ``PVIADUCT_PERTURB=1e-12`` in front of nbval
re-runs the book's smoke copies perturbed against their unperturbed outputs
(``make test``).  Unset, empty or ``0``: no perturbation.
"""

from __future__ import annotations

import contextvars
import dataclasses
import json
import math
import os
import zlib
from dataclasses import dataclass, fields
from typing import Any, Iterable, Mapping

from ..files.paths import data_file


class ParameterError(ValueError):
    """An input parameter has a wrong name, type or value."""


# --- allowed ranges ---------------------------------------------------------
# rule -> (test, human-readable range with "{n}" standing for the field name)
_RULES: dict[str, tuple[Any, str]] = {
    "positive": (lambda x: x > 0 and math.isfinite(x), "0 < {n} < inf"),
    "nonneg": (lambda x: x >= 0 and not math.isnan(x), "0 <= {n} <= inf"),
    "stiffness": (lambda x: x >= 0 and math.isfinite(x), "0 <= {n} < inf (N/m or N m/rad; use a large finite value for a rigid tie)"),
    "contact": (lambda x: x > 0 and not math.isnan(x), "0 < {n} <= inf (inf = rigid contact)"),
    "unit_interval": (lambda x: 0 < x <= 1, "0 < {n} <= 1"),
    "poisson": (lambda x: -1 < x < 0.5, "-1 < {n} < 0.5"),
    "azimuth": (lambda x: -180.0 <= x <= 180.0,
                "-180 <= {n} <= 180 (degrees from +x; one full turn, each direction once)"),
    "real": (lambda x: math.isfinite(x), "any finite real number"),
    "int_pos": (lambda x: x >= 1, "integer {n} >= 1"),
    "int_harmonics": (lambda x: x >= 1, "integer {n} >= 1, and {n} <= n_beam / "
                      "(2 dt_elements) (half the contact samples per span)"),
    "int_even": (lambda x: x >= 2 and x % 2 == 0, "even integer {n} >= 2"),
    "int_freq": (lambda x: x >= 3 and x % 2 == 1, "odd integer {n} >= 3"),
    "bool": (lambda x: True, "true or false"),
}
# the closed ends of a rule's range (alpha = 1, beta = 1: model switches): never perturbed
_EXACT: dict[str, tuple[float, ...]] = {"unit_interval": (1.0,), "azimuth": (-180.0, 180.0)}

#: the environment variable of the verification hook (module docstring)
PERTURB_VARIABLE = "PVIADUCT_PERTURB"
# set by Parameters.replace: the names whose values are new (None: every field)
_PERTURB_ONLY: contextvars.ContextVar[frozenset | None] = contextvars.ContextVar(
    "pviaduct_perturb_only", default=None)


def perturbation() -> float:
    """The relative size delta of ``PVIADUCT_PERTURB`` (0.0 when unset or empty)."""
    text = os.environ.get(PERTURB_VARIABLE, "").strip()
    if not text:
        return 0.0
    try:
        delta = float(text)
    except ValueError:
        delta = math.nan
    if not 0.0 <= delta <= 1e-6:
        raise ParameterError(f"{PERTURB_VARIABLE} = {text!r} is outside the allowed range "
                             "0 <= delta <= 1e-6 (a relative size, e.g. 1e-12)")
    return delta


def perturbed_value(name: str, value: Any, delta: float) -> Any:
    """``value`` of the field ``name`` as the verification hook perturbs it by the
    relative size ``delta`` (module docstring); unchanged where the hook leaves it."""
    rule = SPEC[name]
    if (delta == 0.0 or name in _INT_FIELDS or isinstance(value, bool)
            or value == 0.0 or not math.isfinite(value) or value in _EXACT.get(rule, ())):
        return value
    test = _RULES[rule][0]
    sign = -1.0 if zlib.crc32(name.encode()) & 1 else 1.0
    for s in (sign, -sign):
        y = value * (1.0 + s * delta)
        if test(y):
            return y
    return value


@dataclass(frozen=True)
class Parameters:
    """All inputs of the model (SI units; ``theta_s`` in degrees).

    Build it with :meth:`paper` (the paper's values) and change fields with
    :meth:`replace`; every construction is validated and a bad value raises
    :class:`ParameterError` naming the field and its allowed range.
    """

    # geometry and mesh (Table 1, Section III)
    L: float
    w_b: float
    h_b: float
    R_d: float
    L_d: float
    n_beam: int
    n_pier: int
    # Cole-Cole material (Table 1)
    E_inf: float
    beta: float
    alpha: float
    eta: float
    nu: float
    rho: float
    # half-space soil (Table 1)
    mu_s: float
    nu_s: float
    rho_s: float
    # springs at the pier top (Table 2; the mapping to dofs of "The model")
    k_bb_ux: float
    k_bb_uz: float
    k_bb_ry: float
    k_bb_rx: float
    k_bb_uy: float
    k_bb_rz: float
    k_lp_uz: float
    k_lp_ux: float
    k_lp_ry: float
    k_lp_rx: float
    k_lp_uy: float
    k_lp_rz: float
    k_rp_uz: float
    k_rp_ux: float
    k_rp_ry: float
    k_rp_rx: float
    k_rp_uy: float
    k_rp_rz: float
    # seismic wave (defaults of "The model"; the paper is silent)
    f_s: float
    theta_s: float
    Gamma_a: float
    # vehicle (Section III)
    v: float
    xi0: float
    mass_ratio_v: float
    mass_ratio_w: float
    k_I: float
    k_II: float
    eta_v: float
    k_c: float
    g: float
    include_weight: bool
    # numerics
    n_harmonics: int
    n_freq: int
    dt_elements: int

    # ------------------------------------------------------------------ build
    @classmethod
    def paper(cls) -> "Parameters":
        """The paper's numerical example with the defaults of "The model" (from data/)."""
        return cls.from_mapping(default_values())

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> "Parameters":
        """Build from a complete mapping ``name -> value`` (validated)."""
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            raise ParameterError(_unknown_message(unknown[0]))
        missing = sorted(names - set(values))
        if missing:
            raise ParameterError(f"missing parameter(s): {', '.join(missing)}")
        return cls(**{n: _coerce(n, values[n]) for n in names})

    def replace(self, **changes: Any) -> "Parameters":
        """A copy with some fields changed, e.g. ``p.replace(v=80.0)``."""
        names = {f.name for f in fields(self)}
        for n in changes:
            if n not in names:
                raise ParameterError(_unknown_message(n))
        values = {n: _coerce(n, v) for n, v in changes.items()}
        token = _PERTURB_ONLY.set(frozenset(values))      # the others are perturbed already
        try:
            return dataclasses.replace(self, **values)
        finally:
            _PERTURB_ONLY.reset(token)

    def with_strings(self, assignments: Iterable[str]) -> "Parameters":
        """Apply command-line style ``NAME=VALUE`` assignments."""
        changes: dict[str, Any] = {}
        for a in assignments:
            if "=" not in a:
                raise ParameterError(f"expected NAME=VALUE, got {a!r}")
            name, value = a.split("=", 1)
            changes[name.strip()] = value.strip()
        return self.replace(**changes)

    def as_dict(self) -> dict[str, Any]:
        """Plain dictionary of all fields (JSON-friendly: inf stays a float)."""
        return dataclasses.asdict(self)

    def __post_init__(self) -> None:
        for f in fields(self):
            x = getattr(self, f.name)
            rule = SPEC[f.name]
            test, text = _RULES[rule]
            if not test(x):
                raise ParameterError(
                    f"{f.name} = {x!r} is outside the allowed range "
                    f"{text.format(n=f.name)} ({META[f.name]['meaning']})"
                )
        delta = perturbation()
        if delta:                               # the verification hook (module docstring)
            only = _PERTURB_ONLY.get()
            for f in fields(self):
                if only is None or f.name in only:
                    object.__setattr__(self, f.name,
                                       perturbed_value(f.name, getattr(self, f.name), delta))

    # -------------------------------------------------------- derived values
    @property
    def span_mass(self) -> float:
        """M_b = rho w_b h_b L, mass of one span's beam, kg (Section III)."""
        return self.rho * self.w_b * self.h_b * self.L

    @property
    def M_v(self) -> float:
        """Upper (car-body) mass of the MSS, kg."""
        return self.mass_ratio_v * self.span_mass

    @property
    def M_w(self) -> float:
        """Lower (bogie) mass of the MSS, kg."""
        return self.mass_ratio_w * self.M_v

    @property
    def M(self) -> float:
        """Moving-mass model: M = M_v + M_w, kg."""
        return self.M_v + self.M_w

    @property
    def omega_s(self) -> float:
        """Seismic angular frequency, rad/s."""
        return 2.0 * math.pi * self.f_s


# name -> rule
SPEC: dict[str, str] = {
    "L": "positive", "w_b": "positive", "h_b": "positive", "R_d": "positive",
    "L_d": "positive", "n_beam": "int_even", "n_pier": "int_pos",
    "E_inf": "positive", "beta": "unit_interval", "alpha": "unit_interval",
    "eta": "positive", "nu": "poisson", "rho": "positive",
    "mu_s": "positive", "nu_s": "poisson", "rho_s": "positive",
    **{f"k_{a}_{d}": "stiffness" for a in ("bb", "lp", "rp")
       for d in ("ux", "uz", "ry", "rx", "uy", "rz")},
    "f_s": "positive", "theta_s": "azimuth", "Gamma_a": "positive",
    "v": "positive", "xi0": "real", "mass_ratio_v": "positive",
    "mass_ratio_w": "positive", "k_I": "positive", "k_II": "positive",
    "eta_v": "nonneg", "k_c": "contact", "g": "nonneg", "include_weight": "bool",
    "n_harmonics": "int_harmonics", "n_freq": "int_freq", "dt_elements": "int_pos",
}

_INT_FIELDS = {"n_beam", "n_pier", "n_harmonics", "n_freq", "dt_elements"}


def _load_meta() -> dict[str, dict[str, Any]]:
    with open(data_file("paper.json"), encoding="utf-8") as fh:
        return json.load(fh)["parameters"]


META: dict[str, dict[str, Any]] = _load_meta()


def default_values() -> dict[str, Any]:
    """The default value of every parameter, as stored in ``data/paper.json``."""
    return {n: _coerce(n, m["value"]) for n, m in META.items()}


def allowed_range(name: str) -> str:
    """Human-readable allowed range of a parameter."""
    return _RULES[SPEC[name]][1].format(n=name)


def _unknown_message(name: str) -> str:
    import difflib

    close = difflib.get_close_matches(name, list(SPEC), n=3)
    hint = f" (did you mean {', '.join(close)}?)" if close else ""
    return f"unknown parameter {name!r}{hint}; known parameters: {', '.join(SPEC)}"


def _coerce(name: str, value: Any) -> Any:
    """Convert ``value`` to the field's type, with a clear error."""
    if name not in SPEC:
        raise ParameterError(_unknown_message(name))
    rule = SPEC[name]
    try:
        if rule == "bool":
            if isinstance(value, str):
                low = value.lower()
                if low in ("true", "1", "yes"):
                    return True
                if low in ("false", "0", "no"):
                    return False
                raise ValueError(value)
            if isinstance(value, (bool, int)) and value in (0, 1):
                return bool(value)
            raise ValueError(value)
        if name in _INT_FIELDS:
            if isinstance(value, bool):
                raise ValueError(value)
            f = float(value)
            if not f.is_integer():
                raise ValueError(value)
            return int(f)
        if isinstance(value, bool):
            raise ValueError(value)
        return float(value)
    except (TypeError, ValueError):
        raise ParameterError(
            f"{name} = {value!r} is not a valid value; allowed: {allowed_range(name)}"
        ) from None
