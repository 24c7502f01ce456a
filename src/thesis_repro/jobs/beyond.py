"""The analyses beyond the thesis: elastomer divergence, modes and Campbell, agreement, sweeps, tuning."""

from __future__ import annotations

import logging

from thesis_repro.jobs.guard import configurations, guarded_job
from thesis_repro.storage.layout import Layout
from thesis_repro.storage.netcdf import write_atomic
from thesis_repro.studies.beyond_thesis import (
    agreement_dataset,
    campbell_dataset,
    modes_dataset,
    sweep_dataset,
    tuning_dataset,
)
from thesis_repro.studies.elastomer_divergence import write_divergence_evidence

logger = logging.getLogger(__name__)


def divergence_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """The elastomer divergence evidence as JSON."""

    def work():
        config, settings = configurations(snakemake_config)
        write_divergence_evidence(config, settings.divergence_speeds, output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def modes_job(snakemake_config: dict, modes_output: str, campbell_output: str, log_path: str) -> None:
    """The modal table and the Campbell diagram of every workflow design."""

    def work():
        config, settings = configurations(snakemake_config)
        modes = modes_dataset(config, config.designs, settings.modes_rpm, settings.n_modes)
        write_atomic(modes, modes_output)
        write_atomic(campbell_dataset(config, config.designs, settings.campbell_rpm, settings.n_modes),
                     campbell_output)
        if modes.attrs.get("skipped"):
            logger.info("%s", modes.attrs["skipped"])
        logger.info("%s", f"wrote {modes_output}, {campbell_output}")

    guarded_job(log_path, work)


def agreement_job(snakemake_config: dict, layout: Layout, output: str, log_path: str) -> None:
    """RK4 against the exact steady state for every corrected workflow run of the results in
    ``layout``, written to ``output`` (its ``beyond/agreement.nc``)."""

    def work():
        config, _ = configurations(snakemake_config)
        write_atomic(agreement_dataset(config, layout.results_dir, config.designs), output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def sweep_job(snakemake_config: dict, designs, outputs, log_path: str) -> None:
    """The dense frequency-domain sweep of each of ``designs`` to the matching path of
    ``outputs``, in one process (its start-up and the chirp transforms of the common speed
    grid shared by all designs)."""

    def work():
        config, settings = configurations(snakemake_config)
        for design, output in zip(designs, outputs, strict=True):
            dataset = sweep_dataset(config, design, settings.sweep_rpm, settings.sweep_max_order)
            write_atomic(dataset, output)
            logger.info("%s", dataset.attrs.get("skipped") or f"wrote {output}")

    guarded_job(log_path, work)


def tuning_job(snakemake_config: dict, design: str, output: str, log_path: str) -> None:
    """The tuned ``design`` for every speed range of the report configuration."""

    def work():
        config, settings = configurations(snakemake_config)
        dataset = tuning_dataset(config, design, settings.tuning_designs[design], settings.tuning_ranges,
                                 settings.tuning_n_speeds, settings.tuning_max_evaluations)
        write_atomic(dataset, output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)

