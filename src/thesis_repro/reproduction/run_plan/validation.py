"""Validation of the structure of a runs file (``config/published/runs.yaml``), before anything is
resolved: every error names the file, the entry and the field (:func:`read_runs_document`,
:func:`parse_runs`)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from thesis_repro.config.loader import read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.published import DESIGNS, STATISTICS
from thesis_repro.reproduction.run_plan.plan import KINDS, STATISTICS_TABLES, TablePlan
from thesis_repro.spectral import THESIS_POINTS

_VARIANT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]*")
_RESERVED_VARIANTS = frozenset({"plain"})
_TOP_KEYS = {"fidelity", "runs", "tables"}
_RUN_KEYS = {"title", "requires", *KINDS}
_SPEC_KEYS = {"design", "set", "rpm", "unreproducible", "variant", "note"}
_RPM_KEYS = {"design", "set", "unreproducible", "note"}
_TABLE_KEYS = {"blocks", "increase_over", "note"}


def _mapping(value, where: str, allowed: set[str]) -> dict:
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: must be a mapping with keys among: {', '.join(sorted(allowed))}")
    for key in value:
        if key not in allowed:
            raise ConfigError(f"{where}: unknown field {key!r}; allowed: {', '.join(sorted(allowed))}")
    return value


def _text(value, where: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"{where}: must be a non-empty text")
    return value.strip()


def _overrides(value, where: str) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list):
        raise ConfigError(f"{where}: must be a list of KEY=VALUE overrides, e.g. [t_skip=0.9]")
    for item in value:
        key, sep, _ = str(item).partition("=") if isinstance(item, str) else ("", "", "")
        if not sep or not key.strip():
            raise ConfigError(f"{where}: {item!r} is not a KEY=VALUE override (e.g. t_skip=0.9)")
        if key.strip() == "rpm":
            raise ConfigError(f"{where}: {item!r}: the speed cannot be overridden; "
                              f"per-speed changes go under 'rpm:'")
    return tuple(value)


def _speed(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ConfigError(f"{where}: {value!r} is not a speed; keys of 'rpm' are positive numbers of rev/min")
    return value


@dataclass(frozen=True)
class Spec:
    """A validated spec of a run (the per-speed parts kept apart)."""

    design: str | None
    overrides: tuple[str, ...]
    unreproducible: str
    variant: str
    note: str
    per_rpm: dict


def _parse_spec(value, where: str, kind: str) -> Spec:
    spec = _mapping(value, where, _SPEC_KEYS)
    if "unreproducible" in spec:
        extra = set(spec) - {"unreproducible", "note"}
        if extra:
            raise ConfigError(f"{where}: an unreproducible spec has no {', '.join(sorted(extra))}")
        return Spec(None, (), _text(spec["unreproducible"], f"{where}.unreproducible"), kind,
                     str(spec.get("note", "")), {})
    if "design" not in spec:
        raise ConfigError(f"{where}: needs 'design' (an entry of the designs file) or 'unreproducible: REASON'")
    design = _text(spec["design"], f"{where}.design")
    variant = spec.get("variant", kind)
    if not isinstance(variant, str) or not _VARIANT_NAME.fullmatch(variant) or variant in _RESERVED_VARIANTS:
        raise ConfigError(f"{where}.variant: {variant!r} must be a name of letters, digits, '_' and '-' "
                          f"starting with a letter (not {', '.join(sorted(_RESERVED_VARIANTS))})")
    per_rpm = {}
    changes = spec.get("rpm") or {}
    if not isinstance(changes, dict):
        raise ConfigError(f"{where}.rpm: must be a mapping RPM -> {{design, set, unreproducible, note}}")
    for rpm, change in changes.items():
        here = f"{where}.rpm.{rpm}"
        change = _mapping(change, here, _RPM_KEYS)
        if "unreproducible" in change:
            if set(change) - {"unreproducible", "note"}:
                raise ConfigError(f"{here}: an unreproducible speed has only 'unreproducible' and 'note'")
            _text(change["unreproducible"], f"{here}.unreproducible")
        if "design" in change:
            _text(change["design"], f"{here}.design")
        _overrides(change.get("set"), f"{here}.set")
        per_rpm[_speed(rpm, here)] = change
    return Spec(design, _overrides(spec.get("set"), f"{where}.set"), "", variant,
                 str(spec.get("note", "")), per_rpm)


def _parse_tables(value, where: str, runs: dict) -> dict[int, TablePlan]:
    if not isinstance(value, dict) or not value:
        raise ConfigError(f"{where}: must map table numbers ({', '.join(map(str, STATISTICS_TABLES))}) "
                          f"to their blocks")
    tables = {}
    published_designs = sorted(DESIGNS - {"model"})
    for number, entry in value.items():
        here = f"{where}.{number}"
        if number not in STATISTICS_TABLES:
            raise ConfigError(f"{here}: {number!r} is not a statistics table; allowed: "
                              f"{', '.join(map(str, STATISTICS_TABLES))}")
        entry = _mapping(entry, here, _TABLE_KEYS)
        blocks = entry.get("blocks")
        if not isinstance(blocks, dict) or not blocks:
            raise ConfigError(f"{here}.blocks: must map printed design headings to run names")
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
    """The runs file ``path`` (or the in-memory ``document`` named by it) as a mapping with its three
    required fields, ``fidelity``, ``runs`` and ``tables``; :class:`ConfigError` otherwise."""
    source = str(path)
    document = _mapping(read_yaml(Path(path)) if document is None else document, source, _TOP_KEYS)
    for key in ("fidelity", "runs", "tables"):
        if key not in document:
            raise ConfigError(f"{source}: required field {key!r} is missing")
    return document


def parse_runs(document: dict, source: str) -> ParsedRuns:
    """Validate the ``runs`` and ``tables`` of a runs document read by :func:`read_runs_document`."""
    runs = document["runs"]
    if not isinstance(runs, dict) or not runs:
        raise ConfigError(f"{source}: runs: must map run names to their as_run and as_printed specs")

    parsed: dict[str, dict[str, Spec]] = {}
    titles, requires = {}, {}
    for name, entry in runs.items():
        where = f"{source}: runs.{name}"
        entry = _mapping(entry, where, _RUN_KEYS)
        for kind in KINDS:
            if kind not in entry:
                raise ConfigError(f"{where}: required field {kind!r} is missing")
        titles[name] = str(entry.get("title", name))
        requires[name] = entry.get("requires")
        if requires[name] is not None:
            _text(requires[name], f"{where}.requires")
        parsed[name] = {kind: _parse_spec(entry[kind], f"{where}.{kind}", kind) for kind in KINDS}
    return ParsedRuns(titles, requires, parsed, _parse_tables(document["tables"], f"{source}: tables", runs))
