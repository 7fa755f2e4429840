"""The pipeline's steps as plain functions: each workflow script makes exactly one call here.

Each Snakemake job is a fresh process, so the engine (numba) and chaospy are imported only by
the steps that use them: a job that bins statistics or draws a table starts in about half the
time.

Every output is written atomically (temporary name, then rename), so a killed run never
leaves a partial file that a rerun would take for finished.
"""

from __future__ import annotations

import json
import re
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from stochsep import paper
from stochsep.engine import KERNEL_PATHS
from stochsep.errors import InputError
from stochsep.fields import (
    gather,
    impact_field_from_statistics,
    impact_table_from_statistics,
    provenance,
    turbulence_effect_from_statistics,
)
from stochsep.io import atomic_path, open_dataset, write_netcdf
from stochsep.runs import (
    MAIN_RUN,
    RULE_SECTIONS,
    config_from_params,
    records_plan,
    rule_keys,
    rule_params,
    run_config,
    run_trajectories,
)
from stochsep.study import combine_partials, evaluate_range, point_statistics

__all__ = [
    "RULE_SECTIONS",
    "chunk_bounds",
    "config_from_params",
    "rule_keys",
    "rule_params",
    "run_config",
    "run_trajectories",
    "step_aircraft_models",
    "step_calibrate",
    "step_compile",
    "step_evaluate",
    "step_examples",
    "step_field",
    "step_field_figure",
    "step_gather",
    "step_gather_statistics",
    "step_sample",
    "step_summary",
    "step_tables",
]


def log(msg: str) -> None:
    """A timestamped progress line on standard error (the rule's log file)."""
    sys.stderr.write(f"[{time.strftime('%H:%M:%S')}] {msg}\n")
    sys.stderr.flush()


def chunk_bounds(scatteritem: str, n_samples: int) -> tuple[int, int]:
    """Row range [start, stop) of chunk ``'k-of-n'`` (1-based k) of ``n_samples`` rows."""
    m = re.fullmatch(r"(\d+)-of-(\d+)", scatteritem)
    if not m:
        raise InputError(f"scatter item {scatteritem!r}: expected 'k-of-n'")
    k, n = int(m.group(1)), int(m.group(2))
    if not 1 <= k <= n:
        raise InputError(f"scatter item {scatteritem!r}: k must be in 1..{n}")
    return (k - 1) * n_samples // n, k * n_samples // n


def step_sample(params: Sequence[str], run: str, output: str) -> None:
    """Write a run's design points (``results/<study>/design/<run>.nc``)."""
    from stochsep.sampling import design_points  # engine and chaospy: only where needed

    cfg = config_from_params(params)
    sel = cfg.pop("run")
    ds = design_points(cfg, stores=sel["stores"], levels=sel["levels"])
    ds.attrs["run"] = run
    write_netcdf(ds, output)
    log(
        f"{run}: {ds.sizes['point']} design points, {ds.attrs['n_trajectories']} trajectories "
        f"({cfg['envelope']['design']} design) -> {output}"
    )


def step_evaluate(
    design: str,
    params: Sequence[str],
    scatteritem: str,
    partial: str,
    records: str,
    threads: int = 1,
) -> None:
    """Evaluate one chunk of a run's trajectories, reduced to per-point statistics.

    Writes the chunk's partial statistics and its per-trajectory records (empty unless the
    ``records`` section keeps some).
    """
    from stochsep.sampling import n_trajectories

    cfg = config_from_params(params)
    d = open_dataset(design, what="design")
    n = n_trajectories(d)
    lo, hi = chunk_bounds(scatteritem, n)
    plan = records_plan(cfg["records"], n)
    if scatteritem.startswith("1-of-") and plan[0] != "all":
        log(
            f"records: {plan[0]}{f' (every {plan[1]}-th realisation)' if plan[0] == 'every' else ''}"
            f" for a run of {n} trajectories (records.mode {cfg['records']['mode']}, "
            f"max_trajectories {cfg['records']['max_trajectories']})"
        )
    t0 = time.perf_counter()
    log(f"chunk {scatteritem}: trajectories {lo}..{hi - 1} ({hi - lo}) on {threads} thread(s)")

    def progress(done: int, total: int) -> None:
        dt = time.perf_counter() - t0
        log(f"  {done}/{total} trajectories, {done / max(dt, 1e-9):.0f} /s")

    stats, rec = evaluate_range(d, cfg, lo, hi, records=plan, threads=threads, progress=progress)
    stats.attrs.update({k: d.attrs[k] for k in ("study", "run") if k in d.attrs})
    stats.attrs["aero_model"] = cfg["aero"]["model"]
    if rec is None:
        rec = xr.Dataset(coords={"sample": ("sample", np.zeros(0, dtype=np.int64))})
    rec.attrs.update(d.attrs)
    rec.attrs["records"] = plan[0]
    write_netcdf(rec, records)
    write_netcdf(stats, partial)
    dt = time.perf_counter() - t0
    log(f"chunk {scatteritem}: done in {dt:.1f} s ({(hi - lo) / max(dt, 1e-9):.0f} trajectories/s)")


