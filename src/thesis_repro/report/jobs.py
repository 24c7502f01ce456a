"""The Snakemake jobs of ``workflow/rules/report.smk``: each loads the workflow and report
configurations and writes its outputs; errors end the job with a one-line message
(:func:`thesis_repro.runner.guarded_job`). The scripts in ``workflow/scripts/`` only call these.
"""

from __future__ import annotations

from pathlib import Path

from ..config import load_workflow_config
from ..io import write_atomic
from ..runner import guarded_job
from .settings import load_report_settings


def _configurations(snakemake_config: dict):
    config = load_workflow_config(snakemake_config)
    return config, load_report_settings(config)


def ablation_job(snakemake_config: dict, switch: str, results_dir: str, log_path: str) -> None:
    """Simulate, tabulate and diff the ablation of ``switch`` (``{results}/ablation/{switch}/``)."""
    from ..tracking import workflow_store
    from .ablation import run_ablation

    def work(log):
        config, settings = _configurations(snakemake_config)
        run_ablation(config, settings, switch, results_dir, log=log, store=workflow_store(config))

    guarded_job(log_path, work)


def divergence_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """The elastomer divergence evidence as JSON."""
    from .divergence import write_divergence_evidence

    def work(log):
        config, settings = _configurations(snakemake_config)
        write_divergence_evidence(config, settings.divergence_speeds, output)
        print(f"wrote {output}", file=log)

    guarded_job(log_path, work)


def modes_job(snakemake_config: dict, modes_output: str, campbell_output: str, log_path: str) -> None:
    """The modal table and the Campbell diagram of every workflow design."""
    from .beyond_data import campbell_dataset, modes_dataset

    def work(log):
        config, settings = _configurations(snakemake_config)
        write_atomic(modes_dataset(config, config["designs"], settings.modes_rpm, settings.n_modes), modes_output)
        write_atomic(campbell_dataset(config, config["designs"], settings.campbell_rpm, settings.n_modes),
                     campbell_output)
        print(f"wrote {modes_output}, {campbell_output}", file=log)

    guarded_job(log_path, work)


def agreement_job(snakemake_config: dict, results_dir: str, output: str, log_path: str) -> None:
    """RK4 against the exact steady state for every corrected workflow run."""
    from .beyond_data import agreement_dataset

    def work(log):
        config, _ = _configurations(snakemake_config)
        write_atomic(agreement_dataset(config, results_dir, config["designs"]), output)
        print(f"wrote {output}", file=log)

    guarded_job(log_path, work)


def sweep_job(snakemake_config: dict, design: str, output: str, log_path: str) -> None:
    """The dense frequency-domain sweep of ``design``."""
    from ..steady_state import sweep

    def work(log):
        config, settings = _configurations(snakemake_config)
        write_atomic(sweep(config, design, settings.sweep_rpm, max_order=settings.sweep_max_order), output)
        print(f"wrote {output}", file=log)

    guarded_job(log_path, work)


def tuning_job(snakemake_config: dict, design: str, output: str, log_path: str) -> None:
    """The tuned ``design`` for every speed range of the report configuration."""
    from .beyond_data import tuning_dataset

    def work(log):
        config, settings = _configurations(snakemake_config)
        dataset = tuning_dataset(config, design, settings.tuning_designs[design], settings.tuning_ranges,
                                 settings.tuning_n_speeds, settings.tuning_max_evaluations)
        write_atomic(dataset, output)
        print(f"wrote {output}", file=log)

    guarded_job(log_path, work)


def report_job(snakemake_config: dict, results_dir: str, output: str, log_path: str) -> None:
    """``reports/index.html``."""
    from .build import build_report

    def work(log):
        config = load_workflow_config(snakemake_config)
        build_report(config, Path(results_dir), Path(output))
        print(f"wrote {output}", file=log)

    guarded_job(log_path, work)
