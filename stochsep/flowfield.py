"""The aircraft's flow field at the store (theory §4.4): its configuration, tables and block.

The wing's steady perturbation velocity (u, w) in aircraft axes (x_A forward, z_A up) at the
door's lateral station, ``aircraft.flow_field.model``:

* ``none`` (default): the free stream; the kernel's globals are today's, bit for bit;
* ``horseshoe``: one horseshoe vortex of the wing (``aircraft.wing``, ``aircraft.door_station``);
* ``table``: a surveyed (u, w)/V over a rectilinear (x_A, z_A) grid, optionally over the
  aircraft's lift coefficient (:class:`FlowTable`, :func:`load_flow_table`).

:func:`flow_block` packs a model into the block of the kernel's globals that
:mod:`stochsep.core.flow` reads (layout :data:`~stochsep.core.layout.G_FLOW`,
:data:`~stochsep.core.layout.G_FLOW_AT`, ``FB_*``), :func:`with_flow` appends it, and
:func:`aircraft_flow` evaluates the configured field with the compiled functions themselves.
:func:`sample_horseshoe_table` and :func:`write_flow_table` make a table from the horseshoe
(the shipped ``config/flow_table_example.csv``, ``benchmarks/flow_table_example.py``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from stochsep.aero import _sniff_netcdf
from stochsep.atmosphere import air_density
from stochsep.config import load_config
from stochsep.core.layout import (
    FB_GAMMA,
    FB_HALF,
    FB_NCL,
    FB_NX,
    FB_NZ,
    FB_RC2,
    FB_XW,
    FB_YD,
    FB_ZW,
    FLOW_HORSESHOE,
    FLOW_NONE,
    FLOW_TABLE,
    G_FLOW,
    G_FLOW_AT,
    NFB_HORSESHOE,
    NFB_TABLE_HEAD,
    NG,
)
from stochsep.errors import ConfigError, InputError
from stochsep.trim import aircraft_cl, level_flight

__all__ = [
    "MODELS",
    "TABLE_KEY",
    "FlowTable",
    "aircraft_flow",
    "flow_block",
    "flow_model",
    "horseshoe_geometry",
    "load_flow_table",
    "sample_horseshoe_table",
    "with_flow",
    "write_flow_table",
]

#: the config key of the surveyed table
TABLE_KEY = "aircraft.flow_field.table"
#: ``aircraft.flow_field.model`` -> the layout's model code
MODELS = {"none": FLOW_NONE, "horseshoe": FLOW_HORSESHOE, "table": FLOW_TABLE}
#: the table's CSV columns (``cl`` optional)
CSV_COLUMNS = ("x_m", "z_m", "u_over_v", "w_over_v")
_LENGTH_UNITS = ("m", "meter", "meters", "metre", "metres")
_VALUES = ("u_over_v", "w_over_v")


# --------------------------------------------------------------------------------------------
# The table
# --------------------------------------------------------------------------------------------


def _error(key: str, source: str | None, message: str) -> ConfigError:
    where = f" ({source})" if source else ""
    return ConfigError(f"config key '{key}'{where}: {message}")


def _axis(key: str, source: str | None, name: str, value: ArrayLike, least: int) -> NDArray:
    """A table's axis as a float copy: 1-D, ``least`` points or more, finite, strictly rising."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise _error(key, source, f"axis {name} is not numeric ({exc})") from exc
    if arr.ndim != 1 or arr.size < least:
        raise _error(
            key,
            source,
            f"axis {name} has shape {arr.shape}; allowed: a 1-D axis of at least {least} points",
        )
    if name == "cl" and arr.size == 1 and np.isnan(arr[0]):  # no C_L axis
        return arr
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise _error(
            key,
            source,
            f"axis {name}[{bad[0]}] is {float(arr[bad[0]])!r}; allowed: finite values",
        )
    step = np.flatnonzero(np.diff(arr) <= 0.0)
    if step.size:
        i = int(step[0])
        what = "repeats" if arr[i + 1] == arr[i] else "falls below"
        raise _error(
            key,
            source,
            f"axis {name}[{i + 1}] = {float(arr[i + 1])!r} {what} {name}[{i}] = "
            f"{float(arr[i])!r}; allowed: strictly increasing values",
        )
    return arr


