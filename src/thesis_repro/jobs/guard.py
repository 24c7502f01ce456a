"""The guard every job runs in: the package's log records to the job's log file, a one-line error
instead of a traceback; and the configurations a job loads."""

from __future__ import annotations

import contextlib
import logging
import sys

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.errors import ConfigError, DivergenceError, ProvenanceError, TrackingError, WindowIncompleteError
from thesis_repro.studies.settings import load_report_settings

logger = logging.getLogger(__name__)
#: The package's logger: every module logs to a child of it (``logging.getLogger(__name__)``).
PACKAGE_LOGGER = logging.getLogger("thesis_repro")


@contextlib.contextmanager
def package_logging(stream, level: int = logging.INFO):
    """Send the package's log records of ``level`` and above to ``stream`` (plain messages)
    while the block runs; the CLI (the terminal) and :func:`guarded_job` (a job's log file)
    set their handlers with it."""
    handler = logging.StreamHandler(stream)
    handler.setFormatter(logging.Formatter("%(message)s"))
    handler.setLevel(level)
    previous = PACKAGE_LOGGER.level
    PACKAGE_LOGGER.addHandler(handler)
    PACKAGE_LOGGER.setLevel(min(level, previous) if previous else level)
    try:
        yield handler
    finally:
        PACKAGE_LOGGER.removeHandler(handler)
        PACKAGE_LOGGER.setLevel(previous)


def guarded_job(log_path: str, work) -> None:
    """Run ``work()`` for a Snakemake job with the package's log records going to its log file
    (level INFO: the progress lines) and its errors also to stderr (:func:`package_logging`).

    A configuration error, a bad value, a run whose window did not fill or a tracking-store
    problem ends the process with exit status 1 and a one-line message in the log and on
    stderr instead of a traceback.
    """
    with open(log_path, "w") as log, package_logging(log), package_logging(sys.stderr, logging.ERROR):
        try:
            work()
        except (ConfigError, DivergenceError, ValueError, TrackingError, WindowIncompleteError,
                ProvenanceError) as error:
            logger.error("thesis-repro: %s: %s", type(error).__name__, error)
            raise SystemExit(1) from None


def results_dir(snakemake_config: dict) -> str:
    """The workflow's results directory: ``results_dir`` of Snakemake's ``config`` (the shipped
    config/config.yaml sets it; ``results`` when unset, as workflow/rules/common.smk says)."""
    return str(snakemake_config.get("results_dir", "results"))


def configurations(snakemake_config: dict):
    config = load_workflow_config(snakemake_config)
    return config, load_report_settings(config)