def step_gather_statistics(partials: Sequence[str], design: str, output: str) -> None:
    """Sum a run's partial statistics and write them beside its design points."""
    d = open_dataset(design, what="design")
    stats = combine_partials([open_dataset(p, what="partial statistics") for p in partials])
    out = point_statistics(d, stats)
    out.attrs["aero_model"] = stats.attrs.get("aero_model", "")
    write_netcdf(out, output)
    log(f"gathered {len(partials)} partials, {int(out['n_trials'].sum())} trajectories -> {output}")


def step_gather(inputs: Sequence[str], design: str, output: str) -> None:
    """Concatenate a run's per-trajectory records by sample index."""
    from stochsep.sampling import n_trajectories

    d = open_dataset(design, what="design")
    chunks = [open_dataset(p, what="records chunk") for p in inputs]
    mode = chunks[0].attrs.get("records", "all") if chunks else "all"
    ds = gather(chunks, expected=n_trajectories(d) if mode == "all" else None)
    ds.attrs.update(d.attrs)
    ds.attrs["records"] = mode
    write_netcdf(ds, output)
    log(f"gathered {len(inputs)} chunks, {ds.sizes['sample']} trajectories ({mode}) -> {output}")


def step_field(statistics: str, params: Sequence[str], output: str) -> None:
    """Bin a run's per-point statistics into the impact field NetCDF."""
    cfg = config_from_params(params)
    st = open_dataset(statistics, what="statistics")
    field = impact_field_from_statistics(st, cfg)
    field.attrs["aero_model"] = st.attrs.get("aero_model", "")
    field.attrs["run"] = st.attrs.get("run", "")
    write_netcdf(field, output)
    log(f"impact field {dict(field.sizes)} -> {output}")


