"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import NamedTuple

from thesis_repro.config.case import Case, apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.errors import DivergenceError, WindowIncompleteError
from thesis_repro.solver.batch import COMPILE_SECONDS
from thesis_repro.solver.simulate import divergence_error, simulate_many
from thesis_repro.solver.window import check_window
from thesis_repro.storage.layout import record_path, rpm_label
from thesis_repro.storage.netcdf import diverged_dataset, result_dataset, write_atomic
from thesis_repro.storage.run_records import write_run_record
from thesis_repro.storage.tracking import check_analysis_settings, track

logger = logging.getLogger(__name__)


def prepare_cases(config: Config, design: str, fidelity: str, speeds, overrides=None,
                  allow_incomplete: bool = False) -> list[dict]:
    """Effective, validated case configurations for ``speeds`` [rev/min] (all before any simulation).

    A speed at which the output window cannot fill before the run ends raises
    :class:`~thesis_repro.errors.ConfigError` naming the admissible speeds
    (:func:`thesis_repro.solver.window.check_window`), unless ``allow_incomplete``.
    """
    cases = []
    for rpm in speeds:
        case = apply_overrides(case_config(config, design, rpm, fidelity), overrides)
        check_analysis_settings(case, config)  # FFT length a power of two, band below Nyquist
        if not allow_incomplete:
            check_window(case)
        cases.append(case)
    return cases


def run_cases(cases: list[Case], outputs: list[Path | str], store=None, records: bool = False,
              allow_incomplete: bool = False, batches=None, summarise=None) -> list[Path]:
    """Simulate the cases of one job together (:func:`thesis_repro.solver.simulate.simulate_many`:
    lane batches, one trajectory for cases that differ only in their window) and write each one
    atomically to the matching output path.

    Logs progress (logger ``thesis_repro.execution``, level INFO; a diverged case at WARNING):
    the integration of the job's batches (its compile time apart), then one line per case; the
    CLI and the Snakemake jobs send it to the terminal or the job's log. With a tracking
    ``store`` (:class:`thesis_repro.storage.tracking.Store`, e.g. the one
    ``$THESIS_REPRO_TRACKING_DB`` names for a local run) each case is recorded in it, with its
    status, timings, output hash and band statistics.

    ``batches``: the lane batches planned by the workflow's head, ``(spec, case indices)`` each
    (:func:`thesis_repro.solver.simulate.simulate_many`); default: planned here. ``summarise``
    (with ``records``): ``summarise(index, dataset)`` of each case file's dataset as it is
    written, a dict added to the case's run record (the workflow's band statistics, so that
    its tables need not read the case files again).

    Without ``records`` a diverged case raises :class:`~thesis_repro.errors.DivergenceError`
    and writes nothing. With ``records`` (the workflow) every case also gets its run record
    ``{rpm}.json`` (:func:`thesis_repro.storage.run_records.write_run_record`) carrying its
    tracked run (``tracking``, loaded into the store by the head node:
    :mod:`thesis_repro.storage.tracking.records`); a diverged case gets a status-only case file
    (:func:`thesis_repro.storage.netcdf.diverged_dataset`) and its record, with the error, and
    the remaining cases still run. Returns the case files written.

    A case whose output window cannot fill is rejected before any case runs
    (:func:`~thesis_repro.solver.window.check_window`), and a run that still ends with an
    incomplete window raises :class:`~thesis_repro.errors.WindowIncompleteError` and writes
    nothing; with ``allow_incomplete`` both are written, marked ``window_incomplete_allowed = 1``.
    """
    if len(cases) != len(outputs):
        raise ValueError(f"{len(cases)} cases but {len(outputs)} output paths")
    if not allow_incomplete:
        for case in cases:
            check_window(case)
    start = time.perf_counter()
    logger.info("simulating %d case(s) together (lane batches) ...", len(cases))
    compiled = len(COMPILE_SECONDS)
    results = simulate_many(cases, batches=batches)  # one integration per trajectory, lanes batched
    compile_s = sum(COMPILE_SECONDS[compiled:])
    integrating = time.perf_counter() - start - compile_s
    lane_steps: dict[str, int] = {}  # RK4 steps of each trajectory (its longest window)
    for case, result in zip(cases, results, strict=True):
        key = case.trajectory_key
        lane_steps[key] = max(lane_steps.get(key, 0), result.n_steps)
    case_steps = sum(lane_steps.values())
    logger.info("integrated %d case(s), %d trajectories, %d case-steps (%.3f us per case-step) in %.1f s "
                "(+ %.1f s compiling or loading the kernels)", len(cases), len(lane_steps), case_steps,
                integrating / max(case_steps, 1) * 1e6, integrating, compile_s)
    written = []
    noted: set[tuple[str, str, str]] = set()  # each design change is said once per call
    for index, (case, output, result) in enumerate(zip(cases, outputs, results, strict=True), start=1):
        label = f"[{index}/{len(cases)}] {case.design} {rpm_label(case.rpm)} rev/min ({case.fidelity})"
        try:
            with track(store, case, output) as run:
                if result.status == "diverged":
                    raise divergence_error(case, result)
                if result.status != "ok" and not allow_incomplete:
                    raise WindowIncompleteError(
                        f"{label}: the run ended with {len(result.step)} of {case.solver['n_samples']} samples "
                        f"of its output window ({result.status}); nothing written")
                dataset = result_dataset(result, case, allow_incomplete=allow_incomplete)
                summary = summarise(index - 1, dataset) if records and summarise else {}
                run.measured(result, dataset)
                write_atomic(dataset, output)
                run.written(output)
        except DivergenceError as error:
            if not records:
                raise
            dataset = diverged_dataset(case, error)
            write_atomic(dataset, output)
            summary = summarise(index - 1, dataset) if summarise else {}
            write_run_record(record_path(output), case, "diverged", netcdf=Path(output).name, error=str(error),
                             step=error.step, time_s=error.time_s, t_skip=case.solver["t_skip"],
                             tracking=run.record(), **summary)
            logger.warning("%s: DIVERGED: %s; status-only case file written", label, error)
            written.append(Path(output))
            continue
        for note in result.notes:
            if (case.design, case.fidelity, note) not in noted:
                noted.add((case.design, case.fidelity, note))
                logger.warning("note: design %s (%s fidelity) does not run as designed: %s", case.design,
                               case.fidelity, note)
        if records:
            write_run_record(record_path(output), case, result.status, netcdf=Path(output).name,
                             n_steps=result.n_steps, us_per_step=result.us_per_step, t_skip=case.solver["t_skip"],
                             tracking=run.record(), **summary)
        logger.info("%s: %d steps, kernel %.1f s (%.3f us/step) -> %s%s", label, result.n_steps, result.wall_time_s,
                    result.us_per_step, output,
                    "" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]")
        written.append(Path(output))
    return written


