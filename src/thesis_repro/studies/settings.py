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

:func:`load_report_settings` validates the file against the loaded workflow configuration;
every error is a :class:`~thesis_repro.errors.ConfigError` naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thesis_repro.config.loader import DEFAULTS_DIR, read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE, STATISTICS_TABLES

#: The report configuration of the repository.
REPORT_SETTINGS_FILE = DEFAULTS_DIR / "report.yaml"

_TOP_KEYS = {"ablation", "elastomer_divergence", "beyond", "tuning", "reference_values"}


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

    def tuned_designs(self, config: dict) -> list[str]:
        """The tuning designs the workflow runs (the others are not tuned)."""
        return [d for d in self.tuning_designs if d in config["designs"]]


def _mapping(value, where: str, allowed: set[str] | None = None) -> dict:
    if not isinstance(value, dict) or not value:
        raise ConfigError(f"{where}: must be a non-empty mapping")
    if allowed is not None:
        for key in value:
            if key not in allowed:
                raise ConfigError(f"{where}: unknown field {key!r}; allowed: {', '.join(sorted(allowed))}")
        for key in allowed:
            if key not in value:
                raise ConfigError(f"{where}: required field {key!r} is missing")
    return value


def _number(value, where: str, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or (positive and value <= 0):
        raise ConfigError(f"{where}: {value!r} must be a finite number{' > 0' if positive else ''}")
    return float(value)


def _speeds(value, where: str) -> tuple:
    """The speeds as written (an int stays an int: a case's configuration hash tells 3000 from 3000.0)."""
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{where}: must be a non-empty list of speeds [rev/min]")
    for i, v in enumerate(value):
        _number(v, f"{where}[{i}]")
    return tuple(value)


def _count(value, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{where}: {value!r} must be a positive integer")
    return value


def _grid(value, where: str) -> np.ndarray:
    """``[first, last, step]`` [rev/min] → the speeds first, first + step, …, last."""
    if not isinstance(value, list) or len(value) != 3:
        raise ConfigError(f"{where}: must be [first, last, step] in rev/min")
    first, last, step = (_number(v, f"{where}[{i}]") for i, v in enumerate(value))
    if last <= first:
        raise ConfigError(f"{where}: last ({last:g}) must be above first ({first:g}) rev/min")
    count = int(round((last - first) / step))
    if count < 1 or not math.isclose(first + count * step, last, rel_tol=1e-9):
        raise ConfigError(f"{where}: the step {step:g} rev/min must divide last - first = {last - first:g}")
    return first + step * np.arange(count + 1)


def _ablation(value, where: str, config: dict, runs_document: dict) -> tuple[tuple[float, ...], tuple]:
    value = _mapping(value, where, {"speeds_rpm", "groups"})
    speeds = _speeds(value["speeds_rpm"], f"{where}.speeds_rpm")
    thesis = config["fidelity_table"][runs_document["fidelity"]]["switches"]
    groups, seen = [], set()
    for name, entry in _mapping(value["groups"], f"{where}.groups").items():
        here = f"{where}.groups.{name}"
        entry = _mapping(entry, here, {"runs", "tables", "switches"})
        runs = entry["runs"]
        if not isinstance(runs, list) or not runs:
            raise ConfigError(f"{here}.runs: must be a non-empty list of run names of {RUNS_FILE.name}")
        for run in runs:
            if run not in runs_document["runs"]:
                raise ConfigError(f"{here}.runs: {run!r} is not a run of {RUNS_FILE}; allowed: "
                                  f"{', '.join(runs_document['runs'])}")
        tables = entry["tables"]
        if not isinstance(tables, list) or not tables or any(t not in STATISTICS_TABLES for t in tables):
            raise ConfigError(f"{here}.tables: {tables!r} must list statistics tables "
                              f"({', '.join(map(str, STATISTICS_TABLES))})")
        switches = _mapping(entry["switches"], f"{here}.switches")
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


def _tuning(value, where: str, config: dict) -> tuple:
    value = _mapping(value, where, {"n_speeds", "max_evaluations", "ranges_rpm", "designs"})
    ranges = value["ranges_rpm"]
    if not isinstance(ranges, list) or not ranges:
        raise ConfigError(f"{where}.ranges_rpm: must be a list of [low, high] speed ranges [rev/min]")
    checked_ranges = []
    for i, pair in enumerate(ranges):
        if not isinstance(pair, list) or len(pair) != 2:
            raise ConfigError(f"{where}.ranges_rpm[{i}]: must be [low, high] in rev/min")
        low, high = (_number(v, f"{where}.ranges_rpm[{i}]") for v in pair)
        if not low < high:
            raise ConfigError(f"{where}.ranges_rpm[{i}]: low {low:g} must be below high {high:g} rev/min")
        checked_ranges.append((low, high))
    designs = {}
    for design, bounds in _mapping(value["designs"], f"{where}.designs").items():
        here = f"{where}.designs.{design}"
        if design not in config["design_table"]:
            raise ConfigError(f"{here}: not a design of {config['sources']['designs']}; allowed: "
                              f"{', '.join(sorted(config['design_table']))}")
        parameters = absorber_type(config["design_table"][design]["type"]).PARAMETERS
        checked = {}
        for name, pair in _mapping(bounds, here).items():
            if name not in parameters:
                raise ConfigError(f"{here}: {name!r} is not a parameter of design {design!r}; allowed: "
                                  f"{', '.join(sorted(parameters))}")
            if not isinstance(pair, list) or len(pair) != 2:
                raise ConfigError(f"{here}.{name}: must be [low, high] in {parameters[name].unit}")
            low, high = (_number(v, f"{here}.{name}") for v in pair)
            if not low < high:
                raise ConfigError(f"{here}.{name}: low {low:g} must be below high {high:g} "
                                  f"{parameters[name].unit}")
            checked[name] = (low, high)
        designs[design] = checked
    return (_count(value["n_speeds"], f"{where}.n_speeds"),
            _count(value["max_evaluations"], f"{where}.max_evaluations"), tuple(checked_ranges), designs)


def report_settings_file(config: dict) -> Path:
    """The report settings file of a workflow configuration: its ``report_settings`` (relative to
    the working directory), else the shipped :data:`REPORT_SETTINGS_FILE`."""
    return Path(config.get("report_settings") or REPORT_SETTINGS_FILE)


def load_report_settings(config: dict, path: Path | str | None = None,
                         runs_file: Path | str = RUNS_FILE) -> ReportSettings:
    """Read and validate the report configuration ``path`` (default: the config's
    :func:`report_settings_file`) against the loaded workflow ``config``
    (:func:`thesis_repro.config.loader.load_config`) and the runs file.

    Raises :class:`~thesis_repro.errors.ConfigError` naming the file and the field.
    """
    path = report_settings_file(config) if path is None else path
    source = str(path)
    document = _mapping(read_yaml(Path(path)), source, _TOP_KEYS)
    runs_document = read_yaml(Path(runs_file))
    if not isinstance(runs_document, dict) or "runs" not in runs_document or "fidelity" not in runs_document:
        raise ConfigError(f"{runs_file}: not a runs file (needs 'fidelity' and 'runs')")
    if runs_document["fidelity"] not in config["fidelity_table"]:
        raise ConfigError(f"{runs_file}: fidelity {runs_document['fidelity']!r} is not defined")
    ablation_speeds, groups = _ablation(document["ablation"], f"{source}: ablation", config, runs_document)
    divergence = _mapping(document["elastomer_divergence"], f"{source}: elastomer_divergence", {"speeds_rpm"})
    beyond = _mapping(document["beyond"], f"{source}: beyond",
                      {"modes_rpm", "n_modes", "campbell_rpm", "sweep_rpm", "sweep_max_order"})
    n_speeds, evaluations, ranges, designs = _tuning(document["tuning"], f"{source}: tuning", config)
    reference = _mapping(document["reference_values"], f"{source}: reference_values",
                         {"resonance", "half_order_peak_hz", "free_end_4000_range_in", "psplot_test_hz",
                          "literature"})
    return ReportSettings(
        source=source, ablation_speeds=ablation_speeds, ablation_groups=groups,
        divergence_speeds=_speeds(divergence["speeds_rpm"], f"{source}: elastomer_divergence.speeds_rpm"),
        modes_rpm=_number(beyond["modes_rpm"], f"{source}: beyond.modes_rpm"),
        n_modes=_count(beyond["n_modes"], f"{source}: beyond.n_modes"),
        campbell_rpm=_grid(beyond["campbell_rpm"], f"{source}: beyond.campbell_rpm"),
        sweep_rpm=_grid(beyond["sweep_rpm"], f"{source}: beyond.sweep_rpm"),
        sweep_max_order=_number(beyond["sweep_max_order"], f"{source}: beyond.sweep_max_order"),
        tuning_n_speeds=n_speeds, tuning_max_evaluations=evaluations, tuning_ranges=ranges,
        tuning_designs=designs, reference=reference,
    )
