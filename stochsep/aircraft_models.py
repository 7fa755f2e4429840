"""The study under each aircraft model, each recalibrated (config section ``aircraft_models``).

The paper's aircraft only carries the door and the tail: the store falls through the free
stream and the aircraft flies on undisturbed. An *aircraft model* switches on some of the
aircraft's effects beyond the paper (:data:`EFFECTS`; theory §4.4, §4.5): ``paper`` none of
them, ``downwash`` the wing's downwash at the store (``aircraft.flow_field.model:
horseshoe``), ``plunge`` the aircraft moving in the same gusts (``aircraft.gust_response:
plunge``), ``downwash+plunge`` both.
For each model (:func:`aircraft_models_study`):

1. **Recalibration.** The tail height (``aircraft.tail.height``) is fitted again so that the
   calibration case (``calibrate.store``, ``calibrate.level``: store I without turbulence)
   gives the paper's value (``calibrate.target``), by the ``calibrate`` rule's scan and
   bisection (:func:`stochsep.calibration.calibrate`): the paper's lost Figure 2, the
   aircraft's geometry, is what the calibration stands for, and every model is compared
   with the paper on that footing.
2. **Table 2.** The main run's envelope design (:func:`stochsep.sampling.design_points`)
   evaluated as the evaluate jobs do (:func:`stochsep.study.evaluate_range`), with the model
   and its height, reduced to per-point statistics, and integrated as the main run's table
   is (:func:`stochsep.fields.impact_table_from_statistics`): each cell with its named
   interval, each turbulence effect (turbulent − calm on the same points) with its paired
   standard error. Every model runs the same trajectories' random streams (the same gusts),
   so a change between two models is paired too: its standard error comes from the
   per-trajectory differences of the two models' strikes (:func:`paired_change_se`), far below
   that of two independent estimates.
3. **Release limits.** The release-limit stage (:func:`stochsep.release.release_study`) at
   one target (``aircraft_models.release.target``) and its levels (calm and strong), each
   limit with its interval (:func:`stochsep.release.release_limit_upper`).

Only the reduced numbers are kept (:func:`aircraft_models_study`'s Dataset); the layout is
theory §10.10. Adding a model is an entry in :data:`MODELS` (its effects), and a new effect an
entry in :data:`EFFECTS` (its config key, off and on).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from stochsep.config import LEVELS, load_config, set_key
from stochsep.errors import ConfigError

if TYPE_CHECKING:  # config loading imports this module: xarray only where a study runs
    import xarray as xr

__all__ = [
    "CHUNK",
    "EFFECTS",
    "MODELS",
    "NOT_YET",
    "ModelsSettings",
    "aircraft_models_study",
    "check_section",
    "clearance_change_sd",
    "model_config",
    "models_settings",
    "paired_change_se",
]

#: Each of the aircraft's effects beyond the paper: (config key, value off, value on).
EFFECTS: dict[str, tuple[str, Any, Any]] = {
    "downwash": ("aircraft.flow_field.model", "none", "horseshoe"),
    "plunge": ("aircraft.gust_response", "none", "plunge"),
}

#: Each aircraft model this version runs: the effects it switches on (every other one off).
MODELS: dict[str, tuple[str, ...]] = {
    "paper": (),
    "downwash": ("downwash",),
    "plunge": ("plunge",),
    "downwash+plunge": ("downwash", "plunge"),
}

#: Aircraft models that need an effect not implemented yet, and what they wait for.
NOT_YET: dict[str, str] = {}

#: Trajectories evaluated at once (their per-trajectory strikes are kept for the pairing).
CHUNK = 1 << 18

#: The calibrated key.
HEIGHT = "aircraft.tail.height"


@dataclass(frozen=True)
class ModelsSettings:
    """The checked ``aircraft_models`` section."""

    models: tuple[str, ...]
    grid: dict[str, int]
    realizations: int
    main_design: bool
    target: float
    levels: tuple[str, ...]
    budget: int


def check_section(cfg: Mapping[str, Any]) -> None:
    """Refuse an ``aircraft_models`` section the study could not run (config loading calls it).

    Raises
    ------
    ConfigError
        A model this version does not know (the message names the key, the models it runs
        and, for a model not implemented yet, what it waits for); where the
        section is enabled, a calibration store that is not one of the study's stores.
    """
    sec = cfg["aircraft_models"]
    allowed = ", ".join(repr(m) for m in MODELS)
    for i, name in enumerate(sec["models"]):
        if name not in MODELS:
            why = (
                f" ({name!r} needs {NOT_YET[name]}, not implemented yet)" if name in NOT_YET else ""
            )
            raise ConfigError(
                f"config key 'aircraft_models.models[{i}]': {name!r} is not allowed{why}; "
                f"expected one of {allowed}"
            )
    if sec["enabled"] and cfg["calibrate"]["store"] not in cfg["stores"]:
        raise ConfigError(
            f"config key 'calibrate.store': {cfg['calibrate']['store']!r} is not one of the "
            f"stores {list(cfg['stores'])} (aircraft_models recalibrates every model on it)"
        )


def models_settings(cfg: Mapping[str, Any]) -> ModelsSettings:
    """The ``aircraft_models`` section of a loaded config, with its defaults resolved."""
    check_section(cfg)
    sec = cfg["aircraft_models"]
    env = cfg["envelope"]
    grid = dict(sec["grid"] or env["grid"])
    k = int(sec["realizations"] or env["realizations"])
    rel = sec["release"]
    budget = rel["budget"] or cfg["release_limit"]["monte_carlo"]["budget"]
    return ModelsSettings(
        models=tuple(sec["models"]),
        grid={"airspeed": int(grid["airspeed"]), "alpha": int(grid["alpha"])},
        realizations=k,
        main_design=grid == dict(env["grid"]) and k == int(env["realizations"]),
        target=float(rel["target"]),
        levels=tuple(lv for lv in LEVELS if lv in rel["levels"]),
        budget=int(budget),
    )


def model_config(config: Mapping[str, Any], model: str) -> dict[str, Any]:
    """The study's configuration with ``model``'s effects on and every other effect off.

    Raises
    ------
    ConfigError
        An unknown model.
    """
    if model not in MODELS:
        raise ConfigError(
            f"aircraft model {model!r}: expected one of {', '.join(repr(m) for m in MODELS)}"
        )
    cfg = load_config(config)
    for effect, (key, off, on) in EFFECTS.items():
        cfg = set_key(cfg, key, on if effect in MODELS[model] else off)
    return load_config(cfg)


def _study_config(cfg: Mapping[str, Any], s: ModelsSettings) -> dict[str, Any]:
    """The config with the section's envelope grid and realisations (the main run's by default)."""
    out = dict(cfg)
    out["envelope"] = {**cfg["envelope"], "grid": dict(s.grid), "realizations": s.realizations}
    return load_config(out)


def _release_config(cfg: Mapping[str, Any], s: ModelsSettings) -> dict[str, Any]:
    out = dict(cfg)
    rl = cfg["release_limit"]
    out["release_limit"] = {
        **rl,
        "targets": [s.target],
        "levels": list(s.levels),
        "monte_carlo": {**rl["monte_carlo"], "budget": s.budget},
    }
    return load_config(out)


def _log(progress: bool, msg: str) -> None:
    if progress:
        print(f"aircraft_models: {msg}", file=sys.stderr, flush=True)


def _envelope(
    design: xr.Dataset, cfg: Mapping[str, Any], threads: int | None
) -> tuple[xr.Dataset, np.ndarray, np.ndarray, np.ndarray]:
    """The design's per-point statistics under ``cfg``; every trajectory's strike, flyable, clearance.

    The statistics are the evaluate jobs' (:func:`stochsep.study.evaluate_range`, gathered by
    :func:`stochsep.study.combine_partials` and :func:`stochsep.study.point_statistics`); the
    strikes (bool, one per trajectory, in trajectory order) are kept for the pairing of two
    models, the clearances (m) for :func:`clearance_change_sd`; neither is written.
    """
    from stochsep.sampling import n_trajectories
    from stochsep.study import blocks, combine_partials, evaluate_range, point_statistics

    n = n_trajectories(design)
    hits = np.zeros(n, dtype=bool)
    fly = np.zeros(n, dtype=bool)
    clear = np.zeros(n)
    parts = []
    for lo, hi in blocks(0, n, CHUNK):
        part, rec = evaluate_range(design, cfg, lo, hi, records=("all", 1), threads=threads)
        parts.append(part)
        if rec is None:  # pragma: no cover - records "all" keeps every trajectory
            raise RuntimeError("evaluate_range kept no records")
        idx = np.asarray(rec["sample"].values, dtype=np.int64)
        hits[idx] = np.asarray(rec["impact"].values, dtype=bool)
        fly[idx] = np.asarray(rec["flyable"].values, dtype=bool)
        clear[idx] = np.asarray(rec["min_clearance"].values, dtype=float)
    return point_statistics(design, combine_partials(parts)), hits, fly, clear


def clearance_change_sd(
    design: xr.Dataset, clearance: np.ndarray, flyable: np.ndarray, store: str, level: str
) -> float:
    """The standard deviation (m) of the clearance change that turbulence makes, in one cell.

    Every turbulent trajectory of the cell (``store``, ``level``) against the calm trajectory
    of its envelope point (same store inputs, airspeed and angle of attack): the spread of
    ``clearance_turbulent - clearance_calm`` over the cell's flyable trajectories. It measures
    how far the gusts move the store *relative to the tail*, which alone decides a strike:
    with the aircraft's plunge the tail moves in the same gusts. NaN for the calm level or a
    cell without flyable trajectories.
    """
    if level == "none":
        return float("nan")
    st = np.asarray(design["store"].values).astype(str)
    lv = np.asarray(design["turbulence"].values).astype(str)
    ep = np.asarray(design["envelope_point"].values, dtype=np.int64)
    first = np.asarray(design["first_sample"].values, dtype=np.int64)
    reps = np.asarray(design["realizations"].values, dtype=np.int64)
    calm = {int(e): int(f) for e, f in zip(ep[(st == store) & (lv == "none")], first[(st == store) & (lv == "none")], strict=True)}  # fmt: skip
    diffs = []
    for p in np.flatnonzero((st == store) & (lv == level)):
        c = calm.get(int(ep[p]))
        if c is None or not flyable[c]:
            continue
        sl = slice(first[p], first[p] + reps[p])
        d = clearance[sl][flyable[sl]] - clearance[c]
        diffs.append(d)
    d = np.concatenate(diffs) if diffs else np.zeros(0)
    return float(np.std(d, ddof=1)) if d.size > 1 else float("nan")


def paired_change_se(
    stats: xr.Dataset,
    hits_a: np.ndarray,
    hits_b: np.ndarray,
    flyable: np.ndarray,
    store: str,
    level: str,
) -> float:
    """Standard error of the change of one cell between two models run on the same streams.

    Both models evaluated the same trajectories (same design, same random streams), so the
    change of the cell's probability, P_b − P_a = Σ_p w_p (mean_r b_pr − mean_r a_pr), has the
    variance Σ_p w_p² s_p² / n_p, where s_p² is the unbiased variance over the point's
    realisations of the paired difference d_pr = b_pr − a_pr of the strikes (in {−1, 0, 1})
    and w_p the cell's quadrature weights (:func:`stochsep.quadrature.cell_weights`). A calm
    point has one realisation and no Monte Carlo error, so the change of a turbulence effect
    (turbulent − calm) between the models has the same standard error as the change of its
    turbulent cell.

    Parameters
    ----------
    stats : xarray.Dataset
        The design's per-point statistics (either model's: the points and flyable counts are
        the same).
    hits_a, hits_b : ndarray of bool, shape (n_trajectories,)
        Each trajectory's strike under the two models, in trajectory order.
    flyable : ndarray of bool, shape (n_trajectories,)
        Whether each trajectory's aircraft can fly (the same under both models).
    store, level : str
        The cell.

    Returns
    -------
    float
        The standard error (1); 0 for a calm cell, NaN where no point is flyable.
    """
    from stochsep.quadrature import cell_weights

    rows, w = cell_weights(stats, store, level)
    if not np.all(np.isfinite(w)):
        return float("nan")
    first = np.asarray(stats["first_sample"].values, dtype=np.int64)
    reps = np.asarray(stats["realizations"].values, dtype=np.int64)
    s2 = np.zeros(rows.size)
    n = np.zeros(rows.size)
    for j, p in enumerate(rows):
        sl = slice(first[p], first[p] + reps[p])
        f = flyable[sl]
        d = hits_b[sl][f].astype(np.int64) - hits_a[sl][f].astype(np.int64)
        n[j] = d.size
        if d.size > 1:
            s2[j] = float(np.var(d, ddof=1))
    use = (w > 0) & (n > 0)
    return float(np.sqrt(np.sum(w[use] ** 2 * s2[use] / n[use])))


def _calibrate(cfg: Mapping[str, Any], threads: int | None) -> xr.Dataset:
    from stochsep.calibration import calibrate

    return calibrate(cfg, key=HEIGHT, threads=threads)


def aircraft_models_study(
    config: Any = None, *, threads: int | None = None, progress: bool = False
) -> xr.Dataset:
    """Table 2, the turbulence effects and the release limits under each aircraft model.

    Parameters
    ----------
    config : path, mapping or loaded configuration, optional
        The study configuration (sections ``aircraft_models``, ``calibrate``, ``envelope``,
        ``fields``, ``release_limit`` and the physics).
    threads : int, optional
        Numba threads (results do not depend on it).
    progress : bool, optional
        One line per model and step on standard error.

    Returns
    -------
    xarray.Dataset
        Over ``model`` (the section's models), ``store``, ``turbulence`` (the envelope's
        levels), ``base_model`` (the models again), ``release_turbulence`` (the release
        levels), ``airspeed`` (the release axis) and ``effect`` (:data:`EFFECTS`): the
        calibrated ``tail_height``, each Table 2 cell with its interval and errors, each
        turbulence effect with its paired standard error, the paper's Table 2, the change of
        every effect between two models with its paired standard error, and the release
        limits with their intervals (theory §10.10 lists every variable).
    """
    import pandas as pd
    import xarray as xr

    from stochsep import paper
    from stochsep.fields import impact_table_from_statistics, provenance
    from stochsep.release import release_limit_upper, release_study
    from stochsep.sampling import design_points, n_trajectories

    base = load_config(config)
    s = models_settings(base)
    cfg = _study_config(base, s)
    f = cfg["fields"]
    stores = list(cfg["stores"])
    levels = [lv for lv in LEVELS if lv in cfg["envelope"]["levels"]]
    design = design_points(cfg, stores=stores, levels=levels)
    n_env = n_trajectories(design)
    nm, ns, nl = len(s.models), len(stores), len(levels)
    cells = {
        k: np.full((nm, ns, nl), np.nan)
        for k in (
            "probability",
            "ci_lower",
            "ci_upper",
            "mc_se",
            "discretisation",
            "effect",
            "effect_se",
            "clearance_change_sd",
        )
    }
    counts = {k: np.zeros((nm, ns, nl), dtype=np.int64) for k in ("n_trials", "n_impacts")}
    significant = np.zeros((nm, ns, nl), dtype=np.int8)
    height = np.zeros(nm)
    p_cal = np.zeros(nm)
    hits: dict[str, np.ndarray] = {}
    flyable: np.ndarray | None = None
    stats0: xr.Dataset | None = None
    releases = []
    for i, model in enumerate(s.models):
        t0 = time.perf_counter()
        mcfg = model_config(cfg, model)
        cal = _calibrate(mcfg, threads)
        height[i] = float(cal.attrs["fitted_value"])
        p_cal[i] = float(cal.attrs["fitted_probability"])
        mcfg = load_config(set_key(mcfg, HEIGHT, height[i]))
        _log(
            progress, f"{model}: tail height {height[i]:+.4f} m ({time.perf_counter() - t0:.1f} s)"
        )
        stats, hits[model], fly, clear = _envelope(design, mcfg, threads)
        for j, st in enumerate(stores):
            for q, lv in enumerate(levels):
                cells["clearance_change_sd"][i, j, q] = clearance_change_sd(
                    design, clear, fly, st, lv
                )
        if flyable is None:
            flyable, stats0 = fly, stats
        elif not np.array_equal(fly, flyable):
            raise RuntimeError(f"aircraft model {model!r} changes which airspeeds can be flown")
        table = impact_table_from_statistics(
            stats, confidence=f["confidence"], method=f["interval"]
        )
        for r in table.itertuples(index=False):
            j, q = stores.index(str(r.store)), levels.index(str(r.turbulence))
            cells["probability"][i, j, q] = r.impact_percent / 100.0
            cells["ci_lower"][i, j, q] = r.ci_lower_percent / 100.0
            cells["ci_upper"][i, j, q] = r.ci_upper_percent / 100.0
            cells["mc_se"][i, j, q] = r.mc_se_percent / 100.0
            cells["discretisation"][i, j, q] = r.discretisation_percent / 100.0
            cells["effect"][i, j, q] = r.effect_points / 100.0
            cells["effect_se"][i, j, q] = r.effect_se_points / 100.0
            significant[i, j, q] = int(bool(r.effect_significant))
            counts["n_trials"][i, j, q] = r.n_trials
            counts["n_impacts"][i, j, q] = r.n_impacts
        _log(
            progress, f"{model}: {n_env:,} envelope trajectories ({time.perf_counter() - t0:.1f} s)"
        )
        rel = release_study(_release_config(mcfg, s), threads=threads)
        releases.append(rel.assign(release_limit_upper=release_limit_upper(rel)))
        _log(
            progress,
            f"{model}: release limits, {int(rel['n_calls'].sum()):,} trajectories "
            f"({time.perf_counter() - t0:.1f} s)",
        )
    assert flyable is not None and stats0 is not None
    change = np.full((nm, nm, ns, nl), np.nan)
    change_se = np.full((nm, nm, ns, nl), np.nan)
    for a, ma in enumerate(s.models):
        for b, mb in enumerate(s.models):
            change[b, a] = cells["effect"][b] - cells["effect"][a]
            for j, st in enumerate(stores):
                for q, lv in enumerate(levels):
                    if lv != "none":
                        change_se[b, a, j, q] = paired_change_se(
                            stats0, hits[ma], hits[mb], flyable, st, lv
                        )
    rel = xr.concat(
        releases,
        dim=pd.Index(list(s.models), name="model"),
        data_vars="all",
        coords="minimal",
        compat="override",
        join="exact",
        combine_attrs="drop_conflicts",
    ).sel(target=s.target)
    table2 = np.array(
        [
            [np.nan if (v := paper.paper_percent(st, lv)) is None else v / 100.0 for lv in levels]
            for st in stores
        ]
    )
    return _dataset(
        cfg,
        s,
        stores=stores,
        levels=levels,
        cells=cells,
        counts=counts,
        significant=significant,
        height=height,
        p_cal=p_cal,
        table2=table2,
        change=change,
        change_se=change_se,
        rel=rel,
        n_env=n_env,
        provenance=provenance(cfg, "the study under each aircraft model, each recalibrated"),
    )


def _model_keys(model: str) -> str:
    return ", ".join(
        f"{key}: {on if effect in MODELS[model] else off}"
        for effect, (key, off, on) in EFFECTS.items()
    )


def _dataset(
    cfg: Mapping[str, Any],
    s: ModelsSettings,
    *,
    stores: Sequence[str],
    levels: Sequence[str],
    cells: Mapping[str, np.ndarray],
    counts: Mapping[str, np.ndarray],
    significant: np.ndarray,
    height: np.ndarray,
    p_cal: np.ndarray,
    table2: np.ndarray,
    change: np.ndarray,
    change_se: np.ndarray,
    rel: xr.Dataset,
    n_env: int,
    provenance: Mapping[str, Any],
) -> xr.Dataset:
    import xarray as xr

    f = cfg["fields"]
    cal = cfg["calibrate"]
    conf = f"{100 * f['confidence']:g} %"
    rconf = f"{100 * float(rel.attrs['confidence']):g} %"
    dims = ("model", "store", "turbulence")
    pair = ("model", "base_model", "store", "turbulence")
    rdims = ("model", "release_store", "release_turbulence")
    rel = rel.rename(store="release_store", turbulence="release_turbulence")
    rel_store = [str(x) for x in rel["release_store"].values]
    effects = list(EFFECTS)
    models = list(s.models)
    ds = xr.Dataset(
        {
            "effect_on": (("model", "effect"), np.array([[int(e in MODELS[m]) for e in effects] for m in models], dtype=np.int8).reshape(len(models), len(effects)), {"units": "1", "long_name": "1 where the model switches the aircraft's effect on"}),
            "model_keys": ("model", np.array([_model_keys(m) for m in models], dtype=object), {"long_name": "the config keys the model sets"}),
            "tail_height": ("model", height, {"units": "m", "long_name": f"{HEIGHT} fitted so that store {cal['store']} ({cal['level']}) gives calibrate.target"}),
            "calibrated_probability": ("model", p_cal, {"units": "1", "long_name": f"envelope impact probability of store {cal['store']} ({cal['level']}) at the fitted tail height"}),
            "impact_probability": (dims, cells["probability"], {"units": "1", "long_name": "envelope impact probability (Table 2 cell; trapezoid rule on a grid)"}),
            "ci_lower": (dims, cells["ci_lower"], {"units": "1", "long_name": f"lower end of the cell's interval: the discretisation estimate for a calm cell, the {conf} Monte Carlo interval for a turbulent one"}),
            "ci_upper": (dims, cells["ci_upper"], {"units": "1", "long_name": "upper end of the cell's interval (as ci_lower)"}),
            "mc_se": (dims, cells["mc_se"], {"units": "1", "long_name": "Monte Carlo standard error of the cell (0 for a calm one)"}),
            "discretisation": (dims, cells["discretisation"], {"units": "1", "long_name": "discretisation estimate of the cell, |P_h - P_2h|"}),
            "turbulence_effect": (dims, cells["effect"], {"units": "1", "long_name": "turbulent - calm envelope impact probability on the same points (NaN for the calm level)"}),
            "turbulence_effect_se": (dims, cells["effect_se"], {"units": "1", "long_name": "paired standard error of turbulence_effect"}),
            "clearance_change_sd": (dims, cells["clearance_change_sd"], {"units": "m", "long_name": "standard deviation of the clearance change turbulence makes (turbulent - calm trajectory of the same envelope point), over the cell's flyable trajectories: the store's motion relative to the tail (NaN for the calm level)"}),
            "effect_significant": (dims, significant, {"units": "1", "long_name": f"1 where the {conf} interval of turbulence_effect excludes 0"}),
            "n_trials": (dims, counts["n_trials"], {"units": "1", "long_name": "trajectories of the cell"}),
            "n_impacts": (dims, counts["n_impacts"], {"units": "1", "long_name": "tail strikes of the cell"}),
            "paper_probability": (("store", "turbulence"), table2, {"units": "1", "long_name": "the paper's Table 2 (NaN where it gives none)"}),
            "effect_change": (pair, change, {"units": "1", "long_name": "turbulence_effect of model minus that of base_model"}),
            "effect_change_se": (pair, change_se, {"units": "1", "long_name": "standard error of effect_change, paired over the shared gust realisations (also that of the turbulent cell's change)"}),
            "release_probability": ((*rdims, "airspeed"), rel["impact_probability"].transpose(*rdims, "airspeed").values, {"units": "1", "long_name": "probability of a tail strike at the airspeed (release-limit stage)"}),
            "release_ci_lower": ((*rdims, "airspeed"), rel["ci_lower"].transpose(*rdims, "airspeed").values, {"units": "1", "long_name": f"lower bound of the two-sided {rconf} interval of release_probability"}),
            "release_ci_upper": ((*rdims, "airspeed"), rel["ci_upper"].transpose(*rdims, "airspeed").values, {"units": "1", "long_name": f"upper bound of the two-sided {rconf} interval of release_probability"}),
            "release_n_calls": (rdims, rel["n_calls"].sum("airspeed").transpose(*rdims).values.astype(np.int64), {"units": "1", "long_name": "trajectories of the release-limit cells"}),
            "release_limit": (rdims, rel["release_limit"].transpose(*rdims).values, {"units": "m s-1", "long_name": "highest airspeed with release_ci_upper <= target there and at every lower airspeed (NaN: none on the axis)"}),
            "release_limit_upper": (rdims, rel["release_limit_upper"].transpose(*rdims).values, {"units": "m s-1", "long_name": "lowest airspeed above release_limit with release_ci_lower > target (inf: none on the axis); [release_limit, release_limit_upper] is the limit's interval"}),
        },
        coords={
            "model": ("model", np.array(models, dtype=str), {"long_name": "aircraft model"}),
            "base_model": ("base_model", np.array(models, dtype=str), {"long_name": "aircraft model a change is taken against"}),
            "store": ("store", np.array(stores, dtype=str), {"long_name": "store name"}),
            "turbulence": ("turbulence", np.array(levels, dtype=str), {"long_name": "turbulence level"}),
            "release_turbulence": ("release_turbulence", np.array(rel["release_turbulence"].values, dtype=str), {"long_name": "turbulence level of the release limits"}),
            "release_store": ("release_store", np.array(rel_store, dtype=str), {"long_name": "stores of the release limits"}),
            "airspeed": ("airspeed", rel["airspeed"].values, {"units": "m s-1", "long_name": "aircraft true airspeed at release (release-limit axis)"}),
            "effect": ("effect", np.array(effects, dtype=str), {"long_name": "the aircraft's effect beyond the paper"}),
            "target": ((), s.target, {"units": "1", "long_name": "target probability of a tail strike of the release limits"}),
        },
    )  # fmt: skip
    ds.attrs.update(provenance)
    grid = f"{s.grid['airspeed']} x {s.grid['alpha']}"
    ds.attrs.update(
        {
            "models": ", ".join(models),
            "grid": grid,
            "realizations": s.realizations,
            "main_design": int(s.main_design),
            "design_note": (
                f"the main run's envelope design ({grid} grid, {s.realizations} realisations per "
                "turbulent point): the paper model at the configured tail height runs the main "
                "run's trajectories"
                if s.main_design
                else f"coarser than the main run's envelope design: {grid} grid, "
                f"{s.realizations} realisations per turbulent point (aircraft_models.grid, "
                "aircraft_models.realizations)"
            ),
            "envelope_trajectories_per_model": int(n_env),
            "calibration_key": HEIGHT,
            "calibration_target": float(cal["target"]),
            "calibration_store": str(cal["store"]),
            "calibration_level": str(cal["level"]),
            "calibration_tolerance": float(cal["tolerance"]),
            "confidence": float(f["confidence"]),
            "release_confidence": float(rel.attrs["confidence"]),
            "release_budget": int(s.budget),
            "lowest_flyable_airspeed": float(rel.attrs["lowest_flyable_airspeed"]),
        }
    )
    return ds
