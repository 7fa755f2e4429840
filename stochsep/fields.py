"""Impact fields (probability of tail strike over airspeed x alpha) and the Table 2 analogue."""

from __future__ import annotations

import datetime as _dt
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

import stochsep
from stochsep import paper
from stochsep.config import LEVELS, config_sha256, load_config
from stochsep.errors import InputError

__all__ = [
    "bin_edges",
    "binomial_interval",
    "gather",
    "impact_field",
    "impact_field_from_statistics",
    "impact_table",
    "impact_table_from_statistics",
    "provenance",
    "turbulence_effect",
    "turbulence_effect_from_statistics",
]


def binomial_interval(
    k: np.ndarray, n: np.ndarray, *, confidence: float = 0.95, method: str = "wilson"
) -> tuple[np.ndarray, np.ndarray]:
    """Two-sided confidence interval of a binomial proportion.

    Parameters
    ----------
    k, n : array_like
        Successes and trials (same shape); n = 0 gives NaN.
    confidence : float
        Coverage, e.g. 0.95.
    method : {'wilson', 'clopper-pearson'}
        Wilson score interval, or the exact Clopper-Pearson interval.

    Returns
    -------
    lower, upper : ndarray
        Bounds in [0, 1], shaped like ``k``.
    """
    from scipy import stats  # scipy.stats costs a second of start-up: only where used

    k = np.asarray(k, float)
    n = np.asarray(n, float)
    alpha = 1.0 - confidence
    with np.errstate(invalid="ignore", divide="ignore"):
        if method == "wilson":
            z = stats.norm.ppf(1.0 - alpha / 2.0)
            p = k / n
            den = 1.0 + z**2 / n
            centre = (p + z**2 / (2 * n)) / den
            half = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / den
            lo, hi = np.clip(centre - half, 0, 1), np.clip(centre + half, 0, 1)
        elif method == "clopper-pearson":
            lo = np.where(k > 0, stats.beta.ppf(alpha / 2, k, n - k + 1), 0.0)
            hi = np.where(k < n, stats.beta.ppf(1 - alpha / 2, k + 1, n - k), 1.0)
        else:
            raise InputError(f"interval method {method!r}: expected 'wilson' or 'clopper-pearson'")
    bad = n <= 0
    return np.where(bad, np.nan, lo), np.where(bad, np.nan, hi)


def bin_edges(lo: float, hi: float, width: float) -> np.ndarray:
    """Bin edges from ``lo`` to ``hi`` of the given width (the last bin may be narrower)."""
    n = max(1, int(np.ceil((hi - lo) / width - 1e-9)))
    return np.minimum(lo + width * np.arange(n + 1), hi)


