"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .config import ConfigError, apply_overrides, case_config, load_config, load_workflow_config
from .io import netcdf_path, record_path, result_dataset, write_atomic, write_run_record
from .simulate import DivergenceError, simulate, window_steps
from .tracking import TrackingError, check_analysis_settings, environment_store, track, workflow_store


def rpm_label(rpm: float) -> str:
    """File-name label of a speed: ``1500`` for 1500.0, ``1500.5`` otherwise."""
    return str(int(rpm)) if float(rpm).is_integer() else repr(float(rpm))


def prepare_cases(config: dict, design: str, fidelity: str, speeds, overrides=None) -> list[dict]:
    """Effective, validated case configurations for ``speeds`` (all before any simulation)."""
    cases = []
    for rpm in speeds:
        case = apply_overrides(case_config(config, design, rpm, fidelity), overrides)
        window_steps(case)  # raises ValueError when the window cannot fit
        check_analysis_settings(case, config)  # FFT length a power of two, band below Nyquist
        cases.append(case)
    return cases


def run_cases(cases: list[dict], outputs: list[Path | str], log=None, store=None, records: bool = False) -> list[Path]:
    """Simulate each case and write it atomically to the matching output path.

    Prints one progress line per case to ``log`` (default: the current ``sys.stderr``).
    Each case is recorded in the tracking ``store`` (:class:`thesis_repro.tracking.Store`;
    default: the one named by ``$THESIS_REPRO_TRACKING_DB``, none when it is unset) with its
    status, timings, output hash and band statistics.

    Without ``records`` a diverged case raises
    :class:`~thesis_repro.simulate.DivergenceError` and writes nothing. With ``records``
    (the workflow) every case also gets its run record ``{rpm}.json``
    (:func:`thesis_repro.io.write_run_record`); a diverged case gets only the record, with
    the error, and the remaining cases still run. Returns the NetCDF files written.
    """
    if len(cases) != len(outputs):
        raise ValueError(f"{len(cases)} cases but {len(outputs)} output paths")
    log = sys.stderr if log is None else log
    written = []
    for index, (case, output) in enumerate(zip(cases, outputs), start=1):
        label = f"[{index}/{len(cases)}] {case['design']} {rpm_label(case['rpm'])} rev/min ({case['fidelity']})"
        print(f"{label}: simulating ...", file=log, flush=True)
        start = time.perf_counter()
        try:
            with track(store if store is not None else environment_store(), case, output) as run:
                result = simulate(case)
                dataset = result_dataset(result, case)
                run.measured(result, dataset)
                write_atomic(dataset, output)
                run.written(output)
        except DivergenceError as error:
            if not records:
                raise
            write_run_record(record_path(output), case, "diverged", error=str(error), step=error.step,
                             time_s=error.time_s, t_skip=case["solver"]["t_skip"])
            print(f"{label}: DIVERGED: {error}; no NetCDF written", file=log, flush=True)
            continue
        if records:
            write_run_record(record_path(output), case, result.status, netcdf=Path(output).name,
                             n_steps=result.n_steps, us_per_step=result.us_per_step, t_skip=case["solver"]["t_skip"])
        print(f"{label}: {result.n_steps} steps, {result.us_per_step:.3f} us/step, "
              f"{time.perf_counter() - start:.1f} s -> {output}"
              + ("" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]"),
              file=log, flush=True)
        written.append(Path(output))
    return written


def guarded_job(log_path: str, work) -> None:
    """Run ``work(log)`` for a Snakemake job with its log file open.

    A configuration error, a bad value or a tracking-store problem ends the process with
    exit status 1 and a one-line message in the log and on stderr instead of a traceback.
    """
    with open(log_path, "w") as log:
        try:
            work(log)
        except (ConfigError, DivergenceError, ValueError, TrackingError) as error:
            message = f"thesis-repro: {type(error).__name__}: {error}"
            print(message, file=log)
            print(message, file=sys.stderr)
            raise SystemExit(1) from None


def run_job(snakemake_config: dict, design: str, fidelity: str, speeds, records, log_path) -> None:
    """One Snakemake job: validate every case first, then simulate them one by one.

    ``records`` are the run-record paths of the job's outputs (``{rpm}.json``; the NetCDF
    files go beside them). Progress goes to ``log_path``. A diverged case is recorded and
    the job goes on (:func:`run_cases`); other errors end it as :func:`guarded_job` says.
    """

    def work(log):
        config = load_workflow_config(snakemake_config)
        cases = prepare_cases(config, design, fidelity, speeds)
        run_cases(cases, [netcdf_path(r) for r in records], log=log, store=workflow_store(config), records=True)

    guarded_job(log_path, work)


__all__ = ["DivergenceError", "guarded_job", "load_config", "prepare_cases", "rpm_label", "run_cases", "run_job"]
