"""Every NetCDF output the library builds is CF-1.10 clean (no error-level check fails).

The outputs are built without Snakemake, on the tiny study, and written with
``stochsep.io.write_netcdf``. ``tests/cf_check.assert_cf_clean`` is reusable for the pipeline's
files. Warnings (e.g. the recommended T, Z, Y, X dimension order, or missing ``title`` and
``history`` on files written without provenance) do not fail these tests.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import stochsep
from stochsep.calibration import calibrate
from stochsep.fields import impact_field, provenance
from stochsep.io import open_dataset, write_netcdf
from stochsep.sampling import envelope_design
from stochsep.sensitivity import pce_design, pce_fit, sobol_analyze, sobol_design
from tests.cf_check import assert_cf_clean, cf_errors, cf_report

pytest.importorskip("compliance_checker")

TINY = Path(__file__).parent / "data" / "tiny_config.yaml"
PARAMS = {
    q: {"distribution": "uniform", "lower": lo, "upper": hi}
    for q, lo, hi in (("mass", 30.0, 40.0), ("length", 0.8, 1.0), ("diameter", 0.27, 0.33))
}


@pytest.fixture(scope="module")
def cfg():
    return stochsep.load_config(TINY)


@pytest.fixture(scope="module")
def samples(cfg):
    return envelope_design(cfg, stores=["I", "II"])


@pytest.fixture(scope="module")
def evaluations(samples, cfg):
    return stochsep.evaluate(samples, cfg)  # first call in a fresh checkout compiles the kernel


def _toy_outputs(design: xr.Dataset) -> xr.Dataset:
    m, L, D = (design[q].values for q in ("mass", "length", "diameter"))
    return xr.Dataset(
        {"impact_probability": ("sample", L * D / m), "mean_clearance": ("sample", 1.0 - L)},
        coords={"sample": design["sample"].values},
    )


def _write(ds: xr.Dataset, tmp_path: Path, name: str) -> Path:
    return write_netcdf(ds, tmp_path / f"{name}.nc")


def test_samples_are_cf_clean(samples, tmp_path):
    assert_cf_clean(_write(samples, tmp_path, "samples"))


def test_evaluations_are_cf_clean(evaluations, tmp_path):
    assert_cf_clean(_write(evaluations, tmp_path, "evaluations"))


def test_impact_field_is_cf_clean_and_round_trips(evaluations, cfg, tmp_path):
    field = impact_field(evaluations, cfg)
    path = _write(field, tmp_path, "field")
    assert_cf_clean(path)
    # nothing but warnings is left (e.g. the recommended T, Z, Y, X order)
    assert cf_report(path)["error"] == []
    back = open_dataset(path)
    # xarray leaves units off boundary variables (CF §7.1: they inherit their coordinate's)
    expected = field.copy()
    for b in ("airspeed_bnds", "alpha_bnds"):
        expected[b].attrs.pop("units")
    xr.testing.assert_identical(back, expected)
    assert list(back["store"].values) == ["I", "II"]


def test_calibration_is_cf_clean(cfg, tmp_path):
    ds = calibrate(cfg)
    ds.attrs.update(provenance(cfg, "calibration"))
    assert_cf_clean(_write(ds, tmp_path, "calibration"))


def test_sobol_indices_are_cf_clean(tmp_path):
    design = sobol_design(PARAMS, n_base=16, seed=1)
    ds = sobol_analyze(design, _toy_outputs(design), seed=2, n_resamples=20)
    stacked = xr.concat(
        [ds.expand_dims(design=["relative-I"]), ds.expand_dims(design=["population"])],
        dim="design",
    )
    assert_cf_clean(_write(stacked, tmp_path, "sobol"))
    back = open_dataset(tmp_path / "sobol.nc")
    assert back["design"].attrs.pop("long_name") == "design name"  # the generic one added
    xr.testing.assert_identical(back, stacked)


def test_pce_indices_are_cf_clean(tmp_path):
    design = pce_design(PARAMS, n_samples=40, seed=3)
    ds = pce_fit(design, _toy_outputs(design), PARAMS, order=2)
    assert_cf_clean(_write(ds, tmp_path, "pce"))


@pytest.mark.parametrize("kind", ["sobol", "pce"])
def test_sensitivity_designs_are_cf_clean(kind, tmp_path):
    if kind == "sobol":
        design = sobol_design(PARAMS, n_base=16, seed=1)
    else:
        design = pce_design(PARAMS, n_samples=40, seed=3)
    assert_cf_clean(_write(design, tmp_path, f"{kind}_design"))


def test_the_checker_catches_what_write_netcdf_repairs(tmp_path):
    """Written by plain xarray, the same field has the errors write_netcdf removes."""
    field = xr.Dataset(
        {"p": (("store", "airspeed"), np.zeros((2, 3)), {"units": "1", "long_name": "p"})},
        coords={
            "store": ("store", ["I", "II"], {"long_name": "store name"}),
            "airspeed": ("airspeed", [55.0, 65.0, 75.0], {"units": "m s-1", "long_name": "V"}),
            "iteration": ("iteration", np.arange(2)),
        },
        attrs={"Conventions": "CF-1.10", "title": "t", "history": "h"},
    )
    plain = tmp_path / "plain.nc"
    field.to_netcdf(plain, engine="netcdf4")
    errors = "\n".join(cf_errors(plain))
    assert "'airspeed' must not have the _FillValue attribute" in errors
    assert "highly recommended for variable iteration" in errors
    assert "strict_monotonicity" in errors  # the string coordinate variable 'store'
    path = _write(field, tmp_path, "repaired")
    assert_cf_clean(path)
    assert open_dataset(path)["iteration"].attrs["long_name"] == "iteration index"