def _validated(
    key: str,
    source: str | None,
    x: ArrayLike,
    z: ArrayLike,
    cl: ArrayLike,
    u_over_v: ArrayLike,
    w_over_v: ArrayLike,
) -> dict[str, NDArray[np.float64]]:
    """Read-only float copies of a table's axes and values, checked (ConfigError naming key)."""
    out = {
        "x": _axis(key, source, "x", x, 2),
        "z": _axis(key, source, "z", z, 2),
        "cl": _axis(key, source, "cl", cl, 1),
    }
    shape = (out["cl"].size, out["x"].size, out["z"].size)
    for name, value in (("u_over_v", u_over_v), ("w_over_v", w_over_v)):
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise _error(key, source, f"{name} is not numeric ({exc})") from exc
        if arr.ndim == 2 and shape[0] == 1:
            arr = arr[np.newaxis]
        if arr.shape != shape:
            raise _error(
                key,
                source,
                f"{name} has shape {arr.shape}; allowed: (cl, x, z) = {shape}",
            )
        bad = np.argwhere(~np.isfinite(arr))
        if bad.size:
            c, i, j = (int(k) for k in bad[0])
            raise _error(
                key,
                source,
                f"{name} at cl[{c}], x = {float(out['x'][i])!r} m, z = {float(out['z'][j])!r} m "
                f"is {float(arr[c, i, j])!r}; allowed: finite values",
            )
        out[name] = arr
    for arr in out.values():
        arr.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class FlowTable:
    """A surveyed flow field: (u, w)/V over a rectilinear (x_A, z_A) grid and the aircraft's C_L.

    Aircraft axes from the door (x_A forward, z_A up), at the door's lateral station. Bilinear in
    (x_A, z_A), zero outside the grid's box; linear in C_L,A between the tabulated flight
    conditions and clamped at the ends (theory §4.4). Validated on construction.

    Parameters
    ----------
    x : ndarray, shape (nx,)
        x_A of the grid (m), strictly increasing, nx >= 2.
    z : ndarray, shape (nz,)
        z_A of the grid (m), strictly increasing, nz >= 2.
    cl : ndarray, shape (ncl,)
        The aircraft's lift coefficients C_L,A (1) of the flight conditions, strictly increasing;
        ``[nan]`` for a table of one flight condition without a C_L axis.
    u_over_v, w_over_v : ndarray, shape (ncl, nx, nz)
        The flow's x_A and z_A components over the airspeed (1); shape (nx, nz) is taken as
        (1, nx, nz).
    source : str or None, optional
        Where the table came from (a path), quoted in error messages.

    Raises
    ------
    ConfigError
        If an axis is not 1-D, too short (x and z need 2 points), not finite or not strictly
        increasing, or a value array has the wrong shape or a non-finite entry; the message
        names ``aircraft.flow_field.table``.
    """

    x: NDArray[np.float64]
    z: NDArray[np.float64]
    cl: NDArray[np.float64]
    u_over_v: NDArray[np.float64]
    w_over_v: NDArray[np.float64]
    source: str | None = None

    def __post_init__(self) -> None:
        """Validate and freeze the arrays (ConfigError, see the class docstring)."""
        arrays = _validated(
            TABLE_KEY,
            self.source,
            self.x,
            self.z,
            self.cl,
            self.u_over_v,
            self.w_over_v,
        )
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)

    @property
    def has_cl_axis(self) -> bool:
        """Whether the table has a C_L axis (``cl`` is not ``[nan]``)."""
        return not (self.cl.size == 1 and bool(np.isnan(self.cl[0])))


