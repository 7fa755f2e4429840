"""Envelope probabilities as integrals, with errors that say what they are (MODEL §8).

The envelope impact probability is P = ∫∫ P(V, α) dF(V, α): the integral of the impact
indicator (averaged over the turbulence realisations at each point) over the envelope's
distribution, uniform over the airspeed × α_B rectangle.

* A **grid** design is a quadrature: the trapezoid rule in each axis (weights ½, 1, …, 1, ½
  over the closed grid, normalised to 1). An unweighted mean over a closed grid counts the
  edge rows and columns as fully as interior points.
* A **random** design (lhs, sobol, halton, random) is a sample mean: equal weights.

Errors:

* **Discretisation** (deterministic cells, and the grid part of every cell): the difference
  between the estimate on the grid and on the grid of every other point (step 2h), the
  first-order Richardson estimate of the error of the finer one. The integrand is a step
  function of (V, α), for which the trapezoid rule converges at first order.
* **Monte Carlo** (turbulent cells): the standard error sqrt(Σ w_p² s_p² / n_p), s_p² the
  unbiased variance of the indicator over the n_p realisations of point p.
* **Turbulence effect** (turbulent − calm on the same points): the calm cells are deterministic,
  so the paired difference carries the Monte Carlo error of the turbulent cell only, far less
  than two independent binomial intervals.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from stochsep.config import LEVELS
from stochsep.errors import InputError

__all__ = [
    "Z95",
    "envelope_estimates",
    "point_weights",
    "trapezoid_weights",
]

#: Two-sided 95 % normal quantile.
Z95 = 1.959963984540054


def trapezoid_weights(n_airspeed: int, n_alpha: int) -> np.ndarray:
    """Trapezoid weights of a closed n_airspeed × n_alpha grid, normalised to sum to 1.

    Returns
    -------
    ndarray, shape (n_airspeed, n_alpha)
        Outer product of ½, 1, …, 1, ½ in each axis (a single node has weight 1).
    """

    def axis(n: int) -> np.ndarray:
        if n < 1:
            raise InputError(f"trapezoid_weights: {n} grid nodes; at least 1 is needed")
        w = np.ones(n)
        if n > 1:
            w[0] = w[-1] = 0.5
        return w / w.sum()

    return np.outer(axis(n_airspeed), axis(n_alpha))


def _grid_shape(ds: xr.Dataset) -> tuple[int, int] | None:
    if ds.attrs.get("design") != "grid":
        return None
    return int(ds.attrs["grid_airspeed"]), int(ds.attrs["grid_alpha"])


def point_weights(ds: xr.Dataset, envelope_point: np.ndarray | None = None) -> np.ndarray:
    """Quadrature weight of each point's envelope position (sums to 1 over the envelope).

    Parameters
    ----------
    ds : xarray.Dataset
        A design or statistics Dataset (attributes ``design``, and ``grid_airspeed``,
        ``grid_alpha`` for a grid) with variable ``envelope_point``.
    envelope_point : ndarray of int, optional
        Positions to weigh (default: every point of ``ds``).

    Returns
    -------
    ndarray
        Trapezoid weights for a grid design; 1 / n_points for a random one.
    """
    e = np.asarray(ds["envelope_point"].values if envelope_point is None else envelope_point)
    shape = _grid_shape(ds)
    if shape is None:
        n = int(ds.attrs.get("n_envelope_points", int(np.asarray(ds["envelope_point"]).max()) + 1))
        return np.full(e.shape, 1.0 / n)
    return trapezoid_weights(*shape).ravel()[e]


def _coarse_weights(shape: tuple[int, int]) -> np.ndarray | None:
    """Trapezoid weights on every other node (step 2h), zero elsewhere.

    None if the grid cannot be halved (an even number of intervals is needed in each axis of
    size > 1).
    """
    nv, na = shape
    if any(n > 1 and (n - 1) % 2 for n in shape) or (nv < 3 and na < 3):
        return None
    w = np.zeros(shape)
    sv = slice(None, None, 2) if nv > 1 else slice(None)
    sa = slice(None, None, 2) if na > 1 else slice(None)
    w[sv, sa] = trapezoid_weights(len(range(nv)[sv]), len(range(na)[sa]))
    return w.ravel()


def envelope_estimates(stats: xr.Dataset) -> pd.DataFrame:
    """Envelope impact probability of every (store, level), with labelled errors.

    Parameters
    ----------
    stats : xarray.Dataset
        Per-point statistics (``store``, ``turbulence``, ``envelope_point``, ``n_trials``,
        ``n_impacts`` over ``point``; design attributes).

    Returns
    -------
    pandas.DataFrame
        One row per store and level: ``n_trials``, ``n_impacts``, ``probability`` (1, the
        quadrature or sample mean), ``mc_se`` (1, Monte Carlo standard error; 0 for a level
        with one realisation per point), ``discretisation`` (1, ``|P_h − P_2h|`` for a grid, the
        design's sampling standard error sqrt(P(1 − P)/N) for a random design, NaN where the
        grid cannot be halved), ``effect`` and ``effect_se`` (1, the paired turbulent − calm
        difference on the same points and its standard error; NaN for the calm level),
        ``quadrature`` (text).
    """
    store = np.asarray(stats["store"].values).astype(str)
    level = np.asarray(stats["turbulence"].values).astype(str)
    env = np.asarray(stats["envelope_point"].values, dtype=np.int64)
    n = np.asarray(stats["n_trials"].values, dtype=float)
    k = np.asarray(stats["n_impacts"].values, dtype=float)
    if np.any(n <= 0):
        raise InputError("envelope_estimates: a design point has no trajectories")
    shape = _grid_shape(stats)
    coarse = _coarse_weights(shape) if shape is not None else None
    p_point = k / n
    var_point = np.where(n > 1, k * (n - k) / (n * np.maximum(n - 1, 1)), 0.0)
    rows = []
    for s in dict.fromkeys(store):
        calm_p: np.ndarray | None = None
        m0 = (store == s) & (level == "none")
        if m0.any():
            calm_p = np.full(int(env.max()) + 1, np.nan)
            calm_p[env[m0]] = p_point[m0]
        for lv in (x for x in LEVELS if ((store == s) & (level == x)).any()):
            m = (store == s) & (level == lv)
            w = point_weights(stats, env[m])
            wsum = w.sum()
            w = w / wsum  # a design that covers part of the envelope: renormalise
            p = float(np.sum(w * p_point[m]))
            se = float(np.sqrt(np.sum(w * w * var_point[m] / n[m])))
            if shape is None:
                disc = float(np.sqrt(max(p * (1 - p), 0.0) / m.sum()))
                quad = "sample mean (random design)"
            elif coarse is not None:
                wc = coarse[env[m]]
                disc = abs(p - float(np.sum(wc * p_point[m]) / wc.sum()))
                quad = f"trapezoid on the {shape[0]} x {shape[1]} grid"
            else:
                disc = float("nan")
                quad = f"trapezoid on the {shape[0]} x {shape[1]} grid"
            eff = eff_se = float("nan")
            if lv != "none" and calm_p is not None:
                c = calm_p[env[m]]
                if np.all(np.isfinite(c)):
                    eff = float(np.sum(w * (p_point[m] - c)))
                    eff_se = se
            rows.append(
                {
                    "store": s,
                    "turbulence": lv,
                    "n_trials": int(n[m].sum()),
                    "n_impacts": int(k[m].sum()),
                    "probability": p,
                    "mc_se": se,
                    "discretisation": disc,
                    "effect": eff,
                    "effect_se": eff_se,
                    "quadrature": quad,
                }
            )
    return pd.DataFrame(rows)