def _digitize(x: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Bin index of each x; bins are [e_i, e_i+1) except the last, which is closed."""
    idx = np.searchsorted(edges, x, side="right") - 1
    return np.clip(idx, 0, edges.size - 2)


def git_commit() -> str:
    """The source tree's git commit, or 'unknown'."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            cwd=Path(__file__).resolve().parent,
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(cfg: Mapping[str, Any], what: str) -> dict[str, Any]:
    """CF-1.10 global attributes with provenance (config hash, version, commit, seed, time)."""
    now = _dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat()
    return {
        "Conventions": "CF-1.10",
        "title": what,
        "institution": "stochsep",
        "source": f"stochsep {stochsep.__version__} store-separation model (theory manual, docs/theory)",
        "history": f"{now} created by stochsep {stochsep.__version__}",
        "references": "Silva & de Oliveira Neto (2002), An stochastic approach for store separation",
        "study": cfg["study"],
        "seed": int(cfg["seed"]),
        "config_sha256": config_sha256(cfg),
        "stochsep_version": stochsep.__version__,
        "git_commit": git_commit(),
        "date_created": now,
    }


def concat(parts: Sequence[xr.Dataset], dim: str) -> xr.Dataset:
    """``xarray.concat`` along ``dim`` with every variable stacked.

    Shared coordinates and attributes are checked for equality, and conflicting attributes
    dropped.
    """
    return xr.concat(
        parts,
        dim=dim,
        data_vars="all",
        coords="different",
        compat="equals",
        join="outer",
        combine_attrs="drop_conflicts",
    )


def gather(chunks: Sequence[xr.Dataset], *, expected: int | None = None) -> xr.Dataset:
    """Concatenate evaluation chunks by their ``sample`` coordinate, in sample order.

    Raises
    ------
    InputError
        When samples are duplicated or (with ``expected``) missing.
    """
    # Fixed-width strings of different widths would be cut to the first chunk's width.
    parts = [
        c.assign({k: c[k].astype(object) for k in c.data_vars if c[k].dtype.kind == "U"})
        for c in chunks
    ]
    ds = concat(parts, "sample")
    for k in ds.data_vars:
        if ds[k].dtype == object:
            ds[k] = ds[k].astype(str)
    ds = ds.sortby("sample")
    idx = ds["sample"].values
    if np.any(np.diff(idx) == 0):
        raise InputError("gather: duplicated sample indices across chunks")
    if expected is not None and (
        idx.size != expected or (idx.size and (idx[0] != 0 or idx[-1] != expected - 1))
    ):
        raise InputError(f"gather: {idx.size} samples found, expected 0..{expected - 1}")
    return ds


def impact_field(evaluations: xr.Dataset, config: Mapping[str, Any] | None = None) -> xr.Dataset:
    """Impact probability over airspeed x alpha bins, per store and turbulence level.

    Parameters
    ----------
    evaluations : xarray.Dataset
        Output of :func:`stochsep.evaluate` with ``store`` and ``turbulence`` variables.
    config : mapping, optional
        Uses ``envelope`` (ranges) and ``fields`` (bin widths, interval, confidence).

    Returns
    -------
    xarray.Dataset
        Dims (``store``, ``turbulence``, ``airspeed``, ``alpha``) with bin-centre coordinates
        and CF bounds ``airspeed_bnds``, ``alpha_bnds``; ``impact_probability`` (1),
        ``n_trials``, ``n_impacts``, ``ci_lower``, ``ci_upper``, and the flyable envelope
        (theory §2.3): ``n_flyable``, ``n_flyable_impacts``, ``flyable_fraction``. The
        probability and its interval are over a bin's flyable trajectories (the
        evaluations' ``flyable``; all when absent): conditional on a flyable airspeed, NaN
        in a bin with none.
    """
    ev = evaluations
    ones = np.ones(ev.sizes["sample"], dtype=np.int64)
    impacts = ev["impact"].values.astype(np.int64)
    fly = ev["flyable"].values.astype(np.int64) if "flyable" in ev else ones
    return _binned_field(ev, ones, impacts, config, fly, fly * impacts)


def impact_field_from_statistics(
    statistics: xr.Dataset, config: Mapping[str, Any] | None = None
) -> xr.Dataset:
    """The impact field of :func:`impact_field`, binned from per-design-point statistics.

    ``statistics`` has dim ``point`` with ``store``, ``turbulence``, ``airspeed``, ``alpha``,
    ``n_trials`` and ``n_impacts`` (the gathered output of the evaluate jobs); the counts, and
    so every variable of the field, equal those binned from the per-trajectory records.
    """
    from stochsep.study import flyable_counts

    st = statistics
    n_fly, k_fly = flyable_counts(st)
    return _binned_field(st, st["n_trials"].values, st["n_impacts"].values, config, n_fly, k_fly)


def _binned_field(
    ev: xr.Dataset,
    trials: np.ndarray,
    impacts: np.ndarray,
    config: Mapping[str, Any] | None,
    flyable_trials: np.ndarray,
    flyable_impacts: np.ndarray,
) -> xr.Dataset:
    """Sum ``trials`` and ``impacts`` (one entry per row of ``ev``) into the field's bins.

    The probability and its interval are those of the flyable trials of a bin (theory §2.3;
    NaN where none is flyable), ``flyable_fraction`` the share of its trials that are.
    """
    cfg = load_config(config)
    f = cfg["fields"]
    env = cfg["envelope"]
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]
    ve = bin_edges(v0, v1, f["airspeed_bin"])
    ae = bin_edges(a0, a1, f["alpha_bin"])
    stores = list(dict.fromkeys(np.asarray(ev["store"].values).astype(str)))
    present = set(np.asarray(ev["turbulence"].values).astype(str))
    levels = [lv for lv in LEVELS if lv in present]
    si = pd.Index(stores).get_indexer(np.asarray(ev["store"].values).astype(str))
    li = pd.Index(levels).get_indexer(np.asarray(ev["turbulence"].values).astype(str))
    vi = _digitize(ev["airspeed"].values, ve)
    ai = _digitize(ev["alpha"].values, ae)
    shape = (len(stores), len(levels), ve.size - 1, ae.size - 1)
    flat = np.ravel_multi_index((si, li, vi, ai), shape)
    size = int(np.prod(shape))
    n = np.zeros(size, dtype=np.int64)
    k = np.zeros(size, dtype=np.int64)
    np.add.at(n, flat, np.asarray(trials, dtype=np.int64))
    np.add.at(k, flat, np.asarray(impacts, dtype=np.int64))
    nf = np.zeros(size, dtype=np.int64)
    kf = np.zeros(size, dtype=np.int64)
    np.add.at(nf, flat, np.asarray(flyable_trials, dtype=np.int64))
    np.add.at(kf, flat, np.asarray(flyable_impacts, dtype=np.int64))
    n, k, nf, kf = n.reshape(shape), k.reshape(shape), nf.reshape(shape), kf.reshape(shape)
    lo, hi = binomial_interval(kf, nf, confidence=f["confidence"], method=f["interval"])
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(nf > 0, kf / np.maximum(nf, 1), np.nan)
        fly_frac = np.where(n > 0, nf / np.maximum(n, 1), np.nan)
    dims = ("store", "turbulence", "airspeed", "alpha")
    pct = f"{100 * f['confidence']:g} %"
    ds = xr.Dataset(
        {
            "impact_probability": (
                dims,
                p,
                {
                    "units": "1",
                    "long_name": "probability of horizontal-tail strike, conditional on a "
                    "flyable airspeed (the bin's flyable trajectories; NaN where none is)",
                },
            ),
            "n_flyable": (
                dims,
                nf,
                {"units": "1", "long_name": "trajectories in the bin whose aircraft can fly"},
            ),
            "n_flyable_impacts": (
                dims,
                kf,
                {"units": "1", "long_name": "tail strikes in the bin of flyable trajectories"},
            ),
            "flyable_fraction": (
                dims,
                fly_frac,
                {
                    "units": "1",
                    "long_name": "fraction of the bin's trajectories whose aircraft can fly "
                    "(trim lift coefficient <= aircraft.cl_max / aircraft.stall_margin**2)",
                },
            ),
            "n_trials": (
                dims,
                n.astype(np.int64),
                {"units": "1", "long_name": "trajectories in the bin"},
            ),
            "n_impacts": (dims, k, {"units": "1", "long_name": "tail strikes in the bin"}),
            "ci_lower": (
                dims,
                lo,
                {"units": "1", "long_name": f"lower bound of the {pct} {f['interval']} interval"},
            ),
            "ci_upper": (
                dims,
                hi,
                {"units": "1", "long_name": f"upper bound of the {pct} {f['interval']} interval"},
            ),
            "airspeed_bnds": (
                ("airspeed", "nv"),
                np.stack([ve[:-1], ve[1:]], axis=1),
                {"units": "m s-1"},
            ),
            "alpha_bnds": (
                ("alpha", "nv"),
                np.stack([ae[:-1], ae[1:]], axis=1),
                {"units": "degree"},
            ),
        },
        coords={
            "store": ("store", np.array(stores, dtype=str), {"long_name": "store name"}),
            "turbulence": (
                "turbulence",
                np.array(levels, dtype=str),
                {"long_name": "turbulence level"},
            ),
            "airspeed": (
                "airspeed",
                0.5 * (ve[:-1] + ve[1:]),
                {
                    "units": "m s-1",
                    "long_name": "aircraft true airspeed (bin centre)",
                    "standard_name": "platform_speed_wrt_air",
                    "bounds": "airspeed_bnds",
                    "axis": "X",
                },
            ),
            "alpha": (
                "alpha",
                0.5 * (ae[:-1] + ae[1:]),
                {
                    "units": "degree",
                    "long_name": "store angle of attack alpha_B (bin centre)",
                    "bounds": "alpha_bnds",
                    "axis": "Y",
                },
            ),
        },
    )
    ds["impact_probability"].attrs["ancillary_variables"] = (
        "n_trials n_impacts ci_lower ci_upper n_flyable n_flyable_impacts flyable_fraction"
    )
    ds.attrs.update(provenance(cfg, "stochsep impact field"))
    ds.attrs.update(
        {
            "interval": f["interval"],
            "confidence": f["confidence"],
            "design": str(ev.attrs.get("design", cfg["envelope"]["design"])),
        }
    )
    return ds


