"""The trajectory engine's public layer: samples + config -> arrays -> kernel -> Dataset.

Conversions (degrees to radians, config to SI arrays, trim, tail geometry) happen once here;
:mod:`stochsep.core` does the arithmetic.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from enum import IntEnum
from pathlib import Path
from typing import Any

import numba
import numpy as np
import xarray as xr

from stochsep import aero as aero_mod
from stochsep import flowfield, plunge
from stochsep.atmosphere import G0, air_density, isa_density
from stochsep.config import load_config
from stochsep.core import drivers, layout, reference
from stochsep.core.flow import flow_uw
from stochsep.core.rng import seed_words
from stochsep.errors import ConfigError, InputError
from stochsep.trim import aircraft_cl, level_flight
from stochsep.turbulence import LEVELS, dryden_parameters, gust_parameters

__all__ = [
    "OUTPUT_ATTRS",
    "ROW_KEYS",
    "ROW_RANGES",
    "SAMPLE_ATTRS",
    "TRIM_ATTRS",
    "AeroMode",
    "aero_mode",
    "aircraft_pitch",
    "evaluate",
    "gust_points",
    "innovations",
    "spheroid_added_mass",
    "stream_key",
    "tail_segment",
    "trajectory",
    "warm",
]

REQUIRED = ("mass", "length", "diameter", "airspeed", "alpha")

#: Numeric config keys that a samples variable of that dotted name sets per trajectory
#: (``aircraft.mass``, ``atmosphere.isa_offset``, ...): no recompilation, no loop per row.
ROW_KEYS = (
    "aircraft.mass",
    "aircraft.wing_area",
    "aircraft.cl0",
    "aircraft.cl_alpha",
    "aircraft.cl_max",
    "aircraft.stall_margin",
    "aircraft.tail.height",
    "aircraft.tail.thickness",
    "aircraft.tail.leading_edge.0",
    "aircraft.tail.leading_edge.1",
    "aircraft.tail.trailing_edge.0",
    "aircraft.tail.trailing_edge.1",
    "atmosphere.density",
    "atmosphere.altitude",
    "atmosphere.isa_offset",
    "release.offset.0",
    "release.offset.1",
    "release.velocity.0",
    "release.velocity.1",
    "aero.k",
    "aero.cd0",
    "aero.delta_cd0",
    "aero.moment.munk_factor",
    "aero.moment.cg_offset",
    "release.pitch_rate",
)
#: the ROW_KEYS of the pitching model (aero.hold: free only)
FREE_ROW_KEYS = ("aero.moment.munk_factor", "aero.moment.cg_offset", "release.pitch_rate")
#: The ROW_KEYS with an allowed range (closed) and its units
ROW_RANGES: dict[str, tuple[float, float, str]] = {
    "aircraft.mass": (1e-9, math.inf, "kg"),
    "aircraft.wing_area": (1e-9, math.inf, "m^2"),
    "aircraft.cl_alpha": (1e-9, math.inf, "1/rad"),
    "aircraft.cl_max": (1e-9, math.inf, "1"),
    "aircraft.stall_margin": (1.0, math.inf, "1"),
    "aircraft.tail.thickness": (0.0, math.inf, "m"),
    "atmosphere.density": (1e-9, math.inf, "kg/m^3"),
    "atmosphere.altitude": (-500.0, 11000.0, "m"),
    "atmosphere.isa_offset": (-100.0, 100.0, "K"),
    "aero.k": (0.0, math.inf, "1"),
    "aero.cd0": (0.0, math.inf, "1"),
    "aero.moment.munk_factor": (0.0, 1.0, "1"),
    "aero.moment.cg_offset": (-10.0, 10.0, "m"),
    "release.pitch_rate": (-1000.0, 1000.0, "degree/s"),
}

#: dims and components of the gust innovations of a steered run (:func:`innovations`)
INNOVATION_DIMS = ("sample", "gust_point", "component")
INNOVATION_COMPONENTS = ("z_u", "z_w1", "z_w2")
#: the components with the aircraft's plunge (aircraft.gust_response: plunge): z_a, the
#: deviate of the aircraft's stationary start, is read at gust point 0 only (0 elsewhere)
INNOVATION_COMPONENTS_PLUNGE = (*INNOVATION_COMPONENTS, "z_a")

SAMPLE_ATTRS: dict[str, dict[str, str]] = {
    "mass": {"units": "kg", "long_name": "store mass"},
    "length": {"units": "m", "long_name": "store length"},
    "diameter": {"units": "m", "long_name": "store diameter"},
    "airspeed": {"units": "m s-1", "long_name": "aircraft true airspeed at release"},
    "alpha": {"units": "degree", "long_name": "store angle of attack (alpha_B)"},
    "turbulence": {"long_name": "turbulence level (none, weak, moderate, strong)"},
    "store": {"long_name": "store name"},
}

OUTPUT_ATTRS: dict[str, dict[str, str]] = {
    "impact": {"units": "1", "long_name": "store strikes the horizontal tail (min_clearance <= 0)"},
    "min_clearance": {
        "units": "m",
        "long_name": "smallest clearance between store bounding circle and tail (negative inside)",
    },
    "t_closest": {"units": "s", "long_name": "time of closest approach after release"},
    "x_closest": {
        "units": "m",
        "long_name": "store x at closest approach, aircraft axes from door",
    },
    "z_closest": {
        "units": "m",
        "long_name": "store z at closest approach, aircraft axes from door",
    },
    "t_end": {"units": "s", "long_name": "time at which the trajectory ended"},
}
#: the aircraft's level-flight trim of each trajectory (theory §2.2, §2.3)
TRIM_ATTRS: dict[str, dict[str, str]] = {
    "trim_cl": {
        "units": "1",
        "long_name": "aircraft trim lift coefficient of level flight, m_A g / (q S_W)",
    },
    "flyable": {
        "units": "1",
        "long_name": "1 where the trim lift coefficient is at most "
        "aircraft.cl_max / aircraft.stall_margin**2 (the aircraft can fly there)",
    },
    "aircraft_pitch": {
        "units": "degree",
        "long_name": "aircraft pitch attitude alpha_A at release (level-flight trim)",
    },
}
#: the attitude at the closest approach, an output of ``aero.hold: free`` only
THETA_ATTRS = {
    "units": "degree",
    "long_name": "store attitude (axis above the horizon) at closest approach",
}

#: the outputs of the aircraft's plunge (aircraft.gust_response: plunge), by kernel output row
PLUNGE_OUTPUTS = {
    "aircraft_vz0": (
        layout.O_VZA0,
        {"units": "m s-1", "long_name": "aircraft vertical velocity at release (plunge rate)"},
    ),
    "aircraft_dz_closest": (
        layout.O_DZA,
        {"units": "m", "long_name": "aircraft plunge (door height change) at closest approach"},
    ),
}


def _study_key(name: str) -> int:
    return zlib.crc32(name.encode()) & 0xFFFFFFFF


def stream_key(study: str, store: str | None, level: str, sample: int) -> tuple[int, int, int, int]:
    """Spawn key of one trajectory's random stream.

    The stream is ``numpy.random.SeedSequence(seed, spawn_key=stream_key(...))``: CRC-32 of
    the study name, CRC-32 of the store name (0 without one), the turbulence level's index in
    ``('none', 'weak', 'moderate', 'strong')`` and the global sample index.
    """
    return (
        _study_key(study),
        0 if store is None else _study_key(str(store)),
        LEVELS.index(level),
        int(sample),
    )


def aircraft_pitch(airspeed: np.ndarray, cfg: Mapping[str, Any], rho: float) -> np.ndarray:
    """Aircraft pitch attitude alpha_A (rad) in level flight, theory §2.2.

    Parameters
    ----------
    airspeed : ndarray, shape (n,)
        True airspeed V (m/s).
    cfg : Mapping
        Loaded configuration (uses the ``aircraft`` section).
    rho : float
        Air density (kg/m^3).

    Returns
    -------
    ndarray, shape (n,)
        ``(m_A g / (0.5 rho V^2 S_W) - C_L0) / C_Lalpha``, or the fixed
        ``aircraft.pitch_attitude`` when given (:func:`stochsep.trim.level_flight`).
    """
    return level_flight(np.asarray(airspeed, dtype=float), cfg, rho).pitch


def _rotated(c: np.ndarray, s: np.ndarray, xa: float, za: float) -> tuple[np.ndarray, np.ndarray]:
    """Earth-axes components of the aircraft-axes point (xa, za) for pitch cos c, sin s."""
    return c * xa - s * za, s * xa + c * za


def tail_segment(pitch: np.ndarray, cfg: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """Tail chord end points in door-relative earth axes, rotated by the pitch attitude.

    Returns
    -------
    le, te : ndarray, shape (n, 2)
        Leading and trailing edge ``Rot(alpha_A) p_A`` (m).
    """
    c = np.cos(pitch)
    s = np.sin(pitch)
    out = []
    for key in ("leading_edge", "trailing_edge"):
        xa, za = cfg["aircraft"]["tail"][key]
        out.append(np.stack(_rotated(c, s, xa, za), axis=-1))
    return out[0], out[1]


def _check_finite(name: str, arr: np.ndarray) -> None:
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"samples variable '{name}': non-finite value {float(arr[i])!r} at sample index {i}"
        )


def _check(name: str, arr: np.ndarray, bad: np.ndarray, allowed: str) -> None:
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"samples variable '{name}': value {float(arr[i])!r} at sample index {i} is outside {allowed}"
        )


def _as_samples(samples: xr.Dataset | str | Path) -> xr.Dataset:
    if isinstance(samples, (str, Path)):
        from stochsep.io import open_dataset

        return open_dataset(samples, what="samples")
    if not isinstance(samples, xr.Dataset):
        raise InputError(
            f"samples: expected an xarray.Dataset or a NetCDF path, got {type(samples).__name__}"
        )
    return samples


def _validated_inputs(ds: xr.Dataset) -> dict[str, np.ndarray]:
    if "sample" not in ds.dims:
        raise InputError("samples: no dimension 'sample'")
    vals: dict[str, np.ndarray] = {}
    for name in REQUIRED:
        if name not in ds:
            raise InputError(
                f"samples variable '{name}': missing (required: {', '.join(REQUIRED)})"
            )
        if ds[name].dims != ("sample",):
            raise InputError(
                f"samples variable '{name}': dims {ds[name].dims}, expected ('sample',)"
            )
        raw = np.asarray(ds[name].values)
        if raw.dtype.kind not in "iufO":  # bool, complex, strings, dates are not real numbers
            raise InputError(
                f"samples variable '{name}': dtype {raw.dtype} is not numeric; expected real numbers"
            )
        try:
            arr = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"samples variable '{name}': not numeric") from None
        _check_finite(name, arr)
        vals[name] = arr
    for name in ("mass", "length", "diameter", "airspeed"):
        _check(name, vals[name], vals[name] <= 0, "(0, inf)")
    _check("alpha", vals["alpha"], np.abs(vals["alpha"]) > 90, "[-90, 90] degree")
    return vals


def _level_codes(ds: xr.Dataset, cfg: Mapping[str, Any], n: int) -> np.ndarray:
    """Each sample's turbulence level as its index in ``LEVELS`` (int64, shape (n,))."""
    if "turbulence" not in ds:
        return np.full(n, LEVELS.index(cfg["turbulence"]["level"]), dtype=np.int64)
    # one vectorised comparison per level (a sort-based np.unique of 10⁶ strings took 0.3 s)
    names = np.asarray(ds["turbulence"].values).ravel()
    if names.dtype.kind != "U":
        names = names.astype(str)
    if names.size and str(names[0]) in LEVELS and bool(np.all(names == names[0])):
        # one level for every sample (a study runs level by level): one comparison
        return np.full(names.shape, LEVELS.index(str(names[0])), dtype=np.int64)
    codes = np.full(names.shape, -1, dtype=np.int64)
    for code, lv in enumerate(LEVELS):
        codes[names == lv] = code
    bad = np.flatnonzero(codes < 0)
    if bad.size:
        i = int(bad[0])
        raise InputError(
            f"samples variable 'turbulence': {str(names[i])!r} at sample index {i} is not one of "
            + ", ".join(LEVELS)
        )
    return codes


