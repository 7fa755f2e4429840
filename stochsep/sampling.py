"""Designs of experiments over the release envelope (chaospy distributions, seeded draws).

Every random draw comes from a ``numpy.random.Generator`` seeded from the study seed (never
numpy's global state, which chaospy's own Latin hypercube would use).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import chaospy
import numpy as np
import xarray as xr

import stochsep
from stochsep.config import config_sha256, load_config
from stochsep.engine import SAMPLE_ATTRS
from stochsep.errors import ConfigError, InputError

__all__ = [
    "DESIGNS",
    "design_points",
    "envelope_design",
    "envelope_points",
    "n_trajectories",
    "point_of",
    "samples_of",
    "unit_design",
]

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


DESIGN_ATTRS: dict[str, dict[str, str]] = {
    "realizations": {
        "units": "1",
        "long_name": "trajectories (turbulence realisations) of the point",
    },
    "first_sample": {"units": "1", "long_name": "global index of the point's first trajectory"},
    "envelope_point": {"units": "1", "long_name": "index of the (airspeed, alpha) envelope point"},
}


def envelope_points(
    env: Mapping[str, Any], rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """The envelope's (airspeed, alpha) points: a closed grid or a seeded random design.

    Parameters
    ----------
    env : Mapping
        The ``envelope`` section (ranges, design, grid, n_points).
    rng : numpy.random.Generator
        Source of every random draw of the random designs.

    Returns
    -------
    airspeed, alpha : ndarray, shape (n_points,)
        m/s and degree, airspeed-major for the grid.
    """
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


def design_points(
    config: Mapping[str, Any] | str | None = None,
    *,
    stores: Sequence[str] | None = None,
    levels: Sequence[str] | None = None,
) -> xr.Dataset:
    """The design points of an envelope run: store × level × envelope point.

    Points are ordered store-major, then level, then envelope point; a point at level
    ``none`` has one realisation, a turbulent one ``envelope.realizations``. The trajectories
    of the run are numbered in the same order, realisation-minor, as the rows of
    :func:`stochsep.sampling.envelope_design`.

    Returns
    -------
    xarray.Dataset
        Dim ``point``: ``store``, ``turbulence``, ``mass`` (kg), ``length``, ``diameter`` (m),
        ``airspeed`` (m s-1), ``alpha`` (degree), ``envelope_point``, ``realizations`` and
        ``first_sample`` (int64). Attributes ``study``, ``design``, ``seed``,
        ``config_sha256``, ``stochsep_version`` and ``n_trajectories``.
    """
    cfg = load_config(config)
    env = cfg["envelope"]
    rng = np.random.default_rng(np.random.SeedSequence(cfg["seed"], spawn_key=(0x5A4D,)))
    V, A = envelope_points(env, rng)
    stores = list(cfg["stores"]) if stores is None else list(stores)
    levels = list(env["levels"]) if levels is None else list(levels)
    for s in stores:
        if s not in cfg["stores"]:
            raise ConfigError(
                f"config key 'stores': no store {s!r} (stores: {list(cfg['stores'])})"
            )
    npt = V.size
    cols: dict[str, list[np.ndarray]] = {
        k: [] for k in ("store", "turbulence", "mass", "length", "diameter", "airspeed", "alpha")
    }
    cols.update({"envelope_point": [], "realizations": []})
    for s in stores:
        st = cfg["stores"][s]
        for lv in levels:
            cols["store"].append(np.full(npt, s, dtype=object))
            cols["turbulence"].append(np.full(npt, lv, dtype=object))
            for q in ("mass", "length", "diameter"):
                cols[q].append(np.full(npt, float(st[q])))
            cols["airspeed"].append(V)
            cols["alpha"].append(A)
            cols["envelope_point"].append(np.arange(npt, dtype=np.int64))
            k = 1 if lv == "none" else int(env["realizations"])
            cols["realizations"].append(np.full(npt, k, dtype=np.int64))
    data = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
    reps = data["realizations"].astype(np.int64)
    first = np.concatenate([[0], np.cumsum(reps)[:-1]]).astype(np.int64) if reps.size else reps
    ds = xr.Dataset(
        coords={
            "point": (
                "point",
                np.arange(reps.size, dtype=np.int64),
                {"long_name": "design point index"},
            )
        }
    )
    for name, v in data.items():
        if name in ("store", "turbulence"):
            v = np.asarray(v, dtype=str)
        elif name in ("envelope_point", "realizations"):
            v = np.asarray(v, dtype=np.int64)
        ds[name] = ("point", v, dict(SAMPLE_ATTRS.get(name, DESIGN_ATTRS.get(name, {}))))
    ds["first_sample"] = ("point", first, dict(DESIGN_ATTRS["first_sample"]))
    ds.attrs.update(
        {
            "study": cfg["study"],
            "design": env["design"],
            "seed": int(cfg["seed"]),
            "config_sha256": config_sha256(cfg),
            "stochsep_version": stochsep.__version__,
            "n_trajectories": int(reps.sum()),
            "n_envelope_points": int(npt),
        }
    )
    if env["design"] == "grid":  # the quadrature's shape (stochsep.quadrature)
        ds.attrs.update(
            {"grid_airspeed": int(env["grid"]["airspeed"]), "grid_alpha": int(env["grid"]["alpha"])}
        )
    return ds


def n_trajectories(design: xr.Dataset) -> int:
    """Trajectories of a design: the sum of its points' realisations."""
    return int(np.asarray(design["realizations"].values, dtype=np.int64).sum())


