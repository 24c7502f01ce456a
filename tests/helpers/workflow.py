"""Helpers for the tests that run the Snakemake workflow on a small configuration.

Every workflow runs in its own temporary ``--directory`` (never the repository root). The
small configuration is one design, two fidelities and three speeds with a shortened run
(60 revolutions, 512 samples, thesis t_skip 0.3 s): six simulation jobs (one per fidelity and
speed, :mod:`thesis_repro.scheduling`), each taking a few seconds, two at a time under ``-j2``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from helpers import REPO_ROOT

#: Snakemake of the running interpreter's environment (never whatever is first on PATH).
SNAKEMAKE = (sys.executable, "-m", "snakemake")
DESIGN = "ideal_10"
SPEEDS = (6000, 5500, 5000)
FIDELITIES = ("thesis", "corrected")
TARGETS = tuple(f"results/runs/{fidelity}/{DESIGN}/{rpm}.nc" for fidelity in FIDELITIES for rpm in SPEEDS)
#: The run records beside the case files (the rules declare both).
RECORDS = tuple(target.replace(".nc", ".json") for target in TARGETS)

#: Give up on a workflow that has not finished after this long (a hang, not a timing check).
TIMEOUT_S = 900


def small_config(directory: Path, solver_changes: dict | None = None, **changes) -> Path:
    """Write the small workflow configuration (and its fidelities file) into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    fidelities = yaml.safe_load((REPO_ROOT / "config" / "fidelities.yaml").read_text())
    for name, entry in fidelities.items():
        entry["solver"].update(revolutions=60, n_samples=512)
        entry["solver"].update(solver_changes or {})
    fidelities["thesis"]["solver"]["t_skip"] = 0.3
    (directory / "fidelities.yaml").write_text(yaml.safe_dump(fidelities))
    config = yaml.safe_load((REPO_ROOT / "config" / "config.yaml").read_text())
    config.update({"fidelities_file": str(directory / "fidelities.yaml"),
                   "designs": [DESIGN], "speeds_rpm": list(SPEEDS), "fidelities": list(FIDELITIES),
                   "results_dir": "results", **changes})
    path = directory / "small.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def command(workdir: Path, *args: str, targets=TARGETS + RECORDS) -> list[str]:
    """The snakemake command line for ``workdir`` with its small configuration."""
    return [*SNAKEMAKE, "-s", str(REPO_ROOT / "Snakefile"), "--directory", str(workdir), *args, *targets,
            "--configfile", str(workdir / "small.yaml")]


def environment() -> dict:
    """The environment of a workflow run: without an inherited tracking store or invocation."""
    env = dict(os.environ)
    env.pop("THESIS_REPRO_TRACKING_DB", None)
    env.pop("THESIS_REPRO_INVOCATION_ID", None)
    return env


def run(workdir: Path, *args: str, targets=TARGETS + RECORDS) -> subprocess.CompletedProcess:
    """Run snakemake to completion in ``workdir``."""
    return subprocess.run(command(workdir, *args, targets=targets), capture_output=True, text=True,
                          timeout=TIMEOUT_S, env=environment())


def run_and_kill(workdir: Path, signal_number: int, *args: str) -> tuple[int, list[str]]:
    """Start ``snakemake -j2`` in ``workdir``, wait until the first result file appears, then
    send ``signal_number`` to snakemake and its jobs (its process group, as Ctrl-C does).

    Returns the exit status and the target files that existed when the signal was sent.
    """
    log = open(workdir / f"killed-{signal_number}.log", "w")
    process = subprocess.Popen(command(workdir, "-j2", *args), stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True, env=environment())
    deadline = time.monotonic() + TIMEOUT_S
    try:
        while not any((workdir / target).exists() for target in TARGETS):
            if process.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"snakemake ended (status {process.returncode}) or hung before writing a "
                                     f"result; see {log.name}")
            time.sleep(0.02)
        present = [target for target in TARGETS if (workdir / target).exists()]
        os.killpg(process.pid, signal_number)
        status = process.wait(timeout=TIMEOUT_S)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        log.close()
    return status, present


def data_variables(path: Path) -> dict[str, np.ndarray]:
    """Every data variable and coordinate of a result file, as stored (no CF decoding)."""
    with xr.open_dataset(path, decode_cf=False) as dataset:
        return {name: np.array(dataset[name].values) for name in [*dataset.data_vars, *dataset.coords]}


def results(workdir: Path) -> dict[str, dict[str, np.ndarray]]:
    """The data of every target file of a workflow directory."""
    return {target: data_variables(workdir / target) for target in TARGETS}


def assert_identical(actual: dict, expected: dict) -> None:
    """Bit-for-bit equality of the data of two workflow results (same dtypes, shapes, bytes)."""
    assert sorted(actual) == sorted(expected)
    for target in expected:
        assert sorted(actual[target]) == sorted(expected[target]), target
        for name, values in expected[target].items():
            other = actual[target][name]
            assert other.dtype == values.dtype and other.shape == values.shape, (target, name)
            assert other.tobytes() == values.tobytes(), f"{target}: {name} differs"


_REFERENCE: dict[str, tuple[Path, dict]] = {}


def reference(tmp_path_factory) -> tuple[Path, dict]:
    """An uninterrupted ``snakemake -j2`` run of the small configuration (once per session):
    its directory and its data."""
    if "j2" not in _REFERENCE:
        workdir = tmp_path_factory.mktemp("reference")
        small_config(workdir)
        done = run(workdir, "-j2")
        assert done.returncode == 0, done.stderr[-3000:]
        _REFERENCE["j2"] = (workdir, results(workdir))
    return _REFERENCE["j2"]