def _coefficients(
    alpha: np.ndarray, aero: Mapping[str, Any], table: Any
) -> tuple[np.ndarray, np.ndarray]:
    """Constant C_L, C_D of the ``cfd-paper`` and ``tabulated`` models.

    Hoerner's are computed by :func:`stochsep.core.drivers.fill_params`.
    """
    if aero["model"] == "cfd-paper":
        cl, cd = aero_mod.cfd_paper_coefficients(alpha)
    else:
        cl, cd = table.coefficients(alpha)
    return np.broadcast_to(cl, alpha.shape).astype(float), np.broadcast_to(cd, alpha.shape).astype(
        float
    )


def _gust_spacing(cfg: Mapping[str, Any]) -> float:
    return float(cfg["turbulence"]["spacing"])


#: the gust grid must resolve the shortest Dryden scale the kernel uses (L_u, L_w) this finely
SPACING_PER_SCALE = 15.0


def _check_gust_spacing(turb: Mapping[str, Any], level: str, spacing: float) -> None:
    """ConfigError when the gust grid is coarser than min(L_u, L_w) / SPACING_PER_SCALE.

    At the default 150 m the scale is L_w = 75 m, and 5 m (its 1/15) reproduces a 1 m grid's
    strong-turbulence impact probability within its Monte Carlo error (README, Speed).
    """
    p = dryden_parameters(turb["altitude"], level, paper_literal=turb["paper_literal"])
    scale = min(p["L_u"], p["L_w"])
    limit = scale / SPACING_PER_SCALE
    if spacing > limit * (1.0 + 1e-12):
        raise ConfigError(
            f"config key 'turbulence.spacing': {spacing:g} m is too coarse for level {level!r} at "
            f"turbulence.altitude {turb['altitude']:g} m (shortest Dryden scale {scale:.3g} m); "
            f"allowed: <= {limit:.3g} m (1/{SPACING_PER_SCALE:g} of that scale)"
        )


class AeroMode(IntEnum):
    """How the kernel gets C_L, C_D: row 0 of its integer columns ``I`` (``I[0]``).

    See :mod:`stochsep.core.layout`; the codes are the kernel's, only named here.
    """

    #: constant coefficients of each trajectory, taken from ``P`` (angle of attack held, or
    #: the ``cfd-paper`` model with either hold)
    CONSTANT = 0
    #: Hoerner's model at the instantaneous angle of attack (pitch attitude held)
    HOERNER = 1
    #: the aerodynamic table at the instantaneous angle of attack (pitch attitude held)
    TABLE = 2
    #: Hoerner's model, the attitude free (pitching dynamics, theory §4.2)
    FREE_HOERNER = 3
    #: the aerodynamic table, the attitude free
    FREE_TABLE = 4


def aero_mode(aero: Mapping[str, Any]) -> AeroMode:
    """The kernel's aerodynamic mode for the config's ``aero`` section (``model``, ``hold``)."""
    if aero["hold"] == "free":
        return AeroMode.FREE_HOERNER if aero["model"] == "hoerner" else AeroMode.FREE_TABLE
    if aero["hold"] != "pitch_attitude" or aero["model"] == "cfd-paper":
        return AeroMode.CONSTANT
    return AeroMode.HOERNER if aero["model"] == "hoerner" else AeroMode.TABLE


