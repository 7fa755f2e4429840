"""The aircraft's trim and the flyable mark of each trajectory (theory §2.2, §2.3).

Truth: the level-flight lift coefficient and stall speed by hand (m g / (½ ρ V² S),
V_stall = sqrt(2 m g / (ρ S C_L,max))) and the linear lift curve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import stochsep
from stochsep.calibration import envelope_grid_samples
from stochsep.engine import evaluate
from stochsep.errors import ConfigError, InputError
from stochsep.release import release_settings, trim
from tests.conftest import CONFIG, G0, RHO, S_W
from tests.conftest import aircraft_config as _cfg
from tests.conftest import store_row as _row


# ------------------------------------------------------------------ the trim of a row
def test_70_t_at_50_m_s_needs_cl_2_849_and_cannot_fly():
    ev = evaluate(_row(50.0, **{"aircraft.mass": 70000.0}), _cfg())
    by_hand = 70000.0 * G0 / (0.5 * RHO * 50.0**2 * S_W)
    assert round(float(ev["trim_cl"][0]), 3) == 2.849
    assert float(ev["trim_cl"][0]) == pytest.approx(by_hand, rel=1e-12)
    assert int(ev["flyable"][0]) == 0
    # the trim attitude (C_L - C_L0) / C_Lalpha, in degrees
    assert float(ev["aircraft_pitch"][0]) == pytest.approx(
        math.degrees((by_hand - 0.84) / 5.16), rel=1e-12
    )
    for name in ("trim_cl", "flyable", "aircraft_pitch"):
        assert {"units", "long_name"} <= set(ev[name].attrs)
    # the trajectory is computed all the same
    assert np.isfinite(ev["min_clearance"].values).all()


def test_45_t_flies_over_the_whole_default_envelope():
    cfg = stochsep.load_config(CONFIG)
    v0 = cfg["envelope"]["airspeed"][0]
    ds = envelope_grid_samples(cfg, "II", "none", cfg["envelope"]["grid"]["airspeed"], 3)
    ev = evaluate(ds, cfg)
    assert cfg["aircraft"]["mass"] == 45000.0
    assert ev["flyable"].values.min() == 1
    # the slowest point is the one nearest the limit: C_L = 1.832 < 2.0
    slowest = 45000.0 * G0 / (0.5 * RHO * v0**2 * S_W)
    assert float(ev["trim_cl"].max()) == pytest.approx(slowest, rel=1e-12)
    assert slowest == pytest.approx(1.8317, abs=1e-4)


def test_release_stage_and_engine_share_one_trim():
    cfg = _cfg(mass=60000.0)
    v = np.array([50.0, 55.0, 56.0, 70.0])
    tr = trim(cfg, v)
    ev = evaluate(_row(v), cfg)
    assert np.array_equal(tr["trim_lift_coefficient"].values, ev["trim_cl"].values)
    assert np.array_equal(tr["flyable"].values, ev["flyable"].values)
    assert np.array_equal(tr["aircraft_pitch"].values, ev["aircraft_pitch"].values)
    # V_stall = sqrt(2 m g / (rho S C_Lmax)) = 55.25 m/s: 55 not flyable, 56 flyable
    v_stall = math.sqrt(2 * 60000.0 * G0 / (RHO * S_W * 2.0))
    assert 55.0 < v_stall < 56.0
    assert list(ev["flyable"].values) == [0, 0, 1, 1]


def test_the_stall_margin_is_a_factor_on_the_stall_speed():
    # 45 t at 60 m/s: C_L = 1.272; limit 2 / 1.2^2 = 1.389 flies, 2 / 1.3^2 = 1.183 does not
    cl = 45000.0 * G0 / (0.5 * RHO * 60.0**2 * S_W)
    assert 2.0 / 1.3**2 < cl < 2.0 / 1.2**2
    assert int(evaluate(_row(60.0), _cfg(stall_margin=1.2))["flyable"][0]) == 1
    assert int(evaluate(_row(60.0), _cfg(stall_margin=1.3))["flyable"][0]) == 0
    # per row: the same keys as samples variables
    ev = evaluate(_row([60.0, 60.0], **{"aircraft.stall_margin": [1.2, 1.3]}), _cfg())
    assert list(ev["flyable"].values) == [1, 0]
    ev = evaluate(_row([60.0, 60.0], **{"aircraft.cl_max": [1.3, 1.25]}), _cfg())
    assert list(ev["flyable"].values) == [1, 0]


def test_release_limit_cl_max_defaults_to_the_aircraft():
    assert release_settings(stochsep.load_config(None)).cl_max == 2.0
    assert release_settings(_cfg(cl_max=2.4)).cl_max == 2.4
    assert release_settings(_cfg(cl_max=2.4, stall_margin=1.1)).cl_max == pytest.approx(
        2.4 / 1.21, rel=1e-15
    )
    explicit = stochsep.load_config({"release_limit": {"cl_max": 1.9}, "aircraft": {"cl_max": 2.4}})
    assert release_settings(explicit).cl_max == 1.9


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("aircraft", "key"),
    [
        ({"cl_max": 0.0}, "aircraft.cl_max"),
        ({"cl_max": -1.0}, "aircraft.cl_max"),
        ({"cl_max": "two"}, "aircraft.cl_max"),
        ({"cl_max": True}, "aircraft.cl_max"),
        ({"cl_max": None}, "aircraft.cl_max"),
        ({"stall_margin": 0.9}, "aircraft.stall_margin"),
        ({"stall_margin": "1.2"}, "aircraft.stall_margin"),
    ],
)
def test_bad_flyable_keys_are_config_errors_naming_the_key(aircraft, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        stochsep.load_config({"aircraft": aircraft})


@pytest.mark.parametrize(
    ("key", "value"), [("aircraft.stall_margin", 0.95), ("aircraft.cl_max", 0.0)]
)
def test_bad_per_row_flyable_keys_name_the_variable(key, value):
    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        evaluate(_row(60.0, **{key: value}), _cfg())
