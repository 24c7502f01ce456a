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
  # the simulation jobs: each kernel family's lane batches shared among about 2 x cores jobs
  # (thesis_repro.scheduling), more when a family has more cases than this; docs/cluster.md
  max_cases_per_job: 64
rerun-incomplete: true
