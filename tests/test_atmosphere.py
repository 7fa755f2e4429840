"""Tests of stochsep.atmosphere against published ISA values and closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from stochsep.atmosphere import G0, RHO_DEFAULT, air_density, isa_density
from stochsep.errors import ConfigError, InputError


@pytest.mark.parametrize(
    ("altitude", "published"),
    [(0.0, 1.225), (1000.0, 1.1117), (5000.0, 0.7361)],
)
def test_isa_density_matches_published_table(altitude: float, published: float) -> None:
    """ISA densities (ICAO/US 1976 tables) agree to 4 significant figures.

    A relative tolerance of 5e-4 is half a unit in the 4th significant figure. (The
    formula gives 1.11164 at 1000 m geopotential; tables by geometric altitude print 1.1117.)
    """
    rho = isa_density(altitude)
    assert isinstance(rho, float)
    assert rho == pytest.approx(published, rel=5e-4)


def test_isa_plus_15_at_sea_level_closed_form() -> None:
    """ISA + 15 K at sea level: ρ = p0 / (R · 303.15 K) = 1.1644 kg/m³.

    The paper's 1.189 kg/m³ ("standard sea level, ISA + 15 °C") is not this value: 1.189 is
    the plain ISA density near 310 m (1000 ft gives 1.1896), sea-level pressure at about
    ISA + 8.7 K, or ISA + 15 K at about −216 m. Not asserted; theory §5.1 keeps 1.189 as is.
    """
    expected = 101325.0 / (287.05287 * 303.15)
    assert isa_density(0.0, 15.0) == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(1.164, abs=5e-4)


def test_isa_offset_keeps_pressure() -> None:
    """At fixed pressure altitude, ρ·T is the same for every offset (p = ρ R T)."""
    h = 2500.0
    t_std = 288.15 - 0.0065 * h
    rho = np.asarray(isa_density(h, np.array([-20.0, 0.0, 10.0, 30.0])))
    pt = rho * (t_std + np.array([-20.0, 0.0, 10.0, 30.0]))
    np.testing.assert_allclose(pt, pt[1], rtol=1e-14)


def test_isa_vectorised_and_hydrostatic() -> None:
    """Arrays broadcast; dp/dh = −ρ g0 (checked by central differences on p = ρ R T)."""
    h = np.linspace(0.0, 10000.0, 11)
    rho = isa_density(h)
    assert isinstance(rho, np.ndarray) and rho.shape == (11,)
    assert np.all(np.diff(rho) < 0)
    dh = 0.5
    p = lambda z: isa_density(z) * 287.05287 * (288.15 - 0.0065 * z)  # noqa: E731
    dpdh = (p(h[1:-1] + dh) - p(h[1:-1] - dh)) / (2 * dh)
    np.testing.assert_allclose(dpdh, -rho[1:-1] * G0, rtol=1e-6)


@pytest.mark.parametrize("bad", [-501.0, 11000.5, np.nan])
def test_isa_altitude_out_of_range(bad: float) -> None:
    with pytest.raises(InputError, match="altitude"):
        isa_density(bad)


def test_isa_altitude_array_names_index() -> None:
    with pytest.raises(InputError, match=r"altitude at index \(2,\) is 12000"):
        isa_density([0.0, 100.0, 12000.0])


def test_isa_offset_out_of_range() -> None:
    with pytest.raises(InputError, match="isa_offset"):
        isa_density(0.0, 288.15)


def test_air_density_precedence() -> None:
    assert air_density({"density": 1.0, "altitude": 5000.0, "isa_offset": 15.0}) == 1.0
    assert air_density({"altitude": 1000.0, "isa_offset": 0.0}) == isa_density(1000.0)
    assert air_density({"density": None, "isa_offset": 15.0}) == isa_density(0.0, 15.0)
    assert air_density({}) == RHO_DEFAULT == 1.189


@pytest.mark.parametrize("bad", [0.0, -1.2, "1.2", True, float("inf")])
def test_air_density_rejects_bad_density(bad: object) -> None:
    with pytest.raises(ConfigError, match=r"atmosphere\.density"):
        air_density({"density": bad})


def test_air_density_rejects_bad_altitude() -> None:
    with pytest.raises(ConfigError, match=r"atmosphere\.altitude is 20000"):
        air_density({"altitude": 20000.0})
    with pytest.raises(ConfigError, match=r"atmosphere\.isa_offset"):
        air_density({"altitude": 0.0, "isa_offset": 500.0})
    with pytest.raises(ConfigError, match="atmosphere"):
        air_density([1.2])  # type: ignore[arg-type]
