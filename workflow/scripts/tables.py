"""Adapter: the Table 2 analogue."""

import sys

from stochsep.pipeline import step_tables

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_tables(
    snakemake.input.evaluations,
    snakemake.input.cfd,
    snakemake.params.config,
    snakemake.output.csv,
    snakemake.output.md,
)
