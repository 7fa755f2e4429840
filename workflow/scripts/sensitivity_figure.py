"""Adapter: bar chart of Sobol' indices."""

import sys

from stochsep.sensitivity_steps import step_sens_figure

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_sens_figure(snakemake.input[0], [snakemake.output.png, snakemake.output.svg])
