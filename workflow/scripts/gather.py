"""Adapter: gather a run's per-trajectory records by sample index."""

import sys

from stochsep.pipeline import step_gather

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_gather(list(snakemake.input.chunks), snakemake.input.design, snakemake.output[0])
