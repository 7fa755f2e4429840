"""Tests of stochsep.indicator against analytic truth.

Synthetic outcome
-----------------
``x1, x2, x3 ~ U(0, 1)`` independent, impact ``I = 1{x1 + a x2 > c}`` with
``a = 0.1``. For ``a <= c <= 1``, ``P(I) = 1 - c + a / 2``; ``c = 0.85`` gives
``p = 0.2``. ``x3`` is inert. Given ``x1 = s`` the impact probability is
``g(s) = clip((s - (c - a)) / a, 0, 1)``; given ``x2 = u`` it is
``h(u) = 1 - c + a u``. The conditional densities of an input given impact /
given clear are ``g / p`` and ``(1 - g) / (1 - p)``, so the population KS
distance between them is reached where ``g = p`` (closed forms in
:func:`ks_truth_x1` / :func:`ks_truth_x2`, cross-checked by numerical
integration).

Tolerances
----------
KS (Dvoretzky-Kiefer-Wolfowitz, Massart's constant): conditional on the class
sizes ``n1`` (impacts) and ``n0`` (clear), each class is an i.i.d. sample of its
conditional law, and ``P(sup|F_n - F| > eps) <= 2 exp(-2 n eps^2)``. With a
total failure probability ``ALPHA = 1e-6`` split over the two classes,
``|D_hat - D| <= eps(n1) + eps(n0)``, ``eps(n) = sqrt(ln(4 / ALPHA) / (2 n))``.

PAWN of a 0/1 output: the KS distance of slice ``s`` is ``|p_hat_s - p_hat|``.
For an inert input the slice counts are Binomial(n_s, p) and, by Hoeffding over
the ``S`` slices and the whole sample, every slice value (hence the median) is
below ``eps(n_s) + eps(N)`` with ``eps(n) = sqrt(ln(2 (S + 1) / ALPHA) / (2 n))``.

Sobol': as tests/test_sensitivity.py, ``K_SIGMA = 4`` standard errors with the
standard error taken as SALib's 95 % bootstrap half-width / 1.96.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import scipy.stats
import xarray as xr

from stochsep import indicator as ind
from stochsep import sensitivity as sa
from stochsep.errors import ConfigError, InputError

# --------------------------------------------------------------------------- #
# Synthetic outcome and its analytic truth
# --------------------------------------------------------------------------- #
N = 20_000  # Monte Carlo samples of the synthetic study
SEED = 20_240_611  # fixed, not tuned
A = 0.1
P_IMPACT = 0.2
C = 1.0 - P_IMPACT + A / 2.0  # 0.85
ALPHA = 1e-6
Z95 = scipy.stats.norm.ppf(0.975)
K_SIGMA = 4.0


def impact_of(x1: np.ndarray, x2: np.ndarray) -> np.ndarray:
    return x1 + A * x2 > C


@pytest.fixture(scope="module")
def study() -> tuple[xr.Dataset, np.ndarray]:
    rng = np.random.default_rng(SEED)
    x = rng.random((N, 3))
    samples = xr.Dataset(
        {f"x{i + 1}": ("sample", x[:, i]) for i in range(3)},
        coords={"sample": np.arange(N)},
    )
    return samples, impact_of(x[:, 0], x[:, 1])


def ks_truth_x1(p: float = P_IMPACT, a: float = A, c: float = C) -> float:
    """``sup_t F(x1 | clear) - F(x1 | impact)``, reached at ``g(t*) = p``.

    ``t* = c - a + a p``; ``G(t*) = int_0^t* g = a p^2 / 2``;
    ``D = (t* - G) / (1 - p) - G / p = (p t* - G) / (p (1 - p))`` (= 0.95).
    """
    t = c - a + a * p
    g_int = a * p**2 / 2.0
    return (p * t - g_int) / (p * (1.0 - p))


def ks_truth_x2(p: float = P_IMPACT, a: float = A, c: float = C) -> float:
    """Same for x2: ``h(u*) = p`` at ``u* = (p - (1 - c)) / a``; D = 0.078125 here."""
    u = (p - (1.0 - c)) / a
    f_clear = (c * u - a * u**2 / 2.0) / (1.0 - p)
    f_impact = ((1.0 - c) * u + a * u**2 / 2.0) / p
    return f_clear - f_impact


def ks_numerical(prob_given: np.ndarray, grid: np.ndarray) -> float:
    """KS distance from the impact probability on a fine grid of a U(0,1) input."""
    step = np.diff(grid)
    cum_imp = np.concatenate([[0.0], np.cumsum((prob_given[1:] + prob_given[:-1]) / 2 * step)])
    cum_all = grid - grid[0]
    p = cum_imp[-1]
    f_imp = cum_imp / p
    f_clear = (cum_all - cum_imp) / (1.0 - p)
    return float(np.max(np.abs(f_clear - f_imp)))


def dkw_eps(n: int, n_events: int = 2) -> float:
    return math.sqrt(math.log(2 * n_events / ALPHA) / (2 * n))


def test_ks_truth_closed_form_matches_numerical_integration() -> None:
    grid = np.linspace(0.0, 1.0, 400_001)
    g = np.clip((grid - (C - A)) / A, 0.0, 1.0)
    h = 1.0 - C + A * grid
    assert ks_truth_x1() == pytest.approx(0.95, abs=1e-12)
    assert ks_truth_x2() == pytest.approx(0.078125, abs=1e-12)
    assert ks_numerical(g, grid) == pytest.approx(ks_truth_x1(), abs=1e-6)
    assert ks_numerical(h, grid) == pytest.approx(ks_truth_x2(), abs=1e-6)


# --------------------------------------------------------------------------- #
# Monte Carlo filtering
# --------------------------------------------------------------------------- #
def test_mc_filtering_ranks_and_matches_population_ks(study) -> None:
    samples, impact = study
    res = ind.mc_filtering(samples, impact)
    n1, n0 = int(res["n_impacts"]), int(res["n_clear"])
    assert n1 + n0 == N and n1 == int(impact.sum())
    assert abs(n1 / N - P_IMPACT) < 4 * math.sqrt(P_IMPACT * (1 - P_IMPACT) / N)
    ks = res["ks_statistic"].to_series()
    pv = res["ks_pvalue"].to_series()
    assert list(ks.sort_values(ascending=False).index) == ["x1", "x2", "x3"]
    tol = dkw_eps(n1) + dkw_eps(n0)
    assert abs(ks["x1"] - ks_truth_x1()) <= tol
    assert abs(ks["x2"] - ks_truth_x2()) <= tol
    assert ks["x3"] <= tol  # population value 0
    assert pv["x1"] < 0.01 and pv["x2"] < 0.01
    assert pv["x3"] >= 0.01  # inert: not significant at 1 % for this fixed seed
    for name in ("ks_statistic", "ks_pvalue", "n_impacts", "n_clear"):
        assert res[name].attrs["units"] == "1" and res[name].attrs["long_name"]


def test_mc_filtering_indicator_by_name_or_aligned_dataarray(study) -> None:
    samples, impact = study
    with_var = samples.assign(impact=("sample", impact.astype(np.int8)))
    by_name = ind.mc_filtering(with_var, "impact")
    assert list(by_name["parameter"].values) == ["x1", "x2", "x3"]  # indicator excluded
    assert by_name.attrs["indicator"] == "impact"
    perm = np.random.default_rng(1).permutation(N)
    shuffled = xr.DataArray(impact[perm], dims="sample", coords={"sample": perm}, name="hit")
    by_da = ind.mc_filtering(samples, shuffled, ["x2", "x1"])
    ref = ind.mc_filtering(samples, impact)
    assert list(by_da["parameter"].values) == ["x2", "x1"]
    xr.testing.assert_allclose(
        by_da["ks_statistic"], ref["ks_statistic"].sel(parameter=["x2", "x1"])
    )


# --------------------------------------------------------------------------- #
# PAWN
# --------------------------------------------------------------------------- #
def test_pawn_binary_ranks_and_exact_median_for_x1(study) -> None:
    samples, impact = study
    S = 10
    res = ind.pawn(samples, impact, S=S)
    med = res["pawn_median"].to_series()
    assert list(med.sort_values(ascending=False).index) == ["x1", "x2", "x3"]
    # Slices 1..7 of x1 lie below the empirical 0.7-quantile < c - a = 0.75, where
    # no impact is possible: each has KS |0 - p_hat| = p_hat, and 7 of 10 equal
    # values fix the median.
    assert med["x1"] == pytest.approx(impact.mean(), abs=1e-12)
    assert med["x3"] <= dkw_eps(N // S, S + 1) + dkw_eps(N, S + 1)
    for name in ("pawn_minimum", "pawn_mean", "pawn_maximum", "pawn_cv", "pawn_stdev"):
        assert np.isfinite(res[name].values).all()
    assert (res["pawn_minimum"] <= res["pawn_median"]).all()
    assert (res["pawn_median"] <= res["pawn_maximum"]).all()


def test_pawn_continuous_output_ranks(study) -> None:
    samples, _ = study
    clearance = C - (samples.x1 + A * samples.x2)  # a continuous margin, m
    res = ind.pawn(samples, clearance.values, S=10)
    med = res["pawn_median"].to_series()
    assert list(med.sort_values(ascending=False).index) == ["x1", "x2", "x3"]
    # Conditioning x2 on a slice shifts y by at most A against a U(0,1) x1 (density
    # 1), so the population KS of every x2 slice is <= A; add the sampling bound.
    assert med["x2"] <= A + dkw_eps(N // 10, 11) + dkw_eps(N, 11)


def test_pawn_leaves_global_random_state_alone(study) -> None:
    samples, impact = study
    np.random.seed(123)  # noqa: NPY002
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    ind.pawn(samples, impact, S=5, seed=0)
    assert np.array_equal(np.random.get_state()[1], before)  # noqa: NPY002


# --------------------------------------------------------------------------- #
# Sobol' indices of the indicator
# --------------------------------------------------------------------------- #
N_BASE = 1024
UNIFORM2 = {f"x{i}": {"distribution": "uniform", "lower": 0.0, "upper": 1.0} for i in (1, 2)}


@pytest.fixture(scope="module")
def saltelli() -> tuple[xr.Dataset, np.ndarray]:
    design = sa.sobol_design(UNIFORM2, n_base=N_BASE, seed=7)
    return design, (design.x1.values > 0.5)


def test_indicator_sobol_single_active_input(saltelli) -> None:
    design, hit = saltelli
    res = ind.indicator_sobol(design, hit, seed=3)
    assert res.sizes["parameter"] == 2 and int(res["n_impacts"]) + int(res["n_clear"]) == len(hit)
    for k in ("S1", "ST"):
        val = res[f"{k}_indicator"].sel(parameter="x1").item()
        conf = res[f"{k}_indicator_conf"].sel(parameter="x1").item()
        assert 0.0 < conf < 0.2
        assert abs(val - 1.0) <= K_SIGMA * conf / Z95
        # x2 is inert: f(AB_2) = f(A) row by row, so both estimators are exactly 0
        assert res[f"{k}_indicator"].sel(parameter="x2").item() == pytest.approx(0.0, abs=1e-12)
    assert res["S1_indicator"].attrs["units"] == "1"


def test_indicator_sobol_accepts_variable_name(saltelli) -> None:
    design, hit = saltelli
    res = ind.indicator_sobol(design.assign(hit=("sample", hit)), "hit", seed=3)
    ref = ind.indicator_sobol(design, hit, seed=3)
    xr.testing.assert_allclose(res["S1_indicator"], ref["S1_indicator"])


# --------------------------------------------------------------------------- #
# Combined measures, the indicator.nc layout, and the summary
# --------------------------------------------------------------------------- #
def test_indicator_measures_layout_and_netcdf(study, saltelli, tmp_path) -> None:
    samples, impact = study
    design, hit = saltelli
    cases = {
        "door_aft": (samples, impact, (design, hit)),
        "door_fwd": ind.IndicatorCase(samples.isel(sample=slice(0, 5000)), impact[:5000]),
    }
    ds = ind.indicator_measures(cases, ["x1", "x2"], seed=3)
    assert dict(ds.sizes) == {"design": 2, "parameter": 2}
    for name in ind.INDICATOR_VARIABLES:
        assert ds[name].dims == ("design", "parameter")
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
    ref = ind.mc_filtering(samples, impact, ["x1", "x2"])
    np.testing.assert_array_equal(ds["ks_statistic"].sel(design="door_aft"), ref["ks_statistic"])
    assert ds["S1_indicator"].sel(design="door_aft", parameter="x1") > 0.8
    assert np.isnan(ds["S1_indicator"].sel(design="door_fwd")).all()
    assert list(ds["n_sobol_rows"].values) == [N_BASE * 4, 0]
    path = tmp_path / "indicator.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        xr.testing.assert_allclose(back, ds)
        assert ind.indicator_summary(back) == ind.indicator_summary(ds)


def test_indicator_measures_empty_class_gives_nan_and_warns(study) -> None:
    samples, impact = study
    with pytest.warns(RuntimeWarning, match="'safe'.*0 impacting"):
        ds = ind.indicator_measures(
            {"safe": (samples, np.zeros(N, dtype=bool)), "base": (samples, impact)}
        )
    assert np.isnan(ds["ks_statistic"].sel(design="safe")).all()
    assert int(ds["n_impacts"].sel(design="safe")) == 0
    assert np.isfinite(ds["ks_statistic"].sel(design="base")).all()
    assert "No KS statistic is available" in ind.indicator_summary(ds)


def _made_up() -> xr.Dataset:
    """Invented numbers: design A ranks a > b, design B ranks b > a, design C empty."""
    nan = math.nan
    stat = [[0.50, 0.30, 0.05, 0.40], [0.20, 0.60, 0.01, 0.02], [nan] * 4]
    pval = [[1e-10, 1e-5, 1e-4, 0.02], [1e-3, 1e-9, 0.9, 0.5], [nan] * 4]
    fill = np.full((3, 4), 0.1)
    dims = ("design", "parameter")
    return xr.Dataset(
        {
            "ks_statistic": (dims, np.array(stat)),
            "ks_pvalue": (dims, np.array(pval)),
            "pawn_median": (dims, fill),
            "S1_indicator": (dims, fill),
            "ST_indicator": (dims, fill),
            "n_impacts": ("design", [40, 12, 0]),
            "n_clear": ("design", [960, 988, 1000]),
        },
        coords={"design": ["A", "B", "C"], "parameter": ["a", "b", "c", "d"]},
    )


def test_indicator_summary_from_made_up_numbers() -> None:
    text = ind.indicator_summary(_made_up())
    sec_a, sec_b, sec_c = (text.split(f"### Design `{d}`")[1] for d in "ABC")
    sec_a, sec_b = sec_a.split("### Design")[0], sec_b.split("### Design")[0]
    # A: a (0.50) and b (0.30) pass; c is significant but small, d large but p = 0.02
    assert "2 of 4 inputs separate the outcomes, strongest first: `a`, `b`." in sec_a
    assert "| 1 | `a` | 0.500 |" in sec_a and "| 2 | `b` | 0.300 |" in sec_a
    assert "Not separating: `d` (KS 0.400, p 0.02), `c` (KS 0.050, p 0.0001)." in sec_a
    assert "strongest first: `b`, `a`." in sec_b and "40 impacting and 960 clear" in sec_a
    assert "No KS statistic is available" in sec_c
    assert "0.01 level" in text and "at least 0.1" in text
    # thresholds are parameters, not constants
    loose = ind.indicator_summary(_made_up(), alpha=0.05, ks_threshold=0.01)
    assert "4 of 4 inputs separate the outcomes, strongest first: `a`, `d`, `b`, `c`." in loose
    strict = ind.indicator_summary(_made_up(), ks_threshold=0.9)
    assert strict.count("None of the 4 inputs separates the outcomes.") == 2


# --------------------------------------------------------------------------- #
# Error paths
# --------------------------------------------------------------------------- #
def test_mc_filtering_empty_class(study) -> None:
    samples, _ = study
    with pytest.raises(InputError, match=r"indicator \('hit'\): 0 impacting and 20000 clear"):
        ind.mc_filtering(samples.assign(hit=("sample", np.zeros(N))), "hit")
    with pytest.raises(InputError, match="20000 impacting and 0 clear"):
        ind.mc_filtering(samples, np.ones(N, dtype=bool))


def test_mismatched_lengths(study, saltelli) -> None:
    samples, impact = study
    with pytest.raises(InputError, match=r"indicator: got shape \(19999,\).*\(20000,\)"):
        ind.mc_filtering(samples, impact[:-1])
    with pytest.raises(InputError, match="output: got shape"):
        ind.pawn(samples, np.zeros(10))
    bad_ids = xr.DataArray(impact, dims="sample", coords={"sample": np.arange(N) + 1})
    with pytest.raises(InputError, match="sample ids do not match"):
        ind.mc_filtering(samples, bad_ids)
    design, hit = saltelli
    with pytest.raises(InputError, match="indicator: got shape"):
        ind.indicator_sobol(design, hit[:-4])


def test_unknown_parameter_and_indicator_names(study) -> None:
    samples, impact = study
    with pytest.raises(InputError, match="parameters: 'x9' is not a variable"):
        ind.mc_filtering(samples, impact, ["x1", "x9"])
    with pytest.raises(InputError, match="parameters: 'mass' is not a variable"):
        ind.pawn(samples, impact, ["mass"])
    with pytest.raises(InputError, match="indicator: 'impact' is not a variable"):
        ind.mc_filtering(samples, "impact")
    with pytest.raises(ConfigError, match="parameters: got the string"):
        ind.mc_filtering(samples, impact, "x1")
    with pytest.raises(InputError, match="parameter 'x3' is not in the Saltelli design"):
        design = sa.sobol_design(UNIFORM2, n_base=64, seed=1)
        ind.indicator_measures(
            {"d": (samples, impact, (design, design.x1.values > 0.5))}, ["x1", "x3"]
        )


def test_non_binary_indicator(study, saltelli) -> None:
    samples, impact = study
    soft = impact.astype(float)
    soft[17] = 0.5
    with pytest.raises(InputError, match=r"value 0\.5 at sample index 17 is not binary"):
        ind.mc_filtering(samples, soft)
    soft[17] = np.nan
    with pytest.raises(InputError, match="sample index 17 is not binary"):
        ind.mc_filtering(samples, soft)
    with pytest.raises(InputError, match="must be boolean or 0/1"):
        ind.mc_filtering(samples, np.array(["y"] * N))
    design, hit = saltelli
    with pytest.raises(InputError, match="not binary"):
        ind.indicator_sobol(design, hit * 2.0)


def test_bad_settings(study) -> None:
    samples, impact = study
    with pytest.raises(ConfigError, match=r"S: got 1; must be an integer in \[2, 20000\]"):
        ind.pawn(samples, impact, S=1)
    with pytest.raises(ConfigError, match="seed: got -1"):
        ind.pawn(samples, impact, seed=-1)
    y = samples.x1.values.copy()
    y[3] = np.inf
    with pytest.raises(InputError, match="output: non-finite value inf at sample index 3"):
        ind.pawn(samples, y)
    with pytest.raises(ConfigError, match=r"alpha: got 1\.5"):
        ind.indicator_summary(_made_up(), alpha=1.5)
    with pytest.raises(InputError, match="ds: missing"):
        ind.indicator_summary(_made_up().drop_vars("pawn_median"))
    with pytest.raises(InputError, match="cases: got"):
        ind.indicator_measures({})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(RuntimeWarning, match="constant"):
            ind.pawn(samples, np.ones(N))


def test_designs_that_vary_different_inputs_are_summarised_on_their_own_inputs():
    from stochsep.fields import concat

    rng = np.random.default_rng(5)

    def case(names):
        x = {q: rng.uniform(0, 1, 4000) for q in names}
        hit = x["x1"] + 0.1 * x["x2"] > 0.9
        return xr.Dataset({q: ("sample", v) for q, v in x.items()}), hit

    a = ind.indicator_measures({"A": case(["x1", "x2", "x3"])}, seed=1)
    b = ind.indicator_measures({"B": case(["x1", "x2"])}, seed=1)
    both = concat([a, b], "design")
    assert np.isnan(both["ks_statistic"].sel(design="B", parameter="x3"))
    text = ind.indicator_summary(both)
    sec_b = text.split("### Design `B`")[1]
    assert "of 2 inputs separate the outcomes, strongest first: `x1`" in sec_b
    assert "`x3`" not in sec_b and "`x3`" in text.split("### Design `B`")[0]