def _sample_index(ds: xr.Dataset, n: int) -> np.ndarray:
    """The global sample indices (``sample`` coordinate, else 0..n-1), checked.

    Integer, in [0, 2**32) and each index once: an index keys its trajectory's random stream,
    so a repeated one would silently give two rows the same stream.
    """
    if "sample" not in ds.coords:
        return np.arange(n)
    index = np.asarray(ds["sample"].values)
    if not np.issubdtype(index.dtype, np.integer):
        raise InputError(
            f"samples coordinate 'sample': must be integer sample indices, got dtype {index.dtype}"
        )
    if index.size and (index.min() < 0 or index.max() >= 2**32):
        i = int(np.argmax((index < 0) | (index >= 2**32)))
        raise InputError(
            f"samples coordinate 'sample': {index[i]} at position {i} is outside [0, 2**32)"
        )
    if index.size > 1 and not bool(np.all(index[1:] > index[:-1])):  # strictly rising: unique
        order = np.argsort(index, kind="stable")
        repeat = index[order[1:]] == index[order[:-1]]
        if repeat.any():
            later = int(order[1:][repeat].min())  # the first position that repeats an index
            first = int(np.argmax(index == index[later]))
            raise InputError(
                f"samples coordinate 'sample': index {index[later]} is repeated (first at "
                f"positions {first} and {later}); each sample index keys its own random stream"
            )
    return index


