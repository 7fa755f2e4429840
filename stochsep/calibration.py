"""Bisection of one numeric config key to hit a target impact probability."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from stochsep.config import get_key, load_config, set_key
from stochsep.engine import evaluate
from stochsep.errors import ConfigError

__all__ = ["envelope_grid_samples", "impact_probability", "calibrate"]

_UNITS = {
    "aircraft.tail.height": "m",
    "aircraft.tail.thickness": "m",
    "aircraft.mass": "kg",
    "aircraft.cl0": "1",
    "aircraft.pitch_attitude": "degree",
    "atmosphere.density": "kg m-3",
}


def envelope_grid_samples(
    cfg: Mapping[str, Any], store: str, level: str, n_airspeed: int, n_alpha: int
) -> xr.Dataset:
    """A full-factorial grid over the envelope for one store and level (one realisation)."""
    env = cfg["envelope"]
    st = cfg["stores"][store]
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]
    V, A = np.meshgrid(
        np.linspace(v0, v1, n_airspeed),
        np.linspace(a0, a1, n_alpha),
        indexing="ij",
    )
    n = V.size
    return xr.Dataset(
        {
            "mass": ("sample", np.full(n, float(st["mass"]))),
            "length": ("sample", np.full(n, float(st["length"]))),
            "diameter": ("sample", np.full(n, float(st["diameter"]))),
            "airspeed": ("sample", V.ravel()),
            "alpha": ("sample", A.ravel()),
            "turbulence": ("sample", np.full(n, level)),
            "store": ("sample", np.full(n, store)),
        },
        coords={"sample": np.arange(n)},
    )


def impact_probability(
    cfg: Mapping[str, Any], samples: xr.Dataset, threads: int | None = None
) -> float:
    """Fraction of ``samples`` whose trajectory strikes the tail under ``cfg``."""
    return float(evaluate(samples, cfg, threads=threads)["impact"].mean())


def calibrate(
    config: Mapping[str, Any] | None = None,
    *,
    key: str | None = None,
    target: float | None = None,
    store: str | None = None,
    level: str | None = None,
    bracket: tuple[float, float] | None = None,
    tolerance: float | None = None,
    threads: int | None = None,
) -> xr.Dataset:
    """Bisect ``key`` until the envelope impact probability of ``store`` equals ``target``.

    Defaults come from the config's ``calibrate`` section (key ``aircraft.tail.height``,
    target 0.1943 = the paper's store I without turbulence, the study's envelope grid).

    Returns
    -------
    xarray.Dataset
        Over dim ``iteration``: ``value`` (the key's value) and ``impact_probability``;
        attributes ``key``, ``target``, ``fitted_value``, ``fitted_probability``,
        ``configured_value`` (the key's value in the config), ``store``, ``level``.

    Raises
    ------
    ConfigError
        If the bracket does not enclose the target.
    """
    cfg = load_config(config)
    c = cfg["calibrate"]
    key = key or c["key"]
    target = c["target"] if target is None else target
    store = store or c["store"]
    level = level or c["level"]
    lo, hi = bracket or c["bracket"]
    tol = tolerance or c["tolerance"]
    if store not in cfg["stores"]:
        raise ConfigError(
            f"config key 'calibrate.store': {store!r} is not one of the stores {list(cfg['stores'])}"
        )
    grid = c["grid"] or cfg["envelope"]["grid"]
    samples = envelope_grid_samples(cfg, store, level, grid["airspeed"], grid["alpha"])
    configured = get_key(cfg, key)
    if configured is None and key == "aircraft.tail.height":
        configured = cfg["aircraft"]["tail"]["leading_edge"][1]

    values: list[float] = []
    probs: list[float] = []

    def f(x: float) -> float:
        p = impact_probability(load_config(set_key(cfg, key, float(x))), samples, threads)
        values.append(float(x))
        probs.append(p)
        return p - target

    f_lo, f_hi = f(lo), f(hi)
    if f_lo * f_hi > 0:
        raise ConfigError(
            f"config key 'calibrate.bracket': [{lo}, {hi}] gives impact probabilities "
            f"{probs[0]:.4f} and {probs[1]:.4f}, which do not enclose the target {target:.4f}"
        )
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        if f_mid == 0:
            lo = hi = mid
            break
        if (f_mid < 0) == (f_lo < 0):
            lo, f_lo = mid, f_mid
        else:
            hi, f_hi = mid, f_mid
    # report the iterate closest to the target among the final bracket ends
    fitted = lo if abs(f_lo) <= abs(f_hi) else hi
    units = _UNITS.get(key, "")
    ds = xr.Dataset(
        {
            "value": ("iteration", np.array(values), {"units": units, "long_name": key}),
            "impact_probability": (
                "iteration",
                np.array(probs),
                {
                    "units": "1",
                    "long_name": f"envelope impact probability of store {store}, {level}",
                },
            ),
        },
        coords={"iteration": np.arange(len(values))},
    )
    ds.attrs.update(
        {
            "key": key,
            "target": float(target),
            "fitted_value": float(fitted),
            "fitted_probability": float(probs[values.index(fitted)]),
            "configured_value": float(configured),
            "store": store,
            "level": level,
            "tolerance": float(tol),
            "grid": f"{grid['airspeed']} x {grid['alpha']}",
            "units": units,
        }
    )
    return ds
