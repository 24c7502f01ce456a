"""Snakemake wrapper: simulate the variant cases of one job (thesis_repro.jobs.run_variant_job)."""
from thesis_repro.jobs import run_variant_job

run_variant_job(snakemake.config, snakemake.params.paths, list(snakemake.output), snakemake.log[0])