def _validated_samples(ds: xr.Dataset, cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The checked per-sample inputs: variables, ``index``, level ``codes``, ``stores``."""
    v: dict[str, Any] = _validated_inputs(ds)
    n = v["mass"].size
    if n == 0:
        raise InputError(
            "samples: no rows (dimension 'sample' has length 0); expected at least one sample"
        )
    v["index"] = _sample_index(ds, n)
    v["codes"] = _level_codes(ds, cfg, n)
    v["stores"] = np.asarray(ds["store"].values).astype(str) if "store" in ds else None
    v["rows"] = _row_values(ds, cfg)
    return v


def _row_values(ds: xr.Dataset, cfg: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The samples variables that set config keys per trajectory (:data:`ROW_KEYS`), checked.

    Raises
    ------
    InputError
        A dotted variable that is not a per-trajectory key, a value that is not finite or
        outside its range, aero keys where the coefficients are computed in flight, density
        keys whose combination with the config is ambiguous; each names the variable.
    """
    rows: dict[str, np.ndarray] = {}
    if "pitch_rate" in ds.data_vars:  # the samples' own name for release.pitch_rate
        if "release.pitch_rate" in ds.data_vars:
            raise InputError(
                "samples variable 'pitch_rate': given together with 'release.pitch_rate'; give one"
            )
        ds = ds.rename({"pitch_rate": "release.pitch_rate"})
    for name in ds.data_vars:
        name = str(name)
        if "." not in name:
            continue
        if name not in ROW_KEYS:
            raise InputError(
                f"samples variable '{name}': not a config key that can vary per sample; "
                f"allowed: {', '.join(ROW_KEYS)}"
            )
        raw = np.asarray(ds[name].values)
        if ds[name].dims != ("sample",) or raw.dtype.kind not in "iuf":
            raise InputError(
                f"samples variable '{name}': expected real numbers along ('sample',), got "
                f"dims {ds[name].dims} and dtype {raw.dtype}"
            )
        arr = raw.astype(float)
        _check_finite(name, arr)
        lo, hi, units = ROW_RANGES.get(name, (-math.inf, math.inf, ""))
        _check(name, arr, (arr < lo) | (arr > hi), f"[{lo:g}, {hi:g}] {units}".strip())
        rows[name] = arr
    aero = cfg["aero"]
    free = [k for k in rows if k in FREE_ROW_KEYS]
    if free and aero["hold"] != "free":
        raise InputError(
            f"samples variable '{free[0]}': a pitching-model key, which changes nothing unless "
            f"aero.hold is 'free' (it is {aero['hold']!r})"
        )
    coef = [k for k in rows if k.startswith("aero.") and k not in FREE_ROW_KEYS]
    if coef and not (aero["model"] == "hoerner" and aero_mode(aero) == AeroMode.CONSTANT):
        bad = coef[0]
        raise InputError(
            f"samples variable '{bad}': varies per sample only with aero.model 'hoerner' and "
            "aero.hold 'angle_of_attack' (the in-flight coefficients take one value per batch)"
        )
    isa = [k for k in ("atmosphere.altitude", "atmosphere.isa_offset") if k in rows]
    if isa and "atmosphere.density" in rows:
        raise InputError(
            f"samples variable '{isa[0]}': given together with 'atmosphere.density'; give the "
            "density or the ISA altitude and offset, not both"
        )
    if isa and cfg["atmosphere"].get("density") is not None:
        raise ConfigError(
            f"samples variable '{isa[0]}': varies the ISA temperature or altitude, but config "
            f"key 'atmosphere.density' fixes the density at {cfg['atmosphere']['density']!r} "
            "kg/m^3, so it would change nothing; set atmosphere.density: null (ISA)"
        )
    return rows


def _row_density(cfg: Mapping[str, Any], rows: Mapping[str, np.ndarray]) -> Any:
    """The air density (kg/m^3): the config's, or one per trajectory from ``rows``."""
    if "atmosphere.density" in rows:
        return rows["atmosphere.density"]
    if "atmosphere.altitude" in rows or "atmosphere.isa_offset" in rows:
        atm = cfg["atmosphere"]
        alt = rows.get("atmosphere.altitude", atm.get("altitude") or 0.0)
        off = rows.get("atmosphere.isa_offset", atm.get("isa_offset") or 0.0)
        return np.asarray(isa_density(alt, off), dtype=float)
    return air_density(cfg["atmosphere"])


def _constant_coefficients(
    v: Mapping[str, np.ndarray], alpha: np.ndarray, aero: Mapping[str, Any], table: Any
) -> tuple[np.ndarray, np.ndarray, bool]:
    """The cl, cd columns :func:`stochsep.core.drivers.fill_params` takes, and its ``hoerner``.

    Zeros where the kernel computes the coefficients: in flight (modes HOERNER, TABLE), or in
    ``fill_params`` from alpha (Hoerner's model with the angle of attack held).
    """
    n = alpha.size
    mode = aero_mode(aero)
    if mode != AeroMode.CONSTANT:
        return np.zeros(n), np.zeros(n), False
    if aero["model"] == "hoerner":
        return np.zeros(1), np.zeros(1), True
    if table is not None:
        lo, hi = np.radians(table.alpha_deg[0]), np.radians(table.alpha_deg[-1])
        _check(
            "alpha",
            v["alpha"],
            (alpha < lo - 1e-12) | (alpha > hi + 1e-12),
            f"the aerodynamic table's range [{table.alpha_deg[0]:g}, {table.alpha_deg[-1]:g}] degree",
        )
    cl, cd = _coefficients(alpha, aero, table)
    return cl, cd, False


def _param_columns(
    v: Mapping[str, Any],
    cfg: Mapping[str, Any],
    rho: Any,
    alpha: np.ndarray,
    pitch: np.ndarray,
    cla: np.ndarray,
    table: Any,
) -> np.ndarray:
    """The kernel's float columns P (NP, n), one per trajectory.

    ``rho`` (kg/m^3) is a number or one per trajectory; ``v["rows"]`` the per-trajectory
    config keys (:func:`_row_values`); ``pitch`` the aircraft's attitude (rad) and ``cla`` its
    lift coefficient (1, :func:`aircraft_cl`).
    """
    aero = cfg["aero"]
    tail = cfg["aircraft"]["tail"]
    rows: Mapping[str, np.ndarray] = v["rows"]
    cl, cd, hoerner = _constant_coefficients(v, alpha, aero, table)

    def key(dotted: str, value: Any) -> Any:
        return rows.get(dotted, value)

    le_z = key("aircraft.tail.leading_edge.1", tail["leading_edge"][1])
    te_z = key("aircraft.tail.trailing_edge.1", tail["trailing_edge"][1])
    if "aircraft.tail.height" in rows:
        le_z = te_z = rows["aircraft.tail.height"]
    columns = {
        layout.C_RHO: rho,
        layout.C_HALF_T: 0.5 * key("aircraft.tail.thickness", tail["thickness"]),
        layout.C_LE_X: key("aircraft.tail.leading_edge.0", tail["leading_edge"][0]),
        layout.C_LE_Z: le_z,
        layout.C_TE_X: key("aircraft.tail.trailing_edge.0", tail["trailing_edge"][0]),
        layout.C_TE_Z: te_z,
        layout.C_X0: key("release.offset.0", cfg["release"]["offset"][0]),
        layout.C_Z0: key("release.offset.1", cfg["release"]["offset"][1]),
        layout.C_VX0: key("release.velocity.0", cfg["release"]["velocity"][0]),
        layout.C_VZ0: key("release.velocity.1", cfg["release"]["velocity"][1]),
        layout.C_HK: key("aero.k", aero["k"]),
        layout.C_HCD0: key("aero.cd0", aero["cd0"]) + key("aero.delta_cd0", aero["delta_cd0"]),
    }
    assert sorted(columns) == list(range(layout.NC))  # (every row of layout.C_* once)
    # (NC, 1) for one value each, (NC, n) when a key varies per trajectory
    m = alpha.size if any(np.ndim(c) for c in columns.values()) else 1
    consts = np.empty((layout.NC, m))
    for j, c in columns.items():
        consts[j] = c
    if m > 1:
        _check_tail_rows(consts)
    free = aero_mode(aero) >= AeroMode.FREE_HOERNER
    P = np.empty((layout.NP_FREE if free else layout.NP, alpha.size))
    drivers.fill_params(
        P,
        v["airspeed"],
        v["mass"],
        v["length"],
        v["diameter"],
        alpha,
        pitch,
        np.asarray(cla, dtype=float),
        cl,
        cd,
        consts,
        hoerner,
    )
    if free:
        _free_rows(P, v, cfg, rho)
    return P


def _prolate_alpha0(r: np.ndarray) -> np.ndarray:
    """The axial ellipsoid constant alpha0 of prolate spheroids of fineness r > 1 (b/a = 1/r)."""
    e = np.sqrt(1.0 - 1.0 / (r * r))
    return 2.0 * (1.0 - e * e) * (np.arctanh(e) - e) / (e * e * e)


def _oblate_alpha0(r: np.ndarray) -> np.ndarray:
    """The axial ellipsoid constant alpha0 of oblate spheroids of fineness r < 1 (a/b = r)."""
    e = np.sqrt(1.0 - r**2)
    return 2.0 * (1.0 - np.sqrt(1.0 - e**2) * np.arcsin(e) / e) / e**2


def spheroid_added_mass(fineness: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Lamb's added-mass coefficients (k1 axial, k2 transverse) of a spheroid of length/diameter.

    With the eccentricity e of the spheroid whose axis of symmetry over its diameter is the
    fineness ratio ``L/D`` (prolate above 1, oblate below, the sphere at 1: k1 = k2 = 1/2),
    ``alpha0 = 2 (1 - e^2) (atanh e - e) / e^3`` (prolate) or ``2 (1 - sqrt(1 - e^2) asin(e) /
    e) / e^2`` (oblate), ``beta0 = (2 - alpha0) / 2`` (the three ellipsoid constants sum to 2),
    ``k1 = alpha0 / (2 - alpha0)`` and ``k2 = beta0 / (2 - beta0)`` (Lamb, Hydrodynamics, §373;
    for L/D = 3: k1 = 0.122, k2 = 0.803).

    Parameters
    ----------
    fineness : float or array
        L / D (1), positive.

    Returns
    -------
    k1, k2 : arrays
        The axial and transverse coefficients (1), shaped as ``fineness``.
    """
    r = np.asarray(fineness, dtype=float)
    near = np.abs(r - 1.0) < 1e-6
    pro = (r > 1.0) & ~near
    obl = (r < 1.0) & ~near
    # each form on its own rows only (a study's stores are usually all prolate)
    if pro.all():
        alpha0 = _prolate_alpha0(r)
    else:
        alpha0 = np.full(r.shape, 2.0 / 3.0)
        alpha0[pro] = _prolate_alpha0(r[pro])
        alpha0[obl] = _oblate_alpha0(r[obl])
    beta0 = (2.0 - alpha0) / 2.0
    return alpha0 / (2.0 - alpha0), beta0 / (2.0 - beta0)


def _free_rows(P: np.ndarray, v: Mapping[str, Any], cfg: Mapping[str, Any], rho: Any) -> None:
    """Fill the pitching-model rows of P (NP_FREE, n): theory §4.2 (``aero.moment``).

    Raises
    ------
    InputError
        A CG offset that does not lie inside the store (|cg_offset| >= L / 2), naming the
        sample position.
    """
    aero = cfg["aero"]
    mom = aero["moment"]
    rows: Mapping[str, np.ndarray] = v["rows"]
    m, L, D = v["mass"], v["length"], v["diameter"]
    cg = np.broadcast_to(rows.get("aero.moment.cg_offset", mom["cg_offset"]), L.shape)
    bad = np.abs(cg) >= 0.5 * L
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"config key 'aero.moment.cg_offset': {float(cg[i]):g} m at sample position {i} is "
            f"not inside the store (length {float(L[i]):g} m); allowed: |cg_offset| < L / 2"
        )
    inertia = mom["inertia"]
    I_yy = m * (L**2 / 12.0 + D**2 / 16.0) if inertia is None else np.full_like(L, inertia)
    k1, k2 = spheroid_added_mass(L / D)
    f_m = rows.get("aero.moment.munk_factor", mom["munk_factor"])
    dl = cg / L
    P[layout.P_KM] = rho * (L * D) * L / (2.0 * I_yy)
    if mom.get("table"):  # the tabulated C_m(alpha) is the whole static moment
        if "aero.moment.munk_factor" in rows:
            raise InputError(
                "samples variable 'aero.moment.munk_factor': has no effect with "
                "aero.moment.table (the table is the whole static moment C_m(alpha)); "
                "allowed: leave it out, or set aero.moment.table to null"
            )
        P[layout.P_DL] = 0.0
        P[layout.P_MUNK] = 0.0
    else:
        P[layout.P_DL] = dl
        P[layout.P_MUNK] = f_m * (k2 - k1) * (math.pi * D**2 * L / 4.0) / (L * D * L)
    if mom["pitch_damping"] is None:  # crossflow strip theory about the CG
        P[layout.P_CMQ] = 0.0
        P[layout.P_CS] = aero["k"] / 3.0 * (1.0 + 12.0 * dl**2)
    else:
        P[layout.P_CMQ] = mom["pitch_damping"]
        P[layout.P_CS] = 0.0
    P[layout.P_LH] = 0.5 * L
    P[layout.P_Q0] = np.radians(rows.get("release.pitch_rate", cfg["release"]["pitch_rate"]))


def _check_tail_rows(consts: np.ndarray) -> None:
    """InputError where a per-trajectory tail chord has no length or points forward."""
    bad = consts[layout.C_TE_X] >= consts[layout.C_LE_X]
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"samples variables 'aircraft.tail.*': at sample position {i} the trailing edge "
            f"x = {consts[layout.C_TE_X, i]:g} m is not aft of the leading edge x = {consts[layout.C_LE_X, i]:g} m"
        )


def _gust_rows(codes: np.ndarray, cfg: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """The gust table (one row per turbulent level present) and each level code's row (-1)."""
    turb = cfg["turbulence"]
    spacing = _gust_spacing(cfg)
    rows: list[np.ndarray] = []
    present = np.bincount(codes, minlength=len(LEVELS)) > 0
    row_of_code = np.full(len(LEVELS), -1, dtype=np.int64)
    for code, lv in enumerate(LEVELS):
        if code > 0 and present[code]:
            _check_gust_spacing(turb, lv, spacing)
            row_of_code[code] = len(rows)
            rows.append(
                gust_parameters(turb["altitude"], lv, spacing, paper_literal=turb["paper_literal"])
            )
    table = np.array(rows) if rows else np.zeros((1, 33))
    return table, row_of_code


def _int_columns(
    v: Mapping[str, Any], cfg: Mapping[str, Any], row_of_code: np.ndarray
) -> np.ndarray:
    """The kernel's integer columns I (NI, n): aero mode, gust row, random-stream key words."""
    codes = v["codes"]
    ints = np.zeros((layout.NI, codes.size), dtype=np.int64)
    ints[layout.I_MODE] = aero_mode(cfg["aero"])
    ints[layout.I_LEVEL] = row_of_code[codes]
    ints[layout.I_STUDY] = _study_key(cfg["study"])
    stores = v["stores"]
    if stores is not None and stores.size and bool(np.all(stores == stores[0])):
        # one store (a study's blocks): no sort of n strings
        ints[layout.I_STORE] = _study_key(str(stores[0]))
    elif stores is not None:
        uniq, inv = np.unique(stores, return_inverse=True)
        ints[layout.I_STORE] = np.array([_study_key(s) for s in uniq], dtype=np.int64)[inv]
    ints[layout.I_CODE] = codes
    ints[layout.I_SAMPLE] = v["index"]
    return ints


def _check_gust_buffer(P: np.ndarray, cfg: Mapping[str, Any], turbulent: bool) -> None:
    """InputError when one step could outrun the kernel's gust ring buffer."""
    spacing = _gust_spacing(cfg)
    dt = cfg["integration"]["dt"]
    vmax = float(np.max(np.abs(P[layout.P_VX0]))) if P.shape[1] else 0.0
    if turbulent and 2.0 * vmax * dt > 0.9 * layout.GUST_BUF * spacing:
        raise InputError(
            f"config key 'turbulence.spacing': {spacing} m is too fine for dt = "
            f"{dt} s at {vmax:.0f} m/s; allowed: > "
            f"{2 * vmax * dt / (0.9 * layout.GUST_BUF):.3g} m"
        )


def pitch_tolerance(cfg: Mapping[str, Any]) -> float:
    """The free attitude's error tolerance (1, rtol = atol on the state in SI units), or 0.

    ``integration.pitch_method`` ``rk45``: adaptive Dormand-Prince 5(4) steps at
    ``integration.pitch_tol``, the first of ``integration.pitch_dt`` and none longer than
    ``integration.dt``; ``rk4``: 0, classical RK4 at the fixed step ``integration.pitch_dt``.
    """
    integ = cfg["integration"]
    return float(integ["pitch_tol"]) if integ["pitch_method"] == "rk45" else 0.0


def _globals(
    cfg: Mapping[str, Any], moment_table: Any = None, flow_table: Any = None
) -> np.ndarray:
    """The kernel's globals G (:mod:`stochsep.core.layout`).

    dt (s), t_max (s), g (m/s^2), Hoerner k, cd0 + delta_cd0, the free attitude's step (s), the
    number n of breakpoints of the C_m table (0 without one), the free attitude's tolerance
    (0 for RK4 at fixed steps: :func:`pitch_tolerance`), the flow field's model and block
    index (filled below), whether the aircraft plunges (theory §4.5), and with a table
    (:class:`stochsep.aero.MomentTable`) its breakpoints (rad) and PCHIP pieces (4, n - 1);
    then the flow field's model and block (:func:`stochsep.flowfield.with_flow`, theory §4.4;
    ``flow_table`` a loaded :class:`stochsep.flowfield.FlowTable` for ``model: table``).
    """
    aero = cfg["aero"]
    head = [
        cfg["integration"]["dt"],
        cfg["integration"]["t_max"],
        G0,
        aero["k"],
        aero["cd0"] + aero["delta_cd0"],
        cfg["integration"]["pitch_dt"],
        0.0,
        pitch_tolerance(cfg),
        float(layout.FLOW_NONE),
        0.0,
        1.0 if plunge.plunge_on(cfg) else 0.0,
    ]
    assert len(head) == layout.NG
    if moment_table is None:
        G = np.array(head)
    else:
        breaks, coef = moment_table.pieces()
        head[layout.G_CM_N] = float(breaks.size)
        G = np.concatenate([head, breaks, coef.ravel()])
    return flowfield.with_flow(G, cfg, flow_table)


def _flow_table(cfg: Mapping[str, Any]) -> Any:
    """The loaded flow-field survey of ``aircraft.flow_field.model: table``, else None."""
    ff = cfg["aircraft"].get("flow_field") or {}
    if ff.get("model") != "table":
        return None
    return flowfield.load_flow_table(ff["table"])


def _check_release_range(table: Any, key: str, alpha_deg: np.ndarray) -> None:
    """ConfigError unless a table spans every release angle of attack (a free attitude)."""
    lo, hi = float(np.min(alpha_deg)), float(np.max(alpha_deg))
    if lo < table.alpha_deg[0] - 1e-9 or hi > table.alpha_deg[-1] + 1e-9:
        raise ConfigError(
            f"config key {key!r}: spans [{table.alpha_deg[0]:g}, "
            f"{table.alpha_deg[-1]:g}] degree, but the free rotation starts at alpha "
            f"[{lo:g}, {hi:g}] degree; allowed: a table over every angle the rotation reaches"
        )


def _build(ds: xr.Dataset, cfg: dict[str, Any]) -> dict[str, Any]:
    """Kernel arrays for every sample of ``ds``: validate, choose the aero mode, pack."""
    v = _validated_samples(ds, cfg)
    rho = _row_density(cfg, v["rows"])
    aero = cfg["aero"]
    table = aero_mod.load_table(aero["table"]) if aero["model"] == "tabulated" else None
    alpha = np.radians(v["alpha"])
    trim = level_flight(v["airspeed"], cfg, rho, v["rows"])
    pitch = trim.pitch
    # the kernel takes one column per trajectory: P (NP, n), I (NI, n)
    P = _param_columns(v, cfg, rho, alpha, pitch, aircraft_cl(trim, cfg, v["rows"]), table)
    plunge.plunge_rows(P, cfg, rho, v["rows"], pitch, v["codes"])
    gust_table, row_of_code = _gust_rows(v["codes"], cfg)
    ints = _int_columns(v, cfg, row_of_code)
    _check_gust_buffer(P, cfg, turbulent=bool(np.any(row_of_code >= 0)))
    free = aero["hold"] == "free"
    moment_table = None
    if free and aero["moment"].get("table"):
        moment_table = aero_mod.load_moment_table(aero["moment"]["table"])
        _check_release_range(moment_table, "aero.moment.table", v["alpha"])
    if table is not None and free:
        _check_release_range(table, "aero.table", v["alpha"])
    if table is not None:
        tb, tcl, tcd = aero_mod.pchip_pieces(table)
    else:
        tb, tcl, tcd = np.zeros(2), np.zeros((4, 1)), np.zeros((4, 1))
    return {
        "P": P,
        "I": ints,
        "G": _globals(cfg, moment_table, _flow_table(cfg)),
        "tb": tb,
        "tcl": tcl,
        "tcd": tcd,
        "gust_table": gust_table,
        "seed_words": seed_words(int(cfg["seed"])),
        "index": v["index"],
        "rows": v["rows"],
        "levels": v["codes"],
        "stores": v["stores"],
        "table": table,
        "moment_table": moment_table,
        "pitch": pitch,
        "trim": trim,
    }


#: the kernel's input arrays in :func:`_build`'s result, in the kernel functions' argument order
_KERNEL_INPUTS = ("P", "I", "G", "tb", "tcl", "tcd", "gust_table", "seed_words")


_Arr = np.ndarray
_KernelInputs = tuple[_Arr, _Arr, _Arr, _Arr, _Arr, _Arr, _Arr, _Arr]


def _kernel_inputs(arrays: Mapping[str, Any]) -> _KernelInputs:
    """The kernel's leading arguments (see :mod:`stochsep.core.drivers`) from :func:`_build`."""
    P, ints, G, tb, tcl, tcd, gust_table, seed_words_ = (arrays[k] for k in _KERNEL_INPUTS)
    return P, ints, G, tb, tcl, tcd, gust_table, seed_words_


def _run(
    arrays: dict[str, Any], threads: int | None, progress: bool, block: int
) -> tuple[np.ndarray, np.ndarray]:
    """Run the lane kernel over all trajectories; ``block`` per call only with a progress bar.

    :func:`stochsep.core.drivers.run_batch` schedules small chunks dynamically over the threads
    and its results do not depend on the thread count or the blocking, so without a bar all
    trajectories go in one call (one parallel launch, no idle thread at block ends).
    Returns the kernel outputs ``out`` (NOUT, n) and ``flags`` (n,).
    """
    n = arrays["P"].shape[1]
    out = np.zeros((layout.NOUT, n))
    flags = np.zeros(n, dtype=np.int64)
    old = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))  # type: ignore[attr-defined]
    bar = None
    if progress and n > block:
        from tqdm import tqdm

        bar = tqdm(total=n, unit="traj", desc="trajectories", mininterval=2.0)
    step = max(1, int(block)) if bar is not None else max(n, 1)
    # a calm batch on the lanes only: its driver compiles one variant (a short cold start)
    run = (
        drivers.run_batch_calm
        if drivers.calm_batch(arrays["I"], arrays["G"])
        else drivers.run_batch
    )
    try:
        for lo in range(0, n, step):
            hi = min(n, lo + step)
            run(*_kernel_inputs(arrays), out, flags, lo, hi)
            if bar is not None:
                bar.update(hi - lo)
    finally:
        numba.set_num_threads(old)
        if bar is not None:
            bar.close()
    return out, flags


