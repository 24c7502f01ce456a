"""Run configurations of the published tables (``config/published/runs.yaml``).

For each block of a published table (table × printed design heading) the file names a
*run*, and each run has two *specs*: ``as_run`` (what reproduces the printed numbers,
from the reproduction audit) and ``as_printed`` (the Appendix A listing as printed). A spec
is a design of ``config/designs.yaml`` plus ``--set KEY=VALUE`` overrides, with optional
per-speed changes, or ``unreproducible: REASON``. See the comments at the top of the file.

:func:`build_plan` validates the file against the workflow configuration (every error
names the file, the entry and the field, before anything is simulated) and resolves each
spec at each workflow speed to one result file:

* a spec whose effective case configuration equals a plain workflow run uses that file,
  ``runs/{fidelity}/{design}/{rpm}.nc``;
* any other spec is a *variant*, ``runs/{fidelity}/{design}/{variant}/{rpm}.nc``, and
  identical variant configurations share one file (compared by :func:`physics_hash`).

Paths in a plan are relative to the results directory (``results/`` by default).
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from thesis_repro.config.case import config_hash
from thesis_repro.config.loader import DEFAULTS_DIR, read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases
from thesis_repro.model.absorbers.registry import absorber_types
from thesis_repro.reproduction.published import DESIGNS, STATISTICS
from thesis_repro.solver.window import window_fill
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.layout import rpm_label, run_file

__all__ = [
    "KINDS",
    "RUNS_FILE",
    "STATISTICS_TABLES",
    "Resolution",
    "RunPlan",
    "TablePlan",
    "build_plan",
    "physics_hash",
    "run_file",
]

#: The run configurations file of the repository.
RUNS_FILE = DEFAULTS_DIR / "published" / "runs.yaml"

#: The two specs of every run, in report order.
KINDS: tuple[str, ...] = ("as_run", "as_printed")

#: Published tables that hold statistics of runs (Table 2 is model data).
STATISTICS_TABLES: tuple[int, ...] = tuple(sorted(t for t in STATISTICS if t != 2))

_VARIANT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]*")
_RESERVED_VARIANTS = frozenset({"plain"})
_TOP_KEYS = {"fidelity", "runs", "tables"}
_RUN_KEYS = {"title", "requires", *KINDS}
_SPEC_KEYS = {"design", "set", "rpm", "unreproducible", "variant", "note"}
_RPM_KEYS = {"design", "set", "unreproducible", "note"}
_TABLE_KEYS = {"blocks", "increase_over", "note"}




def physics_hash(case: dict) -> str:
    """SHA-256 of a case configuration without its names (design name, title, description).

    Two cases with the same hash simulate the same thing (same fidelity, switches, solver,
    model, absorber parameters and speed in rev/min), whatever their design is called.
    """
    absorber = {k: v for k, v in case["absorber"].items() if k not in ("title", "description")}
    return config_hash({**{k: v for k, v in case.items() if k != "design"}, "absorber": absorber})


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


# --------------------------------------------------------------------------------------------
# Validation of the file's structure
# --------------------------------------------------------------------------------------------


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
class _Spec:
    """A validated spec of a run (the per-speed parts kept apart)."""

    design: str | None
    overrides: tuple[str, ...]
    unreproducible: str
    variant: str
    note: str
    per_rpm: dict


def _parse_spec(value, where: str, kind: str) -> _Spec:
    spec = _mapping(value, where, _SPEC_KEYS)
    if "unreproducible" in spec:
        extra = set(spec) - {"unreproducible", "note"}
        if extra:
            raise ConfigError(f"{where}: an unreproducible spec has no {', '.join(sorted(extra))}")
        return _Spec(None, (), _text(spec["unreproducible"], f"{where}.unreproducible"), kind,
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
    return _Spec(design, _overrides(spec.get("set"), f"{where}.set"), "", variant,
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


# --------------------------------------------------------------------------------------------
# Resolution against the workflow configuration
# --------------------------------------------------------------------------------------------


class _Cases:
    """Validated case configurations, one validation per (design, overrides)."""

    def __init__(self, config: dict, fidelity: str):
        self.config, self.fidelity = config, fidelity
        self._base: dict[tuple, dict] = {}

    def case(self, design: str, overrides: tuple[str, ...], rpm: float, where: str) -> dict:

        key = (design, overrides)
        if key not in self._base:
            try:
                self._base[key] = prepare_cases(self.config, design, self.fidelity, [rpm], list(overrides),
                                               allow_incomplete=True)[0]  # the plan says if it cannot fill
            except ValueError as error:  # ConfigError, or a window that cannot fit
                raise ConfigError(f"{where}: {error}") from None
        return {**self._base[key], "rpm": rpm}


def build_plan(config: dict, path: Path | str = RUNS_FILE, document: object = None) -> RunPlan:
    """Validate the runs file ``path`` against the loaded workflow ``config`` and resolve it.

    ``document`` (optional) is the parsed content to use instead of reading ``path`` (a runs
    document made in memory, such as an ablation's, still named by ``path`` in messages).

    ``config`` is :func:`thesis_repro.config.loader.load_config`'s result. Every spec is resolved
    at every workflow speed (``speeds_rpm``, rev/min). Raises
    :class:`~thesis_repro.errors.ConfigError` naming the file, the entry and the field for
    any problem: unknown fields, unknown designs (unless the run ``requires`` an absorber
    type that is not available yet), overrides that do not apply, two different
    configurations for one variant file.
    """
    source = str(path)
    document = _mapping(read_yaml(Path(path)) if document is None else document, source, _TOP_KEYS)
    for key in ("fidelity", "runs", "tables"):
        if key not in document:
            raise ConfigError(f"{source}: required field {key!r} is missing")
    fidelity = document["fidelity"]
    if fidelity not in config["fidelity_table"]:
        raise ConfigError(f"{source}: fidelity: {fidelity!r} is not defined in {config['sources']['fidelities']}; "
                          f"allowed: {', '.join(config['fidelity_table'])}")
    runs = document["runs"]
    if not isinstance(runs, dict) or not runs:
        raise ConfigError(f"{source}: runs: must map run names to their as_run and as_printed specs")

    parsed: dict[str, dict[str, _Spec]] = {}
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
    tables = _parse_tables(document["tables"], f"{source}: tables", runs)

    speeds = tuple(config["speeds_rpm"])
    plan = RunPlan(source, fidelity, speeds, titles, tables)
    if fidelity not in config["fidelities"]:
        plan.skipped = (f"fidelity {fidelity!r} is not run by the workflow (config fidelities: "
                        f"{', '.join(config['fidelities'])})")
        return plan
    cases = _Cases(config, fidelity)
    selected = list(config["designs"])
    plain_by_hash: dict[str, tuple[str, str]] = {}   # physics hash -> (file, config hash)
    for design in selected:
        for rpm in speeds:
            case = cases.case(design, (), rpm, f"{source}: plain run of {design}")
            plain_by_hash.setdefault(physics_hash(case), (run_file(fidelity, design, rpm), config_hash(case)))
    variant_by_hash: dict[str, str] = {}   # physics hash -> variant file
    for name, specs in parsed.items():
        for kind, spec in specs.items():
            for rpm in speeds:
                where = f"{source}: runs.{name}.{kind}" + (f".rpm.{rpm}" if rpm in spec.per_rpm else "")
                resolution = _resolve(config, name, kind, spec, rpm, requires[name], selected, where)
                if resolution.status == "planned":
                    case = cases.case(resolution.design, resolution.overrides, rpm, where)
                    if not _window_fills(case):  # e.g. a user's shortened runs: said, not run
                        resolution = replace(resolution, status="not_run", reason=(
                            f"its output window cannot fill with this configuration's solver settings "
                            f"({case['solver']['revolutions']} revolutions)"))
                    else:
                        file, expected = _file_of(plan, case, spec.variant, plain_by_hash, variant_by_hash, where)
                        resolution = replace(resolution, path=file, config_hash=expected)
                plan.resolutions[(name, kind, rpm)] = resolution
    return plan


def _window_fills(case: dict) -> bool:
    """Whether a planned case's output window fills before its run ends (its solver settings may be
    a user's shortened ones)."""
    try:
        return window_fill(case).complete
    except ConfigError:  # a before_end window that does not fit the run at all
        return False


def _file_of(plan: RunPlan, case: dict, variant: str, plain_by_hash: dict, variant_by_hash: dict, where: str):
    """(result file, its config hash) of a planned case: a plain run, a known variant or a new variant."""
    key = physics_hash(case)
    if key in plain_by_hash:
        return plain_by_hash[key]
    if key not in variant_by_hash:
        file = run_file(plan.fidelity, case["design"], case["rpm"], variant)
        if file in plan.variants:
            raise ConfigError(f"{where}: {file} would hold two different configurations; "
                              f"give one of the specs its own 'variant' name")
        variant_by_hash[key] = file
        plan.variants[file] = copy.deepcopy(case)
    file = variant_by_hash[key]
    return file, config_hash(plan.variants[file])


def _resolve(config: dict, name: str, kind: str, spec: _Spec, rpm: float, requires, selected, where) -> Resolution:
    """The status, design and overrides of one spec at one speed (no file yet)."""
    change = spec.per_rpm.get(rpm, {})
    note = str(change.get("note", "")) or spec.note
    reason = spec.unreproducible or change.get("unreproducible", "")
    if reason:
        return Resolution(name, kind, rpm, "unreproducible", str(reason).strip(), note=note)
    design = change.get("design", spec.design)
    overrides = spec.overrides + tuple(change.get("set") or ())
    designs = config["design_table"]
    if design not in designs:
        if requires is None:
            raise ConfigError(f"{where}: design {design!r} is not defined in {config['sources']['designs']}; "
                              f"allowed: {', '.join(sorted(designs))} (or name the absorber type the run "
                              f"needs in 'requires')")
        available = "available" if requires in absorber_types() else "not available yet"
        return Resolution(name, kind, rpm, "pending",
                          f"needs design {design!r} of absorber type {requires!r} ({available}); "
                          f"it is not defined in {config['sources']['designs']}", design, overrides, note)
    if requires is not None and designs[design]["type"] != requires:
        raise ConfigError(f"{where}: design {design!r} is of type {designs[design]['type']!r}, "
                          f"but the run requires {requires!r}")
    if design not in selected:
        return Resolution(name, kind, rpm, "not_selected",
                          f"design {design!r} is not among the workflow's designs "
                          f"(config designs: {', '.join(selected)})", design, overrides, note)
    return Resolution(name, kind, rpm, "planned", "", design, overrides, note)



