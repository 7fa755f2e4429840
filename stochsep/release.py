"""The release airspeed limit at a target risk: P(tail strike) over airspeed, and its limit.

For each store and turbulence level, the probability of a tail strike is estimated on an
airspeed axis, with the store angle of attack alpha_B drawn from a distribution (default:
uniform over ``envelope.alpha``) and, in turbulence, the gust field of each release random.
The **release limit** at a target probability ``p`` is the highest airspeed of the axis at
which the upper confidence bound ``ci_upper <= p``, at that airspeed and at every lower one.

Two estimators (config section ``release_limit``, key ``method``):

* **streamed Monte Carlo**: blocks of :data:`MC_BLOCK` trajectories, each keyed by (study
  seed, store, level, airspeed index, sample index) and its alpha_B by the block, so that a
  cell's result depends on nothing but the config; exact Clopper-Pearson intervals; a cell
  stops at the first block end where every target is decided (``ci_upper <= p`` or
  ``ci_lower > p``), or at its budget;
* **subset simulation** (:func:`stochsep.reliability.subset_simulation`) in the space of
  alpha_B and, in turbulence, the standard-normal innovations of the Dryden gust generator
  (:func:`stochsep.engine.innovations`), with the signed clearance as the limit state.

``auto`` runs Monte Carlo while it can reach the needed bound within its budget and subset
simulation below it. Where subset simulation reaches no failure within its levels, the
probability is reported as 0 and ``ci_upper`` bounds it by the upper confidence bound of
the last level reached (every failure lies below that level's positive threshold).
"""

from __future__ import annotations

import json
import math
import sys
import time
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import chaospy
import numpy as np
import scipy.stats
import xarray as xr

from stochsep.atmosphere import air_density
from stochsep.config import axis_size, load_config
from stochsep.engine import evaluate, gust_points
from stochsep.errors import ConfigError, InputError
from stochsep.paper import KNOT
from stochsep.plunge import plunge_on
from stochsep.reliability import lognormal_interval, subset_simulation
from stochsep.sensitivity.distributions import parse_distribution
from stochsep.trim import cl_limit, level_flight

__all__ = [
    "AIRSPEED_STRIDE",
    "MC_BLOCK",
    "METHOD_NAMES",
    "Cell",
    "ReleaseSettings",
    "clopper_pearson",
    "estimate_cell",
    "monte_carlo_counts",
    "release_limit_upper",
    "release_limits",
    "release_settings",
    "release_study",
    "trim",
]

#: Sample indices of airspeed i start at i * AIRSPEED_STRIDE (streams of cells never meet).
AIRSPEED_STRIDE = 1 << 25
#: ``method`` codes of the output, in order.
METHOD_NAMES = ("monte-carlo", "subset")
#: Monte Carlo trajectories per block: a cell stops at a block end, alpha is keyed per block.
MC_BLOCK = 8192
#: Trim angles of attack outside this range (deg) leave the linear lift model of theory §2.2.
TRIM_RANGE_DEG = (-10.0, 30.0)


@dataclass(frozen=True)
class ReleaseSettings:
    """The checked ``release_limit`` section (SI units; alpha in degree)."""

    airspeeds: np.ndarray
    targets: tuple[float, ...]
    confidence: float
    levels: tuple[str, ...]
    stores: tuple[str, ...]
    alpha: chaospy.Distribution
    method: str
    cl_max: float
    budget: int
    n_per_level: int
    p0: float
    max_levels: int


def _axis(lo: float, hi: float, step: float) -> np.ndarray:
    return lo + step * np.arange(axis_size(lo, hi, step))


def _release_cl_max(cfg: Mapping[str, Any]) -> float:
    """``release_limit.cl_max``, or by default the aircraft's flyable limit (theory §2.3)."""
    value = cfg["release_limit"].get("cl_max")
    if value is not None:
        return float(value)
    ac = cfg["aircraft"]
    return float(cl_limit(ac["cl_max"], ac["stall_margin"]))


