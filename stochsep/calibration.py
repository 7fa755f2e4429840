"""Calibration of one numeric config key to a target impact probability.

A coarse scan over ``calibrate.bracket`` first proves P monotone there (so the root found is the
bracket's only one and the output says which branch it is on), then bisection fits the key and
a five-point stencil estimates P'' at the fit.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from stochsep.config import get_key, load_config, set_key
from stochsep.engine import evaluate
from stochsep.errors import ConfigError

__all__ = [
    "FD_OFFSETS",
    "N_SCAN",
    "calibrate",
    "curvature",
    "envelope_grid_samples",
    "grid_weights",
    "impact_probability",
    "second_derivative",
]

_UNITS = {
    "aircraft.tail.height": "m",
    "aircraft.tail.thickness": "m",
    "aircraft.mass": "kg",
    "aircraft.cl0": "1",
    "aircraft.pitch_attitude": "degree",
    "atmosphere.density": "kg m-3",
}


def envelope_grid_samples(
    cfg: Mapping[str, Any], store: str, level: str, n_airspeed: int, n_alpha: int
) -> xr.Dataset:
    """A full-factorial grid over the envelope for one store and level (one realisation)."""
    env = cfg["envelope"]
    st = cfg["stores"][store]
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]
    V, A = np.meshgrid(
        np.linspace(v0, v1, n_airspeed),
        np.linspace(a0, a1, n_alpha),
        indexing="ij",
    )
    n = V.size
    return xr.Dataset(
        {
            "mass": ("sample", np.full(n, float(st["mass"]))),
            "length": ("sample", np.full(n, float(st["length"]))),
            "diameter": ("sample", np.full(n, float(st["diameter"]))),
            "airspeed": ("sample", V.ravel()),
            "alpha": ("sample", A.ravel()),
            "turbulence": ("sample", np.full(n, level)),
            "store": ("sample", np.full(n, store)),
        },
        coords={"sample": np.arange(n)},
    )


def impact_probability(
    cfg: Mapping[str, Any],
    samples: xr.Dataset,
    threads: int | None = None,
    weights: np.ndarray | None = None,
) -> float:
    """Envelope impact probability of ``samples`` under ``cfg``.

    With ``weights`` (one per sample, summing to 1, e.g. the trapezoid weights of
    :func:`envelope_grid_samples`' grid) the weighted sum of the impact indicator, the
    quadrature of theory §7.1; without, the fraction of impacting samples.
    """
    hit = evaluate(samples, cfg, threads=threads)["impact"].values.astype(float)
    return float(hit.mean() if weights is None else np.dot(weights, hit))


def grid_weights(cfg: Mapping[str, Any]) -> np.ndarray:
    """Trapezoid weights of the calibration grid, in :func:`envelope_grid_samples` order."""
    from stochsep.quadrature import trapezoid_weights

    grid = cfg["calibrate"]["grid"] or cfg["envelope"]["grid"]
    return trapezoid_weights(grid["airspeed"], grid["alpha"]).ravel()


#: Heights (key values) of the coarse scan over the bracket before bisecting.
N_SCAN = 13

#: Stencil offsets (in steps) of the second-derivative estimate around the fitted value.
FD_OFFSETS = np.arange(-2, 3)


def _power_units(units: str, power: int) -> str:
    """UDUNITS-style units of a derivative: ``m`` -> ``m-2``; dimensionless stays ``1``."""
    if units in ("", "1"):
        return "1"
    return f"{units}{power}"


def second_derivative(values: np.ndarray, step: float) -> float:
    """P'' at the centre of five equally spaced samples, by a least-squares parabola.

    With samples P_k at x0 + k h, k = -2..2, the fitted parabola's curvature is
    ``P'' = sum((k**2 - 2) P_k) / (7 h**2)``: a central difference that is exact for
    quadratics and, on a step function such as a grid's impact fraction, damps the steps far
    better than the 3-point ``(P_1 - 2 P_0 + P_-1) / h**2`` (noise gain 0.53 against 2.45).
    """
    k = FD_OFFSETS.astype(float)
    return float(np.sum((k**2 - 2.0) * np.asarray(values, float)) / (7.0 * step**2))


def curvature(
    config: Mapping[str, Any],
    store: str,
    *,
    value: float,
    step: float,
    key: str = "aircraft.tail.height",
    level: str = "none",
    threads: int | None = None,
) -> float:
    """P''(value): the second derivative of a store's envelope impact probability.

    It is taken with respect to a config key, by :func:`second_derivative` on the calibration
    grid.

    Parameters
    ----------
    config : Mapping
        Study configuration.
    store : str
        Store name.
    value, step : float
        Centre and spacing of the five-point stencil (key units).
    key : str
        Numeric dotted config key (default the tail height, m).
    level : str
        Turbulence level of the envelope evaluation.

    Returns
    -------
    float
        P'' in 1 / (key units)², e.g. m-2.
    """
    cfg = load_config(config)
    grid = cfg["calibrate"]["grid"] or cfg["envelope"]["grid"]
    samples = envelope_grid_samples(cfg, store, level, grid["airspeed"], grid["alpha"])
    weights = grid_weights(cfg)
    p = [
        impact_probability(
            load_config(set_key(cfg, key, float(value + k * step))), samples, threads, weights
        )
        for k in FD_OFFSETS
    ]
    return second_derivative(np.array(p), step)


def _scan_text(h: np.ndarray, p: np.ndarray, units: str) -> str:
    return ", ".join(f"{x:+.3f} {units}: {y:.4f}".strip() for x, y in zip(h, p, strict=True))


def calibrate(
    config: Mapping[str, Any] | None = None,
    *,
    key: str | None = None,
    target: float | None = None,
    store: str | None = None,
    level: str | None = None,
    bracket: tuple[float, float] | None = None,
    tolerance: float | None = None,
    threads: int | None = None,
    n_scan: int = N_SCAN,
    fd_step: float | None = None,
) -> xr.Dataset:
    """Fit ``key`` so that the envelope impact probability of ``store`` equals ``target``.

    Defaults come from the config's ``calibrate`` section (key ``aircraft.tail.height``,
    target 0.1943 = the paper's store I without turbulence, the study's envelope grid).

    The probability is not monotone in every key: P(tail height) of store I peaks near
    -2.8 m, so the target has a second root below -4 m. The fitted root is the one inside
    ``calibrate.bracket``, and only where P is monotone there:

    1. **Scan**: P at ``n_scan`` equally spaced values over the bracket (ends included). If
       the scan is not monotone (non-strictly: equal neighbours are allowed, the grid's P is a
       step function), or its ends do not enclose the target, a ConfigError shows the scan.
    2. **Bisection** from the two neighbouring scan values that enclose the target, until
       the bracket is narrower than ``tolerance``.
    3. **Curvature**: P'' at the fitted value from five values ``fitted + k * fd_step``,
       k = -2..2 (:func:`second_derivative`), for the curvature argument
       ΔP ≈ ½ σ² P''. ``fd_step`` defaults to the scan spacing, (hi - lo) / (n_scan - 1).

    Each P is one evaluation of the envelope grid (the key is a scalar of the config, so
    values cannot share a batched call).

    Returns
    -------
    xarray.Dataset
        * dim ``iteration``: ``value`` (the key's value) and ``impact_probability`` of the
          bisection; the first two are the enclosing scan values.
        * dim ``scan`` (coordinate: the key's values, increasing): ``scan_impact_probability``.
        * dim ``stencil`` (coordinate: the key's values ``fitted + k * fd_step``):
          ``stencil_impact_probability``.
        * scalars ``d2p_dh2`` (P'' at the fitted value; key units to the power -2, m-2 for
          the tail height) and ``d2p_dh2_resolution`` (bound of its error from the grid's
          probability steps of 1/N: 8 / (7 N fd_step**2)).
        * attributes ``key``, ``target``, ``fitted_value``, ``fitted_probability``,
          ``configured_value`` (the key's value in the config), ``store``, ``level``,
          ``tolerance``, ``grid``, ``units``, ``bracket`` ([lo, hi]),
          ``monotone_over_bracket`` (1), ``branch`` ('decreasing' or 'increasing': how P
          varies with the key over the bracket), ``branch_description``, ``n_scan``,
          ``fd_step``.

    Raises
    ------
    ConfigError
        If P is not monotone over the bracket, or the bracket does not enclose the target;
        the message names ``calibrate.bracket`` and lists the scan.
    """
    cfg = load_config(config)
    c = cfg["calibrate"]
    key = key or c["key"]
    target = c["target"] if target is None else target
    store = store or c["store"]
    level = level or c["level"]
    lo, hi = (float(x) for x in (bracket or c["bracket"]))
    tol = tolerance or c["tolerance"]
    if store not in cfg["stores"]:
        raise ConfigError(
            f"config key 'calibrate.store': {store!r} is not one of the stores {list(cfg['stores'])}"
        )
    if not lo < hi:
        raise ConfigError(f"config key 'calibrate.bracket': [{lo}, {hi}] must be increasing")
    if n_scan < 3:
        raise ConfigError(f"calibrate: n_scan = {n_scan}; at least 3 scan points are needed")
    grid = c["grid"] or cfg["envelope"]["grid"]
    samples = envelope_grid_samples(cfg, store, level, grid["airspeed"], grid["alpha"])
    configured = get_key(cfg, key)
    if configured is None and key == "aircraft.tail.height":
        configured = cfg["aircraft"]["tail"]["leading_edge"][1]
    units = _UNITS.get(key, "")

    weights = grid_weights(cfg)

    def prob(x: float) -> float:
        return impact_probability(
            load_config(set_key(cfg, key, float(x))), samples, threads, weights
        )

    # 1. scan
    h_scan = np.linspace(lo, hi, n_scan)
    p_scan = np.array([prob(x) for x in h_scan])
    d = np.diff(p_scan)
    increasing, decreasing = bool((d >= 0).all()), bool((d <= 0).all())
    scan = _scan_text(h_scan, p_scan, units)
    what = f"the envelope impact probability P of store {store} ({level})"
    if not (increasing or decreasing):
        i = int(np.argmax(p_scan))
        raise ConfigError(
            f"config key 'calibrate.bracket': {what} is not monotone in {key} over "
            f"[{lo}, {hi}] (largest {p_scan[i]:.4f} at {h_scan[i]:+.3f}), so the target "
            f"{target:.4f} may have more than one root there; choose a bracket on one side of "
            f"the extremum. Scan ({key}: P): {scan}"
        )
    if (p_scan[0] - target) * (p_scan[-1] - target) > 0:
        raise ConfigError(
            f"config key 'calibrate.bracket': [{lo}, {hi}] gives impact probabilities "
            f"{p_scan[0]:.4f} and {p_scan[-1]:.4f}, which do not enclose the target "
            f"{target:.4f}. Scan ({key}: P): {scan}"
        )
    branch = "increasing" if not decreasing else "decreasing"

    # 2. bisection inside the scan interval that encloses the target
    j = int(np.flatnonzero((p_scan[:-1] - target) * (p_scan[1:] - target) <= 0)[0])
    values: list[float] = [float(h_scan[j]), float(h_scan[j + 1])]
    probs: list[float] = [float(p_scan[j]), float(p_scan[j + 1])]
    a, b = values
    f_a, f_b = probs[0] - target, probs[1] - target
    while b - a > tol and f_a != 0 and f_b != 0:
        mid = 0.5 * (a + b)
        p_mid = prob(mid)
        values.append(mid)
        probs.append(p_mid)
        f_mid = p_mid - target
        if f_mid == 0:
            a = b = mid
            f_a = f_b = 0.0
            break
        if (f_mid < 0) == (f_a < 0):
            a, f_a = mid, f_mid
        else:
            b, f_b = mid, f_mid
    # report the iterate closest to the target among the final bracket ends
    fitted = a if abs(f_a) <= abs(f_b) else b
    p_fitted = probs[values.index(fitted)]

    # 3. curvature at the fitted value
    step = float(fd_step) if fd_step is not None else (hi - lo) / (n_scan - 1)
    h_st = fitted + step * FD_OFFSETS
    p_st = np.array(
        [p_fitted if k == 0 else prob(x) for k, x in zip(FD_OFFSETS, h_st, strict=True)]
    )
    d2 = second_derivative(p_st, step)
    n_grid = samples.sizes["sample"]
    d2_units = _power_units(units, -2)
    key_attrs = {"units": units or "1", "long_name": key}
    p_name = f"envelope impact probability of store {store}, {level}"
    ds = xr.Dataset(
        {
            "value": ("iteration", np.array(values), dict(key_attrs)),
            "impact_probability": (
                "iteration",
                np.array(probs),
                {"units": "1", "long_name": p_name},
            ),
            "scan_impact_probability": (
                "scan",
                p_scan,
                {"units": "1", "long_name": f"{p_name}, coarse scan over the bracket"},
            ),
            "stencil_impact_probability": (
                "stencil",
                p_st,
                {"units": "1", "long_name": f"{p_name}, second-derivative stencil"},
            ),
            "d2p_dh2": (
                (),
                d2,
                {
                    "units": d2_units,
                    "long_name": f"second derivative of the {p_name} with respect to {key} "
                    "at the fitted value",
                    "comment": "least-squares parabola through the five stencil values, "
                    "sum((k^2 - 2) P_k) / (7 fd_step^2), k = -2..2",
                },
            ),
            "d2p_dh2_resolution": (
                (),
                8.0 / (7.0 * n_grid * step**2),
                {
                    "units": d2_units,
                    "long_name": "bound of the error of d2p_dh2 from the grid's probability "
                    "steps of 1/N",
                },
            ),
        },
        coords={
            "iteration": (
                "iteration",
                np.arange(len(values)),
                {"long_name": "bisection iteration"},
            ),
            "scan": ("scan", h_scan, {"units": units or "1", "long_name": f"{key} (scan)"}),
            "stencil": (
                "stencil",
                h_st,
                {"units": units or "1", "long_name": f"{key} (second-derivative stencil)"},
            ),
        },
    )
    ds.attrs.update(
        {
            "key": key,
            "target": float(target),
            "fitted_value": float(fitted),
            "fitted_probability": float(p_fitted),
            "configured_value": float(configured),
            "store": store,
            "level": level,
            "tolerance": float(tol),
            "grid": f"{grid['airspeed']} x {grid['alpha']}",
            "units": units,
            "bracket": np.array([lo, hi]),
            "monotone_over_bracket": 1,
            "branch": branch,
            "branch_description": (
                f"the root inside calibrate.bracket [{lo}, {hi}], over which P {branch[:-3]}es "
                f"monotonically with {key} (scan of {n_scan} values)"
            ),
            "n_scan": int(n_scan),
            "fd_step": step,
        }
    )
    return ds
