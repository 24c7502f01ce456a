"""config/published/runs.yaml: its content (from the audit notes), its resolution to result
files, and the validation errors of thesis_repro.reproduction.run_plan."""

from __future__ import annotations

import textwrap

import pytest
import yaml

from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE, STATISTICS_TABLES
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.layout import run_file


@pytest.fixture(scope="module")
def plan(project_config):
    return build_plan(project_config)


def write_runs(tmp_path, text: str):
    path = tmp_path / "runs.yaml"
    path.write_text(textwrap.dedent(text))
    return path


MINIMAL = """
fidelity: thesis
runs:
  free_end:
    as_run: {design: free_end, set: [t_skip=0.9]}
    as_printed: {design: free_end}
tables:
  3: {blocks: {free_end: free_end}}
"""


def runs_with(tmp_path, change) -> str:
    """MINIMAL with ``change(document)`` applied, written to tmp_path."""
    document = yaml.safe_load(MINIMAL)
    change(document)
    return write_runs(tmp_path, yaml.safe_dump(document))


# ---------------------------------------------------------------------------------------------
# The repository's file
# ---------------------------------------------------------------------------------------------


def test_every_published_block_has_a_run(plan):
    blocks = {(c.table, c.design, c.point) for c in load_published() if c.table in STATISTICS_TABLES}
    missing = sorted(b for b in blocks
                     if plan.tables.get(b[0]) is None or plan.tables[b[0]].run_for(b[1], b[2]) is None)
    assert missing == []


def test_free_end_as_run_is_the_late_window(plan):
    at_1500 = plan.resolve("free_end", "as_run", 1500)
    assert at_1500.path == run_file("thesis", "free_end", 1500, "as_run")
    assert plan.variants[at_1500.path].solver["t_skip"] == 0.9
    assert plan.variants[plan.resolve("free_end", "as_run", 5500).path].solver["t_skip"] == 0.8
    at_6000 = plan.resolve("free_end", "as_run", 6000)
    assert at_6000.status == "unreproducible" and "does not fit" in at_6000.reason
    assert plan.resolve("free_end", "as_printed", 1500).path == run_file("thesis", "free_end", 1500)


def test_ideal_1_low_speeds_are_the_plain_ideal_10_runs(plan):
    for rpm in (1500, 2000, 2500):
        assert plan.resolve("ideal_1", "as_run", rpm).path == run_file("thesis", "ideal_10", rpm)
    assert plan.resolve("ideal_1", "as_run", 3000).path == run_file("thesis", "ideal_1", 3000)


def test_ideal_10_and_100_below_3000_are_unreproducible_as_run_only(plan):
    for run in ("ideal_10", "ideal_100"):
        assert plan.resolve(run, "as_run", 2500).status == "unreproducible"
        assert plan.resolve(run, "as_run", 3000).path == run_file("thesis", run, 3000)
        assert plan.resolve(run, "as_printed", 2500).path == run_file("thesis", run, 2500)


def test_elastomers_are_unreproducible_in_both_configurations(plan):
    for kind in ("as_run", "as_printed"):
        resolution = plan.resolve("elastomer_1", kind, 4500)
        assert resolution.status == "unreproducible" and "diverges" in resolution.reason


def test_only_the_free_end_needs_extra_runs_for_the_theoretical_dampers(plan):
    variant_designs = {path.split("/")[2] for path in plan.variants}
    assert variant_designs & {"ideal_1", "ideal_10", "ideal_100"} == set()
    assert len(plan.variant_files("thesis", "free_end")) == 9   # 1500 ... 5500; 6000 does not fit


def test_the_speed_of_a_case_is_not_a_workflow_speed(plan):
    assert plan.resolve("free_end", "as_run", 1234).status == "not_run"


# ---------------------------------------------------------------------------------------------
# Resolution rules
# ---------------------------------------------------------------------------------------------


