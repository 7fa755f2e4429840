"""The pipeline's steps as plain functions: each workflow script makes exactly one call here.

Every output is written atomically (temporary name, then rename), so a killed run never
leaves a partial file that a rerun would take for finished.
"""

from __future__ import annotations

import copy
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
from stochsep.calibration import calibrate
from stochsep.config import load_config
from stochsep.engine import evaluate, trajectory
from stochsep.errors import InputError
from stochsep.fields import gather, impact_field, impact_table, provenance, turbulence_effect
from stochsep.io import atomic_path, open_dataset, write_netcdf
from stochsep.sampling import envelope_design

__all__ = [
    "CFD_SUFFIX",
    "run_config",
    "chunk_bounds",
    "step_sample",
    "step_evaluate",
    "step_gather",
    "step_field",
    "step_tables",
    "step_field_figure",
    "step_examples",
    "step_calibrate",
    "step_summary",
    "step_compile",
]

CFD_SUFFIX = "-cfd-paper"


def log(msg: str) -> None:
    """A timestamped progress line on standard error (the rule's log file)."""
    sys.stderr.write(f"[{time.strftime('%H:%M:%S')}] {msg}\n")
    sys.stderr.flush()


def run_config(config: Mapping[str, Any], run: str) -> dict[str, Any]:
    """The configuration of one evaluation run: the study itself, or its Figure 5 variant.

    ``<study>-cfd-paper`` evaluates the ``cfd_paper`` store and level with ``aero.model:
    cfd-paper`` on the study's envelope design.
    """
    cfg = copy.deepcopy(load_config(config))
    if run.endswith(CFD_SUFFIX):
        cfg["aero"]["model"] = "cfd-paper"
    return cfg


def _run_selection(cfg: Mapping[str, Any], run: str) -> tuple[list[str] | None, list[str] | None]:
    if run.endswith(CFD_SUFFIX):
        return [cfg["cfd_paper"]["store"]], [cfg["cfd_paper"]["level"]]
    return None, None


def chunk_bounds(scatteritem: str, n_samples: int) -> tuple[int, int]:
    """Row range [start, stop) of chunk ``'k-of-n'`` (1-based k) of ``n_samples`` rows."""
    m = re.fullmatch(r"(\d+)-of-(\d+)", scatteritem)
    if not m:
        raise InputError(f"scatter item {scatteritem!r}: expected 'k-of-n'")
    k, n = int(m.group(1)), int(m.group(2))
    if not 1 <= k <= n:
        raise InputError(f"scatter item {scatteritem!r}: k must be in 1..{n}")
    return (k - 1) * n_samples // n, k * n_samples // n


def step_sample(config: Mapping[str, Any], run: str, output: str) -> None:
    """Write the samples of one run (``results/samples/<run>.nc``)."""
    cfg = run_config(config, run)
    stores, levels = _run_selection(cfg, run)
    ds = envelope_design(cfg, stores=stores, levels=levels)
    ds.attrs["study"] = run
    write_netcdf(ds, output)
    log(f"{run}: {ds.sizes['sample']} samples ({cfg['envelope']['design']} design) -> {output}")


def step_evaluate(
    samples: str,
    config: Mapping[str, Any],
    run: str,
    scatteritem: str,
    output: str,
    threads: int = 1,
) -> None:
    """Evaluate one chunk of a run's samples."""
    cfg = run_config(config, run)
    ds = open_dataset(samples, what="samples")
    lo, hi = chunk_bounds(scatteritem, ds.sizes["sample"])
    part = ds.isel(sample=slice(lo, hi))
    t0 = time.perf_counter()
    log(f"{run} chunk {scatteritem}: samples {lo}..{hi - 1} ({hi - lo}) on {threads} thread(s)")
    out = evaluate(part, cfg, threads=threads, progress=True, block=1 << 15)
    out.attrs.update(ds.attrs)
    write_netcdf(out, output)
    dt = time.perf_counter() - t0
    log(
        f"{run} chunk {scatteritem}: done in {dt:.1f} s ({(hi - lo) / max(dt, 1e-9):.0f} trajectories/s)"
    )


def step_gather(inputs: Sequence[str], samples: str, output: str) -> None:
    """Concatenate a run's chunks by sample index, check completeness, write the evaluations."""
    ref = open_dataset(samples, what="samples")
    ds = gather([open_dataset(p, what="chunk") for p in inputs], expected=ref.sizes["sample"])
    ds.attrs.update(ref.attrs)
    write_netcdf(ds, output)
    log(f"gathered {len(inputs)} chunks, {ds.sizes['sample']} trajectories -> {output}")


