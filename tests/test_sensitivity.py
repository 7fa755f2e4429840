"""Tests of stochsep.sensitivity against analytic (published) Sobol' indices.

Tolerances
----------
Sobol' (Saltelli design): each index estimate is a mean over ``n_base`` row
terms, so its standard error is ``sigma = c / sqrt(n_base)`` with a per-index
constant ``c`` (the standard deviation of one row term). SALib's bootstrap
half-width ``conf`` at level 0.95 estimates ``1.96 * sigma``. We allow
``K_SIGMA = 4`` standard errors, i.e. ``tol = 4 * conf / 1.96``
(a 4-sigma bound fails with probability ~6e-5 per index for Monte Carlo; the
scrambled Sobol' sequence converges faster than that, so it is conservative).

PCE: if the surrogate's relative mean-square error is ``eps`` (estimated by the
LOO error), the error of any normalised partial variance is bounded by about
``2 * sqrt(eps) + eps`` (Cauchy-Schwarz on ``V_u(f) - V_u(g)``); we allow
``3 * sqrt(eps_LOO)``.
"""

from __future__ import annotations

import math

import chaospy
import numpoly
import numpy as np
import pytest
import scipy.stats
import xarray as xr

from stochsep import sensitivity as sa
from stochsep.errors import ConfigError, InputError

Z95 = scipy.stats.norm.ppf(0.975)
K_SIGMA = 4.0

# --------------------------------------------------------------------------- #
# Test functions and their published analytic indices
# --------------------------------------------------------------------------- #
ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1
ISHIGAMI_PARAMS = {
    f"x{i}": {"distribution": "uniform", "lower": -math.pi, "upper": math.pi} for i in (1, 2, 3)
}


def ishigami(ds: xr.Dataset) -> xr.Dataset:
    """Ishigami & Homma (1990) function."""
    y = np.sin(ds.x1) + ISHIGAMI_A * np.sin(ds.x2) ** 2 + ISHIGAMI_B * ds.x3**4 * np.sin(ds.x1)
    return xr.Dataset({"y": y})


