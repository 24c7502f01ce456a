"""Snakemake wrapper: the dense sweeps of the workflow's designs (thesis_repro.jobs.beyond.sweep_job)."""
from thesis_repro.jobs.beyond import sweep_job

sweep_job(snakemake.config, snakemake.params.designs, list(snakemake.output), snakemake.log[0])
