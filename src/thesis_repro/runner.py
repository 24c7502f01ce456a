"""Run cases and write their NetCDF files (used by the CLI and the Snakemake rules)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .config import ConfigError, apply_overrides, case_config, load_config, load_workflow_config
from .io import result_dataset, write_atomic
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


def run_cases(cases: list[dict], outputs: list[Path | str], log=None, store=None) -> list[Path]:
    """Simulate each case and write it atomically to the matching output path.

    Prints one progress line per case to ``log`` (default: the current ``sys.stderr``). A
    diverged case raises :class:`~thesis_repro.simulate.DivergenceError` and writes nothing
    for that case. Each case is recorded in the tracking ``store``
    (:class:`thesis_repro.tracking.Store`; default: the one named by
    ``$THESIS_REPRO_TRACKING_DB``, none when it is unset) with its status, timings, output
    hash and band statistics.
    """
    if len(cases) != len(outputs):
        raise ValueError(f"{len(cases)} cases but {len(outputs)} output paths")
    log = sys.stderr if log is None else log
    written = []
    for index, (case, output) in enumerate(zip(cases, outputs), start=1):
        label = f"[{index}/{len(cases)}] {case['design']} {rpm_label(case['rpm'])} rev/min ({case['fidelity']})"
        print(f"{label}: simulating ...", file=log, flush=True)
        start = time.perf_counter()
        with track(store if store is not None else environment_store(), case, output) as run:
            result = simulate(case)
            dataset = result_dataset(result, case)
            run.measured(result, dataset)
            write_atomic(dataset, output)
            run.written(output)
        print(f"{label}: {result.n_steps} steps, {result.us_per_step:.3f} us/step, "
              f"{time.perf_counter() - start:.1f} s -> {output}"
              + ("" if result.status == "ok" else f" [{result.status}: {len(result.step)} samples]"),
              file=log, flush=True)
        written.append(Path(output))
    return written


def run_job(snakemake_config: dict, design: str, fidelity: str, speeds, outputs, log_path) -> None:
    """One Snakemake job: validate every case first, then simulate them one by one.

    Progress goes to ``log_path``. A configuration error or a diverged case ends the
    process with exit status 1 and a one-line message (in the log and on stderr) instead
    of a traceback; files of cases already finished stay, the failed one is not written.
    """
    with open(log_path, "w") as log:
        try:
            config = load_workflow_config(snakemake_config)
            cases = prepare_cases(config, design, fidelity, speeds)
            run_cases(cases, outputs, log=log, store=workflow_store(config))
        except (ConfigError, DivergenceError, ValueError, TrackingError) as error:
            message = f"thesis-repro: {type(error).__name__}: {error}"
            print(message, file=log)
            print(message, file=sys.stderr)
            raise SystemExit(1) from None


__all__ = ["DivergenceError", "load_config", "prepare_cases", "rpm_label", "run_cases", "run_job"]
