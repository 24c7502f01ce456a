"""Snakemake wrapper: the elastomer divergence evidence (thesis_repro.report.jobs.divergence_job)."""
from thesis_repro.report.jobs import divergence_job

divergence_job(snakemake.config, snakemake.output[0], snakemake.log[0])
