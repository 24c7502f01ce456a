"""Validation of a runs file (``config/published/runs.yaml``), before anything is resolved: its
structure against ``src/thesis_repro/config/schemas/runs.schema.yaml`` (:func:`read_runs_document`),
then what a schema cannot express, the references to the published tables and between the file's
own entries (:func:`parse_runs`). Every error names the file, the entry and the field."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from thesis_repro.config.loader import read_document
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.published import DESIGNS, STATISTICS
from thesis_repro.reproduction.run_plan.plan import KINDS, STATISTICS_TABLES, TablePlan
from thesis_repro.spectral import THESIS_POINTS


@dataclass(frozen=True)
class Spec:
    """A validated spec of a run (the per-speed parts kept apart)."""

    design: str | None
    overrides: tuple[str, ...]
    unreproducible: str
    variant: str
    note: str
    per_rpm: dict


def _parse_spec(spec: dict, kind: str) -> Spec:
    if "unreproducible" in spec:
        return Spec(None, (), spec["unreproducible"].strip(), kind, str(spec.get("note", "")), {})
    return Spec(spec["design"].strip(), tuple(spec.get("set") or ()), "", spec.get("variant", kind),
                str(spec.get("note", "")), dict(spec.get("rpm") or {}))


def _parse_tables(value: dict, where: str, runs: dict) -> dict[int, TablePlan]:
    tables = {}
    published_designs = sorted(DESIGNS - {"model"})
    for number, entry in value.items():
        here = f"{where}.{number}"
        if number not in STATISTICS_TABLES:
            raise ConfigError(f"{here}: {number!r} is not a statistics table; allowed: "
                              f"{', '.join(map(str, STATISTICS_TABLES))}")
        blocks = entry["blocks"]
        per_point = {}
        for heading, runs_of_block in blocks.items():
            if heading not in published_designs:
                raise ConfigError(f"{here}.blocks: {heading!r} is not a design of the published tables; "
                                  f"allowed: {', '.join(published_designs)}")
            if not isinstance(runs_of_block, dict):
                runs_of_block = dict.fromkeys(THESIS_POINTS, runs_of_block)
            if sorted(runs_of_block) != sorted(THESIS_POINTS):
                raise ConfigError(f"{here}.blocks.{heading}: a run name, or a mapping of every mass point "
                                  f"({', '.join(map(str, THESIS_POINTS))}) to a run name")
            for run in runs_of_block.values():
                if run not in runs:
                    raise ConfigError(f"{here}.blocks.{heading}: run {run!r} is not defined under 'runs'; "
                                      f"allowed: {', '.join(runs)}")
            per_point[heading] = dict(runs_of_block)
        needs_baseline = "peak_increase" in STATISTICS[number]
        baseline = entry.get("increase_over")
        if needs_baseline and baseline not in blocks:
            raise ConfigError(f"{here}.increase_over: table {number} prints peak increases; name the block "
                              f"they are relative to, one of: {', '.join(blocks)}")
        if not needs_baseline and baseline is not None:
            raise ConfigError(f"{here}.increase_over: table {number} has no peak increases")
        tables[number] = TablePlan(number, per_point, baseline, str(entry.get("note", "")))
    return tables


class ParsedRuns(NamedTuple):
    """The validated runs of a runs file: per run its ``titles``, the absorber type it ``requires``
    (or ``None``) and its two :class:`Spec` (``specs[run][kind]``), and the ``tables``."""

    titles: dict[str, str]
    requires: dict[str, str | None]
    specs: dict[str, dict[str, Spec]]
    tables: dict[int, TablePlan]


def read_runs_document(path: Path | str, document: object = None) -> dict:
    """The runs file ``path`` (or the in-memory ``document`` named by it), validated against its
    schema (``runs``); :class:`ConfigError` naming the field otherwise."""
    return read_document(path, "runs", document)


def parse_runs(document: dict, source: str) -> ParsedRuns:
    """The ``runs`` and ``tables`` of a runs document read by :func:`read_runs_document`, with the
    checks its schema cannot express: table numbers and design headings of the published tables,
    every mass point of a block, the runs a table names defined, ``increase_over``."""
    runs = document["runs"]
    titles = {name: str(entry.get("title", name)) for name, entry in runs.items()}
    requires = {name: entry.get("requires") for name, entry in runs.items()}
    parsed = {name: {kind: _parse_spec(entry[kind], kind) for kind in KINDS} for name, entry in runs.items()}
    return ParsedRuns(titles, requires, parsed, _parse_tables(document["tables"], f"{source}: tables", runs))
