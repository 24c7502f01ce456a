"""The forensic search's jobs: its cases and their ranking."""

from __future__ import annotations

import logging
from pathlib import Path

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.jobs.guard import guarded_job
from thesis_repro.storage.layout import netcdf_path
from thesis_repro.studies.forensics.cases import run_forensic_cases
from thesis_repro.studies.forensics.loading import load_spaces
from thesis_repro.studies.forensics.ranking import write_forensics
from thesis_repro.studies.forensics.space import RESULTS_FOLDER as FORENSICS_RESULTS_FOLDER
from thesis_repro.studies.forensics.space import forensics_directory

logger = logging.getLogger(__name__)


def _forensics_results_dir(path: str) -> Path:
    """The results directory of a file of the forensic search (``{results}/forensics/…``)."""
    parts = Path(path).parts
    index = len(parts) - 1 - parts[::-1].index(FORENSICS_RESULTS_FOLDER)
    return Path(*parts[:index]) if index else Path(".")


def forensics_cases_job(snakemake_config: dict, records: list[str], log_path: str) -> None:
    """Simulate the cases of the forensic search whose run records are ``records``
    (``{results}/forensics/runs/…/{rpm}.json``, the NetCDF files beside them)."""

    def work():
        config = load_workflow_config(snakemake_config)
        results_dir = _forensics_results_dir(records[0])
        root = forensics_directory(results_dir)
        paths = [str(netcdf_path(Path(r).relative_to(root))) for r in records]
        run_forensic_cases(config, load_spaces(config), results_dir, paths)

    guarded_job(log_path, work)


def forensics_rank_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """Rank the forensic candidates: ``{results}/forensics/{block}.csv`` and ``summary.json``
    (``output`` is one of them, under the results directory)."""

    def work():
        config = load_workflow_config(snakemake_config)
        results_dir = _forensics_results_dir(output)
        logger.info("wrote %s", write_forensics(config, load_spaces(config), results_dir))

    guarded_job(log_path, work)

