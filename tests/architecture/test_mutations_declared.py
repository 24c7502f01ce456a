"""Every declared mutation (mutation/mutations.yaml) still applies to the source: its text occurs
exactly once in its file, so a refactor that moves a mutated line breaks this fast test instead of
the mutation run (which stops at the first stale entry). The loader is mutation/run.py's own."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]


def mutation_runner():
    spec = importlib.util.spec_from_file_location("mutation_run", REPO_ROOT / "mutation" / "run.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_declared_mutation_applies_to_the_source():
    mutations = mutation_runner().load_mutations()
    assert len(mutations) >= 58
    for entry in mutations:
        paths = [argument.split("::")[0] for argument in entry["tests"] if argument.startswith("tests/")]
        assert paths, f"{entry['id']}: its tests name no test file"
        for path in paths:
            assert (REPO_ROOT / path).exists(), f"{entry['id']}: no test file {path}"


def test_a_stale_mutation_is_named(tmp_path):
    """Negative control: a text that no longer occurs is refused, naming the mutation."""
    runner = mutation_runner()
    stale = tmp_path / "mutations.yaml"
    stale.write_text("- {id: gone, file: solver/kernel.py, find: 'no such line', replace: 'x', tests: [t], why: w}\n")
    with pytest.raises(ValueError, match="'gone'.*occurs 0 times"):
        runner.load_mutations(stale)
