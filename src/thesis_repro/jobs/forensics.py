"""The forensic search's jobs: its cases and their ranking."""

from __future__ import annotations

import logging
from pathlib import Path

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.jobs.guard import guarded_job
from thesis_repro.storage.layout import Layout, netcdf_path
from thesis_repro.studies.forensics.cases import run_forensic_cases
from thesis_repro.studies.forensics.loading import load_spaces
from thesis_repro.studies.forensics.ranking import write_forensics

logger = logging.getLogger(__name__)


def forensics_cases_job(snakemake_config: dict, layout: Layout, records: list[str], log_path: str) -> None:
    """Simulate the cases of the forensic search whose run records are ``records`` (in
    ``layout``'s forensics folder, ``runs/…/{rpm}.json``, the NetCDF files beside them)."""

    def work():
        config = load_workflow_config(snakemake_config)
        paths = [str(netcdf_path(Path(r).relative_to(layout.forensics_dir))) for r in records]
        run_forensic_cases(config, load_spaces(config), layout.results_dir, paths)

    guarded_job(log_path, work)


def forensics_rank_job(snakemake_config: dict, layout: Layout, log_path: str) -> None:
    """Rank the forensic candidates of the results in ``layout``: one ranking per block and
    ``summary.json`` in its forensics folder."""

    def work():
        config = load_workflow_config(snakemake_config)
        logger.info("wrote %s", write_forensics(config, load_spaces(config), layout.results_dir))

    guarded_job(log_path, work)

