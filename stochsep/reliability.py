"""Rare-event (structural-reliability) estimators of a failure probability.

Both estimators compute ``P = P[g(X) <= 0]`` for a limit-state function ``g``
of independent random inputs ``X`` (failure is ``g <= 0``; for store release
``g`` is the signed clearance to the tail (theory §7.4), where release
limits at targets of 1e-4 to 1e-6 are out of reach of plain Monte Carlo):

* :func:`subset_simulation` -- subset simulation (Au & Beck 2001) with the
  adaptive conditional sampler (aCS) of Papaioannou et al. (2015); the
  coefficient of variation accounts for the correlation of the Markov chains.
* :func:`cross_entropy_is` -- importance sampling with a Gaussian-mixture
  density fitted by the cross-entropy method (Rubinstein & Kroese 2004;
  Kurtz & Song 2013) in its improved, smoothed form (iCE, Papaioannou et al.
  2019); a mixture of ``K`` components covers a series system with up to
  ``K`` separate failure modes.

Both work in independent standard-normal space: ``u ~ N(0, I)`` is mapped to
the physical inputs by ``x_j = F_j^{-1}(Phi(u_j))`` (chaospy ``dist.inv``;
exactly ``x = mu + sigma * u`` for a :class:`chaospy.Normal`).  The limit
state is called in batches -- one :class:`xarray.Dataset` of ``n`` samples
(dimension ``sample``, one variable per parameter) per call -- never per
sample, so an expensive model (a batch of trajectories) can vectorise or
distribute each call.

Both return an :class:`xarray.Dataset` of the same form: scalars
``probability``, ``cov``, ``ci_lower``, ``ci_upper``, ``n_calls`` and, over a
dimension ``level`` (subset levels / cross-entropy iterations), ``threshold``
and ``conditional_probability``.

Confidence interval (both methods): the estimator is taken as lognormal with
mean ``P_hat`` and coefficient of variation ``delta`` (the product of level
estimates of subset simulation, and the skewed importance-sampling estimator,
are both right-skewed), i.e. ``s^2 = ln(1 + delta^2)`` and
``[P_hat / sqrt(1 + delta^2)] * exp(-+ z_{0.975} s)``.

References
----------
.. [AuBeck2001] Au, S.-K., Beck, J. L. (2001). Estimation of small failure
   probabilities in high dimensions by subset simulation. Probabilistic
   Engineering Mechanics 16(4), 263-277. doi:10.1016/S0266-8920(01)00019-4
.. [Papaioannou2015] Papaioannou, I., Betz, W., Zwirglmaier, K., Straub, D.
   (2015). MCMC algorithms for subset simulation. Probabilistic Engineering
   Mechanics 41, 89-103. doi:10.1016/j.probengmech.2015.06.006
.. [Rubinstein2004] Rubinstein, R. Y., Kroese, D. P. (2004). The
   Cross-Entropy Method. Springer, New York. doi:10.1007/978-1-4757-4321-0
.. [KurtzSong2013] Kurtz, N., Song, J. (2013). Cross-entropy-based adaptive
   importance sampling using Gaussian mixture. Structural Safety 42, 35-44.
   doi:10.1016/j.strusafe.2013.01.006
.. [Papaioannou2019] Papaioannou, I., Geyer, S., Straub, D. (2019). Improved
   cross entropy-based importance sampling with a flexible mixture model.
   Reliability Engineering & System Safety 191, 106564.
   doi:10.1016/j.ress.2019.106564
.. [Geyer2019] Geyer, S., Papaioannou, I., Straub, D. (2019). Cross
   entropy-based importance sampling using Gaussian densities revisited.
   Structural Safety 76, 15-27. doi:10.1016/j.strusafe.2018.07.001
"""

from __future__ import annotations

import json
import math
import numbers
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import chaospy
import numpy as np
import scipy.optimize
import scipy.special
import scipy.stats
import xarray as xr

from stochsep.errors import ConfigError, InputError
from stochsep.sensitivity.distributions import _parse_parameters

__all__ = [
    "CE_METHOD",
    "SUS_METHOD",
    "cross_entropy_is",
    "lognormal_interval",
    "subset_simulation",
]

LimitState = Callable[[xr.Dataset], Any]
ParameterSpecs = Mapping[str, Any]

SUS_METHOD = "subset simulation (Au & Beck 2001) with adaptive conditional sampling (Papaioannou et al. 2015)"
CE_METHOD = "improved cross-entropy importance sampling (Papaioannou et al. 2019) with a Gaussian mixture (Kurtz & Song 2013)"

#: Initial scaling of the conditional-sampling proposal, Papaioannou et al. (2015).
ACS_LAMBDA0 = 0.6
#: Target mean acceptance rate of the conditional sampler, Papaioannou et al. (2015).
ACS_TARGET_ACCEPTANCE = 0.44
#: Two-sided 95 % standard-normal quantile.
_Z95 = float(scipy.stats.norm.ppf(0.975))
#: Probabilities are clipped into ``[_Q_EPS, 1 - _Q_EPS]`` before a generic inverse CDF.
_Q_EPS = 1e-300
#: Ridge added to every mixture covariance (standard-normal units squared).
_COV_RIDGE = 1e-8
#: A mixture component whose share of the elite weight falls below this is dropped.
_MIN_COMPONENT_WEIGHT = 1e-6
_EM_MAX_ITER = 100
_EM_TOL = 1e-6
_CI_NOTE = (
    "95 % interval of a lognormal estimator with mean = probability and CoV = cov: "
    "probability / sqrt(1 + cov^2) * exp(-+1.96 sqrt(ln(1 + cov^2)))"
)