#: Run statuses of a case whose trajectory was integrated (its kernel ran to the end or diverged).
INTEGRATED_STATUSES = ("ok", "diverged", "window_incomplete")


class IntegrationCount(NamedTuple):
    """How often the trajectories of recorded runs were integrated.

    ``runs``: the runs whose trajectory was integrated (:data:`INTEGRATED_STATUSES`);
    ``trajectories``: their distinct trajectories (cases that differ only in their output window
    share one: :attr:`~thesis_repro.config.case.Case.trajectory_key`); ``integrations``: distinct
    (trajectory, job) pairs — a job integrates each of its trajectories once
    (:func:`thesis_repro.solver.batch.plan`), so a trajectory run by two jobs was integrated
    twice; ``repeated``: one line per such trajectory (its runs' output paths).
    """

    runs: int
    trajectories: int
    integrations: int
    repeated: tuple[str, ...]


def count_integrations(runs: list[dict]) -> IntegrationCount:
    """The :class:`IntegrationCount` of tracked ``runs`` (rows of
    :meth:`thesis_repro.storage.tracking.Store.runs`, with ``parameters`` the case configuration).
    A job is identified by its invocation, host name, process id and Slurm job id."""
    jobs_of: dict[str, set] = {}
    paths_of: dict[str, list[str]] = {}
    integrated = [run for run in runs if run["status"] in INTEGRATED_STATUSES]
    for run in integrated:
        key = Case.from_dict(run["parameters"]).trajectory_key
        jobs_of.setdefault(key, set()).add((run["invocation_id"], run["hostname"], run["pid"], run["slurm_job_id"]))
        paths_of.setdefault(key, []).append(str(run["output_path"]))
    repeated = tuple(f"{len(jobs_of[key])} jobs: {', '.join(sorted(paths_of[key]))}"
                     for key in jobs_of if len(jobs_of[key]) > 1)
    return IntegrationCount(len(integrated), len(jobs_of), sum(map(len, jobs_of.values())), repeated)
