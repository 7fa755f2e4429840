"""Envelope probabilities as integrals, with errors that say what they are (theory §7.1).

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
    "cell_weights",
    "envelope_estimates",
    "flyable_mean",
    "masked_trapezoid_weights",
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


def masked_trapezoid_weights(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Trapezoid weights over the nodes of ``x`` where ``mask`` holds, normalised to sum to 1.

    The trapezoid rule on the selected nodes only (theory §2.3: the flyable airspeeds): node
    j of the selection weighs ``(x_{j+1} - x_{j-1}) / 2`` (a half interval at either end),
    divided by ``x_last - x_first``. One selected node has weight 1 (the integrand's value
    there); the other nodes weigh 0.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Increasing nodes.
    mask : ndarray of bool, shape (n,)
        The nodes to integrate over.

    Returns
    -------
    ndarray, shape (n,)
        The weights; all NaN when no node is selected (no flyable point: no integral).
    """
    x = np.asarray(x, dtype=float)
    mask = np.asarray(mask, dtype=bool)
    w = np.zeros(x.shape)
    xs = x[mask]
    if xs.size == 0:
        return np.full(x.shape, np.nan)
    if xs.size == 1:
        w[mask] = 1.0
        return w
    h = np.diff(xs)
    ws = np.zeros(xs.size)
    ws[:-1] += 0.5 * h
    ws[1:] += 0.5 * h
    w[mask] = ws / (xs[-1] - xs[0])
    return w


def flyable_mean(y: np.ndarray, x: np.ndarray, flyable: np.ndarray) -> np.ndarray:
    """Trapezoid mean of ``y`` over the nodes of ``x`` at which each row is flyable.

    ``∫ y dx / ∫ dx`` over the flyable nodes of each row (theory §2.3), by the trapezoid
    rule on those nodes only (:func:`masked_trapezoid_weights`). A row flyable everywhere
    gets exactly ``np.trapezoid(y, x) / (x[-1] - x[0])``; a row with no flyable node NaN.

    Parameters
    ----------
    y : ndarray, shape (n, m)
        Integrand at the nodes, one row per sample.
    x : ndarray, shape (m,)
        Increasing nodes (m > 1).
    flyable : ndarray of bool, shape (n, m)
        Where each row's aircraft can fly.

    Returns
    -------
    ndarray, shape (n,)
    """
    y = np.asarray(y, dtype=float)
    flyable = np.asarray(flyable, dtype=bool)
    full = flyable.all(axis=1)
    if full.all():
        return np.asarray(np.trapezoid(y, x, axis=-1) / (x[-1] - x[0]))
    out = np.full(y.shape[0], np.nan)
    if full.any():
        out[full] = np.trapezoid(y[full], x, axis=-1) / (x[-1] - x[0])
    part = ~full & flyable.any(axis=1)
    if part.any():
        patterns, inverse = np.unique(flyable[part], axis=0, return_inverse=True)
        rows = np.flatnonzero(part)
        for j, pattern in enumerate(patterns):
            r = rows[inverse.ravel() == j]
            out[r] = y[r] @ masked_trapezoid_weights(x, pattern)
    return out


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


def _flyable_grid_weights(shape: tuple[int, int], env: np.ndarray, fly: np.ndarray) -> np.ndarray:
    """Trapezoid weights of the points ``env`` over the flyable airspeeds of a grid only.

    Flyability is the aircraft's at an airspeed: an airspeed node is flyable where every
    point of it in ``env`` is. The airspeed axis is integrated over its flyable nodes
    (:func:`masked_trapezoid_weights`), alpha over all its nodes. Sums to 1, or all NaN
    when no airspeed is flyable.
    """
    return _flyable_weights(shape, env, fly, slice(None), slice(None))


def _flyable_coarse_weights(
    shape: tuple[int, int], env: np.ndarray, fly: np.ndarray
) -> np.ndarray | None:
    """:func:`_flyable_grid_weights` on every other node (step 2h); None if it cannot halve."""
    if _coarse_weights(shape) is None:
        return None
    nv, na = shape
    sv = slice(None, None, 2) if nv > 1 else slice(None)
    sa = slice(None, None, 2) if na > 1 else slice(None)
    return _flyable_weights(shape, env, fly, sv, sa)


