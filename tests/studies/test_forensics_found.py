"""Every configuration the forensic search found (issue 16) reproduces its block when rerun
from config/published/runs.yaml alone.

A found configuration is an as-run spec whose per-speed note names the forensic search. For one
speed of each, the case is rebuilt from the runs file (run plan), simulated, tabulated and
compared with the published cells of its block by the diff; every cell must be within the
diff's tolerance. Negative control: the same speed with the listing's plain configuration of the
block (its as-printed spec) is outside it.
"""

from __future__ import annotations

import pytest

from thesis_repro.config.loader import load_config, read_yaml
from thesis_repro.execution import run_cases
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE

MARK = "forensic search"


def found_configurations() -> list[tuple[str, int]]:
    """(run, rpm) of every as-run speed the forensic search found (first such speed per run)."""
    found = []
    for run, entry in read_yaml(RUNS_FILE)["runs"].items():
        spec = entry["as_run"]
        speeds = [rpm for rpm, change in (spec.get("rpm") or {}).items()
                  if MARK in str(change.get("note", "")) and "unreproducible" not in change]
        if speeds:
            found.append((run, speeds[0]))
    return found


def _diff_at(config, plan_config, kind, run, rpm, results):
    from thesis_repro.reproduction.run_plan.resolution import build_plan
    plan = build_plan(plan_config)
    resolution = plan.resolve(run, kind, rpm)
    assert resolution.status == "planned", resolution
    case = plan.variants.get(resolution.path)
    if case is None:
        from thesis_repro.config.case import apply_overrides, case_config
        case = apply_overrides(case_config(plan_config, resolution.design, rpm, plan.fidelity),
                               list(resolution.overrides))
    run_cases([case], [results / resolution.path], records=True)
    write_tables(results, plan.fidelity, {resolution.path_design: [resolution.path]})
    diff = compute_diff(plan_config, results, plan=plan)
    return [d for d in diff.cells if d.run == run and d.cell.rpm == rpm and d.cell.value is not None
            and d.comparison(kind).status != "missing"]


@pytest.mark.parametrize("run, rpm", found_configurations())
def test_found_configuration_reproduces_its_block(tmp_path, run, rpm):
    config = load_config(None)
    restricted = config.replace(speeds_rpm=[r for r in config.speeds_rpm if r == rpm])
    cells = _diff_at(config, restricted, "as_run", run, rpm, tmp_path / "as_run")
    assert cells, f"no published cells of {run} at {rpm} rev/min"
    assert all(d.as_run.status == "ok" for d in cells if d.flag not in ("typo", "inconsistent")), \
        [(d.cell.table, d.cell.statistic, d.cell.point, d.as_run.status, d.as_run.rel_error) for d in cells]
    # negative control: the block's printed configuration at the same speed does not reproduce it
    printed = _diff_at(config, restricted, "as_printed", run, rpm, tmp_path / "as_printed")
    assert any(d.as_printed.status == "outside" for d in printed)