def test_a_spec_equal_to_the_plain_run_uses_the_plain_file(tmp_path, project_config):
    path = runs_with(tmp_path, lambda d: d["runs"]["free_end"].update(as_run={"design": "free_end",
                                                                              "set": ["t_skip=0.7"]}))
    plan = build_plan(project_config, path)
    assert plan.variants == {}
    assert plan.resolve("free_end", "as_run", 3000).path == run_file("thesis", "free_end", 3000)


def test_identical_specs_of_two_runs_share_one_variant_file(tmp_path, project_config):
    def change(document):
        document["runs"]["copy"] = {"as_run": {"design": "free_end", "set": ["t_skip=0.9"], "variant": "late"},
                                    "as_printed": {"design": "free_end"}}
    plan = build_plan(project_config, runs_with(tmp_path, change))
    assert plan.resolve("copy", "as_run", 2000).path == plan.resolve("free_end", "as_run", 2000).path
    planned = [rpm for rpm in plan.speeds if plan.resolve("copy", "as_run", rpm).status == "planned"]
    assert len(plan.variants) == len(planned) >= 8
    for rpm in set(plan.speeds) - set(planned):  # T_skip 0.9 s cannot fill before 150 revolutions end
        assert "cannot fill" in plan.resolve("copy", "as_run", rpm).reason and rpm >= 5500


def test_a_run_of_an_undefined_design_with_requires_is_pending(tmp_path, project_config):
    def change(document):
        document["runs"]["future"] = {"requires": "magnetic", "as_run": {"design": "magnet_1"},
                                      "as_printed": {"design": "magnet_1"}}
    plan = build_plan(project_config, runs_with(tmp_path, change))
    resolution = plan.resolve("future", "as_run", 3000)
    assert resolution.status == "pending" and "magnetic" in resolution.reason


