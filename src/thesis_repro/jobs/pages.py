"""The HTML pages: the report, a design grid's study page, the robustness page."""

from __future__ import annotations

import logging
from pathlib import Path

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.jobs.guard import guarded_job
from thesis_repro.jobs.robustness import robustness_configuration
from thesis_repro.report.build import build_report
from thesis_repro.report.robustness_page import build_robustness_page
from thesis_repro.report.study_page import build_study_page
from thesis_repro.storage.layout import Layout
from thesis_repro.studies.design_map import write_grid_study

logger = logging.getLogger(__name__)


def report_job(snakemake_config: dict, layout: Layout, output: str, log_path: str) -> None:
    """``reports/index.html`` (``output``) from the results in ``layout``."""

    def work():
        config = load_workflow_config(snakemake_config)
        build_report(config, layout.results_dir, Path(output))
        logger.info("%s", f"wrote {output}")

    guarded_job(log_path, work)


def study_page_job(snakemake_config: dict, layout: Layout, page: str, table: str, best: str, log_path: str) -> None:
    """The study page of the configuration's design grid (``page``, beside the report) from the
    results in ``layout``, with its table ``table`` (``study/{grid}.csv``) and best designs
    ``best`` (``.json``)."""

    def work():
        config = load_workflow_config(snakemake_config)
        study = write_grid_study(config, layout.results_dir, table, best)
        build_study_page(config, study, layout.results_dir, Path(page))
        logger.info("%s", f"wrote {page}, {table} and {best}")

    guarded_job(log_path, work)


def robustness_page_job(snakemake_config: dict, layout: Layout, outcomes: str, page: str, log_path: str) -> None:
    """The robustness study's page (``page``) from its ``outcomes`` in the results of ``layout``."""

    def work():
        config, _ = robustness_configuration(snakemake_config)
        build_robustness_page(config, layout.results_dir, outcomes, page)
        logger.info("%s", f"wrote {page}")

    guarded_job(log_path, work)

