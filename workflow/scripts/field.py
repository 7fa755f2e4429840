"""Adapter: bin evaluations into an impact field."""

import sys

from stochsep.pipeline import step_field

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_field(snakemake.input[0], snakemake.params.config, snakemake.params.run, snakemake.output[0])
