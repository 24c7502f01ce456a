"""The robustness study's jobs: evaluation, RK4 check and outcomes."""

from __future__ import annotations

import logging

from thesis_repro.config.loader import load_workflow_config
from thesis_repro.config.robustness import robustness_study
from thesis_repro.errors import ConfigError
from thesis_repro.jobs.guard import guarded_job
from thesis_repro.storage.netcdf import write_atomic
from thesis_repro.studies.robustness import evaluation as robustness_evaluation
from thesis_repro.studies.robustness import outcomes as robustness_outcomes
from thesis_repro.studies.robustness import rk4_check as robustness_rk4
from thesis_repro.studies.robustness.sampling import factors as robustness_factors
from thesis_repro.studies.robustness.sampling import unit_sample

logger = logging.getLogger(__name__)


def robustness_configuration(snakemake_config: dict):
    """The loaded configuration and its robustness study (ConfigError if it has none)."""
    config = load_workflow_config(snakemake_config)
    study = robustness_study(config)
    if study is None:
        raise ConfigError("robustness: the configuration has no robustness study")
    return config, study


def robustness_evaluation_job(snakemake_config: dict, job: int, output: str, log_path: str) -> None:
    """Evaluation job ``job`` of the robustness study: its samples by the steady state (``output``)."""

    def work():
        config, study = robustness_configuration(snakemake_config)
        write_atomic(robustness_evaluation.evaluate_job(config, study, job), output)
        logger.info("%s", f"wrote {output}")

    guarded_job(log_path, work)


def robustness_rk4_job(snakemake_config: dict, output: str, log_path: str) -> None:
    """The robustness study's RK4 check: its declared share of samples integrated (``output``)."""

    def work():
        config, study = robustness_configuration(snakemake_config)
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
        config, study = robustness_configuration(snakemake_config)
        found = robustness_outcomes.outcomes_from_files(study, evaluations, rk4,
                                                        robustness_evaluation.nominal_values(config, study))
        robustness_outcomes.write_outcomes(found, table, outcomes)
        logger.info("%s", f"wrote {table} and {outcomes}")

    guarded_job(log_path, work)