def point_of(design: xr.Dataset, index: np.ndarray) -> np.ndarray:
    """The design point (position along ``point``) of each global trajectory index."""
    first = np.asarray(design["first_sample"].values, dtype=np.int64)
    return np.searchsorted(first, index, side="right") - 1


def samples_of(design: xr.Dataset, lo: int, hi: int) -> xr.Dataset:
    """The samples of trajectories ``lo .. hi-1`` of a design, as the engine reads them.

    Equal, row for row, to ``envelope_design(cfg).isel(sample=slice(lo, hi))``.

    Returns
    -------
    xarray.Dataset
        Dim ``sample`` (global indices lo..hi-1): ``mass``, ``length``, ``diameter``,
        ``airspeed``, ``alpha``, ``turbulence``, ``store``, ``realization``.
    """
    n = n_trajectories(design)
    if not 0 <= lo <= hi <= n:
        raise InputError(f"trajectory range [{lo}, {hi}) is outside the design's [0, {n})")
    t = np.arange(lo, hi, dtype=np.int64)
    p = point_of(design, t)
    ds = xr.Dataset(coords={"sample": ("sample", t, {"long_name": "global sample index"})})
    for k in ("mass", "length", "diameter", "airspeed", "alpha", "turbulence", "store"):
        ds[k] = ("sample", np.asarray(design[k].values)[p], dict(SAMPLE_ATTRS[k]))
    first = np.asarray(design["first_sample"].values, dtype=np.int64)
    ds["realization"] = (
        "sample",
        t - first[p],
        {"long_name": "turbulence realisation at this point", "units": "1"},
    )
    return ds


def envelope_design(
    config: Mapping[str, Any] | str | None = None,
    *,
    stores: list[str] | None = None,
    levels: list[str] | None = None,
) -> xr.Dataset:
    """The envelope study's samples for every store and turbulence level (theory §7.1, §10.2).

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
    design = design_points(config, stores=stores, levels=levels)
    ds = samples_of(design, 0, n_trajectories(design))
    ds.attrs.update(
        {
            k: v
            for k, v in design.attrs.items()
            if k not in ("n_trajectories", "n_envelope_points", "grid_airspeed", "grid_alpha")
        }
    )
    return ds