def _flyable_weights(
    shape: tuple[int, int], env: np.ndarray, fly: np.ndarray, sv: slice, sa: slice
) -> np.ndarray:
    nv, na = shape
    iv = env // na
    node_fly = np.ones(nv, dtype=bool)
    np.logical_and.at(node_fly, iv, fly)
    present = np.zeros(nv, dtype=bool)
    present[iv] = True
    node_fly &= present
    wv = np.zeros(nv)
    wv[sv] = masked_trapezoid_weights(np.arange(nv)[sv].astype(float), node_fly[sv])
    wa = np.zeros(na)
    wa[sa] = trapezoid_weights(1, len(range(na)[sa])).ravel()
    return np.asarray(np.outer(wv, wa).ravel()[env])


def _cell_weights(
    stats: xr.Dataset, shape: tuple[int, int] | None, env: np.ndarray, fly: np.ndarray
) -> np.ndarray:
    """Quadrature weights of one (store, level) cell's points at envelope positions ``env``.

    Over the whole envelope where every point is flyable (``fly``), else over the flyable ones
    (a grid's flyable airspeeds, a random design's flyable points); sums to 1.
    """
    if fly.all():
        w = point_weights(stats, env)
        return np.asarray(w / w.sum())
    if shape is None:
        return np.where(fly, 1.0 / max(int(fly.sum()), 1), 0.0)
    return _flyable_grid_weights(shape, env, fly)


def cell_weights(stats: xr.Dataset, store: str, level: str) -> tuple[np.ndarray, np.ndarray]:
    """The points of one (store, level) cell and the weights :func:`envelope_estimates` gives them.

    Parameters
    ----------
    stats : xarray.Dataset
        Per-point statistics, as for :func:`envelope_estimates`.
    store, level : str
        The cell.

    Returns
    -------
    rows : ndarray of int
        Positions along ``point`` of the cell's points.
    weights : ndarray
        Their quadrature weights (sum 1; 0 on unflyable points, all NaN where none is
        flyable): the cell's probability is ``sum(weights * p_point[rows])``.
    """
    from stochsep.study import flyable_counts

    m = (np.asarray(stats["store"].values).astype(str) == store) & (
        np.asarray(stats["turbulence"].values).astype(str) == level
    )
    env = np.asarray(stats["envelope_point"].values, dtype=np.int64)[m]
    fly = flyable_counts(stats)[0][m] > 0
    return np.flatnonzero(m), _cell_weights(stats, _grid_shape(stats), env, fly)


