"""Adapter: calibrate one config key by bisection."""

import sys

from stochsep.pipeline import step_calibrate

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_calibrate(
    list(snakemake.params),
    snakemake.output.nc,
    snakemake.output.json,
    snakemake.output.png,
    threads=snakemake.threads,
)
