"""Snakemake wrapper: simulate the cases the head planned for this rule (thesis_repro.jobs.simulation)."""
from thesis_repro.jobs.simulation import simulate_batch_job

simulate_batch_job(snakemake.rule, snakemake.params.plan, list(snakemake.output), snakemake.log[0])
