"""Snakemake wrapper: the elastomer divergence evidence (thesis_repro.jobs.beyond.divergence_job)."""
from thesis_repro.jobs.beyond import divergence_job

divergence_job(snakemake.config, snakemake.output[0], snakemake.log[0])