def impact_table(
    evaluations: xr.Dataset, *, confidence: float = 0.95, method: str = "wilson"
) -> pd.DataFrame:
    """The Table 2 analogue: impact probability per store x level with intervals, beside the paper.

    Returns
    -------
    pandas.DataFrame
        Columns ``store``, ``turbulence``, ``n_trials``, ``n_impacts``, ``impact_percent``,
        ``ci_lower_percent``, ``ci_upper_percent``, ``paper_percent``, ``difference_points``.
        Only the trajectories whose aircraft can fly count (``flyable``, theory §2.3), so
        ``n_trials`` is the flyable ones'.
    """
    ev = evaluations
    impacts = ev["impact"].values.astype(np.int64)
    if "flyable" in ev:
        fly = ev["flyable"].values.astype(np.int64)
        return _table(ev, fly, fly * impacts, confidence, method)
    ones = np.ones(ev.sizes["sample"], dtype=np.int64)
    return _table(ev, ones, impacts, confidence, method)


def impact_table_from_statistics(
    statistics: xr.Dataset, *, confidence: float = 0.95, method: str = "wilson"
) -> pd.DataFrame:
    """The Table 2 analogue from per-design-point statistics.

    Envelope probabilities as integrals (:func:`stochsep.quadrature.envelope_estimates`), each
    interval labelled.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`impact_table`, where ``impact_percent`` is the quadrature (grid)
        or sample mean (random design) and ``ci_lower_percent``, ``ci_upper_percent`` are the
        interval named in ``interval_kind``: the Monte Carlo ``confidence`` interval for a
        turbulent cell, ± the discretisation estimate for a calm (deterministic) one. Also
        ``mc_se_percent``, ``discretisation_percent``, ``effect_points`` (turbulent − calm on
        the same points), ``effect_se_points``, ``effect_significant`` (its ``confidence``
        interval excludes 0) and ``quadrature``. ``method`` is unused (binomial intervals
        describe bins of the impact field, not envelope integrals).
    """
    from scipy import stats as sps

    from stochsep.quadrature import envelope_estimates

    del method
    z = float(sps.norm.ppf(0.5 + confidence / 2))
    e = envelope_estimates(statistics)
    order = {lv: i for i, lv in enumerate(LEVELS)}
    e = e.sort_values(
        ["store", "turbulence"], key=lambda c: c.map(order) if c.name == "turbulence" else c
    ).reset_index(drop=True)
    calm = e["mc_se"] == 0
    half = np.where(calm, e["discretisation"], z * e["mc_se"])
    pct = f"{100 * confidence:g} %"
    g = e[["store", "turbulence", "n_trials", "n_impacts"]].copy()
    g["impact_percent"] = 100.0 * e["probability"]
    g["ci_lower_percent"] = 100.0 * (e["probability"] - half)
    g["ci_upper_percent"] = 100.0 * (e["probability"] + half)
    g["interval_kind"] = np.where(calm, "discretisation (grid refinement)", f"Monte Carlo {pct}")
    g["mc_se_percent"] = 100.0 * e["mc_se"]
    g["discretisation_percent"] = 100.0 * e["discretisation"]
    g["effect_points"] = 100.0 * e["effect"]
    g["effect_se_points"] = 100.0 * e["effect_se"]
    g["effect_significant"] = np.abs(e["effect"]) > z * e["effect_se"]
    g["quadrature"] = e["quadrature"]
    g["flyable_percent"] = 100.0 * e["flyable_fraction"]
    g["paper_percent"] = [
        paper.paper_percent(s, lv) for s, lv in zip(g["store"], g["turbulence"], strict=True)
    ]
    g["paper_percent"] = g["paper_percent"].astype(float)
    g["difference_points"] = g["impact_percent"] - g["paper_percent"]
    return g


