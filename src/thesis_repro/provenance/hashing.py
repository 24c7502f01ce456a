"""Size and SHA-256 of every file of a reproduction, without reading a case file twice.

A case file's run record (``{rpm}.json``, written after the case file:
:func:`thesis_repro.execution.run_cases`) carries the SHA-256 of the file's bytes as it was
written (``tracking.row.output_sha256``). That hash is reused when it is still the file's:
the record is no older than the case file (an altered or rewritten case file is newer than its
record, and is hashed again). Every other file is hashed in a thread pool (:mod:`hashlib`
releases the GIL on large blocks). ``thesis-repro verify --hashes`` re-reads everything.
"""

from __future__ import annotations

import json
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import NamedTuple

from thesis_repro.storage.layout import record_path
from thesis_repro.storage.tracking import file_sha256


class FileDigest(NamedTuple):
    """A file's size [bytes] and SHA-256 (hex); ``recorded``: taken from its run record."""

    size: int
    sha256: str
    recorded: bool


def recorded_sha256(path: Path) -> str | None:
    """The SHA-256 that ``path``'s run record holds for it, when the record is no older than
    the file (so the hash is still the file's); else None."""
    record = record_path(path)
    if path.suffix != ".nc" or not record.is_file():
        return None
    if os.stat(record).st_mtime_ns < os.stat(path).st_mtime_ns:
        return None
    try:
        row = json.loads(record.read_text())["tracking"]["row"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if Path(row.get("output_path") or "").name != path.name:
        return None
    return row.get("output_sha256")


def digests(paths: list[Path], workers: int | None = None) -> dict[Path, FileDigest]:
    """The :class:`FileDigest` of every path (recorded hashes reused, the rest in threads)."""
    found: dict[Path, FileDigest] = {}
    to_hash = []
    for path in paths:
        recorded = recorded_sha256(path)
        if recorded:
            found[path] = FileDigest(path.stat().st_size, recorded, True)
        else:
            to_hash.append(path)
    with ThreadPoolExecutor(max_workers=workers or min(8, (os.cpu_count() or 1) * 2)) as pool:
        for path, sha in zip(to_hash, pool.map(file_sha256, to_hash), strict=True):
            found[path] = FileDigest(path.stat().st_size, sha, False)
    return found