# --------------------------------------------------------------------------- #
# Argument checks
# --------------------------------------------------------------------------- #
def _check_int(value: Any, name: str, *, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ConfigError(f"{name}: got {value!r}; must be an integer >= {minimum}")
    return int(value)


def _check_level_sizes(n_per_level: Any, p0: Any) -> tuple[int, float, int]:
    """Check ``p0`` in (0, 0.5] and that ``n_per_level * p0`` is an integer >= 1."""
    ok = not isinstance(p0, bool) and isinstance(p0, numbers.Real) and 0.0 < float(p0) <= 0.5
    if not ok:
        raise ConfigError(f"p0: got {p0!r}; must be a real number in (0, 0.5]")
    p0 = float(p0)
    n = _check_int(n_per_level, "n_per_level", minimum=2)
    n_seeds = round(n * p0)
    if n_seeds < 1 or abs(n * p0 - n_seeds) > 1e-9 * n:
        raise ConfigError(
            f"n_per_level: got {n!r} with p0 = {p0!r}; n_per_level * p0 must be an integer >= 1 "
            f"(got {n * p0!r}), e.g. n_per_level a multiple of {_smallest_n(p0)}"
        )
    return n, p0, n_seeds


def _smallest_n(p0: float) -> int:
    """Smallest n with n * p0 a positive integer (for the error message)."""
    for n in range(1, 100_001):
        if abs(n * p0 - round(n * p0)) <= 1e-9 * n and round(n * p0) >= 1:
            return n
    return 100_000


def _check_callable(limit_state: Any) -> None:
    if not callable(limit_state):
        raise ConfigError(
            f"limit_state: got {type(limit_state).__name__}; must be a callable taking an "
            "xarray.Dataset of samples and returning g along 'sample'"
        )


# --------------------------------------------------------------------------- #
# Standard-normal space <-> physical inputs, batched limit-state calls
# --------------------------------------------------------------------------- #
def _normal_shift_scale(dist: chaospy.Distribution) -> tuple[float, float] | None:
    """(mu, sigma) of a univariate :class:`chaospy.Normal`, else None.

    The affine map is exact (chaospy's inverse CDF saturates at about +-8.2
    standard deviations) and far cheaper; it is checked against ``dist.inv``.
    """
    if type(dist) is not chaospy.Normal:
        return None
    try:
        params = dist._parameters
        mu = float(np.asarray(params["shift"]).reshape(-1)[0])
        sigma = float(np.asarray(params["scale"]).reshape(-1)[0])
    except (AttributeError, KeyError, TypeError, ValueError, IndexError):
        return None
    probe = np.array([-1.5, 0.3, 2.0])
    expected = np.asarray(dist.inv(scipy.stats.norm.cdf(probe)), dtype=float).reshape(-1)
    if not np.allclose(mu + sigma * probe, expected, rtol=1e-9, atol=1e-9 * abs(sigma)):
        return None
    return mu, sigma


def _u_to_x(
    u: np.ndarray,
    dists: Mapping[str, chaospy.Distribution],
    affine: Mapping[str, tuple[float, float] | None],
) -> dict[str, np.ndarray]:
    """Map standard-normal points, shape (n, D), to physical inputs (one array per name).

    ``affine[name]`` is ``(mu, sigma)`` for a normal parameter (see
    :func:`_normal_shift_scale`), else None (generic inverse CDF).
    """
    out: dict[str, np.ndarray] = {}
    for j, (name, dist) in enumerate(dists.items()):
        shift_scale = affine[name]
        if shift_scale is not None:
            out[name] = shift_scale[0] + shift_scale[1] * u[:, j]
        else:
            q = np.clip(scipy.stats.norm.cdf(u[:, j]), _Q_EPS, 1.0 - np.finfo(float).epsneg)
            out[name] = np.asarray(dist.inv(q), dtype=float).reshape(-1)
    return out


@dataclass(frozen=True)
class _Space:
    """The inputs: name -> distribution, and the exact affine map of normal ones."""

    dists: Mapping[str, chaospy.Distribution]
    affine: Mapping[str, tuple[float, float] | None]

    @property
    def dim(self) -> int:
        return len(self.dists)


def _space(parameters: ParameterSpecs) -> _Space:
    dists = _parse_parameters(parameters)
    return _Space(dists, {name: _normal_shift_scale(d) for name, d in dists.items()})


@dataclass(frozen=True)
class _Batch:
    """Where a batch of limit-state evaluations sits, for error messages."""

    first_id: int
    stage: str


def _evaluate(
    limit_state: LimitState,
    space: _Space,
    u: np.ndarray,
    batch: _Batch,
) -> np.ndarray:
    """Call the limit state once on the samples ``u`` (n, D); return g, shape (n,).

    The Dataset passed carries coordinate ``sample = first_id .. first_id + n - 1``:
    a running index over every evaluation of the run, used in error messages.
    """
    n = u.shape[0]
    ids = np.arange(batch.first_id, batch.first_id + n, dtype=np.int64)
    x = _u_to_x(u, space.dists, space.affine)
    samples = xr.Dataset({k: ("sample", v) for k, v in x.items()}, coords={"sample": ids})
    raw = limit_state(samples)
    if isinstance(raw, xr.Dataset):
        raise InputError(
            "limit_state: returned an xarray.Dataset; must return g as an array-like or a "
            f"DataArray of shape ({n},) along 'sample'"
        )
    if isinstance(raw, xr.DataArray) and raw.dims != ("sample",):
        raise InputError(
            f"limit_state: returned a DataArray with dims {raw.dims}; must be exactly "
            f"('sample',) of length {n}"
        )
    try:
        g = np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(
            f"limit_state: returned {type(raw).__name__} that is not real numeric ({exc}); "
            f"must return g of shape ({n},)"
        ) from exc
    if g.shape != (n,):
        raise InputError(
            f"limit_state: returned shape {g.shape} for a batch of {n} samples ({batch.stage}); "
            f"must return one g per sample, shape ({n},)"
        )
    bad = np.flatnonzero(np.isnan(g))
    if bad.size:
        raise InputError(
            f"limit_state: returned NaN at sample {int(ids[bad[0]])} (position {int(bad[0])} "
            f"of a batch of {n}, {batch.stage}; {bad.size} NaN in the batch); g must be a "
            "number for every sample (+-inf is allowed)"
        )
    return g


# --------------------------------------------------------------------------- #
# Shared output
# --------------------------------------------------------------------------- #
def lognormal_interval(p: float, cov: float, confidence: float = 0.95) -> tuple[float, float]:
    """Two-sided interval of a lognormal estimator with mean ``p`` and CoV ``cov``.

    Parameters
    ----------
    p : float
        The estimate (mean of the estimator), in [0, 1].
    cov : float
        Its coefficient of variation (1).
    confidence : float, optional
        Two-sided confidence level in (0, 1).

    Returns
    -------
    tuple of float
        ``(lower, upper)``: ``p / sqrt(1 + cov^2) * exp(-+ z s)``, ``s^2 = ln(1 + cov^2)``,
        ``z`` the standard-normal quantile of ``(1 + confidence) / 2``; ``(0, nan)`` for
        ``p = 0`` and ``(nan, nan)`` for a non-finite CoV.
    """
    if not (math.isfinite(cov) and p > 0):
        return (0.0, math.nan) if p == 0 else (math.nan, math.nan)
    z = _Z95 if confidence == 0.95 else float(scipy.stats.norm.ppf(0.5 * (1.0 + confidence)))
    s = math.sqrt(math.log1p(cov**2))
    median = p / math.sqrt(1.0 + cov**2)
    return median * math.exp(-z * s), median * math.exp(z * s)


def _lognormal_ci(p: float, cov: float) -> tuple[float, float]:
    """95 % interval of a lognormal estimator with mean ``p`` and CoV ``cov``."""
    return lognormal_interval(p, cov, 0.95)


def _result(
    *,
    probability: float,
    cov: float,
    n_calls: int,
    thresholds: list[float],
    cond_probs: list[float],
    level_long_name: str,
    cond_long_name: str,
    extra_scalars: Mapping[str, tuple[float, str, str]],
    extra_levels: Mapping[str, tuple[list[float], str, str]],
    attrs: Mapping[str, Any],
    ci_cov: float | None = None,
) -> xr.Dataset:
    lo, hi = _lognormal_ci(probability, cov if ci_cov is None else ci_cov)
    ds = xr.Dataset(
        {
            "probability": ((), probability, {"long_name": "failure probability P[g <= 0]", "units": "1"}),
            "cov": ((), cov, {"long_name": "coefficient of variation of the probability estimate", "units": "1"}),
            "ci_lower": ((), lo, {"long_name": "lower bound of the 95 % confidence interval of probability", "units": "1"}),
            "ci_upper": ((), hi, {"long_name": "upper bound of the 95 % confidence interval of probability", "units": "1"}),
            "n_calls": ((), np.int64(n_calls), {"long_name": "total number of limit-state evaluations", "units": "1"}),
            "threshold": ("level", np.asarray(thresholds, float), {"long_name": "intermediate threshold b of g (failure is g <= 0)", "units": "same as g"}),
            "conditional_probability": ("level", np.asarray(cond_probs, float), {"long_name": cond_long_name, "units": "1"}),
        },
        coords={"level": ("level", np.arange(len(thresholds), dtype=np.int64), {"long_name": level_long_name, "units": "1"})},
        attrs=dict(attrs),
    )  # fmt: skip
    for name, (value, long_name, units) in extra_scalars.items():
        ds[name] = ((), value, {"long_name": long_name, "units": units})
    for name, (values, long_name, units) in extra_levels.items():
        ds[name] = ("level", np.asarray(values, float), {"long_name": long_name, "units": units})
    return ds


def _warn_not_converged(method: str, max_levels: int, last: float) -> None:
    warnings.warn(
        f"{method}: the failure domain g <= 0 was not reached within max_levels = {max_levels} "
        f"(last threshold {last:.6g}); the probability is an estimate from the last level only "
        "and the result has attrs['converged'] = 0",
        RuntimeWarning,
        stacklevel=3,
    )


# --------------------------------------------------------------------------- #
# Subset simulation
# --------------------------------------------------------------------------- #
def _chain_gamma(indicator: np.ndarray, lengths: np.ndarray) -> float:
    """Correlation factor gamma of a level estimate from its Markov chains.

    Parameters
    ----------
    indicator : numpy.ndarray of bool, shape (n_chains, max_length)
        ``I[c, t]``: state ``t`` of chain ``c`` lies below the level's threshold;
        False beyond each chain's length.
    lengths : numpy.ndarray of int, shape (n_chains,)
        Chain lengths (the seed counts as state 0); ``N = lengths.sum()``.

    Returns
    -------
    float
        ``gamma = 2 sum_k (n_k / N) rho(k)`` with ``n_k = sum_c max(L_c - k, 0)``
        pairs at lag ``k`` and ``rho(k) = R(k) / R(0)`` the estimated
        autocorrelation of the indicator, ``R(k) = mean of I_t I_{t+k} - P^2``
        (Au & Beck 2001, Eqs. 27-29; for equal lengths ``L``,
        ``n_k / N = 1 - k / L``). Clipped at 0 from below.
    """
    n_total = int(lengths.sum())
    p = float(indicator.sum()) / n_total
    r0 = p * (1.0 - p)
    if r0 <= 0.0:
        return 0.0
    gamma = 0.0
    for k in range(1, indicator.shape[1]):
        n_pairs = int(np.maximum(lengths - k, 0).sum())
        if n_pairs == 0:
            break
        r_k = float(np.sum(indicator[:, :-k] & indicator[:, k:])) / n_pairs - p * p
        gamma += 2.0 * (n_pairs / n_total) * r_k / r0
    return max(gamma, 0.0)


def _acs_level(
    evaluate: Callable[[np.ndarray, str], np.ndarray],
    rng: np.random.Generator,
    seeds_u: np.ndarray,
    seeds_g: np.ndarray,
    b: float,
    n: int,
    lam: float,
    stage: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """Grow ``n`` states of conditional samples from the seeds by parallel aCS chains.

    All chains advance one step per limit-state call (one batch of up to
    ``n_seeds`` candidates). Chain ``c`` has length ``n // n_seeds`` (+1 for the
    first ``n % n_seeds`` chains), the seed being its state 0.

    Returns
    -------
    u : (n_chains, max_length, D) states (padding beyond each length)
    g : (n_chains, max_length) limit-state values of the states (+inf padding)
    lengths : (n_chains,) chain lengths
    lam : scaling after the level
    acceptance : mean acceptance rate of the level's proposals
    """
    n_chains, dim = seeds_u.shape
    lengths = np.full(n_chains, n // n_chains, dtype=np.int64)
    lengths[: n % n_chains] += 1
    t_max = int(lengths.max())
    u = np.zeros((n_chains, t_max, dim))
    g = np.full((n_chains, t_max), np.inf)
    u[:, 0], g[:, 0] = seeds_u, seeds_g
    sigma0 = np.std(seeds_u, axis=0, ddof=1) if n_chains > 1 else np.ones(dim)
    sigma0 = np.where(sigma0 > 0, sigma0, 1.0)
    n_acc = n_prop = 0
    for t in range(1, t_max):
        active = np.flatnonzero(lengths > t)
        sigma = np.minimum(lam * sigma0, 1.0)
        rho = np.sqrt(1.0 - sigma**2)
        cur_u, cur_g = u[active, t - 1], g[active, t - 1]
        cand = rho * cur_u + sigma * rng.standard_normal(cur_u.shape)
        cand_g = evaluate(cand, f"{stage}, MCMC step {t}")
        acc = cand_g <= b
        u[active, t] = np.where(acc[:, None], cand, cur_u)
        g[active, t] = np.where(acc, cand_g, cur_g)
        a_hat = float(acc.mean())
        n_acc += int(acc.sum())
        n_prop += active.size
        # Robbins-Monro update of log(lambda) after each batch of proposals.
        lam = math.exp(math.log(lam) + (a_hat - ACS_TARGET_ACCEPTANCE) / math.sqrt(t))
    acceptance = n_acc / n_prop if n_prop else math.nan
    return u, g, lengths, lam, acceptance


def subset_simulation(
    limit_state: LimitState,
    parameters: ParameterSpecs,
    *,
    n_per_level: int = 1000,
    p0: float = 0.1,
    seed: int = 0,
    max_levels: int = 20,
) -> xr.Dataset:
    """Failure probability ``P[g(X) <= 0]`` by subset simulation.

    Level 0 is plain Monte Carlo with ``N = n_per_level`` samples. While fewer
    than ``N_s = p0 * N`` samples fail, the threshold ``b`` of the level is set
    midway between the ``N_s``-th and ``(N_s + 1)``-th smallest g, the samples
    with ``g <= b`` become seeds, and ``N`` states conditional on ``g <= b``
    are grown from them by Markov chains (the seed is each chain's first
    state, so a level costs ``N - N_s`` new evaluations). The level in which at
    least ``N_s`` samples fail is the last: ``P = prod_i P_i`` with ``P_i`` the
    fraction of level ``i``'s samples below its threshold (``b = 0`` last).
    If level 0 already has ``>= N_s`` failures the result is plain Monte Carlo
    with the binomial CoV ``sqrt((1 - P) / (N P))``.

    **Markov chains.** Adaptive conditional sampling (aCS, Papaioannou et al.
    2015, Algorithm 5) in standard-normal space: the candidate
    ``v = rho * u + sigma * z`` (``z ~ N(0, I)``, component-wise
    ``sigma_j = min(lambda * s_j, 1)``, ``rho_j = sqrt(1 - sigma_j^2)``, ``s_j``
    the standard deviation of the seeds) leaves N(0, I) invariant, so it is
    accepted iff ``g(v) <= b``. aCS is chosen over the component-wise
    modified Metropolis algorithm (Au & Beck 2001) because it moves all
    components at once with an acceptance rate that does not decay with the
    dimension, and its scaling adapts itself. The scaling ``lambda`` (0.6 at
    the start, carried across levels) follows the Robbins-Monro rule
    ``ln lambda <- ln lambda + (a_hat - 0.44) / sqrt(i)`` towards the mean
    acceptance 0.44. Vectorised variant: all chains advance together, one
    limit-state call per MCMC step, and ``lambda`` adapts after each step from
    the acceptance over all chains (the paper adapts after each group of
    ``0.1 N_s`` chains run one after another).

    **Error.** The CoV of level ``i >= 1`` is
    ``delta_i = sqrt((1 - P_i) / (N P_i) (1 + gamma_i))`` with ``gamma_i``
    from the estimated autocorrelation of the indicator ``1{g <= b_i}`` along
    the chains (Au & Beck 2001, Eqs. 27-29; see :func:`_chain_gamma`);
    ``gamma_0 = 0``. ``cov = sqrt(sum_i delta_i^2)`` assumes the level
    estimates uncorrelated (Au & Beck's approximation; the levels are in fact
    positively correlated through the seeds), ``cov_upper = sum_i delta_i`` is
    the fully correlated upper bound. The estimator's O(1/N) bias (adaptive
    thresholds) is not corrected. The 95 % interval takes the estimator as
    lognormal with mean ``probability`` and CoV ``cov_upper`` (module
    docstring): over repeated seeds an interval on ``cov`` covers the truth in
    only about 81-88 % of the runs on the multi-level benchmarks (the levels
    are positively correlated), the one on ``cov_upper`` in the nominal 95 %
    (tests/test_reliability.py).

    Parameters
    ----------
    limit_state : callable
        ``g = limit_state(samples)``: ``samples`` is an :class:`xarray.Dataset`
        with one float variable per parameter on dimension ``sample`` (length
        ``n``, coordinate ``sample`` = running evaluation index) in the
        parameters' units; returns g, array-like or DataArray of shape ``(n,)``
        (units of g, e.g. m of clearance). Failure is ``g <= 0``. Called once
        per batch: once for level 0 (``n = N``) and once per MCMC step
        (``n <= N_s``), i.e. ``1 + (levels - 1) * (ceil(1 / p0) - 1)`` calls.
    parameters : mapping of str to chaospy.Distribution or mapping
        Name -> independent univariate distribution or config spec (see
        :func:`stochsep.sensitivity.parse_distribution`). ``D = len(parameters)``.
    n_per_level : int, optional
        Samples per level ``N``; ``N * p0`` must be an integer >= 1.
    p0 : float, optional
        Level probability in (0, 0.5]; 0.1 is the usual choice (Au & Beck 2001).
    seed : int, optional
        Non-negative seed of the :class:`numpy.random.Generator`.
    max_levels : int, optional
        Largest number of levels (>= 1), i.e. probabilities down to about
        ``p0 ** max_levels`` are reached. If level ``max_levels - 1`` still
        has fewer than ``N_s`` failures a RuntimeWarning is issued, the
        estimate uses that level's fraction of failures (0 gives
        ``probability = 0``, ``cov = NaN``) and ``attrs['converged'] = 0``.

    Returns
    -------
    xarray.Dataset
        Scalars ``probability``, ``cov``, ``cov_upper``, ``ci_lower``,
        ``ci_upper`` (95 %), ``n_calls`` (total limit-state evaluations,
        ``N + (levels - 1)(N - N_s)`` without ties); over dimension ``level``
        (coordinate ``0 .. levels - 1``): ``threshold`` (``b_i``, 0 for the
        last level), ``conditional_probability`` (``P_i``), ``gamma``,
        ``level_cov`` (``delta_i``) and ``acceptance_rate`` (NaN at level 0).
        All variables have ``long_name`` and ``units``. Attributes:
        ``method``, ``mcmc``, ``n_per_level``, ``p0``, ``seed``,
        ``max_levels``, ``converged`` (1/0), ``parameters`` (JSON list),
        ``cov_note``, ``ci_note``.

    Raises
    ------
    ConfigError
        If ``p0`` is outside (0, 0.5], ``n_per_level * p0`` is not an integer
        >= 1, ``seed``/``max_levels`` are not valid integers, ``limit_state``
        is not callable or a parameter spec is invalid.
    InputError
        If the limit state returns a wrong shape, a non-numeric value or NaN
        (the message names the first NaN's ``sample`` index), or is constant
        on a level so that no threshold below the previous one exists.

    References
    ----------
    Au, S.-K., Beck, J. L. (2001). Probabilistic Engineering Mechanics 16(4),
    263-277. Papaioannou, I., Betz, W., Zwirglmaier, K., Straub, D. (2015).
    Probabilistic Engineering Mechanics 41, 89-103.
    """
    n, p0, n_seeds = _check_level_sizes(n_per_level, p0)
    seed = _check_int(seed, "seed", minimum=0)
    max_levels = _check_int(max_levels, "max_levels", minimum=1)
    _check_callable(limit_state)
    space = _space(parameters)
    dim = space.dim
    rng = np.random.default_rng(seed)
    n_calls = 0

    def evaluate(u: np.ndarray, stage: str) -> np.ndarray:
        nonlocal n_calls
        g = _evaluate(limit_state, space, u, _Batch(n_calls, stage))
        n_calls += u.shape[0]
        return g

    u_chains = rng.standard_normal((1, n, dim))
    g_chains = evaluate(u_chains[0], "level 0 (Monte Carlo)")[None, :]
    lengths = np.array([n], dtype=np.int64)
    lam = ACS_LAMBDA0
    thresholds: list[float] = []
    cond_probs: list[float] = []
    gammas: list[float] = []
    level_covs: list[float] = []
    acceptance: list[float] = [math.nan]
    converged = 1
    for level in range(max_levels):
        valid = np.arange(g_chains.shape[1])[None, :] < lengths[:, None]
        g_flat = g_chains[valid]
        n_fail = int(np.sum(g_flat <= 0.0))
        last = n_fail >= n_seeds or level == max_levels - 1
        if last:
            b = 0.0
            if n_fail < n_seeds:
                converged = 0
                _warn_not_converged(
                    "subset_simulation", max_levels, thresholds[-1] if thresholds else math.nan
                )
        else:
            g_sorted = np.sort(g_flat)
            b = 0.5 * (g_sorted[n_seeds - 1] + g_sorted[n_seeds])
            if not math.isfinite(b):
                b = float(g_sorted[n_seeds - 1])
            if (thresholds and not b < thresholds[-1]) or np.all(g_flat <= b):
                raise InputError(
                    f"limit_state: g is constant ({b!r}) on {int(np.sum(g_flat <= b))} of the "
                    f"{n} samples of level {level}, so no threshold between the failure domain "
                    "and the previous level exists; subset simulation needs a g that varies "
                    "(e.g. a signed clearance rather than a 0/1 impact indicator)"
                )
        below = g_chains <= b
        p_i = float(np.sum(below & valid)) / n
        gamma = _chain_gamma(below & valid, lengths) if level > 0 else 0.0
        thresholds.append(float(b))
        cond_probs.append(p_i)
        gammas.append(gamma)
        level_covs.append(
            math.sqrt((1.0 - p_i) / (n * p_i) * (1.0 + gamma)) if p_i > 0 else math.inf
        )
        if last:
            break
        u_flat = u_chains[valid]
        pick = g_flat <= b
        u_chains, g_chains, lengths, lam, acc = _acs_level(
            evaluate, rng, u_flat[pick], g_flat[pick], b, n, lam, f"level {level + 1}"
        )
        acceptance.append(acc)

    probability = float(np.prod(cond_probs))
    deltas = np.asarray(level_covs)
    finite = probability > 0 and bool(np.all(np.isfinite(deltas)))
    cov = float(np.sqrt(np.sum(deltas**2))) if finite else math.nan
    cov_upper = float(np.sum(deltas)) if finite else math.nan
    ds = _result(
        probability=probability,
        cov=cov,
        n_calls=n_calls,
        thresholds=thresholds,
        cond_probs=cond_probs,
        level_long_name="subset level (0 = plain Monte Carlo)",
        cond_long_name="fraction P_i of the level's samples with g <= threshold",
        extra_scalars={
            "cov_upper": (cov_upper, "upper bound of the CoV for fully correlated levels (sum of level CoVs)", "1"),
        },
        extra_levels={
            "gamma": (gammas, "Markov-chain correlation factor gamma_i of the level estimate (Au & Beck 2001)", "1"),
            "level_cov": (level_covs, "coefficient of variation delta_i of the level estimate P_i", "1"),
            "acceptance_rate": (acceptance, "mean acceptance rate of the conditional-sampling proposals", "1"),
        },
        attrs={
            "method": SUS_METHOD,
            "mcmc": "adaptive conditional sampling, all chains in parallel, lambda0 = 0.6, target acceptance 0.44",
            "n_per_level": n,
            "p0": p0,
            "seed": seed,
            "max_levels": max_levels,
            "converged": converged,
            "parameters": json.dumps(list(space.dists)),
            "cov_note": "cov = sqrt(sum level_cov^2): level estimates taken as uncorrelated; chain correlation included via gamma",
            "ci_note": _CI_NOTE.replace("CoV = cov", "CoV = cov_upper"),
        },
        ci_cov=cov_upper,
    )  # fmt: skip
    return ds


# --------------------------------------------------------------------------- #
# Cross-entropy importance sampling with a Gaussian mixture
# --------------------------------------------------------------------------- #
@dataclass(frozen=True)
class _Mixture:
    """Gaussian mixture in standard-normal space: weights (K,), means (K, D), covs (K, D, D)."""

    weights: np.ndarray
    means: np.ndarray
    covs: np.ndarray

    def component_logpdf(self, u: np.ndarray) -> np.ndarray:
        """log(w_k N(u_i; mu_k, C_k)), shape (n, K), for points ``u`` of shape (n, D)."""
        n, dim = u.shape
        out = np.empty((n, self.weights.size))
        for k in range(self.weights.size):
            chol = np.linalg.cholesky(self.covs[k])
            z = np.linalg.solve(chol, (u - self.means[k]).T)
            log_det = 2.0 * np.sum(np.log(np.diag(chol)))
            out[:, k] = (
                math.log(self.weights[k])
                - 0.5 * np.sum(z**2, axis=0)
                - 0.5 * (dim * math.log(2 * math.pi) + log_det)
            )
        return out

    def logpdf(self, u: np.ndarray) -> np.ndarray:
        return _logsumexp_rows(self.component_logpdf(u))

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        comp = rng.choice(self.weights.size, size=n, p=self.weights)
        z = rng.standard_normal((n, self.means.shape[1]))
        u = np.empty_like(z)
        for k in range(self.weights.size):
            idx = comp == k
            u[idx] = self.means[k] + z[idx] @ np.linalg.cholesky(self.covs[k]).T
        return u


def _logsumexp_rows(a: np.ndarray) -> np.ndarray:
    """log(sum(exp(a), axis=1)) for finite ``a`` of shape (n, K)."""
    top = a.max(axis=1)
    return top + np.log(np.exp(a - top[:, None]).sum(axis=1))


def _std_normal_logpdf(u: np.ndarray) -> np.ndarray:
    return -0.5 * np.sum(u**2, axis=1) - 0.5 * u.shape[1] * math.log(2 * math.pi)


def _kmeanspp_means(u: np.ndarray, w: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """k-means++ seeding (weights ``w`` times squared distance) of ``k`` means from ``u``."""
    means = [u[rng.choice(u.shape[0], p=w)]]
    for _ in range(1, k):
        d2 = np.min(((u[:, None, :] - np.asarray(means)[None]) ** 2).sum(-1), axis=1)
        score = w * d2
        if score.sum() <= 0:
            break
        means.append(u[rng.choice(u.shape[0], p=score / score.sum())])
    return np.asarray(means)


def _fit_mixture(
    u: np.ndarray,
    w: np.ndarray,
    start: _Mixture | None,
    n_components: int,
    rng: np.random.Generator,
) -> _Mixture:
    """Weighted maximum-likelihood Gaussian mixture by EM (the CE update, Geyer et al. 2019).

    ``u`` (n, D) are the elite samples and ``w`` (n,) their normalised
    likelihood-ratio weights. EM starts from ``start`` (the previous iteration's
    density) or, with ``start=None``, from k-means++ means; components that lose
    their weight are dropped.
    """
    _n, dim = u.shape
    eye = np.eye(dim)
    if start is None:
        means = _kmeanspp_means(u, w, n_components, rng)
        covs = np.repeat(
            np.cov(u.T, aweights=w, ddof=0).reshape(dim, dim)[None] + _COV_RIDGE * eye,
            len(means),
            0,
        )
        mix = _Mixture(np.full(len(means), 1.0 / len(means)), means, covs)
    else:
        mix = start
    prev = -math.inf
    for _ in range(_EM_MAX_ITER):
        comp = mix.component_logpdf(u)
        log_norm = _logsumexp_rows(comp)
        resp = np.exp(comp - log_norm[:, None]) * w[:, None]  # (n, K), sums to 1 overall
        nk = resp.sum(axis=0)
        keep = nk > _MIN_COMPONENT_WEIGHT
        resp, nk = resp[:, keep], nk[keep]
        means = (resp.T @ u) / nk[:, None]
        covs = np.empty((nk.size, dim, dim))
        for k in range(nk.size):
            d = u - means[k]
            covs[k] = (resp[:, k, None] * d).T @ d / nk[k] + _COV_RIDGE * eye
        mix = _Mixture(nk / nk.sum(), means, covs)
        ll = float(np.sum(w * log_norm))
        if abs(ll - prev) <= _EM_TOL * max(1.0, abs(ll)):
            break
        prev = ll
    return mix


def _log_ratio_cov(log_terms: np.ndarray) -> float:
    """CoV of ``exp(log_terms)`` (computed stably); inf if every term is 0."""
    finite = np.isfinite(log_terms)
    if not np.any(finite):
        return math.inf
    t = np.exp(log_terms - np.max(log_terms[finite]))
    mean = float(t.mean())
    return float(t.std(ddof=1) / mean) if t.size > 1 else math.inf


def _next_sigma(g: np.ndarray, log_prev: np.ndarray, sigma_prev: float, cov_target: float) -> float:
    """Smoothing width sigma in (0, sigma_prev) with CoV(Phi(-g/sigma) / Phi(-g/sigma_prev)) = target.

    Papaioannou et al. (2019), Eq. 19; solved by bounded scalar minimisation as
    in their reference implementation.
    """
    scale = float(np.max(np.abs(g[np.isfinite(g)]), initial=1.0))
    upper = min(sigma_prev, 10.0 * scale)

    def mismatch(sigma: float) -> float:
        return abs(_log_ratio_cov(scipy.special.log_ndtr(-g / sigma) - log_prev) - cov_target)

    res = scipy.optimize.minimize_scalar(
        mismatch, bounds=(1e-12 * scale, upper), method="bounded", options={"xatol": 1e-6 * scale}
    )
    return float(res.x)


def cross_entropy_is(
    limit_state: LimitState,
    parameters: ParameterSpecs,
    *,
    n_per_level: int = 1000,
    seed: int = 0,
    max_levels: int = 50,
    n_components: int = 1,
    cov_target: float = 1.5,
) -> xr.Dataset:
    """Failure probability ``P[g(X) <= 0]`` by cross-entropy importance sampling.

    Improved cross-entropy method (iCE, Papaioannou et al. 2019) with a
    Gaussian-mixture sampling density in standard-normal space (Kurtz & Song
    2013; weighted-EM update as in Geyer et al. 2019). The classical multilevel
    CE (Rubinstein & Kroese 2004) fits each density to the ``rho N`` elite
    samples below a quantile threshold; its likelihood-ratio weights
    degenerate and the fitted covariance collapses (it stalls short of
    ``g = 0`` even for a linear limit state in a few dimensions), so iCE's
    smooth version is used instead: the intermediate targets are
    ``phi(u) Phi(-g(u) / sigma_t)`` with decreasing smoothing widths
    ``sigma_t`` (units of g), and each density is fitted to *all* ``N``
    samples of the iteration with weights ``Phi(-g / sigma_t) phi(u) / h(u)``.

    Iteration ``t`` draws ``N = n_per_level`` samples from ``h_t`` (``h_0`` =
    N(0, I)). It stops when the CoV of ``1{g <= 0} / Phi(-g / sigma_t)`` is at
    most ``cov_target``; otherwise ``sigma_{t+1} < sigma_t`` is chosen so that
    the CoV of ``Phi(-g / sigma_{t+1}) / Phi(-g / sigma_t)`` equals
    ``cov_target``, and ``h_{t+1}`` is the weighted maximum-likelihood mixture.
    The last iteration's samples give ``P = mean(1{g <= 0} phi(u) / h_T(u))``;
    they are independent of ``h_T``'s fit, so the estimator is unbiased and
    its CoV is the sample one, ``cov = std(1{g <= 0} w) / (sqrt(N) P)``.

    A series system with ``m`` separate failure modes (e.g. the four-branch
    system) needs ``n_components >= m`` so that a component can settle on
    each design point. Gaussian densities degrade with the dimension (the
    weights collapse beyond a few tens of dimensions, Papaioannou et al.
    2019) and suit failure domains made of a few lobes, not e.g. the outside
    of a hypersphere; use :func:`subset_simulation` there.

    Parameters
    ----------
    limit_state : callable
        As in :func:`subset_simulation`; called once per iteration with
        ``n = N`` samples.
    parameters : mapping of str to chaospy.Distribution or mapping
        As in :func:`subset_simulation`.
    n_per_level : int, optional
        Samples per iteration ``N``; at least ``n_components * (D + 1) * 10``.
    seed : int, optional
        Non-negative seed of the :class:`numpy.random.Generator`.
    max_levels : int, optional
        Largest number of iterations (>= 1). If the stopping criterion is not
        met at the last one, a RuntimeWarning is issued, that iteration's
        samples still give the (unbiased but noisy) estimate and
        ``attrs['converged'] = 0``.
    n_components : int, optional
        Number ``K >= 1`` of mixture components (1: single Gaussian with full
        covariance).
    cov_target : float, optional
        Target CoV ``delta*`` of the intermediate weights, in (0, 10]; 1.5 as
        recommended by Papaioannou et al. (2019).

    Returns
    -------
    xarray.Dataset
        Scalars ``probability``, ``cov``, ``ci_lower``, ``ci_upper`` (95 %,
        lognormal rule of the module docstring), ``n_calls`` (``N`` times the
        number of iterations), ``effective_sample_size`` (Kish ESS of the
        failure samples' weights); over dimension ``level`` (CE iteration,
        coordinate ``0 .. T - 1``): ``threshold`` (the smoothing width
        ``sigma_t`` the iteration's density was fitted for, in units of g:
        iCE's counterpart of subset simulation's thresholds; +inf for
        ``h_0``, 0 for the last iteration, whose estimate uses the indicator),
        ``conditional_probability`` (fraction of the iteration's samples,
        drawn from ``h_t``, with ``g <= 0``) and ``n_components`` (mixture
        components of ``h_t``). Attributes as :func:`subset_simulation`'s plus
        ``n_components_requested`` and ``cov_target``.

    Raises
    ------
    ConfigError
        If ``n_per_level`` is too small for the mixture, ``cov_target`` is
        out of range, ``seed``/``max_levels``/``n_components`` are not valid
        integers, ``limit_state`` is not callable or a parameter spec is
        invalid.
    InputError
        As :func:`subset_simulation`.

    References
    ----------
    Papaioannou, I., Geyer, S., Straub, D. (2019). Improved cross entropy-based
    importance sampling with a flexible mixture model. Reliability Engineering
    & System Safety 191, 106564. Kurtz, N., Song, J. (2013). Structural
    Safety 42, 35-44. Rubinstein, R. Y., Kroese, D. P. (2004). The
    Cross-Entropy Method. Springer. Geyer, S., Papaioannou, I., Straub, D.
    (2019). Structural Safety 76, 15-27.
    """
    seed = _check_int(seed, "seed", minimum=0)
    max_levels = _check_int(max_levels, "max_levels", minimum=1)
    n_components = _check_int(n_components, "n_components", minimum=1)
    ok = (
        not isinstance(cov_target, bool)
        and isinstance(cov_target, numbers.Real)
        and 0.0 < float(cov_target) <= 10.0
    )
    if not ok:
        raise ConfigError(f"cov_target: got {cov_target!r}; must be a real number in (0, 10]")
    cov_target = float(cov_target)
    _check_callable(limit_state)
    space = _space(parameters)
    dim = space.dim
    n_min = 10 * n_components * (dim + 1)
    n = _check_int(n_per_level, "n_per_level", minimum=2)
    if n < n_min:
        raise ConfigError(
            f"n_per_level: got {n}; fitting {n_components} Gaussian components in {dim} "
            f"dimensions needs n_per_level >= 10 * n_components * (D + 1) = {n_min}"
        )
    rng = np.random.default_rng(seed)
    mix = _Mixture(np.ones(1), np.zeros((1, dim)), np.eye(dim)[None])
    fitted = False
    sigma = math.inf
    sigmas: list[float] = []
    fractions: list[float] = []
    live: list[float] = []
    converged = 1
    n_calls = 0
    for it in range(max_levels):
        u = mix.sample(rng, n)
        g = _evaluate(limit_state, space, u, _Batch(n_calls, f"cross-entropy iteration {it}"))
        n_calls += n
        log_w = _std_normal_logpdf(u) - mix.logpdf(u)
        fail = g <= 0.0
        sigmas.append(sigma)
        fractions.append(float(np.mean(fail)))
        live.append(float(mix.weights.size))
        log_prev = np.zeros(n) if math.isinf(sigma) else scipy.special.log_ndtr(-g / sigma)
        stop_cov = _log_ratio_cov(np.where(fail, -log_prev, -np.inf)) if np.any(fail) else math.inf
        if stop_cov <= cov_target or it == max_levels - 1:
            if stop_cov > cov_target:
                converged = 0
                _warn_not_converged("cross_entropy_is", max_levels, sigma)
            sigmas[-1] = 0.0
            break
        sigma = _next_sigma(g, log_prev, sigma, cov_target)
        lw = scipy.special.log_ndtr(-g / sigma) + log_w
        w = np.exp(lw - lw.max())
        mix = _fit_mixture(u, w / w.sum(), mix if fitted else None, n_components, rng)
        fitted = True

    terms = np.where(fail, np.exp(log_w), 0.0)
    probability = float(terms.mean())
    if probability > 0:
        cov = float(terms.std(ddof=1) / (math.sqrt(n) * probability))
        wf = terms[fail]
        ess = float(wf.sum() ** 2 / np.sum(wf**2))
    else:
        cov, ess = math.nan, 0.0
    return _result(
        probability=probability,
        cov=cov,
        n_calls=n_calls,
        thresholds=sigmas,
        cond_probs=fractions,
        level_long_name="cross-entropy iteration",
        cond_long_name="fraction of the iteration's samples (drawn from its sampling density) with g <= 0",
        extra_scalars={
            "effective_sample_size": (ess, "Kish effective sample size of the failure samples' importance weights", "1"),
        },
        extra_levels={
            "n_components": (live, "number of Gaussian components of the iteration's sampling density", "1"),
        },
        attrs={
            "method": CE_METHOD,
            "n_per_level": n,
            "seed": seed,
            "max_levels": max_levels,
            "n_components_requested": n_components,
            "cov_target": cov_target,
            "converged": converged,
            "parameters": json.dumps(list(space.dists)),
            "threshold_note": "threshold = smoothing width sigma_t of the iCE target phi(u) Phi(-g/sigma_t), units of g",
            "cov_note": "sample CoV of the importance-sampling estimator (independent samples)",
            "ci_note": _CI_NOTE,
        },
    )  # fmt: skip
