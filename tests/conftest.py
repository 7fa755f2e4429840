"""Shared fixtures and helpers."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import stochsep


def pytest_collection_modifyitems(config, items):
    """The ``slow`` tier is opt-in: skipped unless ``-m`` names it or STOCHSEP_SLOW=1."""
    if "slow" in (config.option.markexpr or "") or os.environ.get("STOCHSEP_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow tier: opt in with -m slow or STOCHSEP_SLOW=1")
    for item in items:
        if item.get_closest_marker("slow") is not None:
            item.add_marker(skip)


PAPER_STORES = {"I": (33.0, 0.90, 0.30), "II": (41.5, 1.17, 0.30), "III": (57.0, 1.00, 0.40)}


def make_samples(mass, length, diameter, airspeed, alpha, **extra) -> xr.Dataset:
    """A samples Dataset from equal-length arrays (broadcast scalars)."""
    arrays = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(v, float)) for v in (mass, length, diameter, airspeed, alpha))
    )
    names = ("mass", "length", "diameter", "airspeed", "alpha")
    ds = xr.Dataset({k: ("sample", np.array(v)) for k, v in zip(names, arrays, strict=True)})
    n = ds.sizes["sample"]
    ds = ds.assign_coords(sample=np.arange(n))
    for k, v in extra.items():
        ds[k] = ("sample", np.broadcast_to(np.asarray(v), (n,)).copy())
    return ds


def random_paper_samples(n: int, seed: int, levels: tuple[str, ...] = ("none",)) -> xr.Dataset:
    """Draw n random releases of the paper's stores over the envelope, levels from ``levels``."""
    rng = np.random.default_rng(seed)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    return make_samples(
        mld[:, 0],
        mld[:, 1],
        mld[:, 2],
        rng.uniform(50, 80, n),
        rng.uniform(0, 90, n),
        turbulence=rng.choice(levels, n),
        store=names.astype(str),
    )


def envelope_grid(store: str, nv: int = 31, na: int = 91) -> xr.Dataset:
    m, L, D = PAPER_STORES[store]
    V, A = np.meshgrid(np.linspace(50, 80, nv), np.linspace(0, 90, na), indexing="ij")
    return make_samples(m, L, D, V.ravel(), A.ravel())


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def warm_kernels() -> float:
    """Compile (or load from numba's cache) every kernel path once; returns the seconds.

    A test that times a subprocess running the kernels asks for this first: a cold compile
    (~80 s, more on a busy machine) then happens here, outside any timeout. Subprocesses of
    this checkout's stochsep (the CLI, Snakemake jobs, Slurm jobs on this machine) share its
    numba cache (``stochsep.core.CACHE_DIR``). The calls are the pipeline's compile step:
    :func:`stochsep.engine.warm` on every kernel path.
    """
    from stochsep.engine import warm

    t0 = time.monotonic()
    warm()
    return time.monotonic() - t0


#: gravity (m/s^2), the default wing area (m^2) and density (kg/m^3), the default config
G0 = 9.80665
S_W = 162.1
RHO = 1.189
CONFIG = Path(__file__).resolve().parents[1] / "config" / "config.yaml"


def store_row(airspeed, **keys) -> xr.Dataset:
    """Store II at alpha 40 deg, one sample per airspeed (m/s), with per-row keys as given."""
    n = np.size(airspeed)
    ds = xr.Dataset(
        {
            "mass": ("sample", np.full(n, 41.5)),
            "length": ("sample", np.full(n, 1.17)),
            "diameter": ("sample", np.full(n, 0.30)),
            "airspeed": ("sample", np.atleast_1d(np.asarray(airspeed, float))),
            "alpha": ("sample", np.full(n, 40.0)),
        },
        coords={"sample": np.arange(n)},
    )
    for k, v in keys.items():
        ds[k] = ("sample", np.broadcast_to(np.asarray(v, float), (n,)).copy())
    return ds


def aircraft_config(**aircraft):
    """The default config at the default study's density, with the aircraft keys given."""
    base = {"atmosphere": {"density": RHO}}
    if aircraft:
        base["aircraft"] = aircraft
    return stochsep.load_config(base)
