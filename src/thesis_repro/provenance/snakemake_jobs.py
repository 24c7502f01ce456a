"""The jobs of a reproduction as Snakemake recorded them.

Snakemake keeps one record per output file in ``{workdir}/.snakemake/metadata/`` (the file
name is the output path, URL-safe base64): the rule, the job's start and end time (Unix
seconds), its inputs and log. Outputs with the same rule, job hash and end time are one job
(their start times differ by the microseconds between the outputs' records); it started at
the earliest.
"""

from __future__ import annotations

import base64
import binascii
import datetime as _dt
import json
from pathlib import Path
from typing import NamedTuple

#: Snakemake's metadata folder, relative to the working directory of the workflow.
METADATA_DIR = Path(".snakemake") / "metadata"


class Job(NamedTuple):
    """One Snakemake job: its rule, start and end (UTC, ISO 8601) and its output files
    (relative to the results directory, sorted)."""

    rule: str
    start: str
    end: str
    outputs: tuple[str, ...]


def _iso(seconds: float) -> str:
    return _dt.datetime.fromtimestamp(seconds, _dt.UTC).isoformat(timespec="milliseconds")


def _decoded(name: str) -> str | None:
    try:
        return base64.urlsafe_b64decode(name + "=" * (-len(name) % 4)).decode()
    except (binascii.Error, UnicodeDecodeError):
        return None


def workflow_jobs(workdir: Path | str, results_dir: Path | str) -> list[Job]:
    """Every job whose outputs lie under ``results_dir``, from the metadata of the workflow
    run in ``workdir`` (sorted by start time); empty when there is no such metadata."""
    workdir, results = Path(workdir).resolve(), Path(results_dir).resolve()
    groups: dict[tuple, list[str]] = {}
    starts: dict[tuple, float] = {}
    folder = workdir / METADATA_DIR
    for entry in sorted(folder.iterdir()) if folder.is_dir() else []:
        output = _decoded(entry.name)
        if output is None:
            continue
        path = (workdir / output).resolve()
        if not path.is_relative_to(results) or not path.is_file():
            continue
        try:
            record = json.loads(entry.read_text())
            key = (record["rule"], record.get("job_hash"), float(record["endtime"]))
            start = float(record["starttime"])
        except (OSError, ValueError, KeyError, TypeError):
            continue
        if record.get("incomplete"):
            continue
        groups.setdefault(key, []).append(path.relative_to(results).as_posix())
        starts[key] = min(start, starts.get(key, start))
    jobs = [Job(rule, _iso(starts[key]), _iso(end), tuple(sorted(outputs)))
            for key, outputs in groups.items() for rule, _, end in [key]]
    return sorted(jobs, key=lambda job: (job.start, job.rule))
