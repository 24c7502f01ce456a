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
from thesis_repro.config.robustness import robustness_study
from thesis_repro.errors import ConfigError, DivergenceError, ProvenanceError, TrackingError, WindowIncompleteError
from thesis_repro.execution import run_cases
from thesis_repro.provenance.run_crate import build_run_crate
from thesis_repro.report.build import build_report
from thesis_repro.report.robustness_page import build_robustness_page
from thesis_repro.report.study_page import build_study_page
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.files import write_diff_reports
from thesis_repro.storage.layout import (
    AGREEMENT_FILE,
    DIFF_JSON,
    DIFF_MARKDOWN,
    ablation_diff_file,
    design_table_paths,
    netcdf_path,
    record_path,
    results_root,
)
from thesis_repro.storage.netcdf import write_atomic
from thesis_repro.studies.ablation import write_ablation_diff
from thesis_repro.studies.beyond_thesis import (
    agreement_dataset,
    campbell_dataset,
    modes_dataset,
    sweep_dataset,
    tuning_dataset,
)
from thesis_repro.studies.elastomer_divergence import write_divergence_evidence
from thesis_repro.studies.forensics.cases import run_forensic_cases
from thesis_repro.studies.forensics.loading import load_spaces
from thesis_repro.studies.forensics.ranking import write_forensics
from thesis_repro.studies.forensics.space import RESULTS_FOLDER as FORENSICS_RESULTS_FOLDER
from thesis_repro.studies.forensics.space import forensics_directory
from thesis_repro.studies.robustness import evaluation as robustness_evaluation
from thesis_repro.studies.robustness import outcomes as robustness_outcomes
from thesis_repro.studies.robustness import rk4_check as robustness_rk4
from thesis_repro.studies.robustness.sampling import factors as robustness_factors
from thesis_repro.studies.robustness.sampling import unit_sample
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


def ablation_diff_job(snakemake_config: dict, switch: str, output: str, log_path: str) -> None:
    """Tabulate and diff the simulated ablation of ``switch``; ``output`` is its
    ``{results}/ablation/{switch}/diff.json`` (the results directory is found from it)."""

    def work():
        config, settings = _configurations(snakemake_config)
        results_dir = results_root(output, ablation_diff_file(switch))
        logger.info("%s", f"wrote {write_ablation_diff(config, settings, switch, results_dir)}")

    guarded_job(log_path, work)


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
        modes = modes_dataset(config, config["designs"], settings.modes_rpm, settings.n_modes)
        write_atomic(modes, modes_output)
        write_atomic(campbell_dataset(config, config["designs"], settings.campbell_rpm, settings.n_modes),
                     campbell_output)
        if modes.attrs.get("skipped"):
            logger.info("%s", modes.attrs["skipped"])
        logger.info("%s", f"wrote {modes_output}, {campbell_output}")

    guarded_job(log_path, work)


def agreement_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """RK4 against the exact steady state for every corrected workflow run; ``output`` is
    ``{results}/beyond/agreement.nc`` (the results directory is found from it)."""

    def work():
        config, _ = _configurations(snakemake_config)
        results_dir = results_root(output, AGREEMENT_FILE)
        write_atomic(agreement_dataset(config, results_dir, config["designs"]), output)
        logger.info("wrote %s", output)

    guarded_job(log_path, work)


def sweep_job(snakemake_config: dict, designs, outputs, log_path: str) -> None:
    """The dense frequency-domain sweep of each of ``designs`` to the matching path of
    ``outputs``, in one process (its start-up and the chirp transforms of the common speed
    grid shared by all designs)."""

    def work():
        config, settings = _configurations(snakemake_config)
        for design, output in zip(designs, outputs, strict=True):
            dataset = sweep_dataset(config, design, settings.sweep_rpm, settings.sweep_max_order)
            write_atomic(dataset, output)
            logger.info("%s", dataset.attrs.get("skipped") or f"wrote {output}")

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
        build_study_page(config, results, Path(page), table, best)
        logger.info("%s", f"wrote {page}, {table} and {best}")

    guarded_job(log_path, work)


def _robustness(snakemake_config: dict):
    """The loaded configuration and its robustness study (ConfigError if it has none)."""
    config = load_workflow_config(snakemake_config)
    study = robustness_study(config)
    if study is None:
        raise ConfigError("robustness: the configuration has no robustness study")
    return config, study


def robustness_evaluation_job(snakemake_config: dict, job: int, output: str, log_path: str) -> None:
    """Evaluation job ``job`` of the robustness study: its samples by the steady state (``output``)."""

    def work():
        config, study = _robustness(snakemake_config)
        write_atomic(robustness_evaluation.evaluate_job(config, study, job), output)
        logger.info("%s", f"wrote {output}")

    guarded_job(log_path, work)


