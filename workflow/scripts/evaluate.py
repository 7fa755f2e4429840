"""Adapter: evaluate one chunk of samples (threads go to numba)."""

import sys

from stochsep.pipeline import step_evaluate

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_evaluate(
    snakemake.input[0],
    snakemake.params.config,
    snakemake.wildcards.run,
    snakemake.wildcards.scatteritem,
    snakemake.output[0],
    threads=snakemake.threads,
)
