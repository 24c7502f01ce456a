"""A small, real results set for the report tests, built once per session in a temporary folder.

Three designs (free end, Ideal Damper = 100, Elastomer Design 1) at 4000 and 4500 rev/min,
both fidelities, the variants of the published run plan, the per-design tables and the diff —
by calling thesis_repro's functions as the workflow's jobs do — plus the report's own data:
a one-switch, one-speed ablation (and a flywheel switch the workflow cannot ablate: it does not
run the flywheel), the elastomer divergence evidence and the beyond-the-thesis
files on small speed grids (the tuning is left out: the report must say it is not computed).
The printed elastomer program diverges, so its thesis-fidelity cases have status-only case files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from helpers import REPO_ROOT
from thesis_repro.config.loader import load_config
from thesis_repro.execution import prepare_cases, run_cases
from thesis_repro.frequency.steady_state import sweep
from thesis_repro.report.build import build_report
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.files import write_diff_reports
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.layout import Layout, run_file
from thesis_repro.storage.netcdf import write_atomic
from thesis_repro.storage.tracking import Store
from thesis_repro.studies.ablation import ablation_plan, write_ablation_diff
from thesis_repro.studies.beyond_thesis import agreement_dataset, campbell_dataset, modes_dataset
from thesis_repro.studies.elastomer_divergence import write_divergence_evidence
from thesis_repro.studies.settings import load_report_settings

DESIGNS = ["free_end", "ideal_100", "elastomer_1"]
SPEEDS = [4000, 4500]
ABLATED = "firing"

_BUILT: dict[str, SmallResults] = {}


class SmallResults:
    """Paths of the small results set: ``root`` (the folder), ``results``, ``config_file``,
    ``settings_file``, ``report`` (the built page) and the loaded ``config``."""

    def __init__(self, root: Path):
        self.root = root
        self.results = root / "results"
        self.config_file = root / "config.yaml"
        self.settings_file = root / "report.yaml"
        self.report = root / "reports" / "index.html"
        self.config = None


def _write_configs(small: SmallResults) -> None:
    config = yaml.safe_load((REPO_ROOT / "config" / "config.yaml").read_text())
    config.update(designs=DESIGNS, speeds_rpm=SPEEDS, results_dir=str(small.results))
    small.config_file.write_text(yaml.safe_dump(config))
    settings = yaml.safe_load((REPO_ROOT / "config" / "report.yaml").read_text())
    settings["ablation"] = {"speeds_rpm": [4000], "groups": {
        "core": {"runs": ["free_end"], "tables": [3], "switches": {ABLATED: "text"}},
        "flywheel": {"runs": ["flywheel_2"], "tables": [4], "switches": {"flywheel_integer_dimensions": False}}}}
    settings["elastomer_divergence"]["speeds_rpm"] = [4000]
    small.settings_file.write_text(yaml.safe_dump(settings))


def _simulate(small: SmallResults, config: dict, store: Store) -> None:
    plan = build_plan(config)
    files = {fidelity: {} for fidelity in config.fidelities}
    for fidelity in config.fidelities:
        for design in DESIGNS:
            outputs = [small.results / run_file(fidelity, design, rpm) for rpm in SPEEDS]
            run_cases(prepare_cases(config, design, fidelity, SPEEDS), outputs, store=store, records=True)
            files[fidelity][design] = [run_file(fidelity, design, rpm) for rpm in SPEEDS]
    for path, case in plan.variants.items():
        run_cases([case], [small.results / path], store=store, records=True)
    for fidelity, by_design in files.items():
        write_tables(small.results, fidelity,
                     {d: paths + plan.variant_files(fidelity, d) for d, paths in by_design.items()})
    write_diff_reports(compute_diff(config, small.results, plan=plan), small.results / "diff.md",
                       small.results / "diff.json")


def _report_data(small: SmallResults, config: dict, store: Store) -> None:
    settings = load_report_settings(config, small.settings_file)
    _, ablation, _ = ablation_plan(config, settings, ABLATED)
    root = Layout(small.results).ablation(ABLATED)
    run_cases(list(ablation.variants.values()), [root.path(path) for path in ablation.variants], store=store,
              records=True)
    write_ablation_diff(config, settings, ABLATED, small.results)
    write_divergence_evidence(config, settings.divergence_speeds,
                              small.results / "findings" / "elastomer_divergence.json")
    beyond = small.results / "beyond"
    write_atomic(modes_dataset(config, DESIGNS, 4000, 4), beyond / "modes.nc")
    write_atomic(campbell_dataset(config, DESIGNS, np.array([1500.0, 3000.0, 4500.0, 6000.0]), 4),
                 beyond / "campbell.nc")
    write_atomic(agreement_dataset(config, small.results, DESIGNS), beyond / "agreement.nc")
    write_atomic(sweep(config, "free_end", [1500.0, 3000.0, 4500.0, 6000.0], max_order=6.0),
                 beyond / "sweep" / "free_end.nc")


def small_results(tmp_path_factory) -> SmallResults:
    """The small results set with its report (built once per session)."""
    if "small" not in _BUILT:
        small = SmallResults(tmp_path_factory.mktemp("report"))
        _write_configs(small)
        config = load_config(small.config_file)
        store = Store(small.results / "tracking.sqlite")
        _simulate(small, config, store)
        _report_data(small, config, store)
        build_report(config, small.results, small.report, small.settings_file)
        small.config = config
        _BUILT["small"] = small
    return _BUILT["small"]
