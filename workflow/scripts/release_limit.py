"""Adapter: the release airspeed limit (results/<study>/release/)."""

import sys

from stochsep.pipeline import step_release_limit

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_release_limit(
    list(snakemake.params),
    snakemake.output.nc,
    [snakemake.output.png, snakemake.output.svg],
    threads=snakemake.threads,
)
