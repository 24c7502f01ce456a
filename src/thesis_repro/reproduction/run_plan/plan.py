"""The resolved run plan of the published tables: the two specs of a run (:data:`KINDS`), the
resolution of one spec at one speed (:class:`Resolution`), a table's blocks (:class:`TablePlan`)
and the plan (:class:`RunPlan`)."""

from __future__ import annotations

from dataclasses import dataclass, field

from thesis_repro.config.loader import DEFAULTS_DIR
from thesis_repro.reproduction.published import STATISTICS
from thesis_repro.storage.layout import rpm_label

#: The run configurations file of the repository.
RUNS_FILE = DEFAULTS_DIR / "published" / "runs.yaml"

#: The two specs of every run, in report order.
KINDS: tuple[str, ...] = ("as_run", "as_printed")

#: Published tables that hold statistics of runs (Table 2 is model data).
STATISTICS_TABLES: tuple[int, ...] = tuple(sorted(t for t in STATISTICS if t != 2))


@dataclass(frozen=True)
class Resolution:
    """One spec of one run at one speed, resolved against the workflow configuration.

    ``status`` is ``planned`` (``path`` names the result file, ``config_hash`` the
    SHA-256 of the case that file must hold), ``unreproducible`` (``reason`` says why),
    ``pending`` (the design or its absorber type is not defined yet), ``not_selected``
    (the design is not among the workflow's ``designs``) or ``not_run`` (the speed is not
    among the workflow's ``speeds_rpm``). ``rpm`` is in rev/min; ``design`` and
    ``overrides`` are the spec's effective design and ``--set`` overrides.
    """

    run: str
    kind: str
    rpm: float
    status: str
    reason: str = ""
    design: str | None = None
    overrides: tuple[str, ...] = ()
    note: str = ""
    path: str | None = None
    config_hash: str | None = None

    @property
    def path_design(self) -> str | None:
        """Design directory of the result file (may differ from ``design`` after dedup)."""
        return self.path.split("/")[2] if self.path else None


@dataclass(frozen=True)
class TablePlan:
    """A published table: which run each printed block is, and the peak-increase baseline.

    ``blocks`` maps a printed design heading to ``{mass point: run name}`` (points 10 and
    19); ``increase_over`` is the heading the printed peak increases are relative to.
    """

    number: int
    blocks: dict[str, dict[int, str]]
    increase_over: str | None = None
    note: str = ""

    def run_for(self, heading: str, point: int) -> str | None:
        """The run of the block ``heading`` at mass ``point`` (``None`` if the table has no such block)."""
        return self.blocks.get(heading, {}).get(point)


@dataclass
class RunPlan:
    """The resolved run configurations (see the module docstring).

    ``fidelity`` is the fidelity of the runs file; ``titles`` maps run names to their
    titles; ``tables`` maps table numbers to :class:`TablePlan`;
    ``resolutions`` maps ``(run, kind, rpm)`` to :class:`Resolution`; ``variants`` maps
    each variant result path to its case configuration; ``skipped`` says why no run is
    planned at all (the runs file's fidelity is not among the workflow's), else it is empty.
    """

    source: str
    fidelity: str
    speeds: tuple[float, ...]
    titles: dict[str, str]
    tables: dict[int, TablePlan]
    resolutions: dict[tuple[str, str, float], Resolution] = field(default_factory=dict)
    variants: dict[str, dict] = field(default_factory=dict)
    skipped: str = ""

    def skipped_line(self) -> str | None:
        """One line naming the published runs the workflow does not simulate and why (their
        fidelity or their designs are not the workflow's), or ``None`` if every run is planned."""
        if self.skipped:
            return f"{self.source}: every published run skipped: {self.skipped}"
        designs = sorted({r.design for r in self.resolutions.values() if r.status == "not_selected"})
        if not designs:
            return None
        runs = sorted({r.run for r in self.resolutions.values() if r.status == "not_selected"})
        return (f"{self.source}: {len(runs)} of {len(self.titles)} published runs skipped in part or whole: their "
                f"designs are not among the workflow's designs ({', '.join(designs)})")

    def resolve(self, run: str, kind: str, rpm: float) -> Resolution:
        """The resolution of ``run``'s ``kind`` spec at ``rpm`` rev/min (``not_run`` if not a workflow speed)."""
        if run not in self.titles:
            raise KeyError(f"run {run!r} is not defined in {self.source}")
        found = self.resolutions.get((run, kind, rpm))
        if found is not None:
            return found
        if self.skipped:
            return Resolution(run, kind, rpm, "not_run", self.skipped)

        return Resolution(run, kind, rpm, "not_run",
                          f"{rpm_label(rpm)} rev/min is not among the workflow's speeds_rpm")

    def describe(self, run: str, kind: str) -> str:
        """One line: ``run``'s ``kind`` spec as design + ``--set`` overrides by speed, then its notes."""
        groups: dict[str, list[int]] = {}
        notes: dict[str, None] = {}
        for index, rpm in enumerate(self.speeds):
            r = self.resolve(run, kind, rpm)
            what = " ".join([r.design, *(f"--set {o}" for o in r.overrides)]) if r.design else ""
            what = (what + ("" if r.status == "planned" else f" [{r.status}]")).strip()
            groups.setdefault(what, []).append(index)
            if r.note:
                notes[r.note] = None
        text = "; ".join(f"{what} ({self._speed_ranges(indices)})" for what, indices in groups.items())
        return text + (f" — {'; '.join(notes)}" if notes else "")

    def _speed_ranges(self, indices: list[int]) -> str:
        """Workflow speeds by index as ``1500–5000, 6000`` (consecutive speeds joined)."""
        ranges: list[list[int]] = []
        for index in indices:
            if ranges and index == ranges[-1][-1] + 1:
                ranges[-1].append(index)
            else:
                ranges.append([index])

        labels = [rpm_label(rpm) for rpm in self.speeds]
        return ", ".join(labels[r[0]] if len(r) == 1 else f"{labels[r[0]]}–{labels[r[-1]]}" for r in ranges)

    def variant_files(self, fidelity: str, design: str) -> list[str]:
        """Variant result paths of ``design`` in ``fidelity`` (the plain runs are the workflow's own)."""
        return [p for p in self.variants if p.split("/")[1:3] == [fidelity, design]]
