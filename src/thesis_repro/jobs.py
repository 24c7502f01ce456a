"""Every Snakemake entry point: one function per rule, called by ``workflow/scripts/*.py``.

Each job loads the workflow configuration (:func:`thesis_repro.config.loader.load_workflow_config`),
does its work and writes its outputs; a configuration error, a bad value, a divergence that
is not a result or a tracking-store problem ends the job with a one-line message in its log
and on stderr (:func:`guarded_job`), never a traceback. This module and :mod:`thesis_repro.cli`
are the only ones that may import every layer.
"""

from __future__ import annotations

import contextlib
import logging
import sys
from pathlib import Path

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.errors import ConfigError, DivergenceError, TrackingError, WindowIncompleteError
from thesis_repro.execution import prepare_cases, run_cases
from thesis_repro.frequency.steady_state import sweep
from thesis_repro.report.build import build_report
from thesis_repro.reproduction.diff import compute_diff, write_diff_reports
from thesis_repro.reproduction.run_plan import build_plan
from thesis_repro.reproduction.statistics import write_tables
from thesis_repro.storage.layout import netcdf_path
from thesis_repro.storage.netcdf import write_atomic
from thesis_repro.storage.tracking import workflow_store
from thesis_repro.studies.ablation import run_ablation_cases, write_ablation_diff
from thesis_repro.studies.beyond_thesis import agreement_dataset, campbell_dataset, modes_dataset, tuning_dataset
from thesis_repro.studies.elastomer_divergence import write_divergence_evidence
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


def results_dir(snakemake_config: dict) -> str:
    """The workflow's results directory: ``results_dir`` of Snakemake's ``config`` (the shipped
    config/config.yaml sets it; ``results`` when unset, as workflow/rules/common.smk says)."""
    return str(snakemake_config.get("results_dir", "results"))


def _configurations(snakemake_config: dict):
    config = load_workflow_config(snakemake_config)
    return config, load_report_settings(config)


def ablation_cases_job(snakemake_config: dict, switch: str, results_dir: str, paths: list[str],
                       log_path: str) -> None:
    """Simulate some cases of the ablation of ``switch`` (``{results}/ablation/{switch}/runs/…``)."""

    def work():
        config, settings = _configurations(snakemake_config)
        run_ablation_cases(config, settings, switch, results_dir, paths, store=workflow_store(config))

    guarded_job(log_path, work)


def ablation_diff_job(snakemake_config: dict, switch: str, results_dir: str, log_path: str) -> None:
    """Tabulate and diff the simulated ablation of ``switch`` (``{results}/ablation/{switch}/diff.json``)."""

    def work():
        config, settings = _configurations(snakemake_config)
        logger.info("wrote %s", write_ablation_diff(config, settings, switch, results_dir))

    guarded_job(log_path, work)


def divergence_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """The elastomer divergence evidence as JSON."""

    def work():
        config, settings = _configurations(snakemake_config)
        write_divergence_evidence(config, settings.divergence_speeds, output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def modes_job(snakemake_config: dict, modes_output: str, campbell_output: str, log_path: str) -> None:
    """The modal table and the Campbell diagram of every workflow design."""

    def work():
        config, settings = _configurations(snakemake_config)
        write_atomic(modes_dataset(config, config["designs"], settings.modes_rpm, settings.n_modes), modes_output)
        write_atomic(campbell_dataset(config, config["designs"], settings.campbell_rpm, settings.n_modes),
                     campbell_output)
        logger.info("wrote %s, %s", modes_output, campbell_output)

    guarded_job(log_path, work)


def agreement_job(snakemake_config: dict, results_dir: str, output: str, log_path: str) -> None:
    """RK4 against the exact steady state for every corrected workflow run."""

    def work():
        config, _ = _configurations(snakemake_config)
        write_atomic(agreement_dataset(config, results_dir, config["designs"]), output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def sweep_job(snakemake_config: dict, design: str, output: str, log_path: str) -> None:
    """The dense frequency-domain sweep of ``design``."""

    def work():
        config, settings = _configurations(snakemake_config)
        write_atomic(sweep(config, design, settings.sweep_rpm, max_order=settings.sweep_max_order), output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def tuning_job(snakemake_config: dict, design: str, output: str, log_path: str) -> None:
    """The tuned ``design`` for every speed range of the report configuration."""

    def work():
        config, settings = _configurations(snakemake_config)
        dataset = tuning_dataset(config, design, settings.tuning_designs[design], settings.tuning_ranges,
                                 settings.tuning_n_speeds, settings.tuning_max_evaluations)
        write_atomic(dataset, output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def report_job(snakemake_config: dict, results_dir: str, output: str, log_path: str) -> None:
    """``reports/index.html``."""

    def work():
        config = load_workflow_config(snakemake_config)
        build_report(config, Path(results_dir), Path(output))
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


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
        except (ConfigError, DivergenceError, ValueError, TrackingError, WindowIncompleteError) as error:
            logger.error("thesis-repro: %s: %s", type(error).__name__, error)
            raise SystemExit(1) from None


def run_job(snakemake_config: dict, design: str, fidelity: str, speeds, records, log_path) -> None:
    """One Snakemake job: validate every case first, then simulate them one by one.

    ``records`` are the run-record paths of the job's outputs (``{rpm}.json``; the NetCDF
    files go beside them). Progress goes to ``log_path``. A diverged case is recorded and
    the job goes on (:func:`run_cases`); other errors end it as :func:`guarded_job` says.
    """

    def work():
        config = load_workflow_config(snakemake_config)
        cases = prepare_cases(config, design, fidelity, speeds)
        run_cases(cases, [netcdf_path(r) for r in records], store=workflow_store(config), records=True)

    guarded_job(log_path, work)


def run_variant_job(snakemake_config: dict, paths: list[str], outputs: list[str], log_path: str) -> None:
    """One Snakemake job of variant cases: resolve the plan, then simulate ``paths`` one by one.

    ``paths`` are variant files of the plan (relative to the results directory) and
    ``outputs`` the run records to write (``{rpm}.json``, NetCDF files beside them), in the
    same order; errors as in :func:`thesis_repro.jobs.guarded_job`.
    """

    def work():
        plan = build_plan(load_workflow_config(snakemake_config))
        unknown = [p for p in paths if p not in plan.variants]
        if unknown:
            raise ConfigError(f"not variant files of {plan.source}: {', '.join(unknown)}")
        run_cases([plan.variants[p] for p in paths], [netcdf_path(r) for r in outputs], records=True)

    guarded_job(log_path, work)


def tables_job(snakemake_config: dict, results_dir: str, fidelity: str, files_by_design: dict, log_path: str) -> None:
    """The band-statistics tables of one fidelity (``{results}/tables/{fidelity}/``)."""
    guarded_job(log_path, lambda: write_tables(results_dir, fidelity, dict(files_by_design)))


def diff_job(snakemake_config: dict, results_dir: str, markdown: str, json_path: str, log_path: str) -> None:
    """The diff against the published tables: ``{results}/diff.md`` and ``diff.json``."""

    def work():
        diff = compute_diff(load_workflow_config(snakemake_config), results_dir)
        write_diff_reports(diff, markdown, json_path)
        logger.info("diff: exit code %s", diff.exit_code)

    guarded_job(log_path, work)
