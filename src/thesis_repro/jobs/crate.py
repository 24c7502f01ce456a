"""The run crate of a reproduction, the workflow's last step."""

from __future__ import annotations

import logging

from thesis_repro.jobs.guard import guarded_job
from thesis_repro.provenance.run_crate import build_run_crate
from thesis_repro.storage.layout import Layout

logger = logging.getLogger(__name__)


def crate_job(snakemake_config: dict, layout: Layout, skip: list[str], repository: str, log_path: str) -> None:
    """The run crate of the results in ``layout`` (its ``ro-crate-metadata.json``), written in
    place; ``skip``: the job's own log and benchmark (relative to the results directory), which
    are not finished while it runs; ``repository``: the checkout whose Snakefile runs
    (``workflow.basedir``)."""

    def work():
        summary = build_run_crate(layout.results_dir, skip=tuple(skip), repository=repository)
        logger.info("%s", f"wrote {layout.run_crate}: {summary.jobs} jobs, {summary.files} files "
                          f"({summary.recorded_hashes} hashes from their run records)")

    guarded_job(log_path, work)

