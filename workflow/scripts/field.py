"""Adapter: bin a run's per-point statistics into an impact field."""

import sys

from stochsep.pipeline import step_field

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_field(snakemake.input[0], list(snakemake.params), snakemake.output[0])
