# A study of about 10^9 trajectories, streamed and reduced where it is computed: the default
# study (config/config.yaml, whose keys this file overrides) with 10^4 turbulence realisations
# per envelope point at each of the three turbulent levels.
#   make run CONFIG="config/config.yaml config/scale.yaml"   (Snakemake merges them in order)
#   .venv/bin/python benchmarks/pipeline_scale.py --config config/scale.yaml
# 3 stores x 61 x 181 points x (1 + 3 x 10^4) = 993,723,123 trajectories; outputs under
# results/scale/ (statistics, impact fields, tables, summary; no per-trajectory records).
study: scale
envelope:
  realizations: 10000
  levels: [none, weak, moderate, strong]
variants: {}              # no Figure 5 run
sensitivity:
  enabled: false
records:
  mode: auto              # 10^9 > max_trajectories: per-point statistics only (logged)
scatter:
  evaluate: 16            # 16 jobs of about 6.2 x 10^7 trajectories; on a cluster, more
