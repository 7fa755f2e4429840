"""Adapter: evaluate one chunk of a run's trajectories, reduced to per-point statistics."""

import sys

from stochsep.pipeline import step_evaluate

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_evaluate(
    snakemake.input.design,
    list(snakemake.params),
    snakemake.wildcards.scatteritem,
    snakemake.output.partial,
    snakemake.output.records,
    threads=snakemake.threads,
)
