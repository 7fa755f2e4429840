"""Studies at any scale (theory §7.1, §10.4).

A small materialised design, an implicit set of trajectories, and per-point statistics reduced
where the trajectories are computed.

A study is its *design points* (store × turbulence level × envelope point) times their
*realisations*. Only the points are written (:func:`design_points`). Trajectory ``t`` of a run
is realisation ``t - first_sample[p]`` of the point ``p`` whose range holds it, and it keys its
random stream by the global index ``t`` exactly as the full samples table of
:func:`stochsep.sampling.envelope_design` would: every trajectory is bit-identical to the one
of the materialised table.

An evaluate job takes a contiguous range of trajectory indices, builds its samples in blocks
(:func:`samples_of`), runs the engine and reduces every block to per-point statistics
(:func:`reduce_block`): ``n_trials``, ``n_impacts``, the minimum, sum and sum of squares of
``min_clearance`` and a fixed-bin histogram of it. Sums are kept in integer fixed point
(:data:`CLEARANCE_QUANTUM`), so that partials combine exactly, in any order and under any
chunking (:func:`combine_partials`). Per-trajectory records are an opt-in (:func:`record_mask`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from stochsep.config import load_config
from stochsep.errors import InputError
from stochsep.runs import (
    MAIN_RUN,
    field_name,
    records_plan,
    run_config,
    run_selection,
    run_trajectories,
    runs,
)

__all__ = [
    "BLOCK",
    "CLEARANCE_QUANTUM",
    "MAIN_RUN",
    "clearance_moments",
    "combine_partials",
    "evaluate_range",
    "field_name",
    "flyable_counts",
    "histogram_edges",
    "record_mask",
    "records_plan",
    "reduce_block",
    "run_config",
    "run_selection",
    "run_trajectories",
    "runs",
]

#: Fixed-point unit of the clearance sums: sums of ``min_clearance`` are integers times this
#: (m), sums of its square integers times this (m²). 2⁻²⁰ ≈ 0.95 µm: far below the engine's
#: accuracy (≤ 1e-4 m against DOP853), and a point holds up to ~10⁷ trajectories of ``|c|`` ≤ 500 m
#: before its sum of squares could leave int64 (checked).
CLEARANCE_QUANTUM = 2.0**-20

#: Trajectories held in memory at once by :func:`evaluate_range`.
BLOCK = 1 << 20

_INT64_SAFE = 2.0**62

STAT_ATTRS: dict[str, dict[str, str]] = {
    "n_trials": {"units": "1", "long_name": "trajectories evaluated at the point"},
    "n_impacts": {"units": "1", "long_name": "tail strikes at the point"},
    "clearance_min": {"units": "m", "long_name": "smallest min_clearance at the point"},
    "clearance_sum_fixed": {
        "units": "1",
        "long_name": "sum of min_clearance in units of clearance_quantum (m), exact integer",
    },
    "clearance_sumsq_fixed": {
        "units": "1",
        "long_name": "sum of min_clearance squared in units of clearance_quantum (m2), exact integer",
    },
    "clearance_histogram": {
        "units": "1",
        "long_name": "trajectories per min_clearance bin (first and last bins open)",
    },
    "n_flyable": {
        "units": "1",
        "long_name": "trajectories at the point whose aircraft can fly (trim lift coefficient "
        "<= aircraft.cl_max / aircraft.stall_margin**2)",
    },
    "n_flyable_impacts": {
        "units": "1",
        "long_name": "tail strikes at the point of trajectories whose aircraft can fly",
    },
}


# ---------------------------------------------------------------- reduction
def histogram_edges(stats_cfg: Mapping[str, Any]) -> np.ndarray:
    """Inner edges of the min_clearance histogram (m); the first and last bins are open.

    ``statistics.histogram`` gives ``lower``, ``upper`` and ``width``: bins
    (-inf, lower), [lower, lower + width), ..., [upper - width, upper), [upper, inf).
    """
    h = stats_cfg["histogram"]
    n = round((h["upper"] - h["lower"]) / h["width"])
    return h["lower"] + h["width"] * np.arange(n + 1)


def _fixed(x: np.ndarray) -> np.ndarray:
    return np.rint(x / CLEARANCE_QUANTUM).astype(np.int64)


def _empty_stats(points: np.ndarray, nbins: int) -> xr.Dataset:
    m = points.size
    z = np.zeros(m, dtype=np.int64)
    return _stats_dataset(
        points,
        z,
        z.copy(),
        np.full(m, np.inf),
        z.copy(),
        z.copy(),
        np.zeros((m, nbins), dtype=np.int64),
        z.copy(),
        z.copy(),
    )


def _stats_dataset(
    points: np.ndarray,
    n: np.ndarray,
    k: np.ndarray,
    cmin: np.ndarray,
    csum: np.ndarray,
    csq: np.ndarray,
    hist: np.ndarray,
    n_fly: np.ndarray,
    k_fly: np.ndarray,
    edges: np.ndarray | None = None,
) -> xr.Dataset:
    ds = xr.Dataset(
        {
            "n_trials": ("point", n),
            "n_impacts": ("point", k),
            "n_flyable": ("point", n_fly),
            "n_flyable_impacts": ("point", k_fly),
            "clearance_min": ("point", cmin),
            "clearance_sum_fixed": ("point", csum),
            "clearance_sumsq_fixed": ("point", csq),
            "clearance_histogram": (("point", "clearance_bin"), hist),
        },
        coords={"point": ("point", points, {"long_name": "design point index"})},
    )
    for name, attrs in STAT_ATTRS.items():
        ds[name].attrs.update(attrs)
    if edges is not None:
        _with_bin_edges(ds, edges)
    ds.attrs["clearance_quantum"] = CLEARANCE_QUANTUM
    return ds


def _with_bin_edges(ds: xr.Dataset, edges: np.ndarray) -> None:
    """Add the histogram's bin edges (m; the outer bins open) to ``ds`` in place."""
    for name, values, which in (
        ("clearance_bin_lower", np.concatenate([[-np.inf], edges]), "lower"),
        ("clearance_bin_upper", np.concatenate([edges, [np.inf]]), "upper"),
    ):
        ds[name] = (
            "clearance_bin",
            values,
            {"units": "m", "long_name": f"{which} edge of the min_clearance bin"},
        )