def release_settings(cfg: Mapping[str, Any]) -> ReleaseSettings:
    """Check the ``release_limit`` section of a loaded config.

    Parameters
    ----------
    cfg : mapping
        A configuration from :func:`stochsep.load_config`.

    Returns
    -------
    ReleaseSettings
        The airspeed axis (m/s), targets, levels, stores, alpha distribution (deg) and the
        estimators' settings.

    Raises
    ------
    ConfigError
        A target outside (0, 1), an empty or reversed airspeed range, more than 128
        airspeeds, an airspeed whose level-flight trim leaves the linear lift range or no
        flyable airspeed, ``subset.p0`` outside (0, 0.5], an unknown store; each names the
        key and the allowed range.
    """
    sec = cfg["release_limit"]
    lo, hi = (float(v) for v in sec["airspeed"])
    if not lo < hi:
        raise ConfigError(
            f"config key 'release_limit.airspeed': [{lo:g}, {hi:g}] m/s; the first must be "
            "below the second"
        )
    airspeeds = _axis(lo, hi, float(sec["step"]))
    if airspeeds.size > 128 or airspeeds.size < 2:
        raise ConfigError(
            f"config key 'release_limit.step': {sec['step']!r} m/s gives {airspeeds.size} "
            "airspeeds; allowed: 2 to 128 (each airspeed keys 2**25 random streams)"
        )
    targets = tuple(float(t) for t in sec["targets"])
    for i, t in enumerate(targets):
        if not 0.0 < t < 1.0:
            raise ConfigError(
                f"config key 'release_limit.targets[{i}]': {t!r}; allowed: (0, 1), a "
                "probability of a tail strike"
            )
    p0 = float(sec["subset"]["p0"])
    if not 0.0 < p0 <= 0.5:
        raise ConfigError(f"config key 'release_limit.subset.p0': {p0!r}; allowed: (0, 0.5]")
    n_level = int(sec["subset"]["n_per_level"])
    if abs(n_level * p0 - round(n_level * p0)) > 1e-9 * n_level or round(n_level * p0) < 1:
        raise ConfigError(
            f"config key 'release_limit.subset.n_per_level': {n_level} with p0 = {p0:g}; "
            "n_per_level * p0 must be a whole number >= 1"
        )
    stores = tuple(sec["stores"]) if sec["stores"] is not None else tuple(cfg["stores"])
    for i, st in enumerate(stores):
        if st not in cfg["stores"]:
            raise ConfigError(
                f"config key 'release_limit.stores[{i}]': {st!r} is not one of the stores "
                f"{list(cfg['stores'])}"
            )
    spec = sec["alpha"]
    if spec is None:
        a0, a1 = (float(v) for v in cfg["envelope"]["alpha"])
        spec = {"distribution": "uniform", "lower": a0, "upper": a1}
    alpha = parse_distribution(spec, key="release_limit.alpha")
    max_levels = sec["subset"]["max_levels"]
    if max_levels is None:
        max_levels = max(2, math.ceil(math.log(0.1 * min(targets)) / math.log(p0)) + 1)
    s = ReleaseSettings(
        airspeeds=airspeeds,
        targets=targets,
        confidence=float(sec["confidence"]),
        levels=tuple(sec["levels"]),
        stores=stores,
        alpha=alpha,
        method=str(sec["method"]),
        cl_max=_release_cl_max(cfg),
        budget=int(sec["monte_carlo"]["budget"]),
        n_per_level=n_level,
        p0=p0,
        max_levels=int(max_levels),
    )
    _check_trim(cfg, s)
    return s


