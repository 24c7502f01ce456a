"""Snakemake wrapper: the band-statistics tables of one fidelity (thesis_repro.jobs.tables_job)."""
from thesis_repro.jobs import results_dir, tables_job

tables_job(snakemake.config, results_dir(snakemake.config), snakemake.wildcards.fidelity, snakemake.params.files,
           snakemake.log[0])
