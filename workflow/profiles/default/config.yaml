# Works everywhere: local execution. Cluster settings live in workflow/profiles/slurm/.
rerun-incomplete: true
printshellcmds: false
show-failed-logs: true
keep-going: false
latency-wait: 5
