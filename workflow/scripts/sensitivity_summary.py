"""Adapter: the sensitivity section of the summary."""

import sys

from stochsep.sensitivity_study import step_sens_summary

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_summary(
    snakemake.input.sobol, snakemake.input.pce, snakemake.params.config, snakemake.output[0]
)
