"""Adapter: gather a sensitivity design's per-sample outputs."""

import sys

from stochsep.sensitivity_steps import step_sens_gather

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_gather(list(snakemake.input.chunks), snakemake.input.samples, snakemake.output[0])
