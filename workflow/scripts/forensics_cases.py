"""Snakemake wrapper: simulate some cases of the forensic search (thesis_repro.jobs.forensics.forensics_cases_job)."""
from thesis_repro.jobs.forensics import forensics_cases_job

forensics_cases_job(snakemake.config, snakemake.params.layout, list(snakemake.output), snakemake.log[0])
