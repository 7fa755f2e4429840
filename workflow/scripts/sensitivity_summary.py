"""Adapter: the sensitivity section of the summary."""

import sys

from stochsep.sensitivity_steps import step_sens_summary

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_summary(
    snakemake.input.sobol,
    snakemake.input.pce,
    list(snakemake.params),
    snakemake.output[0],
    indicator=snakemake.input.indicator,
)
