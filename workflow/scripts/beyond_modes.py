"""Snakemake wrapper: modal table and Campbell diagram (thesis_repro.jobs.beyond.modes_job)."""
from thesis_repro.jobs.beyond import modes_job

modes_job(snakemake.config, snakemake.output.modes, snakemake.output.campbell, snakemake.log[0])
