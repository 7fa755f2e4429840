"""Adapter: the envelope with the attitude free (results/<study>/free_pitch/)."""

import sys

from stochsep.pipeline import step_free_pitch

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_free_pitch(
    list(snakemake.params),
    snakemake.output.nc,
    snakemake.output.csv,
    [snakemake.output.png, snakemake.output.svg],
    threads=snakemake.threads,
)
