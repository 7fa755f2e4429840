"""Config keys that vary per trajectory: a samples variable named by its dotted config key.

Truth: the same trajectories evaluated under configs that set each value (the per-row path
must be bit-identical to a config that carries the value).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
import xarray as xr

import stochsep
from stochsep.config import set_key
from stochsep.engine import ROW_KEYS, evaluate
from stochsep.errors import ConfigError, InputError

OUT = ("impact", "min_clearance", "t_closest", "x_closest", "z_closest", "t_end")


def _samples(n: int, seed: int = 4, level: str = "none") -> xr.Dataset:
    rng = np.random.default_rng(seed)
    return xr.Dataset(
        {
            "mass": ("sample", rng.uniform(30, 60, n)),
            "length": ("sample", rng.uniform(0.8, 1.3, n)),
            "diameter": ("sample", rng.uniform(0.25, 0.45, n)),
            "airspeed": ("sample", rng.uniform(50, 80, n)),
            "alpha": ("sample", rng.uniform(0, 90, n)),
            "turbulence": ("sample", np.full(n, level)),
        },
        coords={"sample": np.arange(n)},
    )


CASES = [
    ("aircraft.mass", [38000.0, 45000.0, 66000.0], {}),
    ("aircraft.tail.height", [-1.0, -0.808, -0.6], {}),
    ("aircraft.tail.thickness", [0.2, 0.4, 0.6], {}),
    ("release.velocity.0", [-2.0, -1.0, 0.0], {}),
    ("release.velocity.1", [-2.0, 0.0, 1.0], {}),
    ("release.offset.1", [-0.2, 0.0, 0.3], {}),
    ("aero.k", [0.8, 1.0, 1.2], {}),
    ("atmosphere.density", [1.0, 1.189, 1.3], {}),
    ("atmosphere.isa_offset", [-20.0, 0.0, 30.0], {"atmosphere": {"density": None}}),
]


@pytest.mark.parametrize(("key", "values", "base"), CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("level", ["none", "strong"])
def test_a_per_row_key_equals_the_config_that_sets_it(key, values, base, level):
    cfg = stochsep.load_config(copy.deepcopy(base) if base else None)
    n = 60
    ds = _samples(n, level=level)
    pick = np.arange(n) % len(values)
    ds[key] = ("sample", np.asarray(values)[pick])
    got = evaluate(ds, cfg)
    assert np.array_equal(got[key].values, ds[key].values)
    plain = ds.drop_vars(key)
    for j, value in enumerate(values):
        rows = np.flatnonzero(pick == j)
        ref = evaluate(plain.isel(sample=rows), set_key(cfg, key, value))
        for name in OUT:
            np.testing.assert_array_equal(
                got[name].values[rows], ref[name].values, err_msg=f"{key}={value}: {name}"
            )


def test_the_per_row_path_has_no_loop_over_rows():
    # 20,000 rows, each with its own aircraft mass: one vectorised build, one kernel call
    ds = _samples(20_000, seed=8)
    ds["aircraft.mass"] = ("sample", np.linspace(35_000.0, 70_000.0, 20_000))
    evaluate(ds)  # (warm)
    import time

    t0 = time.perf_counter()
    with_rows = evaluate(ds)
    t_rows = time.perf_counter() - t0
    t0 = time.perf_counter()
    evaluate(ds.drop_vars("aircraft.mass"))
    t_plain = time.perf_counter() - t0
    assert with_rows.sizes["sample"] == 20_000
    assert t_rows < 3 * t_plain + 0.5  # a Python loop per row would take far longer


@pytest.mark.parametrize(
    ("key", "value", "base", "error", "match"),
    [
        (
            "aircraft.tail.leading",
            1.0,
            None,
            InputError,
            "not a config key that can vary per sample; allowed: aircraft.mass",
        ),
        ("turbulence.altitude", 100.0, None, InputError, "'turbulence.altitude': not a config key"),
        ("aircraft.mass", 0.0, None, InputError, r"'aircraft.mass'.*\[1e-09, inf\] kg"),
        ("aircraft.mass", np.nan, None, InputError, "'aircraft.mass'"),
        ("atmosphere.isa_offset", 10.0, None, ConfigError, "atmosphere.density: null"),
        (
            "atmosphere.isa_offset",
            150.0,
            {"atmosphere": {"density": None}},
            InputError,
            r"\[-100, 100\] K",
        ),
        (
            "aero.k",
            1.1,
            {"aero": {"hold": "pitch_attitude"}},
            InputError,
            "aero.hold 'angle_of_attack'",
        ),
        ("aircraft.tail.trailing_edge.0", -5.0, None, InputError, "not aft of the leading edge"),
    ],
)
def test_bad_per_row_keys_are_refused_naming_the_variable(key, value, base, error, match):
    ds = _samples(5)
    ds[key] = ("sample", np.full(5, value))
    with pytest.raises(error, match=match):
        evaluate(ds, stochsep.load_config(base))


def test_every_row_key_is_a_numeric_config_key():
    cfg = stochsep.load_config(None)
    from stochsep.config import get_key

    for key in ROW_KEYS:
        if key in (
            "aircraft.tail.height",
            "atmosphere.density",
            "atmosphere.altitude",
            "atmosphere.isa_offset",
        ):
            continue  # may be null in the defaults
        assert isinstance(get_key(cfg, key), float | int), key
