"""Adapter: example trajectories relative to the aircraft."""

import sys

from stochsep.pipeline import step_examples

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_examples(
    list(snakemake.params), [snakemake.output.png, snakemake.output.svg], snakemake.output.nc
)
