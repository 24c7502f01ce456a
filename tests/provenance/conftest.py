"""Fixtures of the provenance tests: the validator's offline HTTP cache, and a copy of the
small workflow's run (helpers.workflow.reference, shared by the session) to write crates into."""

from __future__ import annotations

import shutil

import pytest
from provenance_validation import seed_cache

from helpers import workflow


@pytest.fixture(scope="session")
def validator_cache(tmp_path_factory):
    """roc-validator's HTTP cache holding the RO-Crate context (provenance_validation.seed_cache)."""
    return seed_cache(tmp_path_factory.mktemp("validator") / "http_cache")


@pytest.fixture
def small_run(tmp_path_factory):
    """A copy of the small workflow's working directory (results/ and .snakemake/metadata):
    each test may write crates into it or alter its files."""
    reference, _ = workflow.reference(tmp_path_factory)
    copy = tmp_path_factory.mktemp("run") / "work"
    shutil.copytree(reference, copy, ignore=shutil.ignore_patterns("conda", "log", "incomplete", "locks"))
    return copy
