"""Sensitivity measures made for a yes/no outcome (tail strike or clear release).

The per-trajectory impact indicator ``1{min_clearance <= 0}`` is binary.
Sobol' indices of a 0/1 output are valid (they split the Bernoulli variance
``p (1 - p)``) but carry little ranking information when impacts are rare, and
SALib's ``analyze_rsa`` is not Monte Carlo filtering (it bins outputs by
quantiles and skips bins whose output is constant). This module provides:

* :func:`mc_filtering` -- Monte Carlo filtering (regional sensitivity analysis,
  Hornberger & Spear 1981; Saltelli et al. 2008, section 5.2): for each input,
  the two-sample Kolmogorov-Smirnov distance between its values in impacting
  and in clear samples, with the p-value of the KS test.
* :func:`pawn` -- PAWN indices (Pianosi & Wagener 2015, 2018), the KS distance
  between the unconditional output distribution and the output distribution
  conditioned on slices of one input, as implemented in SALib. Works for the
  indicator and for a continuous output such as ``min_clearance``.
* :func:`indicator_sobol` -- first- and total-order Sobol' indices of the
  indicator from a Saltelli design, by :func:`stochsep.sensitivity.sobol_analyze`.
* :func:`indicator_measures` -- the three combined over several designs into
  the Dataset stored as ``results/<study>/sensitivity/indicator.nc``.
* :func:`indicator_summary` -- a Markdown report computed from that Dataset.

Samples are :class:`xarray.Dataset` objects with dimension ``sample`` and one
variable per uncertain input (as written by the sampling stage). An indicator
or output is given as the name of a variable of the samples, a
:class:`xarray.DataArray` on ``sample`` (matched by ``sample`` id when both
carry the coordinate) or a 1-D array in sample order.

References
----------
.. [Hornberger1981] Hornberger, G. M., Spear, R. C. (1981). An approach to the
   preliminary analysis of environmental systems. Journal of Environmental
   Management 12(1), 7-18.
.. [Saltelli2008] Saltelli, A., Ratto, M., Andres, T., et al. (2008). Global
   Sensitivity Analysis: The Primer. Wiley. Chapter 5 (Monte Carlo filtering).
.. [Pianosi2015] Pianosi, F., Wagener, T. (2015). A simple and efficient method
   for global sensitivity analysis based on cumulative distribution functions.
   Environmental Modelling & Software 67, 1-11. doi:10.1016/j.envsoft.2015.01.004
.. [Pianosi2018] Pianosi, F., Wagener, T. (2018). Distribution-based
   sensitivity analysis from a generic input-output sample. Environmental
   Modelling & Software 108, 197-207. doi:10.1016/j.envsoft.2018.07.019
"""

from __future__ import annotations

import json
import math
import numbers
import warnings
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, TypeAlias

import numpy as np
import numpy.typing as npt
import scipy.stats
import xarray as xr
from SALib.analyze import pawn as _salib_pawn

from stochsep import sensitivity as _sensitivity
from stochsep.errors import ConfigError, InputError
from stochsep.sensitivity.checks import _design_parameter_names

__all__ = [
    "INDICATOR_VARIABLES",
    "IndicatorCase",
    "indicator_measures",
    "indicator_sobol",
    "indicator_summary",
    "mc_filtering",
    "pawn",
]

#: A binary indicator or an output: a variable name of the samples, a DataArray
#: on ``sample`` or a 1-D array in sample order.
SampleValues: TypeAlias = "str | xr.DataArray | npt.ArrayLike"

#: Variables of :func:`indicator_measures` on (``design``, ``parameter``) that
#: form the public layout of ``indicator.nc``.
INDICATOR_VARIABLES: tuple[str, ...] = (
    "ks_statistic",
    "ks_pvalue",
    "pawn_median",
    "S1_indicator",
    "ST_indicator",
)

MC_FILTERING_METHOD = "Monte Carlo filtering (two-sample Kolmogorov-Smirnov, scipy.stats.ks_2samp)"
PAWN_METHOD = "PAWN (Pianosi & Wagener 2015, SALib)"

#: SALib PAWN statistics -> variable names of :func:`pawn`.
_PAWN_KEYS: dict[str, str] = {
    "minimum": "pawn_minimum",
    "mean": "pawn_mean",
    "median": "pawn_median",
    "maximum": "pawn_maximum",
    "CV": "pawn_cv",
    "stdev": "pawn_stdev",
}