def _read_csv(path: Path, key: str) -> dict[str, Any]:
    """The axes and values of a CSV table of every grid point once (ConfigError naming key)."""
    import pandas as pd

    source = str(path)
    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (UnicodeDecodeError, ValueError, pd.errors.EmptyDataError) as exc:
        raise _error(
            key,
            source,
            f"not a readable CSV table with columns {', '.join(CSV_COLUMNS)}, nor NetCDF ({exc})",
        ) from exc
    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in CSV_COLUMNS if c not in frame.columns]
    if missing:
        raise _error(
            key,
            source,
            f"CSV columns are {list(frame.columns)!r} (missing {missing}); allowed: a CSV with "
            f"the columns {', '.join(CSV_COLUMNS)} and optionally cl, or NetCDF",
        )
    names = (("cl",) if "cl" in frame.columns else ()) + CSV_COLUMNS
    cols = {}
    for name in names:
        values = pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise _error(
                key,
                source,
                f"{name} in row {bad[0]} is {frame[name].iloc[bad[0]]!r}; allowed: finite numbers",
            )
        cols[name] = values
    cl = cols.get("cl", np.zeros(len(frame)))
    axes = [np.unique(cl), np.unique(cols["x_m"]), np.unique(cols["z_m"])]
    for name, ax in zip(("x_m", "z_m"), axes[1:], strict=True):
        if ax.size < 2:
            raise _error(
                key, source, f"{name} takes {ax.size} value(s); allowed: at least 2 grid points"
            )
    shape = tuple(ax.size for ax in axes)
    idx = [
        np.searchsorted(ax, v) for ax, v in zip(axes, (cl, cols["x_m"], cols["z_m"]), strict=True)
    ]
    flat = np.ravel_multi_index(tuple(idx), shape)
    count = np.bincount(flat, minlength=int(np.prod(shape)))
    for what, where in (
        ("repeated", np.flatnonzero(count > 1)),
        ("missing", np.flatnonzero(count == 0)),
    ):
        if where.size:
            c, i, j = np.unravel_index(int(where[0]), shape)
            at = f"cl = {float(axes[0][c])!r}, " if "cl" in cols else ""
            raise _error(
                key,
                source,
                f"grid point ({at}x_m = {float(axes[1][i])!r}, z_m = {float(axes[2][j])!r}) is "
                f"{what}; allowed: every point of the grid of the distinct x_m, z_m"
                f"{', cl' if 'cl' in cols else ''} values exactly once ({len(frame)} rows for "
                f"{int(np.prod(shape))} points)",
            )
    values = {}
    for name in _VALUES:
        arr = np.empty(shape)
        arr.flat[flat] = cols[name]
        values[name] = arr
    return {
        "x": axes[1],
        "z": axes[2],
        "cl": axes[0] if "cl" in cols else np.array([np.nan]),
        **values,
    }


def _units(ds: Any, name: str, allowed: tuple[str, ...], key: str, source: str) -> None:
    units = ds[name].attrs.get("units")
    if units is None or str(units).strip().lower() not in allowed:
        raise _error(
            key,
            source,
            f"{name} has units {units!r}; allowed: {', '.join(repr(a) for a in allowed)}",
        )


def _read_netcdf(path: Path, key: str) -> dict[str, Any]:
    """The axes and values of a NetCDF table (ConfigError naming key)."""
    import xarray as xr

    source = str(path)
    try:
        ds = xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise _error(key, source, f"cannot be read as NetCDF ({exc})") from exc
    with ds:
        for name in ("x", "z"):
            if name not in ds.coords:
                raise _error(
                    key,
                    source,
                    f"NetCDF table has no coordinate {name!r}; allowed: u_over_v, w_over_v over "
                    "the coordinates x, z (m) and optionally cl",
                )
            _units(ds, name, _LENGTH_UNITS, key, source)
        has_cl = "cl" in ds.dims
        if has_cl and "units" in ds["cl"].attrs:
            _units(ds, "cl", ("1",), key, source)
        dims = ("cl", "x", "z") if has_cl else ("x", "z")
        out: dict[str, Any] = {
            "x": ds["x"].to_numpy(),
            "z": ds["z"].to_numpy(),
            "cl": ds["cl"].to_numpy() if has_cl else np.array([np.nan]),
        }
        for name in _VALUES:
            if name not in ds.data_vars:
                raise _error(
                    key,
                    source,
                    f"NetCDF table has no variable {name!r}; allowed: u_over_v, w_over_v over "
                    "the coordinates x, z (m) and optionally cl",
                )
            if set(ds[name].dims) != set(dims):
                raise _error(
                    key,
                    source,
                    f"variable {name} has dims {ds[name].dims}; allowed: {dims} (cl optional)",
                )
            _units(ds, name, ("1",), key, source)
            out[name] = ds[name].transpose(*dims).to_numpy()
    return out


