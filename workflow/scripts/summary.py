"""Adapter: results/<study>/summary.md."""

import sys

from stochsep.pipeline import step_summary

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_summary(
    snakemake.input.table,
    snakemake.input.get("calibration"),
    snakemake.output[0],
    sensitivity=snakemake.input.get("sensitivity"),
    statistics=snakemake.input.statistics,
    release=snakemake.input.get("release"),
    temperature=snakemake.input.get("temperature"),
    free_pitch=snakemake.input.get("free_pitch"),
    aircraft_models=snakemake.input.get("aircraft_models"),
)
