# The release limit down to 1e-6: `make run CONFIG="config/config.yaml config/release.yaml"`.
# Same study, so only the release_limit rule, the summary and the report rerun. Cells that Monte
# Carlo cannot decide within its budget (P far below a target) go to subset simulation over
# alpha_B and the Dryden gust innovations. The rule took 2 min 35 s on 2 cores (5.3 million
# trajectories, 125 of 432 cells by subset simulation).
release_limit:
  targets: [0.01, 0.001, 0.0001, 0.000001]
