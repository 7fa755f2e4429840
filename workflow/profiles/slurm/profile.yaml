# Snakemake 9 profile: run the stochsep workflow on a Slurm cluster through
# snakemake-executor-plugin-slurm (>= 2.8). No rule needs editing for this.
#
#   export STOCHSEP_SLURM_PARTITION=<partition>   # e.g. "compute"   (required)
#   export STOCHSEP_SLURM_ACCOUNT=<account>       # e.g. "proj1234"; "" = no -A / let the plugin guess
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml
#
# Every key is the long name of a `snakemake` command-line option without the
# leading "--" (see `snakemake --help`). A flag given on the command line replaces
# the whole top-level key of the same name here (e.g. `--default-resources ...`
# replaces ALL of default-resources below, so prefer --set-resources for tweaks).
# See README.md next to this file.

executor: slurm

# Maximum number of Slurm jobs queued/running at the same time.
jobs: 100
# Cores for rules declared `localrules:` (they run on the submit host, not in Slurm).
local-cores: 1

# Resources of every rule that does not declare its own. Rules declare threads,
# mem_mb and runtime themselves; these are only the fallback.
default-resources:
  # Placeholders, expanded from the environment when jobs are submitted
  # (Snakemake runs os.path.expandvars on resource values). Replace them with
  # literal names if you prefer editing this file, e.g. slurm_partition: "compute".
  slurm_partition: "$STOCHSEP_SLURM_PARTITION"
  # An empty value ("") submits without -A: the plugin then guesses the account
  # from your recent jobs (sacct) or submits without one.
  slurm_account: "$STOCHSEP_SLURM_ACCOUNT"
  mem_mb: 2000      # per job -> sbatch --mem
  runtime: 60       # minutes per job -> sbatch -t
  # slurm_extra: "'--qos=normal'"   # anything else sbatch needs, quoted twice

# Per-rule overrides go here instead of into the rules, e.g.
# set-resources:
#   evaluate:
#     mem_mb: 8000
#     runtime: 240
# set-threads:
#   evaluate: 8
# set-scatter:
#   evaluate: 64

# Shared file systems on clusters lag: wait this long (s) for outputs to appear.
latency-wait: 60
# Resubmit a failed job this many times (rules can scale resources with `attempt`).
retries: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
show-failed-logs: true

# --- snakemake-executor-plugin-slurm settings (== --slurm-<name>) ---
# Job names become "stochsep_<run uuid>", easy to find in squeue.
slurm-jobname-prefix: stochsep
# Keep the Slurm logs (.snakemake/slurm_logs/) of failed jobs only.
slurm-keep-successful-logs: false
# The plugin polls job states with `sacct` when Slurm accounting is available and
# falls back to `squeue` otherwise. Force one with:
# slurm-status-command: squeue   # needs MinJobAge >= 3 * init-seconds below
# slurm-init-seconds-before-status-checks: 40
# slurm-requeue: true            # on clusters with preemption
# slurm-qos: normal
