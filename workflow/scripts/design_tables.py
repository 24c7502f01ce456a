"""Snakemake wrapper: the band-statistics tables of one fidelity (thesis_repro.jobs.tables.tables_job)."""
from thesis_repro.jobs.tables import tables_job

tables_job(snakemake.config, snakemake.wildcards.fidelity, snakemake.params.files, list(snakemake.output),
           snakemake.log[0])
