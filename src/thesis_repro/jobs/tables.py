"""The band-statistics tables, the diff against the published tables and the ablation's diffs."""

from __future__ import annotations

import logging

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.jobs.guard import configurations, guarded_job
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.files import write_diff_reports
from thesis_repro.storage.layout import DIFF_MARKDOWN, ablation_diff_file, design_table_paths, results_root
from thesis_repro.studies.ablation import write_ablation_diff

logger = logging.getLogger(__name__)


def tables_job(snakemake_config: dict, fidelity: str, files_by_design: dict, outputs: list[str], log_path: str) -> None:
    """The band-statistics tables of one fidelity; ``files_by_design`` are the case files of each
    design relative to the results directory, ``outputs`` the table files
    (``{results}/tables/{fidelity}/…``, the results directory is found from the first)."""
    design = next(iter(files_by_design))
    results_dir = results_root(outputs[0], design_table_paths(f"tables/{fidelity}", design)[0])
    guarded_job(log_path, lambda: write_tables(results_dir, fidelity, dict(files_by_design)))


def diff_job(snakemake_config: dict, markdown: str, json_path: str, log_path: str) -> None:
    """The diff against the published tables: ``{results}/diff.md`` and ``diff.json`` (the
    results directory is found from them)."""

    def work():
        diff = compute_diff(load_workflow_config(snakemake_config), results_root(markdown, DIFF_MARKDOWN))
        write_diff_reports(diff, markdown, json_path)
        logger.info("diff: exit code %s", diff.exit_code)

    guarded_job(log_path, work)


def ablation_diff_job(snakemake_config: dict, switch: str, output: str, log_path: str) -> None:
    """Tabulate and diff the simulated ablation of ``switch``; ``output`` is its
    ``{results}/ablation/{switch}/diff.json`` (the results directory is found from it)."""

    def work():
        config, settings = configurations(snakemake_config)
        results_dir = results_root(output, ablation_diff_file(switch))
        logger.info("%s", f"wrote {write_ablation_diff(config, settings, switch, results_dir)}")

    guarded_job(log_path, work)

