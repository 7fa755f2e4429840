"""Adapter: gather evaluation chunks by sample index."""

import sys

from stochsep.pipeline import step_gather

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_gather(list(snakemake.input.chunks), snakemake.input.samples, snakemake.output[0])
