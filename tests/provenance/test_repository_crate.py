"""The repository's Workflow RO-Crate (ro-crate-metadata.json at the root): in step with the
checkout (``thesis-repro repository-crate --check``), and valid for roc-validator at REQUIRED
and RECOMMENDED level for every profile it declares, offline (provenance_validation)."""

from __future__ import annotations

import shutil

from provenance_validation import EVERY_LEVEL, declared_profiles, issues, metadata_of

from thesis_repro.cli.main import main
from thesis_repro.provenance import project
from thesis_repro.provenance.repository_crate import repository_metadata, stale_repository_crate


def test_the_repository_crate_is_in_step_with_the_checkout(capsys):
    assert not stale_repository_crate(), "run `thesis-repro repository-crate` and commit ro-crate-metadata.json"
    assert main(["repository-crate", "--check"]) == 0
    assert "in step" in capsys.readouterr().out


def test_a_new_rule_file_makes_it_stale(tmp_path):
    for name in ("Snakefile", "README.md", "CITATION.cff", "LICENSE", "requirements.lock", "pyproject.toml",
                 project.METADATA_FILE):
        shutil.copy(project.REPOSITORY_ROOT / name, tmp_path / name)
    shutil.copytree(project.REPOSITORY_ROOT / "workflow", tmp_path / "workflow",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(project.REPOSITORY_ROOT / "config", tmp_path / "config")
    assert not stale_repository_crate(tmp_path)
    (tmp_path / "workflow" / "rules" / "new.smk").write_text("rule new:\n    output: 'x'\n")
    assert stale_repository_crate(tmp_path)
    ids = {entity["@id"] for entity in repository_metadata(tmp_path)["@graph"]}
    assert "/".join(("workflow", "rules", "new.smk")) in ids  # (not a path of the repository)


def test_it_describes_the_workflow_its_parameters_license_authors_and_the_thesis():
    graph = {e["@id"]: e for e in metadata_of(project.REPOSITORY_ROOT)["@graph"]}
    root = graph["./"]
    workflow = graph[root["mainEntity"]["@id"]]
    assert workflow["@id"] == "Snakefile" and "ComputationalWorkflow" in workflow["@type"]
    assert graph[workflow["programmingLanguage"]["@id"]]["name"] == "Snakemake"
    rules = sorted(p.relative_to(project.REPOSITORY_ROOT).as_posix()
                   for p in (project.REPOSITORY_ROOT / "workflow" / "rules").glob("*.smk"))
    assert rules and all(rule in graph for rule in rules)
    parameters = [graph[p["@id"]] for p in workflow["input"]]
    assert {graph[p["@id"]]["defaultValue"] for p in workflow["input"]} >= {"config/config.yaml",
                                                                           "config/fidelities.yaml"}
    assert all(p["@type"] == "FormalParameter" for p in parameters)
    assert root["license"]["@id"] == project.LICENSE_ID and graph[root["author"]["@id"]]["@type"] == "Organization"
    assert "Pope" in graph[graph[root["citation"]["@id"]]["author"]["@id"]]["name"]


def test_roc_validator_accepts_it_with_zero_issues(validator_cache):
    profiles = declared_profiles(metadata_of(project.REPOSITORY_ROOT))
    assert profiles == ["ro-crate-1.1", "workflow-ro-crate-1.0"]
    for profile in profiles:  # at RECOMMENDED: the REQUIRED checks with them (provenance_validation.EVERY_LEVEL)
        assert issues(project.REPOSITORY_ROOT, profile, EVERY_LEVEL, validator_cache) == [], profile
