"""Steered turbulence and the release-limit stage (stochsep.engine innovations, stochsep.release).

Truths: the seeded run itself (feeding back its innovations must reproduce it bit for bit),
scipy's exact binomial interval, hand-built upper bounds with known limits, and the two
estimators against each other on a cell where both apply.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.stats
import xarray as xr

import stochsep
from stochsep.engine import evaluate, gust_points, innovations
from stochsep.errors import ConfigError, InputError
from stochsep.release import (
    AIRSPEED_STRIDE,
    MC_BLOCK,
    Cell,
    _cell_config,
    clopper_pearson,
    estimate_cell,
    release_limits,
    release_settings,
)


def _mixed(n: int, seed: int = 3) -> xr.Dataset:
    rng = np.random.default_rng(seed)
    levels = np.array(["none", "weak", "moderate", "strong"])
    return xr.Dataset(
        {
            "mass": ("sample", rng.uniform(30, 60, n)),
            "length": ("sample", rng.uniform(0.8, 1.3, n)),
            "diameter": ("sample", rng.uniform(0.25, 0.45, n)),
            "airspeed": ("sample", rng.uniform(48, 80, n)),
            "alpha": ("sample", rng.uniform(0, 90, n)),
            "turbulence": ("sample", levels[rng.integers(0, 4, n)]),
            "store": ("sample", np.array(["I", "II"])[rng.integers(0, 2, n)]),
        },
        coords={"sample": np.sort(rng.choice(10**6, n, replace=False))},
    )


@pytest.fixture(scope="module")
def steered_warm() -> None:
    """Compile the steered kernel and the innovation draw once (cold: a few minutes)."""
    ds = _mixed(4)
    evaluate(ds, innovations=innovations(ds))


OUTPUTS = ("impact", "min_clearance", "t_closest", "x_closest", "z_closest", "t_end")


@pytest.mark.parametrize("hold", ["angle_of_attack", "pitch_attitude"])
def test_the_seeded_innovations_reproduce_evaluate_bit_for_bit(steered_warm, hold):
    cfg = stochsep.load_config({"aero": {"hold": hold}})
    ds = _mixed(300)
    seeded = evaluate(ds, cfg)
    Z = innovations(ds, cfg)
    assert Z.dims == ("sample", "gust_point", "component")
    assert Z.shape == (300, gust_points(ds, cfg), 3)
    steered = evaluate(ds, cfg, innovations=Z)
    for name in OUTPUTS:
        np.testing.assert_array_equal(steered[name].values, seeded[name].values, err_msg=name)
    calm = ds["turbulence"].values == "none"
    assert np.all(Z.values[calm] == 0.0)
    # the deviates are standard normal (3 K per turbulent trajectory)
    z = Z.values[~calm].ravel()
    assert abs(z.mean()) < 0.02 and abs(z.std() - 1.0) < 0.02


def test_other_innovations_change_only_the_turbulent_trajectories(steered_warm):
    ds = _mixed(200, seed=5)
    Z = innovations(ds)
    other = evaluate(ds, innovations=np.random.default_rng(1).standard_normal(Z.shape))
    seeded = evaluate(ds)
    calm = ds["turbulence"].values == "none"
    np.testing.assert_array_equal(
        other["min_clearance"].values[calm], seeded["min_clearance"].values[calm]
    )
    assert np.all(other["min_clearance"].values[~calm] != seeded["min_clearance"].values[~calm])


def test_zero_innovations_give_the_calm_trajectory_from_a_calm_start(steered_warm):
    # zero innovations: u_g = w_g = 0 at every grid point, hence the calm trajectory exactly
    ds = _mixed(50, seed=9)
    calm = ds.copy()
    calm["turbulence"] = ("sample", np.full(50, "none"))
    zero = evaluate(ds, innovations=np.zeros((50, gust_points(ds), 3)))
    np.testing.assert_array_equal(
        zero["min_clearance"].values, evaluate(calm)["min_clearance"].values
    )


def test_too_few_gust_points_are_refused_naming_the_sample(steered_warm):
    ds = _mixed(20, seed=2)
    ds["turbulence"] = ("sample", np.full(20, "strong"))
    with pytest.raises(InputError, match=r"innovations: the trajectory of sample index \d+ needs"):
        evaluate(ds, innovations=np.zeros((20, 5, 3)))


@pytest.mark.parametrize(
    ("shape", "fill", "match"),
    [
        ((7, 30, 3), 0.0, r"shape \(7, 30, 3\), expected \(8, K >= 1, 3\)"),
        ((8, 30, 2), 0.0, "expected"),
        ((8, 0, 3), 0.0, "expected"),
        ((8, 30, 3), np.nan, "NaN or inf at sample position 0"),
    ],
)
def test_bad_innovations_are_refused(shape, fill, match):
    ds = _mixed(8)
    with pytest.raises(InputError, match=match):
        evaluate(ds, innovations=np.full(shape, fill))


@pytest.mark.parametrize(("k", "n"), [(0, 10), (0, 4096), (3, 1000), (17, 20), (20, 20)])
def test_clopper_pearson_is_scipys_exact_interval(k, n):
    ref = scipy.stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    lo, hi = clopper_pearson(k, n, 0.95)
    assert lo == pytest.approx(ref.low, rel=1e-10, abs=1e-15)
    assert hi == pytest.approx(ref.high, rel=1e-10)
    if k == 0:  # the closed form 1 - (alpha/2)^(1/n)
        assert hi == pytest.approx(1.0 - 0.025 ** (1.0 / n), rel=1e-12)


def test_release_limit_is_the_last_airspeed_of_the_first_safe_run():
    v = np.array([45.0, 46.0, 47.0, 48.0, 49.0])
    up = np.array(
        [
            [[1e-7, 1e-7, 5e-3, 1e-7, 0.2]],  # dips back below at 48: the limit stays 46
            [[2e-2, 1e-7, 1e-7, 1e-7, 1e-7]],  # fails at the lowest airspeed
        ]
    )
    da = xr.DataArray(
        up,
        dims=("store", "turbulence", "airspeed"),
        coords={"store": ["A", "B"], "turbulence": ["weak"], "airspeed": v},
    )
    limits, reasons = release_limits(da, (1e-2, 1e-3), v)
    assert limits[0, 0].tolist() == [48.0, 46.0]
    assert np.isnan(limits[1, 0]).all()
    assert set(reasons) == {"B/weak/0.01", "B/weak/0.001"}
    assert "already at the lowest airspeed 45 m/s" in reasons["B/weak/0.01"]


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        ({"targets": [0.01, 0.0]}, r"release_limit.targets\[1\]': 0.0 .* a number in \(0, 1\)"),
        ({"targets": [1.0]}, r"release_limit.targets\[0\]': 1.0 .* a number in \(0, 1\)"),
        ({"airspeed": [25.0, 60.0]}, "release_limit.airspeed': at 25 m/s .* linear lift range"),
        ({"airspeed": [60.0, 50.0]}, "the first below the second"),
        ({"subset": {"p0": 0.7}}, r"release_limit.subset.p0': 0.7 .* a number in \(0, 0.5\]"),
        ({"subset": {"p0": 0.1, "n_per_level": 15}}, "n_per_level \\* p0 must be a whole"),
        ({"stores": ["IV"]}, r"release_limit.stores\[0\]': 'IV' is not one of the stores"),
        ({"step": 0.1}, "allowed: 2 to 128"),
        ({"cl_max": 0.5}, "no airspeed of the axis is flyable"),
    ],
)
def test_bad_release_settings_name_the_key_and_range(edit, match):
    # refused by load_config where a key alone says so (before any job runs), the rest here
    with pytest.raises(ConfigError, match=match):
        release_settings(stochsep.load_config({"release_limit": edit}))


def test_flyable_envelope_starts_where_the_trim_lift_reaches_cl_max():
    s = release_settings(stochsep.load_config(None))
    from stochsep.release import trim

    cfg = stochsep.load_config("config/config.yaml")
    tr = trim(cfg, s.airspeeds, s.cl_max)
    cl = 45000.0 * 9.80665 / (0.5 * 1.189 * s.airspeeds**2 * 162.1)
    np.testing.assert_allclose(tr["trim_lift_coefficient"].values, cl, rtol=1e-12)
    assert float(s.airspeeds[tr["flyable"].values.astype(bool)].min()) == 48.0
    assert AIRSPEED_STRIDE * s.airspeeds.size <= 2**32


def test_monte_carlo_and_subset_simulation_agree_where_both_apply(steered_warm):
    # store II, strong turbulence, 50 m/s: P ~ 2e-2, within reach of both estimators
    cfg = _cell_config(stochsep.load_config("config/config.yaml"))
    s = dataclasses.replace(release_settings(cfg), targets=(1e-3,), budget=40_000, n_per_level=500)
    cell = Cell("II", "strong", 5, 50.0)
    mc = estimate_cell(cfg, dataclasses.replace(s, method="monte-carlo"), cell, threads=2)
    ss = estimate_cell(cfg, dataclasses.replace(s, method="subset"), cell, threads=2)
    assert mc["method"] == 0 and ss["method"] == 1
    assert mc["n_calls"] == 8192  # decided after one block: ci_lower > 1e-3
    assert 5e-3 < mc["probability"] < 5e-2
    assert ss["ci_lower"] <= mc["ci_upper"] and mc["ci_lower"] <= ss["ci_upper"]


def test_a_monte_carlo_cell_is_evaluate_keyed_by_its_sample_indices(steered_warm):
    cfg = _cell_config(stochsep.load_config("config/config.yaml"))
    s = dataclasses.replace(
        release_settings(cfg), targets=(1e-9,), budget=8192, method="monte-carlo"
    )
    a = estimate_cell(cfg, s, Cell("II", "moderate", 7, 52.0), threads=2)
    assert a["n_calls"] == MC_BLOCK and a["probability"] > 0
    # the same trajectories through evaluate: alpha of block 0, indices from 7 * 2**25
    rng = np.random.default_rng(
        [int(cfg["seed"]), stochsep.release._key("release", "II", "moderate"), 7, 0]
    )
    alpha = np.asarray(s.alpha.inv(rng.random(MC_BLOCK)))
    idx = 7 * AIRSPEED_STRIDE + np.arange(MC_BLOCK)
    ds = stochsep.release._samples(cfg, "II", "moderate", 52.0, alpha, idx)
    assert int(evaluate(ds, cfg)["impact"].sum()) == round(a["probability"] * MC_BLOCK)


def _made_up(ci_upper: np.ndarray) -> xr.Dataset:
    """A release dataset over 45..49 m/s for store II, levels none and strong."""
    from stochsep.release import _dataset

    cfg = stochsep.load_config(
        {"release_limit": {"airspeed": [45.0, 49.0], "targets": [0.01, 0.0001]}}
    )
    s = release_settings(cfg)
    s = dataclasses.replace(s, stores=("II",), levels=("none", "strong"))
    shape = (1, 2, 5)
    fields = {
        "probability": ci_upper / 2,
        "ci_lower": ci_upper / 4,
        "ci_upper": ci_upper,
        "cov": np.full(shape, 0.1),
    }
    ints = {
        "n_calls": np.full(shape, 8192),
        "method": np.zeros(shape, int),
        "converged": np.ones(shape, int),
    }
    return _dataset(cfg, s, fields, ints)


def test_the_summary_states_the_limits_and_where_no_safe_airspeed_exists():
    from stochsep.reports import release_section

    up = np.array([[[1e-6, 1e-6, 1e-6, 1e-3, 0.5], [1e-3, 0.5, 0.5, 0.5, 0.5]]])
    ds = _made_up(up)
    assert ds["release_limit"].sel(store="II", turbulence="none").values.tolist() == [48.0, 47.0]
    assert ds["release_limit"].sel(store="II", turbulence="strong", target=0.01).item() == 45.0
    assert np.isnan(ds["release_limit"].sel(store="II", turbulence="strong", target=0.0001).item())
    text = "\n".join(release_section(ds))
    assert "| II | none | 48 m/s (93 KTAS) | 47 m/s (91 KTAS) |" in text
    assert "| II | strong | 45 m/s (87 KTAS) | none |" in text
    assert "Below 48 m/s (93 KTAS) the level-flight trim" in text
    assert "store II, strong turbulence, P ≤ 10⁻⁴: none on the axis" in text
    assert "P ≤ 10⁻²: the limit, 45 m/s, is below the lowest flyable airspeed 48 m/s" in text
    assert "store II, none turbulence" in text  # 47 m/s at 1e-4 is not flyable either
    assert "110 KTAS" in text and "calm limits span 47–48 m/s" in text
    # every limit safe and flyable: the summary says so instead
    ok = _made_up(np.array([[[1e-7] * 4 + [0.5], [1e-7] * 4 + [0.5]]]))
    assert "Every store and level has a safe release airspeed" in "\n".join(release_section(ok))
