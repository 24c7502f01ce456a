"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import logging
import time
from pathlib import Path

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.errors import DivergenceError, WindowIncompleteError
from thesis_repro.solver.simulate import simulate
from thesis_repro.solver.window import check_window
from thesis_repro.storage.layout import record_path, rpm_label
from thesis_repro.storage.netcdf import result_dataset, write_atomic
from thesis_repro.storage.run_records import write_run_record
from thesis_repro.storage.tracking import check_analysis_settings, environment_store, track

logger = logging.getLogger(__name__)


def prepare_cases(config: dict, design: str, fidelity: str, speeds, overrides=None,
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


def run_cases(cases: list[dict], outputs: list[Path | str], store=None, records: bool = False,
              allow_incomplete: bool = False) -> list[Path]:
    """Simulate each case and write it atomically to the matching output path.

    Logs one progress line per case (logger ``thesis_repro.execution``, level INFO; a diverged
    case at WARNING): the CLI and the Snakemake jobs send it to the terminal or the job's log.
    Each case is recorded in the tracking ``store`` (:class:`thesis_repro.storage.tracking.Store`;
    default: the one named by ``$THESIS_REPRO_TRACKING_DB``, none when it is unset) with its
    status, timings, output hash and band statistics.

    Without ``records`` a diverged case raises
    :class:`~thesis_repro.errors.DivergenceError` and writes nothing. With ``records``
    (the workflow) every case also gets its run record ``{rpm}.json``
    (:func:`thesis_repro.storage.run_records.write_run_record`); a diverged case gets only the record, with
    the error, and the remaining cases still run. Returns the NetCDF files written.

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
    written = []
    for index, (case, output) in enumerate(zip(cases, outputs, strict=True), start=1):
        label = f"[{index}/{len(cases)}] {case['design']} {rpm_label(case['rpm'])} rev/min ({case['fidelity']})"
        logger.info("%s: simulating ...", label)
        start = time.perf_counter()
        try:
            with track(store if store is not None else environment_store(), case, output) as run:
                result = simulate(case)
                if result.status != "ok" and not allow_incomplete:
                    raise WindowIncompleteError(
                        f"{label}: the run ended with {len(result.step)} of {case['solver']['n_samples']} samples "
                        f"of its output window ({result.status}); nothing written")
                dataset = result_dataset(result, case, allow_incomplete=allow_incomplete)
                run.measured(result, dataset)
                write_atomic(dataset, output)
                run.written(output)
        except DivergenceError as error:
            if not records:
                raise
            write_run_record(record_path(output), case, "diverged", error=str(error), step=error.step,
                             time_s=error.time_s, t_skip=case["solver"]["t_skip"])
            logger.warning("%s: DIVERGED: %s; no NetCDF written", label, error)
            continue
        if records:
            write_run_record(record_path(output), case, result.status, netcdf=Path(output).name,
                             n_steps=result.n_steps, us_per_step=result.us_per_step, t_skip=case["solver"]["t_skip"])
        logger.info("%s: %d steps, %.3f us/step, %.1f s -> %s%s", label, result.n_steps, result.us_per_step,
                    time.perf_counter() - start, output,
                    "" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]")
        written.append(Path(output))
    return written






