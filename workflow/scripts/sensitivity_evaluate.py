"""Adapter: one chunk of a sensitivity design (each sample a whole envelope)."""

import sys

from stochsep.sensitivity_steps import step_sens_evaluate

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_evaluate(
    snakemake.input[0],
    list(snakemake.params),
    snakemake.wildcards.scatteritem,
    snakemake.output[0],
    threads=snakemake.threads,
)
