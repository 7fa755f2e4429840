"""Adapter: an impact-field figure (PNG and SVG)."""

import sys

from stochsep.pipeline import step_field_figure

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_field_figure(
    snakemake.input.field,
    [snakemake.output.png, snakemake.output.svg],
    snakemake.params.title,
    table=snakemake.input.table,
)