def reduce_block(
    point: np.ndarray,
    impact: np.ndarray,
    clearance: np.ndarray,
    edges: np.ndarray,
    flyable: np.ndarray | None = None,
) -> xr.Dataset:
    """Per-point statistics of a block of trajectories, sorted by point.

    Parameters
    ----------
    point : ndarray of int, shape (n,)
        Design point of each trajectory, non-decreasing.
    impact : ndarray of bool, shape (n,)
        Tail strike of each trajectory.
    clearance : ndarray, shape (n,)
        ``min_clearance`` (m).
    edges : ndarray, shape (nb - 1,)
        Inner histogram edges (m), from :func:`histogram_edges`.
    flyable : ndarray of bool, shape (n,), optional
        Whether each trajectory's aircraft can fly (the engine's ``flyable``); default all.

    Returns
    -------
    xarray.Dataset
        Dim ``point`` (the points present) and ``clearance_bin`` (nb): ``n_trials``,
        ``n_impacts``, ``clearance_min`` (m), ``clearance_sum_fixed``,
        ``clearance_sumsq_fixed`` (int64, units of :data:`CLEARANCE_QUANTUM`),
        ``clearance_histogram``, and ``n_flyable``, ``n_flyable_impacts`` (the trials and
        strikes of the trajectories whose aircraft can fly, theory §2.3).
    """
    point = np.asarray(point, dtype=np.int64)
    nb = edges.size + 1
    if point.size == 0:
        return _empty_stats(point, nb)
    if np.any(np.diff(point) < 0):
        raise InputError("reduce_block: trajectories must be sorted by design point")
    if np.any(np.abs(clearance) > 500.0) or not np.all(np.isfinite(clearance)):
        i = int(np.argmax((np.abs(clearance) > 500.0) | ~np.isfinite(clearance)))
        raise InputError(
            f"min_clearance {clearance[i]!r} m of a trajectory of point {point[i]}: outside the "
            "fixed-point range |c| <= 500 m of the statistics"
        )
    starts = np.flatnonzero(np.concatenate([[True], point[1:] != point[:-1]]))
    pts = point[starts]
    n = np.diff(np.concatenate([starts, [point.size]])).astype(np.int64)
    k = np.add.reduceat(impact.astype(np.int64), starts)
    cmin = np.minimum.reduceat(clearance, starts)
    csum = np.add.reduceat(_fixed(clearance), starts)
    csq = np.add.reduceat(_fixed(clearance * clearance), starts)
    b = np.searchsorted(edges, clearance, side="right")
    local = np.repeat(np.arange(pts.size), n)
    hist = np.bincount(local * nb + b, minlength=pts.size * nb).reshape(pts.size, nb)
    fly = np.ones(point.size, dtype=bool) if flyable is None else np.asarray(flyable, dtype=bool)
    n_fly = np.add.reduceat(fly.astype(np.int64), starts)
    k_fly = np.add.reduceat((fly & np.asarray(impact, dtype=bool)).astype(np.int64), starts)
    return _stats_dataset(pts, n, k, cmin, csum, csq, hist.astype(np.int64), n_fly, k_fly)


