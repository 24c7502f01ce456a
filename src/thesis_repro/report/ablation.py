"""Ablation of the thesis quirks: the table error with one switch turned off.

For a switch of an ablation group (``config/report.yaml``, :mod:`.settings`) the runs file
(``config/published/runs.yaml``) is rewritten so that the *as-run* spec of each of the
group's runs gets ``--set SWITCH=VALUE``; every other spec is left out (``unreproducible:
...``). The workflow configuration is restricted to the group's designs and the ablation
speeds; a group whose designs or speeds the workflow does not run is not ablated
(:func:`ablated_switches`). Then :func:`thesis_repro.runs.build_plan` resolves it (each case becomes a variant),
:func:`thesis_repro.runner.run_cases` simulates the cases, :func:`thesis_repro.tables.write_tables`
gathers them and :func:`thesis_repro.diff.compute_diff` compares them with the published
tables — the same code as the workflow's own diff.

Layout under ``{results}/ablation/{switch}/``: ``runs.yaml`` (the rewritten runs file),
``runs/…`` (case files with their run records, a diverged case a record only) and ``tables/…``
(as in ``results/``), ``diff.json`` (:meth:`Diff.to_json`).
The baseline with every switch on is the same restricted diff over the workflow's results
(:func:`baseline_diff`).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import yaml

from ..config import ConfigError, read_yaml
from ..diff import Diff, compute_diff
from ..io import write_text_atomic
from ..runs import RUNS_FILE, RunPlan, build_plan
from ..tables import write_tables
from .settings import AblationGroup, ReportSettings

#: Reason given to the specs an ablation leaves out.
LEFT_OUT = "not simulated by this ablation (only the as-run specs of its group's runs are)"


def override_text(value) -> str:
    """``--set`` text of a switch value (``false``, ``velocity``, ``2.0``)."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def group_designs(config: dict, runs_document: dict, group: AblationGroup) -> list[str]:
    """The designs of the as-run specs of ``group``'s runs (defined in the designs file)."""
    designs = []
    for run in group.runs:
        spec = runs_document["runs"][run]["as_run"]
        named = [spec.get("design")] + [change.get("design") for change in (spec.get("rpm") or {}).values()]
        designs += [d for d in named if d and d in config["design_table"] and d not in designs]
    return designs


def ablation_speeds(config: dict, settings: ReportSettings) -> list:
    """The ablation speeds the workflow also runs (the baseline is the workflow's own runs),
    as the workflow writes them (a case's hash tells 3000 from 3000.0)."""
    return [r for r in config["speeds_rpm"] if r in settings.ablation_speeds]


def ablated_switches(config: dict, settings: ReportSettings, runs_file: Path | str = RUNS_FILE) -> list[str]:
    """The switches whose group the workflow can ablate: every design of the group's runs is
    among the workflow's designs, and some ablation speed among its speeds."""
    if not ablation_speeds(config, settings):
        return []
    runs_document = read_yaml(Path(runs_file))
    return [switch for switch, group in settings.ablation_switches.items()
            if set(group_designs(config, runs_document, group)) <= set(config["designs"])]


def ablation_config(config: dict, settings: ReportSettings, group: AblationGroup, runs_document: dict) -> dict:
    """The workflow configuration restricted to ``group``'s designs and the ablation speeds."""
    return {**config, "designs": group_designs(config, runs_document, group),
            "speeds_rpm": ablation_speeds(config, settings)}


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


def ablation_directory(results_dir: Path | str, switch: str) -> Path:
    """``{results}/ablation/{switch}``."""
    return Path(results_dir) / "ablation" / switch


def ablation_plan(config: dict, settings: ReportSettings, switch: str, results_dir: Path | str,
                  runs_file: Path | str = RUNS_FILE) -> tuple[dict, RunPlan]:
    """Write the rewritten runs file of ``switch`` and resolve it: (restricted config, plan)."""
    allowed = ablated_switches(config, settings, runs_file)
    if switch not in allowed:
        raise ConfigError(f"switch {switch!r} is not ablated for this workflow ({settings.source}, its designs "
                          f"and speeds); allowed: {', '.join(allowed) or 'none'}")
    group = settings.ablation_switches[switch]
    runs_document = read_yaml(Path(runs_file))
    path = ablation_directory(results_dir, switch) / "runs.yaml"
    write_text_atomic(yaml.safe_dump(ablation_runs_document(runs_document, group, switch), sort_keys=False), path)
    restricted = ablation_config(config, settings, group, runs_document)
    return restricted, build_plan(restricted, path)


def run_ablation(config: dict, settings: ReportSettings, switch: str, results_dir: Path | str, log=None,
                 store=None) -> Path:
    """Simulate, tabulate and diff the ablation of ``switch``; returns its ``diff.json``."""
    from ..runner import run_cases

    root = ablation_directory(results_dir, switch)
    restricted, plan = ablation_plan(config, settings, switch, results_dir)
    paths = list(plan.variants)
    run_cases([plan.variants[p] for p in paths], [root / p for p in paths], log=log, store=store, records=True)
    by_design: dict[str, list[str]] = {}
    for path in paths:
        by_design.setdefault(path.split("/")[2], []).append(path)
    write_tables(root, plan.fidelity, by_design)
    group = settings.ablation_switches[switch]
    diff = compute_diff(restricted, root, plan.source, tables=list(group.tables), plan=plan)
    return write_text_atomic(diff.to_json(), root / "diff.json")


def baseline_diff(config: dict, settings: ReportSettings, group: AblationGroup, results_dir: Path | str,
                  runs_file: Path | str = RUNS_FILE) -> Diff:
    """The diff of ``group``'s tables at the ablation speeds over the workflow's own results
    (every switch as the thesis fidelity has it)."""
    restricted = ablation_config(config, settings, group, read_yaml(Path(runs_file)))
    plan = build_plan(restricted, runs_file)
    return compute_diff(restricted, results_dir, runs_file, tables=list(group.tables), plan=plan)


def read_ablation(results_dir: Path | str, switch: str) -> dict | None:
    """The ``diff.json`` of ``switch``'s ablation, or None if it has not been computed."""
    path = ablation_directory(results_dir, switch) / "diff.json"
    return json.loads(path.read_text()) if path.is_file() else None
