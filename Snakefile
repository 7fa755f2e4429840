from snakemake.utils import min_version

min_version("9.0")


# No configfile directive: the study's config is given with --configfile (the Makefile's
# CONFIG, default config/config.yaml), so a user's complete config is not merged key by key
# into the default study's. Several files merge in order: CONFIG="config/config.yaml
# config/scale.yaml".


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/sample.smk"
include: "workflow/rules/evaluate.smk"
include: "workflow/rules/fields.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/release.smk"
include: "workflow/rules/aircraft_models.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        final_outputs(),
