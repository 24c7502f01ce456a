"""The rows of the tracking store as plain data: what one run or one invocation records.

The same functions build a row whether it goes into the SQLite store at once (a local run
with ``THESIS_REPRO_TRACKING_DB``) or into the run record beside the case file (a workflow
job, which never writes the shared store: the head node loads the records,
:func:`thesis_repro.storage.tracking.records.load_records`). Times are UTC, ISO 8601.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import uuid
from pathlib import Path

from thesis_repro.config.case import Case
from thesis_repro.errors import DivergenceError
from thesis_repro.storage.provenance import code_version, host, package_versions

#: Environment variable of a Slurm job's id (set by Slurm in every job).
SLURM_JOB_ENV = "SLURM_JOB_ID"


def now() -> str:
    """Current UTC time, ISO 8601 with milliseconds."""
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="milliseconds")


def as_json(value) -> str:
    """Canonical JSON text of ``value`` (sorted keys; anything else as its string)."""
    return json.dumps(value, sort_keys=True, default=str)


def file_sha256(path: Path | str) -> str:
    """SHA-256 (hex) of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def provenance_values() -> dict:
    """Code version, package versions, host, process id and Slurm job id (if any) of this process."""
    code = code_version()
    machine = host()
    return {"git_commit": code["git_commit"], "git_dirty": int(bool(code["git_dirty"])),
            "package_versions": as_json(package_versions()), "host": as_json(machine),
            "hostname": machine["hostname"], "pid": os.getpid(), "slurm_job_id": os.environ.get(SLURM_JOB_ENV)}


def started_row(case: Case, output: Path | str | None, invocation_id: int | None) -> dict:
    """The row of a case about to be simulated (status ``running``), with a new ``run_uid``."""
    return {"run_uid": uuid.uuid4().hex, "invocation_id": invocation_id, "design": case.design,
            "fidelity": case.fidelity, "rpm": float(case.rpm), "config_json": as_json(case.to_dict()),
            "config_hash": case.config_hash, **provenance_values(), "started_at": now(), "status": "running",
            "output_path": str(Path(output).resolve()) if output is not None else None}


def finished_values(result, output: Path | str, elapsed_s: float | None, data_hash: str | None) -> dict:
    """What a finished case adds to its row: timings [s], steps, µs per step, the window
    status, the output file and its content hashes."""
    output = Path(output)
    return {"ended_at": now(), "elapsed_s": elapsed_s, "wall_time_s": float(result.wall_time_s),
            "n_steps": int(result.n_steps), "us_per_step": float(result.us_per_step), "status": "ok",
            "window_status": result.status, "output_path": str(output.resolve()),
            "output_sha256": file_sha256(output), "data_sha256": data_hash}


def stopped_values(error: BaseException, elapsed_s: float | None) -> dict:
    """What a case that stopped adds to its row: ``diverged`` (a :class:`DivergenceError`,
    with its step and time [s]) or ``failed`` (anything else, including an interruption)."""
    diverged = isinstance(error, DivergenceError)
    text = str(error) or type(error).__name__
    if isinstance(error, KeyboardInterrupt):
        text = "interrupted (SIGINT)"
    return {"ended_at": now(), "elapsed_s": elapsed_s, "status": "diverged" if diverged else "failed",
            "error": f"{type(error).__name__}: {text}",
            "diverged_step": getattr(error, "step", None) if diverged else None,
            "diverged_time_s": getattr(error, "time_s", None) if diverged else None}


def started_invocation_row(command: list[str], workdir: Path | str, config: dict | None, kind: str,
                           log_path: str | None) -> dict:
    """The row of a workflow invocation that starts now (status ``running``)."""
    return {"kind": kind, "command": as_json(list(command)), "workdir": str(workdir),
            "config_json": as_json(config) if config is not None else None,
            "config_hash": hashlib.sha256(as_json(config).encode()).hexdigest() if config is not None else None,
            **{k: v for k, v in provenance_values().items() if k != "slurm_job_id"},
            "started_at": now(), "status": "running", "log_path": log_text(log_path)}


def log_text(log) -> str | None:
    """A log file name, or several (Snakemake passes a list) joined by ", "."""
    if log is None:
        return None
    if isinstance(log, (list, tuple)):
        return ", ".join(map(str, log)) or None
    return str(log)