_LONG_NAMES: dict[str, str] = {
    "ks_statistic": "Kolmogorov-Smirnov distance between the input in impacting and in clear samples",
    "ks_pvalue": "p-value of the two-sample Kolmogorov-Smirnov test (impacting vs clear)",
    "n_impacts": "number of impacting samples (indicator true)",
    "n_clear": "number of clear samples (indicator false)",
    "pawn_minimum": "PAWN index, minimum KS distance over the conditioning slices",
    "pawn_mean": "PAWN index, mean KS distance over the conditioning slices",
    "pawn_median": "PAWN index, median KS distance over the conditioning slices",
    "pawn_maximum": "PAWN index, maximum KS distance over the conditioning slices",
    "pawn_cv": "coefficient of variation of the KS distance over the conditioning slices",
    "pawn_stdev": "standard deviation of the KS distance over the conditioning slices",
    "S1_indicator": "first-order Sobol' index of the impact indicator",
    "S1_indicator_conf": "half-width of the bootstrap confidence interval of S1_indicator",
    "ST_indicator": "total-order Sobol' index of the impact indicator",
    "ST_indicator_conf": "half-width of the bootstrap confidence interval of ST_indicator",
}

# Independent stream for the seed handed to SALib's PAWN (see _salib_seed).
_PAWN_STREAM = 0x9A3B


# --------------------------------------------------------------------------- #
# Argument checks and alignment
# --------------------------------------------------------------------------- #
def _n_samples(samples: Any) -> int:
    if not isinstance(samples, xr.Dataset):
        raise InputError(f"samples: got {type(samples).__name__}; must be an xarray.Dataset")
    if "sample" not in samples.dims:
        raise InputError(
            f"samples: has no 'sample' dimension (dims {dict(samples.sizes)}); "
            "one row per trajectory on dimension 'sample' is required"
        )
    if "sample" in samples.indexes and samples.indexes["sample"].has_duplicates:
        idx = samples.indexes["sample"]
        raise InputError(f"samples.sample: duplicate sample id {idx[idx.duplicated()][0]!r}")
    return int(samples.sizes["sample"])


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ConfigError(f"seed: got {seed!r}; must be an integer >= 0")
    return int(seed)


def _listed_parameters(samples: xr.Dataset) -> list[str] | None:
    raw = samples.attrs.get("parameters")
    if raw is None:
        return None
    return [str(n) for n in (json.loads(raw) if isinstance(raw, str) else raw)]


def _parameter_names(
    samples: xr.Dataset, parameters: Sequence[str] | None, exclude: Sequence[str]
) -> list[str]:
    """Names of the inputs to analyse (given, ``attrs['parameters']`` or all variables)."""
    available = sorted(map(str, samples.data_vars))
    if parameters is None:
        listed = _listed_parameters(samples)
        names = listed if listed is not None else [str(v) for v in samples.data_vars]
        names = [n for n in names if n not in exclude]
    else:
        if isinstance(parameters, str):
            raise ConfigError(
                f"parameters: got the string {parameters!r}; must be a sequence of names "
                f"(e.g. [{parameters!r}])"
            )
        names = [str(n) for n in parameters]
    if not names:
        raise ConfigError(
            f"parameters: got {parameters!r}; no input to analyse (variables: {available})"
        )
    dup = [n for i, n in enumerate(names) if n in names[:i]]
    if dup:
        raise ConfigError(f"parameters: {dup[0]!r} is listed twice; names must be unique")
    missing = [n for n in names if n not in samples.data_vars]
    if missing:
        raise InputError(
            f"parameters: {missing[0]!r} is not a variable of the samples; "
            f"variables present: {available}"
        )
    return names