# ---------------------------------------------------------------------------------------------
# Validation errors: the message names the file, the field and the allowed values
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(extra=1), ["'extra' was unexpected", "allowed: fidelity, runs, tables"]),
    (lambda d: d.pop("tables"), ["'tables' is a required property"]),
    (lambda d: d.update(fidelity="exact"), ["fidelity", "'exact'", "allowed: thesis, corrected"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(design="free_ends"),
     ["runs.free_end.as_run", "'free_ends'", "allowed:", "free_end"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(set=["tskip=0.9"]),
     ["runs.free_end.as_run", "--set tskip", "allowed:", "t_skip"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(set=["t_skip=-1"]), ["runs.free_end.as_run", "t_skip"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(set=["rpm=3000"]), ["cannot be overridden"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(set="t_skip=0.9"), ["set", "a list of KEY=VALUE"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(rpm={"fast": {"set": ["t_skip=0.8"]}}),
     ["rpm.fast", "positive numbers of rev/min"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(rpm={float("inf"): {"set": ["t_skip=0.8"]}}),
     ["rpm.inf", "positive numbers of rev/min"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(rpm={True: {"set": ["t_skip=0.8"]}}),
     ["rpm.True", "positive numbers of rev/min"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(design=" "), ["runs.free_end.as_run.design", "non-empty text"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(rpm={5500: {"skip": 0.8}}),
     ["rpm.5500", "'skip' was unexpected", "allowed: design, note, set, unreproducible"]),
    (lambda d: d["runs"]["free_end"].update(as_run={"unreproducible": "no", "design": "free_end"}),
     ["an unreproducible spec has no design"]),
    (lambda d: d["runs"]["free_end"].pop("as_printed"), ["runs.free_end", "'as_printed' is a required property"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(variant="plain"), ["variant", "'plain'"]),
    (lambda d: d["runs"]["free_end"]["as_run"].update(variant="../x"), ["variant", "'../x'"]),
    (lambda d: d["tables"].update({2: {"blocks": {"free_end": "free_end"}}}),
     ["tables.2", "not a statistics table", "allowed: 3, 4"]),
    (lambda d: d["tables"][3]["blocks"].update(free_end="fre_end"), ["run 'fre_end' is not defined"]),
    (lambda d: d["tables"][3]["blocks"].update(flywheel_9="free_end"), ["'flywheel_9'", "allowed:"]),
    (lambda d: d["tables"][3]["blocks"].update(free_end={10: "free_end"}), ["every mass point (10, 19)"]),
    (lambda d: d["tables"].update({10: {"blocks": {"free_end": "free_end"}}}),
     ["tables.10.increase_over", "peak increases"]),
    (lambda d: d["tables"][3].update(increase_over="free_end"), ["table 3 has no peak increases"]),
])
def test_invalid_runs_file_names_the_field(tmp_path, project_config, change, words):
    path = runs_with(tmp_path, change)
    with pytest.raises(ConfigError) as error:
        build_plan(project_config, path)
    message = str(error.value)
    assert str(path) in message
    for word in words:
        assert word in message


def test_two_configurations_for_one_variant_file_are_rejected(tmp_path, project_config):
    def change(document):
        document["runs"]["other"] = {"as_run": {"design": "free_end", "set": ["t_skip=0.8"]},
                                     "as_printed": {"design": "free_end"}}
    with pytest.raises(ConfigError, match="would hold two different configurations"):
        build_plan(project_config, runs_with(tmp_path, change))


def test_a_design_of_the_wrong_type_for_requires_is_rejected(tmp_path, project_config):
    def change(document):
        document["runs"]["free_end"]["requires"] = "flywheel"
    with pytest.raises(ConfigError, match="of type 'theoretical_damper', but the run requires 'flywheel'"):
        build_plan(project_config, runs_with(tmp_path, change))


def test_a_missing_or_broken_file_is_a_config_error(tmp_path, project_config):
    with pytest.raises(ConfigError, match="not found"):
        build_plan(project_config, tmp_path / "none.yaml")
    with pytest.raises(ConfigError, match="YAML syntax error"):
        build_plan(project_config, write_runs(tmp_path, "runs: [unclosed"))


def test_the_repository_file_is_the_default(project_config):
    assert build_plan(project_config).source == str(RUNS_FILE)


def test_describe_lists_the_configuration_by_speed(plan):
    text = plan.describe("free_end", "as_run")
    assert text.startswith("free_end --set t_skip=0.9 (1500–5000); "
                           "free_end --set t_skip=0.9 --set t_skip=0.8 (5500); [unreproducible] (6000)")
    assert plan.describe("ideal_1", "as_run").startswith("ideal_10 (1500–2500); ideal_1 (3000–6000)")


# ---------------------------------------------------------------------------------------------
# Runs the workflow does not simulate: skipped with one line, not refused
# ---------------------------------------------------------------------------------------------


def test_a_corrected_only_workflow_skips_every_thesis_run(project_config):
    """fidelities: [corrected] is not refused: every published (thesis) run is not_run, with the reason."""
    config = project_config.replace(fidelities=["corrected"])
    plan = build_plan(config)
    assert plan.variants == {}
    resolution = plan.resolve("free_end", "as_run", 3000)
    assert resolution.status == "not_run"
    assert "fidelity 'thesis' is not run by the workflow" in resolution.reason
    line = plan.skipped_line()
    assert "\n" not in line and "every published run skipped" in line and "corrected" in line


def test_runs_of_designs_the_workflow_does_not_run_are_skipped_with_one_line(project_config):
    config = project_config.replace(designs=["free_end", "flywheel_1"])
    plan = build_plan(config)
    assert plan.resolve("ideal_10", "as_run", 3000).status == "not_selected"
    assert plan.resolve("free_end", "as_run", 3000).status == "planned"
    line = plan.skipped_line()
    assert "\n" not in line and "ideal_10" in line and "roller_1" in line and "free_end" not in line


def test_the_full_workflow_skips_nothing(plan):
    """Negative control: the shipped configuration runs every published run's design."""
    assert plan.skipped == "" and plan.skipped_line() is None
