"""Snakemake wrapper: the statistics tables of one fidelity (thesis_repro.tables.write_tables)."""
from thesis_repro.runner import guarded_job
from thesis_repro.tables import write_tables

guarded_job(snakemake.log[0], lambda log: write_tables(snakemake.params.results, snakemake.wildcards.fidelity,
                                                       dict(snakemake.params.files)))
