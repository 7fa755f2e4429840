"""Model-agnostic global sensitivity analysis.

Two families of variance-based (Sobol') sensitivity indices are provided, both
working on any model that maps an :class:`xarray.Dataset` of input samples
(dimension ``sample``, one variable per uncertain parameter) to an
:class:`xarray.Dataset` of outputs on the same ``sample`` dimension:

* :func:`sobol` -- Monte Carlo / quasi Monte Carlo estimation with the Saltelli
  cross-sampling design and the Saltelli (2010) first-order / Jansen total-order
  estimators as implemented in SALib, with bootstrap confidence intervals.
  Split into :func:`sobol_design` and :func:`sobol_analyze` for chunked or
  distributed evaluation.
* :func:`pce` -- a polynomial chaos surrogate fitted by least squares (chaospy);
  indices follow analytically from the coefficients (Sudret 2008) and accuracy is
  reported as the leave-one-out error (Blatman & Sudret 2010).  Split into
  :func:`pce_design` and :func:`pce_fit`.

Inputs are independent, univariate random variables given either as chaospy
distributions or as mapping specs from a YAML config (see
:func:`parse_distribution`).

References
----------
.. [Saltelli2010] Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M.,
   Tarantola, S. (2010). Variance based sensitivity analysis of model output.
   Design and estimator for the total sensitivity index. Computer Physics
   Communications 181(2), 259-270. doi:10.1016/j.cpc.2009.09.018
.. [Saltelli2002] Saltelli, A. (2002). Making best use of model evaluations to
   compute sensitivity indices. Computer Physics Communications 145(2), 280-297.
.. [Sudret2008] Sudret, B. (2008). Global sensitivity analysis using polynomial
   chaos expansions. Reliability Engineering & System Safety 93(7), 964-979.
   doi:10.1016/j.ress.2007.04.002
.. [Blatman2010] Blatman, G., Sudret, B. (2010). An adaptive algorithm to build up
   sparse polynomial chaos expansions for stochastic finite element analysis.
   Probabilistic Engineering Mechanics 25(2), 183-197.
   doi:10.1016/j.probengmech.2009.10.003
"""

from __future__ import annotations

import json
import math
import numbers
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import chaospy
import numpy as np
import xarray as xr
from SALib.analyze import sobol as _salib_analyze
from SALib.sample import sobol as _salib_sample
from scipy.stats import qmc

from stochsep.errors import ConfigError, InputError

__all__ = [
    "DISTRIBUTION_FIELDS",
    "PCE_RULES",
    "n_pce_terms",
    "parse_distribution",
    "pce",
    "pce_design",
    "pce_fit",
    "sobol",
    "sobol_analyze",
    "sobol_design",
]

Model = Callable[[xr.Dataset], xr.Dataset]
ParameterSpecs = Mapping[str, Any]

#: Required fields of each distribution spec (besides ``distribution``).
DISTRIBUTION_FIELDS: dict[str, tuple[str, ...]] = {
    "uniform": ("lower", "upper"),
    "normal": ("mean", "std"),
    "truncnormal": ("mean", "std", "lower", "upper"),
    "lognormal": ("mu", "sigma"),
    "triangular": ("lower", "mode", "upper"),
}

#: Sampling rules accepted by :func:`pce_design`.
PCE_RULES: tuple[str, ...] = ("sobol", "halton", "latin_hypercube", "random")

#: Unit-hypercube points are clipped into ``[_U_EPS, 1 - _U_EPS]`` before the
#: inverse CDF so unbounded distributions never map to +-inf.
_U_EPS = 1e-12

SOBOL_METHOD = "sobol (Saltelli 2010 / Jansen, SALib)"
PCE_METHOD = "polynomial chaos (chaospy, least-squares regression)"

# Independent stream for SALib's bootstrap (see _bootstrap_seed).
_BOOTSTRAP_STREAM = 0x5A17E111


# --------------------------------------------------------------------------- #
# Distributions
# --------------------------------------------------------------------------- #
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

        ==============  ==================================  =========================
        distribution    fields                              constraints
        ==============  ==================================  =========================
        ``uniform``     ``lower``, ``upper``                lower < upper
        ``normal``      ``mean``, ``std``                   std > 0
        ``truncnormal`` ``mean``, ``std``, ``lower``,       std > 0, lower < upper
                        ``upper``                           (bounds on the variable)
        ``lognormal``   ``mu``, ``sigma``                   sigma > 0 (parameters of
                                                            the underlying normal)
        ``triangular``  ``lower``, ``mode``, ``upper``      lower <= mode <= upper,
                                                            lower < upper
        ==============  ==================================  =========================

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


