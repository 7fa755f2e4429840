import stochsep
from snakemake.utils import validate
from stochsep.pipeline import CFD_SUFFIX
from stochsep.sensitivity_study import expand_designs

# Validate the configuration before any job runs: JSON Schema (types, ranges, defaults)
# and then the library's own checks (the same schema plus cross-key rules).
validate(config, schema="../schemas/config.schema.yaml", set_default=True)
try:
    STUDY_CONFIG = stochsep.load_config(config)
except stochsep.ConfigError as exc:
    raise WorkflowError(f"invalid configuration: {exc}")

STUDY = STUDY_CONFIG["study"]
RUNS = [STUDY, STUDY + CFD_SUFFIX]
SENSITIVITY = STUDY_CONFIG["sensitivity"]["enabled"]
# Marker of the compiled-kernel cache, warmed once before the scattered jobs start.
KERNELS = "results/logs/compile_kernels.txt"


scattergather:
    evaluate=STUDY_CONFIG["scatter"]["evaluate"],
    sensitivity=STUDY_CONFIG["scatter"]["sensitivity"],


wildcard_constraints:
    run="[A-Za-z0-9_.-]+",
    design="[A-Za-z0-9_-]+",


def study_config():
    """The validated configuration, as passed to every script (a change reruns the steps)."""
    return {k: v for k, v in STUDY_CONFIG.items() if not k.startswith("_")}


def final_outputs():
    out = [
        "results/fields/impact_field.nc",
        f"results/fields/impact_field{CFD_SUFFIX}.nc",
        "results/tables/impact_probability.csv",
        "results/tables/impact_probability.md",
        "results/figures/figure3_impact_field.png",
        "results/figures/figure3_impact_field.svg",
        "results/figures/figure5_cfd_paper.png",
        "results/figures/figure5_cfd_paper.svg",
        "results/figures/example_trajectories.png",
        "results/figures/example_trajectories.svg",
        "results/calibration/calibration.json",
        "results/summary.md",
    ]
    if SENSITIVITY:
        out += [
            "results/sensitivity/sobol.nc",
            "results/sensitivity/pce.nc",
            "results/figures/sobol_indices.png",
        ]
    return out


def run_of_field(wildcards):
    """Evaluation run behind an impact field: the study, or its cfd-paper variant."""
    return STUDY + wildcards.field[len("impact_field") :]


def evaluations_of_field(wildcards):
    return f"results/evaluations/{run_of_field(wildcards)}.nc"


def attempt_scaled(base):
    """A resource that grows with the retry attempt (base * attempt)."""

    def scaled(wildcards, attempt):
        return base * attempt

    return scaled


def summary_inputs(wildcards):
    inputs = {
        "table": "results/tables/impact_probability.csv",
        "calibration": "results/calibration/calibration.json",
        "evaluations": f"results/evaluations/{STUDY}.nc",
    }
    if SENSITIVITY:
        inputs["sensitivity"] = "results/sensitivity/summary.md"
    return inputs


SENS_DESIGNS_EXPANDED = list(expand_designs(STUDY_CONFIG)) if SENSITIVITY else []


def sensitivity_inputs(kind):
    """Input function: every design's samples and gathered outputs for ``kind``."""

    def inputs(wildcards):
        out = {}
        for d in SENS_DESIGNS_EXPANDED:
            out[f"samples_{d}"] = f"results/sensitivity/samples/{d}-{kind}.nc"
            out[f"outputs_{d}"] = f"results/sensitivity/evaluations/{d}-{kind}.nc"
        return out

    return inputs
