"""Air density: the paper's constant value or the ISA troposphere with a temperature offset.

The paper (§4) assumes a constant density of 1.189 kg/m³, "standard sea level, I.S.A. + 15 °C"
(its "1,189 kg/m³" uses a decimal comma). That number is not exactly ISA + 15 K at sea level
(p0 / (R · 303.15 K) = 1.1644 kg/m³); it is the ISA density at about 310 m (1000 ft), or sea-level
pressure at ISA + 8.7 K. stochsep keeps 1.189 as the default (theory §5.1) and offers the ISA for
users who specify an altitude and a temperature offset instead.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from numbers import Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from stochsep.errors import ConfigError, InputError

__all__ = [
    "ALTITUDE_RANGE",
    "G0",
    "ISA_OFFSET_RANGE",
    "LAPSE_RATE",
    "P0",
    "RHO_DEFAULT",
    "R_AIR",
    "T0",
    "air_density",
    "isa_density",
]

RHO_DEFAULT: float = 1.189
"""The paper's air density (kg/m³), used when the config gives neither density nor altitude."""

G0: float = 9.80665
"""Standard gravitational acceleration (m/s²)."""

T0: float = 288.15
"""ISA sea-level temperature (K)."""

P0: float = 101325.0
"""ISA sea-level pressure (Pa)."""

LAPSE_RATE: float = 0.0065
"""ISA tropospheric temperature lapse rate (K/m)."""

R_AIR: float = 287.05287
"""Specific gas constant of dry air used by the ISA (J/(kg K))."""

ALTITUDE_RANGE: tuple[float, float] = (-500.0, 11000.0)
"""Pressure altitudes (m) covered by :func:`isa_density` (the ISA troposphere)."""

ISA_OFFSET_RANGE: tuple[float, float] = (-100.0, 100.0)
"""Accepted ISA temperature offsets (K); wider values are almost surely a unit mistake."""

_PRESSURE_EXPONENT = G0 / (R_AIR * LAPSE_RATE)


def _first_bad_index(bad: NDArray[np.bool_]) -> str:
    """Describe the first True entry of ``bad`` ("" for a scalar)."""
    if bad.ndim == 0:
        return ""
    return f" at index {tuple(int(i) for i in np.argwhere(bad)[0])}"


def isa_density(altitude: ArrayLike, isa_offset: ArrayLike = 0.0) -> float | NDArray[np.float64]:
    """Air density of the ISA troposphere with a temperature offset.

    The pressure is the standard atmosphere's at the pressure altitude ``altitude``; the
    temperature is the standard temperature there plus ``isa_offset``
    (``T = T0 − L h + ΔT``), and ``ρ = p / (R T)`` with
    ``p = p0 (1 − L h / T0)^(g0 / (R L))``.

    Parameters
    ----------
    altitude : float or array_like
        Pressure (geopotential) altitude h (m), within ``[-500, 11000]``.
    isa_offset : float or array_like, optional
        Temperature offset ΔT from the standard atmosphere (K), within ``[-100, 100]``;
        broadcast against ``altitude``. Default 0.

    Returns
    -------
    float or ndarray
        Density ρ (kg/m³); a float for scalar inputs, else an array of the broadcast shape.

    Raises
    ------
    InputError
        If an altitude or offset is not finite or outside its range (the message names
        ``altitude`` or ``isa_offset``, the value and the first bad index).
    """
    h = np.asarray(altitude, dtype=float)
    dt = np.asarray(isa_offset, dtype=float)
    lo, hi = ALTITUDE_RANGE
    bad = ~np.isfinite(h) | (h < lo) | (h > hi)
    if np.any(bad):
        where = _first_bad_index(bad)
        value = float(h[bad].flat[0])
        raise InputError(
            f"altitude{where} is {value!r} m; the ISA troposphere model covers [{lo:g}, {hi:g}] m"
        )
    lo, hi = ISA_OFFSET_RANGE
    bad = ~np.isfinite(dt) | (dt < lo) | (dt > hi)
    if np.any(bad):
        where = _first_bad_index(bad)
        value = float(dt[bad].flat[0])
        raise InputError(
            f"isa_offset{where} is {value!r} K; allowed is a finite offset in "
            f"[{lo:g}, {hi:g}] K from the standard temperature"
        )
    t_std = T0 - LAPSE_RATE * h
    pressure = P0 * (t_std / T0) ** _PRESSURE_EXPONENT
    rho = pressure / (R_AIR * (t_std + dt))
    if rho.ndim == 0:
        return float(rho)
    return rho


def _config_number(section: Mapping[str, Any], key: str) -> float | None:
    """Read an optional real number ``atmosphere.<key>``; ``None`` if absent or null."""
    value = section.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ConfigError(
            f"atmosphere.{key} is {value!r} ({type(value).__name__}); a real number is required"
        )
    value = float(value)
    if not math.isfinite(value):
        raise ConfigError(f"atmosphere.{key} is {value!r}; a finite number is required")
    return value


def air_density(atmosphere: Mapping[str, Any]) -> float:
    """Air density (kg/m³) from the ``atmosphere`` config section.

    Precedence: an explicit ``density`` wins; otherwise, if ``altitude`` or ``isa_offset``
    is given, the ISA (:func:`isa_density`) at ``altitude`` (default 0 m) with ``isa_offset``
    (default 0 K); otherwise the paper's :data:`RHO_DEFAULT` = 1.189 kg/m³.

    Parameters
    ----------
    atmosphere : Mapping
        Config section with optional keys ``density`` (kg/m³), ``altitude`` (m, pressure
        altitude) and ``isa_offset`` (K). A key set to ``None`` counts as absent.

    Returns
    -------
    float
        Air density ρ (kg/m³).

    Raises
    ------
    ConfigError
        If ``atmosphere`` is not a mapping, a value is not a finite real number,
        ``density`` ≤ 0, or ``altitude``/``isa_offset`` is outside the ISA model's range.
        The message names the dotted key (e.g. ``atmosphere.density``).
    """
    if not isinstance(atmosphere, Mapping):
        raise ConfigError(
            f"atmosphere is {atmosphere!r} ({type(atmosphere).__name__}); a mapping with "
            "optional keys density, altitude, isa_offset is required"
        )
    density = _config_number(atmosphere, "density")
    if density is not None:
        if density <= 0.0:
            raise ConfigError(f"atmosphere.density is {density!r} kg/m³; it must be > 0")
        return density
    altitude = _config_number(atmosphere, "altitude")
    isa_offset = _config_number(atmosphere, "isa_offset")
    if altitude is None and isa_offset is None:
        return RHO_DEFAULT
    altitude = 0.0 if altitude is None else altitude
    isa_offset = 0.0 if isa_offset is None else isa_offset
    lo, hi = ALTITUDE_RANGE
    if not lo <= altitude <= hi:
        raise ConfigError(
            f"atmosphere.altitude is {altitude!r} m; the ISA troposphere model covers "
            f"[{lo:g}, {hi:g}] m"
        )
    lo, hi = ISA_OFFSET_RANGE
    if not lo <= isa_offset <= hi:
        raise ConfigError(
            f"atmosphere.isa_offset is {isa_offset!r} K; allowed is [{lo:g}, {hi:g}] K"
        )
    return float(isa_density(altitude, isa_offset))