def load_flow_table(path: str | os.PathLike[str], key: str = TABLE_KEY) -> FlowTable:
    """Read a flow-field survey from CSV or NetCDF (theory §4.4).

    CSV: a header row naming the columns ``x_m, z_m, u_over_v, w_over_v`` (m, m, 1, 1) and
    optionally ``cl`` (the aircraft's lift coefficient, 1); lines starting with ``#`` are
    comments, extra columns are ignored. Every point of the grid spanned by the distinct
    ``x_m``, ``z_m`` (and ``cl``) values appears exactly once, in any order. NetCDF (recognised
    by its magic bytes, whatever the extension): variables ``u_over_v``, ``w_over_v`` (``units``
    ``1``) over the coordinates ``x``, ``z`` (``units`` ``m``) and optionally ``cl``.

    Parameters
    ----------
    path : str or os.PathLike
        The table file (config key ``aircraft.flow_field.table``).
    key : str, optional
        The config key that error messages name.

    Returns
    -------
    FlowTable
        The validated table (u, w)/V over (cl, x, z).

    Raises
    ------
    ConfigError
        If the file is missing or unreadable, a column, coordinate or variable is missing, has
        the wrong units or dims, a value is not finite, a grid point is missing or repeated,
        an axis is not strictly increasing or x or z has fewer than 2 points; the message
        names ``key`` and the path.
    """
    p = Path(path)
    if not p.is_file():
        raise _error(key, str(p), "file not found; allowed: an existing CSV or NetCDF file")
    columns = (_read_netcdf if _sniff_netcdf(p) else _read_csv)(p, key)
    arrays = _validated(key, str(p), **columns)
    return FlowTable(source=str(p), **arrays)


def write_flow_table(
    table: FlowTable, path: str | os.PathLike[str], digits: int = 8, comment: str | None = None
) -> Path:
    """Write a flow table as :func:`load_flow_table` reads it: CSV by a ``.csv`` suffix, else NetCDF.

    Parameters
    ----------
    table : FlowTable
        The table.
    path : str or os.PathLike
        The file to write (its folder must exist).
    digits : int, optional
        Significant digits of the CSV's values (NetCDF keeps float64). Default 8.
    comment : str, optional
        Lines added to the CSV's header comment (NetCDF: its ``comment`` attribute).

    Returns
    -------
    Path
        ``path``.
    """
    p = Path(path)
    cl = table.cl if table.has_cl_axis else None
    if p.suffix.lower() == ".csv":
        C, X, Z = np.meshgrid(table.cl, table.x, table.z, indexing="ij")
        cols = [X.ravel(), Z.ravel(), table.u_over_v.ravel(), table.w_over_v.ravel()]
        names = list(CSV_COLUMNS)
        if cl is not None:
            cols.insert(0, C.ravel())
            names.insert(0, "cl")
        header = (
            "# The aircraft's flow field at the door's station (theory §4.4): (u, w)/V in aircraft\n"
            "# axes over x_m, z_m (m from the door, x_A forward, z_A up)"
            + (" and the aircraft's lift coefficient cl" if cl is not None else "")
            + ".\n"
            + "".join(f"# {line}\n" for line in (comment or "").splitlines())
        )
        body = np.column_stack(cols)
        fmt = f"%.{int(digits)}g"
        lines = [",".join(fmt % v for v in row) for row in body]
        p.write_text(header + ",".join(names) + "\n" + "\n".join(lines) + "\n")
        return p
    import xarray as xr

    dims = ("cl", "x", "z") if cl is not None else ("x", "z")
    u = table.u_over_v if cl is not None else table.u_over_v[0]
    w = table.w_over_v if cl is not None else table.w_over_v[0]
    coords: dict[str, Any] = {
        "x": ("x", table.x, {"units": "m", "long_name": "x_A from the door, forward"}),
        "z": ("z", table.z, {"units": "m", "long_name": "z_A from the door, up"}),
    }
    if cl is not None:
        coords["cl"] = ("cl", cl, {"units": "1", "long_name": "the aircraft's lift coefficient"})
    ds = xr.Dataset(
        {
            "u_over_v": (dims, u, {"units": "1", "long_name": "flow along x_A over the airspeed"}),
            "w_over_v": (dims, w, {"units": "1", "long_name": "flow along z_A over the airspeed"}),
        },
        coords=coords,
        attrs={
            "title": "the aircraft's flow field at the door's station (stochsep theory §4.4)",
            **({"comment": comment} if comment else {}),
        },
    )
    ds.to_netcdf(p)
    return p


