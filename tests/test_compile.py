"""The compile step warms the kernel paths a study can use (stochsep.pipeline.warm_paths)."""

from __future__ import annotations

import pytest

import stochsep
from stochsep.engine import KERNEL_PATHS, warm
from stochsep.pipeline import warm_paths


def test_the_default_study_leaves_the_general_and_free_variants_to_first_use():
    cfg = stochsep.load_config("config/config.yaml")
    assert warm_paths(cfg) == tuple(p for p in KERNEL_PATHS if p not in ("general", "free"))
    assert warm_paths(None) == KERNEL_PATHS


@pytest.mark.parametrize(
    "where",
    [
        lambda c: c.update(aero={**c["aero"], "hold": "pitch_attitude"}),
        lambda c: c.update(variants={"held": {"aero": {"hold": "pitch_attitude"}}}),
        lambda c: c["sensitivity"]["designs"]["population"].update(
            overrides={"aero": {"hold": "pitch_attitude"}}
        ),
    ],
)
def test_an_attitude_hold_anywhere_warms_the_general_variant(where):
    cfg = stochsep.load_config("config/config.yaml")
    where(cfg)
    assert "general" in warm_paths(cfg)


def test_warm_refuses_an_unknown_path():
    with pytest.raises(ValueError, match="unknown kernel paths"):
        warm(["calm", "fast"])


def test_rows_no_lane_takes_reach_no_lane_variant():
    import numpy as np

    from stochsep.core import kernel, layout

    n = kernel.COLS + 5  # two column blocks
    ints = np.zeros((layout.NI, n), np.int64)
    ints[layout.I_LEVEL] = -1
    G = np.zeros(layout.NG)  # (no C_m table, RK4, no flow field)
    G[:6] = 0.2, 5.0, 9.80665, 1.1, 0.26, 0.02
    ints[layout.I_MODE] = layout.MODE_FREE_TABLE  # every row free, tabulated: reference driver
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert off.tolist() == list(range(n))
    assert plain.size == turb.size == general.size == free.size == 0
    ints[layout.I_MODE] = layout.MODE_FREE_HOERNER  # calm free Hoerner rows: the free variant
    ints[layout.I_LEVEL, kernel.COLS :] = 1  # ... but not the turbulent ones
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert free.tolist() == [0] and off.tolist() == list(range(kernel.COLS, n))
    G[layout.G_CM_N] = 3.0  # a C_m table: every free row on the reference driver
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert off.size == n and free.size == 0
    G[layout.G_CM_N] = 0.0
    ints[layout.I_LEVEL] = -1
    ints[layout.I_MODE] = layout.MODE_FREE_TABLE
    ints[layout.I_MODE, 3] = layout.MODE_CONSTANT  # one calm lane row in the first block
    ints[layout.I_LEVEL, 4] = 2  # a turbulent free row beside it does not make the block turbulent
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert plain.tolist() == [0] and turb.size == general.size == free.size == 0 and 3 not in off
    ints[layout.I_MODE, kernel.COLS + 1] = layout.MODE_HOERNER  # the attitude held: general
    ints[layout.I_LEVEL, 3] = 0
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert turb.tolist() == [0] and general.tolist() == [kernel.COLS] and plain.size == 0
    G[layout.G_TMAX] = 0.0  # no step to take: every row on the reference driver
    off, plain, turb, general, free = kernel._blocks(ints, G, 0, n)
    assert off.size == n and plain.size == turb.size == general.size == free.size == 0


def test_the_free_variant_is_warmed_only_where_evaluate_jobs_run_a_free_attitude():
    cfg = stochsep.load_config("config/config.yaml")
    assert cfg["free_pitch"]["enabled"] and "free" not in warm_paths(cfg)  # (one job)
    cfg["variants"] = {"free": {"aero": {"hold": "free"}}}
    assert "free" in warm_paths(cfg)
    assert "free" in warm_paths(stochsep.load_config("config/free.yaml"))


def test_the_flow_field_lanes_are_warmed_only_where_the_horseshoe_runs():
    cfg = stochsep.load_config("config/config.yaml")
    assert "flow" in warm_paths(cfg)  # (the default study's aircraft models: the downwash)
    off = stochsep.load_config(
        {**cfg, "aircraft_models": {**cfg["aircraft_models"], "enabled": False}}
    )
    assert "flow" not in warm_paths(off)
    ac = {**off["aircraft"], "flow_field": {"model": "horseshoe", "table": None}}
    assert "flow" in warm_paths(stochsep.load_config({**off, "aircraft": ac}))
    assert "flow" in warm_paths(
        {**off, "variants": {"dw": {"aircraft": {"flow_field": {"model": "horseshoe"}}}}}
    )