def envelope_estimates(stats: xr.Dataset) -> pd.DataFrame:
    """Envelope impact probability of every (store, level), with labelled errors.

    The integral is over the flyable envelope (theory §2.3): the points whose aircraft can
    fly (``n_flyable``; statistics without it count every point flyable). Where some point
    is not, a grid's airspeed axis is integrated by the trapezoid over its flyable nodes
    only, a random design's mean taken over its flyable points; the probability is then
    conditional on a flyable airspeed. Where every point is flyable the estimate is the
    trapezoid (or mean) over the whole envelope, as before.

    Parameters
    ----------
    stats : xarray.Dataset
        Per-point statistics (``store``, ``turbulence``, ``envelope_point``, ``n_trials``,
        ``n_impacts`` over ``point``, optional ``n_flyable``, ``n_flyable_impacts``; design
        attributes).

    Returns
    -------
    pandas.DataFrame
        One row per store and level: ``n_trials``, ``n_impacts``, ``probability`` (1, the
        quadrature or sample mean over the flyable points, NaN where none is flyable),
        ``mc_se`` (1, Monte Carlo standard error; 0 for a level with one realisation per
        point), ``discretisation`` (1, ``|P_h − P_2h|`` for a grid, the design's sampling
        standard error sqrt(P(1 − P)/N) for a random design, NaN where the grid cannot be
        halved), ``effect`` and ``effect_se`` (1, the paired turbulent − calm difference on
        the same points and its standard error; NaN for the calm level), ``quadrature``
        (text) and ``flyable_fraction`` (1, the envelope's quadrature weight on flyable
        points).
    """
    from stochsep.study import flyable_counts

    store = np.asarray(stats["store"].values).astype(str)
    level = np.asarray(stats["turbulence"].values).astype(str)
    env = np.asarray(stats["envelope_point"].values, dtype=np.int64)
    n = np.asarray(stats["n_trials"].values, dtype=float)
    k = np.asarray(stats["n_impacts"].values, dtype=float)
    if np.any(n <= 0):
        raise InputError("envelope_estimates: a design point has no trajectories")
    nf_i, kf_i = flyable_counts(stats)
    fly = nf_i > 0
    shape = _grid_shape(stats)
    coarse = _coarse_weights(shape) if shape is not None else None
    if fly.all() and np.array_equal(nf_i, n):
        p_point = k / n
        var_point = np.where(n > 1, k * (n - k) / (n * np.maximum(n - 1, 1)), 0.0)
    else:  # each point over its flyable trials (a point's trials share its aircraft)
        nf, kf = nf_i.astype(float), kf_i.astype(float)
        with np.errstate(invalid="ignore", divide="ignore"):
            p_point = np.where(fly, kf / np.maximum(nf, 1.0), np.nan)
        var_point = np.where(
            nf > 1, kf * (nf - kf) / (np.maximum(nf, 1.0) * np.maximum(nf - 1, 1)), 0.0
        )
        n = np.where(fly, nf, n)
    rows = []
    for s in dict.fromkeys(store):
        calm_p: np.ndarray | None = None
        m0 = (store == s) & (level == "none")
        if m0.any():
            calm_p = np.full(int(env.max()) + 1, np.nan)
            calm_p[env[m0]] = p_point[m0]
        for lv in (x for x in LEVELS if ((store == s) & (level == x)).any()):
            m = (store == s) & (level == lv)
            w_all = point_weights(stats, env[m])
            w_all = w_all / w_all.sum()
            flyable_fraction = float(np.sum(w_all[fly[m]]))
            w = _cell_weights(stats, shape, env[m], fly[m])
            if fly[m].all():
                wc = coarse[env[m]] if coarse is not None else None
            elif shape is None:
                wc = None
            else:
                wc = _flyable_coarse_weights(shape, env[m], fly[m])
            if not fly[m].any():
                p = se = float("nan")
            else:
                pm = np.where(w > 0, p_point[m], 0.0)
                p = float(np.sum(w * pm))
                se = float(np.sqrt(np.sum(w * w * np.where(w > 0, var_point[m] / n[m], 0.0))))
            if shape is None:
                nfly = int(fly[m].sum())
                disc = float(np.sqrt(max(p * (1 - p), 0.0) / nfly)) if nfly else float("nan")
                quad = "sample mean (random design)"
            elif wc is not None and fly[m].any():
                pc = np.where(wc > 0, p_point[m], 0.0)
                disc = abs(p - float(np.sum(wc * pc) / wc.sum()))
                quad = f"trapezoid on the {shape[0]} x {shape[1]} grid"
            else:
                disc = float("nan")
                quad = f"trapezoid on the {shape[0]} x {shape[1]} grid"
            if not fly[m].all():
                quad += ", flyable airspeeds only"
            eff = eff_se = float("nan")
            if lv != "none" and calm_p is not None and fly[m].any():
                c = calm_p[env[m]]
                if np.all(np.isfinite(c[w > 0])):
                    eff = float(np.sum(w * np.where(w > 0, p_point[m] - c, 0.0)))
                    eff_se = se
            rows.append(
                {
                    "store": s,
                    "turbulence": lv,
                    "n_trials": int(np.asarray(stats["n_trials"].values)[m].sum()),
                    "n_impacts": int(np.asarray(stats["n_impacts"].values)[m].sum()),
                    "probability": p,
                    "mc_se": se,
                    "discretisation": disc,
                    "effect": eff,
                    "effect_se": eff_se,
                    "quadrature": quad,
                    "flyable_fraction": flyable_fraction,
                }
            )
    return pd.DataFrame(rows)
