"""The report's own configuration, ``config/report.yaml``: what it computes beyond the workflow.

Sections (units: rev/min, Hz, in):

* ``ablation``: speeds and groups of {runs of ``config/published/runs.yaml``, tables, switches
  with the value each is turned to} — the extra runs of the quirk ablation;
* ``elastomer_divergence``: speeds of the printed elastomer program's divergence check;
* ``beyond``: reference speed and mode count of the modal table, the Campbell and dense-sweep
  speed grids ``[first, last, step]``, the highest order of the order tracking;
* ``tuning``: speeds per range, evaluation budget, the speed ranges, and per design the
  parameter bounds ``[low, high]``;
* ``reference_values``: numbers the thesis text quotes without tabulating them (overlaid).

:func:`load_report_settings` validates the file against its JSON schema
(``src/thesis_repro/config/schemas/report.schema.yaml``, by the configuration loader), then
against the loaded workflow configuration and the runs file; every error is a
:class:`~thesis_repro.errors.ConfigError` naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import DEFAULTS_DIR, check_finite, read_document
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE
from thesis_repro.reproduction.run_plan.validation import read_runs_document

#: The report configuration of the repository.
REPORT_SETTINGS_FILE = DEFAULTS_DIR / "report.yaml"

@dataclass(frozen=True)
class AblationGroup:
    """Runs (names of the runs file) and tables of one group, and its switches → values."""

    name: str
    runs: tuple[str, ...]
    tables: tuple[int, ...]
    switches: dict


@dataclass(frozen=True)
class ReportSettings:
    """The validated ``config/report.yaml`` (see the module docstring for the units)."""

    source: str
    ablation_speeds: tuple
    ablation_groups: tuple[AblationGroup, ...]
    divergence_speeds: tuple
    modes_rpm: float
    n_modes: int
    campbell_rpm: np.ndarray
    sweep_rpm: np.ndarray
    sweep_max_order: float
    tuning_n_speeds: int
    tuning_max_evaluations: int
    tuning_ranges: tuple[tuple[float, float], ...]
    tuning_designs: dict
    reference: dict

    @property
    def ablation_switches(self) -> dict[str, AblationGroup]:
        """Every ablated switch → its group."""
        return {switch: group for group in self.ablation_groups for switch in group.switches}

    def tuned_designs(self, config: Config) -> list[str]:
        """The tuning designs the workflow runs (the others are not tuned)."""
        return [d for d in self.tuning_designs if d in config.designs]


def _grid(value, where: str) -> np.ndarray:
    """``[first, last, step]`` [rev/min] (positive numbers, by the schema) → the speeds first,
    first + step, …, last."""
    first, last, step = (float(v) for v in value)
    if last <= first:
        raise ConfigError(f"{where}: last ({last:g}) must be above first ({first:g}) rev/min")
    count = int(round((last - first) / step))
    if count < 1 or not math.isclose(first + count * step, last, rel_tol=1e-9):
        raise ConfigError(f"{where}: the step {step:g} rev/min must divide last - first = {last - first:g}")
    return first + step * np.arange(count + 1)


def _ablation(value, where: str, config: Config, runs_document: dict) -> tuple[tuple[float, ...], tuple]:
    speeds = tuple(value["speeds_rpm"])  # as written: a case's configuration hash tells 3000 from 3000.0
    thesis = config.fidelity_table[runs_document["fidelity"]]["switches"]
    groups, seen = [], set()
    for name, entry in value["groups"].items():
        here = f"{where}.groups.{name}"
        runs, tables, switches = entry["runs"], entry["tables"], entry["switches"]
        for run in runs:
            if run not in runs_document["runs"]:
                raise ConfigError(f"{here}.runs: {run!r} is not a run of {RUNS_FILE}; allowed: "
                                  f"{', '.join(runs_document['runs'])}")
        for switch, turned in switches.items():
            if switch not in thesis:
                raise ConfigError(f"{here}.switches: {switch!r} is not a switch of the "
                                  f"{runs_document['fidelity']} fidelity; allowed: {', '.join(thesis)}")
            if turned == thesis[switch]:
                raise ConfigError(f"{here}.switches.{switch}: {turned!r} is the {runs_document['fidelity']} "
                                  f"fidelity's own value; name the value the switch is turned to")
            if switch in seen:
                raise ConfigError(f"{here}.switches.{switch}: ablated in two groups")
            seen.add(switch)
        groups.append(AblationGroup(name, tuple(runs), tuple(tables), dict(switches)))
    return speeds, tuple(groups)


def _tuning(value, where: str, config: Config) -> tuple:
    checked_ranges = []
    for i, pair in enumerate(value["ranges_rpm"]):
        low, high = (float(v) for v in pair)
        if not low < high:
            raise ConfigError(f"{where}.ranges_rpm[{i}]: low {low:g} must be below high {high:g} rev/min")
        checked_ranges.append((low, high))
    designs = {}
    for design, bounds in value["designs"].items():
        here = f"{where}.designs.{design}"
        if design not in config.design_table:
            raise ConfigError(f"{here}: not a design of {list(config.sources.designs)}; allowed: "
                              f"{', '.join(sorted(config.design_table))}")
        parameters = absorber_type(config.design(design)["type"]).PARAMETERS
        checked = {}
        for name, pair in bounds.items():
            if name not in parameters:
                raise ConfigError(f"{here}: {name!r} is not a parameter of design {design!r}; allowed: "
                                  f"{', '.join(sorted(parameters))}")
            low, high = (float(v) for v in pair)
            if not low < high:
                raise ConfigError(f"{here}.{name}: low {low:g} must be below high {high:g} "
                                  f"{parameters[name].unit}")
            checked[name] = (low, high)
        designs[design] = checked
    return value["n_speeds"], value["max_evaluations"], tuple(checked_ranges), designs


def report_settings_file(config: Config) -> Path:
    """The report settings file of a workflow configuration: its ``report_settings`` (relative to
    the working directory), else the shipped :data:`REPORT_SETTINGS_FILE`."""
    return Path(config.report_settings or REPORT_SETTINGS_FILE)


def load_report_settings(config: Config, path: Path | str | None = None,
                         runs_file: Path | str = RUNS_FILE) -> ReportSettings:
    """Read and validate the report configuration ``path`` (default: the config's
    :func:`report_settings_file`) against the loaded workflow ``config``
    (:func:`thesis_repro.config.loader.load_config`) and the runs file.

    Raises :class:`~thesis_repro.errors.ConfigError` naming the file and the field.
    """
    path = report_settings_file(config) if path is None else path
    source = str(path)
    document = read_document(path, "report")  # the structure, types and ranges
    check_finite(document, source)
    runs_document = read_runs_document(runs_file)
    if runs_document["fidelity"] not in config.fidelity_table:
        raise ConfigError(f"{runs_file}: fidelity {runs_document['fidelity']!r} is not defined")
    ablation_speeds, groups = _ablation(document["ablation"], f"{source}: ablation", config, runs_document)
    beyond = document["beyond"]
    n_speeds, evaluations, ranges, designs = _tuning(document["tuning"], f"{source}: tuning", config)
    return ReportSettings(
        source=source, ablation_speeds=ablation_speeds, ablation_groups=groups,
        divergence_speeds=tuple(document["elastomer_divergence"]["speeds_rpm"]),
        modes_rpm=float(beyond["modes_rpm"]),
        n_modes=beyond["n_modes"],
        campbell_rpm=_grid(beyond["campbell_rpm"], f"{source}: beyond.campbell_rpm"),
        sweep_rpm=_grid(beyond["sweep_rpm"], f"{source}: beyond.sweep_rpm"),
        sweep_max_order=float(beyond["sweep_max_order"]),
        tuning_n_speeds=n_speeds, tuning_max_evaluations=evaluations, tuning_ranges=ranges,
        tuning_designs=designs, reference=document["reference_values"],
    )