def combine_partials(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """Sum per-point statistics over partials (exact: integer sums, and the minimum).

    Partials may cover overlapping point ranges (a point split between two jobs); the result
    covers the union of their points, in point order.
    """
    if not parts:
        raise InputError("combine_partials: no partials")
    pts = np.unique(np.concatenate([np.asarray(p["point"].values, dtype=np.int64) for p in parts]))
    nb = parts[0].sizes["clearance_bin"]
    n = np.zeros(pts.size, dtype=np.int64)
    k = np.zeros_like(n)
    csum = np.zeros_like(n)
    csq = np.zeros_like(n)
    cmin = np.full(pts.size, np.inf)
    hist = np.zeros((pts.size, nb), dtype=np.int64)
    n_fly = np.zeros_like(n)
    k_fly = np.zeros_like(n)
    for p in parts:
        if p.sizes["clearance_bin"] != nb:
            raise InputError("combine_partials: partials with different histogram bins")
        i = np.searchsorted(pts, np.asarray(p["point"].values, dtype=np.int64))
        n[i] += p["n_trials"].values
        k[i] += p["n_impacts"].values
        np.minimum.at(cmin, i, p["clearance_min"].values)
        sq = p["clearance_sumsq_fixed"].values
        if np.any(csq[i].astype(float) + sq.astype(float) > _INT64_SAFE):
            raise InputError(
                "combine_partials: a point's sum of squared clearances would leave the int64 "
                "fixed-point range; split its realisations over more points"
            )
        csum[i] += p["clearance_sum_fixed"].values
        csq[i] += sq
        hist[i] += p["clearance_histogram"].values
        nf, kf = flyable_counts(p)
        n_fly[i] += nf
        k_fly[i] += kf
    out = _stats_dataset(pts, n, k, cmin, csum, csq, hist, n_fly, k_fly)
    for v in ("clearance_bin_lower", "clearance_bin_upper"):
        if v in parts[0]:
            out[v] = parts[0][v]
    out.attrs.update(parts[0].attrs)
    return out


def flyable_counts(stats: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """Per-point flyable trials and strikes (``n_flyable``, ``n_flyable_impacts``).

    Statistics written before the flyable envelope existed count every trial as flyable.
    """
    if "n_flyable" in stats:
        return (
            np.asarray(stats["n_flyable"].values, dtype=np.int64),
            np.asarray(stats["n_flyable_impacts"].values, dtype=np.int64),
        )
    return (
        np.asarray(stats["n_trials"].values, dtype=np.int64),
        np.asarray(stats["n_impacts"].values, dtype=np.int64),
    )


def clearance_moments(stats: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """Float sums of min_clearance (m) and of its square (m²) per point."""
    q = float(stats.attrs.get("clearance_quantum", CLEARANCE_QUANTUM))
    s = stats["clearance_sum_fixed"].values.astype(float) * q
    s2 = stats["clearance_sumsq_fixed"].values.astype(float) * q
    return s, s2


# ---------------------------------------------------------------- records
def record_mask(realization: np.ndarray, plan: tuple[str, int]) -> np.ndarray | None:
    """Rows of a block to keep as records (None: keep none)."""
    mode, k = plan
    if mode == "none":
        return None
    if mode == "all":
        return np.ones(realization.size, dtype=bool)
    return (np.asarray(realization) % k) == 0


# ---------------------------------------------------------------- streamed evaluation
def blocks(lo: int, hi: int, block: int = BLOCK) -> Iterator[tuple[int, int]]:
    """Consecutive ranges [a, b) of at most ``block`` trajectories covering [lo, hi)."""
    for a in range(lo, hi, max(1, int(block))):
        yield a, min(hi, a + max(1, int(block)))


def evaluate_range(
    design: xr.Dataset,
    config: Mapping[str, Any],
    lo: int,
    hi: int,
    *,
    records: tuple[str, int] = ("none", 0),
    block: int = BLOCK,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[xr.Dataset, xr.Dataset | None]:
    """Evaluate trajectories ``lo .. hi-1`` of a design in blocks and reduce them per point.

    Parameters
    ----------
    design : xarray.Dataset
        From :func:`design_points`.
    config : Mapping
        The run's configuration (physics and ``statistics``).
    lo, hi : int
        Trajectory range.
    records : (mode, k)
        From :func:`records_plan`: which trajectories to return as per-trajectory records.
    block : int
        Trajectories held in memory at once (results do not depend on it).
    threads : int, optional
        Numba threads.
    progress : callable, optional
        Called with (done, total) after each block.

    Returns
    -------
    partial : xarray.Dataset
        Per-point statistics of the range (see :func:`reduce_block`), with histogram edges.
    records : xarray.Dataset or None
        The kept trajectories' evaluations (dim ``sample``), or None when none are kept.
    """
    from stochsep.engine import evaluate
    from stochsep.sampling import point_of, samples_of

    cfg = load_config(config)
    edges = histogram_edges(cfg["statistics"])
    parts: list[xr.Dataset] = []
    kept: list[xr.Dataset] = []
    for a, b in blocks(lo, hi, block):
        s = samples_of(design, a, b)
        ev = evaluate(s, cfg, threads=threads)
        p = point_of(design, s["sample"].values)
        parts.append(
            reduce_block(
                p, ev["impact"].values, ev["min_clearance"].values, edges, ev["flyable"].values
            )
        )
        mask = record_mask(s["realization"].values, records)
        if mask is not None and mask.any():
            ev["realization"] = s["realization"]
            kept.append(ev.isel(sample=np.flatnonzero(mask)))
        if progress is not None:
            progress(b - lo, hi - lo)
    if parts:
        partial = combine_partials(parts)
    else:
        partial = _empty_stats(np.zeros(0, dtype=np.int64), edges.size + 1)
    _with_bin_edges(partial, edges)
    partial.attrs.update({"trajectory_range": f"{lo}:{hi}"})
    rec = None
    if kept:
        from stochsep.fields import concat

        rec = concat(kept, "sample") if len(kept) > 1 else kept[0]
    return partial, rec


def point_statistics(design: xr.Dataset, stats: xr.Dataset) -> xr.Dataset:
    """The design with its gathered per-point statistics beside it (every point present).

    Raises
    ------
    InputError
        When a point's trial count differs from its realisations (a missing or doubled
        chunk).
    """
    stats = stats.reindex(point=design["point"].values)
    n = stats["n_trials"].values
    want = design["realizations"].values
    bad = ~(n == want)
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"statistics of design point {i}: {n[i]} trajectories, expected {int(want[i])} "
            "(a chunk is missing or counted twice)"
        )
    out = design.merge(stats, compat="override", combine_attrs="override")
    out.attrs.update(design.attrs)
    out.attrs["clearance_quantum"] = stats.attrs.get("clearance_quantum", CLEARANCE_QUANTUM)
    return out


def mean_clearance(stats: xr.Dataset) -> np.ndarray:
    """Mean min_clearance per point (m)."""
    s, _ = clearance_moments(stats)
    with np.errstate(invalid="ignore", divide="ignore"):
        return s / stats["n_trials"].values
