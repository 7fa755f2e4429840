"""The sensitivity stage's pipeline steps (adapters call these; the model is elsewhere).

Each ``step_*`` function is one Snakemake rule's work: sample a design, evaluate a chunk of
it with :func:`stochsep.sensitivity_model.envelope_metrics`, gather the chunks, compute the
Sobol' and polynomial-chaos indices (:mod:`stochsep.sensitivity`), draw them and write the
report section (:func:`stochsep.reports.sensitivity_summary`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import xarray as xr

from stochsep.fields import concat, gather, provenance
from stochsep.indicator import indicator_measures, indicator_summary
from stochsep.io import atomic_path, open_dataset, write_netcdf
from stochsep.pipeline import chunk_bounds, config_from_params, log
from stochsep.plots import plot_indicator, plot_sobol, save_figure
from stochsep.reports import sensitivity_summary
from stochsep.sensitivity import n_pce_terms, pce_design, pce_fit, sobol_analyze, sobol_design
from stochsep.sensitivity_model import (
    INDICATOR_FILTER_SAMPLES,
    analysed_outputs,
    design_config,
    design_seed,
    envelope_metrics,
    expand_designs,
    indicator_of,
    indicator_parameters,
    indicator_samples,
)

__all__ = [
    "step_pce",
    "step_sens_evaluate",
    "step_sens_figure",
    "step_sens_gather",
    "step_sens_indicator",
    "step_sens_sample",
    "step_sens_summary",
    "step_sobol",
]


def step_sens_sample(params: Sequence[str], design: str, kind: str, output: str) -> None:
    """Write the samples of one sensitivity design (``kind`` 'sobol' or 'pce')."""
    cfg = config_from_params(params)
    s = cfg["sensitivity"]
    specs = expand_designs(cfg)[design]
    seed = design_seed(cfg, design, kind)
    if kind == "sobol":
        ds = sobol_design(specs, n_base=s["n_base"], seed=seed)
    else:
        n = s["pce_samples"] or 3 * n_pce_terms(s["pce_order"], len(specs))
        ds = pce_design(specs, n_samples=n, seed=seed)
    ds.attrs.update({"study": cfg["study"], "sensitivity_design": design, "kind": kind})
    write_netcdf(ds, output)
    log(f"sensitivity {design}/{kind}: {ds.sizes['sample']} samples -> {output}")


def step_sens_evaluate(
    samples: str, params: Sequence[str], scatteritem: str, output: str, threads: int = 1
) -> None:
    """Evaluate one chunk of a sensitivity design (a whole envelope per sample).

    The chunk is reduced to the sample's outputs inside the job: no per-trajectory file is
    written.
    """
    cfg = config_from_params(params)
    ds = open_dataset(samples, what="samples")
    lo, hi = chunk_bounds(scatteritem, ds.sizes["sample"])
    g = cfg["sensitivity"]["grid"]
    log(
        f"{samples} chunk {scatteritem}: {hi - lo} samples x {g['airspeed'] * g['alpha']} trajectories"
    )
    t0 = time.perf_counter()
    cfg = design_config(cfg, str(ds.attrs["sensitivity_design"]))
    out = envelope_metrics(ds.isel(sample=slice(lo, hi)), cfg, threads=threads)
    write_netcdf(out, output)
    log(f"done in {time.perf_counter() - t0:.1f} s")


def step_sens_gather(chunks: Sequence[str], samples: str, output: str) -> None:
    """Concatenate a sensitivity design's per-sample outputs by sample index."""
    ref = open_dataset(samples, what="samples")
    ds = gather([open_dataset(p, what="chunk") for p in chunks], expected=ref.sizes["sample"])
    ds.attrs.update(ref.attrs)
    write_netcdf(ds, output)
    log(f"gathered {len(chunks)} chunks, {ds.sizes['sample']} samples -> {output}")


def _design_table(paths: Mapping[str, tuple[str, str]]) -> dict[str, tuple[xr.Dataset, xr.Dataset]]:

    return {
        d: (open_dataset(s, what="samples"), analysed_outputs(open_dataset(o, what="outputs"), d))
        for d, (s, o) in paths.items()
    }