# --------------------------------------------------------------------------- #
# Argument checks
# --------------------------------------------------------------------------- #
def _check_int(value: Any, name: str, *, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ConfigError(f"{name}: got {value!r}; must be an integer >= {minimum}")
    return int(value)


def _check_seed(seed: Any) -> int:
    return _check_int(seed, "seed", minimum=0)


def _check_power_of_two(value: Any, name: str) -> int:
    ok = (
        not isinstance(value, bool)
        and isinstance(value, numbers.Integral)
        and int(value) > 0
        and (value & (value - 1)) == 0
    )
    if not ok:
        raise ConfigError(
            f"{name}: got {value!r}; must be a positive power of two (e.g. 256, 1024, 4096) "
            "for the Sobol' sequence to keep its balance properties"
        )
    return int(value)


def _bootstrap_seed(seed: int) -> int:
    """Derive a non-zero bootstrap seed for SALib.

    SALib's ``analyze`` tests ``if seed:``, so ``seed=0`` would silently fall
    back to the global NumPy RNG. A seed derived from ``seed`` via
    :class:`numpy.random.SeedSequence` is never zero.
    """
    state = np.random.SeedSequence([seed, _BOOTSTRAP_STREAM]).generate_state(1, np.uint32)
    return int(state[0]) + 1


# --------------------------------------------------------------------------- #
# Aligning designs and outputs
# --------------------------------------------------------------------------- #
def _design_parameter_names(design: xr.Dataset) -> list[str]:
    """Parameter names in design-column order (attr ``parameters``, JSON list)."""
    raw = design.attrs.get("parameters")
    if raw is None:
        return [str(v) for v in design.data_vars]
    names = json.loads(raw) if isinstance(raw, str) else [str(v) for v in raw]
    missing = [n for n in names if n not in design.data_vars]
    if missing:
        raise InputError(
            f"design: parameter variable {missing[0]!r} listed in attrs['parameters'] is "
            f"missing; variables present: {sorted(map(str, design.data_vars))}"
        )
    return names


def _as_dataset(outputs: xr.Dataset | xr.DataArray, name: str = "outputs") -> xr.Dataset:
    if isinstance(outputs, xr.DataArray):
        if outputs.name is None:
            raise InputError(f"{name}: got an unnamed DataArray; name it or pass a Dataset")
        return outputs.to_dataset()
    if not isinstance(outputs, xr.Dataset):
        raise InputError(f"{name}: got {type(outputs).__name__}; must be an xarray.Dataset")
    return outputs


def _select_outputs(outputs: xr.Dataset, names: str | Sequence[str] | None) -> xr.Dataset:
    if names is None:
        return outputs
    wanted = [names] if isinstance(names, str) else list(names)
    missing = [n for n in wanted if n not in outputs.data_vars]
    if missing or not wanted:
        raise ConfigError(
            f"outputs: got {names!r}; must name variables of the model output, "
            f"available: {sorted(map(str, outputs.data_vars))}"
        )
    return outputs[wanted]


def _align(design: xr.Dataset, outputs: xr.Dataset) -> tuple[xr.Dataset, xr.Dataset]:
    """Sort design and outputs by the ``sample`` coordinate and check they match."""
    for label, ds in (("design", design), ("outputs", outputs)):
        if "sample" not in ds.coords:
            raise InputError(
                f"{label}: has no 'sample' coordinate (dims {dict(ds.sizes)}); "
                "design and outputs must carry the sample ids of sobol_design/pce_design"
            )
        if ds.indexes["sample"].has_duplicates:
            dup = ds.indexes["sample"][ds.indexes["sample"].duplicated()][0]
            raise InputError(f"{label}.sample: duplicate sample id {dup!r}")
    d = design.sortby("sample")
    o = outputs.sortby("sample")
    ds_ids, out_ids = d["sample"].values, o["sample"].values
    if ds_ids.shape != out_ids.shape or not np.array_equal(ds_ids, out_ids):
        extra = np.setdiff1d(out_ids, ds_ids)
        lacking = np.setdiff1d(ds_ids, out_ids)
        raise InputError(
            "outputs.sample: sample coordinates do not match the design "
            f"({out_ids.size} output vs {ds_ids.size} design samples; "
            f"first missing from outputs: {lacking[:1].tolist()}, "
            f"first not in design: {extra[:1].tolist()}); all design samples are required"
        )
    return d, o


def _output_matrix(outputs: xr.Dataset) -> tuple[list[str], np.ndarray]:
    """Return output names and values, shape (N, n_outputs), checking for NaN."""
    names = [str(v) for v in outputs.data_vars]
    if not names:
        raise InputError("outputs: contains no data variables")
    cols = []
    for name in names:
        da = outputs[name]
        if da.dims != ("sample",):
            raise InputError(
                f"outputs.{name}: has dims {da.dims}; must be exactly ('sample',) "
                "(stack or select extra dimensions first)"
            )
        if not np.issubdtype(da.dtype, np.number) or np.issubdtype(da.dtype, np.complexfloating):
            raise InputError(f"outputs.{name}: has dtype {da.dtype}; must be real numeric")
        values = np.asarray(da.values, dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            sid = outputs["sample"].values[bad[0]]
            raise InputError(
                f"outputs.{name}: non-finite value {values[bad[0]]!r} at sample {sid!r}; "
                "all outputs must be finite"
            )
        cols.append(values)
    return names, np.column_stack(cols)


def _is_constant(y: np.ndarray) -> bool:
    """True if ``y`` varies by no more than floating-point noise."""
    scale = max(float(np.max(np.abs(y))), np.finfo(float).tiny)
    return bool(float(np.ptp(y)) <= 8 * np.finfo(float).eps * scale)


def _warn_constant(name: str) -> None:
    warnings.warn(
        f"output {name!r} is constant over the design (zero variance); "
        "its sensitivity indices are NaN",
        RuntimeWarning,
        stacklevel=3,
    )


def _index_attrs(ds: xr.Dataset) -> xr.Dataset:
    """Attach ``long_name`` and ``units`` to every sensitivity-index variable."""
    long_names = {
        "S1": "first-order Sobol' index",
        "S1_conf": "half-width of the bootstrap confidence interval of S1",
        "ST": "total-order Sobol' index",
        "ST_conf": "half-width of the bootstrap confidence interval of ST",
        "S2": "second-order Sobol' index",
        "S2_conf": "half-width of the bootstrap confidence interval of S2",
        "loo_error": "relative leave-one-out error of the PCE surrogate (PRESS / N / var)",
    }
    for name, da in ds.data_vars.items():
        da.attrs.update(long_name=long_names[str(name)], units="1")
    ds["output"].attrs.update(long_name="output variable")
    ds["parameter"].attrs.update(long_name="uncertain input parameter")
    if "parameter_2" in ds.coords:
        ds["parameter_2"].attrs.update(long_name="second uncertain input parameter")
    return ds


# --------------------------------------------------------------------------- #
# Sobol' (Saltelli) design and analysis
# --------------------------------------------------------------------------- #
def _salib_problem(names: Sequence[str]) -> dict[str, Any]:
    return {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}


def sobol_design(
    parameters: ParameterSpecs,
    *,
    n_base: int,
    seed: int,
    second_order: bool = False,
) -> xr.Dataset:
    """Saltelli cross-sampling design for Sobol' indices.

    A scrambled Sobol' sequence on the unit hypercube is drawn with SALib
    (``SALib.sample.sobol.sample(..., scramble=True, seed=seed)``) and each
    column is mapped through its parameter's inverse CDF (after clipping into
    ``[1e-12, 1 - 1e-12]`` so unbounded distributions stay finite).

    Parameters
    ----------
    parameters : mapping of str to chaospy.Distribution or mapping
        Parameter name -> distribution or spec (see :func:`parse_distribution`).
        Inputs are taken as independent. ``D = len(parameters)``.
    n_base : int
        Base sample size ``N``; a positive power of two.
    seed : int
        Non-negative seed of the scrambling.
    second_order : bool, optional
        Also build the ``BA`` matrices needed for second-order indices.

    Returns
    -------
    xarray.Dataset
        ``n_base * (D + 2)`` rows (``n_base * (2 * D + 2)`` with
        ``second_order``) on dimension ``sample`` with coordinate
        ``sample = 0 .. rows-1`` in SALib's row order (blocks of
        ``A, AB_1..AB_D, [BA_1..BA_D,] B``), one float variable per parameter.
        Attributes: ``design="sobol"``, ``n_base``, ``seed``, ``second_order``
        (int 0/1), ``parameters`` (JSON list of names in column order).

    Raises
    ------
    ConfigError
        If ``n_base`` is not a positive power of two, ``seed`` is not a
        non-negative integer, or a parameter spec is invalid.

    References
    ----------
    Saltelli et al. (2010), Computer Physics Communications 181, 259-270;
    Saltelli (2002), Computer Physics Communications 145, 280-297.
    """
    n_base = _check_power_of_two(n_base, "n_base")
    seed = _check_seed(seed)
    dists = _parse_parameters(parameters)
    names = list(dists)
    unit = _salib_sample.sample(
        _salib_problem(names),
        n_base,
        calc_second_order=bool(second_order),
        scramble=True,
        seed=seed,
    )
    values = _inverse_cdf(unit, dists)
    n_rows = unit.shape[0]
    return xr.Dataset(
        {name: ("sample", values[name]) for name in names},
        coords={"sample": np.arange(n_rows, dtype=np.int64)},
        attrs={
            "design": "sobol",
            "n_base": n_base,
            "seed": seed,
            "second_order": int(bool(second_order)),
            "parameters": json.dumps(names),
        },
    )


def _check_saltelli_structure(x: np.ndarray, second_order: bool) -> None:
    """Check that rows are in SALib's block order (AB_j differs from A only in column j)."""
    d = x.shape[1]
    step = 2 * d + 2 if second_order else d + 2
    a = x[0::step]
    for j in range(d):
        ab = x[j + 1 :: step]
        others = np.delete(np.arange(d), j)
        if not np.array_equal(ab[:, others], a[:, others]):
            raise InputError(
                "design: rows are not in Saltelli block order (AB_j must equal A except in "
                f"column j; fails for column {j}); pass the Dataset from sobol_design with "
                "its 'sample' coordinate intact"
            )


def _salib_indices(
    y: np.ndarray,
    names: Sequence[str],
    *,
    second_order: bool,
    n_resamples: int,
    conf_level: float,
    seed: int,
) -> dict[str, np.ndarray]:
    """SALib Sobol' indices of one output column (in design row order)."""
    res = _salib_analyze.analyze(
        _salib_problem(names),
        y,
        calc_second_order=second_order,
        num_resamples=n_resamples,
        conf_level=conf_level,
        print_to_console=False,
        seed=_bootstrap_seed(seed),
    )
    out = {k: np.asarray(res[k], dtype=float) for k in ("S1", "S1_conf", "ST", "ST_conf")}
    if second_order:
        for k in ("S2", "S2_conf"):
            m = np.asarray(res[k], dtype=float)
            upper = np.triu(m, 1)
            sym = np.where(np.isnan(upper), 0.0, upper)
            sym = sym + sym.T
            np.fill_diagonal(sym, np.nan)
            out[k] = sym
    return out


def sobol_analyze(
    design: xr.Dataset,
    outputs: xr.Dataset,
    *,
    seed: int,
    n_resamples: int = 1000,
    conf_level: float = 0.95,
) -> xr.Dataset:
    """Sobol' indices from a Saltelli design and its model outputs.

    Both datasets are sorted by their ``sample`` coordinate before the Saltelli
    matrices are read (SALib reads them from row order), so outputs may arrive
    from chunked evaluation in any order.

    Parameters
    ----------
    design : xarray.Dataset
        Output of :func:`sobol_design`: ``n_base * (D + 2)`` rows
        (``n_base * (2 * D + 2)`` with second order) on dimension ``sample``.
    outputs : xarray.Dataset
        Output variables, each of dims ``("sample",)``, with the same set of
        ``sample`` coordinate values as ``design`` (any order). Values must be
        finite.
    seed : int
        Seed of the bootstrap resampling (a non-zero seed derived from it is
        passed to SALib, whose ``analyze`` treats ``seed=0`` as "unseeded").
    n_resamples : int, optional
        Number of bootstrap resamples for the confidence intervals.
    conf_level : float, optional
        Confidence level of the intervals, in (0, 1).

    Returns
    -------
    xarray.Dataset
        ``S1``, ``S1_conf``, ``ST``, ``ST_conf`` of shape (n_outputs, D) on dims
        (``output``, ``parameter``); with second order also ``S2`` and
        ``S2_conf`` of shape (n_outputs, D, D) on (``output``, ``parameter``,
        ``parameter_2``), symmetric with NaN diagonal. ``*_conf`` are
        half-widths of the bootstrap interval. Constant outputs give NaN
        indices and a :class:`RuntimeWarning`. Attributes ``method``,
        ``n_base``, ``seed``, ``n_resamples``, ``conf_level``, ``n_model_runs``.

    Raises
    ------
    InputError
        If sample coordinates are missing, duplicated or do not match, outputs
        are not 1-D over ``sample`` or not finite, or the design rows are not in
        Saltelli order.
    ConfigError
        If ``seed``, ``n_resamples`` or ``conf_level`` is out of range.

    References
    ----------
    Saltelli et al. (2010), Computer Physics Communications 181, 259-270
    (first order; total order is Jansen's estimator given there);
    Saltelli (2002) for second order.
    """
    seed = _check_seed(seed)
    n_resamples = _check_int(n_resamples, "n_resamples", minimum=2)
    if isinstance(conf_level, bool) or not isinstance(conf_level, numbers.Real):
        raise ConfigError(f"conf_level: got {conf_level!r}; must be a number in (0, 1)")
    if not 0.0 < float(conf_level) < 1.0:
        raise ConfigError(f"conf_level: got {conf_level!r}; must be in (0, 1)")
    outputs = _as_dataset(outputs)
    if design.attrs.get("design") != "sobol":
        raise InputError(
            f"design: attrs['design'] is {design.attrs.get('design')!r}; must be 'sobol' "
            "(a Dataset from sobol_design)"
        )
    names = _design_parameter_names(design)
    d_dim = len(names)
    try:
        n_base = int(design.attrs["n_base"])
        second = bool(int(design.attrs["second_order"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(
            f"design: attrs n_base={design.attrs.get('n_base')!r}, "
            f"second_order={design.attrs.get('second_order')!r}; both must be integers "
            "as written by sobol_design"
        ) from exc
    n_rows = n_base * ((2 * d_dim + 2) if second else (d_dim + 2))
    design, outputs = _align(design, outputs)
    if design.sizes["sample"] != n_rows or not np.array_equal(
        design["sample"].values, np.arange(n_rows)
    ):
        raise InputError(
            f"design.sample: got {design.sizes['sample']} samples; a Sobol' design with "
            f"n_base={n_base}, D={d_dim}, second_order={int(second)} needs sample ids "
            f"0..{n_rows - 1}"
        )
    x = np.column_stack([design[n].values for n in names])
    _check_saltelli_structure(x, second)
    out_names, y = _output_matrix(outputs)

    keys = ["S1", "S1_conf", "ST", "ST_conf"] + (["S2", "S2_conf"] if second else [])
    results: dict[str, list[np.ndarray]] = {k: [] for k in keys}
    for i, oname in enumerate(out_names):
        col = y[:, i]
        if _is_constant(col):
            _warn_constant(oname)
            idx = {
                k: np.full((d_dim, d_dim) if k.startswith("S2") else d_dim, np.nan) for k in keys
            }
        else:
            idx = _salib_indices(
                col,
                names,
                second_order=second,
                n_resamples=n_resamples,
                conf_level=float(conf_level),
                seed=seed,
            )
        for k in keys:
            results[k].append(idx[k])

    data_vars: dict[str, Any] = {}
    for k in keys:
        dims = (
            ("output", "parameter", "parameter_2")
            if k.startswith("S2")
            else ("output", "parameter")
        )
        data_vars[k] = (dims, np.stack(results[k]))
    coords: dict[str, Any] = {"output": out_names, "parameter": names}
    if second:
        coords["parameter_2"] = names
    ds = xr.Dataset(
        data_vars,
        coords=coords,
        attrs={
            "method": SOBOL_METHOD,
            "n_base": n_base,
            "seed": seed,
            "n_resamples": n_resamples,
            "conf_level": float(conf_level),
            "n_model_runs": n_rows,
        },
    )
    return _index_attrs(ds)


def _run_model(model: Model, design: xr.Dataset) -> xr.Dataset:
    """Evaluate ``model`` on ``design``; attach the sample ids if the model dropped them."""
    out = _as_dataset(model(design), name="model(design)")
    if "sample" not in out.coords and out.sizes.get("sample") == design.sizes["sample"]:
        out = out.assign_coords(sample=design["sample"].values)
    return out


def sobol(
    model: Model,
    parameters: ParameterSpecs,
    *,
    n_base: int,
    seed: int,
    second_order: bool = False,
    outputs: str | Sequence[str] | None = None,
    n_resamples: int = 1000,
    conf_level: float = 0.95,
) -> xr.Dataset:
    """Sobol' sensitivity indices of a model by the Saltelli design.

    Runs :func:`sobol_design`, evaluates ``model`` once on the whole design and
    passes the result to :func:`sobol_analyze`.

    Parameters
    ----------
    model : callable
        ``model(design) -> outputs``: takes an :class:`xarray.Dataset` with one
        variable per parameter on dimension ``sample`` and returns a Dataset of
        output variables on ``sample`` (if the ``sample`` coordinate is dropped,
        rows are assumed to be in input order).
    parameters : mapping of str to chaospy.Distribution or mapping
        Parameter name -> distribution or spec (see :func:`parse_distribution`).
    n_base : int
        Base sample size, a positive power of two. The model is evaluated on
        ``n_base * (D + 2)`` rows (``n_base * (2 * D + 2)`` with second order).
    seed : int
        Seed of the design scrambling and of the bootstrap.
    second_order : bool, optional
        Also compute second-order indices ``S2``.
    outputs : str or sequence of str, optional
        Output variables to analyse (default: all).
    n_resamples, conf_level : optional
        Bootstrap settings, see :func:`sobol_analyze`.

    Returns
    -------
    xarray.Dataset
        See :func:`sobol_analyze`.

    References
    ----------
    Saltelli et al. (2010), Computer Physics Communications 181, 259-270.
    """
    design = sobol_design(parameters, n_base=n_base, seed=seed, second_order=second_order)
    out = _select_outputs(_run_model(model, design), outputs)
    return sobol_analyze(design, out, seed=seed, n_resamples=n_resamples, conf_level=conf_level)


# --------------------------------------------------------------------------- #
# Polynomial chaos
# --------------------------------------------------------------------------- #
def _joint(dists: Mapping[str, chaospy.Distribution]) -> chaospy.Distribution:
    return chaospy.J(*dists.values())


def _expansion(order: int, joint: chaospy.Distribution) -> Any:
    """Total-degree orthonormal expansion (numpoly array, shape (M,))."""
    return chaospy.generate_expansion(order, joint, normed=True)


def n_pce_terms(order: int, n_parameters: int) -> int:
    """Number of terms of a total-degree polynomial chaos expansion.

    Parameters
    ----------
    order : int
        Total polynomial degree ``p``.
    n_parameters : int
        Number of inputs ``D``.

    Returns
    -------
    int
        ``M = C(p + D, D)``.
    """
    return math.comb(order + n_parameters, n_parameters)


def _multi_indices(expansion: Any, n_dim: int) -> np.ndarray:
    """Multi-index (degree per input), shape (M, D), of each orthonormal term.

    For a product basis the term ``P_alpha = prod_i p_{alpha_i}(x_i)`` contains
    the monomial ``x**alpha`` and only monomials below it component-wise, so
    ``alpha`` is the component-wise maximum exponent with a non-zero coefficient.
    """
    alphas = np.zeros((len(expansion), n_dim), dtype=np.int64)
    for k in range(len(expansion)):
        term = expansion[k]
        exps = np.asarray(term.exponents).reshape(-1, n_dim)
        coefs = np.array([np.asarray(c, dtype=float) for c in term.coefficients]).reshape(-1)
        keep = coefs != 0.0
        alphas[k] = exps[keep].max(axis=0) if keep.any() else 0
    return alphas


def _default_n_samples(order: int, n_parameters: int) -> int:
    return 3 * n_pce_terms(order, n_parameters)


def _unit_points(rule: str, n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points in [0, 1)^d, shape (n, d), all randomness from ``rng``."""
    if rule == "random":
        return rng.random((n, d))
    if rule == "latin_hypercube":
        return qmc.LatinHypercube(d=d, seed=rng).random(n)
    if rule == "halton":
        return qmc.Halton(d=d, scramble=True, seed=rng).random(n)
    with warnings.catch_warnings():
        # regression designs do not need the power-of-two balance property
        warnings.filterwarnings("ignore", message=".*balance properties of Sobol")
        return qmc.Sobol(d=d, scramble=True, seed=rng).random(n)


def pce_design(
    parameters: ParameterSpecs,
    *,
    n_samples: int,
    seed: int,
    rule: str = "sobol",
) -> xr.Dataset:
    """Experimental design for a least-squares polynomial chaos fit.

    Unit-hypercube points are drawn from a :class:`numpy.random.Generator`
    seeded with ``seed`` (scrambled Sobol'/Halton via :mod:`scipy.stats.qmc`,
    Latin hypercube or plain random) and mapped through each parameter's
    inverse CDF. The global NumPy RNG is neither used nor touched.

    Parameters
    ----------
    parameters : mapping of str to chaospy.Distribution or mapping
        Parameter name -> distribution or spec (see :func:`parse_distribution`).
    n_samples : int
        Number of design points ``N`` (>= 2). Should exceed the number of
        expansion terms, ``C(order + D, D)``; 2-3 times that is typical.
    seed : int
        Non-negative seed.
    rule : {"sobol", "halton", "latin_hypercube", "random"}, optional
        Sampling rule.

    Returns
    -------
    xarray.Dataset
        ``n_samples`` rows on dimension ``sample`` (coordinate 0..N-1), one
        variable per parameter. Attributes ``design="pce"``, ``rule``,
        ``n_samples``, ``seed``, ``parameters`` (JSON list of names).

    Raises
    ------
    ConfigError
        Bad ``n_samples``, ``seed``, ``rule`` or parameter spec.
    """
    n_samples = _check_int(n_samples, "n_samples", minimum=2)
    seed = _check_seed(seed)
    if rule not in PCE_RULES:
        raise ConfigError(f"rule: got {rule!r}; must be one of {', '.join(PCE_RULES)}")
    dists = _parse_parameters(parameters)
    rng = np.random.default_rng(seed)
    values = _inverse_cdf(_unit_points(rule, n_samples, len(dists), rng), dists)
    return xr.Dataset(
        {name: ("sample", v) for name, v in values.items()},
        coords={"sample": np.arange(n_samples, dtype=np.int64)},
        attrs={
            "design": "pce",
            "rule": rule,
            "n_samples": n_samples,
            "seed": seed,
            "parameters": json.dumps(list(dists)),
        },
    )


def _leverages(psi: np.ndarray) -> np.ndarray:
    """Diagonal of the hat matrix ``Psi (Psi^T Psi)^+ Psi^T``, shape (N,)."""
    u, s, _ = np.linalg.svd(psi, full_matrices=False)
    rank = int(np.sum(s > s[0] * max(psi.shape) * np.finfo(float).eps))
    return np.sum(u[:, :rank] ** 2, axis=1)


def _loo_error(y: np.ndarray, fitted: np.ndarray, leverage: np.ndarray) -> float:
    """Relative leave-one-out error ``PRESS / N / var(y)`` (Blatman & Sudret 2010)."""
    loo_residual = (y - fitted) / (1.0 - leverage)
    return float(np.mean(loo_residual**2) / np.var(y, ddof=1))


def _pce_sobol(coefs: np.ndarray, alphas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First- and total-order indices, shape (D,), from orthonormal coefficients (M,)."""
    active = alphas > 0
    nonconst = active.any(axis=1)
    c2 = coefs**2
    variance = c2[nonconst].sum()
    only = active & (active.sum(axis=1, keepdims=True) == 1)
    s1 = (c2[:, None] * only).sum(axis=0) / variance
    st = (c2[:, None] * active).sum(axis=0) / variance
    return s1, st


def pce_fit(
    design: xr.Dataset,
    outputs: xr.Dataset,
    parameters: ParameterSpecs,
    *,
    order: int,
) -> xr.Dataset:
    """Fit a polynomial chaos expansion and return its Sobol' indices.

    The orthonormal total-degree basis ``chaospy.generate_expansion(order,
    joint, normed=True)`` (``M = C(order + D, D)`` terms) is fitted by ordinary
    least squares (``chaospy.fit_regression``). With orthonormal polynomials
    the output variance is ``sum_{alpha != 0} c_alpha**2`` and

    * ``S1_i`` = sum of ``c_alpha**2`` over terms depending on ``x_i`` only,
    * ``ST_i`` = sum of ``c_alpha**2`` over terms depending on ``x_i``,

    each divided by the variance (Sudret 2008). The leave-one-out error is
    computed in closed form from the hat-matrix leverages ``h_i``:
    ``eps_LOO = mean(((y_i - yhat_i) / (1 - h_i))**2) / var(y)``
    (Blatman & Sudret 2010).

    Parameters
    ----------
    design : xarray.Dataset
        Input samples (e.g. from :func:`pce_design`), ``N`` rows on ``sample``
        with one variable per parameter.
    outputs : xarray.Dataset
        Output variables of dims ``("sample",)`` with the same sample ids as
        ``design`` (any order); finite values.
    parameters : mapping of str to chaospy.Distribution or mapping
        The input distributions the design was drawn from.
    order : int
        Total polynomial degree (>= 1). ``N`` must exceed ``M``.

    Returns
    -------
    xarray.Dataset
        ``S1``, ``ST`` of shape (n_outputs, D) on (``output``, ``parameter``)
        and ``loo_error`` of shape (n_outputs,) on ``output``. Constant outputs
        give NaN and a :class:`RuntimeWarning`. Attributes ``method``,
        ``order``, ``n_samples``, ``n_terms``, ``seed`` (from the design, -1 if
        unknown).

    Raises
    ------
    ConfigError
        ``order`` < 1, too few samples for the number of terms, bad specs.
    InputError
        Missing parameter variables, mismatched sample ids, bad outputs.

    References
    ----------
    Sudret (2008), Reliability Engineering & System Safety 93, 964-979;
    Blatman & Sudret (2010), Probabilistic Engineering Mechanics 25, 183-197.
    """
    order = _check_int(order, "order", minimum=1)
    dists = _parse_parameters(parameters)
    names = list(dists)
    outputs = _as_dataset(outputs)
    missing = [n for n in names if n not in design.data_vars]
    if missing:
        raise InputError(
            f"design.{missing[0]}: parameter variable missing from the design; "
            f"variables present: {sorted(map(str, design.data_vars))}"
        )
    design, outputs = _align(design, outputs)
    n = design.sizes["sample"]
    m = n_pce_terms(order, len(names))
    if n <= m:
        raise ConfigError(
            f"n_samples: got {n}; a degree-{order} expansion in {len(names)} parameters has "
            f"{m} terms, so more than {m} samples are needed (2-3x is typical)"
        )
    x = np.vstack([design[nm].values.astype(float) for nm in names])  # (D, N)
    out_names, y = _output_matrix(outputs)
    expansion = _expansion(order, _joint(dists))
    alphas = _multi_indices(expansion, len(names))
    _, coefs, psi = chaospy.fit_regression(expansion, x, y, retall=2)
    coefs = np.asarray(coefs).reshape(m, -1)  # (M, n_outputs)
    psi = np.asarray(psi)  # (N, M)
    leverage = _leverages(psi)
    fitted = psi @ coefs

    s1_all, st_all, loo_all = [], [], []
    for i, oname in enumerate(out_names):
        if _is_constant(y[:, i]):
            _warn_constant(oname)
            s1, st, loo = np.full(len(names), np.nan), np.full(len(names), np.nan), np.nan
        else:
            s1, st = _pce_sobol(coefs[:, i], alphas)
            loo = _loo_error(y[:, i], fitted[:, i], leverage)
        s1_all.append(s1)
        st_all.append(st)
        loo_all.append(loo)

    ds = xr.Dataset(
        {
            "S1": (("output", "parameter"), np.stack(s1_all)),
            "ST": (("output", "parameter"), np.stack(st_all)),
            "loo_error": (("output",), np.asarray(loo_all, dtype=float)),
        },
        coords={"output": out_names, "parameter": names},
        attrs={
            "method": PCE_METHOD,
            "order": order,
            "n_samples": n,
            "n_terms": m,
            "seed": int(design.attrs.get("seed", -1)),
        },
    )
    return _index_attrs(ds)


def pce(
    model: Model,
    parameters: ParameterSpecs,
    *,
    order: int = 4,
    n_samples: int | None = None,
    seed: int,
    outputs: str | Sequence[str] | None = None,
    rule: str = "sobol",
) -> xr.Dataset:
    """Sobol' indices of a model from a polynomial chaos surrogate.

    Runs :func:`pce_design`, evaluates ``model`` once on it and passes the
    result to :func:`pce_fit`.

    Parameters
    ----------
    model : callable
        ``model(design) -> outputs`` on dimension ``sample`` (see :func:`sobol`).
    parameters : mapping of str to chaospy.Distribution or mapping
        Parameter name -> distribution or spec (see :func:`parse_distribution`).
    order : int, optional
        Total polynomial degree; the expansion has ``M = C(order + D, D)``
        terms.
    n_samples : int, optional
        Number of model runs ``N``; default ``3 * M``.
    seed : int
        Seed of the design.
    outputs : str or sequence of str, optional
        Output variables to analyse (default: all).
    rule : str, optional
        Sampling rule, see :func:`pce_design`.

    Returns
    -------
    xarray.Dataset
        See :func:`pce_fit`.

    References
    ----------
    Sudret (2008), Reliability Engineering & System Safety 93, 964-979;
    Blatman & Sudret (2010), Probabilistic Engineering Mechanics 25, 183-197.
    """
    order = _check_int(order, "order", minimum=1)
    dists = _parse_parameters(parameters)
    if n_samples is None:
        n_samples = _default_n_samples(order, len(dists))
    design = pce_design(dists, n_samples=n_samples, seed=seed, rule=rule)
    out = _select_outputs(_run_model(model, design), outputs)
    return pce_fit(design, out, dists, order=order)
