"""Snakemake wrapper: the tuned absorber of one design (thesis_repro.jobs.beyond.tuning_job)."""
from thesis_repro.jobs.beyond import tuning_job

tuning_job(snakemake.config, snakemake.wildcards.tuned, snakemake.output[0], snakemake.log[0])
