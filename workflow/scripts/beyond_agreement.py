"""Snakemake wrapper: RK4 against the exact steady state (thesis_repro.jobs.beyond.agreement_job)."""
from thesis_repro.jobs.beyond import agreement_job

agreement_job(snakemake.config, snakemake.params.layout, snakemake.output[0], snakemake.log[0])
