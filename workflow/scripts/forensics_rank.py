"""Snakemake wrapper: rank the forensic candidates (thesis_repro.jobs.forensics.forensics_rank_job)."""
from thesis_repro.jobs.forensics import forensics_rank_job

forensics_rank_job(snakemake.config, snakemake.params.layout, snakemake.log[0])
