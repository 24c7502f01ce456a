"""The forensic search (issue 16): declared spaces, their validation, trajectory grouping, and
the ranking of candidates by the diff's measure (a diverged candidate is a result, ranked last)."""

from __future__ import annotations

import csv
import json
import textwrap

import pytest

from thesis_repro.config.loader import SCHEMA_DIR, read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.report.forensics import forensics_section
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.studies.forensics.cases import baseline_files, case_jobs, run_forensic_cases
from thesis_repro.studies.forensics.loading import load_spaces
from thesis_repro.studies.forensics.ranking import read_forensics, write_forensics
from thesis_repro.studies.forensics.space import FORENSICS_DIR, WINDOW_KEYS


def _space(directory, text: str):
    directory.mkdir(exist_ok=True)
    (directory / "space.yaml").write_text(textwrap.dedent(text))
    return directory


SMALL = """
    block: elastomer_1
    speeds_rpm: [4500]
    design: elastomer_1
    description: two candidates of the printed listing
    windows:
      - {t_skip: 0.7}
      - {t_skip: 0.9}
    candidates:
      - name: moduli
        together:
          - - {Gp: 2.0, Gpp: 1.6}
            - {Gp: 290.08, Gpp: 232.064}
"""


def test_shipped_spaces_cover_every_unexplained_block(project_config):
    plan = build_plan(project_config)
    spaces = load_spaces(project_config, runs=list(plan.titles))
    assert {s.block for s in spaces} == {"ideal_10", "ideal_100", "elastomer_1", "elastomer_2"}
    for space in spaces:
        for rpm in space.speeds:  # every searched speed is one the runs file cannot reproduce today
            assert plan.resolve(space.block, "as_run", rpm).status == "unreproducible", (space.block, rpm)
    total = sum(s.size for s in spaces)
    assert 500 < total < 3000  # "a few thousand cases at most"


def test_product_and_windows_multiply(project_config, tmp_path):
    (space,) = load_spaces(project_config, _space(tmp_path / "s", SMALL))
    assert len(space.candidates) == 4 and space.size == 4
    assert len({c.id for c in space.candidates}) == 4
    # window-only variants share their trajectory, different moduli do not
    assert len({c.trajectory for c in space.candidates}) == 2
    (job,) = case_jobs([space])
    by_trajectory = [next(c.trajectory for c in space.candidates if c.id in path) for path in job]
    assert by_trajectory == sorted(by_trajectory, key=by_trajectory.index)  # adjacent


@pytest.mark.parametrize("old, new", [
    ("speeds_rpm: [4500]", "speeds_rpm: [4750]"),                       # a speed the workflow does not run
    ("design: elastomer_1", "design: nonexistent"),                     # an unknown design
    ("      - name: moduli\n", "      - name: moduli\n        set: {not_a_switch: [1]}\n"),  # unknown key
    ("      - name: moduli\n", "      - name: moduli\n        set: {t_skip: [0.8]}\n"),      # window as physics
    ("      - {t_skip: 0.9}", "      - {bdamp: 3}"),                      # physics as a window
    ("    block: elastomer_1\n", "    block: elastomer_1\n    colour: red\n"),             # unknown field
    ("speeds_rpm: [4500]", "speeds_rpm: [true]"),                       # a bool is not a speed
    ("      - name: moduli\n", "      - name: moduli\n        set: {bdamp: []}\n"),      # no values
    ("      - name: moduli\n", "      - name: ' '\n"),                   # a blank name
    ("    block: elastomer_1\n", "    block: elastomer_1\n    cases_per_job: 0\n"),     # not a positive count
    ("    block: elastomer_1\n", "    block: elastomer_1\n    cases_per_job: true\n"),  # a bool is not a count
])
def test_bad_space_is_refused_naming_the_field(project_config, tmp_path, old, new):
    assert old in SMALL
    with pytest.raises(ConfigError) as error:
        load_spaces(project_config, _space(tmp_path / "s", SMALL.replace(old, new, 1)), runs=["elastomer_1"])
    assert "space.yaml" in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize("old, new, words", [
    ("      - {t_skip: 0.9}", "      - {bdamp: 3}",
     ["windows.1.bdamp", "is not one of ['t_skip', 'window', 'revolutions']"]),
    ("    block: elastomer_1\n", "    block: elastomer_1\n    colour: red\n",
     ["'colour' was unexpected", "allowed: block, candidates, cases_per_job, description, design"]),
    ("      - name: moduli\n", "      - name: moduli\n        set: {t_skip: [0.8]}\n",
     ["candidates.0.set", "'t_skip' changes only the output window"]),
])
def test_a_refusal_names_the_field_and_the_allowed_values(project_config, tmp_path, old, new, words):
    with pytest.raises(ConfigError) as error:
        load_spaces(project_config, _space(tmp_path / "s", SMALL.replace(old, new, 1)), runs=["elastomer_1"])
    for word in words:
        assert word in str(error.value)