def _column(samples: xr.Dataset, name: str) -> np.ndarray:
    """Finite float values, shape (N,), of input variable ``name``."""
    da = samples[name]
    if da.dims != ("sample",):
        raise InputError(f"samples.{name}: has dims {da.dims}; must be exactly ('sample',)")
    if not np.issubdtype(da.dtype, np.number) or np.issubdtype(da.dtype, np.complexfloating):
        raise InputError(f"samples.{name}: has dtype {da.dtype}; must be real numeric")
    values = np.asarray(da.values, dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise InputError(
            f"samples.{name}: non-finite value {float(values[bad[0]])!r} at sample index {bad[0]}; "
            "inputs must be finite"
        )
    return values


def _values(samples: xr.Dataset, values: Any, field: str) -> tuple[str, np.ndarray]:
    """Return a label and the values, shape (N,), of an indicator/output in sample order."""
    n = _n_samples(samples)
    if isinstance(values, str):
        if values not in samples.data_vars:
            raise InputError(
                f"{field}: {values!r} is not a variable of the samples; "
                f"variables present: {sorted(map(str, samples.data_vars))}"
            )
        da = samples[values]
        if da.dims != ("sample",):
            raise InputError(f"{field} ({values!r}): has dims {da.dims}; must be ('sample',)")
        return values, np.asarray(da.values)
    label = field
    if isinstance(values, xr.DataArray):
        label = str(values.name) if values.name is not None else field
        if values.ndim != 1:
            raise InputError(f"{field}: has dims {values.dims}; must be 1-D over 'sample'")
        if "sample" in values.coords and "sample" in samples.coords:
            ids, want = values["sample"].values, samples["sample"].values
            if ids.shape != want.shape or set(ids.tolist()) != set(want.tolist()):
                raise InputError(
                    f"{field}.sample: {ids.size} sample ids do not match the {want.size} "
                    "sample ids of the samples; one value per sample is required"
                )
            return label, np.asarray(values.sel(sample=want).values)
        arr = np.asarray(values.values)
    else:
        arr = np.asarray(values)
    if arr.ndim != 1 or arr.shape[0] != n:
        raise InputError(
            f"{field}: got shape {arr.shape}; must be 1-D with one value per sample ({n},)"
        )
    return label, arr


def _binary(values: np.ndarray, field: str) -> np.ndarray:
    """Boolean mask, shape (N,), of a 0/1 or boolean indicator."""
    if values.dtype == bool:
        return values
    if not np.issubdtype(values.dtype, np.number) or np.issubdtype(
        values.dtype, np.complexfloating
    ):
        raise InputError(f"{field}: has dtype {values.dtype}; must be boolean or 0/1")
    v = np.asarray(values, dtype=float)
    bad = np.flatnonzero(~((v == 0.0) | (v == 1.0)))
    if bad.size:
        raise InputError(
            f"{field}: value {float(v[bad[0]])!r} at sample index {bad[0]} is not binary; "
            "the indicator must be boolean or 0/1 (threshold a continuous output first)"
        )
    return v == 1.0


def _finite(values: np.ndarray, field: str) -> np.ndarray:
    if values.dtype != bool and (
        not np.issubdtype(values.dtype, np.number)
        or np.issubdtype(values.dtype, np.complexfloating)
    ):
        raise InputError(f"{field}: has dtype {values.dtype}; must be real numeric")
    v = np.asarray(values, dtype=float)
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        raise InputError(
            f"{field}: non-finite value {float(v[bad[0]])!r} at sample index {bad[0]}; must be finite"
        )
    return v


def _attach_attrs(ds: xr.Dataset) -> xr.Dataset:
    for name, da in ds.data_vars.items():
        if str(name) in _LONG_NAMES:
            da.attrs.update(long_name=_LONG_NAMES[str(name)], units="1")
    ds["parameter"].attrs.update(long_name="uncertain input parameter")
    if "design" in ds.coords:
        ds["design"].attrs.update(long_name="design (sampling plan or configuration)")
    return ds


# --------------------------------------------------------------------------- #
# Monte Carlo filtering
# --------------------------------------------------------------------------- #
def mc_filtering(
    samples: xr.Dataset,
    indicator: SampleValues,
    parameters: Sequence[str] | None = None,
) -> xr.Dataset:
    """Monte Carlo filtering of the inputs by a binary outcome.

    Samples are split into impacting (``indicator`` true, ``n_impacts`` rows)
    and clear (``n_clear`` rows). For each input ``x_i`` the two-sample
    Kolmogorov-Smirnov statistic

    ``D_i = sup_t |F_n(x_i | impact)(t) - F_n(x_i | clear)(t)|``

    (``scipy.stats.ks_2samp``, two-sided, ``method="auto"``) measures how far
    the input's distribution differs between the two classes; an input with no
    influence on the outcome has the same distribution in both and ``D_i -> 0``.
    The p-value is that of the KS test of equal distributions.

    Parameters
    ----------
    samples : xarray.Dataset
        ``N`` input samples on dimension ``sample``, one variable per input
        (finite real values, any units).
    indicator : str, xarray.DataArray or array_like
        Impact indicator, boolean or 0/1, shape (N,): the name of a variable of
        ``samples``, a DataArray on ``sample`` (matched by sample id when both
        carry a ``sample`` coordinate) or an array in sample order.
    parameters : sequence of str, optional
        Inputs to analyse. Default: ``samples.attrs['parameters']`` (JSON list)
        if present, else every data variable except the indicator.

    Returns
    -------
    xarray.Dataset
        ``ks_statistic`` and ``ks_pvalue`` of shape (D,) on ``parameter``
        (both dimensionless, in [0, 1]); scalar integer variables
        ``n_impacts`` and ``n_clear``. Attributes ``method``, ``indicator``
        (its name or ``"indicator"``), ``n_samples``.

    Raises
    ------
    InputError
        If the indicator is not binary, has the wrong length or sample ids, one
        class is empty (the message gives both counts), a parameter is not a
        variable of ``samples``, or an input is not finite.
    ConfigError
        If ``parameters`` is empty, a bare string or lists a name twice.

    References
    ----------
    Hornberger & Spear (1981); Saltelli et al. (2008), Global Sensitivity
    Analysis: The Primer, section 5.2.
    """
    label, raw = _values(samples, indicator, "indicator")
    impact = _binary(raw, f"indicator ({label!r})" if label != "indicator" else "indicator")
    names = _parameter_names(
        samples, parameters, exclude=[indicator] if isinstance(indicator, str) else []
    )
    n_imp = int(impact.sum())
    n_clear = int(impact.size - n_imp)
    if n_imp == 0 or n_clear == 0:
        raise InputError(
            f"indicator ({label!r}): {n_imp} impacting and {n_clear} clear samples; "
            "Monte Carlo filtering needs at least one sample in each class"
        )
    stat = np.empty(len(names))
    pval = np.empty(len(names))
    for j, name in enumerate(names):
        x = _column(samples, name)
        res = scipy.stats.ks_2samp(x[impact], x[~impact])
        stat[j], pval[j] = float(res.statistic), float(res.pvalue)
    ds = xr.Dataset(
        {
            "ks_statistic": ("parameter", stat),
            "ks_pvalue": ("parameter", pval),
            "n_impacts": ((), n_imp),
            "n_clear": ((), n_clear),
        },
        coords={"parameter": names},
        attrs={"method": MC_FILTERING_METHOD, "indicator": label, "n_samples": int(impact.size)},
    )
    return _attach_attrs(ds)


# --------------------------------------------------------------------------- #
# PAWN
# --------------------------------------------------------------------------- #
def _salib_seed(seed: int) -> int:
    """A seed in [1, 2**32 - 1] derived from ``seed`` (SALib ignores ``seed=0``)."""
    state = np.random.SeedSequence([seed, _PAWN_STREAM]).generate_state(1, np.uint32)
    return int(state[0]) % (2**32 - 1) + 1


def pawn(
    samples: xr.Dataset,
    output: SampleValues,
    parameters: Sequence[str] | None = None,
    *,
    S: int = 10,
    seed: int = 0,
) -> xr.Dataset:
    """PAWN sensitivity indices of an output, binary or continuous.

    For each input ``x_i`` the sample is cut at the empirical quantiles of
    ``x_i`` into ``S`` slices of about ``N / S`` rows; in each slice the KS
    distance between the conditional and the unconditional empirical CDF of
    the output is computed, and the statistics of these ``S`` distances are
    reported (SALib ``SALib.analyze.pawn.analyze``; Pianosi & Wagener 2018).
    For a 0/1 indicator the KS distance of slice ``s`` is simply
    ``|p_s - p|``, the difference between the impact fraction in the slice and
    overall.

    Parameters
    ----------
    samples : xarray.Dataset
        ``N`` input samples on dimension ``sample``, one variable per input.
        Any sampling plan whose rows are independent draws (Monte Carlo, Latin
        hypercube, Sobol' points) is valid.
    output : str, xarray.DataArray or array_like
        Output, shape (N,), finite: a variable name of ``samples``, a DataArray
        on ``sample`` or an array in sample order (e.g. the impact indicator,
        or ``min_clearance`` in m).
    parameters : sequence of str, optional
        Inputs to analyse (default as in :func:`mc_filtering`).
    S : int, optional
        Number of conditioning slices, ``2 <= S <= N``.
    seed : int, optional
        Non-negative seed. SALib 1.6's PAWN draws no random numbers; a non-zero
        seed derived from ``seed`` is still passed for versions that do, and the
        global NumPy random state is restored afterwards.

    Returns
    -------
    xarray.Dataset
        ``pawn_minimum``, ``pawn_mean``, ``pawn_median``, ``pawn_maximum``,
        ``pawn_cv``, ``pawn_stdev`` of shape (D,) on ``parameter``
        (dimensionless; the median is the usual PAWN index). A constant output
        gives NaN and a :class:`RuntimeWarning`. Attributes ``method``,
        ``output``, ``S``, ``seed``, ``n_samples``.

    Raises
    ------
    InputError
        Wrong length or non-finite output, unknown parameter, bad input values.
    ConfigError
        ``S`` not an integer in [2, N], bad ``seed`` or ``parameters``.

    References
    ----------
    Pianosi & Wagener (2015), Environ. Model. Softw. 67, 1-11;
    Pianosi & Wagener (2018), Environ. Model. Softw. 108, 197-207.
    """
    seed = _check_seed(seed)
    label, raw = _values(samples, output, "output")
    y = _finite(raw, f"output ({label!r})" if label != "output" else "output")
    n = y.size
    if isinstance(S, bool) or not isinstance(S, numbers.Integral) or not 2 <= S <= n:
        raise ConfigError(f"S: got {S!r}; must be an integer in [2, {n}] (N = {n} samples)")
    names = _parameter_names(
        samples, parameters, exclude=[output] if isinstance(output, str) else []
    )
    x = np.column_stack([_column(samples, nm) for nm in names])
    if float(np.ptp(y)) == 0.0:
        warnings.warn(
            f"output {label!r} is constant over the samples; its PAWN indices are NaN",
            RuntimeWarning,
            stacklevel=2,
        )
        res = {key: np.full(len(names), np.nan) for key in _PAWN_KEYS}
    else:
        problem = {"num_vars": len(names), "names": names, "bounds": [[0.0, 1.0]] * len(names)}
        # SALib reseeds the legacy global RNG when given a seed; put it back.
        state = np.random.get_state()  # noqa: NPY002
        try:
            with np.errstate(invalid="ignore", divide="ignore"):
                si = _salib_pawn.analyze(
                    problem, x, y, S=int(S), print_to_console=False, seed=_salib_seed(seed)
                )
        finally:
            np.random.set_state(state)  # noqa: NPY002
        res = {key: np.asarray(si[key], dtype=float) for key in _PAWN_KEYS}
    ds = xr.Dataset(
        {var: ("parameter", res[key]) for key, var in _PAWN_KEYS.items()},
        coords={"parameter": names},
        attrs={"method": PAWN_METHOD, "output": label, "S": int(S), "seed": seed, "n_samples": n},
    )
    return _attach_attrs(ds)


# --------------------------------------------------------------------------- #
# Sobol' indices of the indicator
# --------------------------------------------------------------------------- #
def indicator_sobol(
    design: xr.Dataset,
    indicator: SampleValues,
    *,
    seed: int = 0,
    n_resamples: int = 1000,
    conf_level: float = 0.95,
) -> xr.Dataset:
    """First- and total-order Sobol' indices of a 0/1 impact indicator.

    The indicator evaluated on a Saltelli design is passed to
    :func:`stochsep.sensitivity.sobol_analyze` (Saltelli 2010 first order,
    Jansen total order, bootstrap intervals). The indices split the Bernoulli
    variance ``p (1 - p)`` of the indicator; when impacts are rare they rest on
    few non-zero rows, so read them with the ``*_conf`` half-widths and
    alongside :func:`mc_filtering` / :func:`pawn` and the Sobol' indices of the
    continuous clearance.

    Parameters
    ----------
    design : xarray.Dataset
        Output of :func:`stochsep.sensitivity.sobol_design`, ``n_base * (D + 2)``
        rows on ``sample`` (no second order needed).
    indicator : str, xarray.DataArray or array_like
        Indicator on the design rows, boolean or 0/1: a variable name of
        ``design``, a DataArray on ``sample`` (matched by sample id) or an
        array in the design's row order.
    seed, n_resamples, conf_level : optional
        Bootstrap settings, see :func:`stochsep.sensitivity.sobol_analyze`.

    Returns
    -------
    xarray.Dataset
        ``S1_indicator``, ``S1_indicator_conf``, ``ST_indicator``,
        ``ST_indicator_conf`` of shape (D,) on ``parameter`` (dimensionless;
        ``*_conf`` are half-widths at ``conf_level``); scalar ``n_impacts``
        and ``n_clear`` over the design rows. A constant indicator gives NaN
        indices and a :class:`RuntimeWarning`. Attributes as
        :func:`~stochsep.sensitivity.sobol_analyze` plus ``indicator``.

    Raises
    ------
    InputError
        Non-binary indicator, wrong length or sample ids, a design that is not
        a Saltelli design in row order.
    ConfigError
        Bad ``seed``, ``n_resamples`` or ``conf_level``.

    References
    ----------
    Saltelli et al. (2010), Computer Physics Communications 181, 259-270.
    """
    label, raw = _values(design, indicator, "indicator")
    impact = _binary(raw, f"indicator ({label!r})" if label != "indicator" else "indicator")
    if "sample" not in design.coords:
        raise InputError(
            "design: has no 'sample' coordinate; pass the Dataset from sobol_design intact"
        )
    exclude = indicator if isinstance(indicator, str) else None
    names = [n for n in _design_parameter_names(design) if n != exclude]
    outputs = xr.Dataset(
        {"indicator": ("sample", impact.astype(float))},
        coords={"sample": design["sample"].values},
    )
    res = _sensitivity.sobol_analyze(
        design[names], outputs, seed=seed, n_resamples=n_resamples, conf_level=conf_level
    ).sel(output="indicator", drop=True)
    n_imp = int(impact.sum())
    ds = xr.Dataset(
        {
            "S1_indicator": res["S1"],
            "S1_indicator_conf": res["S1_conf"],
            "ST_indicator": res["ST"],
            "ST_indicator_conf": res["ST_conf"],
            "n_impacts": ((), n_imp),
            "n_clear": ((), int(impact.size - n_imp)),
        },
        attrs={**res.attrs, "indicator": label},
    )
    for da in ds.data_vars.values():
        da.attrs.clear()
    return _attach_attrs(ds)


# --------------------------------------------------------------------------- #
# Combined measures over designs
# --------------------------------------------------------------------------- #
class IndicatorCase(NamedTuple):
    """Inputs of :func:`indicator_measures` for one design.

    A plain tuple ``(samples, indicator)`` or ``(samples, indicator, sobol)``
    is accepted in its place.

    Attributes
    ----------
    samples : xarray.Dataset
        Independent input samples on ``sample`` (for KS and PAWN).
    indicator : str, xarray.DataArray or array_like
        Impact indicator on ``samples`` (boolean or 0/1), see :func:`mc_filtering`.
    sobol : tuple of (xarray.Dataset, indicator), optional
        A Saltelli design from :func:`stochsep.sensitivity.sobol_design` and the
        indicator on its rows, for :func:`indicator_sobol`. Without it the
        Sobol' variables of this design are NaN.
    """

    samples: xr.Dataset
    indicator: Any
    sobol: tuple[xr.Dataset, Any] | None = None


def _as_case(name: str, value: Any) -> IndicatorCase:
    if isinstance(value, IndicatorCase):
        return value
    if not isinstance(value, tuple) or len(value) not in (2, 3):
        raise InputError(
            f"cases[{name!r}]: got {type(value).__name__}; must be an IndicatorCase or a "
            "tuple (samples, indicator[, (sobol_design, sobol_indicator)])"
        )
    case = IndicatorCase(*value)
    if case.sobol is not None and (not isinstance(case.sobol, tuple) or len(case.sobol) != 2):
        raise InputError(
            f"cases[{name!r}].sobol: must be a tuple (sobol_design, indicator_on_design)"
        )
    return case


def indicator_measures(
    cases: Mapping[str, IndicatorCase | tuple[Any, ...]],
    parameters: Sequence[str] | None = None,
    *,
    S: int = 10,
    seed: int = 0,
    n_resamples: int = 1000,
    conf_level: float = 0.95,
) -> xr.Dataset:
    """Monte Carlo filtering, PAWN and indicator Sobol' indices for several designs.

    For each design, :func:`mc_filtering` and :func:`pawn` (of the indicator)
    run on its samples and, if a Saltelli design is given, :func:`indicator_sobol`
    on it. A design whose indicator has an empty class (no impact, or no clear
    release) cannot be filtered: its measures are NaN, its counts are kept and a
    :class:`RuntimeWarning` names it.

    Parameters
    ----------
    cases : mapping of str to IndicatorCase or tuple
        Design name -> ``IndicatorCase(samples, indicator, sobol=None)`` or the
        equivalent tuple ``(samples, indicator)`` /
        ``(samples, indicator, (sobol_design, sobol_indicator))``. Order is kept.
    parameters : sequence of str, optional
        Inputs to analyse, which every design must provide (and its Saltelli
        design, if given). Default: the inputs of the first design (see
        :func:`mc_filtering`).
    S, seed : optional
        PAWN slices and seed, see :func:`pawn`; ``seed`` also seeds the Sobol'
        bootstrap.
    n_resamples, conf_level : optional
        Sobol' bootstrap settings, see :func:`indicator_sobol`.

    Returns
    -------
    xarray.Dataset
        The layout of ``results/<study>/sensitivity/indicator.nc``: on dims
        (``design``, ``parameter``) the variables ``ks_statistic``,
        ``ks_pvalue``, ``pawn_median``, ``S1_indicator``, ``ST_indicator``
        (:data:`INDICATOR_VARIABLES`), plus ``S1_indicator_conf`` and
        ``ST_indicator_conf``; on ``design`` the integer counts ``n_impacts``,
        ``n_clear`` of the filtering samples and ``n_sobol_rows`` (0 without a
        Saltelli design). All indices are dimensionless. Attributes
        ``pawn_S``, ``seed``, ``n_resamples``, ``conf_level``.

    Raises
    ------
    InputError, ConfigError
        As the three functions; an empty ``cases``; a design lacking a parameter.
    """
    if not isinstance(cases, Mapping) or len(cases) == 0:
        raise InputError(
            f"cases: got {cases!r}; must be a non-empty mapping of design name -> "
            "IndicatorCase(samples, indicator, sobol=None)"
        )
    resolved = {str(k): _as_case(str(k), v) for k, v in cases.items()}
    first = next(iter(resolved.values()))
    if parameters is None:
        names = _parameter_names(
            first.samples,
            None,
            exclude=[first.indicator] if isinstance(first.indicator, str) else [],
        )
    else:
        names = list(parameters)
    d = len(names)
    shape = (len(resolved), d)
    per: dict[str, np.ndarray] = {
        k: np.full(shape, np.nan)
        for k in (*INDICATOR_VARIABLES, "S1_indicator_conf", "ST_indicator_conf")
    }
    counts = {k: np.zeros(len(resolved), dtype=np.int64) for k in ("n_impacts", "n_clear")}
    n_sobol = np.zeros(len(resolved), dtype=np.int64)
    for i, (dname, case) in enumerate(resolved.items()):
        _label, raw = _values(case.samples, case.indicator, f"cases[{dname!r}].indicator")
        impact = _binary(raw, f"cases[{dname!r}].indicator")
        counts["n_impacts"][i] = int(impact.sum())
        counts["n_clear"][i] = int(impact.size - impact.sum())
        if counts["n_impacts"][i] == 0 or counts["n_clear"][i] == 0:
            warnings.warn(
                f"design {dname!r}: {counts['n_impacts'][i]} impacting and "
                f"{counts['n_clear'][i]} clear samples; its indicator measures are NaN",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        mcf = mc_filtering(case.samples, impact, names)
        per["ks_statistic"][i] = mcf["ks_statistic"].values
        per["ks_pvalue"][i] = mcf["ks_pvalue"].values
        per["pawn_median"][i] = pawn(case.samples, impact, names, S=S, seed=seed)[
            "pawn_median"
        ].values
        if case.sobol is not None:
            sdesign, sind = case.sobol
            sob = indicator_sobol(
                sdesign, sind, seed=seed, n_resamples=n_resamples, conf_level=conf_level
            )
            missing = [n for n in names if n not in sob["parameter"].values]
            if missing:
                raise InputError(
                    f"cases[{dname!r}].sobol: parameter {missing[0]!r} is not in the Saltelli "
                    f"design (parameters: {sob['parameter'].values.tolist()})"
                )
            sob = sob.sel(parameter=names)
            for k in ("S1_indicator", "S1_indicator_conf", "ST_indicator", "ST_indicator_conf"):
                per[k][i] = sob[k].values
            n_sobol[i] = int(sob["n_impacts"]) + int(sob["n_clear"])
    dims = ("design", "parameter")
    ds = xr.Dataset(
        {
            **{k: (dims, v) for k, v in per.items()},
            **{k: ("design", v) for k, v in counts.items()},
            "n_sobol_rows": ("design", n_sobol),
        },
        coords={"design": list(resolved), "parameter": names},
        attrs={
            "pawn_S": int(S),
            "seed": int(seed),
            "n_resamples": int(n_resamples),
            "conf_level": float(conf_level),
            "mc_filtering_method": MC_FILTERING_METHOD,
            "pawn_method": PAWN_METHOD,
            "sobol_method": _sensitivity.SOBOL_METHOD,
        },
    )
    ds["n_sobol_rows"].attrs.update(long_name="rows of the Saltelli design (0: none)", units="1")
    return _attach_attrs(ds)


# --------------------------------------------------------------------------- #
# Report
# --------------------------------------------------------------------------- #
def _fmt(value: float, spec: str = ".3f") -> str:
    return "n/a" if not math.isfinite(value) else format(value, spec)


def indicator_summary(ds: xr.Dataset, *, alpha: float = 0.01, ks_threshold: float = 0.1) -> str:
    """Markdown summary of :func:`indicator_measures`: which inputs separate the outcomes.

    An input *separates impacts from clear releases* in a design when its KS
    test rejects equal distributions at level ``alpha`` (``ks_pvalue < alpha``)
    and the distance is material (``ks_statistic >= ks_threshold``). Such
    inputs are listed per design ranked by ``ks_statistic`` (ties by name), with
    their PAWN median and indicator Sobol' indices; the others are listed as
    not separating. Every statement is computed from ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`indicator_measures` (or the same layout read from
        ``indicator.nc``).
    alpha : float, optional
        Significance level of the KS test, in (0, 1).
    ks_threshold : float, optional
        Smallest KS distance counted as material, in [0, 1].

    Returns
    -------
    str
        Markdown: one section per design.

    Raises
    ------
    ConfigError
        ``alpha`` or ``ks_threshold`` out of range.
    InputError
        ``ds`` lacks a variable of :data:`INDICATOR_VARIABLES` or a dimension.
    """
    for field, value, lo_open in (("alpha", alpha, True), ("ks_threshold", ks_threshold, False)):
        ok = not isinstance(value, bool) and isinstance(value, numbers.Real)
        ok = ok and (0.0 < value < 1.0 if lo_open else 0.0 <= value <= 1.0)
        if not ok:
            allowed = "in (0, 1)" if lo_open else "in [0, 1]"
            raise ConfigError(f"{field}: got {value!r}; must be a number {allowed}")
    missing = [v for v in INDICATOR_VARIABLES if v not in ds.data_vars]
    if missing or "design" not in ds.dims or "parameter" not in ds.dims:
        raise InputError(
            f"ds: missing {missing or 'dims design/parameter'}; must have the layout of "
            "indicator_measures (dims design, parameter)"
        )
    lines = [
        "## Which inputs separate impacts from clear releases",
        "",
        f"An input separates the outcomes when its two-sample Kolmogorov-Smirnov test "
        f"rejects equal distributions in impacting and clear samples at the "
        f"{alpha:g} level and the KS distance is at least {ks_threshold:g}.",
    ]
    params = [str(p) for p in ds["parameter"].values]
    for design in ds["design"].values:
        sub = ds.sel(design=design)
        lines += ["", f"### Design `{design}`", ""]
        if "n_impacts" in sub and "n_clear" in sub:
            lines.append(
                f"{int(sub['n_impacts'])} impacting and {int(sub['n_clear'])} clear samples."
            )
            lines.append("")
        stat = sub["ks_statistic"].values.astype(float)
        pval = sub["ks_pvalue"].values.astype(float)
        if not np.isfinite(stat).any():
            lines.append("No KS statistic is available (one class is empty); nothing is ranked.")
            continue
        # the inputs this design varies (a file of several designs holds their union: NaN
        # where a design does not vary an input, since both classes are non-empty here)
        varied = [j for j in range(len(params)) if math.isfinite(stat[j])]
        sep = [j for j in varied if pval[j] < alpha and stat[j] >= ks_threshold]
        sep.sort(key=lambda j: (-stat[j], params[j]))
        rest = sorted((j for j in varied if j not in sep), key=lambda j: (-stat[j], params[j]))
        if sep:
            names = ", ".join(f"`{params[j]}`" for j in sep)
            lines += [
                f"{len(sep)} of {len(varied)} inputs separate the outcomes, "
                f"strongest first: {names}.",
                "",
                "| rank | input | KS distance | KS p-value | PAWN median | S1 | ST |",
                "|---:|---|---:|---:|---:|---:|---:|",
            ]
            for rank, j in enumerate(sep, start=1):
                lines.append(
                    f"| {rank} | `{params[j]}` | {_fmt(stat[j])} | {_fmt(pval[j], '.2g')} | "
                    f"{_fmt(float(sub['pawn_median'].values[j]))} | "
                    f"{_fmt(float(sub['S1_indicator'].values[j]))} | "
                    f"{_fmt(float(sub['ST_indicator'].values[j]))} |"
                )
        else:
            lines.append(f"None of the {len(varied)} inputs separates the outcomes.")
        if rest:
            desc = ", ".join(
                f"`{params[j]}` (KS {_fmt(stat[j])}, p {_fmt(pval[j], '.2g')})" for j in rest
            )
            lines += ["", f"Not separating: {desc}."]
    return "\n".join(lines) + "\n"
