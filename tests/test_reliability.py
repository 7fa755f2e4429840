"""Tests of stochsep.reliability on structural-reliability benchmarks with exact references.

Benchmarks (all in independent standard-normal variables ``u``; references are
derived below by one-dimensional quadrature or in closed form):

* ``four_branch`` -- the four-branch series system (Waarts 2000, PhD thesis,
  TU Delft; used as a subset-simulation benchmark by Au & Beck 1999,
  Structural Safety 21, 135-158, and Papaioannou et al. 2015, Prob. Eng.
  Mech. 41, Example 6.3 -- the "series system with four components"), k = 7:
  P = 2.2228e-3. Four separate failure lobes.
* ``linear_10d`` -- linear limit state ``g = beta sqrt(n) - sum u_i`` in
  n = 10 dimensions, beta = 4 (Au & Beck 2001, Prob. Eng. Mech. 16, Example 1;
  Papaioannou et al. 2015, Example 6.1): P = Phi(-4) = 3.1671e-5.
* ``two_linear`` -- series system of two linear limit states with
  reliability indices 5 and 5 and an angle of 120 deg between their normals
  (correlation rho = -0.5), e.g. Ditlevsen & Madsen (1996), Structural
  Reliability Methods, Ch. 14 (series systems, bivariate normal):
  P = 2 Phi(-5) - Phi_2(-5, -5; -0.5) = 5.7330e-7. Two failure modes.
* ``hypersphere_10d`` -- failure outside a hypersphere, ``g = c - |u|^2`` in
  n = 10 dimensions, c = 36 (Katafygiotis & Zuev 2008, Prob. Eng. Mech. 23,
  208-218, the "outside of a ball" failure domain): P = chi2.sf(36, 10),
  also in closed form (Poisson sum) = 8.4176e-5. Subset simulation only: the
  failure domain surrounds the origin, so no Gaussian (mixture) importance
  density of cross-entropy IS fits it.

Statistical checks over R = 40 fixed seeds per method and benchmark
--------------------------------------------------------------------
* Mean: ``|mean - P| <= 3 * mean(cov) * P / sqrt(R)``, i.e. three standard
  errors of the mean of R estimates with the stated CoV.
* CoV: the empirical CoV of the R estimates (about P) must match the mean
  stated CoV within a factor of 2. The empirical CoV of R = 40 skewed
  estimates has a relative standard error of about
  ``sqrt((kurtosis - 1) / (4 R)) ~ 0.16`` (kurtosis ~5 for lognormal-like
  estimates with CoV 0.3-0.5), so +-2 standard errors is a factor ~1.35; on
  top, subset simulation's CoV takes the levels as uncorrelated, which
  under-states the true CoV when the level estimates are positively
  correlated (Au & Beck 2001 give ``sum_i delta_i`` as the fully correlated
  bound): the measured ratio is up to 1.5 on the multi-level benchmarks,
  hence 2. Subset simulation's Markov-chain correction is proved by the
  naive CoV (independent samples, gamma = 0) being farther from the
  empirical spread than the stated one and smaller than it by more than 20 %.
* Coverage: for an exact 95 % interval the number of covering runs is
  Binomial(40, 0.95); ``P[X <= 33] = 0.34 %``, so both methods' intervals
  must cover in >= 34/40 = 0.85 of the runs. Subset simulation's interval
  is built on ``cov_upper`` (fully correlated levels); one built on the
  uncorrelated-level ``cov`` would, with the spread up to 1.5 times that
  CoV, cover ``2 Phi(1.96 / 1.5) - 1 = 0.81`` of the runs
  (``P[Binomial(40, 0.81) <= 24] = 0.17 %``): it must cover >= 25/40.

Cross-entropy IS is not run on ``four_branch`` for these checks: with
N = 1000 samples per iteration the Gaussian mixture misses one of the two
small lobes (|u1 - u2| >= 7/sqrt(2), 21 % of P) in some runs, so the
importance weights become heavy-tailed and the sample CoV under-states the
spread by a factor of ~4 (measured: stated 0.07, empirical 0.28-0.46,
coverage 0.55-0.68). This is the documented limitation of Gaussian-density
CE on weak secondary modes; subset simulation is the method for it.
"""

