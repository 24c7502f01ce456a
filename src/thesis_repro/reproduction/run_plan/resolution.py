"""Resolution of a runs file against the workflow configuration: :func:`build_plan` resolves each
spec at each workflow speed to a plain run's file or a variant file (see the package docstring)."""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

from thesis_repro.config.case import Case
from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases
from thesis_repro.model.absorbers.registry import absorber_types
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE, Resolution, RunPlan
from thesis_repro.reproduction.run_plan.validation import Spec, parse_runs, read_runs_document
from thesis_repro.solver.window import window_fill
from thesis_repro.storage.layout import run_file


class _Cases:
    """Validated case configurations, one validation per (design, overrides)."""

    def __init__(self, config: Config, fidelity: str):
        self.config, self.fidelity = config, fidelity
        self._base: dict[tuple, Case] = {}

    def case(self, design: str, overrides: tuple[str, ...], rpm: float, where: str) -> Case:
        key = (design, overrides)
        if key not in self._base:
            try:
                self._base[key] = prepare_cases(self.config, design, self.fidelity, [rpm], list(overrides),
                                               allow_incomplete=True)[0]  # the plan says if it cannot fill
            except ValueError as error:  # ConfigError, or a window that cannot fit
                raise ConfigError(f"{where}: {error}") from None
        return self._base[key].at_speed(rpm)


def build_plan(config: Config, path: Path | str = RUNS_FILE, document: object = None) -> RunPlan:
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
    document = read_runs_document(path, document)
    fidelity = document["fidelity"]
    if fidelity not in config.fidelity_table:
        raise ConfigError(f"{source}: fidelity: {fidelity!r} is not defined in {config.sources.fidelities}; "
                          f"allowed: {', '.join(config.fidelity_table)}")
    titles, requires, parsed, tables = parse_runs(document, source)

    speeds = tuple(config.speeds_rpm)
    plan = RunPlan(source, fidelity, speeds, titles, tables)
    if fidelity not in config.fidelities:
        plan.skipped = (f"fidelity {fidelity!r} is not run by the workflow (config fidelities: "
                        f"{', '.join(config.fidelities)})")
        return plan
    cases = _Cases(config, fidelity)
    selected = list(config.designs)
    plain_by_hash: dict[str, tuple[str, str]] = {}   # physics hash -> (file, config hash)
    for design in selected:
        for rpm in speeds:
            case = cases.case(design, (), rpm, f"{source}: plain run of {design}")
            plain_by_hash.setdefault(case.physics_hash, (run_file(fidelity, design, rpm), case.config_hash))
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
                            f"({case.solver['revolutions']} revolutions)"))
                    else:
                        file, expected = _file_of(plan, case, spec.variant, plain_by_hash, variant_by_hash, where)
                        resolution = replace(resolution, path=file, config_hash=expected)
                plan.resolutions[(name, kind, rpm)] = resolution
    return plan


def _window_fills(case: Case) -> bool:
    """Whether a planned case's output window fills before its run ends (its solver settings may be
    a user's shortened ones)."""
    try:
        return window_fill(case).complete
    except ConfigError:  # a before_end window that does not fit the run at all
        return False


def _file_of(plan: RunPlan, case: Case, variant: str, plain_by_hash: dict, variant_by_hash: dict, where: str):
    """(result file, its config hash) of a planned case: a plain run, a known variant or a new variant."""
    key = case.physics_hash
    if key in plain_by_hash:
        return plain_by_hash[key]
    if key not in variant_by_hash:
        file = run_file(plan.fidelity, case.design, case.rpm, variant)
        if file in plan.variants:
            raise ConfigError(f"{where}: {file} would hold two different configurations; "
                              f"give one of the specs its own 'variant' name")
        variant_by_hash[key] = file
        plan.variants[file] = copy.deepcopy(case)
    file = variant_by_hash[key]
    return file, plan.variants[file].config_hash


def _resolve(config: Config, name: str, kind: str, spec: Spec, rpm: float, requires, selected, where) -> Resolution:
    """The status, design and overrides of one spec at one speed (no file yet)."""
    change = spec.per_rpm.get(rpm, {})
    note = str(change.get("note", "")) or spec.note
    reason = spec.unreproducible or change.get("unreproducible", "")
    if reason:
        return Resolution(name, kind, rpm, "unreproducible", str(reason).strip(), note=note)
    design = change.get("design", spec.design)
    overrides = spec.overrides + tuple(change.get("set") or ())
    designs = config.design_table
    if design not in designs:
        if requires is None:
            raise ConfigError(f"{where}: design {design!r} is not defined in {list(config.sources.designs)}; "
                              f"allowed: {', '.join(sorted(designs))} (or name the absorber type the run "
                              f"needs in 'requires')")
        available = "available" if requires in absorber_types() else "not available yet"
        return Resolution(name, kind, rpm, "pending",
                          f"needs design {design!r} of absorber type {requires!r} ({available}); "
                          f"it is not defined in {list(config.sources.designs)}", design, overrides, note)
    if requires is not None and designs[design]["type"] != requires:
        raise ConfigError(f"{where}: design {design!r} is of type {designs[design]['type']!r}, "
                          f"but the run requires {requires!r}")
    if design not in selected:
        return Resolution(name, kind, rpm, "not_selected",
                          f"design {design!r} is not among the workflow's designs "
                          f"(config designs: {', '.join(selected)})", design, overrides, note)
    return Resolution(name, kind, rpm, "planned", "", design, overrides, note)
