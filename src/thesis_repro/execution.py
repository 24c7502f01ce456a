"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from pathlib import Path

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.errors import DivergenceError
from thesis_repro.solver.inputs import window_steps
from thesis_repro.solver.simulate import SimulationResult, simulate
from thesis_repro.storage.layout import record_path, rpm_label
from thesis_repro.storage.netcdf import diverged_dataset, result_dataset, write_atomic
from thesis_repro.storage.run_records import write_run_record
from thesis_repro.storage.tracking import check_analysis_settings, track


def prepare_cases(config: dict, design: str, fidelity: str, speeds, overrides=None) -> list[dict]:
    """Effective, validated case configurations for ``speeds`` (all before any simulation)."""
    cases = []
    for rpm in speeds:
        case = apply_overrides(case_config(config, design, rpm, fidelity), overrides)
        window_steps(case)  # raises ValueError when the window cannot fit
        check_analysis_settings(case, config)  # FFT length a power of two, band below Nyquist
        cases.append(case)
    return cases


def solve_cases(cases: list[dict]) -> Iterator[SimulationResult | DivergenceError]:
    """The solver's outcome for each of ``cases``, in order: a
    :class:`~thesis_repro.solver.simulate.SimulationResult`, or the
    :class:`~thesis_repro.errors.DivergenceError` of a case that diverged (a result, not a failure).

    This is the one place where the cases of a job meet the solver: today it integrates them
    one by one (:func:`thesis_repro.solver.simulate.simulate`, lazily, so that each case's
    tracking times its own integration); the lane-batched solver, which integrates the cases of
    one fidelity and speed together, takes its place with one call for all of them.
    """
    for case in cases:
        try:
            yield simulate(case)
        except DivergenceError as error:
            yield error


def run_cases(cases: list[dict], outputs: list[Path | str], log=None, store=None, records: bool = False) -> list[Path]:
    """Simulate ``cases`` (all cases of one job, handed to :func:`solve_cases` at once) and write
    each atomically to the matching output path.

    Prints one progress line per case to ``log`` (default: the current ``sys.stderr``).
    With a tracking ``store`` (:class:`thesis_repro.storage.tracking.Store`, e.g. the one
    ``$THESIS_REPRO_TRACKING_DB`` names for a local run) each case is recorded in it as it runs,
    with its status, timings, output hash and band statistics.

    Without ``records`` a diverged case raises
    :class:`~thesis_repro.errors.DivergenceError` and writes nothing. With ``records``
    (the workflow) every case also gets its run record ``{rpm}.json``
    (:func:`thesis_repro.storage.run_records.write_run_record`) carrying its tracked run
    (``tracking``, loaded into the store by the head node:
    :mod:`thesis_repro.storage.tracking.records`); a diverged case gets a status-only case
    file (:func:`thesis_repro.storage.netcdf.diverged_dataset`) and its record, with the error,
    and the remaining cases still run. Returns the case files written.
    """
    if len(cases) != len(outputs):
        raise ValueError(f"{len(cases)} cases but {len(outputs)} output paths")
    log = sys.stderr if log is None else log
    outcomes = solve_cases(cases)
    written = []
    for index, (case, output) in enumerate(zip(cases, outputs), start=1):
        label = f"[{index}/{len(cases)}] {case['design']} {rpm_label(case['rpm'])} rev/min ({case['fidelity']})"
        print(f"{label}: simulating ...", file=log, flush=True)
        start = time.perf_counter()
        try:
            with track(store, case, output) as run:
                result = next(outcomes)
                if isinstance(result, DivergenceError):
                    raise result
                dataset = result_dataset(result, case)
                run.measured(result, dataset)
                write_atomic(dataset, output)
                run.written(output)
        except DivergenceError as error:
            if not records:
                raise
            write_atomic(diverged_dataset(case, error), output)
            write_run_record(record_path(output), case, "diverged", netcdf=Path(output).name, error=str(error),
                             step=error.step, time_s=error.time_s, t_skip=case["solver"]["t_skip"],
                             tracking=run.record())
            print(f"{label}: DIVERGED: {error}; status-only case file written", file=log, flush=True)
            written.append(Path(output))
            continue
        if records:
            write_run_record(record_path(output), case, result.status, netcdf=Path(output).name,
                             n_steps=result.n_steps, us_per_step=result.us_per_step, t_skip=case["solver"]["t_skip"],
                             tracking=run.record())
        print(f"{label}: {result.n_steps} steps, {result.us_per_step:.3f} us/step, "
              f"{time.perf_counter() - start:.1f} s -> {output}"
              + ("" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]"),
              file=log, flush=True)
        written.append(Path(output))
    return written