def _run_steered(
    arrays: dict[str, Any], Z: np.ndarray, threads: int | None
) -> tuple[np.ndarray, np.ndarray]:
    """Run :func:`stochsep.core.drivers.run_steered` on the innovations Z (n, K, 3).

    Returns ``out`` and ``flags`` as :func:`_run`; InputError when a trajectory needs more
    grid points than Z holds.
    """
    n = arrays["P"].shape[1]
    out = np.zeros((layout.NOUT, n))
    flags = np.zeros(n, dtype=np.int64)
    need = np.zeros(n, dtype=np.int64)
    old = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))  # type: ignore[attr-defined]
    try:
        drivers.run_steered(*_kernel_inputs(arrays), Z, out, flags, need)
    finally:
        numba.set_num_threads(old)
    short = (flags & layout.FLAG_SHORT) != 0
    if short.any():
        i = int(np.argmax(short))
        raise InputError(
            f"innovations: the trajectory of sample index {arrays['index'][i]} needs "
            f"{int(need[i])} gust grid points, the array holds {Z.shape[1]}; give at least "
            f"{int(need.max())} along 'gust_point' (stochsep.engine.gust_points gives a bound)"
        )
    return out, flags


def _components(cfg: Mapping[str, Any]) -> tuple[str, ...]:
    """The innovations' components: z_u, z_w1, z_w2, and z_a with the aircraft's plunge."""
    return INNOVATION_COMPONENTS_PLUNGE if plunge.plunge_on(cfg) else INNOVATION_COMPONENTS