def _write_indices(
    per_design: Mapping[str, xr.Dataset], cfg: Mapping[str, Any], title: str, output: str
) -> None:
    """Stack per-design index Datasets along ``design`` and write them with provenance."""
    parts = [r.expand_dims(design=[d]) for d, r in per_design.items()]
    ds = concat(parts, "design")
    first = next(iter(per_design.values()))
    ds.attrs.update(provenance(cfg, title))
    ds.attrs["method"] = first.attrs.get("method", "")
    write_netcdf(ds, output)
    log(f"{title} {dict(ds.sizes)} -> {output}")


def step_sobol(paths: Mapping[str, tuple[str, str]], params: Sequence[str], output: str) -> None:
    """SALib Sobol' indices of every design: ``results/<study>/sensitivity/sobol.nc``."""
    cfg = config_from_params(params)
    n = cfg["sensitivity"]["n_resamples"]
    res = {
        d: sobol_analyze(design, outputs, seed=design_seed(cfg, d, "bootstrap"), n_resamples=n)
        for d, (design, outputs) in _design_table(paths).items()
    }
    _write_indices(res, cfg, "Sobol' sensitivity indices", output)


def step_pce(paths: Mapping[str, tuple[str, str]], params: Sequence[str], output: str) -> None:
    """Polynomial-chaos Sobol' indices of every design: ``results/<study>/sensitivity/pce.nc``."""
    cfg = config_from_params(params)
    designs = expand_designs(cfg)
    order = cfg["sensitivity"]["pce_order"]
    res = {
        d: pce_fit(design, outputs, designs[d], order=order)
        for d, (design, outputs) in _design_table(paths).items()
    }
    _write_indices(res, cfg, "polynomial-chaos sensitivity indices", output)


def step_sens_figure(sobol: str, outputs: list[str]) -> None:
    """Bar chart of S1 and ST with their intervals, per design and output."""
    ds = open_dataset(sobol, what="sobol")
    for out in outputs:
        save_figure(
            plot_sobol(ds, title="Sobol' indices of tail-strike risk (SALib, bootstrap 95 % CI)"),
            out,
        )


def step_sens_indicator(
    params: Sequence[str], output: str, figures: Sequence[str], threads: int = 1
) -> None:
    """Measures for the yes/no outcome per design: ``sensitivity/indicator.nc`` and a figure.

    Per design, :data:`INDICATOR_FILTER_SAMPLES` independent trajectories (its parameters,
    airspeed and alpha) for Monte Carlo filtering and PAWN, and a Saltelli design of
    ``sensitivity.n_base`` (at most 1024) for the Sobol' indices of the indicator itself.
    """
    cfg = config_from_params(params)
    s = cfg["sensitivity"]
    parts = []
    for d in expand_designs(cfg):
        c = design_config(cfg, d)
        fs = indicator_samples(c, d, n=INDICATOR_FILTER_SAMPLES, seed=design_seed(c, d, "filter"))
        sd = sobol_design(
            indicator_parameters(c, d),
            n_base=min(int(s["n_base"]), 1024),
            seed=design_seed(c, d, "indicator"),
        )
        res = indicator_measures(
            {d: (fs, indicator_of(fs, c, threads), (sd, indicator_of(sd, c, threads)))},
            seed=design_seed(c, d, "indicator-bootstrap"),
            n_resamples=int(s["n_resamples"]),
        )
        parts.append(res)
        log(f"indicator {d}: {int(res['n_impacts'].sum())} impacts of {fs.sizes['sample']}")
    ds = concat(parts, "design")
    ds.attrs.update(provenance(cfg, "impact-indicator sensitivity measures"))
    write_netcdf(ds, output)
    for path in figures:
        save_figure(plot_indicator(ds), path)


def step_sens_summary(
    sobol: str, pce: str, params: Sequence[str], output: str, indicator: str | None = None
) -> None:
    """The report section on sensitivity (``results/<study>/sensitivity/summary.md``).

    With ``indicator`` (``sensitivity/indicator.nc``) it ends with which inputs separate
    impacts from clear releases (:func:`stochsep.indicator.indicator_summary`).
    """
    cfg = config_from_params(params)
    text = sensitivity_summary(
        open_dataset(sobol, what="sobol"), open_dataset(pce, what="pce"), expand_designs(cfg)
    )
    if indicator:
        text += "\n" + indicator_summary(open_dataset(indicator, what="indicator"))
    with atomic_path(output) as tmp:
        tmp.write_text(text)