def step_field(evaluations: str, config: Mapping[str, Any], run: str, output: str) -> None:
    """Bin a run's evaluations into the impact field NetCDF."""
    cfg = run_config(config, run)
    field = impact_field(open_dataset(evaluations, what="evaluations"), cfg)
    field.attrs["aero_model"] = cfg["aero"]["model"]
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


def step_tables(
    evaluations: str, cfd_evaluations: str, config: Mapping[str, Any], csv: str, md: str
) -> None:
    """The Table 2 analogue (and the Figure 5 total) as CSV and Markdown."""
    cfg = load_config(config)
    f = cfg["fields"]
    ev = open_dataset(evaluations, what="evaluations")
    t = impact_table(ev, confidence=f["confidence"], method=f["interval"])
    t.insert(2, "aero_model", cfg["aero"]["model"])
    cfd = impact_table(
        open_dataset(cfd_evaluations, what="evaluations"),
        confidence=f["confidence"],
        method=f["interval"],
    )
    cfd.insert(2, "aero_model", "cfd-paper")
    cfd["paper_percent"] = [
        paper.FIGURE5["impact_percent"]
        if (s, lv) == (paper.FIGURE5["store"], paper.FIGURE5["level"])
        else np.nan
        for s, lv in zip(cfd["store"], cfd["turbulence"], strict=True)
    ]
    cfd["difference_points"] = cfd["impact_percent"] - cfd["paper_percent"]
    import pandas as pd

    table = pd.concat([t, cfd], ignore_index=True)
    with atomic_path(csv) as tmp:
        table.to_csv(tmp, index=False, float_format="%.4f")
    pct = f"{100 * f['confidence']:g} %"
    head = (
        f"# Impact probability (Table 2 analogue)\n\nTrajectories: {int(table['n_trials'].sum())}. "
        f"Intervals: {pct} {f['interval']}. Paper: Silva & de Oliveira Neto (2002), Table 2 and "
        "Figure 5 (moderate turbulence is defined but not tabulated there).\n\n"
    )
    with atomic_path(md) as tmp:
        tmp.write_text(head + _markdown_table(table))
    log(f"table with {len(table)} rows -> {csv}, {md}")


def step_field_figure(field: str, outputs: Sequence[str], title: str) -> None:
    """Figure 3 / Figure 5 analogue, written to every path in ``outputs`` (PNG, SVG)."""
    from stochsep.plots import plot_impact_field, save_figure

    ds = open_dataset(field, what="impact field")
    pap: dict[tuple[str, str], float] = {
        (s, lv): v for s, row in paper.TABLE2.items() for lv, v in row.items()
    }
    if ds.attrs.get("aero_model") == "cfd-paper":
        pap = {(paper.FIGURE5_STORE, paper.FIGURE5_LEVEL): paper.FIGURE5_PERCENT}
    for out in outputs:
        save_figure(plot_impact_field(ds, suptitle=title, paper=pap), out)
    log(f"figure -> {', '.join(outputs)}")


def step_examples(config: Mapping[str, Any], outputs: Sequence[str], netcdf: str) -> None:
    """Example trajectories relative to the aircraft, tail drawn (PNG, SVG, and the data)."""
    from stochsep.plots import plot_trajectories, save_figure

    cfg = load_config(config)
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
    combined = xr.concat(
        [t.drop_attrs() if hasattr(t, "drop_attrs") else t for t in trajs],
        dim="example",
        data_vars="all",
        coords="different",
        compat="equals",
        join="outer",
    )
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


