# Slurm cluster (snakemake-executor-plugin-slurm 2.8.0, snakemake 9.27):
#
#   export THESIS_SLURM_ACCOUNT=myaccount THESIS_SLURM_PARTITION=short   # or write them below
#   snakemake --profile workflow/profiles/slurm [--configfile config/studies/roller_map.yaml]
#
# Keys are snakemake's command-line options without the dashes; an option given on the command
# line wins over the key here (a --config on the command line replaces `config:` below: repeat
# max_cases_per_job there). docs/cluster.md explains every key and what it costs.
executor: slurm
# jobs queued or running at once (each job is one core): about the cores you may use
jobs: 100
config:
  # a job carries lane batches of one kernel family, about this many cases at most: 24 cases
  # are 1-3 min of work at the measured cost (docs/cluster.md) against 7-11 s start-up in the
  # allocation; fewer cases per job give more jobs for more nodes
  max_cases_per_job: 24
default-resources:
  # Values are Python expressions. Empty means "not given": the plugin then uses the cluster's
  # default partition (`sinfo -o %P`, marked *) and guesses the account.
  # On your cluster: slurm_account: "'myaccount'"  slurm_partition: "'short'"
  slurm_account: "__import__('os').environ.get('THESIS_SLURM_ACCOUNT', '')"
  slurm_partition: "__import__('os').environ.get('THESIS_SLURM_PARTITION', '')"
  # for a rule that declares none (every rule of this workflow declares both, measured)
  mem_mb: 1000
  runtime: 30   # minutes (sbatch -t)
# Status checks: the plugin's default `sacct` needs Slurm accounting (slurmdbd). Without it
# (`sacct` says "accounting storage is disabled") use `squeue`, which needs
# MinJobAge >= 3 x slurm-init-seconds-before-status-checks (`scontrol show config | grep MinJobAge`).
# slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 40   # the plugin's default; do not poll a shared controller fast
slurm-keep-successful-logs: false             # .snakemake/slurm_logs/rule_<name>/<jobid>.log; true to debug
# seconds to wait for a job's outputs to appear on the head node (NFS/Lustre attribute caching)
latency-wait: 60
# a job killed by the cluster (preempted, scancel, node failure) is submitted once more
retries: 1
rerun-incomplete: true
