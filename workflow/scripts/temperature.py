"""Adapter: the temperature scan (results/<study>/temperature/)."""

import sys

from stochsep.pipeline import step_temperature

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_temperature(
    list(snakemake.params),
    snakemake.output.nc,
    snakemake.output.csv,
    [snakemake.output.png, snakemake.output.svg],
    threads=snakemake.threads,
)
