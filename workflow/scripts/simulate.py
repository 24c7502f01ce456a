"""Snakemake wrapper: simulate the speeds of one job (thesis_repro.jobs.run_job)."""
from thesis_repro.jobs import run_job

run_job(snakemake.config, snakemake.wildcards.design, snakemake.wildcards.fidelity, snakemake.params.speeds,
        list(snakemake.output), snakemake.log[0])
