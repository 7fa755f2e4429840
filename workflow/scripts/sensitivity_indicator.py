"""Adapter: the impact-indicator measures of every sensitivity design."""

import sys

from stochsep.sensitivity_steps import step_sens_indicator

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_indicator(
    list(snakemake.params),
    snakemake.output.nc,
    [snakemake.output.png, snakemake.output.svg],
    threads=snakemake.threads,
)
