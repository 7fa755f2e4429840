"""Adapter: samples of one sensitivity design."""

import sys

from stochsep.sensitivity_steps import step_sens_sample

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_sample(
    list(snakemake.params),
    snakemake.wildcards.design,
    snakemake.wildcards.kind,
    snakemake.output[0],
)
