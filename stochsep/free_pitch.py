"""Is holding the angle of attack conservative? The envelope with the store's attitude free.

The paper holds the store's angle of attack constant along each trajectory as a "worst case"
and names the moment as its further work. :func:`free_pitch_study` evaluates the release
envelope of every store with the pitching dynamics of theory §4.2 (``aero.hold: free``) over a
range of ``aero.moment.munk_factor`` (the unknown fraction of the potential-flow couple that
survives separation) and of the initial pitch rate, and beside it the same envelope with the
angle of attack held (the paper's assumption, the study's ``aero.hold: angle_of_attack``).
The initial attitude of a free store is the sample's alpha (its angle of attack at release,
in the aircraft's undisturbed relative wind), so the two runs start from the same state.

Per store and case it reports the envelope impact probability (trapezoid rule over airspeed
and alpha, as Table 2), the impact probability at each airspeed with alpha uniform over the
envelope (trapezoid rule over alpha), and the release limit: the highest airspeed of the grid
at which that probability is at most the target there and at every lower airspeed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from stochsep.calibration import envelope_grid_samples
from stochsep.config import load_config
from stochsep.engine import evaluate
from stochsep.errors import ConfigError
from stochsep.quadrature import trapezoid_weights

__all__ = ["free_pitch_study", "release_limit_from_curve"]


def release_limit_from_curve(airspeed: np.ndarray, p: np.ndarray, target: float) -> float:
    """The highest airspeed with ``p <= target`` there and at every lower airspeed (m/s).

    Parameters
    ----------
    airspeed : array, shape (n,)
        Rising airspeeds (m/s).
    p : array, shape (n,)
        Impact probability at each (1).
    target : float
        The risk target (1).

    Returns
    -------
    float
        The limit, or NaN when the lowest airspeed already exceeds the target.
    """
    ok = np.cumprod(np.asarray(p) <= target).astype(bool)
    return float(airspeed[ok][-1]) if ok.any() else float("nan")


def _held_config(cfg: Mapping[str, Any]) -> dict[str, Any]:
    return load_config({**cfg, "aero": {**cfg["aero"], "hold": "angle_of_attack"}})


def _free_config(cfg: Mapping[str, Any], cg_offset: float) -> dict[str, Any]:
    aero = dict(cfg["aero"], hold="free", moment=dict(cfg["aero"]["moment"], cg_offset=cg_offset))
    return load_config({**cfg, "aero": aero})


def free_pitch_study(config: Any = None, *, threads: int | None = None) -> xr.Dataset:
    """The envelope of every store with the attitude free, beside the angle of attack held.

    Parameters
    ----------
    config : path, mapping or loaded configuration, optional
        The study configuration: section ``free_pitch`` (``munk_factor``, ``pitch_rate``,
        ``cg_offset``, ``grid``, ``level``, ``stores``, ``targets``), and ``envelope``,
        ``aero`` (its ``moment`` keys other than those the section sets), ``integration``.
    threads : int, optional
        Numba threads.

    Returns
    -------
    xarray.Dataset
        Over ``(store, munk_factor, pitch_rate)``: ``impact_probability`` (1) with the
        attitude free, and ``conservative`` (1 where the held run's envelope probability is
        at least the free one's and its release limit at most the free one's at every
        target); over ``(store, munk_factor, pitch_rate, airspeed)``: ``p_airspeed`` (1);
        over ``(store, munk_factor, pitch_rate, target)``: ``release_limit`` (m s-1, NaN:
        none on the grid); over ``store`` and ``(store, airspeed)``, ``(store, target)``: the
        same with the angle of attack held (``*_held``).
    """
    cfg = load_config(config)
    sec = cfg["free_pitch"]
    stores = list(sec["stores"] or cfg["stores"])
    unknown = [st for st in stores if st not in cfg["stores"]]
    if unknown:
        raise ConfigError(
            f"config key 'free_pitch.stores': unknown store {unknown[0]!r}; allowed: "
            f"{', '.join(cfg['stores'])}"
        )
    munk = np.asarray(sec["munk_factor"], dtype=float)
    rates = np.asarray(sec["pitch_rate"], dtype=float)
    targets = np.asarray(sec["targets"], dtype=float)
    nv, na = int(sec["grid"]["airspeed"]), int(sec["grid"]["alpha"])
    level = sec["level"]
    w = trapezoid_weights(nv, na)  # (nv, na), sums to 1
    w_alpha = w / w.sum(axis=1, keepdims=True)  # alpha uniform at each airspeed
    v0, v1 = cfg["envelope"]["airspeed"]
    airspeed = np.linspace(v0, v1, nv)
    held_cfg = _held_config(cfg)
    free_cfg = _free_config(cfg, float(sec["cg_offset"]))
    shape = (len(stores), munk.size, rates.size)
    p_env = np.zeros(shape)
    p_v = np.zeros((*shape, nv))
    p_env_h = np.zeros(len(stores))
    p_v_h = np.zeros((len(stores), nv))
    for i, st in enumerate(stores):
        ds = envelope_grid_samples(cfg, st, level, nv, na)
        hit = evaluate(ds, held_cfg, threads=threads)["impact"].values.reshape(nv, na)
        p_env_h[i] = float((w * hit).sum())
        p_v_h[i] = (w_alpha * hit).sum(axis=1)
        n = ds.sizes["sample"]
        for j, f in enumerate(munk):
            for k, q0 in enumerate(rates):
                case = ds.assign(
                    {
                        "aero.moment.munk_factor": ("sample", np.full(n, f)),
                        "release.pitch_rate": ("sample", np.full(n, q0)),
                    }
                )
                hit = evaluate(case, free_cfg, threads=threads)["impact"].values.reshape(nv, na)
                p_env[i, j, k] = float((w * hit).sum())
                p_v[i, j, k] = (w_alpha * hit).sum(axis=1)
    lim = np.array(
        [release_limit_from_curve(airspeed, c, t) for c in p_v.reshape(-1, nv) for t in targets]
    ).reshape(*shape, targets.size)
    lim_h = np.array(
        [release_limit_from_curve(airspeed, c, t) for c in p_v_h for t in targets]
    ).reshape(len(stores), targets.size)
    # NaN limits (none on the grid) compare as the lowest possible
    lo = airspeed[0] - 1.0
    later = np.nan_to_num(lim, nan=lo) >= np.nan_to_num(lim_h, nan=lo)[:, None, None, :]
    conservative = (p_env <= p_env_h[:, None, None] + 1e-12) & later.all(axis=-1)
    case_dims = ("store", "munk_factor", "pitch_rate")
    return xr.Dataset(
        {
            "impact_probability": (case_dims, p_env, {"units": "1", "long_name": "envelope impact probability, attitude free (trapezoid rule over airspeed and alpha)"}),
            "impact_probability_held": ("store", p_env_h, {"units": "1", "long_name": "envelope impact probability, angle of attack held (the paper's assumption)"}),
            "p_airspeed": ((*case_dims, "airspeed"), p_v, {"units": "1", "long_name": "impact probability at the airspeed, alpha uniform over the envelope, attitude free"}),
            "p_airspeed_held": (("store", "airspeed"), p_v_h, {"units": "1", "long_name": "impact probability at the airspeed, alpha uniform, angle of attack held"}),
            "release_limit": ((*case_dims, "target"), lim, {"units": "m s-1", "long_name": "highest grid airspeed with p_airspeed <= target there and below, attitude free (NaN: none)"}),
            "release_limit_held": (("store", "target"), lim_h, {"units": "m s-1", "long_name": "release limit with the angle of attack held (NaN: none)"}),
            "conservative": (case_dims, conservative.astype(np.int8), {"units": "1", "long_name": "1 where holding the angle of attack is conservative: its envelope probability >= the free one and its release limits <= the free ones"}),
        },
        coords={
            "store": ("store", stores, {"long_name": "store name"}),
            "munk_factor": ("munk_factor", munk, {"units": "1", "long_name": "fraction of the Munk couple (aero.moment.munk_factor)"}),
            "pitch_rate": ("pitch_rate", rates, {"units": "degree s-1", "long_name": "initial pitch rate, nose up (release.pitch_rate)"}),
            "airspeed": ("airspeed", airspeed, {"units": "m s-1", "long_name": "aircraft true airspeed"}),
            "target": ("target", targets, {"units": "1", "long_name": "risk target"}),
        },
        attrs={
            "turbulence": level,
            "grid": f"{nv} x {na}",
            "cg_offset_m": float(sec["cg_offset"]),
            "pitch_damping": "strip theory" if cfg["aero"]["moment"]["pitch_damping"] is None else float(cfg["aero"]["moment"]["pitch_damping"]),
            "pitch_dt_s": float(cfg["integration"]["pitch_dt"]),
            "pitch_method": str(cfg["integration"]["pitch_method"]),
            "pitch_tol": float(cfg["integration"]["pitch_tol"]),
        },
    )  # fmt: skip