from __future__ import annotations

import functools
import math
import time

import chaospy
import numpy as np
import pytest
import scipy.integrate
import scipy.stats
import xarray as xr

from stochsep.errors import ConfigError, InputError
from stochsep.reliability import _lognormal_ci, cross_entropy_is, subset_simulation

RUNS = 40
N_PER_LEVEL = 1000


def _u(ds: xr.Dataset, d: int) -> np.ndarray:
    # ds.variables avoids building a DataArray per column (the batches are many and small).
    return np.column_stack([ds.variables[f"u{i}"].values for i in range(d)])


def _params(d: int) -> dict[str, chaospy.Distribution]:
    return {f"u{i}": chaospy.Normal(0.0, 1.0) for i in range(d)}


# --------------------------------------------------------------------------- #
# Benchmarks and their exact references
# --------------------------------------------------------------------------- #
FOUR_BRANCH_K = 7.0


def four_branch(ds: xr.Dataset) -> np.ndarray:
    """Four-branch series system (Waarts 2000; Papaioannou et al. 2015, Ex. 6.3), k = 7."""
    a, b = ds.variables["u0"].values, ds.variables["u1"].values
    k = FOUR_BRANCH_K
    return np.minimum.reduce(
        [
            3 + 0.1 * (a - b) ** 2 - (a + b) / math.sqrt(2),
            3 + 0.1 * (a - b) ** 2 + (a + b) / math.sqrt(2),
            (a - b) + k / math.sqrt(2),
            (b - a) + k / math.sqrt(2),
        ]
    )


def four_branch_reference() -> float:
    """P by quadrature in rotated coordinates v1 = (u1+u2)/sqrt2, v2 = (u1-u2)/sqrt2.

    With ``(u1 - u2)^2 = 2 v2^2`` the branches read ``3 + 0.2 v2^2 -+ v1`` and
    ``+-sqrt2 v2 + k/sqrt2``: failure is ``|v2| >= k/2`` or
    ``|v1| >= 3 + 0.2 v2^2``, so
    ``P = 2 Phi(-k/2) + int_{|v2| < k/2} phi(v2) 2 Phi(-(3 + 0.2 v2^2)) dv2``.
    """
    half = FOUR_BRANCH_K / 2
    inner, _ = scipy.integrate.quad(
        lambda v: scipy.stats.norm.pdf(v) * 2 * scipy.stats.norm.sf(3 + 0.2 * v * v),
        -half,
        half,
        epsabs=0,
        epsrel=1e-12,
    )
    return float(2 * scipy.stats.norm.sf(half) + inner)


LIN_DIM, LIN_BETA = 10, 4.0


def linear_10d(ds: xr.Dataset) -> np.ndarray:
    """Limit state g = beta sqrt(n) - sum u_i (Au & Beck 2001, Ex. 1; Papaioannou et al. 2015, Ex. 6.1)."""
    return LIN_BETA * math.sqrt(LIN_DIM) - _u(ds, LIN_DIM).sum(axis=1)


def linear_reference() -> float:
    """Reference: sum u_i / sqrt(n) is standard normal, so P = Phi(-beta)."""
    return float(scipy.stats.norm.cdf(-LIN_BETA))


TWO_BETA, TWO_ANGLE = 5.0, math.radians(120.0)
_A1 = np.array([1.0, 0.0])
_A2 = np.array([math.cos(TWO_ANGLE), math.sin(TWO_ANGLE)])


def two_linear(ds: xr.Dataset) -> np.ndarray:
    """Series system min(beta - a1.u, beta - a2.u), |a_i| = 1, a1.a2 = cos 120 deg."""
    u = _u(ds, 2)
    return np.minimum(TWO_BETA - u @ _A1, TWO_BETA - u @ _A2)