def _table(
    ev: xr.Dataset, trials: np.ndarray, impacts: np.ndarray, confidence: float, method: str
) -> pd.DataFrame:
    df = pd.DataFrame(
        {
            "store": np.asarray(ev["store"].values).astype(str),
            "turbulence": np.asarray(ev["turbulence"].values).astype(str),
            "n": np.asarray(trials, dtype=np.int64),
            "k": np.asarray(impacts, dtype=np.int64),
        }
    )
    g = df.groupby(["store", "turbulence"], sort=False)[["n", "k"]].sum().reset_index()
    g.columns = ["store", "turbulence", "n_trials", "n_impacts"]
    order = {lv: i for i, lv in enumerate(LEVELS)}
    g = g.sort_values(
        ["store", "turbulence"], key=lambda c: c.map(order) if c.name == "turbulence" else c
    )
    lo, hi = binomial_interval(
        g["n_impacts"].values, g["n_trials"].values, confidence=confidence, method=method
    )
    g["impact_percent"] = 100.0 * g["n_impacts"] / g["n_trials"]
    g["ci_lower_percent"] = 100.0 * lo
    g["ci_upper_percent"] = 100.0 * hi
    g["paper_percent"] = [
        paper.paper_percent(s, lv) for s, lv in zip(g["store"], g["turbulence"], strict=True)
    ]
    g["paper_percent"] = g["paper_percent"].astype(float)
    g["difference_points"] = g["impact_percent"] - g["paper_percent"]
    return g.reset_index(drop=True)


