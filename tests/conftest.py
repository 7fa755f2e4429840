"""Shared fixtures and helpers."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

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
    """n random releases of the paper's stores over the envelope, levels drawn from ``levels``."""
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