def trim(cfg: Mapping[str, Any], airspeeds: np.ndarray, cl_max: float | None = None) -> xr.Dataset:
    """The aircraft's level-flight trim over an airspeed axis (theory §2.2, §2.3).

    Parameters
    ----------
    cfg : mapping
        A loaded configuration (``aircraft``, ``atmosphere``).
    airspeeds : numpy.ndarray
        True airspeeds (m/s), shape (n,).
    cl_max : float, optional
        Largest trim lift coefficient the aircraft can fly (1); default the aircraft's,
        ``aircraft.cl_max / aircraft.stall_margin**2`` (:func:`stochsep.trim.level_flight`).

    Returns
    -------
    xarray.Dataset
        Over ``airspeed``: ``aircraft_pitch`` (degree), ``trim_lift_coefficient`` (1) and
        ``flyable`` (1 where the trim lift coefficient is at most ``cl_max``).
    """
    rho = air_density(cfg["atmosphere"])
    v = np.asarray(airspeeds, dtype=float)
    tr = level_flight(v, cfg, rho)
    cl = tr.cl
    pitch = np.degrees(tr.pitch)
    if cl_max is None:
        cl_max = float(tr.limit)
    return xr.Dataset(
        {
            "aircraft_pitch": ("airspeed", pitch, {"units": "degree", "long_name": "aircraft pitch attitude alpha_A at release (level-flight trim)"}),
            "trim_lift_coefficient": ("airspeed", cl, {"units": "1", "long_name": "lift coefficient of level flight, m_A g / (q S_W)"}),
            "flyable": ("airspeed", (cl <= cl_max).astype(np.int8), {"units": "1", "long_name": "1 where the trim lift coefficient is at most release_limit.cl_max (default aircraft.cl_max / aircraft.stall_margin**2)", "cl_max": cl_max}),
        },
        coords={"airspeed": ("airspeed", v, {"units": "m s-1", "long_name": "aircraft true airspeed at release"})},
    )  # fmt: skip


def _check_trim(cfg: Mapping[str, Any], s: ReleaseSettings) -> None:
    tr = trim(cfg, s.airspeeds, s.cl_max)
    pitch = tr["aircraft_pitch"].values
    bad = (pitch < TRIM_RANGE_DEG[0]) | (pitch > TRIM_RANGE_DEG[1])
    if cfg["aircraft"].get("pitch_attitude") is None and bad.any():
        i = int(np.argmax(bad))
        raise ConfigError(
            f"config key 'release_limit.airspeed': at {s.airspeeds[i]:g} m/s the level-flight "
            f"trim needs a pitch attitude of {pitch[i]:.1f} deg, outside the linear lift range "
            f"[{TRIM_RANGE_DEG[0]:g}, {TRIM_RANGE_DEG[1]:g}] deg of the aircraft model"
        )
    if not tr["flyable"].values.any():
        cl = tr["trim_lift_coefficient"].values
        raise ConfigError(
            f"config key 'release_limit.airspeed': no airspeed of the axis is flyable (trim "
            f"lift coefficient {cl.min():.2f} to {cl.max():.2f} > release_limit.cl_max "
            f"{s.cl_max:g}); allowed: airspeeds whose trim lift coefficient is at most cl_max"
        )


