"""Adapter: the study under each aircraft model (results/<study>/aircraft_models/)."""

import sys

from stochsep.pipeline import step_aircraft_models

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_aircraft_models(
    list(snakemake.params),
    snakemake.output.nc,
    [snakemake.output.png, snakemake.output.svg],
    threads=snakemake.threads,
)
