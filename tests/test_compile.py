"""The compile step warms the kernel paths a study can use (stochsep.pipeline.warm_paths)."""

from __future__ import annotations

import pytest

import stochsep
from stochsep.engine import KERNEL_PATHS, warm
from stochsep.pipeline import warm_paths


def test_the_default_study_leaves_the_general_variant_to_first_use():
    cfg = stochsep.load_config("config/config.yaml")
    assert warm_paths(cfg) == tuple(p for p in KERNEL_PATHS if p != "general")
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
