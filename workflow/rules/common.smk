import functools

import stochsep
from snakemake.utils import validate
from stochsep.runs import (
    MAIN_RUN,
    field_name,
    records_plan,
    rule_params,
    run_config,
    run_trajectories,
    runs,
)
from stochsep.sensitivity_model import expand_designs

# Validate the configuration before any job runs: JSON Schema (types, ranges, defaults)
# and then the library's own checks (the same schema plus cross-key rules).
validate(config, schema="../schemas/config.schema.yaml", set_default=True)
try:
    STUDY_CONFIG = stochsep.load_config(config)
    RUNS = runs(STUDY_CONFIG)
    RUN_SIZES = {r: run_trajectories(STUDY_CONFIG, r) for r in RUNS}
except stochsep.ConfigError as exc:
    raise WorkflowError(f"invalid configuration: {exc}")

STUDY = STUDY_CONFIG["study"]
# Every output of a study lives under results/<study>/: two studies share a working directory.
R = f"results/{STUDY}"
SENSITIVITY = STUDY_CONFIG["sensitivity"]["enabled"]
CALIBRATE = STUDY_CONFIG["calibrate"]["enabled"]
RELEASE = STUDY_CONFIG["release_limit"]["enabled"]
TEMPERATURE = STUDY_CONFIG["temperature"]["enabled"]
FREE_PITCH = STUDY_CONFIG["free_pitch"]["enabled"]
AIRCRAFT_MODELS = STUDY_CONFIG["aircraft_models"]["enabled"]
# Marker of the compiled-kernel cache, warmed once before the scattered jobs start.
KERNELS = f"{R}/logs/compile_kernels.txt"
# Runs whose per-trajectory records are kept (config section `records`).
RECORDED = [
    r for r in RUNS if records_plan(STUDY_CONFIG["records"], RUN_SIZES[r])[0] != "none"
]
# Impact-field file stem -> run (declared variants; no run name is parsed).
RUN_OF_FIELD = {field_name(r): r for r in RUNS}
# Figure of each variant's impact field -> run; the cfd-paper variant is the paper's Figure 5.
FIGURE_OF_VARIANT = {
    ("figure5_cfd_paper" if r == "cfd-paper" else f"figure_{r}"): r for r in RUNS[1:]
}


scattergather:
    evaluate=STUDY_CONFIG["scatter"]["evaluate"],
    sensitivity=STUDY_CONFIG["scatter"]["sensitivity"],


wildcard_constraints:
    run="|".join(RUNS),
    design="[A-Za-z0-9_-]+",


def config_params(rule):
    """A rule's params: one 'key=value' string per config leaf it reads, for the job's run.

    Snakemake compares params one by one, so an edit reruns only the rules that read the
    edited key, and the rerun reason names it (stochsep.pipeline.RULE_SECTIONS).
    """
    n = len(run_params(rule, MAIN_RUN))

    def leaf(i):
        def value(wildcards):
            return run_params(rule, wildcards.get("run", MAIN_RUN))[i]

        return value

    return [leaf(i) for i in range(n)]


@functools.lru_cache(maxsize=None)
def run_params(rule, run):
    return tuple(rule_params(STUDY_CONFIG, rule, run))


def final_outputs():
    out = [f"{R}/fields/{field_name(r)}.nc" for r in RUNS]
    out += [f"{R}/statistics/{r}.nc" for r in RUNS]
    out += [f"{R}/evaluations/{r}.nc" for r in RECORDED]
    out += [
        f"{R}/tables/impact_probability.csv",
        f"{R}/tables/impact_probability.md",
        f"{R}/figures/figure3_impact_field.png",
        f"{R}/figures/figure3_impact_field.svg",
        f"{R}/figures/example_trajectories.png",
        f"{R}/figures/example_trajectories.svg",
        f"{R}/summary.md",
    ]
    if CALIBRATE:
        out.append(f"{R}/calibration/calibration.json")
    if TEMPERATURE:
        out += [
            f"{R}/temperature/temperature.nc",
            f"{R}/tables/temperature.csv",
            f"{R}/figures/temperature.png",
            f"{R}/figures/temperature.svg",
        ]
    if FREE_PITCH:
        out += [
            f"{R}/free_pitch/free_pitch.nc",
            f"{R}/tables/free_pitch.csv",
            f"{R}/figures/free_pitch.png",
            f"{R}/figures/free_pitch.svg",
        ]
    if RELEASE:
        out += [
            f"{R}/release/release_limit.nc",
            f"{R}/figures/release_limit.png",
            f"{R}/figures/release_limit.svg",
        ]
    if AIRCRAFT_MODELS:
        out += [
            f"{R}/aircraft_models/aircraft_models.nc",
            f"{R}/figures/aircraft_models.png",
            f"{R}/figures/aircraft_models.svg",
        ]
    for fig in FIGURE_OF_VARIANT:
        out += [f"{R}/figures/{fig}.png", f"{R}/figures/{fig}.svg"]
    if SENSITIVITY:
        out += [
            f"{R}/sensitivity/sobol.nc",
            f"{R}/sensitivity/pce.nc",
            f"{R}/sensitivity/indicator.nc",
            f"{R}/figures/sobol_indices.png",
            f"{R}/figures/indicator_measures.png",
        ]
    return out


def statistics_of_field(wildcards):
    return f"{R}/statistics/{RUN_OF_FIELD[wildcards.field]}.nc"


def field_of_figure(wildcards):
    return f"{R}/fields/{field_name(FIGURE_OF_VARIANT[wildcards.figure])}.nc"


def title_of_figure(wildcards):
    run = FIGURE_OF_VARIANT[wildcards.figure]
    model = run_config(STUDY_CONFIG, run)["aero"]["model"]
    return f"Variant {run}: aero model {model}" + (
        " (Figure 5 analogue)" if wildcards.figure == "figure5_cfd_paper" else ""
    )


def statistics_of_runs(wildcards):
    return {r: f"{R}/statistics/{r}.nc" for r in RUNS}


def attempt_scaled(base):
    """A resource that grows with the retry attempt (base * attempt)."""

    def scaled(wildcards, attempt):
        return base * attempt

    return scaled


def summary_inputs(wildcards):
    inputs = {
        "table": f"{R}/tables/impact_probability.csv",
        "statistics": f"{R}/statistics/{MAIN_RUN}.nc",
    }
    if CALIBRATE:
        inputs["calibration"] = f"{R}/calibration/calibration.json"
    if SENSITIVITY:
        inputs["sensitivity"] = f"{R}/sensitivity/summary.md"
    if RELEASE:
        inputs["release"] = f"{R}/release/release_limit.nc"
    if TEMPERATURE:
        inputs["temperature"] = f"{R}/temperature/temperature.nc"
    if FREE_PITCH:
        inputs["free_pitch"] = f"{R}/free_pitch/free_pitch.nc"
    if AIRCRAFT_MODELS:
        inputs["aircraft_models"] = f"{R}/aircraft_models/aircraft_models.nc"
    return inputs


SENS_DESIGNS_EXPANDED = list(expand_designs(STUDY_CONFIG)) if SENSITIVITY else []


def sensitivity_inputs(kind):
    """Input function: every design's samples and gathered outputs for ``kind``."""

    def inputs(wildcards):
        out = {}
        for d in SENS_DESIGNS_EXPANDED:
            out[f"samples_{d}"] = f"{R}/sensitivity/samples/{d}-{kind}.nc"
            out[f"outputs_{d}"] = f"{R}/sensitivity/evaluations/{d}-{kind}.nc"
        return out

    return inputs
