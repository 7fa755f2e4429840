"""Adapter: the Table 2 analogue."""

import sys

from stochsep.pipeline import step_tables

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_tables(
    dict(snakemake.input.items()),
    list(snakemake.params),
    snakemake.output.csv,
    snakemake.output.md,
)
