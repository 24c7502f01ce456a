"""Snakemake wrapper: RK4 against the exact steady state (thesis_repro.jobs.agreement_job)."""
from thesis_repro.jobs import agreement_job, results_dir

agreement_job(snakemake.config, results_dir(snakemake.config), snakemake.output[0], snakemake.log[0])
