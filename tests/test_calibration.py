"""Bisection calibration of a config key."""

from __future__ import annotations

import numpy as np
import pytest

import stochsep
from stochsep import paper
from stochsep.calibration import calibrate, envelope_grid_samples
from stochsep.config import set_key

SMALL = {"envelope": {"grid": {"airspeed": 7, "alpha": 19}}, "calibrate": {"tolerance": 0.002}}


def test_bisection_hits_the_target_within_the_grid_resolution():
    cfg = stochsep.load_config(SMALL)
    ds = calibrate(cfg)
    a = ds.attrs
    assert a["key"] == "aircraft.tail.height" and a["grid"] == "7 x 19"
    # an independent evaluation at the fitted value reproduces the reported probability
    samples = envelope_grid_samples(cfg, "I", "none", 7, 19)
    fitted_cfg = stochsep.load_config(set_key(cfg, "aircraft.tail.height", a["fitted_value"]))
    assert _trapezoid(fitted_cfg, samples) == pytest.approx(a["fitted_probability"])
    # a 7 x 19 grid resolves the probability in steps of one interior node's trapezoid weight
    # (1/108); the bisection ends within one or two steps of the target (the probability is a
    # step function of the height)
    target = paper.TABLE2["I"]["none"] / 100.0
    assert abs(a["fitted_probability"] - target) <= 2.0 / 108
    # the iterates bracket the target: some above, some below
    p = ds["impact_probability"].values
    assert (p > target).any() and (p < target).any()
    assert a["configured_value"] == -0.85


def test_bracket_that_misses_the_target_is_a_config_error():
    with pytest.raises(stochsep.ConfigError, match=r"calibrate\.bracket"):
        calibrate(stochsep.load_config(SMALL), bracket=(0.5, 1.0))


def _trapezoid(cfg, samples):
    """Recompute the envelope probability independently by numpy's trapezoid rule.

    The grid is that of ``envelope_grid_samples`` (airspeed-major); the result is normalised
    by the envelope's area.
    """
    grid = cfg["calibrate"]["grid"] or cfg["envelope"]["grid"]
    (v0, v1), (a0, a1) = cfg["envelope"]["airspeed"], cfg["envelope"]["alpha"]
    v = np.linspace(v0, v1, grid["airspeed"])
    a = np.linspace(a0, a1, grid["alpha"])
    hit = stochsep.evaluate(samples, cfg)["impact"].values.astype(float).reshape(v.size, a.size)
    return float(np.trapezoid(np.trapezoid(hit, a, axis=1), v) / ((v1 - v0) * (a1 - a0)))


def _p(cfg, samples, h):
    return _trapezoid(stochsep.load_config(set_key(cfg, "aircraft.tail.height", h)), samples)


def test_monotone_bracket_is_scanned_and_the_output_says_so():
    cfg = stochsep.load_config(SMALL)
    ds = calibrate(cfg)
    a = ds.attrs
    assert a["monotone_over_bracket"] == 1 and a["branch"] == "decreasing"
    assert list(a["bracket"]) == [-2.0, 0.5] and a["n_scan"] == 13
    assert "inside calibrate.bracket [-2.0, 0.5]" in a["branch_description"]
    h = ds["scan"].values
    p = ds["scan_impact_probability"].values
    assert h.size == 13 and h[0] == -2.0 and h[-1] == 0.5
    assert (np.diff(p) <= 0).all()
    assert ds["scan"].attrs["units"] == "m" and ds["scan_impact_probability"].attrs["units"] == "1"
    # the scan is what an independent evaluation gives, and the fitted root lies on the
    # upper branch, above the probability's peak near -2.8 m
    samples = envelope_grid_samples(cfg, "I", "none", 7, 19)
    assert _p(cfg, samples, float(h[4])) == pytest.approx(p[4])
    assert -2.0 <= a["fitted_value"] <= 0.5
    # bisection starts from the two scan values that enclose the target
    v = ds["value"].values
    assert v[1] - v[0] == pytest.approx((0.5 + 2.0) / 12)
    assert v[0] in h and v[1] in h


def test_bracket_spanning_the_peak_is_a_config_error_showing_the_scan():
    cfg = stochsep.load_config(SMALL)
    with pytest.raises(stochsep.ConfigError) as err:
        calibrate(cfg, bracket=(-5.0, 0.5), n_scan=12)
    msg = str(err.value)
    assert "calibrate.bracket" in msg and "not monotone" in msg
    samples = envelope_grid_samples(cfg, "I", "none", 7, 19)
    for h in np.linspace(-5.0, 0.5, 12):
        assert f"{h:+.3f} m: {_p(cfg, samples, float(h)):.4f}" in msg


def test_second_derivative_matches_an_independent_recomputation():
    cfg = stochsep.load_config(SMALL)
    ds = calibrate(cfg, fd_step=0.25)
    h0 = ds.attrs["fitted_value"]
    assert ds.attrs["fd_step"] == 0.25
    assert ds["stencil"].values == pytest.approx(h0 + 0.25 * np.arange(-2, 3))
    samples = envelope_grid_samples(cfg, "I", "none", 7, 19)
    p = [_p(cfg, samples, h0 + 0.25 * k) for k in range(-2, 3)]
    # least-squares parabola through the five values, written out independently
    k = np.arange(-2, 3)
    coef = np.polyfit(0.25 * k, p, 2)
    assert float(ds["d2p_dh2"]) == pytest.approx(2 * coef[0], rel=1e-9, abs=1e-12)
    assert ds["d2p_dh2"].attrs["units"] == "m-2"
    assert float(ds["d2p_dh2_resolution"]) == pytest.approx(8 / (7 * 133 * 0.25**2))


def test_second_derivative_is_exact_on_a_parabola():
    from stochsep.calibration import second_derivative

    x = 0.1 * np.arange(-2, 3) + 1.3
    assert second_derivative(3.0 * x**2 - x + 2.0, 0.1) == pytest.approx(6.0)


def test_default_target_is_the_papers_table2_value():
    c = stochsep.load_config()["calibrate"]
    assert c["target"] == pytest.approx(paper.TABLE2[c["store"]][c["level"]] / 100.0)
