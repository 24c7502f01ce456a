"""Ablation of the thesis quirks: the table error with one switch turned off.

For a switch of an ablation group (``config/report.yaml``, :mod:`.settings`) the runs file
(``config/published/runs.yaml``) is rewritten so that the *as-run* spec of each of the
group's runs gets ``--set SWITCH=VALUE``; every other spec is left out (``unreproducible:
...``). The workflow configuration is restricted to the group's designs and the ablation
speeds; a group whose designs or speeds the workflow does not run is not ablated
(:func:`ablated_switches`). Then :func:`thesis_repro.reproduction.run_plan.build_plan` resolves it
(each case becomes a variant). The workflow simulates the cases as ordinary jobs, batched with
its other cases of the same fidelity and speed (:mod:`thesis_repro.scheduling`: one NetCDF file
and run record per case, so a rerun resumes), then :func:`write_ablation_diff` gathers them
(:func:`thesis_repro.reproduction.band_tables.write_tables`) and compares them with the published
tables (:func:`thesis_repro.reproduction.diff.compute_diff`) — the same code as the workflow's own diff.

Layout under ``{results}/ablation/{switch}/`` (:meth:`thesis_repro.storage.layout.Layout.ablation`,
itself laid out as a results directory): ``runs.yaml`` (the rewritten runs file), ``runs/…``
(case files with their run records) and ``tables/…`` (as in ``results/``), ``diff.json``
(:func:`~thesis_repro.reproduction.diff.json_document.diff_json`).
The baseline with every switch on is the same restricted diff over the workflow's results
(:func:`baseline_diff`).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import yaml

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import Diff, compute_diff
from thesis_repro.reproduction.diff.json_document import diff_json
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE, RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import Layout
from thesis_repro.studies.settings import AblationGroup, ReportSettings

#: Reason given to the specs an ablation leaves out.
LEFT_OUT = "not simulated by this ablation (only the as-run specs of its group's runs are)"


def override_text(value) -> str:
    """``--set`` text of a switch value (``false``, ``velocity``, ``2.0``)."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def group_designs(config: Config, runs_document: dict, group: AblationGroup) -> list[str]:
    """The designs of the as-run specs of ``group``'s runs (defined in the designs file)."""
    designs = []
    for run in group.runs:
        spec = runs_document["runs"][run]["as_run"]
        named = [spec.get("design")] + [change.get("design") for change in (spec.get("rpm") or {}).values()]
        designs += [d for d in named if d and d in config.design_table and d not in designs]
    return designs


def ablation_speeds(config: Config, settings: ReportSettings) -> list:
    """The ablation speeds the workflow also runs (the baseline is the workflow's own runs),
    as the workflow writes them (a case's hash tells 3000 from 3000.0)."""
    return [r for r in config.speeds_rpm if r in settings.ablation_speeds]


def ablated_switches(config: Config, settings: ReportSettings, runs_file: Path | str = RUNS_FILE) -> list[str]:
    """The switches whose group the workflow can ablate: the runs file's fidelity is among the
    workflow's fidelities, every design of the group's runs among its designs, and some
    ablation speed among its speeds."""
    if not ablation_speeds(config, settings):
        return []
    runs_document = read_yaml(Path(runs_file))
    if runs_document["fidelity"] not in config.fidelities:
        return []
    return [switch for switch, group in settings.ablation_switches.items()
            if set(group_designs(config, runs_document, group)) <= set(config.designs)]


def ablation_config(config: Config, settings: ReportSettings, group: AblationGroup, runs_document: dict) -> Config:
    """The workflow configuration restricted to ``group``'s designs and the ablation speeds."""
    return config.replace(designs=group_designs(config, runs_document, group),
                          speeds_rpm=ablation_speeds(config, settings))


def ablation_runs_document(runs_document: dict, group: AblationGroup, switch: str) -> dict:
    """The runs document with ``switch`` turned to its ablation value in the as-run specs of
    ``group``'s runs and every other spec left out."""
    document = copy.deepcopy(runs_document)
    assignment = f"{switch}={override_text(group.switches[switch])}"
    for name, entry in document["runs"].items():
        entry["as_printed"] = {"unreproducible": LEFT_OUT}
        spec = entry["as_run"]
        if name in group.runs and "design" in spec:
            spec["set"] = [*(spec.get("set") or []), assignment]
        elif name not in group.runs:
            entry["as_run"] = {"unreproducible": LEFT_OUT}
    return document


def ablation_plan(config: Config, settings: ReportSettings, switch: str,
                  runs_file: Path | str = RUNS_FILE) -> tuple[dict, RunPlan, dict]:
    """The ablation of ``switch``: (restricted config, resolved plan, rewritten runs document).

    Built in memory (the workflow builds it when it is parsed, to name every case file of the
    ablation as a job output); the plan's source is ``{results}/ablation/{switch}/runs.yaml``,
    which :func:`write_ablation_diff` writes beside the diff.
    """
    allowed = ablated_switches(config, settings, runs_file)
    if switch not in allowed:
        raise ConfigError(f"switch {switch!r} is not ablated for this workflow ({settings.source}, its designs "
                          f"and speeds); allowed: {', '.join(allowed) or 'none'}")
    group = settings.ablation_switches[switch]
    runs_document = read_yaml(Path(runs_file))
    document = ablation_runs_document(runs_document, group, switch)
    restricted = ablation_config(config, settings, group, runs_document)
    source = Layout(config.results_dir).ablation(switch).runs_file
    return restricted, build_plan(restricted, source, document), document


def ablation_files_by_design(plan: RunPlan) -> dict[str, list[str]]:
    """The case files of an ablation's ``plan`` by design (relative to its directory): one table each."""
    by_design: dict[str, list[str]] = {}
    for path in plan.variants:
        by_design.setdefault(path.split("/")[2], []).append(path)
    return by_design


def write_ablation_diff(config: Config, settings: ReportSettings, switch: str, results_dir: Path | str) -> Path:
    """Tabulate the simulated cases of ``switch``'s ablation and diff them against the published
    tables: ``runs.yaml``, ``tables/…`` and ``diff.json`` under its directory; returns the diff's path."""
    restricted, plan, document = ablation_plan(config, settings, switch)
    ablation = Layout(results_dir).ablation(switch)
    write_text_atomic(yaml.safe_dump(document, sort_keys=False), ablation.runs_file)
    write_tables(ablation.results_dir, plan.fidelity, ablation_files_by_design(plan))
    group = settings.ablation_switches[switch]
    diff = compute_diff(restricted, ablation.results_dir, plan.source, tables=list(group.tables), plan=plan)
    return write_text_atomic(diff_json(diff), ablation.diff_json)


def baseline_diff(config: Config, settings: ReportSettings, group: AblationGroup, results_dir: Path | str,
                  runs_file: Path | str = RUNS_FILE) -> Diff:
    """The diff of ``group``'s tables at the ablation speeds over the workflow's own results
    (every switch as the thesis fidelity has it)."""
    restricted = ablation_config(config, settings, group, read_yaml(Path(runs_file)))
    plan = build_plan(restricted, runs_file)
    return compute_diff(restricted, results_dir, runs_file, tables=list(group.tables), plan=plan)


def read_ablation(results_dir: Path | str, switch: str) -> dict | None:
    """The ``diff.json`` of ``switch``'s ablation, or None if it has not been computed."""
    path = Layout(results_dir).ablation(switch).diff_json
    return json.loads(path.read_text()) if path.is_file() else None
