"""The simulation jobs: the cases and lane batches the head planned for a rule."""

from __future__ import annotations

import logging
from pathlib import Path

from thesis_repro.errors import ConfigError, StatisticsError
from thesis_repro.execution import run_cases
from thesis_repro.jobs.guard import guarded_job
from thesis_repro.reproduction.band_tables import RECORD_KEY, dataset_statistics, record_statistics
from thesis_repro.storage.layout import record_path

logger = logging.getLogger(__name__)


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
        fidelities = sorted({case.fidelity for case in plan.cases.values()})
        speeds = sorted({float(case.rpm) for case in plan.cases.values()})
        logger.info("%s", f"{rule}: {len(files)} cases in {len(batches)} lane batches, {'/'.join(fidelities)} "
                          f"fidelity, {speeds[0]:g}-{speeds[-1]:g} rev/min")
        run_cases(list(plan.cases.values()), case_files, records=True, batches=batches, summarise=summarise)

    guarded_job(log_path, work)

