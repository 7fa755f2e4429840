"""Adapter: write a run's samples."""

import sys

from stochsep.pipeline import step_sample

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sample(snakemake.params.config, snakemake.wildcards.run, snakemake.output[0])