def step_calibrate(
    config: Mapping[str, Any],
    netcdf: str,
    json_path: str,
    figure: str,
    threads: int = 1,
) -> None:
    """Bisection of the calibration key; writes the iterates, a JSON summary and a figure."""
    from stochsep.plots import plot_calibration, save_figure

    cfg = load_config(config)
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
        )
    }
    summary.update(
        {
            "difference": diff,
            "agreement_tolerance": agreement,
            "agrees_with_config": abs(diff) <= agreement,
            "iterations": int(ds.sizes["iteration"]),
        }
    )
    with atomic_path(json_path) as tmp:
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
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
    calibration_json: str,
    output: str,
    sensitivity: str | None = None,
    evaluations: str | None = None,
) -> None:
    """``results/summary.md``: headline numbers beside the paper's."""
    import pandas as pd

    t = pd.read_csv(table_csv)
    cal = json.loads(Path(calibration_json).read_text())
    main = t[t["aero_model"] != "cfd-paper"]
    cfd = t[t["aero_model"] == "cfd-paper"]
    lines = [
        "# stochsep study summary",
        "",
        f"Trajectories evaluated in the envelope study: {int(main['n_trials'].sum())} "
        f"(the paper ran {paper.N_TRAJECTORIES}); Figure 5 study: {int(cfd['n_trials'].sum())}.",
        "",
        "## Impact probability (%), ours [95 % interval] beside the paper's Table 2",
        "",
        "| store | turbulence | ours | interval | paper | ours − paper |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in main.iterrows():
        pp = "—" if pd.isna(r["paper_percent"]) else f"{r['paper_percent']:.2f}"
        dd = "—" if pd.isna(r["difference_points"]) else f"{r['difference_points']:+.2f}"
        lines.append(
            f"| {r['store']} | {r['turbulence']} | {r['impact_percent']:.2f} | "
            f"[{r['ci_lower_percent']:.2f}, {r['ci_upper_percent']:.2f}] | {pp} | {dd} |"
        )
    lines += ["", "## Figure 5 (aero model `cfd-paper`: C_D = 1.2, C_L = 0)", ""]
    for _, r in cfd.iterrows():
        lines.append(
            f"- store {r['store']}, {r['turbulence']}: {r['impact_percent']:.2f} % "
            f"[{r['ci_lower_percent']:.2f}, {r['ci_upper_percent']:.2f}] "
            f"(paper {paper.FIGURE5['impact_percent']:.2f} %)"
        )
    lines += [
        "",
        "## Calibration",
        "",
        f"- `{cal['key']}` fitted to {cal['fitted_value']:.4f} {cal['units']} so that store "
        f"{cal['store']} ({cal['level']}) gives {100 * cal['fitted_probability']:.2f} % "
        f"(target {100 * cal['target']:.2f} %, grid {cal['grid']}); the config has "
        f"{cal['configured_value']:.4f} {cal['units']} (difference {cal['difference']:+.4f}, "
        f"{'within' if cal['agrees_with_config'] else 'OUTSIDE'} the {cal['agreement_tolerance']} tolerance).",
        "- Residuals of the other Table 2 cells (ours − paper, points): "
        + ", ".join(
            f"{r['store']}/{r['turbulence']} {r['difference_points']:+.2f}"
            for _, r in main.iterrows()
            if not pd.isna(r["difference_points"])
            and not (r["store"] == cal["store"] and r["turbulence"] == cal["level"])
        )
        + ".",
    ]
    if evaluations:
        eff = turbulence_effect(open_dataset(evaluations, what="evaluations"))
        if not eff.empty:
            lines += [
                "",
                "## What turbulence does to each trajectory",
                "",
                "Against the calm trajectory at the same airspeed and α_B: the change of the "
                "minimum clearance, and the shares of trajectories that turbulence turns into "
                "impacts and out of impacts. Zero-mean gusts push trajectories both ways, so "
                "the envelope probability changes only by the small difference of the two.",
                "",
                "| store | turbulence | mean Δclearance (m) | std Δclearance (m) | clear → impact (%) | impact → clear (%) | net (points) |",
                "|---|---|---|---|---|---|---|",
            ]
            for _, r in eff.iterrows():
                lines.append(
                    f"| {r['store']} | {r['turbulence']} | {r['mean_change_m']:+.3f} | "
                    f"{r['std_change_m']:.3f} | {r['to_impact_percent']:.2f} | "
                    f"{r['to_clear_percent']:.2f} | {r['net_points']:+.2f} |"
                )
    if sensitivity:
        lines += ["", Path(sensitivity).read_text().strip()]
    with atomic_path(output) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    log(f"summary -> {output}")


def step_compile(output: str) -> None:
    """Compile (or load from numba's cache) every kernel path once, before the scattered jobs.

    Without this, the first jobs that start in parallel would each compile the same kernels.
    Writes a short record of what was compiled and how long it took.
    """
    import numba

    import stochsep

    lines = [f"stochsep {stochsep.__version__}, numba {numba.__version__}"]
    base = {"mass": [33.0], "length": [0.9], "diameter": [0.3], "airspeed": [60.0], "alpha": [40.0]}
    for level in ("none", "strong"):
        ds = xr.Dataset(
            {k: ("sample", np.asarray(v)) for k, v in base.items()}, coords={"sample": [0]}
        )
        ds["turbulence"] = ("sample", np.asarray([level]))
        t0 = time.perf_counter()
        evaluate(ds, None)
        lines.append(f"evaluate, turbulence {level}: {time.perf_counter() - t0:.1f} s")
    t0 = time.perf_counter()
    trajectory(None, mass=33.0, length=0.9, diameter=0.3, airspeed=60.0, alpha=40.0)
    lines.append(f"trajectory: {time.perf_counter() - t0:.1f} s")
    for line in lines:
        log(line)
    with atomic_path(output) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