def _markdown_table(df: Any, floatfmt: str = ".2f") -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for _, row in df.iterrows():
        cells = []
        for c in cols:
            v = row[c]
            if isinstance(v, float):
                cells.append("—" if not np.isfinite(v) else format(v, floatfmt))
            else:
                cells.append(str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def step_tables(statistics: Mapping[str, str], params: Sequence[str], csv: str, md: str) -> None:
    """The Table 2 analogue (and each variant's totals) as CSV and Markdown.

    ``statistics`` maps each run (the main run first) to its gathered statistics file.
    """
    import pandas as pd

    cfg = config_from_params(params)
    f = cfg["fields"]
    tables = []
    for run, path in statistics.items():
        st = open_dataset(path, what="statistics")
        t = impact_table_from_statistics(st, confidence=f["confidence"], method=f["interval"])
        model = str(st.attrs.get("aero_model", ""))
        t.insert(2, "aero_model", model)
        t.insert(3, "run", run)
        t["paper_percent"] = [
            paper.reference_percent(s, lv, model)
            for s, lv in zip(t["store"], t["turbulence"], strict=True)
        ]
        t["paper_percent"] = t["paper_percent"].astype(float)
        t["difference_points"] = t["impact_percent"] - t["paper_percent"]
        tables.append(t)
    table = pd.concat(tables, ignore_index=True)
    with atomic_path(csv) as tmp:
        table.to_csv(tmp, index=False, float_format="%.4f")
    pct = f"{100 * f['confidence']:g} %"
    head = (
        f"# Impact probability (Table 2 analogue)\n\nTrajectories: {int(table['n_trials'].sum())}. "
        "Envelope probabilities are integrals over the envelope (column `quadrature`); each "
        f"cell's interval is the one named in `interval_kind` ({pct} Monte Carlo for turbulent "
        "cells, the discretisation estimate for deterministic ones). Paper: Silva & de Oliveira "
        "Neto (2002), Table 2 and Figure 5 (moderate turbulence is defined but not tabulated "
        "there).\n\n"
    )
    with atomic_path(md) as tmp:
        tmp.write_text(head + _markdown_table(table))
    log(f"table with {len(table)} rows -> {csv}, {md}")


def step_field_figure(
    field: str, outputs: Sequence[str], title: str, table: str | None = None
) -> None:
    """Figure 3 / Figure 5 analogue, written to every path in ``outputs`` (PNG, SVG).

    ``table``: the study's ``tables/impact_probability.csv``; its envelope probabilities of the
    field's run and aerodynamic model (Table 2's cells) title the panels.
    """
    import pandas as pd

    from stochsep.plots import plot_impact_field, save_figure

    ds = open_dataset(field, what="impact field")
    totals = None
    if table is not None:
        t = pd.read_csv(table, dtype={"store": str, "turbulence": str})
        mine = t[
            (t["run"] == ds.attrs.get("run")) & (t["aero_model"] == ds.attrs.get("aero_model"))
        ]
        totals = {
            (str(r.store), str(r.turbulence)): float(r.impact_percent)
            for r in mine.itertuples(index=False)
        }
    pap: dict[tuple[str, str], float] = {
        (s, lv): v for s, row in paper.TABLE2.items() for lv, v in row.items()
    }
    if ds.attrs.get("aero_model") == "cfd-paper":
        pap = {(paper.FIGURE5_STORE, paper.FIGURE5_LEVEL): paper.FIGURE5_PERCENT}
    for out in outputs:
        save_figure(plot_impact_field(ds, suptitle=title, paper=pap, totals=totals), out)
    log(f"figure -> {', '.join(outputs)}")


def step_examples(params: Sequence[str], outputs: Sequence[str], netcdf: str) -> None:
    """Example trajectories relative to the aircraft, tail drawn (PNG, SVG, and the data)."""
    from stochsep.engine import trajectory
    from stochsep.plots import plot_trajectories, save_figure

    cfg = config_from_params(params)
    trajs = []
    for ex in cfg["figures"]["examples"]:
        st = cfg["stores"][ex["store"]]
        trajs.append(
            trajectory(
                cfg,
                mass=st["mass"],
                length=st["length"],
                diameter=st["diameter"],
                airspeed=ex["airspeed"],
                alpha=ex["alpha"],
                turbulence=ex.get("turbulence", "none"),
                seed=cfg["seed"],
                store=ex["store"],
            )
        )
    for out in outputs:
        save_figure(
            plot_trajectories(trajs, title="example releases, relative to the aircraft"), out
        )
    # each release has its own time axis: store them over (example, step), time a variable
    steps = []
    for t in trajs:
        d = (
            t.drop_attrs(deep=False)
            .drop_indexes("time")
            .rename_dims(time="step")
            .reset_coords("time")
        )
        steps.append(
            d.assign_coords(
                step=("step", np.arange(d.sizes["step"]), {"long_name": "integration step"})
            )
        )
    combined = xr.concat(
        steps,
        dim="example",
        data_vars="all",
        coords="different",
        compat="equals",
        join="outer",
    )
    combined["example"] = ("example", np.arange(len(trajs)), {"long_name": "example release"})
    combined["example_label"] = (
        "example",
        [
            f"store {e['store']}, V={e['airspeed']} m/s, alpha={e['alpha']} deg"
            for e in cfg["figures"]["examples"]
        ],
    )
    combined.attrs.update(provenance(cfg, "example trajectories"))
    write_netcdf(combined, netcdf)
    log(f"{len(trajs)} example trajectories -> {', '.join(outputs)}")


def _json_scalar(value: Any) -> Any:
    """JSON form of numpy scalars and arrays (netCDF attributes come back as numpy types)."""
    return value.tolist() if hasattr(value, "tolist") else str(value)


def step_calibrate(
    params: Sequence[str],
    netcdf: str,
    json_path: str,
    figure: str,
    threads: int = 1,
) -> None:
    """Bisection of the calibration key; writes the iterates, a JSON summary and a figure."""
    from stochsep.calibration import calibrate, curvature
    from stochsep.config import set_key
    from stochsep.plots import plot_calibration, save_figure

    cfg = config_from_params(params)
    agreement = cfg["calibrate"]["agreement"]
    ds = calibrate(cfg, threads=threads)
    a = ds.attrs
    diff = a["fitted_value"] - a["configured_value"]
    ds.attrs.update(provenance(cfg, "calibration"))
    ds.attrs["agrees_with_config"] = int(abs(diff) <= agreement)
    write_netcdf(ds, netcdf)
    summary = {
        k: a[k]
        for k in (
            "key",
            "target",
            "fitted_value",
            "fitted_probability",
            "configured_value",
            "store",
            "level",
            "tolerance",
            "grid",
            "units",
            "branch",
            "branch_description",
            "monotone_over_bracket",
            "fd_step",
        )
        if k in a
    }
    summary["bracket"] = [float(x) for x in np.ravel(a.get("bracket", cfg["calibrate"]["bracket"]))]
    if cfg["calibrate"]["key"] == "aircraft.tail.height" and "fd_step" in a:
        # P''(h) of every store at the fitted height: the curvature argument of the summary
        fitted_cfg = set_key(cfg, "aircraft.tail.height", float(a["fitted_value"]))
        summary["curvature"] = {
            s: curvature(
                fitted_cfg,
                s,
                value=float(a["fitted_value"]),
                step=float(a["fd_step"]),
                threads=threads,
            )
            for s in cfg["stores"]
        }
        summary["curvature_units"] = "m-2"
    for k in ("d2p_dh2", "d2p_dh2_resolution"):
        if k in ds:
            summary[k] = float(ds[k])
    summary.update(
        {
            "difference": diff,
            "agreement_tolerance": agreement,
            "agrees_with_config": abs(diff) <= agreement,
            "iterations": int(ds.sizes["iteration"]),
        }
    )
    with atomic_path(json_path) as tmp:
        tmp.write_text(json.dumps(summary, indent=2, default=_json_scalar) + "\n")
    save_figure(plot_calibration(ds, key=a["key"], target=a["target"]), figure)
    log(
        f"calibrated {a['key']} = {a['fitted_value']:.4f} (config {a['configured_value']:.4f}); "
        f"P = {a['fitted_probability']:.4f} vs target {a['target']:.4f}"
    )
    if abs(diff) > agreement:
        log(
            f"WARNING: the config's {a['key']} differs from the fitted value by {diff:+.4f} > {agreement}"
        )


def step_summary(
    table_csv: str,
    calibration_json: str | None,
    output: str,
    sensitivity: str | None = None,
    statistics: str | None = None,
    release: str | None = None,
    temperature: str | None = None,
    free_pitch: str | None = None,
    aircraft_models: str | None = None,
) -> None:
    """``results/<study>/summary.md``: headline numbers beside the paper's.

    See :func:`stochsep.reports.study_summary`.
    """
    import pandas as pd

    from stochsep.reports import study_summary

    effect = None
    if statistics:
        effect = turbulence_effect_from_statistics(open_dataset(statistics, what="statistics"))
    text = study_summary(
        pd.read_csv(table_csv),
        json.loads(Path(calibration_json).read_text()) if calibration_json else None,
        effect=effect,
        sensitivity=Path(sensitivity).read_text() if sensitivity else None,
        release=open_dataset(release, what="release limit") if release else None,
        temperature=open_dataset(temperature, what="temperature scan") if temperature else None,
        free_pitch=open_dataset(free_pitch, what="free pitch") if free_pitch else None,
        aircraft_models=(
            open_dataset(aircraft_models, what="aircraft models") if aircraft_models else None
        ),
        main_run=MAIN_RUN,
    )
    with atomic_path(output) as tmp:
        tmp.write_text(text)
    log(f"summary -> {output}")


def step_release_limit(
    params: Sequence[str], netcdf: str, figures: Sequence[str], threads: int = 1
) -> None:
    """The release-limit stage: ``release/release_limit.nc`` (CF) and its figure.

    See :func:`stochsep.release.release_study`.
    """
    from stochsep.plots import plot_release_limit, save_figure
    from stochsep.release import release_study

    cfg = config_from_params(params)
    t0 = time.perf_counter()
    ds = release_study(cfg, threads=threads, progress=True)
    ds.attrs.update(provenance(cfg, "release airspeed limit"))
    write_netcdf(ds, netcdf)
    for path in figures:
        save_figure(plot_release_limit(ds), path)
    log(
        f"release limit: {int(ds['n_calls'].sum()):,} trajectories in "
        f"{time.perf_counter() - t0:.1f} s -> {netcdf}"
    )


def step_aircraft_models(
    params: Sequence[str], netcdf: str, figures: Sequence[str], threads: int = 1
) -> None:
    """The study under each aircraft model: ``aircraft_models/aircraft_models.nc`` and a figure.

    See :func:`stochsep.aircraft_models.aircraft_models_study`.
    """
    from stochsep.aircraft_models import aircraft_models_study
    from stochsep.plots import plot_aircraft_models, save_figure

    cfg = config_from_params(params)
    t0 = time.perf_counter()
    ds = aircraft_models_study(cfg, threads=threads, progress=True)
    write_netcdf(ds, netcdf)
    for path in figures:
        save_figure(plot_aircraft_models(ds), path)
    log(
        f"aircraft models {ds.attrs['models']}: tail heights "
        + ", ".join(f"{float(h):+.4f} m" for h in ds["tail_height"].values)
        + f"; {time.perf_counter() - t0:.1f} s -> {netcdf}"
    )


def step_temperature(
    params: Sequence[str], netcdf: str, csv: str, figures: Sequence[str], threads: int = 1
) -> None:
    """The temperature scan: ``temperature/temperature.nc`` (CF), a CSV table and a figure.

    See :func:`stochsep.temperature.temperature_scan`.
    """
    from stochsep.plots import plot_temperature, save_figure
    from stochsep.temperature import temperature_scan

    cfg = config_from_params(params)
    t0 = time.perf_counter()
    ds = temperature_scan(cfg, threads=threads)
    ds.attrs.update(provenance(cfg, "envelope impact probability against the ISA offset"))
    write_netcdf(ds, netcdf)
    table = (100.0 * ds["impact_probability"]).to_pandas().T
    table.columns = [f"store {c} (%)" for c in table.columns]
    table.insert(0, "air_density_kg_m3", ds["air_density"].values)
    with atomic_path(csv) as tmp:
        table.to_csv(tmp, float_format="%.4f")
    for path in figures:
        save_figure(plot_temperature(ds), path)
    log(f"temperature scan: {ds.sizes['isa_offset']} offsets in {time.perf_counter() - t0:.1f} s")


def step_free_pitch(
    params: Sequence[str], netcdf: str, csv: str, figures: Sequence[str], threads: int = 1
) -> None:
    """The free-attitude envelope beside the held one: ``free_pitch/free_pitch.nc``, a table.

    See :func:`stochsep.free_pitch.free_pitch_study`. The CSV holds one row per store, Munk
    factor and pitch rate: the envelope impact probability (%) free and held, and the release
    limits (m/s) free and held at each target.
    """
    import pandas as pd

    from stochsep.free_pitch import free_pitch_study
    from stochsep.plots import plot_free_pitch, save_figure

    cfg = config_from_params(params)
    t0 = time.perf_counter()
    ds = free_pitch_study(cfg, threads=threads)
    ds.attrs.update(provenance(cfg, "envelope with the store's attitude free"))
    write_netcdf(ds, netcdf)
    rows = []
    for st in ds["store"].values:
        for f in ds["munk_factor"].values:
            for q in ds["pitch_rate"].values:
                c = ds.sel(store=st, munk_factor=f, pitch_rate=q)
                row = {
                    "store": st,
                    "munk_factor": f,
                    "pitch_rate_deg_s": q,
                    "impact_percent_free": 100.0 * float(c["impact_probability"]),
                    "impact_percent_held": 100.0 * float(c["impact_probability_held"]),
                }
                for t in ds["target"].values:
                    row[f"limit_m_s_free_{t:g}"] = float(c["release_limit"].sel(target=t))
                    row[f"limit_m_s_held_{t:g}"] = float(c["release_limit_held"].sel(target=t))
                row["conservative"] = int(c["conservative"])
                rows.append(row)
    with atomic_path(csv) as tmp:
        pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.4f")
    for path in figures:
        save_figure(plot_free_pitch(ds), path)
    n = ds["impact_probability"].size * ds.sizes["airspeed"] * int(ds.attrs["grid"].split()[-1])
    log(f"free pitch: {n:,} free trajectories in {time.perf_counter() - t0:.1f} s -> {netcdf}")


#: the kernel paths (:data:`stochsep.engine.KERNEL_PATHS`) each compile process warms, with
#: and without the general lane variant: two disjoint sets of paths. With it, the general
#: variant (the longest path) goes with the calm one, whose compiled functions it shares most;
#: the other split, calm and turbulent against general, trajectory and steered, measured
#: 88.0-105.0 s wall against 78.0-92.8 s for this one (3 runs each, every path, this 2-core
#: machine). Leaf functions that two groups share, such as the parameter fill, compile in both.
_WARM_GROUPS = {
    True: (("calm", "general", "free"), ("turbulent", "trajectory", "steered", "flow")),
    False: (("calm", "turbulent"), ("trajectory", "steered", "free", "flow")),
}


def _holds(node: Any, hold: str) -> bool:
    """Whether any ``aero.hold`` in a config tree (runs, variants, design overrides) is ``hold``."""
    if isinstance(node, Mapping):
        aero = node.get("aero")
        if isinstance(aero, Mapping) and aero.get("hold") == hold:
            return True
        return any(_holds(v, hold) for v in node.values())
    if isinstance(node, list | tuple):
        return any(_holds(v, hold) for v in node)
    return False


def warm_paths(cfg: Mapping[str, Any] | None) -> tuple[str, ...]:
    """The kernel paths a study's compile step warms: every one but those it cannot use.

    The general lane variant (about half of the compile time) runs only rows with the attitude
    held (``aero.hold: pitch_attitude``, anywhere in the config: the study, a variant, a design's
    overrides) and, rarely, a turbulent column block whose fast path gives up; without such a
    hold it is left to compile on first use. The free-attitude lane variant (``free``) is
    warmed only where rows with ``aero.hold: free`` are in the config (a study, variant or
    design that the scattered evaluate jobs run). The free-pitch stage (``free_pitch``) is one
    job: it compiles the variant itself, beside the other jobs, rather than on the compile
    step's critical path. The flow-field lanes (``flow``) are warmed where the horseshoe runs:
    an ``aircraft.flow_field`` in the config or an aircraft model with the downwash
    (``aircraft_models``). ``None``: every path.
    """
    if cfg is None:
        return KERNEL_PATHS
    skip = set()
    if not _holds(cfg, "pitch_attitude"):
        skip.add("general")
    if not _holds(cfg, "free"):
        skip.add("free")
    if not _flows(cfg):
        skip.add("flow")
    return tuple(p for p in KERNEL_PATHS if p not in skip)


def _flows(cfg: Mapping[str, Any]) -> bool:
    """Whether a study runs the horseshoe anywhere: its config tree, or an aircraft model's."""

    def tree(node: Any) -> bool:
        if isinstance(node, Mapping):
            ff = node.get("flow_field")
            if isinstance(ff, Mapping) and ff.get("model") == "horseshoe":
                return True
            return any(tree(v) for v in node.values())
        if isinstance(node, list | tuple):
            return any(tree(v) for v in node)
        return False

    from stochsep.aircraft_models import EFFECTS, MODELS

    am = cfg.get("aircraft_models") or {}
    models = am.get("models", ()) if am.get("enabled") else ()
    effects = {e for m in models for e in MODELS.get(m, ())}
    return tree(cfg) or any(EFFECTS[e][2] == "horseshoe" for e in effects)


def _warm(paths: str) -> list[str]:
    """Compile (or load) the comma-separated kernel paths; one line of seconds per path."""
    import numba

    from stochsep.engine import warm

    numba.set_num_threads(1)
    return [f"{path}: {sec:.1f} s" for path, sec in warm(paths.split(",")).items()]


def step_compile(output: str, workers: int = 2, config: Mapping[str, Any] | None = None) -> None:
    """Compile (or load from numba's cache) every kernel path once, before the scattered jobs.

    Without this, the first jobs that start in parallel would each compile the same kernels.
    The kernel paths compile in two processes at once (each numba compilation is
    single-threaded; :data:`_WARM_GROUPS`) when ``workers`` >= 2; ``config`` (the study's)
    selects them (:func:`warm_paths`). Writes a short record of what was
    compiled and how long it took.
    """
    import subprocess

    import numba

    import stochsep

    lines = [f"stochsep {stochsep.__version__}, numba {numba.__version__}"]
    t0 = time.perf_counter()
    paths = warm_paths(config)
    groups = [",".join(p for p in g if p in paths) for g in _WARM_GROUPS["general" in paths]]
    groups = [g for g in groups if g]
    if workers >= 2:
        code = "import json, sys; from stochsep.pipeline import _warm; print(json.dumps(_warm(sys.argv[1])))"
        procs = [
            subprocess.Popen([sys.executable, "-c", code, group], stdout=subprocess.PIPE, text=True)
            for group in groups
        ]
        for group, proc in zip(groups, procs, strict=True):
            out, _ = proc.communicate()
            if proc.returncode != 0:
                raise RuntimeError(f"compiling the kernel paths {group} failed")
            lines += json.loads(out.strip().splitlines()[-1])
    else:
        lines += _warm(",".join(groups))
    lines.append(f"all: {time.perf_counter() - t0:.1f} s wall, {max(1, workers)} process(es)")
    for line in lines:
        log(line)
    with atomic_path(output) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
