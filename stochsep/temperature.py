"""The paper's temperature claim, tested: envelope impact probability against the ISA offset.

The paper states that "nonstandard temperature conditions alter significantly the results".
In this model the air temperature acts through the density of the ISA atmosphere
(``atmosphere.density: null``, ``atmosphere.altitude``, ``atmosphere.isa_offset``): on the
store (its aerodynamic acceleration is proportional to rho) and on the aircraft (its
level-flight trim, hence where the tail sits relative to the door). :func:`temperature_scan`
computes, per store, the calm envelope impact probability (trapezoid rule on the envelope
grid, theory §7.1) at each offset, with its discretisation error (the grid of every other node),
and the least-squares change per 10 K.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from stochsep.atmosphere import isa_density
from stochsep.calibration import envelope_grid_samples
from stochsep.config import axis_size, load_config
from stochsep.engine import evaluate
from stochsep.errors import ConfigError
from stochsep.quadrature import (
    _coarse_weights,
    _flyable_coarse_weights,
    _flyable_grid_weights,
    trapezoid_weights,
)

__all__ = ["SIGNIFICANCE_FACTOR", "temperature_offsets", "temperature_scan"]

#: A temperature effect is called significant when its change over 10 K exceeds this many
#: times the largest discretisation error of the probabilities it is fitted to.
SIGNIFICANCE_FACTOR = 2.0


def temperature_offsets(cfg: Mapping[str, Any]) -> np.ndarray:
    """The ISA offsets (K) of the ``temperature`` section: ``isa_offset`` range by ``step``.

    Raises
    ------
    ConfigError
        A reversed range, or fewer than 3 or more than 121 offsets.
    """
    sec = cfg["temperature"]
    lo, hi = (float(v) for v in sec["isa_offset"])
    step = float(sec["step"])
    n = axis_size(lo, hi, step)
    if not 3 <= n <= 121:
        raise ConfigError(
            f"config key 'temperature.isa_offset': [{lo:g}, {hi:g}] K by temperature.step "
            f"{step:g} K gives {n} offsets; allowed: 3 to 121 offsets, the first below the last"
        )
    return lo + step * np.arange(n)


def temperature_scan(config: Any = None, *, threads: int | None = None) -> xr.Dataset:
    """Calm envelope impact probability of every store against the ISA temperature offset.

    Parameters
    ----------
    config : path, mapping or loaded configuration, optional
        The study configuration (sections ``temperature``, ``envelope``, ``atmosphere``,
        ``stores``). The density follows the ISA at ``atmosphere.altitude`` with each offset,
        whatever ``atmosphere.density`` says (the scan is about the density).
    threads : int, optional
        Numba threads.

    Returns
    -------
    xarray.Dataset
        Over ``(store, isa_offset)``: ``impact_probability`` (1, trapezoid rule on the
        envelope grid, over its flyable airspeeds only where the aircraft cannot fly at every
        one, theory §2.3; NaN at an offset with none; ``flyable_fraction`` over
        ``isa_offset`` says how much of the envelope is flyable) and ``discretisation_error`` (1, ``|P_h - P_2h|``, NaN where the grid
        cannot be halved); over ``isa_offset``: ``air_density`` (kg m-3); over ``store``:
        ``change_per_10K`` (percentage points per 10 K, the least-squares slope),
        ``change_per_10K_se`` (its standard error from the residuals) and ``significant``
        (1 where the change over 10 K exceeds :data:`SIGNIFICANCE_FACTOR` times the largest
        discretisation error).
    """
    cfg = load_config(config)
    offsets = temperature_offsets(cfg)
    grid = cfg["envelope"]["grid"]
    nv, na = int(grid["airspeed"]), int(grid["alpha"])
    w = trapezoid_weights(nv, na).ravel()
    w2 = _coarse_weights((nv, na))
    stores = list(cfg["stores"])
    p = np.zeros((len(stores), offsets.size))
    err = np.full_like(p, np.nan)
    fly_frac = np.ones(offsets.size)
    altitude = float(cfg["atmosphere"]["altitude"])
    rho = np.asarray(isa_density(np.full(offsets.size, altitude), offsets), dtype=float)
    for j, dT in enumerate(offsets):
        c = dict(cfg)
        c["atmosphere"] = dict(cfg["atmosphere"], density=None, isa_offset=float(dT))
        c = load_config(c)
        for i, st in enumerate(stores):
            hit = evaluate(envelope_grid_samples(c, st, "none", nv, na), c, threads=threads)
            h = hit["impact"].values.astype(float)
            fly = hit["flyable"].values.astype(bool)
            if fly.all():
                p[i, j] = float(w @ h)
                if w2 is not None:
                    err[i, j] = abs(p[i, j] - float(w2 @ h))
                continue
            # the flyable envelope only (theory §2.3): the trapezoid over its airspeeds
            env = np.arange(fly.size)
            wf = _flyable_grid_weights((nv, na), env, fly)
            fly_frac[j] = float(w[fly].sum())
            if not fly.any():
                p[i, j] = np.nan
                continue
            p[i, j] = float(wf @ np.where(wf > 0, h, 0.0))
            wc = _flyable_coarse_weights((nv, na), env, fly)
            if wc is not None:
                err[i, j] = abs(p[i, j] - float(wc @ np.where(wc > 0, h, 0.0)) / wc.sum())
    if not np.isfinite(p).any():
        raise ConfigError(
            "config key 'temperature.isa_offset': at no offset can the aircraft fly at any "
            "envelope airspeed (trim lift coefficient > aircraft.cl_max / "
            "aircraft.stall_margin**2 everywhere); allowed: offsets and an envelope with a "
            "flyable airspeed"
        )
    # least squares P(dT) = a + b dT, per store, in points per 10 K (over the offsets at
    # which the aircraft can fly somewhere in the envelope)
    ok = np.isfinite(p).all(axis=0)
    x = offsets[ok]
    X = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(X, (100.0 * p[:, ok]).T, rcond=None)
    resid = 100.0 * p[:, ok].T - X @ coef
    dof = max(x.size - 2, 1)
    s2 = (resid**2).sum(axis=0) / dof
    se_b = np.sqrt(s2 / max(((x - x.mean()) ** 2).sum(), 1e-300))
    slope10 = 10.0 * coef[1]
    max_err = 100.0 * np.nanmax(err, axis=1) if w2 is not None else np.full(len(stores), np.nan)
    significant = np.abs(slope10) > SIGNIFICANCE_FACTOR * np.nan_to_num(max_err, nan=0.0)
    return xr.Dataset(
        {
            "impact_probability": (("store", "isa_offset"), p, {"units": "1", "long_name": "envelope impact probability without turbulence (trapezoid rule), conditional on a flyable airspeed (NaN where none is)"}),
            "flyable_fraction": ("isa_offset", fly_frac, {"units": "1", "long_name": "fraction of the envelope (trapezoid weight) at which the aircraft can fly"}),
            "discretisation_error": (("store", "isa_offset"), err, {"units": "1", "long_name": "|P_h - P_2h|: difference to the grid of every other node"}),
            "air_density": ("isa_offset", rho, {"units": "kg m-3", "long_name": "ISA air density at atmosphere.altitude"}),
            "change_per_10K": ("store", slope10, {"units": "percent", "long_name": "least-squares change of the envelope impact probability per 10 K (percentage points)"}),
            "change_per_10K_se": ("store", 10.0 * se_b, {"units": "percent", "long_name": "standard error of change_per_10K from the fit residuals (percentage points per 10 K)"}),
            "max_discretisation_points": ("store", max_err, {"units": "percent", "long_name": "largest discretisation error over the offsets (percentage points)"}),
            "significant": ("store", significant.astype(np.int8), {"units": "1", "long_name": f"1 where |change_per_10K| > {SIGNIFICANCE_FACTOR:g} x max_discretisation_points"}),
        },
        coords={
            "store": ("store", stores, {"long_name": "store name"}),
            "isa_offset": ("isa_offset", offsets, {"units": "K", "long_name": "ISA temperature offset"}),
        },
        attrs={
            "altitude_m": altitude,
            "grid": f"{nv} x {na}",
            "aircraft_mass_kg": float(cfg["aircraft"]["mass"]),
            "significance_factor": SIGNIFICANCE_FACTOR,
            "density_note": "ISA density at each offset; the study's atmosphere.density is not used here",
        },
    )  # fmt: skip