# --------------------------------------------------------------------------------------------
# The block of the globals
# --------------------------------------------------------------------------------------------


def flow_model(cfg: Mapping[str, Any]) -> int:
    """The layout's code of ``aircraft.flow_field.model`` (:data:`MODELS`; FLOW_NONE without)."""
    ff = cfg["aircraft"].get("flow_field") or {}
    return MODELS[ff.get("model", "none")]


def horseshoe_geometry(cfg: Mapping[str, Any]) -> dict[str, float]:
    """The horseshoe vortex of a loaded configuration (theory §4.4).

    Returns
    -------
    dict
        ``x_w``, ``z_w`` (the quarter chord, m from the door, aircraft axes), ``y_door`` (the
        door's station, m), ``vortex_span`` b' = pi b / 4 (m), ``core_radius`` r_c (m) and
        ``gamma_per_vcl`` = S_W / (2 b') (m): the circulation is V C_L,A times it (m^2/s).
    """
    ac = cfg["aircraft"]
    wing = ac["wing"]
    vortex_span = math.pi * float(wing["span"]) / 4.0
    return {
        "x_w": float(wing["quarter_chord"][0]),
        "z_w": float(wing["quarter_chord"][1]),
        "y_door": float(ac["door_station"]),
        "vortex_span": vortex_span,
        "core_radius": float(wing["core_radius"]),
        "gamma_per_vcl": float(ac["wing_area"]) / (2.0 * vortex_span),
    }


def flow_block(cfg: Mapping[str, Any], table: FlowTable | None = None) -> NDArray[np.float64]:
    """The flow field's block of the kernel's globals (:mod:`stochsep.core.layout`, ``FB_*``).

    Parameters
    ----------
    cfg : Mapping
        A loaded configuration (``aircraft.flow_field``, ``aircraft.wing``, ...).
    table : FlowTable, optional
        The survey of ``model: table``; loaded from ``aircraft.flow_field.table`` when None.

    Returns
    -------
    ndarray, shape (m,)
        ``none``: empty. ``horseshoe``: :data:`~stochsep.core.layout.NFB_HORSESHOE` floats,
        at ``FB_XW``, ``FB_ZW`` the quarter chord (m), ``FB_YD`` the door's station (m),
        ``FB_HALF`` b'/2 = pi b / 8 (m), ``FB_RC2`` r_c^2 (m^2), ``FB_GAMMA`` S_W / (2 b') (m).
        ``table``: nx, nz, ncl, then x (m), z (m), cl (0 for a table without a C_L axis, which
        the kernel does not read), u_over_v and w_over_v (each (ncl, nx, nz) in C order).
    """
    model = flow_model(cfg)
    if model == FLOW_HORSESHOE:
        h = horseshoe_geometry(cfg)
        block = np.zeros(NFB_HORSESHOE)
        block[FB_XW] = h["x_w"]
        block[FB_ZW] = h["z_w"]
        block[FB_YD] = h["y_door"]
        block[FB_HALF] = h["vortex_span"] / 2.0
        block[FB_RC2] = h["core_radius"] ** 2
        block[FB_GAMMA] = h["gamma_per_vcl"]
        return block
    if model == FLOW_TABLE:
        if table is None:
            table = load_flow_table(cfg["aircraft"]["flow_field"]["table"])
        head = np.zeros(NFB_TABLE_HEAD)
        head[FB_NX] = table.x.size
        head[FB_NZ] = table.z.size
        head[FB_NCL] = table.cl.size
        cl = table.cl if table.has_cl_axis else np.zeros(1)
        return np.concatenate(
            [head, table.x, table.z, cl, table.u_over_v.ravel(), table.w_over_v.ravel()]
        )
    return np.empty(0)