def _innovation_array(
    innovations: Any, n: int, components: tuple[str, ...] = INNOVATION_COMPONENTS
) -> np.ndarray:
    """The checked innovations as a C-ordered float64 array (n, K, len(components))."""
    if isinstance(innovations, xr.DataArray):
        if innovations.dims != INNOVATION_DIMS:
            raise InputError(f"innovations: dims {innovations.dims}, expected {INNOVATION_DIMS}")
        innovations = innovations.values
    Z = np.asarray(innovations)
    if Z.dtype.kind not in "iuf":
        raise InputError(f"innovations: dtype {Z.dtype} is not numeric; expected float64")
    m = len(components)
    if Z.ndim != 3 or Z.shape[0] != n or Z.shape[2] != m or Z.shape[1] < 1:
        extra = " (aircraft.gust_response 'plunge' adds z_a)" if m > 3 else ""
        raise InputError(
            f"innovations: shape {Z.shape}, expected ({n}, K >= 1, {m}): one row of "
            f"{components} per sample and gust grid point{extra}"
        )
    Z = np.ascontiguousarray(Z, dtype=np.float64)
    bad = ~np.isfinite(Z).all(axis=(1, 2))
    if bad.any():
        raise InputError(
            f"innovations: NaN or inf at sample position {int(np.argmax(bad))}; "
            "allowed: finite standard-normal deviates"
        )
    return Z


def gust_points(
    samples: xr.Dataset | str | Path, config: str | Path | Mapping[str, Any] | None = None
) -> int:
    """A bound on the gust grid points any trajectory of ``samples`` generates.

    The store's earth-frame x never runs ahead of the door by more than its release offset
    and speed allow (drag pulls it back towards the air mass), so ``x_E <= max(x_0, 0) +
    (max V + vx_0 + 10 m/s) t_max``; the kernel generates a few points ahead of the store.

    Parameters
    ----------
    samples : xarray.Dataset or path
        As for :func:`evaluate`.
    config : path, mapping or loaded configuration, optional
        The study configuration.

    Returns
    -------
    int
        K, the length of the ``gust_point`` axis that :func:`evaluate`'s ``innovations`` need.
    """
    cfg = load_config(config)
    v = _validated_samples(_as_samples(samples), cfg)
    rel = cfg["release"]
    reach = max(float(rel["offset"][0]), 0.0) + (
        float(np.max(v["airspeed"])) + abs(float(rel["velocity"][0])) + 10.0
    ) * float(cfg["integration"]["t_max"])
    if plunge.plunge_on(cfg):  # (the wing, ahead of the door, reads the field there)
        reach += float(np.sum(np.abs(cfg["aircraft"]["wing"]["quarter_chord"])))
    return math.ceil(reach / _gust_spacing(cfg)) + layout.GUST_AHEAD + 3


def innovations(
    samples: xr.Dataset | str | Path,
    config: str | Path | Mapping[str, Any] | None = None,
    *,
    n_points: int | None = None,
) -> xr.DataArray:
    """The standard-normal gust innovations that :func:`evaluate`'s seeded streams draw.

    Feeding them back, ``evaluate(samples, config, innovations=innovations(samples, config))``
    reproduces ``evaluate(samples, config)`` bit for bit: this is the randomness a rare-event
    estimator steers (with the store inputs) instead of the seeded stream.

    Parameters
    ----------
    samples : xarray.Dataset or path
        As for :func:`evaluate` (the ``sample`` coordinate, store and level key the streams).
    config : path, mapping or loaded configuration, optional
        The study configuration.
    n_points : int, optional
        Grid points per trajectory, K (default :func:`gust_points`).

    Returns
    -------
    xarray.DataArray
        float64 over ``(sample, gust_point, component)`` = (n, K, 3), components
        ``z_u, z_w1, z_w2`` (1, standard normal) of grid points ``x_k = k`` ·
        ``turbulence.spacing`` in the air mass; zeros for samples without turbulence. With
        ``aircraft.gust_response: plunge``, (n, K, 4): a fourth component ``z_a``, the
        deviate of the aircraft's stationary start (theory §4.5), at gust point 0 (0 at the
        others); the plunge is driven by the same field, so steering these steers it too.
    """
    cfg = load_config(config)
    ds = _as_samples(samples)
    K = gust_points(ds, cfg) if n_points is None else int(n_points)
    if K < 1:
        raise InputError(f"innovations: n_points = {K}; allowed: >= 1")
    arrays = _build(ds, cfg)
    n = arrays["P"].shape[1]
    comps = _components(cfg)
    Z = np.zeros((n, K, len(comps)))
    drivers.draw_innovations(arrays["I"], arrays["gust_table"], arrays["seed_words"], Z)
    return xr.DataArray(
        Z,
        dims=INNOVATION_DIMS,
        coords={"sample": arrays["index"], "component": list(comps)},
        attrs={
            "units": "1",
            "long_name": "standard-normal innovations of the Dryden u/w gust generator",
            "gust_spacing_m": _gust_spacing(cfg),
        },
    )


