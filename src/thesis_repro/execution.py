"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.errors import DivergenceError
from thesis_repro.solver.inputs import window_steps
from thesis_repro.solver.simulate import simulate
from thesis_repro.storage.layout import record_path, rpm_label
from thesis_repro.storage.netcdf import result_dataset, write_atomic
from thesis_repro.storage.run_records import write_run_record
from thesis_repro.storage.tracking import check_analysis_settings, environment_store, track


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
    Each case is recorded in the tracking ``store`` (:class:`thesis_repro.storage.tracking.Store`;
    default: the one named by ``$THESIS_REPRO_TRACKING_DB``, none when it is unset) with its
    status, timings, output hash and band statistics.

    Without ``records`` a diverged case raises
    :class:`~thesis_repro.errors.DivergenceError` and writes nothing. With ``records``
    (the workflow) every case also gets its run record ``{rpm}.json``
    (:func:`thesis_repro.storage.run_records.write_run_record`); a diverged case gets only the record, with
    the error, and the remaining cases still run. Returns the NetCDF files written.
    """
    if len(cases) != len(outputs):
        raise ValueError(f"{len(cases)} cases but {len(outputs)} output paths")
    log = sys.stderr if log is None else log
    written = []
    noted: set[tuple[str, str, str]] = set()  # each design change is said once per call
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
        for note in result.notes:
            if (case["design"], case["fidelity"], note) not in noted:
                noted.add((case["design"], case["fidelity"], note))
                print(f"note: design {case['design']} ({case['fidelity']} fidelity) does not run as designed: "
                      f"{note}", file=log, flush=True)
        if records:
            write_run_record(record_path(output), case, result.status, netcdf=Path(output).name,
                             n_steps=result.n_steps, us_per_step=result.us_per_step, t_skip=case["solver"]["t_skip"])
        print(f"{label}: {result.n_steps} steps, kernel {result.wall_time_s:.1f} s ({result.us_per_step:.3f} us/step), "
              f"compile or cache load {result.compile_time_s:.1f} s, total {time.perf_counter() - start:.1f} s "
              f"-> {output}"
              + ("" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]"),
              file=log, flush=True)
        written.append(Path(output))
    return written






