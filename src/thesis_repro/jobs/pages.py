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
from thesis_repro.storage.layout import DIFF_JSON, results_root
from thesis_repro.studies.design_map import write_grid_study

logger = logging.getLogger(__name__)


def report_job(snakemake_config: dict, diff_json: str, output: str, log_path: str) -> None:
    """``reports/index.html`` from the results directory that holds ``diff_json`` (its input
    ``{results}/diff.json``)."""

    def work():
        config = load_workflow_config(snakemake_config)
        build_report(config, results_root(diff_json, DIFF_JSON), Path(output))
        logger.info("%s", f"wrote {output}")

    guarded_job(log_path, work)


def study_page_job(snakemake_config: dict, page: str, table: str, best: str, log_path: str) -> None:
    """The study page of the configuration's design grid (``page``, beside the report) with
    its table ``table`` (``{results}/study/{grid}.csv``) and best designs ``best`` (``.json``)."""

    def work():
        config = load_workflow_config(snakemake_config)
        results = results_root(table, Path("study") / Path(table).name)
        study = write_grid_study(config, results, table, best)
        build_study_page(config, study, results, Path(page))
        logger.info("%s", f"wrote {page}, {table} and {best}")

    guarded_job(log_path, work)


def robustness_page_job(snakemake_config: dict, outcomes: str, page: str, log_path: str) -> None:
    """The robustness study's page (``page``) from its outcomes."""

    def work():
        config, _ = robustness_configuration(snakemake_config)
        build_robustness_page(config, outcomes, page)
        logger.info("%s", f"wrote {page}")

    guarded_job(log_path, work)