def with_flow(
    G_head: NDArray[np.float64], cfg: Mapping[str, Any], table: FlowTable | None = None
) -> NDArray[np.float64]:
    """The globals with the flow field's block appended and ``G_FLOW``, ``G_FLOW_AT`` set.

    Parameters
    ----------
    G_head : ndarray, shape (k,)
        The globals without the flow field (k >= NG: the head and any C_m table).
    cfg : Mapping
        A loaded configuration.
    table : FlowTable, optional
        The survey of ``model: table`` (:func:`flow_block`).

    Returns
    -------
    ndarray
        ``G_head`` itself for ``none`` (today's globals, bit for bit); else a new array of shape
        (k + m,) with the block at ``G[G_FLOW_AT] = k``.
    """
    if G_head.shape[0] < NG:
        raise ValueError(f"G_head has {G_head.shape[0]} entries; the globals' head has {NG}")
    model = flow_model(cfg)
    if model == FLOW_NONE:
        return G_head
    G = np.concatenate([G_head, flow_block(cfg, table)])
    G[G_FLOW] = float(model)
    G[G_FLOW_AT] = float(G_head.shape[0])
    return G


# --------------------------------------------------------------------------------------------
# The public contract
# --------------------------------------------------------------------------------------------


def _finite(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """``value`` as a float array; InputError naming ``name`` at its first non-finite entry."""
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        if arr.ndim == 0:
            raise InputError(f"{name} is {float(arr)!r}; a finite number is required")
        i = tuple(int(k) for k in np.argwhere(~np.isfinite(arr))[0])
        raise InputError(f"{name} at index {i} is {float(arr[i])!r}; a finite number is required")
    return arr


def _evaluate(
    G: NDArray[np.float64],
    x: NDArray[np.float64],
    z: NDArray[np.float64],
    airspeed: NDArray[np.float64],
    cla: NDArray[np.float64],
    pitch: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`stochsep.core.flow.flow_uw` over broadcast arrays; (u, w) of their shape (m/s)."""
    from stochsep.core.flow import flow_uw

    arrays = np.broadcast_arrays(x, z, airspeed, cla, pitch)
    shape = arrays[0].shape
    xa, za, v, c, a = (np.ascontiguousarray(arr, dtype=float).ravel() for arr in arrays)
    u, w = flow_uw(xa, za, v, c, np.cos(a), np.sin(a), G)
    return u.reshape(shape), w.reshape(shape)


def aircraft_flow(
    config: str | Path | Mapping[str, Any] | None,
    x: ArrayLike,
    z: ArrayLike,
    airspeed: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The aircraft's flow (u, w) at points of the door's station (theory §4.4).

    The configured ``aircraft.flow_field`` in level flight at each airspeed: the aircraft's
    lift coefficient C_L,A and attitude α_A are its trim (:func:`stochsep.trim.level_flight`,
    :func:`stochsep.trim.aircraft_cl`) at the config's mass and air density; the field is the
    kernel's own (:func:`stochsep.core.flow.flow_uw`).

    Parameters
    ----------
    config : path, mapping or loaded configuration, or None
        Study configuration (None: the defaults).
    x, z : float or array_like
        The points, m from the door in aircraft axes (x_A forward, z_A up).
    airspeed : float or array_like
        True airspeed V (m/s), > 0; broadcast with ``x`` and ``z``.

    Returns
    -------
    u, w : ndarray
        The flow's x_A and z_A components (m/s), of the broadcast shape; zeros for ``none``.

    Raises
    ------
    ConfigError
        If the configuration or its table is invalid.
    InputError
        If a point or airspeed is not finite, or an airspeed is not > 0.
    """
    cfg = load_config(config)
    xa = _finite(x, "x")
    za = _finite(z, "z")
    v = _finite(airspeed, "airspeed")
    if np.any(v <= 0.0):
        i = () if v.ndim == 0 else tuple(int(k) for k in np.argwhere(v <= 0.0)[0])
        where = "" if v.ndim == 0 else f" at index {i}"
        raise InputError(f"airspeed{where} is {float(v[i])!r} m/s; it must be > 0")
    shape = np.broadcast_shapes(xa.shape, za.shape, v.shape)
    if flow_model(cfg) == FLOW_NONE:
        return np.zeros(shape), np.zeros(shape)
    vb = np.broadcast_to(v, shape).ravel()
    trim = level_flight(vb, cfg, air_density(cfg["atmosphere"]))
    cla = aircraft_cl(trim, cfg).reshape(shape)
    pitch = np.asarray(trim.pitch, dtype=float).reshape(shape)
    G = with_flow(np.zeros(NG), cfg)
    return _evaluate(G, xa, za, v, cla, pitch)


def sample_horseshoe_table(
    cfg: str | Path | Mapping[str, Any] | None,
    x: ArrayLike,
    z: ArrayLike,
    cl: ArrayLike | None = None,
) -> FlowTable:
    """The horseshoe of a configuration sampled on a grid: a :class:`FlowTable` (theory §4.4).

    At a lift coefficient C_L,A the horseshoe's (u, w)/V does not depend on the airspeed: each
    flight condition is the configured wing at that C_L,A and its attitude α_A, the level-flight
    ``(C_L,A - cl0) / cl_alpha``, or ``aircraft.pitch_attitude`` when that is set.

    Parameters
    ----------
    cfg : Mapping, path or None
        A configuration; its ``aircraft.flow_field.model`` is ignored (the horseshoe is sampled).
    x, z : array_like, shapes (nx,), (nz,)
        The grid, m from the door in aircraft axes, strictly increasing.
    cl : array_like, shape (ncl,), optional
        The lift coefficients (1), strictly increasing; default three, from the trim C_L,A at
        the fastest to that at the slowest ``envelope.airspeed``.

    Returns
    -------
    FlowTable
        u_over_v, w_over_v of shape (ncl, nx, nz).
    """
    base = load_config(cfg)
    ac = base["aircraft"]
    hs = load_config({**base, "aircraft": {**ac, "flow_field": {"model": "horseshoe"}}})
    if cl is None:
        v = np.asarray(base["envelope"]["airspeed"], dtype=float)[::-1]
        trim = level_flight(v, base, air_density(base["atmosphere"]))
        lo, hi = aircraft_cl(trim, base)
        cl = np.linspace(float(lo), float(hi), 3)
    cls = _axis(TABLE_KEY, None, "cl", cl, 1)
    xs = _axis(TABLE_KEY, None, "x", x, 2)
    zs = _axis(TABLE_KEY, None, "z", z, 2)
    if ac.get("pitch_attitude") is not None:
        pitch = np.full_like(cls, math.radians(ac["pitch_attitude"]))
    else:
        pitch = (cls - ac["cl0"]) / ac["cl_alpha"]
    C, X, Z = np.meshgrid(cls, xs, zs, indexing="ij")
    A = np.broadcast_to(pitch[:, None, None], C.shape)
    u, w = _evaluate(with_flow(np.zeros(NG), hs), X, Z, np.ones_like(C), C, A)
    return FlowTable(x=xs, z=zs, cl=cls, u_over_v=u, w_over_v=w)
