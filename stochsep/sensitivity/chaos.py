"""Sobol' indices from a polynomial chaos surrogate fitted by least squares (chaospy).

Indices from the coefficients (Sudret 2008); accuracy as the closed-form leave-one-out
error (Blatman & Sudret 2010).
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import chaospy
import numpy as np
import xarray as xr
from scipy.stats import qmc

from stochsep.errors import ConfigError, InputError
from stochsep.sensitivity.checks import (
    Model,
    _align,
    _as_dataset,
    _check_int,
    _check_seed,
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

#: Sampling rules accepted by :func:`pce_design`.
PCE_RULES: tuple[str, ...] = ("sobol", "halton", "latin_hypercube", "random")

PCE_METHOD = "polynomial chaos (chaospy, least-squares regression)"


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
        {name: ("sample", v, parameter_attrs(name)) for name, v in values.items()},
        coords={
            "sample": ("sample", np.arange(n_samples, dtype=np.int64), {"long_name": "design row"})
        },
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


def _pce_inputs(
    design: xr.Dataset, outputs: xr.Dataset, names: Sequence[str]
) -> tuple[xr.Dataset, xr.Dataset]:
    """The design and outputs aligned on ``sample``; InputError for a missing parameter."""
    missing = [n for n in names if n not in design.data_vars]
    if missing:
        raise InputError(
            f"design.{missing[0]}: parameter variable missing from the design; "
            f"variables present: {sorted(map(str, design.data_vars))}"
        )
    return _align(design, outputs)


def _check_pce_size(n: int, order: int, n_parameters: int) -> int:
    """The number of expansion terms M; ConfigError unless the N samples exceed it."""
    m = n_pce_terms(order, n_parameters)
    if n <= m:
        raise ConfigError(
            f"n_samples: got {n}; a degree-{order} expansion in {n_parameters} parameters has "
            f"{m} terms, so more than {m} samples are needed (2-3x is typical)"
        )
    return m


def _regression(
    expansion: Any, x: np.ndarray, y: np.ndarray, m: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least-squares coefficients (M, n_outputs), fitted values (N, n_outputs), leverages (N,)."""
    _, coefs, psi = chaospy.fit_regression(expansion, x, y, retall=2)
    coefs = np.asarray(coefs).reshape(m, -1)  # (M, n_outputs)
    psi = np.asarray(psi)  # (N, M)
    return coefs, psi @ coefs, _leverages(psi)


def _output_indices(
    y: np.ndarray,
    oname: str,
    coefs: np.ndarray,
    fitted: np.ndarray,
    leverage: np.ndarray,
    alphas: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, float]:
    """S1, ST (D,) and the leave-one-out error of one output; NaN for a constant output."""
    if _is_constant(y):
        _warn_constant(oname)
        d = alphas.shape[1]
        return np.full(d, np.nan), np.full(d, np.nan), np.nan
    s1, st = _pce_sobol(coefs, alphas)
    return s1, st, _loo_error(y, fitted, leverage)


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
    design, outputs = _pce_inputs(design, _as_dataset(outputs), names)
    n = design.sizes["sample"]
    m = _check_pce_size(n, order, len(names))
    x = np.vstack([design[nm].values.astype(float) for nm in names])  # (D, N)
    out_names, y = _output_matrix(outputs)
    expansion = _expansion(order, _joint(dists))
    alphas = _multi_indices(expansion, len(names))
    coefs, fitted, leverage = _regression(expansion, x, y, m)
    per_output = [
        _output_indices(y[:, i], oname, coefs[:, i], fitted[:, i], leverage, alphas)
        for i, oname in enumerate(out_names)
    ]
    ds = xr.Dataset(
        {
            "S1": (("output", "parameter"), np.stack([r[0] for r in per_output])),
            "ST": (("output", "parameter"), np.stack([r[1] for r in per_output])),
            "loo_error": (("output",), np.asarray([r[2] for r in per_output], dtype=float)),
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
