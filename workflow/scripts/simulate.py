"""Snakemake wrapper: simulate the batch of cases the rule is named after (thesis_repro.jobs.simulate_batch_job)."""
from thesis_repro.jobs import simulate_batch_job

simulate_batch_job(snakemake.config, snakemake.rule, list(snakemake.output), snakemake.log[0])
