"""Adapter: compile the numba kernels once (or load them from the cache)."""

import sys

from stochsep.pipeline import step_compile

sys.stderr = open(snakemake.log[0], "w", buffering=1)
step_compile(snakemake.output[0], workers=snakemake.threads, config=snakemake.config)
