"""The temperature scan (stochsep.temperature) and its summary section.

Truths: the engine at a fixed density (the scan at the offset whose ISA density equals it must
give the same grid of impacts), numpy's polynomial fit for the slope, and made-up scans for
the report's sentences.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize
import xarray as xr

import stochsep
from stochsep.atmosphere import isa_density
from stochsep.calibration import envelope_grid_samples, impact_probability
from stochsep.errors import ConfigError
from stochsep.quadrature import trapezoid_weights
from stochsep.reports import temperature_section
from stochsep.temperature import temperature_offsets, temperature_scan

SMALL = {"envelope": {"grid": {"airspeed": 13, "alpha": 31}}}


@pytest.fixture(scope="module")
def paper_offset() -> float:
    """The ISA offset (K) at sea level whose density is the paper's 1.189 kg/m^3."""
    return float(scipy.optimize.brentq(lambda t: isa_density(0.0, t) - 1.189, -50, 50, xtol=1e-13))


def test_the_scan_at_the_papers_density_is_the_study_at_that_density(paper_offset):
    lo = paper_offset - 10.0
    cfg = stochsep.load_config(
        {**SMALL, "temperature": {"isa_offset": [lo, lo + 20.0], "step": 10.0}}
    )
    ds = temperature_scan(cfg, threads=2)
    assert ds["air_density"].values[1] == pytest.approx(1.189, rel=1e-12)
    w = trapezoid_weights(13, 31).ravel()
    for st in ("I", "II", "III"):
        ref = impact_probability(cfg, envelope_grid_samples(cfg, st, "none", 13, 31), 2, w)
        assert ds["impact_probability"].sel(store=st).values[1] == pytest.approx(ref, abs=1e-12)


def test_slope_is_the_least_squares_fit_and_warmer_air_is_thinner():
    cfg = stochsep.load_config(
        {**SMALL, "temperature": {"isa_offset": [-30.0, 30.0], "step": 15.0}}
    )
    ds = temperature_scan(cfg, threads=2)
    rho = ds["air_density"].values
    assert np.all(np.diff(rho) < 0)
    dT = ds["isa_offset"].values
    for st in ds["store"].values:
        p = 100.0 * ds["impact_probability"].sel(store=st).values
        slope = np.polyfit(dT, p, 1)[0]
        assert float(ds["change_per_10K"].sel(store=st)) == pytest.approx(10 * slope, rel=1e-9)
    assert ds["change_per_10K"].attrs["units"] == "percent"


@pytest.mark.parametrize(
    ("section", "match"),
    [
        ({"isa_offset": [10.0, -10.0]}, "the first below the last"),
        ({"step": 40.0}, "gives 2 offsets"),
    ],
)
def test_bad_offsets_are_refused_naming_the_key(section, match):
    with pytest.raises(ConfigError, match=f"temperature.isa_offset.*{match}"):
        temperature_offsets(stochsep.load_config({"temperature": section}))


def _scan(p: np.ndarray, err: float) -> xr.Dataset:
    dT = np.array([-10.0, 0.0, 10.0])
    slope = np.array([10.0 * np.polyfit(dT, 100 * row, 1)[0] for row in p])
    return xr.Dataset(
        {
            "impact_probability": (("store", "isa_offset"), p),
            "air_density": ("isa_offset", isa_density(np.zeros(3), dT)),
            "change_per_10K": ("store", slope),
            "change_per_10K_se": ("store", np.zeros(2)),
            "max_discretisation_points": ("store", np.full(2, err)),
            "significant": ("store", (np.abs(slope) > 2 * err).astype(np.int8)),
        },
        coords={"store": ["I", "II"], "isa_offset": dT},
        attrs={
            "altitude_m": 0.0,
            "grid": "3 x 3",
            "aircraft_mass_kg": 45000.0,
            "significance_factor": 2.0,
        },
    )


def test_the_summary_says_whether_temperature_alters_the_results():
    big = "\n".join(
        temperature_section(_scan(np.array([[0.21, 0.20, 0.19], [0.30, 0.3005, 0.301]]), 0.1))
    )
    assert "temperature **does** alter the results significantly" in big
    assert "-1.00 (I), +0.05 (II) points" in big and "for store I." in big
    small = "\n".join(temperature_section(_scan(np.array([[0.2010, 0.2005, 0.2000]] * 2), 0.1)))
    assert "temperature does **not** alter the results significantly" in small
    assert "no store's change exceeds 2 times that error" in small
