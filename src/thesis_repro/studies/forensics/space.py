"""A declared search space of the forensic search and its candidates (:class:`SearchSpace`,
:class:`Candidate`); the search keeps its results in
:attr:`thesis_repro.storage.layout.Layout.forensics_dir`."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

from thesis_repro.config.loader import DEFAULTS_DIR

FORENSICS_DIR = DEFAULTS_DIR / "forensics"
#: Overrides that change only the output window of a case (where the run stops and which samples
#: it keeps), never its trajectory: candidates differing only in these share one integration.
WINDOW_KEYS: tuple[str, ...] = ("t_skip", "window", "revolutions")
#: Cases per Snakemake job (whole trajectories are never split across jobs).
CASES_PER_JOB = 24


@dataclass(frozen=True)
class Candidate:
    """One declared configuration of a block: a design and its ``--set`` overrides.

    ``settings`` change the trajectory, ``window`` only the output window
    (:data:`WINDOW_KEYS`); both are ``((key, value), ...)`` in declaration order. ``id`` names
    the candidate's case directory; ``trajectory`` is shared by its window-only variants.
    """

    design: str
    settings: tuple[tuple[str, object], ...]
    window: tuple[tuple[str, object], ...]
    entry: str
    #: the settings that differ from the design's configured values (what the trajectory depends on)
    changes: tuple[tuple[str, object], ...] | None = None

    @property
    def overrides(self) -> tuple[str, ...]:
        """The ``--set KEY=VALUE`` overrides (settings, then window)."""
        return tuple(f"{k}={_text(v)}" for k, v in (*self.settings, *self.window))

    @property
    def id(self) -> str:
        """``c`` + 10 hex digits of the design and the overrides (order-independent)."""
        return "c" + _digest([self.design, sorted(self.overrides)])

    @property
    def trajectory(self) -> str:
        """``t`` + 10 hex digits of the design and the settings that change it: equal for
        window-only variants (and for a setting spelled out at its configured value)."""
        changes = self.settings if self.changes is None else self.changes
        return "t" + _digest([self.design, sorted(f"{k}={_text(v)}" for k, v in changes)])

    @property
    def label(self) -> str:
        """The overrides as one line (``bdamp=100 bdamp_translation=velocity t_skip=0.8``)."""
        return " ".join(self.overrides) or "(the design as configured)"


@dataclass(frozen=True)
class SearchSpace:
    """A declared search space (see the module docstring); ``speeds`` in rev/min as the workflow
    writes them."""

    source: str
    block: str
    speeds: tuple
    design: str
    description: str
    candidates: tuple[Candidate, ...]
    cases_per_job: int

    @property
    def size(self) -> int:
        """Number of cases: candidates x speeds."""
        return len(self.candidates) * len(self.speeds)


def _text(value) -> str:
    """``--set`` text of a value (``true``, ``0.7``, ``velocity``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _digest(value) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()[:10]
