"""Bisection calibration of a config key."""

from __future__ import annotations

import pytest

import stochsep
from stochsep.calibration import calibrate, envelope_grid_samples, impact_probability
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
    assert impact_probability(fitted_cfg, samples) == pytest.approx(a["fitted_probability"])
    # a 7 x 19 grid resolves the probability in steps of 1/133; the bisection ends within
    # one or two steps of the target (the probability is a step function of the height)
    assert abs(a["fitted_probability"] - 0.1943) <= 2.0 / 133
    # the iterates bracket the target: some above, some below
    p = ds["impact_probability"].values
    assert (p > 0.1943).any() and (p < 0.1943).any()
    assert a["configured_value"] == -0.85


def test_bracket_that_misses_the_target_is_a_config_error():
    with pytest.raises(stochsep.ConfigError, match="calibrate.bracket"):
        calibrate(stochsep.load_config(SMALL), bracket=(0.5, 1.0))
