"""Snakemake wrapper: the dense sweep of one design (thesis_repro.jobs.sweep_job)."""
from thesis_repro.jobs import sweep_job

sweep_job(snakemake.config, snakemake.wildcards.design, snakemake.output[0], snakemake.log[0])
