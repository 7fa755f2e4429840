"""Tests of stochsep.turbulence and stochsep.core.gusts against independent truth (theory §5).

Statistical tolerances are derived from the sample size: for a zero-mean stationary process
observed over a total length T (m), the second-moment estimate (and any lagged product
estimate) has variance <= (2/T) ∫ R(ξ)² dξ = (2π/T) ∫₀^∞ Φ(Ω)² dΩ (Parseval, one-sided Φ);
for u this is 2σ⁴ L_u / T. Welch estimates averaged over K segments have relative standard
error ≈ 1/sqrt(K_eff).

Welch convention: ``scipy.signal.welch(x, fs=2π/Δx)`` with the default one-sided density scaling
returns frequencies in rad/m (Ω) and a density per rad/m whose integral over [0, π/Δx] is the
variance — the same convention as the one-sided Φ(Ω) of theory §5.2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from stochsep.core.gusts import (
    N_PARAMS,
    gust_next_uw,
    gust_next_v,
    gust_start_uw,
    gust_start_v,
)
from stochsep.core.rng import init_stream, next_normal, seed_words
from stochsep.errors import InputError
from stochsep.turbulence import (
    LEVELS,
    V_STREAM_WORD,
    dryden_parameters,
    frozen_gusts,
    gust_parameters,
    spectrum,
)

KT = 1852.0 / 3600.0  # m/s per knot


# ------------------------------------------------------- theory §5.2 written out independently


def model_params(h: float, level: str, c: float = 0.0027) -> dict[str, float]:
    h = max(h, 3.0)
    if h <= 300:
        lu = h / (0.177 + c * h) ** 1.2
        sw = {"none": 0.0, "weak": 0.8, "moderate": 1.6, "strong": 2.3}[level]
        su = sw / (0.177 + c * h) ** 0.4
        return dict(L_u=lu, L_v=lu / 2, L_w=h / 2, sigma_u=su, sigma_v=su, sigma_w=sw)
    if h < 600:
        lu = 70 + 0.766 * h
        s = {
            "none": 0.0,
            "weak": 0.05 + 0.00225 * h,
            "moderate": 0.15 + 0.00483 * h,
            "strong": 0.10 + 0.00773 * h,
        }[level]
        return dict(L_u=lu, L_v=lu / 2, L_w=lu / 2, sigma_u=s, sigma_v=s, sigma_w=s)
    if level == "none":
        s = 0.0
    elif level == "weak":
        s = 1.55 if h <= 2800 else 2.32 - 0.000274 * h
    elif level == "moderate":
        s = 3.05 if h <= 3376 else 3.84 - 0.000234 * h
    else:
        s = 3.04 + 0.00244 * h if h <= 1400 else (6.45 if h <= 5800 else 8.40 - 0.000336 * h)
    s = max(s, 0.0)
    return dict(L_u=530.0, L_v=265.0, L_w=265.0, sigma_u=s, sigma_v=s, sigma_w=s)


ALTITUDES = [
    0.0,
    1.0,
    3.0,
    10.0,
    50.0,
    150.0,
    299.9,
    300.0,
    300.1,
    450.0,
    599.9,
    600.0,
    1000.0,
    1400.0,
    1400.1,
    2800.0,
    2800.1,
    3376.0,
    3377.0,
    5800.0,
    5801.0,
    9000.0,
]


@pytest.mark.parametrize("h", ALTITUDES)
@pytest.mark.parametrize("level", LEVELS)
def test_parameters_match_model(h: float, level: str) -> None:
    got = dryden_parameters(h, level)
    exp = model_params(h, level)
    assert set(got) == set(exp)
    for k in exp:
        assert got[k] == pytest.approx(exp[k], rel=1e-12, abs=1e-15), k


def test_band_edges_and_ground_clamp() -> None:
    # h = 300 is low band (L_w = h/2 = 150), just above is medium (L_w = (70+0.766h)/2)
    assert dryden_parameters(300.0, "weak")["L_w"] == 150.0
    assert dryden_parameters(300.0 + 1e-9, "weak")["L_w"] == pytest.approx((70 + 0.766 * 300) / 2)
    # h = 600 is high band
    p600 = dryden_parameters(600.0, "moderate")
    assert p600["L_u"] == 530.0 and p600["sigma_w"] == 3.05
    # below 3 m: evaluated at 3 m
    assert dryden_parameters(0.0, "strong") == dryden_parameters(3.0, "strong")
    assert dryden_parameters(3.0, "weak")["L_w"] == 1.5
    # the high-band pieces join continuously at their ranges (theory §5.2)
    for h, lev in [(2800, "weak"), (3376, "moderate"), (1400, "strong"), (5800, "strong")]:
        lo = dryden_parameters(h, lev)["sigma_w"]
        hi = dryden_parameters(h + 1e-6, lev)["sigma_w"]
        assert abs(lo - hi) < 0.01


def test_low_sigma_w_is_tenth_of_w20() -> None:
    for level, w20_kt, sw in [("weak", 15, 0.8), ("moderate", 30, 1.6), ("strong", 45, 2.3)]:
        got = dryden_parameters(100.0, level)["sigma_w"]
        assert got == sw
        assert abs(got - 0.1 * w20_kt * KT) < 0.06  # the rounding of 0.1 W20 (theory §5.2)
    p = dryden_parameters(100.0, "none")
    assert p["sigma_u"] == p["sigma_v"] == p["sigma_w"] == 0.0
    assert p["L_u"] == dryden_parameters(100.0, "weak")["L_u"]


def test_paper_literal_switch() -> None:
    for h in (10.0, 100.0, 300.0):
        lit = dryden_parameters(h, "moderate", paper_literal=True)
        exp = model_params(h, "moderate", c=0.00274)
        for k in exp:
            assert lit[k] == pytest.approx(exp[k], rel=1e-12)
        assert lit["L_u"] < dryden_parameters(h, "moderate")["L_u"]
    for h in (400.0, 1000.0):  # only the low band depends on c
        assert dryden_parameters(h, "weak", paper_literal=True) == dryden_parameters(h, "weak")


@pytest.mark.parametrize("bad", [-1.0, -1e-9, float("nan"), float("inf"), "high", None])
def test_bad_altitude(bad: object) -> None:
    with pytest.raises(InputError, match="altitude"):
        dryden_parameters(bad, "weak")  # type: ignore[arg-type]


@pytest.mark.parametrize("bad", ["Moderate", "severe", "", None, 2])
def test_bad_level(bad: object) -> None:
    with pytest.raises(InputError, match="level") as exc:
        dryden_parameters(100.0, bad)  # type: ignore[arg-type]
    assert "moderate" in str(exc.value) and repr(bad) in str(exc.value)


def test_bad_spectrum_and_generator_arguments() -> None:
    with pytest.raises(InputError, match="component"):
        spectrum("x", 0.1, 100.0, "weak")
    with pytest.raises(InputError, match="omega"):
        spectrum("u", [0.1, -0.1], 100.0, "weak")
    with pytest.raises(InputError, match="spacing"):
        gust_parameters(100.0, "weak", 0.0)
    with pytest.raises(InputError, match="realizations"):
        frozen_gusts(100.0, "weak", length=10.0, spacing=1.0, realizations=0, seed=1)
    with pytest.raises(InputError, match="length"):
        frozen_gusts(100.0, "weak", length=-1.0, spacing=1.0, realizations=1, seed=1)
    with pytest.raises(InputError, match="seed"):
        frozen_gusts(100.0, "weak", length=10.0, spacing=1.0, realizations=1, seed=-3)


# ------------------------------------------------------------------------------ spectra


@pytest.mark.parametrize(
    "h,level",
    [(3.0, "strong"), (100.0, "moderate"), (450.0, "weak"), (2000.0, "strong"), (100.0, "none")],
)
@pytest.mark.parametrize("comp", ["u", "v", "w"])
def test_spectrum_integrates_to_variance(h: float, level: str, comp: str) -> None:
    sigma2 = model_params(h, level)[f"sigma_{comp}"] ** 2
    val, _err = scipy.integrate.quad(
        lambda om: spectrum(comp, om, h, level), 0.0, np.inf, limit=500
    )
    assert val == pytest.approx(sigma2, rel=1e-8, abs=1e-12)


@pytest.mark.parametrize("comp", ["v", "w"])
def test_vw_spectrum_is_mil_f_8785c_with_doubled_scale(comp: str) -> None:
    h, level = 120.0, "strong"
    p = model_params(h, level)
    lp = 2 * p[f"L_{comp}"]
    s2 = p[f"sigma_{comp}"] ** 2
    om = np.logspace(-5, 1, 200)
    mil = s2 * (lp / np.pi) * (1 + 3 * (lp * om) ** 2) / (1 + (lp * om) ** 2) ** 2
    np.testing.assert_allclose(spectrum(comp, om, h, level), mil, rtol=1e-12)
    # non-zero at Ω = 0 (the OCR-damaged form vanishes there)
    assert spectrum(comp, 0.0, h, level) == pytest.approx(s2 * 2 * p[f"L_{comp}"] / np.pi)


def test_u_spectrum_form() -> None:
    p = model_params(50.0, "weak")
    om = np.array([0.0, 1 / p["L_u"], 10 / p["L_u"]])
    exp = p["sigma_u"] ** 2 * (2 * p["L_u"] / np.pi) / (1 + (p["L_u"] * om) ** 2)
    np.testing.assert_allclose(spectrum("u", om, 50.0, "weak"), exp, rtol=1e-13)
    assert isinstance(spectrum("u", 0.01, 50.0, "weak"), float)


# ------------------------------------------------------------ exact discretisation (no noise)


def _block(params: np.ndarray, off: int) -> tuple[np.ndarray, ...]:
    phi = params[off : off + 4].reshape(2, 2)
    lq = params[off + 4 : off + 8].reshape(2, 2)
    ls = params[off + 8 : off + 12].reshape(2, 2)
    c = params[off + 12 : off + 14]
    return phi, lq, ls, c


@pytest.mark.parametrize(
    "h,level,dx",
    [
        (100.0, "moderate", 5.0),
        (3.0, "strong", 0.01),
        (3.0, "strong", 50.0),
        (3.0, "weak", 1000.0),
        (2000.0, "weak", 1.0),
    ],
)
def test_discrete_covariances_exact(h: float, level: str, dx: float) -> None:
    """Lag-k covariances of the discrete model equal the continuous autocorrelations.

    Truth: R_u(ξ) = σ² e^{-ξ/L_u}; R_v,w(ξ) = σ² (1 - ξ/(2L')) e^{-ξ/L'} with L' = 2L (the
    MIL-F-8785C transverse autocorrelation with doubled scale).
    """
    params = gust_parameters(h, level, dx)
    assert params.shape == (N_PARAMS,) and params.dtype == np.float64
    p = model_params(h, level)
    assert params[0] == dx
    assert params[1] == pytest.approx(math.exp(-dx / p["L_u"]), rel=1e-14)
    assert params[2] == pytest.approx(p["sigma_u"], rel=1e-14)
    assert params[3] ** 2 == pytest.approx(p["sigma_u"] ** 2 * (1 - params[1] ** 2), rel=1e-10)
    assert params[32] == 0.0
    for off, comp in ((4, "w"), (18, "v")):
        phi, lq, ls, c = _block(params, off)
        assert lq[0, 1] == 0.0 and ls[0, 1] == 0.0  # lower triangular
        pst = ls @ ls.T
        qd = lq @ lq.T
        s2 = p[f"sigma_{comp}"] ** 2
        lp = 2 * p[f"L_{comp}"]
        # stationarity of the discrete recursion: P = Φ P Φᵀ + Q_d
        np.testing.assert_allclose(phi @ pst @ phi.T + qd, pst, rtol=1e-9, atol=1e-12 * s2)
        cov = pst.copy()
        for k in range(0, 60):
            xi = k * dx
            exp = s2 * (1 - xi / (2 * lp)) * math.exp(-xi / lp)
            assert c @ cov @ c == pytest.approx(exp, rel=1e-9, abs=1e-12 * s2), (comp, k)
            cov = phi @ cov


def test_none_parameters_are_zero() -> None:
    params = gust_parameters(100.0, "none", 2.0)
    assert params[32] == 1.0
    assert params[2] == params[3] == 0.0
    for off in (4, 18):
        _, lq, ls, _ = _block(params, off)
        assert not lq.any() and not ls.any()


# ------------------------------------------------------------------- draw order / engine tie


def test_frozen_gusts_uses_engine_generator_and_documented_draw_order() -> None:
    h, level, dx, seed = 80.0, "strong", 2.0, 31337
    ds = frozen_gusts(h, level, length=40.0, spacing=dx, realizations=3, seed=seed)
    params = gust_parameters(h, level, dx)
    phi_u, s_u, b_u = params[1], params[2], params[3]
    phi_w, lq_w, ls_w, c_w = _block(params, 4)
    phi_v, lq_v, ls_v, c_v = _block(params, 18)
    for r in range(3):
        # u, w: stream SeedSequence(seed, spawn_key=(r,)); v: spawn_key=(r, V_STREAM_WORD)
        rng_ref = np.random.SeedSequence(seed, spawn_key=(r,)).generate_state(4, np.uint64)
        rng_v_ref = np.random.SeedSequence(seed, spawn_key=(r, V_STREAM_WORD)).generate_state(
            4, np.uint64
        )
        rng_a, rng_b = rng_ref.copy(), rng_ref.copy()
        rng_va, rng_vb = rng_v_ref.copy(), rng_v_ref.copy()
        gs, gs_v = np.zeros(5), np.zeros(5)
        # manual replay: the stream's deviates in order, three per grid point

        def deviate(rng_b: np.ndarray = rng_b) -> float:
            return next_normal(rng_b)

        u_a, w_a = gust_start_uw(params, rng_a, gs)
        v_a = gust_start_v(params, rng_va, gs_v)
        zu, zw1, zw2 = deviate(), deviate(), deviate()
        zv1, zv2 = next_normal(rng_vb), next_normal(rng_vb)
        u = s_u * zu
        sw = ls_w @ np.array([zw1, zw2])
        sv = ls_v @ np.array([zv1, zv2])
        np.testing.assert_allclose([u_a, w_a, v_a], [u, c_w @ sw, c_v @ sv], rtol=1e-13)
        assert ds.u_g.values[r, 0] == u_a and ds.w_g.values[r, 0] == w_a
        assert ds.v_g.values[r, 0] == v_a
        for k in range(1, ds.sizes["x"]):
            u_a, w_a = gust_next_uw(params, rng_a, gs)
            v_a = gust_next_v(params, rng_va, gs_v)
            zu, zw1, zw2 = deviate(), deviate(), deviate()
            zv1, zv2 = next_normal(rng_vb), next_normal(rng_vb)
            u = phi_u * u + b_u * zu
            sw = phi_w @ sw + lq_w @ np.array([zw1, zw2])
            sv = phi_v @ sv + lq_v @ np.array([zv1, zv2])
            np.testing.assert_allclose(
                [u_a, w_a, v_a], [u, c_w @ sw, c_v @ sv], rtol=1e-9, atol=1e-12
            )
            assert ds.u_g.values[r, k] == u_a
            assert ds.w_g.values[r, k] == w_a
            assert ds.v_g.values[r, k] == v_a
        # three deviates per grid point and nothing else: the streams end in the same state
        assert ds.sizes["x"] == 21
        np.testing.assert_array_equal(rng_a, rng_b)
        np.testing.assert_array_equal(rng_va, rng_vb)


def test_frozen_gusts_are_the_engine_gusts() -> None:
    """u_g, w_g of frozen_gusts are bit for bit the grid values the trajectory kernel uses."""
    from stochsep.core import kernel

    h, level, dx, seed = 150.0, "strong", 2.0, 99
    ds = frozen_gusts(h, level, length=200.0, spacing=dx, realizations=2, seed=seed)
    params = gust_parameters(h, level, dx)
    for r in range(2):
        # a kernel stream with spawn key (r,) fills its ring buffer with the same grid values
        bufs, nbuf, gst, pool, rngs, *_ = kernel.workspace()
        kernel._start_gusts_key(
            np.array([r], dtype=np.uint32),
            params,
            seed_words(seed),
            pool,
            rngs[0],
            gst[0],
            bufs[0],
            nbuf,
        )
        kernel._gust_fill(bufs, nbuf, 0, ds.sizes["x"] - 1, params[None, :], 0, rngs, gst)
        np.testing.assert_array_equal(bufs[0, : ds.sizes["x"], 0], ds.u_g.values[r])
        np.testing.assert_array_equal(bufs[0, : ds.sizes["x"], 1], ds.w_g.values[r])


def test_dataset_structure() -> None:
    ds = frozen_gusts(150.0, "weak", length=10.5, spacing=1.0, realizations=2, seed=4)
    np.testing.assert_array_equal(ds.x.values, np.arange(11.0))
    np.testing.assert_array_equal(ds.realization.values, [0, 1])
    for name in ("u_g", "v_g", "w_g"):
        assert ds[name].dims == ("realization", "x")
        assert ds[name].attrs["units"] == "m/s" and ds[name].attrs["long_name"]
        assert ds[name].dtype == np.float64
    p = dryden_parameters(150.0, "weak")
    for k, v in p.items():
        assert ds.attrs[k] == v
    assert ds.attrs["altitude"] == 150.0 and ds.attrs["level"] == "weak"
    assert ds.attrs["seed"] == 4
    # x = 0, Δx, ... <= length when length is an exact multiple
    assert (
        frozen_gusts(150.0, "weak", length=0.3, spacing=0.1, realizations=1, seed=0).sizes["x"] == 4
    )


def test_reproducibility() -> None:
    kw = dict(length=2000.0, spacing=2.0, seed=2718)
    a = frozen_gusts(60.0, "moderate", realizations=10, **kw)
    b = frozen_gusts(60.0, "moderate", realizations=10, **kw)
    c = frozen_gusts(60.0, "moderate", realizations=20, **kw)
    d = frozen_gusts(60.0, "moderate", realizations=10, **{**kw, "seed": 2719})
    for name in ("u_g", "v_g", "w_g"):
        np.testing.assert_array_equal(a[name].values, b[name].values)
        np.testing.assert_array_equal(a[name].values, c[name].values[:10])
        vals = a[name].values
        for r in range(1, 10):
            assert not np.array_equal(vals[0], vals[r])
        assert not np.any(vals == d[name].values)


def test_level_none_is_exact_zero() -> None:
    ds = frozen_gusts(100.0, "none", length=5000.0, spacing=1.0, realizations=3, seed=1)
    for name in ("u_g", "v_g", "w_g"):
        assert np.all(ds[name].values == 0.0)
        assert not np.any(np.signbit(ds[name].values))
    # the zero generator consumes no random numbers
    params = gust_parameters(100.0, "none", 1.0)
    rng = init_stream(seed_words(1), np.array([0], dtype=np.uint32))
    rng0 = rng.copy()
    gs = np.full(5, 7.0)
    out = [*gust_start_uw(params, rng, gs), gust_start_v(params, rng, gs)]
    out += [*gust_next_uw(params, rng, gs), gust_next_v(params, rng, gs)]
    assert np.all(np.array(out) == 0.0) and np.all(gs == 0.0)
    np.testing.assert_array_equal(rng, rng0)


# --------------------------------------------------------------------- long realisations

H_STAT, LEVEL_STAT, DX_STAT = 100.0, "moderate", 5.0
LENGTH_STAT, R_STAT = 800_000.0, 40
NPERSEG = 4096


@pytest.fixture(scope="module")
def long_field():
    return frozen_gusts(
        H_STAT, LEVEL_STAT, length=LENGTH_STAT, spacing=DX_STAT, realizations=R_STAT, seed=11
    )


def _second_moment_se(comp: str, total_length: float) -> float:
    """Standard error bound of a lagged-product mean: sqrt((2π/T) ∫ Φ² dΩ)."""
    val, _ = scipy.integrate.quad(
        lambda om: spectrum(comp, om, H_STAT, LEVEL_STAT) ** 2, 0.0, np.inf, limit=500
    )
    return math.sqrt(2 * math.pi * val / total_length)


@pytest.mark.parametrize("comp", ["u", "v", "w"])
def test_sample_variance_is_sigma_squared(long_field, comp: str) -> None:
    x = long_field[f"{comp}_g"].values
    p = model_params(H_STAT, LEVEL_STAT)
    sigma = p[f"sigma_{comp}"]
    total = R_STAT * LENGTH_STAT
    se = _second_moment_se(comp, total)
    if comp == "u":  # closed form 2σ⁴ L_u / T
        assert se == pytest.approx(math.sqrt(2 * sigma**4 * p["L_u"] / total), rel=1e-6)
    var = np.mean(x**2)  # the mean is known to be 0
    assert abs(var - sigma**2) < 4 * se
    # std is σ, not σ/√π (the classic white-noise scaling bug): the tolerance excludes it
    ratio = math.sqrt(var) / sigma
    tol = 2 * se / sigma**2
    assert abs(ratio - 1) < tol < 0.5 * (1 - 1 / math.sqrt(math.pi))
    # mean is 0 within its standard error sqrt(π Φ(0) / T) = sqrt(2σ²L/T)
    se_mean = math.sqrt(math.pi * spectrum(comp, 0.0, H_STAT, LEVEL_STAT) / total)
    assert abs(x.mean()) < 4 * se_mean


@pytest.mark.parametrize("comp", ["u", "v", "w"])
def test_welch_psd_matches_spectrum(long_field, comp: str) -> None:
    x = long_field[f"{comp}_g"].values
    fs = 2 * np.pi / DX_STAT  # samples per m × 2π: frequencies come out in rad/m
    pxx = 0.0
    for row in x:  # one realisation at a time keeps the memory small
        om, p_r = scipy.signal.welch(row, fs=fs, nperseg=NPERSEG)
        pxx = pxx + p_r / x.shape[0]
    n_seg = R_STAT * ((x.shape[1] - NPERSEG) // (NPERSEG // 2) + 1)
    # Hann, 50 % overlap: variance 1 + 2·0.167² ≈ 1.056 times that of K disjoint segments
    rel_se = 1.06 / math.sqrt(n_seg)  # (1.06 ≥ sqrt(1.056): conservative)
    assert 4 * rel_se < 0.10  # the 10 % tolerance is >= 4 standard errors
    L = model_params(H_STAT, LEVEL_STAT)[f"L_{comp}"]
    band = (om >= 1 / (math.sqrt(10) * L)) & (om <= math.sqrt(10) / L)
    assert band.sum() >= 20
    ratio = pxx[band] / spectrum(comp, om[band], H_STAT, LEVEL_STAT)
    assert np.max(np.abs(ratio - 1)) < 0.10
    assert abs(np.mean(ratio) - 1) < 4 * rel_se / math.sqrt(band.sum()) + 0.01


def test_u_autocorrelation(long_field) -> None:
    u = long_field.u_g.values
    p = model_params(H_STAT, LEVEL_STAT)
    L, s2 = p["L_u"], p["sigma_u"] ** 2
    for frac in (0.0, 0.25, 0.5, 1.0, 2.0, 3.0):
        k = round(frac * L / DX_STAT)
        xi = k * DX_STAT
        r_hat = np.mean(u[:, : u.shape[1] - k] * u[:, k:])
        # Bartlett: var = σ⁴ [L + (L + 2ξ) e^{-2ξ/L}] / T
        se = math.sqrt(s2**2 * (L + (L + 2 * xi) * math.exp(-2 * xi / L)) / (R_STAT * LENGTH_STAT))
        assert abs(r_hat - s2 * math.exp(-xi / L)) < 4 * se, frac


def test_w_autocorrelation(long_field) -> None:
    w = long_field.w_g.values
    p = model_params(H_STAT, LEVEL_STAT)
    lp, s2 = 2 * p["L_w"], p["sigma_w"] ** 2
    se = _second_moment_se("w", R_STAT * LENGTH_STAT)
    for frac in (0.5, 1.0, 2.0, 4.0):
        k = round(frac * lp / DX_STAT)
        xi = k * DX_STAT
        r_hat = np.mean(w[:, : w.shape[1] - k] * w[:, k:])
        assert abs(r_hat - s2 * (1 - xi / (2 * lp)) * math.exp(-xi / lp)) < 4 * se, frac


def test_column_block_generator_equals_the_per_stream_generator() -> None:
    """gust_cols_fill and gust_col_extend match gust_start_uw + gust_fill_uw bit for bit.

    gust_cols_fill (SIMD across up to COLS streams, each column to its own number of points) and
    gust_col_extend (one column) give each column bit for bit the points, stream state and gust
    state of gust_start_uw + gust_fill_uw on that column's stream, and leave the points beyond a
    column's count alone; columns without turbulence get exact zeros.
    """
    from stochsep.core.gusts import (
        GC_NF,
        GC_NU,
        GC_U,
        gust_col_extend,
        gust_cols_fill,
        gust_cols_params,
        gust_fill_uw,
    )
    from stochsep.core.rng import COLS, streams_into_cols

    table = np.array([gust_parameters(150.0, lv, 5.0) for lv in ("weak", "strong", "none")])
    rng = np.random.default_rng(3)
    n, K, k_mid = 300, 40, 17
    keys = rng.integers(0, 2**32, (4, n)).astype(np.int64)
    rows = rng.integers(-1, 3, n).astype(np.int64)  # -1: no turbulence; row 2: level none
    words = seed_words(20021)
    for lo in (0, 128, 256):
        hi = min(n, lo + COLS)
        U = np.zeros(GC_NU * COLS, np.uint64)
        Fv = np.zeros(GC_NF * COLS)
        cg = np.full(2 * K * COLS, np.nan)
        m = hi - lo
        cols = np.arange(lo, hi)
        kcol = np.sort(rng.integers(1, k_mid + 1, m))[::-1].copy()  # non-increasing
        kcol[: m // 2] = k_mid
        streams_into_cols(words, keys, cols, m, U)
        gust_cols_params(table, rows, cols, m, Fv)
        gust_cols_fill(Fv, U, cg, kcol, m, 0, 1)
        gust_cols_fill(Fv, U, cg, kcol, m, 1, K)
        for j in range(0, m // 2, 3):
            gust_col_extend(Fv, U, cg, j, k_mid, K)
        for j in range(m):
            i = lo + j
            kk = K if (j < m // 2 and j % 3 == 0) else kcol[j]
            assert np.all(np.isnan(cg.reshape(K, COLS, 2)[kk:, j]))
            got = cg.reshape(K, COLS, 2)[:kk, j]
            if rows[i] < 0 or rows[i] == 2:
                assert np.all(got == 0.0)
                continue
            state = init_stream(words, keys[:, i].astype(np.uint32)).reshape(1, 4).copy()
            gst = np.zeros((1, 8))
            buf = np.zeros((1, 1024, 2))
            buf[0, 0] = gust_start_uw(table[rows[i]], state[0], gst[0])
            gust_fill_uw(table, rows[i], state, gst, buf, 0, 0, kk - 1, 1023)
            np.testing.assert_array_equal(got.view(np.uint64), buf[0, :kk].view(np.uint64))
            np.testing.assert_array_equal(U[np.arange(4) * COLS + j], state[0])
            np.testing.assert_array_equal(Fv[(GC_U + np.arange(3)) * COLS + j], gst[0, :3])
