"""Designs of experiments over the release envelope (chaospy distributions, seeded draws).

Every random draw comes from a ``numpy.random.Generator`` seeded from the study seed (never
numpy's global state, which chaospy's own Latin hypercube would use).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import chaospy
import numpy as np
import xarray as xr

import stochsep
from stochsep.config import config_sha256, load_config
from stochsep.engine import SAMPLE_ATTRS

__all__ = ["unit_design", "envelope_design", "DESIGNS"]

DESIGNS = ("grid", "lhs", "sobol", "halton", "random")


def unit_design(design: str, n: int, dim: int, rng: np.random.Generator) -> np.ndarray:
    """Points in the unit hypercube.

    Parameters
    ----------
    design : {'lhs', 'sobol', 'halton', 'random'}
        Latin hypercube (one point per stratum, strata randomly paired, uniform within),
        chaospy's Sobol' or Halton low-discrepancy sequence, or plain Monte Carlo.
    n, dim : int
        Number of points and dimension.
    rng : numpy.random.Generator
        The source of every random draw.

    Returns
    -------
    ndarray, shape (dim, n)
        Coordinates in [0, 1).
    """
    if design == "lhs":
        u = np.empty((dim, n))
        for d in range(dim):
            u[d] = (rng.permutation(n) + rng.random(n)) / n
        return u
    if design == "sobol":
        return np.asarray(chaospy.create_sobol_samples(n, dim, seed=1), dtype=float).reshape(dim, n)
    if design == "halton":
        return np.asarray(chaospy.create_halton_samples(n, dim), dtype=float).reshape(dim, n)
    if design == "random":
        return rng.random((dim, n))
    raise ValueError(f"unknown design {design!r}")


def _points(env: Mapping[str, Any], rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]
    if env["design"] == "grid":
        V, A = np.meshgrid(
            np.linspace(v0, v1, env["grid"]["airspeed"]),
            np.linspace(a0, a1, env["grid"]["alpha"]),
            indexing="ij",
        )
        return V.ravel(), A.ravel()
    joint = chaospy.J(chaospy.Uniform(v0, v1), chaospy.Uniform(a0, a1))
    u = unit_design(env["design"], env["n_points"], 2, rng)
    x = np.asarray(joint.inv(u))
    return x[0], x[1]


def envelope_design(
    config: Mapping[str, Any] | str | None = None,
    *,
    stores: list[str] | None = None,
    levels: list[str] | None = None,
) -> xr.Dataset:
    """The envelope study's samples for every store and turbulence level (MODEL §8, §10).

    V ~ U[airspeed range], alpha ~ U[alpha range] by ``envelope.design``; the same points for
    every store and level; ``envelope.realizations`` repetitions of each point at turbulent
    levels (each with its own random stream), one at level ``none``.

    Returns
    -------
    xarray.Dataset
        Dimension ``sample`` (global index 0..N-1), variables ``mass`` (kg), ``length``,
        ``diameter`` (m), ``airspeed`` (m s-1), ``alpha`` (degree), ``turbulence``, ``store``,
        ``realization``; attributes ``study``, ``design``, ``seed``, ``config_sha256``,
        ``stochsep_version``.
    """
    cfg = load_config(config)
    env = cfg["envelope"]
    rng = np.random.default_rng(np.random.SeedSequence(cfg["seed"], spawn_key=(0x5A4D,)))
    V, A = _points(env, rng)
    stores = list(cfg["stores"]) if stores is None else stores
    levels = list(env["levels"]) if levels is None else levels
    blocks: dict[str, list[np.ndarray]] = {
        k: []
        for k in (
            "mass",
            "length",
            "diameter",
            "airspeed",
            "alpha",
            "turbulence",
            "store",
            "realization",
        )
    }
    for s in stores:
        st = cfg["stores"][s]
        for lv in levels:
            k = 1 if lv == "none" else env["realizations"]
            n = V.size * k
            blocks["airspeed"].append(np.repeat(V, k))
            blocks["alpha"].append(np.repeat(A, k))
            blocks["realization"].append(np.tile(np.arange(k), V.size))
            for q in ("mass", "length", "diameter"):
                blocks[q].append(np.full(n, float(st[q])))
            blocks["turbulence"].append(np.full(n, lv, dtype=object))
            blocks["store"].append(np.full(n, s, dtype=object))
    data = {k: np.concatenate(v) for k, v in blocks.items()}
    n = data["mass"].size
    ds = xr.Dataset(
        coords={"sample": ("sample", np.arange(n), {"long_name": "global sample index"})}
    )
    for k, v in data.items():
        if k in ("turbulence", "store"):
            v = v.astype(str)
        ds[k] = ("sample", v)
        ds[k].attrs.update(
            SAMPLE_ATTRS.get(k, {"long_name": "turbulence realisation at this point", "units": "1"})
        )
    ds.attrs.update(
        {
            "study": cfg["study"],
            "design": env["design"],
            "seed": int(cfg["seed"]),
            "config_sha256": config_sha256(cfg),
            "stochsep_version": stochsep.__version__,
        }
    )
    return ds