def evaluate(
    samples: xr.Dataset | str | Path,
    config: str | Path | Mapping[str, Any] | None = None,
    *,
    threads: int | None = None,
    progress: bool = False,
    block: int = 1 << 16,
    innovations: np.ndarray | xr.DataArray | None = None,
) -> xr.Dataset:
    """Integrate one trajectory per sample and check it against the horizontal tail.

    Parameters
    ----------
    samples : xarray.Dataset or path
        Dimension ``sample`` with variables ``mass`` (kg), ``length`` (m), ``diameter`` (m),
        ``airspeed`` (m/s), ``alpha`` (degree, in [-90, 90]); optional ``turbulence``
        (level name per sample; default ``turbulence.level`` of the config) and ``store``
        (store name; part of the random stream's key). The integer ``sample`` coordinate, if
        present, is the global sample index that keys each trajectory's random stream.
    config : path, mapping or loaded configuration, optional
        The study configuration (defaults when None).
    threads : int, optional
        Numba threads (default: numba's current setting). Results do not depend on it.
    progress : bool, optional
        Show a tqdm progress bar on standard error for large batches.
    block : int, optional
        Trajectories per kernel call (only affects progress granularity, not results).
    innovations : numpy.ndarray or xarray.DataArray, optional
        Steer the turbulence: float64 (n, K, 3) over ``(sample, gust_point, component)``, the
        standard-normal innovations ``(z_u, z_w1, z_w2)`` of each trajectory's gust grid
        points, in place of its seeded stream (see :func:`innovations`, :func:`gust_points`);
        with ``aircraft.gust_response: plunge`` a fourth component ``z_a``, the aircraft's
        stationary start, read at gust point 0. Rows without turbulence ignore them. Default:
        the seeded streams.

    Returns
    -------
    xarray.Dataset
        Same ``sample`` coordinate and order as ``samples``; the input variables plus
        ``impact`` (bool), ``min_clearance`` (m), ``t_closest`` (s), ``x_closest``,
        ``z_closest`` (m, aircraft axes from the door), ``t_end`` (s), and the aircraft's
        trim (theory §2.2, §2.3): ``trim_cl`` (1), ``flyable`` (int8, 1 where ``trim_cl <=
        aircraft.cl_max / aircraft.stall_margin**2``) and ``aircraft_pitch`` (degree). A
        trajectory is computed whether its aircraft can fly or not; ``flyable`` marks it.
        With ``aero.hold: free`` also ``theta_closest`` (degree); with
        ``aircraft.gust_response: plunge`` (theory §4.5) also ``aircraft_vz0`` (m s-1, the
        aircraft's vertical velocity at release, 0 without turbulence) and
        ``aircraft_dz_closest`` (m, its plunge at the closest approach).

    Raises
    ------
    InputError
        No rows, a missing variable, NaN or inf, non-positive mass, length, diameter or
        airspeed, alpha outside [-90, 90] degree, or an unknown turbulence level; the message
        names the variable and the first bad sample index. A ``sample`` coordinate that is not
        integer, outside [0, 2**32) or repeats an index (names the index and both positions).
        Innovations of the wrong shape or dtype, with NaN or inf, or with fewer grid points
        than a trajectory needs (names the sample index).
    ConfigError
        An invalid configuration.
    """
    cfg = load_config(config)
    ds = _as_samples(samples)
    arrays = _build(ds, cfg)
    if innovations is None:
        out, flags = _run(arrays, threads, progress, block)
    else:
        Z = _innovation_array(innovations, arrays["P"].shape[1], _components(cfg))
        out, flags = _run_steered(arrays, Z, threads)
    _check_table_flags(flags, arrays, cfg)
    # one Dataset constructor (a merge per assigned variable costs more than a small batch)
    data: dict[str, xr.Variable] = {}
    for name in (*REQUIRED, "turbulence", "store"):
        if name in ds:
            data[name] = xr.Variable("sample", ds[name].values, dict(SAMPLE_ATTRS[name]))
    if "turbulence" not in ds:
        levels = np.asarray(LEVELS)[arrays["levels"]]
        data["turbulence"] = xr.Variable("sample", levels, dict(SAMPLE_ATTRS["turbulence"]))
    for name in arrays["rows"]:
        data[name] = xr.Variable(
            "sample", arrays["rows"][name], {"long_name": f"config key {name}"}
        )
    values = {"impact": (flags & layout.FLAG_IMPACT) != 0}
    for j, name in enumerate(layout.OUTPUT_NAMES):
        values[name] = out[j]
    for name, attrs in OUTPUT_ATTRS.items():
        data[name] = xr.Variable("sample", values[name], dict(attrs))
    trim = arrays["trim"]
    for name, value in (
        ("trim_cl", trim.cl),
        ("flyable", trim.flyable.astype(np.int8)),
        ("aircraft_pitch", np.degrees(trim.pitch)),
    ):
        data[name] = xr.Variable("sample", value, dict(TRIM_ATTRS[name]))
    if cfg["aero"]["hold"] == "free":
        data["theta_closest"] = xr.Variable(
            "sample", np.degrees(out[layout.O_THETA]), dict(THETA_ATTRS)
        )
    if plunge.plunge_on(cfg):
        for name, (row, attrs) in PLUNGE_OUTPUTS.items():
            data[name] = xr.Variable("sample", out[row], dict(attrs))
    index = xr.Variable("sample", arrays["index"], {"long_name": "global sample index"})
    return xr.Dataset(data, coords={"sample": index})


def _check_table_flags(
    flags: np.ndarray | int, arrays: Mapping[str, Any], cfg: Mapping[str, Any]
) -> None:
    """InputError where a trajectory's angle of attack left the aerodynamic or the C_m table.

    Names the first such sample (its ``sample`` coordinate and position) and the table's range
    (``flags`` as the kernel's).
    """
    flags = np.atleast_1d(np.asarray(flags))
    for bit, name, key in (
        (layout.FLAG_TABLE, "table", "aerodynamic table"),
        (layout.FLAG_CM_TABLE, "moment_table", "C_m table (aero.moment.table)"),
    ):
        bad = (flags & bit) != 0
        if bad.any():
            i = int(np.argmax(bad))
            t = arrays[name]
            raise InputError(
                f"samples variable 'alpha': at sample index {int(arrays['index'][i])} (position "
                f"{i}) the store's angle of attack left "
                f"the {key}'s range [{t.alpha_deg[0]:g}, {t.alpha_deg[-1]:g}] degree during "
                f"flight (aero.hold: {cfg['aero']['hold']} needs a table over all angles reached)"
            )


