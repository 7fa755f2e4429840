"""Sobol' indices by Monte Carlo: Saltelli's cross-sampling design, SALib's estimators.

Saltelli (2010) first order, Jansen total order, Saltelli (2002) second order, with
bootstrap confidence intervals.
"""

from __future__ import annotations

import json
import numbers
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr
from SALib.analyze import sobol as _salib_analyze
from SALib.sample import sobol as _salib_sample

from stochsep.errors import ConfigError, InputError
from stochsep.sensitivity.checks import (
    Model,
    _align,
    _as_dataset,
    _bootstrap_seed,
    _check_int,
    _check_power_of_two,
    _check_seed,
    _design_parameter_names,
    _index_attrs,
    _is_constant,
    _output_matrix,
    _run_model,
    _select_outputs,
    _warn_constant,
)
from stochsep.sensitivity.distributions import (
    ParameterSpecs,
    _inverse_cdf,
    _parse_parameters,
    parameter_attrs,
)

SOBOL_METHOD = "sobol (Saltelli 2010 / Jansen, SALib)"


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
        {name: ("sample", values[name], parameter_attrs(name)) for name in names},
        coords={
            "sample": ("sample", np.arange(n_rows, dtype=np.int64), {"long_name": "design row"})
        },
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


def _check_analysis_args(seed: Any, n_resamples: Any, conf_level: Any) -> tuple[int, int, float]:
    """The checked seed, number of bootstrap resamples and confidence level."""
    seed = _check_seed(seed)
    n_resamples = _check_int(n_resamples, "n_resamples", minimum=2)
    if isinstance(conf_level, bool) or not isinstance(conf_level, numbers.Real):
        raise ConfigError(f"conf_level: got {conf_level!r}; must be a number in (0, 1)")
    if not 0.0 < float(conf_level) < 1.0:
        raise ConfigError(f"conf_level: got {conf_level!r}; must be in (0, 1)")
    return seed, n_resamples, float(conf_level)


def _sobol_layout(design: xr.Dataset) -> tuple[list[str], int, bool]:
    """Parameter names, ``n_base`` and ``second_order`` of a :func:`sobol_design` Dataset."""
    if design.attrs.get("design") != "sobol":
        raise InputError(
            f"design: attrs['design'] is {design.attrs.get('design')!r}; must be 'sobol' "
            "(a Dataset from sobol_design)"
        )
    names = _design_parameter_names(design)
    try:
        n_base = int(design.attrs["n_base"])
        second = bool(int(design.attrs["second_order"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(
            f"design: attrs n_base={design.attrs.get('n_base')!r}, "
            f"second_order={design.attrs.get('second_order')!r}; both must be integers "
            "as written by sobol_design"
        ) from exc
    return names, n_base, second


def _check_saltelli_rows(
    design: xr.Dataset, names: Sequence[str], n_base: int, second: bool, n_rows: int
) -> None:
    """InputError unless the aligned design has sample ids 0..n_rows-1 in Saltelli order."""
    if design.sizes["sample"] != n_rows or not np.array_equal(
        design["sample"].values, np.arange(n_rows)
    ):
        raise InputError(
            f"design.sample: got {design.sizes['sample']} samples; a Sobol' design with "
            f"n_base={n_base}, D={len(names)}, second_order={int(second)} needs sample ids "
            f"0..{n_rows - 1}"
        )
    _check_saltelli_structure(np.column_stack([design[n].values for n in names]), second)


def _index_keys(second: bool) -> list[str]:
    return ["S1", "S1_conf", "ST", "ST_conf"] + (["S2", "S2_conf"] if second else [])


def _output_indices(
    col: np.ndarray,
    oname: str,
    names: Sequence[str],
    second: bool,
    n_resamples: int,
    conf: float,
    seed: int,
) -> dict[str, np.ndarray]:
    """The indices of one output column; NaN (and a warning) for a constant output."""
    if _is_constant(col):
        _warn_constant(oname)
        d = len(names)
        return {
            k: np.full((d, d) if k.startswith("S2") else d, np.nan) for k in _index_keys(second)
        }
    return _salib_indices(
        col, names, second_order=second, n_resamples=n_resamples, conf_level=conf, seed=seed
    )


def _sobol_dataset(
    results: Mapping[str, Mapping[str, np.ndarray]],
    names: Sequence[str],
    second: bool,
    attrs: dict[str, Any],
) -> xr.Dataset:
    """Stack each output's indices into the Dataset :func:`sobol_analyze` returns."""
    data_vars: dict[str, Any] = {}
    for k in _index_keys(second):
        dims = (
            ("output", "parameter", "parameter_2")
            if k.startswith("S2")
            else ("output", "parameter")
        )
        data_vars[k] = (dims, np.stack([idx[k] for idx in results.values()]))
    coords: dict[str, Any] = {"output": list(results), "parameter": list(names)}
    if second:
        coords["parameter_2"] = list(names)
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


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
    seed, n_resamples, conf = _check_analysis_args(seed, n_resamples, conf_level)
    outputs = _as_dataset(outputs)
    names, n_base, second = _sobol_layout(design)
    n_rows = n_base * ((2 * len(names) + 2) if second else (len(names) + 2))
    design, outputs = _align(design, outputs)
    _check_saltelli_rows(design, names, n_base, second, n_rows)
    out_names, y = _output_matrix(outputs)
    results = {
        oname: _output_indices(y[:, i], oname, names, second, n_resamples, conf, seed)
        for i, oname in enumerate(out_names)
    }
    attrs = {
        "method": SOBOL_METHOD,
        "n_base": n_base,
        "seed": seed,
        "n_resamples": n_resamples,
        "conf_level": conf,
        "n_model_runs": n_rows,
    }
    return _index_attrs(_sobol_dataset(results, names, second, attrs))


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
