"""Adapter: write a run's design points."""

import sys

from stochsep.pipeline import step_sample

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sample(list(snakemake.params), snakemake.wildcards.run, snakemake.output[0])
