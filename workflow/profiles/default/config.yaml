# One machine (the project machines have 2 cores): the README's `snakemake -j2` as a profile,
#
#   snakemake --profile workflow/profiles/default [--configfile mine.yaml]
#
# Keys are snakemake's command-line options without the dashes (docs/cluster.md). Every rule
# declares its threads and resources (workflow/rules/*.smk, measured); nothing here overrides them.
# This profile is not picked up by itself: a workflow profile (profiles/default beside the
# Snakefile) would override the slurm profile key by key.
cores: 2
config:
  # one job per fidelity and speed (17-49 cases of the full reproduction; a few seconds of
  # start-up against minutes of work); docs/cluster.md
  max_cases_per_job: 64
rerun-incomplete: true
