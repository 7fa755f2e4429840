"""Adapter: Sobol' (SALib) or polynomial-chaos (chaospy) indices of every design."""

import sys

from stochsep.sensitivity_steps import step_pce, step_sobol

sys.stderr = open(snakemake.log[0], "w", buffering=1)
designs = [k.removeprefix("samples_") for k in snakemake.input.keys() if k.startswith("samples_")]
paths = {d: (snakemake.input[f"samples_{d}"], snakemake.input[f"outputs_{d}"]) for d in designs}
step = step_sobol if snakemake.rule == "sobol" else step_pce
step(paths, list(snakemake.params), snakemake.output[0])
