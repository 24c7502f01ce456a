"""Every exception type of thesis-repro, in one module that imports nothing of the package.

Each error's message names the file, the entry and the field (or the case) it is about,
so that the command line and the Snakemake jobs print it as one line instead of a
traceback.
"""

from __future__ import annotations

from pathlib import Path


class ConfigError(ValueError):
    """A configuration problem, with a message naming the file, the entry and the field."""


class DivergenceError(RuntimeError):
    """The state became non-finite or exceeded the amplitude limit."""

    def __init__(self, message: str, step: int, time_s: float):
        super().__init__(message)
        self.step = step
        self.time_s = time_s


class WindowIncompleteError(RuntimeError):
    """A run ended before its output window filled (the message names the case); nothing is written."""


class PublishedTableError(ValueError):
    """A published-table CSV file is malformed.

    The message names the file, the line number (1 = header) and the offending field.
    """

    def __init__(self, path: Path | str, line: int, field: str, problem: str) -> None:
        self.path = Path(path)
        self.line = line
        self.field = field
        self.problem = problem
        super().__init__(f"{self.path}: line {line}: field {field!r}: {problem}")


class StatisticsError(ValueError):
    """A file is not a case result that statistics can be computed from (message names it)."""


class TrackingError(RuntimeError):
    """The tracking store cannot be opened, read or written (the message names the file)."""


class StudyRefusedError(ValueError):
    """A study will not report: its checks failed (e.g. RK4 and the steady state disagree
    beyond the agreement tolerance); the message names the cases and the tolerance."""


class ProvenanceError(ValueError):
    """A crate or a results directory cannot be described or verified (not a crate, a crate of
    another project, missing files); the message names the file."""