def turbulence_effect(evaluations: xr.Dataset) -> pd.DataFrame:
    """How turbulence moves each trajectory relative to its calm twin at the same (V, alpha).

    For every store and turbulent level: the mean and standard deviation of the change of
    ``min_clearance`` against the ``none`` trajectory at the same airspeed and alpha, and the
    fractions of trajectories that turbulence turns from clear to impact and from impact to
    clear. The net change of the impact probability is their difference.

    Returns
    -------
    pandas.DataFrame
        Columns ``store``, ``turbulence``, ``mean_change_m``, ``std_change_m``,
        ``to_impact_percent``, ``to_clear_percent``, ``net_points``.
    """
    df = pd.DataFrame(
        {
            "store": np.asarray(evaluations["store"].values).astype(str),
            "turbulence": np.asarray(evaluations["turbulence"].values).astype(str),
            "airspeed": evaluations["airspeed"].values,
            "alpha": evaluations["alpha"].values,
            "c": evaluations["min_clearance"].values,
            "impact": evaluations["impact"].values.astype(bool),
        }
    )
    calm = df[df["turbulence"] == "none"][["store", "airspeed", "alpha", "c", "impact"]]
    rows = []
    turb = df[df["turbulence"] != "none"].merge(
        calm, on=["store", "airspeed", "alpha"], suffixes=("", "_calm")
    )
    for (store, level), g in turb.groupby(["store", "turbulence"], sort=False):
        d = g["c"] - g["c_calm"]
        to_impact = 100.0 * float((g["impact"] & ~g["impact_calm"]).mean())
        to_clear = 100.0 * float((~g["impact"] & g["impact_calm"]).mean())
        rows.append(
            {
                "store": store,
                "turbulence": level,
                "mean_change_m": float(d.mean()),
                "std_change_m": float(d.std()),
                "to_impact_percent": to_impact,
                "to_clear_percent": to_clear,
                "net_points": to_impact - to_clear,
            }
        )
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    order = {lv: i for i, lv in enumerate(LEVELS)}
    return out.sort_values(
        ["store", "turbulence"],
        key=lambda c: c.map(order) if c.name == "turbulence" else c,
        ignore_index=True,
    )


def turbulence_effect_from_statistics(statistics: xr.Dataset) -> pd.DataFrame:
    """:func:`turbulence_effect` from per-design-point statistics.

    Each turbulent point is paired with the calm point of the same store and envelope point;
    the clearance changes follow from the points' clearance sums and sums of squares (fixed
    point, so equal to the per-trajectory figures within about 1e-6 m).

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`turbulence_effect`.
    """
    from stochsep.study import clearance_moments

    st = statistics
    store = np.asarray(st["store"].values).astype(str)
    level = np.asarray(st["turbulence"].values).astype(str)
    env = np.asarray(st["envelope_point"].values, dtype=np.int64)
    n = st["n_trials"].values.astype(float)
    k = st["n_impacts"].values.astype(float)
    s1, s2 = clearance_moments(st)
    rows = []
    for sname in dict.fromkeys(store):
        calm = (store == sname) & (level == "none")
        if not calm.any():
            continue
        c_of = np.full(int(env.max()) + 1, np.nan)
        hit_of = np.zeros(int(env.max()) + 1, dtype=bool)
        c_of[env[calm]] = st["clearance_min"].values[calm]
        hit_of[env[calm]] = st["n_impacts"].values[calm] > 0
        for lv in LEVELS[1:]:
            m = (store == sname) & (level == lv)
            if not m.any():
                continue
            c = c_of[env[m]]
            hit = hit_of[env[m]]
            N = float(n[m].sum())
            d1 = float(np.sum(s1[m] - n[m] * c))
            d2 = float(np.sum(s2[m] - 2.0 * c * s1[m] + n[m] * c * c))
            mean = d1 / N
            var = max(d2 - N * mean * mean, 0.0) / (N - 1.0) if N > 1 else float("nan")
            to_impact = 100.0 * float(k[m][~hit].sum()) / N
            to_clear = 100.0 * float((n[m] - k[m])[hit].sum()) / N
            rows.append(
                {
                    "store": sname,
                    "turbulence": lv,
                    "mean_change_m": mean,
                    "std_change_m": float(np.sqrt(var)),
                    "to_impact_percent": to_impact,
                    "to_clear_percent": to_clear,
                    "net_points": to_impact - to_clear,
                }
            )
    return pd.DataFrame(rows)