def robustness_rk4_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """The robustness study's RK4 check: its declared share of samples integrated (``output``)."""

    def work():
        config, study = _robustness(snakemake_config)
        cases = robustness_rk4.checked_cases(study)
        logger.info("%s", f"RK4 check: {len(cases)} cases of {study.n_samples} samples")
        write_atomic(robustness_rk4.rk4_dataset(config, study, robustness_factors(study, unit_sample(study)), cases),
                     output)
        logger.info("%s", f"wrote {output}")

    guarded_job(log_path, work)


def robustness_outcomes_job(snakemake_config: dict, evaluations: list[str], rk4: str, table: str, outcomes: str,
                            log_path: str) -> None:
    """The robustness study's outcomes (``table`` CSV, ``outcomes`` JSON), or its refusal when
    RK4 and the steady state disagree (nothing written)."""

    def work():
        config, study = _robustness(snakemake_config)
        found = robustness_outcomes.outcomes_from_files(study, evaluations, rk4,
                                                        robustness_evaluation.nominal_values(config, study))
        robustness_outcomes.write_outcomes(found, table, outcomes)
        logger.info("%s", f"wrote {table} and {outcomes}")

    guarded_job(log_path, work)


def robustness_page_job(snakemake_config: dict, outcomes: str, page: str, log_path: str) -> None:
    """The robustness study's page (``page``) from its outcomes."""

    def work():
        config, _ = _robustness(snakemake_config)
        build_robustness_page(config, outcomes, page)
        logger.info("%s", f"wrote {page}")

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
        except (ConfigError, DivergenceError, ValueError, TrackingError, WindowIncompleteError,
                ProvenanceError) as error:
            logger.error("thesis-repro: %s: %s", type(error).__name__, error)
            raise SystemExit(1) from None


def simulate_batch_job(rule: str, plan, outputs: list[str], log_path: str) -> None:
    """One simulation job of the workflow: the cases and kernel batches the head planned for
    its rule (``plan``, a :class:`thesis_repro.scheduling.JobPlan` from the rule's params),
    handed to :func:`thesis_repro.execution.run_cases` at once.

    ``outputs`` are the rule's outputs as the job sees them (local or storage paths): the case
    files ``{rpm}.nc`` in the plan's order, then their run records ``{rpm}.json``. Every case is
    validated before any is simulated; a diverged case is a result (a status-only case file and
    its record) and the job goes on; other errors end it as :func:`guarded_job` says.
    """

    def work():
        from thesis_repro.errors import StatisticsError
        from thesis_repro.reproduction.band_tables import RECORD_KEY, dataset_statistics, record_statistics

        files = list(plan.cases)

        def summarise(index, dataset):  # the band statistics the tables job takes from the run record
            try:
                return {RECORD_KEY: record_statistics(dataset_statistics(dataset, files[index]))}
            except StatisticsError:  # the tables job reads the case file and reports it
                return {}

        case_files = [Path(output) for output in outputs if output.endswith(".nc")]
        records = [output for output in outputs if output.endswith(".json")]
        expected = [str(record_path(file)) for file in case_files]
        if len(case_files) != len(files) or records != expected or not all(
                file.as_posix().endswith(name) for file, name in zip(case_files, files, strict=False)):
            raise ConfigError(f"rule {rule}: outputs do not match its cases ({', '.join(files)})")
        index = {name: k for k, name in enumerate(files)}
        batches = [(item.spec, [index[name] for name in item.files]) for item in plan.batches]
        fidelities = sorted({case["fidelity"] for case in plan.cases.values()})
        speeds = sorted({float(case["rpm"]) for case in plan.cases.values()})
        logger.info("%s", f"{rule}: {len(files)} cases in {len(batches)} lane batches, {'/'.join(fidelities)} "
                          f"fidelity, {speeds[0]:g}-{speeds[-1]:g} rev/min")
        run_cases(list(plan.cases.values()), case_files, records=True, batches=batches, summarise=summarise)

    guarded_job(log_path, work)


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


def crate_job(snakemake_config: dict, output: str, skip: list[str], repository: str, log_path: str) -> None:
    """The run crate of the results directory that holds ``output`` (its
    ``{results}/ro-crate-metadata.json``), written in place; ``skip``: the job's own log and
    benchmark (relative to the results directory), which are not finished while it runs;
    ``repository``: the checkout whose Snakefile runs (``workflow.basedir``)."""

    def work():
        summary = build_run_crate(Path(output).parent, skip=tuple(skip), repository=repository)
        logger.info("%s", f"wrote {output}: {summary.jobs} jobs, {summary.files} files "
                          f"({summary.recorded_hashes} hashes from their run records)")

    guarded_job(log_path, work)