def test_the_schema_knows_the_window_keys():
    schema = read_yaml(SCHEMA_DIR / "forensics.schema.yaml")
    assert tuple(schema["$defs"]["window"]["propertyNames"]["enum"]) == WINDOW_KEYS


def test_the_small_space_itself_is_accepted(project_config, tmp_path):  # control for the refusals above
    assert load_spaces(project_config, _space(tmp_path / "s", SMALL), runs=["elastomer_1"])


def test_unknown_block_is_refused(project_config, tmp_path):
    with pytest.raises(ConfigError, match="block: 'elastomer_9' is not a run"):
        load_spaces(project_config, _space(tmp_path / "s", SMALL.replace("block: elastomer_1", "block: elastomer_9")),
                    runs=["elastomer_1"])


def test_window_keys_are_not_trajectory_settings():
    # a window key changes where the run stops, not its state: never physics of the search
    assert set(WINDOW_KEYS) == {"t_skip", "window", "revolutions"}


def test_diverged_candidates_are_recorded_and_ranked_last(project_config, tmp_path):
    """The printed elastomer listing diverges within steps (cheap): every candidate of the small
    space is a diverged result, and the summary says so. Negative control: the baseline free-end
    run the Table 6 increases need is computed and finite."""
    spaces = load_spaces(project_config, _space(tmp_path / "s", SMALL))
    config = project_config.replace(forensics_spaces=str(tmp_path / "s"))
    jobs = case_jobs(spaces, extra=baseline_files(config, spaces))
    paths = [p for job in jobs for p in job]
    run_forensic_cases(config, spaces, tmp_path, paths)
    write_forensics(config, spaces, tmp_path)
    summary = read_forensics(tmp_path)
    entry = summary["blocks"]["elastomer_1"]
    assert entry["space_size"] == 4 and entry["ran"] == 4
    ranking = list(csv.DictReader((tmp_path / "forensics" / "elastomer_1.csv").open()))
    assert [int(r["rank"]) for r in ranking] == [1, 2, 3, 4]
    statuses = [r["status"] for r in ranking]
    assert statuses == sorted(statuses, key=lambda s: s == "diverged")  # diverged last
    assert entry["diverged"] == statuses.count("diverged")
    assert entry["reproduces"] is False
    assert all(r["reproduces"] == "False" for r in ranking if r["status"] == "diverged")
    # the cells of the block: Table 5 (4 statistics) and Table 6 (peaks, its increases) at 4500 rev/min
    assert entry["cells"] > 4
    baseline = tmp_path / "forensics" / "runs" / "thesis" / "free_end" / "as_run" / "4500.json"
    assert json.loads(baseline.read_text())["status"] == "ok"
    # the report's findings read these files: one subsection per block, a plain statement
    section = forensics_section(tmp_path)
    (block,) = section.subsections
    statement = " ".join(b.html for b in block.blocks if hasattr(b, "html"))
    assert "Not found" in statement and "4 candidates" in statement


def test_report_says_not_run_without_the_search(tmp_path):
    section = forensics_section(tmp_path)
    assert not section.subsections and "Not run" in section.blocks[0].html


def test_not_run_candidates_are_counted(project_config, tmp_path):
    spaces = load_spaces(project_config, _space(tmp_path / "s", SMALL))
    write_forensics(project_config, spaces, tmp_path)
    entry = read_forensics(tmp_path)["blocks"]["elastomer_1"]
    assert entry["ran"] == 0 and entry["not_run"] == 4 and entry["reproduces"] is False


def test_shipped_spaces_live_in_the_defaults():
    assert sorted(p.name for p in FORENSICS_DIR.glob("*.yaml")) == [
        "elastomer_1.yaml", "elastomer_2.yaml", "ideal_10.yaml", "ideal_100.yaml"]


def test_every_searched_block_says_what_was_searched(project_config):
    """A block the search did not reproduce stays unreproducible, its reason naming the space file
    and its size (from the declared spaces, so the reason cannot fall behind a changed space)."""
    plan = build_plan(project_config)
    for space in load_spaces(project_config, runs=list(plan.titles)):
        for rpm in space.speeds:
            resolution = plan.resolve(space.block, "as_run", rpm)
            assert resolution.status == "unreproducible"
            expected = f"config/forensics/{space.block}.yaml: {len(space.candidates)} candidates, {space.size} cases"
            assert expected in resolution.reason, (space.block, rpm, resolution.reason)