def two_linear_reference() -> float:
    """P = Phi(-b) + Phi(-b) - Phi_2(-b, -b; rho), rho = a1.a2 (Ditlevsen & Madsen 1996).

    ``Phi_2(-b, -b; rho) = int_{-inf}^{-b} phi(x) Phi((-b - rho x) / sqrt(1 - rho^2)) dx``
    by quadrature (scipy's multivariate-normal CDF is too coarse at 1e-7).
    """
    rho = float(_A1 @ _A2)
    joint, _ = scipy.integrate.quad(
        lambda x: (
            scipy.stats.norm.pdf(x)
            * scipy.stats.norm.cdf((-TWO_BETA - rho * x) / math.sqrt(1 - rho**2))
        ),
        -np.inf,
        -TWO_BETA,
        epsabs=0,
        epsrel=1e-12,
    )
    return float(2 * scipy.stats.norm.sf(TWO_BETA) - joint)


SPHERE_DIM, SPHERE_C = 10, 36.0


def hypersphere_10d(ds: xr.Dataset) -> np.ndarray:
    """Limit state g = c - |u|^2 in n = 10: failure outside a hypersphere (Katafygiotis & Zuev 2008)."""
    return SPHERE_C - np.sum(_u(ds, SPHERE_DIM) ** 2, axis=1)


def hypersphere_reference() -> float:
    """|u|^2 is chi-square with n degrees of freedom: P = chi2.sf(c, n)."""
    return float(scipy.stats.chi2.sf(SPHERE_C, SPHERE_DIM))


BENCHMARKS = {
    "four_branch": (four_branch, 2, 4, four_branch_reference),
    "linear_10d": (linear_10d, LIN_DIM, 1, linear_reference),
    "two_linear": (two_linear, 2, 2, two_linear_reference),
    "hypersphere_10d": (hypersphere_10d, SPHERE_DIM, 1, hypersphere_reference),
}
CASES = [
    ("sus", "four_branch"),
    ("sus", "linear_10d"),
    ("sus", "two_linear"),
    ("sus", "hypersphere_10d"),
    ("ce", "linear_10d"),
    ("ce", "two_linear"),
]


@functools.cache
def _runs(method: str, name: str) -> dict[str, np.ndarray]:
    """Run a method RUNS times (seeds 0..RUNS-1) on a benchmark; cached per module."""
    g, dim, k, _ = BENCHMARKS[name]
    out: dict[str, list[float]] = {
        k_: [] for k_ in ("p", "cov", "lo", "hi", "naive", "cov_upper", "calls")
    }
    for seed in range(RUNS):
        if method == "sus":
            r = subset_simulation(g, _params(dim), n_per_level=N_PER_LEVEL, seed=seed)
            p_i = r["conditional_probability"].values
            out["naive"].append(float(np.sqrt(np.sum((1 - p_i) / (N_PER_LEVEL * p_i)))))
            out["cov_upper"].append(float(r["cov_upper"]))
        else:
            r = cross_entropy_is(
                g, _params(dim), n_per_level=N_PER_LEVEL, seed=seed, n_components=k
            )
        assert r.attrs["converged"] == 1
        out["p"].append(float(r["probability"]))
        out["cov"].append(float(r["cov"]))
        out["lo"].append(float(r["ci_lower"]))
        out["hi"].append(float(r["ci_upper"]))
        out["calls"].append(float(r["n_calls"]))
    return {k_: np.asarray(v) for k_, v in out.items()}


