"""Snakemake wrapper: the band-statistics tables of one fidelity (thesis_repro.jobs.tables.tables_job)."""
from thesis_repro.jobs.tables import tables_job

tables_job(snakemake.config, snakemake.params.layout, snakemake.wildcards.fidelity, snakemake.params.files,
           snakemake.log[0])