def ishigami_truth() -> dict[str, np.ndarray | float]:
    """Analytic variances (Sobol' & Levitan 1999; Saltelli et al. 2008, Global SA: The Primer)."""
    a, b, pi = ISHIGAMI_A, ISHIGAMI_B, math.pi
    v1 = 0.5 * (1 + b * pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = 8 * b**2 * pi**8 / 225
    v = a**2 / 8 + b * pi**4 / 5 + b**2 * pi**8 / 18 + 0.5
    return {
        "S1": np.array([v1, v2, 0.0]) / v,
        "ST": np.array([v1 + v13, v2, v13]) / v,
        "S13": v13 / v,
    }


SOBOL_G_A = np.array([0.0, 1.0, 4.5, 9.0, 99.0, 99.0])
SOBOL_G_PARAMS = {
    f"x{i}": {"distribution": "uniform", "lower": 0.0, "upper": 1.0} for i in range(len(SOBOL_G_A))
}


def sobol_g(ds: xr.Dataset) -> xr.Dataset:
    """Sobol' G function: prod_i (|4 x_i - 2| + a_i) / (1 + a_i)."""
    y = 1.0
    for i, a in enumerate(SOBOL_G_A):
        y = y * (np.abs(4 * ds[f"x{i}"] - 2) + a) / (1 + a)
    return xr.Dataset({"g": y})


def sobol_g_truth() -> tuple[np.ndarray, np.ndarray]:
    """V_i = 1 / (3 (1 + a_i)^2); S1 = V_i / V; ST = V_i prod_{j!=i} (1 + V_j) / V."""
    vi = 1.0 / (3.0 * (1.0 + SOBOL_G_A) ** 2)
    v = np.prod(1 + vi) - 1
    st = np.array([vi[i] * np.prod(np.delete(1 + vi, i)) for i in range(len(vi))]) / v
    return vi / v, st


LINEAR_COEFS = {"n": 1.0, "u": 2.0, "t": -1.5, "ln": 3.0, "tn": 0.5}
LINEAR_PARAMS = {
    "n": {"distribution": "normal", "mean": 1.0, "std": 2.0},
    "u": {"distribution": "uniform", "lower": 0.0, "upper": 3.0},
    "t": {"distribution": "triangular", "lower": 0.0, "mode": 1.0, "upper": 4.0},
    "ln": {"distribution": "lognormal", "mu": 0.0, "sigma": 0.25},
    "tn": {"distribution": "truncnormal", "mean": 0.0, "std": 1.0, "lower": -1.0, "upper": 2.0},
}


def linear(ds: xr.Dataset) -> xr.Dataset:
    return xr.Dataset({"y": sum(c * ds[k] for k, c in LINEAR_COEFS.items() if k in ds)})


def linear_truth(names: tuple[str, ...] = tuple(LINEAR_COEFS)) -> np.ndarray:
    """S1_i = ST_i = c_i^2 var_i / sum_j c_j^2 var_j, variances from textbook formulas."""
    var = {
        "n": 2.0**2,
        "u": 3.0**2 / 12,
        "t": (0 + 4**2 + 1**2 - 0 * 4 - 0 * 1 - 4 * 1) / 18,
        "ln": (math.exp(0.25**2) - 1) * math.exp(0.25**2),
        "tn": scipy.stats.truncnorm(-1.0, 2.0).var(),
    }
    w = np.array([LINEAR_COEFS[k] ** 2 * var[k] for k in names])
    return w / w.sum()


def _global_rng_state() -> tuple:
    return np.random.get_state()  # noqa: NPY002 -- checking the legacy global RNG is untouched


def _same_state(a: tuple, b: tuple) -> bool:
    return a[0] == b[0] and np.array_equal(a[1], b[1]) and a[2:] == b[2:]


def _sigma(conf: xr.DataArray) -> np.ndarray:
    """Standard error estimated from SALib's 95 % bootstrap half-width."""
    return conf.values[0] / Z95


# --------------------------------------------------------------------------- #
# Sobol' (Saltelli) estimates
# --------------------------------------------------------------------------- #
def test_ishigami_published_values():
    truth = ishigami_truth()
    np.testing.assert_allclose(truth["S1"], [0.3139, 0.4424, 0.0], atol=1e-4)
    np.testing.assert_allclose(truth["ST"], [0.5576, 0.4424, 0.2437], atol=1e-4)


def test_sobol_ishigami_converges_as_one_over_sqrt_n():
    truth = ishigami_truth()
    n_small, n_large = 1024, 16384
    small = sa.sobol(ishigami, ISHIGAMI_PARAMS, n_base=n_small, seed=3)
    # c = sqrt(n) * sigma per index, measured by the bootstrap at the small size
    c = {k: math.sqrt(n_small) * _sigma(small[f"{k}_conf"]) for k in ("S1", "ST")}
    large = sa.sobol(ishigami, ISHIGAMI_PARAMS, n_base=n_large, seed=3, n_resamples=100)
    errors = {}
    for n, res in ((n_small, small), (n_large, large)):
        err = {k: np.abs(res[k].values[0] - truth[k]) for k in ("S1", "ST")}
        for k in ("S1", "ST"):
            tol = K_SIGMA * c[k] / math.sqrt(n)
            assert np.all(err[k] <= tol), (n, k, res[k].values, err[k], tol)
        errors[n] = max(err["S1"].max(), err["ST"].max())
    assert errors[n_large] < errors[n_small]
    assert small.attrs["n_model_runs"] == n_small * 5
    assert large.attrs["method"] == "sobol (Saltelli 2010 / Jansen, SALib)"


def test_sobol_ishigami_second_order():
    truth = ishigami_truth()
    res = sa.sobol(ishigami, ISHIGAMI_PARAMS, n_base=2048, seed=5, second_order=True)
    s2, conf = res.S2.values[0], res.S2_conf.values[0]
    expected = np.array([[np.nan, 0, truth["S13"]], [0, np.nan, 0], [truth["S13"], 0, np.nan]])
    off = ~np.eye(3, dtype=bool)
    assert np.all(np.abs(s2[off] - expected[off]) <= K_SIGMA * conf[off] / Z95), s2
    assert np.all(np.isnan(np.diag(s2)))
    np.testing.assert_array_equal(s2, s2.T)
    assert res.S2.dims == ("output", "parameter", "parameter_2")
    assert res.attrs["n_model_runs"] == 2048 * 8


def test_sobol_g_function():
    s1_true, st_true = sobol_g_truth()
    res = sa.sobol(sobol_g, SOBOL_G_PARAMS, n_base=4096, seed=11)
    for k, truth in (("S1", s1_true), ("ST", st_true)):
        err = np.abs(res[k].values[0] - truth)
        assert np.all(err <= K_SIGMA * _sigma(res[f"{k}_conf"])), (k, res[k].values, truth)


def test_sobol_linear_model():
    truth = linear_truth()
    res = sa.sobol(linear, LINEAR_PARAMS, n_base=4096, seed=2)
    for k in ("S1", "ST"):
        err = np.abs(res[k].values[0] - truth)
        assert np.all(err <= K_SIGMA * _sigma(res[f"{k}_conf"])), (k, res[k].values, truth)


# --------------------------------------------------------------------------- #
# Design / analysis plumbing
# --------------------------------------------------------------------------- #
def test_design_layout_and_attrs(tmp_path):
    design = sa.sobol_design(ISHIGAMI_PARAMS, n_base=64, seed=1, second_order=True)
    assert design.sizes["sample"] == 64 * (2 * 3 + 2)
    np.testing.assert_array_equal(design.sample.values, np.arange(64 * 8))
    assert design.attrs["design"] == "sobol"
    assert design.attrs["second_order"] == 1 and design.attrs["n_base"] == 64
    assert float(design.x1.min()) >= -math.pi and float(design.x1.max()) <= math.pi
    # attributes and row order survive NetCDF
    path = tmp_path / "design.nc"
    design.to_netcdf(path)
    with xr.open_dataset(path) as back:
        back = back.load()
    res = sa.sobol_analyze(back, ishigami(back), seed=1, n_resamples=50)
    ref = sa.sobol_analyze(design, ishigami(design), seed=1, n_resamples=50)
    xr.testing.assert_identical(res, ref)


def test_unbounded_inputs_are_finite():
    design = sa.sobol_design(
        {"a": {"distribution": "normal", "mean": 0, "std": 1}}, n_base=1024, seed=0
    )
    assert np.all(np.isfinite(design.a.values))


def test_row_order_does_not_matter():
    design = sa.sobol_design(ISHIGAMI_PARAMS, n_base=256, seed=7)
    outputs = ishigami(design)
    ref = sa.sobol_analyze(design, outputs, seed=1, n_resamples=100)
    rng = np.random.default_rng(0)
    n = design.sizes["sample"]
    shuffled = sa.sobol_analyze(
        design.isel(sample=rng.permutation(n)),
        outputs.isel(sample=rng.permutation(n)),
        seed=1,
        n_resamples=100,
    )
    xr.testing.assert_identical(shuffled, ref)


def test_mismatched_or_relabelled_samples_rejected():
    design = sa.sobol_design(ISHIGAMI_PARAMS, n_base=64, seed=7)
    outputs = ishigami(design)
    with pytest.raises(InputError, match="sample"):
        sa.sobol_analyze(design, outputs.isel(sample=slice(1, None)), seed=1)
    with pytest.raises(InputError, match="sample"):
        sa.sobol_analyze(design, outputs.assign_coords(sample=outputs.sample + 1), seed=1)
    # rows shuffled but ids renumbered: the Saltelli block structure is lost
    perm = np.random.default_rng(1).permutation(design.sizes["sample"])
    relabelled = design.isel(sample=perm).assign_coords(sample=design.sample.values)
    with pytest.raises(InputError, match="Saltelli"):
        sa.sobol_analyze(relabelled, ishigami(relabelled), seed=1)


def test_constant_output_gives_nan_and_warning():
    def model(ds):
        return xr.Dataset({"y": ishigami(ds).y, "const": xr.full_like(ds.x1, 2.5)})

    with pytest.warns(RuntimeWarning, match="const"):
        res = sa.sobol(model, ISHIGAMI_PARAMS, n_base=128, seed=0)
    assert np.all(np.isnan(res.S1.sel(output="const"))) and np.all(np.isnan(res.ST_conf[1]))
    assert np.all(np.isfinite(res.S1.sel(output="y")))
    for name, da in res.data_vars.items():
        assert da.attrs["units"] == "1" and da.attrs["long_name"], name


def test_output_selection_and_reproducibility():
    def model(ds):
        return xr.Dataset({"y": ishigami(ds).y, "z": ds.x1 + ds.x2})

    state = _global_rng_state()
    a = sa.sobol(model, ISHIGAMI_PARAMS, n_base=128, seed=0, outputs=["z"])
    b = sa.sobol(model, ISHIGAMI_PARAMS, n_base=128, seed=0, outputs=["z"])
    assert _same_state(state, _global_rng_state())
    xr.testing.assert_identical(a, b)
    assert list(a.output.values) == ["z"]
    with pytest.raises(ConfigError, match="outputs"):
        sa.sobol(model, ISHIGAMI_PARAMS, n_base=128, seed=0, outputs=["nope"])


# --------------------------------------------------------------------------- #
# Polynomial chaos
# --------------------------------------------------------------------------- #
def test_pce_ishigami():
    truth = ishigami_truth()
    state = _global_rng_state()
    res = sa.pce(ishigami, ISHIGAMI_PARAMS, order=10, seed=0)
    assert _same_state(state, _global_rng_state())
    loo = float(res.loo_error[0])
    assert loo < 1e-3
    tol = 3 * math.sqrt(loo)
    for k in ("S1", "ST"):
        assert np.all(np.abs(res[k].values[0] - truth[k]) <= tol), (k, res[k].values, tol)
    assert res.attrs["n_samples"] == 3 * math.comb(13, 3)
    assert res.attrs["method"] == "polynomial chaos (chaospy, least-squares regression)"


@pytest.mark.parametrize(
    ("names", "atol"),
    [
        # these orthonormal polynomials are exact to round-off in chaospy
        (("n", "u", "tn"), 1e-10),
        # chaospy orthonormalises Triangle and LogNormal by discretised Stieltjes: their
        # degree-1 polynomials are off by ~1e-8..5e-8 relative (measured), which bounds
        # the achievable accuracy of the coefficient-based indices
        (tuple(LINEAR_PARAMS), 1e-6),
    ],
)
def test_pce_linear_exact(names, atol):
    params = {k: LINEAR_PARAMS[k] for k in names}
    truth = linear_truth(names)
    res = sa.pce(linear, params, order=2, seed=4)
    np.testing.assert_allclose(res.S1.values[0], truth, rtol=0, atol=atol)
    np.testing.assert_allclose(res.ST.values[0], truth, rtol=0, atol=atol)
    assert float(res.loo_error[0]) < 1e-20


def test_pce_indices_match_chaospy_and_row_order():
    order = 3
    design = sa.pce_design(ISHIGAMI_PARAMS, n_samples=80, seed=9, rule="latin_hypercube")
    outputs = ishigami(design)
    res = sa.pce_fit(design, outputs, ISHIGAMI_PARAMS, order=order)
    # independent route: chaospy's own fitted polynomial and Sens_m / Sens_t
    dists = [sa.parse_distribution(s) for s in ISHIGAMI_PARAMS.values()]
    joint = chaospy.J(*dists)
    expansion = chaospy.generate_expansion(order, joint, normed=True)
    x = np.vstack([design[k].values for k in ISHIGAMI_PARAMS])
    poly = chaospy.fit_regression(expansion, x, outputs.y.values)
    np.testing.assert_allclose(res.S1.values[0], chaospy.Sens_m(poly, joint), atol=1e-10)
    np.testing.assert_allclose(res.ST.values[0], chaospy.Sens_t(poly, joint), atol=1e-10)
    # closed-form LOO equals brute-force leave-one-out refits
    psi = expansion(*x).T
    y = outputs.y.values
    press = 0.0
    for i in range(y.size):
        keep = np.arange(y.size) != i
        coef, *_ = np.linalg.lstsq(psi[keep], y[keep], rcond=None)
        press += (y[i] - psi[i] @ coef) ** 2
    assert float(res.loo_error[0]) == pytest.approx(press / y.size / np.var(y, ddof=1), rel=1e-8)
    # shuffling sample order changes nothing (beyond round-off of the least squares)
    perm = np.random.default_rng(0).permutation(design.sizes["sample"])
    shuffled = sa.pce_fit(design, outputs.isel(sample=perm), ISHIGAMI_PARAMS, order=order)
    xr.testing.assert_allclose(shuffled, res, atol=1e-12)


def test_multi_indices_follow_chaospy_ordering():
    joint = chaospy.J(chaospy.Uniform(0, 1), chaospy.Normal(0, 1), chaospy.Uniform(0, 1))
    expansion = chaospy.generate_expansion(4, joint, normed=True)
    expected = numpoly.glexindex(start=0, stop=5, dimensions=3, graded=True, reverse=True)
    np.testing.assert_array_equal(sa._multi_indices(expansion, 3), expected)


def test_pce_too_few_samples():
    with pytest.raises(ConfigError, match=r"n_samples.*10 terms"):
        sa.pce(ishigami, ISHIGAMI_PARAMS, order=2, n_samples=10, seed=0)


# --------------------------------------------------------------------------- #
# Configuration errors
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("n_base", [1000, 0, -8, 3, 1024.0, True])
def test_n_base_must_be_power_of_two(n_base):
    with pytest.raises(ConfigError, match=r"n_base: got .*power of two"):
        sa.sobol_design(ISHIGAMI_PARAMS, n_base=n_base, seed=0)


@pytest.mark.parametrize(
    ("spec", "key", "value"),
    [
        (
            {"distribution": "weibull", "lower": 0, "upper": 1},
            "parameters.mass.distribution",
            "weibull",
        ),
        ({"distribution": "uniform", "lower": 2.0, "upper": 2.0}, "parameters.mass.upper", "2.0"),
        ({"distribution": "uniform", "lower": 3, "upper": 1}, "parameters.mass.upper", "1"),
        (
            {"distribution": "triangular", "lower": 1, "mode": 0, "upper": 2},
            "parameters.mass.mode",
            "0",
        ),
        ({"distribution": "normal", "mean": 1, "std": 0}, "parameters.mass.std", "0"),
        (
            {"distribution": "truncnormal", "mean": 0, "std": 1, "lower": 1, "upper": 0},
            "parameters.mass.upper",
            "0",
        ),
        ({"distribution": "lognormal", "mu": 0, "sigma": -1}, "parameters.mass.sigma", "-1"),
        ({"distribution": "normal", "mean": 1}, "parameters.mass.std", "missing"),
        ({"distribution": "normal", "mean": 1, "std": "1e-3"}, "parameters.mass.std", "1e-3"),
        (
            {"distribution": "normal", "mean": 1, "std": 1, "upper": 3},
            "parameters.mass.upper",
            "unknown",
        ),
        ({"lower": 0, "upper": 1}, "parameters.mass.distribution", "missing"),
    ],
)
def test_bad_distribution_spec(spec, key, value):
    with pytest.raises(ConfigError) as info:
        sa.sobol_design({"mass": spec}, n_base=8, seed=0)
    msg = str(info.value)
    assert key in msg and value in msg, msg


def test_parse_distribution_values():
    u = sa.parse_distribution({"distribution": "Uniform", "lower": -1, "upper": 3})
    assert float(u.mom(1)) == pytest.approx(1.0)
    t = sa.parse_distribution({"distribution": "triangular", "lower": 0, "mode": 1, "upper": 4})
    assert float(t.mom(1)) == pytest.approx(5 / 3)
    tn = sa.parse_distribution(
        {"distribution": "truncnormal", "mean": 0, "std": 1, "lower": -1, "upper": 2}
    )
    assert float(tn.inv(1e-12)) >= -1.0 and float(tn.inv(1 - 1e-12)) <= 2.0
    ln = sa.parse_distribution({"distribution": "lognormal", "mu": 0.5, "sigma": 0.2})
    assert float(ln.mom(1)) == pytest.approx(math.exp(0.5 + 0.2**2 / 2))
    dist = chaospy.Normal(0, 1)
    assert sa.parse_distribution(dist) is dist


def test_shared_chaospy_object_rejected():
    u = chaospy.Uniform(0, 1)
    with pytest.raises(ConfigError, match=r"parameters\.b"):
        sa.sobol_design({"a": u, "b": u}, n_base=8, seed=0)