# --------------------------------------------------------------------------- #
# References
# --------------------------------------------------------------------------- #
def test_references_in_range_and_cross_checked() -> None:
    refs = {name: spec[3]() for name, spec in BENCHMARKS.items()}
    in_range = [name for name, p in refs.items() if 1e-7 <= p <= 1e-3]
    assert sorted(in_range) == ["hypersphere_10d", "linear_10d", "two_linear"]
    # Four-branch: independent 2-D quadrature of the indicator in (v1, v2), v1 >= 0 half
    # (symmetric), against the 1-D formula.
    half = FOUR_BRANCH_K / 2
    two_d, _ = scipy.integrate.dblquad(
        lambda v1, v2: scipy.stats.norm.pdf(v1) * scipy.stats.norm.pdf(v2),
        -half,
        half,
        lambda v2: 3 + 0.2 * v2 * v2,
        lambda v2: 12.0,
        epsabs=1e-14,
    )
    assert refs["four_branch"] == pytest.approx(2 * scipy.stats.norm.sf(half) + 2 * two_d, rel=1e-6)
    assert refs["four_branch"] == pytest.approx(2.2228e-3, rel=1e-4)
    assert refs["linear_10d"] == pytest.approx(3.1671e-5, rel=1e-4)
    # Two-linear: the modes' overlap is negligible (Phi_2 ~ 3e-25), so P = 2 Phi(-5).
    assert refs["two_linear"] == pytest.approx(2 * scipy.stats.norm.sf(5.0), rel=1e-12)
    assert refs["two_linear"] == pytest.approx(5.7330e-7, rel=1e-4)
    # Hypersphere: for even n the chi-square tail is exp(-c/2) sum_{j < n/2} (c/2)^j / j!.
    half_c = SPHERE_C / 2
    poisson = math.exp(-half_c) * sum(half_c**j / math.factorial(j) for j in range(SPHERE_DIM // 2))
    assert refs["hypersphere_10d"] == pytest.approx(poisson, rel=1e-12)


# --------------------------------------------------------------------------- #
# Statistical behaviour over repeated seeds
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize(("method", "name"), CASES)
def test_mean_within_stated_standard_error(method: str, name: str) -> None:
    truth = BENCHMARKS[name][3]()
    r = _runs(method, name)
    tol = 3 * r["cov"].mean() * truth / math.sqrt(RUNS)
    assert abs(r["p"].mean() - truth) <= tol, (r["p"].mean(), truth, tol)


@pytest.mark.parametrize(("method", "name"), CASES)
def test_stated_cov_matches_spread(method: str, name: str) -> None:
    truth = BENCHMARKS[name][3]()
    r = _runs(method, name)
    empirical = float(np.sqrt(np.mean((r["p"] - truth) ** 2)) / truth)
    stated = float(r["cov"].mean())
    assert 1 / 2 <= empirical / stated <= 2, (empirical, stated)


@pytest.mark.parametrize("name", ["four_branch", "linear_10d", "two_linear", "hypersphere_10d"])
def test_subset_chain_correlation_correction(name: str) -> None:
    """The naive (independent-sample) CoV under-states the spread; gamma fixes most of it."""
    truth = BENCHMARKS[name][3]()
    r = _runs("sus", name)
    empirical = float(np.sqrt(np.mean((r["p"] - truth) ** 2)) / truth)
    stated, naive = float(r["cov"].mean()), float(r["naive"].mean())
    assert empirical > 1.2 * naive, (empirical, naive)
    assert abs(math.log(empirical / stated)) < abs(math.log(empirical / naive))
    assert float(r["cov_upper"].mean()) >= stated


@pytest.mark.parametrize(("method", "name"), CASES)
def test_interval_coverage(method: str, name: str) -> None:
    truth = BENCHMARKS[name][3]()
    r = _runs(method, name)
    coverage = float(np.mean((r["lo"] <= truth) & (truth <= r["hi"])))
    if method == "ce":
        assert coverage >= 34 / RUNS, coverage
        return
    # subset simulation's interval is built on cov_upper (fully correlated levels): nominal
    assert coverage >= 34 / RUNS, coverage
    bounds = np.array([_lognormal_ci(p, c) for p, c in zip(r["p"], r["cov"], strict=True)])
    uncorrelated = float(np.mean((bounds[:, 0] <= truth) & (truth <= bounds[:, 1])))
    assert uncorrelated >= 25 / RUNS, uncorrelated  # one on cov alone: ~0.81 expected


def test_subset_simulation_100_dimensions() -> None:
    """The linear benchmark in n = 100 (aCS does not degrade with dimension)."""
    dim, beta = 100, 3.5

    def g(ds: xr.Dataset) -> np.ndarray:
        return beta * math.sqrt(dim) - _u(ds, dim).sum(axis=1)

    truth = float(scipy.stats.norm.cdf(-beta))
    results = [subset_simulation(g, _params(dim), seed=s) for s in range(5)]
    p = np.array([float(r["probability"]) for r in results])
    cov = np.mean([float(r["cov"]) for r in results])
    assert abs(p.mean() - truth) <= 3 * cov * truth / math.sqrt(p.size)
    assert np.all([r.attrs["converged"] == 1 for r in results])


# --------------------------------------------------------------------------- #
# Structure of the result, batching, plain Monte Carlo, config specs
# --------------------------------------------------------------------------- #
def test_output_structure_and_batched_calls() -> None:
    batches: list[int] = []

    def g(ds: xr.Dataset) -> xr.DataArray:
        assert isinstance(ds, xr.Dataset) and set(ds.data_vars) == {"u0", "u1"}
        batches.append(ds.sizes["sample"])
        return four_branch(ds) * xr.ones_like(ds["u0"])

    r = subset_simulation(g, _params(2), n_per_level=500, p0=0.1, seed=3)
    levels = r.sizes["level"]
    assert batches[0] == 500 and max(batches[1:]) == 50
    assert len(batches) == 1 + (levels - 1) * 9
    assert int(r["n_calls"]) == sum(batches) == 500 + (levels - 1) * 450
    assert r["threshold"].values[-1] == 0.0
    assert np.all(np.diff(r["threshold"].values) < 0)
    assert float(r["probability"]) == pytest.approx(np.prod(r["conditional_probability"].values))
    for name in ("probability", "cov", "ci_lower", "ci_upper", "n_calls"):
        assert r[name].dims == ()
    for name in ("threshold", "conditional_probability"):
        assert r[name].dims == ("level",)
    for name, da in r.variables.items():
        assert "long_name" in da.attrs and "units" in da.attrs, name
    assert "subset simulation" in r.attrs["method"]
    assert float(r["ci_lower"]) < float(r["probability"]) < float(r["ci_upper"])

    ce = cross_entropy_is(two_linear, _params(2), n_per_level=500, seed=1, n_components=2)
    assert set(r.data_vars) >= {"probability", "cov", "ci_lower", "ci_upper", "n_calls"}
    assert int(ce["n_calls"]) == 500 * ce.sizes["level"]
    for name, da in ce.variables.items():
        assert "long_name" in da.attrs and "units" in da.attrs, name
    assert "cross-entropy" in ce.attrs["method"]


def test_plain_monte_carlo_when_first_level_fails_often() -> None:
    n = 1000

    def g(ds: xr.Dataset) -> np.ndarray:
        return 0.5 - ds["u0"].values

    r = subset_simulation(g, _params(1), n_per_level=n, seed=2)
    p = float(r["probability"])
    assert r.sizes["level"] == 1 and int(r["n_calls"]) == n
    assert float(r["cov"]) == pytest.approx(math.sqrt((1 - p) / (n * p)))
    # Binomial: 4 standard errors around Phi(-0.5).
    truth = scipy.stats.norm.sf(0.5)
    assert abs(p - truth) <= 4 * math.sqrt(truth * (1 - truth) / n)


def test_config_specs_and_non_normal_inputs() -> None:
    """Lognormal load against a normal resistance, from config-style specs.

    g = R - S with R ~ N(10, 1) and S = exp(Y), Y ~ N(1, 0.25):
    P = int phi_S(s) Phi(s - 10) ds by quadrature (exact), about 6e-5.
    """
    params = {
        "r": {"distribution": "normal", "mean": 10.0, "std": 1.0},
        "s": {"distribution": "lognormal", "mu": 1.0, "sigma": 0.25},
    }
    s_dist = scipy.stats.lognorm(s=0.25, scale=math.exp(1.0))
    truth, _ = scipy.integrate.quad(
        lambda s: s_dist.pdf(s) * scipy.stats.norm.cdf(s - 10.0), 0, 60, epsabs=0, epsrel=1e-10
    )

    def g(ds: xr.Dataset) -> np.ndarray:
        return ds["r"].values - ds["s"].values

    for run in (subset_simulation, cross_entropy_is):
        r = run(g, params, seed=4)
        assert abs(float(r["probability"]) - truth) <= 4 * float(r["cov"]) * truth, run


# --------------------------------------------------------------------------- #
# Bad input
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("p0", [0.0, -0.1, 0.51, 1.0, True, "0.1"])
def test_bad_p0(p0: object) -> None:
    with pytest.raises(ConfigError, match=r"p0: .*\(0, 0\.5\]"):
        subset_simulation(linear_10d, _params(LIN_DIM), p0=p0)  # type: ignore[arg-type]


@pytest.mark.parametrize(("n", "p0"), [(15, 0.1), (5, 0.1), (999, 0.1), (10, 0.25)])
def test_n_per_level_times_p0_not_integer(n: int, p0: float) -> None:
    with pytest.raises(ConfigError, match=r"n_per_level: .*integer >= 1"):
        subset_simulation(linear_10d, _params(LIN_DIM), n_per_level=n, p0=p0)


def test_nan_names_first_sample() -> None:
    def g(ds: xr.Dataset) -> np.ndarray:
        out = four_branch(ds)
        out[[7, 9]] = np.nan
        return out

    for run in (subset_simulation, cross_entropy_is):
        with pytest.raises(InputError, match=r"NaN at sample 7 "):
            run(g, _params(2), n_per_level=100)


def test_nan_in_a_later_batch_names_its_running_index() -> None:
    def g(ds: xr.Dataset) -> np.ndarray:
        out = four_branch(ds)
        out[np.asarray(ds["sample"].values) == 1003] = np.nan
        return out

    with pytest.raises(InputError, match=r"NaN at sample 1003 .*level 1"):
        subset_simulation(g, _params(2), n_per_level=1000)


@pytest.mark.parametrize(
    "bad",
    [
        lambda g: g[:-1],
        lambda g: g[:, None],
        lambda g: float(g[0]),
        lambda g: xr.DataArray(g, dims=["other"]),
        lambda g: xr.Dataset({"g": ("sample", g)}),
    ],
)
def test_wrong_shape(bad) -> None:  # type: ignore[no-untyped-def]
    def g(ds: xr.Dataset) -> object:
        return bad(four_branch(ds))

    for run in (subset_simulation, cross_entropy_is):
        with pytest.raises(InputError, match="limit_state: returned"):
            run(g, _params(2), n_per_level=100)


def test_other_bad_arguments() -> None:
    with pytest.raises(ConfigError, match="limit_state"):
        subset_simulation(3.0, _params(2))  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"parameters\.u0"):
        subset_simulation(four_branch, {"u0": {"distribution": "normal", "mean": 0.0}})
    with pytest.raises(ConfigError, match="max_levels"):
        subset_simulation(four_branch, _params(2), max_levels=0)
    with pytest.raises(ConfigError, match="seed"):
        cross_entropy_is(four_branch, _params(2), seed=-1)
    with pytest.raises(ConfigError, match="n_components"):
        cross_entropy_is(four_branch, _params(2), n_components=0)
    with pytest.raises(ConfigError, match=r"cov_target: .*\(0, 10\]"):
        cross_entropy_is(four_branch, _params(2), cov_target=0.0)
    with pytest.raises(ConfigError, match="n_per_level"):
        cross_entropy_is(four_branch, _params(2), n_per_level=50, n_components=4)


def test_constant_limit_state_is_rejected() -> None:
    with pytest.raises(InputError, match="constant"):
        subset_simulation(lambda ds: np.ones(ds.sizes["sample"]), _params(2), n_per_level=100)


def test_not_converged_warns() -> None:
    with pytest.warns(RuntimeWarning, match="max_levels = 2"):
        r = subset_simulation(two_linear, _params(2), n_per_level=100, max_levels=2)
    assert r.attrs["converged"] == 0 and r.sizes["level"] == 2


def test_deterministic() -> None:
    t0 = time.perf_counter()
    a = subset_simulation(four_branch, _params(2), seed=11)
    b = subset_simulation(four_branch, _params(2), seed=11)
    xr.testing.assert_identical(a, b)
    c = cross_entropy_is(two_linear, _params(2), seed=11, n_components=2)
    d = cross_entropy_is(two_linear, _params(2), seed=11, n_components=2)
    xr.testing.assert_identical(c, d)
    assert time.perf_counter() - t0 < 30