def clopper_pearson(k: int, n: int, confidence: float) -> tuple[float, float]:
    """Exact (Clopper-Pearson) two-sided interval of a binomial proportion k / n.

    Parameters
    ----------
    k, n : int
        Impacts and trials, 0 <= k <= n, n >= 1.
    confidence : float
        Two-sided confidence level in (0, 1).

    Returns
    -------
    tuple of float
        ``(lower, upper)`` (1); lower is 0 for k = 0 and upper is 1 for k = n.
    """
    a = 0.5 * (1.0 - confidence)
    lo = 0.0 if k == 0 else float(scipy.stats.beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(scipy.stats.beta.ppf(1.0 - a, k + 1, n - k))
    return lo, hi


def _key(*words: Any) -> int:
    return zlib.crc32("/".join(str(w) for w in words).encode())


def _cell_config(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The study config with its own stream key for the release-limit trajectories."""
    out = dict(cfg)
    out["study"] = f"{cfg['study']}.release-limit"
    return load_config(out)


def _samples(
    cfg: Mapping[str, Any],
    store: str,
    level: str,
    airspeed: float,
    alpha: np.ndarray,
    index: np.ndarray,
) -> xr.Dataset:
    st = cfg["stores"][store]
    n = alpha.size
    return xr.Dataset(
        {
            "mass": ("sample", np.full(n, float(st["mass"]))),
            "length": ("sample", np.full(n, float(st["length"]))),
            "diameter": ("sample", np.full(n, float(st["diameter"]))),
            "airspeed": ("sample", np.full(n, float(airspeed))),
            "alpha": ("sample", np.asarray(alpha, dtype=float)),
            "turbulence": ("sample", np.full(n, level)),
            "store": ("sample", np.full(n, store)),
        },
        coords={"sample": np.asarray(index, dtype=np.int64)},
    )


@dataclass(frozen=True)
class Cell:
    """One (store, level, airspeed) cell of the stage."""

    store: str
    level: str
    index: int
    airspeed: float


def _mc_block(
    cfg: Mapping[str, Any], s: ReleaseSettings, cell: Cell, b: int, threads: int | None
) -> tuple[int, int]:
    """Block b of the cell's Monte Carlo: (trials, impacts); alpha keyed by the block."""
    rng = np.random.default_rng(
        [int(cfg["seed"]), _key("release", cell.store, cell.level), cell.index, b]
    )
    lo = b * MC_BLOCK
    n = min(MC_BLOCK, AIRSPEED_STRIDE - lo)
    alpha = np.asarray(s.alpha.inv(rng.random(n)), dtype=float).reshape(-1)
    index = cell.index * AIRSPEED_STRIDE + lo + np.arange(n)
    res = evaluate(
        _samples(cfg, cell.store, cell.level, cell.airspeed, alpha, index), cfg, threads=threads
    )
    return n, int(res["impact"].values.sum())


def monte_carlo_counts(
    cfg: Mapping[str, Any], s: ReleaseSettings, cell: Cell, n: int, threads: int | None = None
) -> tuple[int, int]:
    """The cell's first ``n`` Monte Carlo trajectories (whole blocks): (trials, impacts).

    The same trajectories as the stage's Monte Carlo (blocks of :data:`MC_BLOCK`), for
    cross-checks and benchmarks.
    """
    trials = impacts = 0
    b = 0
    while trials < n:
        dn, dk = _mc_block(cfg, s, cell, b, threads)
        trials, impacts, b = trials + dn, impacts + dk, b + 1
    return trials, impacts


def _needed(k: int, n: int, target: float, confidence: float) -> float:
    """Trials at which ci_upper would reach ``target`` if the observed rate held (inf if never)."""
    p = k / n
    if p >= target:
        return math.inf
    if k == 0:
        return -math.log(0.5 * (1.0 - confidence)) / target
    hi = clopper_pearson(k, n, confidence)[1]
    return n * ((hi - p) / (target - p)) ** 2


def _monte_carlo(
    cfg: Mapping[str, Any], s: ReleaseSettings, cell: Cell, threads: int | None, auto: bool
) -> tuple[int, int, bool]:
    """Stream the cell's blocks; return (trials, impacts, hand over to subset simulation)."""
    n = k = 0
    b = 0
    while n < s.budget:
        dn, dk = _mc_block(cfg, s, cell, b, threads)
        n, k, b = n + dn, k + dk, b + 1
        lo, hi = clopper_pearson(k, n, s.confidence)
        open_ = [t for t in s.targets if lo <= t < hi]
        if not open_:
            return n, k, False
        # a target that Monte Carlo cannot decide within the budget, with the rate below it:
        # subset simulation answers every target at once
        if auto and any(_needed(k, n, t, s.confidence) > s.budget > n for t in open_ if k / n < t):
            return n, k, True
    return n, k, False


def _subset(
    cfg: Mapping[str, Any], s: ReleaseSettings, cell: Cell, threads: int | None
) -> xr.Dataset:
    """Subset simulation of the cell over alpha_B and (in turbulence) the gust innovations."""
    turbulent = cell.level != "none"
    probe = _samples(cfg, cell.store, cell.level, cell.airspeed, np.zeros(1), np.zeros(1, int))
    K = gust_points(probe, cfg) if turbulent else 0
    params: dict[str, Any] = {"alpha": s.alpha}
    znames = [f"z{j:04d}" for j in range(3 * K)]
    # the aircraft's plunge (theory §4.5): its stationary start's deviate, steered with the
    # gusts (the plunge is driven by the same field)
    aname = ["z_a"] if turbulent and plunge_on(cfg) else []
    params.update({z: chaospy.Normal(0.0, 1.0) for z in [*znames, *aname]})

    def limit_state(ds: xr.Dataset) -> np.ndarray:
        ids = ds["sample"].values
        samples = _samples(cfg, cell.store, cell.level, cell.airspeed, ds["alpha"].values, ids)
        Z = None
        if turbulent:
            var = ds.variables  # (a Variable per name: no DataArray built per column)
            Z = np.stack([var[z].values for z in znames], axis=1).reshape(ids.size, K, 3)
            if aname:
                Za = np.zeros((ids.size, K, 4))
                Za[:, :, :3] = Z
                Za[:, 0, 3] = var["z_a"].values
                Z = Za
        res = evaluate(samples, cfg, threads=threads, innovations=Z)
        return res["min_clearance"].values

    seed = _key("release-subset", cfg["seed"], cell.store, cell.level, cell.index)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a cell that stays clear is reported
        return subset_simulation(
            limit_state,
            params,
            n_per_level=s.n_per_level,
            p0=s.p0,
            seed=seed,
            max_levels=s.max_levels,
        )


def _subset_estimate(ss: xr.Dataset, confidence: float) -> dict[str, Any]:
    # intervals on the fully correlated CoV (sum of the level CoVs): over repeated seeds the
    # one on the uncorrelated CoV covers too seldom (stochsep.reliability.subset_simulation)
    p = float(ss["probability"])
    if ss.attrs["converged"]:
        cov = float(ss["cov"])
        lo, hi = lognormal_interval(p, float(ss["cov_upper"]), confidence)
    else:
        # no failure within max_levels: P <= P(g <= b) of the last threshold b > 0 reached
        cond = ss["conditional_probability"].values[:-1]
        dlt = ss["level_cov"].values[:-1]
        bound, cov_b = float(np.prod(cond)), float(np.sum(dlt))
        p, cov, lo, hi = 0.0, math.nan, 0.0, lognormal_interval(bound, cov_b, confidence)[1]
    return {
        "probability": p,
        "ci_lower": lo,
        "ci_upper": hi,
        "cov": cov,
        "n_calls": int(ss["n_calls"]),
        "method": 1,
        "converged": int(ss.attrs["converged"]),
    }


def estimate_cell(
    cfg: Mapping[str, Any], s: ReleaseSettings, cell: Cell, threads: int | None = None
) -> dict[str, Any]:
    """P(tail strike) of one cell by the configured method.

    Parameters
    ----------
    cfg : mapping
        The study configuration with the release-limit stream key (see :func:`release_study`).
    s : ReleaseSettings
        From :func:`release_settings`.
    cell : Cell
        Store, level, airspeed index and airspeed (m/s).
    threads : int, optional
        Numba threads.

    Returns
    -------
    dict
        ``probability``, ``ci_lower``, ``ci_upper`` (1, at ``s.confidence``), ``cov`` (1),
        ``n_calls`` (trajectories), ``method`` (index into :data:`METHOD_NAMES`) and
        ``converged`` (0 when subset simulation reached no failure: probability 0, ci_upper
        a bound).
    """
    if s.method == "subset":
        return _subset_estimate(_subset(cfg, s, cell, threads), s.confidence)
    n, k, hand_over = _monte_carlo(cfg, s, cell, threads, auto=s.method == "auto")
    if hand_over:
        try:
            est = _subset_estimate(_subset(cfg, s, cell, threads), s.confidence)
            est["n_calls"] += n
            return est
        except InputError:  # a limit state without a usable threshold: keep Monte Carlo
            pass
    lo, hi = clopper_pearson(k, n, s.confidence)
    p = k / n
    cov = math.sqrt((1.0 - p) / (n * p)) if k else math.nan
    return {
        "probability": p,
        "ci_lower": lo,
        "ci_upper": hi,
        "cov": cov,
        "n_calls": n,
        "method": 0,
        "converged": 1,
    }


def release_limits(
    ci_upper: xr.DataArray, targets: tuple[float, ...], airspeeds: np.ndarray
) -> tuple[np.ndarray, dict[str, str]]:
    """The release limit per (store, turbulence, target) from ``ci_upper``.

    Parameters
    ----------
    ci_upper : xarray.DataArray
        Upper confidence bound over ``(store, turbulence, airspeed)``.
    targets : tuple of float
        Target probabilities.
    airspeeds : numpy.ndarray
        The airspeed axis (m/s), rising.

    Returns
    -------
    limits : numpy.ndarray
        (store, turbulence, target), m/s: the highest airspeed at which ``ci_upper <= target``
        there and at every lower airspeed; NaN where the lowest airspeed already fails.
    reasons : dict of str to str
        ``"store/level/target"`` -> why the limit is NaN.
    """
    up = ci_upper.transpose("store", "turbulence", "airspeed").values
    ns, nl, _ = up.shape
    limits = np.full((ns, nl, len(targets)), np.nan)
    reasons: dict[str, str] = {}
    for i in range(ns):
        for j in range(nl):
            for q, t in enumerate(targets):
                ok = up[i, j] <= t
                run = int(np.argmin(ok)) if not ok.all() else ok.size
                if run:
                    limits[i, j, q] = airspeeds[run - 1]
                else:
                    key = f"{ci_upper['store'].values[i]}/{ci_upper['turbulence'].values[j]}/{t:g}"
                    reasons[key] = (
                        f"ci_upper {up[i, j, 0]:.3g} > target {t:g} already at the lowest "
                        f"airspeed {airspeeds[0]:g} m/s"
                    )
    return limits, reasons


def release_limit_upper(ds: xr.Dataset) -> xr.DataArray:
    """The other end of each release limit's interval: the first airspeed proven above target.

    The stage's limit (``release_limit``) is the highest airspeed up to which every airspeed
    has ``ci_upper`` <= target. Above it the cells are either undecided or ``ci_lower`` >
    target; the first airspeed above the limit with ``ci_lower`` > target is this bound (the
    first of the axis where the limit is NaN). Where P rises with airspeed, the airspeed at
    which P reaches the target lies between the two: ``[release_limit,
    release_limit_upper]`` is the limit's interval, at the stage's confidence at either end, and
    no narrower than the airspeed step.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`release_study`'s result.

    Returns
    -------
    xarray.DataArray
        Over (``store``, ``turbulence``, ``target``), m/s; +inf where no airspeed of the axis
        above the limit has ``ci_lower`` > target.
    """
    lo = ds["ci_lower"].transpose("store", "turbulence", "airspeed").values
    lim = ds["release_limit"].transpose("store", "turbulence", "target").values
    v = np.asarray(ds["airspeed"].values, dtype=float)
    targets = np.asarray(ds["target"].values, dtype=float)
    out = np.full(lim.shape, np.inf)
    for i, j, q in np.ndindex(*lim.shape):
        above = (lo[i, j] > targets[q]) & ~(v <= lim[i, j])  # NaN limit: every airspeed
        if above.any():
            out[i, j, q] = v[int(np.argmax(above))]
    return xr.DataArray(
        out,
        dims=("store", "turbulence", "target"),
        coords={k: ds[k] for k in ("store", "turbulence", "target")},
        attrs={
            "units": "m s-1",
            "long_name": "lowest airspeed above release_limit with ci_lower > target (inf: none "
            "on the axis); [release_limit, this] is the limit's interval",
        },
    )


def release_study(
    config: Any = None, *, threads: int | None = None, progress: bool = False
) -> xr.Dataset:
    """Impact probability over airspeed and the release limits, for every store and level.

    Parameters
    ----------
    config : path, mapping or loaded configuration, optional
        The study configuration (section ``release_limit``).
    threads : int, optional
        Numba threads (results do not depend on it).
    progress : bool, optional
        Print one line per store and level to standard error.

    Returns
    -------
    xarray.Dataset
        ``impact_probability``, ``ci_lower``, ``ci_upper``, ``cov``, ``n_calls``, ``method``
        over ``(store, turbulence, airspeed)``; ``release_limit`` (m/s) and
        ``release_limit_knots`` (knot) over ``(store, turbulence, target)``; the trim
        (``aircraft_pitch``, ``trim_lift_coefficient``, ``flyable``) and ``airspeed_knots``
        over ``airspeed``. Attribute ``limit_reasons`` (JSON) says why a limit is NaN.
    """
    cfg = _cell_config(load_config(config))
    s = release_settings(cfg)
    shape = (len(s.stores), len(s.levels), s.airspeeds.size)
    fields = {k: np.zeros(shape) for k in ("probability", "ci_lower", "ci_upper", "cov")}
    ints = {k: np.zeros(shape, dtype=np.int64) for k in ("n_calls", "method", "converged")}
    for i, store in enumerate(s.stores):
        for j, level in enumerate(s.levels):
            t0 = time.perf_counter()
            for q, v in enumerate(s.airspeeds):
                est = estimate_cell(cfg, s, Cell(store, level, q, float(v)), threads)
                for k in fields:
                    fields[k][i, j, q] = est[k]
                for k in ints:
                    ints[k][i, j, q] = est[k]
            if progress:
                print(
                    f"release_limit: store {store}, {level}: {s.airspeeds.size} airspeeds, "
                    f"{int(ints['n_calls'][i, j].sum()):,} trajectories, "
                    f"{int(ints['method'][i, j].sum())} by subset simulation, "
                    f"{time.perf_counter() - t0:.1f} s",
                    file=sys.stderr,
                    flush=True,
                )
    return _dataset(cfg, s, fields, ints)


def _dataset(
    cfg: Mapping[str, Any],
    s: ReleaseSettings,
    fields: Mapping[str, np.ndarray],
    ints: Mapping[str, np.ndarray],
) -> xr.Dataset:
    dims = ("store", "turbulence", "airspeed")
    conf = f"{100 * s.confidence:g} %"
    ds = trim(cfg, s.airspeeds, s.cl_max)
    ds = ds.assign_coords(
        store=("store", list(s.stores), {"long_name": "store name"}),
        turbulence=("turbulence", list(s.levels), {"long_name": "turbulence level"}),
        target=("target", np.asarray(s.targets), {"units": "1", "long_name": "target probability of a tail strike"}),
    )  # fmt: skip
    ds["airspeed_knots"] = ("airspeed", s.airspeeds / KNOT, {"units": "knot", "long_name": "aircraft true airspeed at release (KTAS)"})  # fmt: skip
    ds["impact_probability"] = (dims, fields["probability"], {"units": "1", "long_name": "probability of a tail strike"})  # fmt: skip
    ds["ci_lower"] = (dims, fields["ci_lower"], {"units": "1", "long_name": f"lower bound of the two-sided {conf} confidence interval of impact_probability"})  # fmt: skip
    ds["ci_upper"] = (dims, fields["ci_upper"], {"units": "1", "long_name": f"upper bound of the two-sided {conf} confidence interval of impact_probability"})  # fmt: skip
    ds["cov"] = (dims, fields["cov"], {"units": "1", "long_name": "coefficient of variation of impact_probability (NaN without impacts)"})  # fmt: skip
    ds["n_calls"] = (dims, ints["n_calls"], {"units": "1", "long_name": "trajectories evaluated for the cell"})  # fmt: skip
    ds["method"] = (dims, ints["method"].astype(np.int8), {"long_name": "estimator of the cell", "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "monte_carlo subset_simulation"})  # fmt: skip
    ds["converged"] = (dims, ints["converged"].astype(np.int8), {"units": "1", "long_name": "0 where subset simulation reached no failure (impact_probability 0, ci_upper a bound)"})  # fmt: skip
    limits, reasons = release_limits(ds["ci_upper"], s.targets, s.airspeeds)
    ldims = ("store", "turbulence", "target")
    ds["release_limit"] = (ldims, limits, {"units": "m s-1", "long_name": "highest airspeed with ci_upper <= target there and at every lower airspeed"})  # fmt: skip
    ds["release_limit_knots"] = (ldims, limits / KNOT, {"units": "knot", "long_name": "release_limit in KTAS"})  # fmt: skip
    flyable = s.airspeeds[ds["flyable"].values.astype(bool)]
    ds.attrs.update(
        {
            "limit_reasons": json.dumps(reasons),
            "lowest_flyable_airspeed": float(flyable.min()),
            "confidence": s.confidence,
            "method_setting": s.method,
            "alpha_distribution": str(s.alpha),
            "monte_carlo_budget": s.budget,
            "subset_n_per_level": s.n_per_level,
            "subset_p0": s.p0,
            "subset_max_levels": s.max_levels,
            "interval_note": (
                "Monte Carlo: exact Clopper-Pearson; subset simulation: lognormal with the "
                "chain-correlated CoV of fully correlated levels (cov_upper); without a "
                "failure, ci_upper bounds P by the last level"
            ),
        }
    )
    return ds