def trajectory(
    config: str | Path | Mapping[str, Any] | None = None,
    *,
    mass: float,
    length: float,
    diameter: float,
    airspeed: float,
    alpha: float,
    turbulence: str = "none",
    seed: int = 0,
    sample: int = 0,
    store: str | None = None,
) -> xr.Dataset:
    """Time history of one release.

    Parameters
    ----------
    config : path, mapping or loaded configuration, optional
        Study configuration.
    mass, length, diameter : float
        Store mass (kg), length (m), diameter (m).
    airspeed : float
        Aircraft true airspeed (m/s).
    alpha : float
        Store angle of attack (degree).
    turbulence : str
        Turbulence level.
    seed, sample, store : optional
        The random stream is keyed by (seed, study, store, level, sample): with the config's
        ``seed`` and a sample's index and store it reproduces that sample of :func:`evaluate`.

    Returns
    -------
    xarray.Dataset
        Over dim ``time`` (s): ``x``, ``z`` (door-relative, earth axes, m), ``x_aircraft``,
        ``z_aircraft`` (aircraft axes from the door, m), ``vx``, ``vz`` (earth frame, m/s),
        ``u_g``, ``w_g`` (gust at the store, m/s), ``clearance`` (m), with a flow field of the
        aircraft (``aircraft.flow_field``) its velocity at the store ``u_f``, ``w_f`` (earth
        axes, m/s), with ``aircraft.gust_response: plunge`` the door's (and the tail's) height
        change ``aircraft_dz`` (m), and with ``aero.hold: free`` the attitude ``theta``
        (degree) and pitch rate ``q`` (degree/s); attributes hold the summary outputs of
        :func:`evaluate` (``aircraft_vz0`` and ``aircraft_dz_closest`` with the plunge),
        ``gust_response`` and the tail geometry (aircraft axes).
    """
    cfg = dict(load_config(config))
    cfg["seed"] = int(seed)
    data = {
        "mass": [mass],
        "length": [length],
        "diameter": [diameter],
        "airspeed": [airspeed],
        "alpha": [alpha],
        "turbulence": [turbulence],
    }
    ds = xr.Dataset(
        {k: ("sample", np.asarray(v)) for k, v in data.items()}, coords={"sample": [int(sample)]}
    )
    if store is not None:
        ds["store"] = ("sample", np.asarray([store]))
    arrays = _build(ds, cfg)
    free = cfg["aero"]["hold"] == "free"
    step = cfg["integration"]["pitch_dt" if free else "dt"]
    nrec = math.ceil(cfg["integration"]["t_max"] / step) + 2
    inputs = _kernel_inputs(arrays)
    while True:
        rec = np.full((nrec, layout.NREC_DOOR), np.nan)
        out = np.zeros(layout.NOUT)
        flags = reference.run_one(
            np.ascontiguousarray(inputs[0][:, 0]),
            np.ascontiguousarray(inputs[1][:, 0]),
            *inputs[2:],
            out,
            rec,
            reference.workspace(),
        )
        if int(out[layout.O_STEPS]) < nrec:
            break
        # adaptive steps (pitch_method rk45) may be more than t_max / pitch_dt: run it again
        # with room for every step (the same trajectory: it depends on the seed alone)
        nrec = int(out[layout.O_STEPS]) + 2
    _check_table_flags(flags, arrays, cfg)
    m = int(out[layout.O_STEPS]) + 1
    rec = rec[:m]
    c, s = math.cos(arrays["pitch"][0]), math.sin(arrays["pitch"][0])
    t = rec[:, 0]
    res = xr.Dataset(
        coords={"time": ("time", t, {"units": "s", "long_name": "time after release"})}
    )
    spec = {
        "x": (rec[:, 1], "m", "store x relative to the door, earth axes"),
        "z": (rec[:, 2], "m", "store z relative to the door, earth axes (up)"),
        "x_aircraft": (c * rec[:, 1] + s * rec[:, 2], "m", "store x, aircraft axes from the door"),
        "z_aircraft": (-s * rec[:, 1] + c * rec[:, 2], "m", "store z, aircraft axes from the door"),
        "vx": (rec[:, 3], "m s-1", "store velocity x, earth frame"),
        "vz": (rec[:, 4], "m s-1", "store velocity z, earth frame"),
        "u_g": (rec[:, 5], "m s-1", "longitudinal gust at the store"),
        "w_g": (rec[:, 6], "m s-1", "vertical gust at the store"),
        "clearance": (rec[:, 7], "m", "clearance between store bounding circle and tail"),
    }
    if flowfield.flow_model(cfg) != layout.FLOW_NONE:
        # the aircraft's flow at the recorded points (the kernel's own, theory §4.4), earth axes
        xa, za = spec["x_aircraft"][0], spec["z_aircraft"][0]
        one = np.ones_like(t)
        cla = float(arrays["P"][layout.P_CLA, 0])
        uf, wf = flow_uw(xa, za, airspeed * one, cla * one, c * one, s * one, arrays["G"])
        spec["u_f"] = (c * uf - s * wf, "m s-1", "the aircraft's flow field at the store, x")
        spec["w_f"] = (s * uf + c * wf, "m s-1", "the aircraft's flow field at the store, z")
    plunges = plunge.plunge_on(cfg)
    if plunges:
        spec["aircraft_dz"] = (
            rec[:, layout.R_DZ], "m", "aircraft plunge: the door's (and tail's) height change"
        )  # fmt: skip
    if free:
        spec["theta"] = (np.degrees(rec[:, layout.R_THETA]), "degree", "store attitude")
        spec["q"] = (np.degrees(rec[:, layout.R_Q]), "degree s-1", "store pitch rate")
    for name, (val, units, long_name) in spec.items():
        res[name] = ("time", val, {"units": units, "long_name": long_name})
    tail = cfg["aircraft"]["tail"]
    res.attrs.update(
        {
            "impact": int(bool(flags & layout.FLAG_IMPACT)),
            **{name: out[j] for j, name in enumerate(layout.OUTPUT_NAMES)},
            "pitch_attitude_deg": math.degrees(arrays["pitch"][0]),
            "trim_cl": float(arrays["trim"].cl[0]),
            "flyable": int(bool(arrays["trim"].flyable[0])),
            "hold": cfg["aero"]["hold"],
            "flow_field": cfg["aircraft"]["flow_field"]["model"],
            "gust_response": cfg["aircraft"].get("gust_response") or "none",
            **({name: out[row] for name, (row, _a) in PLUNGE_OUTPUTS.items()} if plunges else {}),
            **({"theta_closest_deg": math.degrees(out[layout.O_THETA])} if free else {}),
            "tail_leading_edge": list(tail["leading_edge"]),
            "tail_trailing_edge": list(tail["trailing_edge"]),
            "tail_thickness": tail["thickness"],
            "store_radius": float(arrays["P"][layout.P_R, 0]),
            "mass": mass,
            "length": length,
            "diameter": diameter,
            "airspeed": airspeed,
            "alpha": alpha,
            "turbulence": turbulence,
        }
    )
    return res


#: the kernel paths :func:`warm` compiles: each is one numba entry point with what it links
KERNEL_PATHS = ("calm", "general", "turbulent", "trajectory", "steered", "free", "flow")


def warm(paths: tuple[str, ...] | list[str] = KERNEL_PATHS) -> dict[str, float]:
    """Compile (or load from numba's cache) the named kernel paths, one trajectory each.

    ``calm``: the plain lane variant (a calm, constant-coefficient study); ``general``: the
    general lane variant (``aero.hold: pitch_attitude``, and a turbulent block whose fast path
    gives up); ``turbulent``: the turbulent lane variant; ``trajectory``: :func:`trajectory`'s
    reference kernel; ``steered``: the reference kernel's parallel driver, which runs
    :func:`evaluate` with ``innovations`` and the rows no lane takes (tabulated aerodynamics,
    a free attitude in turbulence); ``free``: the free-attitude lane variant (calm rows with
    ``aero.hold: free``, the free-pitch stage); ``flow``: the plain and the turbulent lane
    variants with the aircraft's flow field (constant-angle rows with
    ``aircraft.flow_field.model: horseshoe``; its other rows run on the reference kernel; the
    aircraft's plunge runs on the turbulent variants). Each path compiles only
    what it links, so that two processes can warm disjoint sets at once (the pipeline's compile
    step). Returns the wall seconds per path, in the order given.
    """
    import time

    unknown = sorted(set(paths) - set(KERNEL_PATHS))
    if unknown:
        raise ValueError(f"warm: unknown kernel paths {unknown}; known: {list(KERNEL_PATHS)}")
    one = {"mass": [33.0], "length": [0.9], "diameter": [0.3], "airspeed": [60.0], "alpha": [40.0]}

    def samples(level: str) -> xr.Dataset:
        ds = xr.Dataset({k: ("sample", np.asarray(v)) for k, v in one.items()})
        ds["turbulence"] = ("sample", np.asarray([level]))
        return ds

    cfg = load_config(None)
    held = load_config({**cfg, "aero": {**cfg["aero"], "hold": "pitch_attitude"}})
    free = load_config({**cfg, "aero": {**cfg["aero"], "hold": "free"}})
    ac = {**cfg["aircraft"], "flow_field": {"model": "horseshoe", "table": None}}
    flow = load_config({**cfg, "aircraft": ac})
    seconds: dict[str, float] = {}
    for path in paths:
        t0 = time.perf_counter()
        if path == "calm":
            evaluate(samples("none"), cfg)
        elif path == "general":
            evaluate(samples("none"), held)
        elif path == "turbulent":
            evaluate(samples("strong"), cfg)
        elif path == "free":
            evaluate(samples("none"), free)
        elif path == "flow":
            evaluate(samples("none"), flow)
            evaluate(samples("strong"), flow)
        elif path == "trajectory":
            trajectory(cfg, mass=33.0, length=0.9, diameter=0.3, airspeed=60.0, alpha=40.0)
        else:
            ds = samples("strong")
            evaluate(ds, cfg, innovations=innovations(ds, cfg))
        seconds[path] = time.perf_counter() - t0
    return seconds
