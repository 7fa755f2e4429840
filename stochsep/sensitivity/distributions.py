"""Input distributions: chaospy objects or YAML-style specs, checked and independent."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import chaospy
import numpy as np

from stochsep.errors import ConfigError

ParameterSpecs = Mapping[str, Any]

#: Required fields of each distribution spec (besides ``distribution``).
DISTRIBUTION_FIELDS: dict[str, tuple[str, ...]] = {
    "uniform": ("lower", "upper"),
    "normal": ("mean", "std"),
    "truncnormal": ("mean", "std", "lower", "upper"),
    "lognormal": ("mu", "sigma"),
    "triangular": ("lower", "mode", "upper"),
}

#: Unit-hypercube points are clipped into ``[_U_EPS, 1 - _U_EPS]`` before the
#: inverse CDF so unbounded distributions never map to +-inf.
_U_EPS = 1e-12


def _number(spec: Mapping[str, Any], field: str, key: str) -> float:
    """Return ``spec[field]`` as a finite float or raise ConfigError."""
    if field not in spec:
        raise ConfigError(
            f"{key}.{field}: missing; a {spec['distribution']!r} distribution needs "
            f"fields {', '.join(DISTRIBUTION_FIELDS[_dist_name(spec, key)])}"
        )
    value = spec[field]
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        hint = ""
        if isinstance(value, str):
            hint = " (YAML reads e.g. 1e-3 as a string; write 1.0e-3)"
        raise ConfigError(f"{key}.{field}: got {value!r}; must be a real number{hint}")
    if not math.isfinite(float(value)):
        raise ConfigError(f"{key}.{field}: got {value!r}; must be a finite number")
    return float(value)


def _dist_name(spec: Mapping[str, Any], key: str) -> str:
    """Return the normalised ``distribution`` name of a spec or raise ConfigError."""
    allowed = ", ".join(DISTRIBUTION_FIELDS)
    if "distribution" not in spec:
        raise ConfigError(f"{key}.distribution: missing; must be one of {allowed}")
    name = spec["distribution"]
    if not isinstance(name, str) or name.strip().lower() not in DISTRIBUTION_FIELDS:
        raise ConfigError(f"{key}.distribution: got {name!r}; must be one of {allowed}")
    return name.strip().lower()


def _require_less(lo: float, hi: float, key: str, lo_field: str, hi_field: str) -> None:
    if not lo < hi:
        raise ConfigError(
            f"{key}.{hi_field}: got {hi!r}; must be greater than {key}.{lo_field} ({lo!r})"
        )


def _require_positive(value: float, key: str, field: str) -> None:
    if not value > 0:
        raise ConfigError(f"{key}.{field}: got {value!r}; must be > 0")


def parse_distribution(spec: Any, *, key: str = "parameters.<name>") -> chaospy.Distribution:
    """Build a univariate chaospy distribution from a config spec.

    Parameters
    ----------
    spec : chaospy.Distribution or mapping
        A univariate chaospy distribution (returned unchanged) or a mapping with
        a ``distribution`` name and its fields:

        ===============  ==================================  =========================
        distribution     fields                              constraints
        ===============  ==================================  =========================
        ``uniform``      ``lower``, ``upper``                lower < upper
        ``normal``       ``mean``, ``std``                   std > 0
        ``truncnormal``  ``mean``, ``std``, ``lower``,       std > 0, lower < upper
                         ``upper``                           (bounds on the variable)
        ``lognormal``    ``mu``, ``sigma``                   sigma > 0 (parameters of
                                                             the underlying normal)
        ``triangular``   ``lower``, ``mode``, ``upper``      lower <= mode <= upper,
                                                             lower < upper
        ===============  ==================================  =========================

        Names are case-insensitive. Unknown fields are rejected.
    key : str
        Dotted config path of the spec, used in error messages
        (e.g. ``"parameters.mass"``).

    Returns
    -------
    chaospy.Distribution
        A univariate (``len(dist) == 1``) distribution.

    Raises
    ------
    ConfigError
        If the spec is not a mapping or distribution, the name is unknown, a
        field is missing, non-numeric, non-finite or out of range, or an unknown
        field is present. The message names the offending key (e.g.
        ``"parameters.mass.upper"``), the value and what is allowed.
    """
    if isinstance(spec, chaospy.Distribution):
        if len(spec) != 1:
            raise ConfigError(
                f"{key}: got a {len(spec)}-dimensional chaospy distribution; "
                "each parameter must be a univariate distribution"
            )
        return spec
    if not isinstance(spec, Mapping):
        raise ConfigError(
            f"{key}: got {spec!r}; must be a chaospy distribution or a mapping with a "
            f"'distribution' field (one of {', '.join(DISTRIBUTION_FIELDS)})"
        )
    name = _dist_name(spec, key)
    fields = DISTRIBUTION_FIELDS[name]
    unknown = sorted(str(f) for f in spec if f != "distribution" and f not in fields)
    if unknown:
        raise ConfigError(
            f"{key}.{unknown[0]}: unknown field for a {name!r} distribution; "
            f"allowed fields are {', '.join(fields)}"
        )
    v = {f: _number(spec, f, key) for f in fields}
    if name == "uniform":
        _require_less(v["lower"], v["upper"], key, "lower", "upper")
        return chaospy.Uniform(v["lower"], v["upper"])
    if name == "normal":
        _require_positive(v["std"], key, "std")
        return chaospy.Normal(v["mean"], v["std"])
    if name == "truncnormal":
        _require_positive(v["std"], key, "std")
        _require_less(v["lower"], v["upper"], key, "lower", "upper")
        return chaospy.TruncNormal(lower=v["lower"], upper=v["upper"], mu=v["mean"], sigma=v["std"])
    if name == "lognormal":
        _require_positive(v["sigma"], key, "sigma")
        return chaospy.LogNormal(mu=v["mu"], sigma=v["sigma"])
    # triangular
    _require_less(v["lower"], v["upper"], key, "lower", "upper")
    if not v["lower"] <= v["mode"] <= v["upper"]:
        raise ConfigError(
            f"{key}.mode: got {v['mode']!r}; must lie in [{key}.lower, {key}.upper] "
            f"= [{v['lower']!r}, {v['upper']!r}]"
        )
    return chaospy.Triangle(v["lower"], v["mode"], v["upper"])


def _parse_parameters(parameters: ParameterSpecs) -> dict[str, chaospy.Distribution]:
    """Parse a name -> spec mapping into name -> univariate chaospy distribution."""
    if not isinstance(parameters, Mapping) or len(parameters) == 0:
        raise ConfigError(
            f"parameters: got {parameters!r}; must be a non-empty mapping of "
            "name -> distribution spec"
        )
    parsed: dict[str, chaospy.Distribution] = {}
    for name, spec in parameters.items():
        if not isinstance(name, str) or not name:
            raise ConfigError(f"parameters: got name {name!r}; names must be non-empty strings")
        parsed[name] = parse_distribution(spec, key=f"parameters.{name}")
    _check_independent(parsed)
    return parsed


def _check_independent(dists: Mapping[str, chaospy.Distribution]) -> None:
    """Reject parameters chaospy would treat as one (or dependent) random variable."""
    seen: dict[int, str] = {}
    for name, dist in dists.items():
        if id(dist) in seen:
            raise ConfigError(
                f"parameters.{name}: is the same chaospy distribution object as "
                f"parameters.{seen[id(dist)]}; chaospy treats a shared object as one random "
                "variable, so pass a separate instance per parameter"
            )
        seen[id(dist)] = name
    try:
        chaospy.J(*dists.values())
    except chaospy.StochasticallyDependentError as exc:
        raise ConfigError(
            f"parameters: got stochastically dependent distributions ({exc}); "
            "inputs must be independent univariate distributions"
        ) from exc


def _inverse_cdf(
    unit: np.ndarray, dists: Mapping[str, chaospy.Distribution]
) -> dict[str, np.ndarray]:
    """Map unit-hypercube points, shape (N, D), column-wise through inverse CDFs."""
    u = np.clip(unit, _U_EPS, 1.0 - _U_EPS)
    return {
        name: np.asarray(dist.inv(u[:, j]), dtype=float).reshape(-1)
        for j, (name, dist) in enumerate(dists.items())
    }


def parameter_attrs(name: str) -> dict[str, str]:
    """CF ``long_name`` (and ``units`` where known) of a design's parameter variable.

    Sample variables of the engine (``mass``, ``length``, ...) take the engine's attributes.
    """
    from stochsep.engine import SAMPLE_ATTRS

    return dict(SAMPLE_ATTRS.get(name, {"long_name": f"uncertain parameter {name}"}))
