# The tiny study streamed as a large one is: no per-trajectory records, 4 evaluate chunks of
# about 300 trajectories each (the Slurm test runs it locally and through the Slurm profile).
study: tiny-streamed
seed: 7
envelope:
  design: grid
  grid: {airspeed: 7, alpha: 19}
  realizations: 2
  levels: [none, strong]
records: {mode: none}
scatter: {evaluate: 4}
variants: {}
sensitivity: {enabled: false}
