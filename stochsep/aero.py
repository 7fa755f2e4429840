"""Aerodynamic coefficients of the store (theory §3).

Three coefficient models, all referred to the planform area ``S = L·D``:

* :func:`hoerner_coefficients` — Hoerner's crossflow model (the paper's Eq. 4), extended to any
  angle of attack through the normal force ``C_N = k sin α |sin α|``;
* :func:`cfd_paper_coefficients` — the paper's §4.2 CFD case as read in theory §3.3 **[choice]**:
  ``C_D = 1.2``, ``C_L = 0``;
* :class:`AeroTable` / :func:`load_table` — tabulated ``C_L(α)``, ``C_D(α)`` (CSV or NetCDF)
  with monotone PCHIP interpolation and no extrapolation; :func:`pchip_pieces` exposes the
  piecewise cubics so that a compiled kernel can evaluate the same interpolant.

Eqs. 14–15 (drag from a surface pressure distribution) are :func:`sectional_drag_coefficient`
and :func:`body_drag_coefficient`.

Angles are in radians unless a name ends in ``_deg``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator

from stochsep.errors import ConfigError, InputError

__all__ = [
    "CD_CFD_PAPER",
    "AeroTable",
    "MomentTable",
    "body_drag_coefficient",
    "cfd_paper_coefficients",
    "hoerner_coefficients",
    "load_moment_table",
    "load_table",
    "pchip_pieces",
    "sectional_drag_coefficient",
]

FloatOrArray = float | NDArray[np.float64]

CD_CFD_PAPER: float = 1.2
"""Drag coefficient of the ``cfd-paper`` model (Hoerner's experimental cylinder value)."""

TABLE_KEY = "aero.table"
MOMENT_TABLE_KEY = "aero.moment.table"
_ANGLE_UNITS = ("degree", "degrees", "deg")
_NETCDF_MAGIC = (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")
# Round-off allowed when a caller's radians land a hair outside the table (e.g. deg2rad(90)).
_RANGE_TOL_DEG = 1e-9


def _as_float_array(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """``value`` as a float array; InputError naming ``name`` if it is not finite."""
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr)
    if np.any(bad):
        where = "" if arr.ndim == 0 else f" at index {tuple(int(i) for i in np.argwhere(bad)[0])}"
        raise InputError(
            f"{name}{where} is {float(arr[bad].flat[0])!r}; a finite number is required"
        )
    return arr


def _scalar_or_array(arr: NDArray[np.float64]) -> FloatOrArray:
    return float(arr) if arr.ndim == 0 else arr


# --------------------------------------------------------------------------------------------
# Analytic models
# --------------------------------------------------------------------------------------------


def hoerner_coefficients(
    alpha: ArrayLike, *, k: float = 1.1, cd0: float = 0.02, delta_cd0: float = 0.24
) -> tuple[FloatOrArray, FloatOrArray]:
    """Hoerner's crossflow lift and drag coefficients of an inclined cylinder (Eq. 4).

    The crossflow normal force ``C_N = k sin α |sin α|`` is split into lift and drag:
    ``C_L = C_N cos α`` and ``C_D = k |sin α|³ + C_D0 + ΔC_D0``. On ``0 ≤ α ≤ π/2`` this is the
    paper's ``C_L = k sin²α cos α``, ``C_D = k sin³α + C_D0 + ΔC_D0``; the form holds for any α
    (``C_L`` odd, ``C_D`` even in α), as the ``pitch_attitude`` hold needs (theory §3.1).

    Parameters
    ----------
    alpha : float or array_like
        Angle of attack α (rad), any shape, any finite value.
    k : float, optional
        Crossflow drag coefficient of the cylinder section (1). Default 1.1.
    cd0 : float, optional
        Zero-lift (skin-friction) drag coefficient C_D0 (1). Default 0.02.
    delta_cd0 : float, optional
        End-effect drag increment ΔC_D0 (1). Default 0.24 (the paper's pick).

    Returns
    -------
    cl, cd : float or ndarray
        Lift and drag coefficients (1) referred to the planform area ``L·D``, shaped like
        ``alpha`` (floats for a scalar ``alpha``).

    Raises
    ------
    InputError
        If ``alpha`` has a non-finite entry.
    """
    a = _as_float_array(alpha, "alpha")
    s = np.sin(a)
    abs_s = np.abs(s)
    cn = k * s * abs_s
    cl = cn * np.cos(a)
    cd = k * (abs_s * abs_s * abs_s) + cd0 + delta_cd0
    return _scalar_or_array(cl), _scalar_or_array(cd)


def cfd_paper_coefficients(alpha: ArrayLike) -> tuple[FloatOrArray, FloatOrArray]:
    """The paper's §4.2 "CFD" model as read in theory §3.3 **[choice]**: C_D = 1.2, C_L = 0.

    Parameters
    ----------
    alpha : float or array_like
        Angle of attack α (rad); only its shape matters.

    Returns
    -------
    cl, cd : float or ndarray
        ``0`` and :data:`CD_CFD_PAPER` (1), shaped like ``alpha``.
    """
    a = _as_float_array(alpha, "alpha")
    return _scalar_or_array(np.zeros_like(a)), _scalar_or_array(np.full_like(a, CD_CFD_PAPER))


# --------------------------------------------------------------------------------------------
# Tabulated aerodynamics
# --------------------------------------------------------------------------------------------


def _table_error(source: str | None, message: str, key: str = TABLE_KEY) -> ConfigError:
    where = f" ({source})" if source else ""
    return ConfigError(f"{key}{where}: {message}")


def _validated_columns(
    source: str | None, key: str, columns: dict[str, ArrayLike]
) -> dict[str, NDArray[np.float64]]:
    """Read-only float copies of a table's columns, ``alpha_deg`` first, validated.

    At least 2 rows, 1-D columns of one length, finite values, ``alpha_deg`` strictly increasing
    within [-180, 180] degree. ConfigError naming ``key``, the source, the row and the value.
    """
    arrays = {}
    for name, value in columns.items():
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise _table_error(source, f"column {name} is not numeric ({exc})", key) from exc
        if arr.ndim != 1:
            raise _table_error(source, f"column {name} must be 1-D, got shape {arr.shape}", key)
        arrays[name] = arr
    n = arrays["alpha_deg"].size
    for name, arr in arrays.items():
        if arr.size != n:
            raise _table_error(source, f"column {name} has {arr.size} rows, alpha_deg has {n}", key)
    if n < 2:
        raise _table_error(source, f"the table has {n} row(s); at least 2 are required", key)
    for name, arr in arrays.items():
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise _table_error(
                source,
                f"{name} in row {bad[0]} is {float(arr[bad[0]])!r}; all values must be finite",
                key,
            )
    alpha = arrays["alpha_deg"]
    bad = np.flatnonzero(np.diff(alpha) <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise _table_error(
            source,
            f"alpha_deg must be strictly increasing; row {i + 1} ({float(alpha[i + 1])!r}) "
            f"follows row {i} ({float(alpha[i])!r})",
            key,
        )
    if alpha[0] < -180.0 or alpha[-1] > 180.0:
        raise _table_error(
            source,
            f"alpha_deg spans [{float(alpha[0])!r}, {float(alpha[-1])!r}]; "
            "allowed is [-180, 180] degree",
            key,
        )
    for arr in arrays.values():
        arr.setflags(write=False)
    return arrays


class _AlphaRange:
    """The angle-of-attack range of a table whose breakpoints are ``alpha_deg``."""

    alpha_deg: NDArray[np.float64]

    @property
    def alpha_range_deg(self) -> tuple[float, float]:
        """The table's angle-of-attack range (degree)."""
        return float(self.alpha_deg[0]), float(self.alpha_deg[-1])


@dataclass(frozen=True, eq=False)
class AeroTable(_AlphaRange):
    """Tabulated lift and drag coefficients with monotone (PCHIP) interpolation.

    Validated on construction: at least 2 rows, strictly increasing finite α within
    ``[-180, 180]`` degrees, finite ``cl`` and ``cd``, ``cd ≥ 0``.

    Parameters
    ----------
    alpha_deg : ndarray, shape (n,)
        Angle-of-attack breakpoints (degree), strictly increasing.
    cl, cd : ndarray, shape (n,)
        Lift and drag coefficients (1) at ``alpha_deg``, referred to the planform area.
    source : str or None, optional
        Where the table came from (a path), quoted in error messages.

    Raises
    ------
    ConfigError
        If the table is invalid; the message names ``aero.table``, the source, the row and
        the bad value.
    """

    alpha_deg: NDArray[np.float64]
    cl: NDArray[np.float64]
    cd: NDArray[np.float64]
    source: str | None = None
    _cl_interp: PchipInterpolator = field(init=False, repr=False)
    _cd_interp: PchipInterpolator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        """Validate the columns, freeze them as read-only float arrays and build the interpolants.

        Raises
        ------
        ConfigError
            If the table is invalid (see the class docstring).
        """
        arrays = _validated_columns(
            self.source, TABLE_KEY, {n: getattr(self, n) for n in ("alpha_deg", "cl", "cd")}
        )
        alpha = arrays["alpha_deg"]
        bad = np.flatnonzero(arrays["cd"] < 0.0)
        if bad.size:
            raise _table_error(
                self.source,
                f"cd in row {bad[0]} is {float(arrays['cd'][bad[0]])!r}; cd must be >= 0",
            )
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)
        alpha_rad = np.deg2rad(alpha)
        object.__setattr__(self, "_cl_interp", PchipInterpolator(alpha_rad, arrays["cl"]))
        object.__setattr__(self, "_cd_interp", PchipInterpolator(alpha_rad, arrays["cd"]))

    def coefficients(self, alpha_rad: ArrayLike) -> tuple[FloatOrArray, FloatOrArray]:
        """Interpolated lift and drag coefficients.

        Parameters
        ----------
        alpha_rad : float or array_like
            Angle of attack α (rad), any shape, within the table's range.

        Returns
        -------
        cl, cd : float or ndarray
            Coefficients (1) shaped like ``alpha_rad`` (floats for a scalar input).

        Raises
        ------
        InputError
            If an α is not finite or outside the table's range (no extrapolation); the
            message names ``alpha``, the value and the range.
        """
        a = _as_float_array(alpha_rad, "alpha")
        a_deg = np.rad2deg(a)
        lo, hi = self.alpha_range_deg
        bad = (a_deg < lo - _RANGE_TOL_DEG) | (a_deg > hi + _RANGE_TOL_DEG)
        if np.any(bad):
            where = "" if a.ndim == 0 else f" at index {tuple(int(i) for i in np.argwhere(bad)[0])}"
            value = float(a[bad].flat[0])
            raise InputError(
                f"alpha{where} is {value!r} rad ({math.degrees(value):.6g} degree), outside "
                f"the aerodynamic table's range [{lo:g}, {hi:g}] degree"
                + (f" ({self.source})" if self.source else "")
                + "; tabulated coefficients are not extrapolated"
            )
        x = np.clip(a, self._cl_interp.x[0], self._cl_interp.x[-1])
        cl = self._cl_interp(x)
        cd = self._cd_interp(x)
        return _scalar_or_array(np.asarray(cl)), _scalar_or_array(np.asarray(cd))


def pchip_pieces(
    table: AeroTable,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Piecewise-cubic coefficients of the table's PCHIP interpolants, α in radians.

    On interval ``i`` (``breaks[i] ≤ x ≤ breaks[i+1]``) the interpolant is
    ``value(x) = Σ_m c[m, i] (x − breaks[i])^(3−m)``, m = 0…3 (``PchipInterpolator.c``
    layout), so a compiled kernel evaluates exactly what :meth:`AeroTable.coefficients` does.

    Parameters
    ----------
    table : AeroTable
        The tabulated coefficients.

    Returns
    -------
    breaks_rad : ndarray, shape (n,)
        Breakpoints α (rad).
    cl_coef, cd_coef : ndarray, shape (4, n - 1)
        Polynomial coefficients of C_L and C_D (highest power first; units 1/rad^(3−m)).
    """
    breaks = np.array(table._cl_interp.x, dtype=float)
    return breaks, np.array(table._cl_interp.c, dtype=float), np.array(table._cd_interp.c)


def _sniff_netcdf(path: Path) -> bool:
    with path.open("rb") as fh:
        head = fh.read(8)
    return any(head.startswith(magic) for magic in _NETCDF_MAGIC)


def _read_csv(path: Path, key: str, names: tuple[str, ...]) -> dict[str, NDArray[np.float64]]:
    """Columns ``alpha_deg`` and ``names`` of a CSV table (ConfigError naming ``key``)."""
    import pandas as pd

    source = str(path)
    wanted = ("alpha_deg", *names)
    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (UnicodeDecodeError, ValueError, pd.errors.EmptyDataError) as exc:
        raise _table_error(
            source,
            f"not a readable CSV table with columns {', '.join(wanted)}, nor NetCDF ({exc})",
            key,
        ) from exc
    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in wanted if c not in frame.columns]
    if missing:
        raise _table_error(
            source,
            f"CSV columns are {list(frame.columns)!r}; required are {', '.join(wanted)} "
            f"(missing {missing}); the file is neither such a CSV nor NetCDF",
            key,
        )
    columns = {}
    for name in wanted:
        values = pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(np.isnan(values) & frame[name].notna().to_numpy())
        if bad.size:
            raise _table_error(
                source, f"{name} in row {bad[0]} is {frame[name].iloc[bad[0]]!r}; not a number", key
            )
        columns[name] = values
    return columns


def _read_netcdf(path: Path, key: str, names: tuple[str, ...]) -> dict[str, NDArray[np.float64]]:
    """Variables ``names`` over the coordinate ``alpha`` (degree) of a NetCDF table."""
    import xarray as xr

    source = str(path)
    try:
        ds = xr.open_dataset(path)
    except (OSError, ValueError) as exc:
        raise _table_error(source, f"cannot be read as NetCDF ({exc})", key) from exc
    with ds:
        if "alpha" not in ds.coords:
            raise _table_error(source, "NetCDF table has no coordinate 'alpha' (degree)", key)
        units = str(ds["alpha"].attrs.get("units", "")).strip().lower()
        if units not in _ANGLE_UNITS:
            raise _table_error(
                source,
                f"coordinate alpha has units {ds['alpha'].attrs.get('units')!r}; "
                f"allowed are {', '.join(_ANGLE_UNITS)}",
                key,
            )
        columns = {"alpha_deg": ds["alpha"].to_numpy()}
        for name in names:
            if name not in ds.data_vars:
                raise _table_error(source, f"NetCDF table has no variable {name!r}", key)
            if ds[name].dims != ("alpha",):
                raise _table_error(
                    source, f"variable {name} has dims {ds[name].dims}; required is ('alpha',)", key
                )
            columns[name] = ds[name].to_numpy()
    return columns


def _read_table(
    path: str | os.PathLike[str], key: str, names: tuple[str, ...]
) -> tuple[str, dict[str, NDArray[np.float64]]]:
    """The source and the columns of a CSV or NetCDF table file (ConfigError naming ``key``)."""
    p = Path(path)
    if not p.is_file():
        raise _table_error(str(p), "file not found", key)
    read = _read_netcdf if _sniff_netcdf(p) else _read_csv
    return str(p), read(p, key, names)


def load_table(path: str | os.PathLike[str]) -> AeroTable:
    """Read an aerodynamic table from CSV or NetCDF.

    CSV: a header row naming the columns ``alpha_deg, cl, cd`` (degree, 1, 1; extra columns
    are ignored), lines starting with ``#`` are comments. NetCDF (recognised by its magic
    bytes, whatever the extension): variables ``cl``, ``cd`` over the coordinate ``alpha``
    whose ``units`` attribute is ``degree``, ``degrees`` or ``deg``.

    Parameters
    ----------
    path : str or os.PathLike
        The table file (config key ``aero.table``).

    Returns
    -------
    AeroTable
        The validated table.

    Raises
    ------
    ConfigError
        If the file is missing, is neither a readable CSV nor NetCDF table, or fails
        validation (see :class:`AeroTable`); the message names ``aero.table`` and the path.
    """
    source, columns = _read_table(path, TABLE_KEY, ("cl", "cd"))
    return AeroTable(source=source, **columns)


@dataclass(frozen=True, eq=False)
class MomentTable(_AlphaRange):
    """A tabulated pitching-moment coefficient C_m(alpha) about the CG, PCHIP-interpolated.

    The coefficient is referred to the planform area S = L D and the length L, as the
    model's moment (theory §4.2): ``I_yy q' = 1/2 rho |w|^2 S L [C_m(alpha) + C_mq q L /
    (2 |w|)]``, positive nose up (towards larger alpha). Validated on construction as
    :class:`AeroTable` (at least 2 rows, strictly increasing finite alpha within [-180, 180]
    degree, finite ``cm``).

    Parameters
    ----------
    alpha_deg : ndarray, shape (n,)
        Angle-of-attack breakpoints (degree), strictly increasing.
    cm : ndarray, shape (n,)
        Pitching-moment coefficient (1) at ``alpha_deg``.
    source : str or None, optional
        Where the table came from (a path), quoted in error messages.

    Raises
    ------
    ConfigError
        If the table is invalid; the message names ``aero.moment.table``, the source, the
        row and the bad value.
    """

    alpha_deg: NDArray[np.float64]
    cm: NDArray[np.float64]
    source: str | None = None
    _interp: PchipInterpolator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        """Validate and freeze the columns (ConfigError, see above); build the interpolant."""
        arrays = _validated_columns(
            self.source, MOMENT_TABLE_KEY, {"alpha_deg": self.alpha_deg, "cm": self.cm}
        )
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)
        alpha_rad = np.deg2rad(arrays["alpha_deg"])
        object.__setattr__(self, "_interp", PchipInterpolator(alpha_rad, arrays["cm"]))

    def coefficient(self, alpha_rad: ArrayLike) -> FloatOrArray:
        """C_m (1) at ``alpha_rad`` (rad, any shape), clamped to the table's range.

        The kernel clamps the same way and flags the trajectory
        (:data:`stochsep.core.layout.FLAG_CM_TABLE`), which :func:`stochsep.evaluate` reports.
        """
        a = _as_float_array(alpha_rad, "alpha")
        x = np.clip(a, self._interp.x[0], self._interp.x[-1])
        return _scalar_or_array(np.asarray(self._interp(x)))

    def pieces(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Breakpoints (rad, shape (n,)) and PCHIP coefficients (shape (4, n - 1)).

        The layout of :func:`pchip_pieces`: the kernel evaluates exactly :meth:`coefficient`.
        """
        return np.array(self._interp.x, dtype=float), np.array(self._interp.c, dtype=float)


def load_moment_table(path: str | os.PathLike[str]) -> MomentTable:
    """Read a pitching-moment table from CSV (``alpha_deg, cm``) or NetCDF (``cm`` over alpha).

    The formats of :func:`load_table` with the column ``cm`` (1) instead of ``cl, cd``.

    Parameters
    ----------
    path : str or os.PathLike
        The table file (config key ``aero.moment.table``).

    Returns
    -------
    MomentTable
        The validated table.

    Raises
    ------
    ConfigError
        If the file is missing, unreadable or invalid; the message names
        ``aero.moment.table`` and the path.
    """
    source, columns = _read_table(path, MOMENT_TABLE_KEY, ("cm",))
    return MomentTable(source=source, **columns)


# --------------------------------------------------------------------------------------------
# Eqs. 14-15: drag from surface pressures
# --------------------------------------------------------------------------------------------


def sectional_drag_coefficient(
    beta: ArrayLike,
    p: ArrayLike,
    *,
    q: float,
    radius: float,
    beta_from: Literal["windward", "leeward"] = "windward",
) -> float:
    """Sectional pressure-drag coefficient of a circular section (the paper's Eq. 14).

    Sign convention **[choice]**: by default β is measured from the *windward* stagnation
    point (β = 0 faces the oncoming flow), the usual convention of experimental and CFD
    pressure data. The outward normal there is ``(−cos β, sin β)`` in a frame whose x points
    downstream, so the pressure force along the flow is

    ``C_d = +∫₀^{2π} p cos β R dβ / (q · 2R) = (1/2q) ∫₀^{2π} p cos β dβ``,

    positive when the front pressure exceeds the back's. The paper (after Bertin) prints a
    minus sign: that form holds for β measured from the *leeward* (downstream) point,
    available here as ``beta_from="leeward"``. The paper's integrand also lacks the arc
    element's R (``ds = R dβ``), without which C_d would not be dimensionless; R cancels.

    A uniform pressure integrates to zero over the closed section, so ``p`` may be absolute
    or gauge (``p − p∞``) pressure, or ``q·C_p``.

    Parameters
    ----------
    beta : array_like, shape (n,)
        Circumferential angles β (rad), strictly increasing, covering the full circle: either
        ``n`` points on ``[β₀, β₀ + 2π)`` (the closing point is added periodically) or
        including the endpoint ``β₀ + 2π``. Non-uniform spacing is accepted.
    p : array_like, shape (n,)
        Surface static pressure at ``beta`` (Pa).
    q : float
        Free-stream dynamic pressure (Pa), > 0.
    radius : float
        Local section radius R (m), > 0 (it cancels; checked for consistency).
    beta_from : {"windward", "leeward"}, optional
        Where β = 0 is. Default ``"windward"``.

    Returns
    -------
    float
        Sectional drag coefficient C_d (1), referred to the section's diameter 2R.

    Raises
    ------
    InputError
        If arrays are not 1-D of equal length ≥ 3, contain non-finite values, ``beta`` is
        not strictly increasing or does not cover the circle, or ``q``/``radius`` ≤ 0.
    """
    b = _as_float_array(beta, "beta")
    pr = _as_float_array(p, "p")
    if b.ndim != 1 or pr.shape != b.shape or b.size < 3:
        raise InputError(
            f"beta and p must be 1-D arrays of equal length >= 3; got shapes {b.shape} and "
            f"{pr.shape}"
        )
    for name, value in (("q", q), ("radius", radius)):
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(f"{name} is {value!r}; a finite value > 0 is required")
    if beta_from not in ("windward", "leeward"):
        raise InputError(f"beta_from is {beta_from!r}; allowed are 'windward', 'leeward'")
    steps = np.diff(b)
    if np.any(steps <= 0.0):
        i = int(np.flatnonzero(steps <= 0.0)[0])
        raise InputError(f"beta must be strictly increasing; beta[{i + 1}] <= beta[{i}]")
    two_pi = 2.0 * math.pi
    span = b[-1] - b[0]
    if math.isclose(span, two_pi, rel_tol=1e-9):
        closed_b, closed_p = b, pr
    elif span < two_pi:
        gap = two_pi - span
        if gap > 1.5 * steps.max():
            raise InputError(
                f"beta spans {float(span)!r} rad, leaving a gap of {float(gap)!r} rad "
                "larger than its sampling step; the samples must cover the full circle [0, 2π)"
            )
        closed_b = np.append(b, b[0] + two_pi)
        closed_p = np.append(pr, pr[0])
    else:
        raise InputError(f"beta spans {float(span)!r} rad; at most one turn (2π) is allowed")
    integral = float(np.trapezoid(closed_p * np.cos(closed_b) * radius, closed_b))
    sign = 1.0 if beta_from == "windward" else -1.0
    return sign * integral / (q * 2.0 * radius)


def body_drag_coefficient(x: ArrayLike, cd: ArrayLike) -> float:
    """Body drag coefficient from sectional ones (the paper's Eq. 15): ``C_D = ∫₀¹ C_d dx``.

    Trapezoidal rule over the normalised body axis.

    Parameters
    ----------
    x : array_like, shape (n,)
        Normalised axial stations x/L (1), strictly increasing from 0 to 1.
    cd : array_like, shape (n,)
        Sectional drag coefficients C_d (1) at ``x``.

    Returns
    -------
    float
        Body drag coefficient C_D (1).

    Raises
    ------
    InputError
        If the arrays are not 1-D of equal length ≥ 2, contain non-finite values, or ``x``
        is not strictly increasing from 0 to 1.
    """
    xs = _as_float_array(x, "x")
    c = _as_float_array(cd, "cd")
    if xs.ndim != 1 or c.shape != xs.shape or xs.size < 2:
        raise InputError(
            f"x and cd must be 1-D arrays of equal length >= 2; got shapes {xs.shape} and {c.shape}"
        )
    if np.any(np.diff(xs) <= 0.0):
        raise InputError("x must be strictly increasing")
    if abs(xs[0]) > 1e-9 or abs(xs[-1] - 1.0) > 1e-9:
        raise InputError(
            f"x spans [{float(xs[0])!r}, {float(xs[-1])!r}]; it must span the normalised "
            "body axis [0, 1]"
        )
    return float(np.trapezoid(c, xs))
