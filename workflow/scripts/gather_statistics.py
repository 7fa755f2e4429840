"""Adapter: sum a run's partial statistics."""

import sys

from stochsep.pipeline import step_gather_statistics

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_gather_statistics(list(snakemake.input.partials), snakemake.input.design, snakemake.output[0])
