"""The band-statistics tables, the diff against the published tables and the ablation's diffs."""

from __future__ import annotations

import logging

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.jobs.guard import configurations, guarded_job
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.files import write_diff_reports
from thesis_repro.storage.layout import Layout
from thesis_repro.studies.ablation import write_ablation_diff

logger = logging.getLogger(__name__)


def tables_job(snakemake_config: dict, layout: Layout, fidelity: str, files_by_design: dict, log_path: str) -> None:
    """The band-statistics tables of one fidelity in ``layout`` (the results as the job sees
    them); ``files_by_design`` are the case files of each design relative to the results directory."""
    guarded_job(log_path, lambda: write_tables(layout.results_dir, fidelity, dict(files_by_design)))


def diff_job(snakemake_config: dict, layout: Layout, markdown: str, json_path: str, log_path: str) -> None:
    """The diff against the published tables of the results in ``layout``, written to
    ``markdown`` and ``json_path`` (its ``diff.md`` and ``diff.json``)."""

    def work():
        diff = compute_diff(load_workflow_config(snakemake_config), layout.results_dir)
        write_diff_reports(diff, markdown, json_path)
        logger.info("diff: exit code %s", diff.exit_code)

    guarded_job(log_path, work)


def ablation_diff_job(snakemake_config: dict, layout: Layout, switch: str, log_path: str) -> None:
    """Tabulate and diff the simulated ablation of ``switch`` in ``layout``: its
    :meth:`~thesis_repro.storage.layout.Layout.ablation` directory's tables and ``diff.json``."""

    def work():
        config, settings = configurations(snakemake_config)
        logger.info("%s", f"wrote {write_ablation_diff(config, settings, switch, layout.results_dir)}")

    guarded_job(log_path, work)

