"""CITATION.cff is valid Citation File Format 1.2.0 and says what the crates say.

Validated against the CFF 1.2.0 JSON schema (tests/data/citation/, the schema `cffconvert
--validate` uses) with the project's own jsonschema: cffconvert 2.0 pins jsonschema < 4, which
would downgrade the project's validation of its configuration files.
"""

from __future__ import annotations

import json
import tomllib

import jsonschema
import pytest
import yaml

from helpers import REPO_ROOT
from thesis_repro.provenance import project

SCHEMA = json.loads((REPO_ROOT / "tests" / "data" / "citation" / "cff-1.2.0.schema.json").read_text())
CITATION = yaml.safe_load((REPO_ROOT / "CITATION.cff").read_text())


def errors(document: dict) -> list[str]:
    validator = jsonschema.Draft7Validator(SCHEMA, format_checker=jsonschema.Draft7Validator.FORMAT_CHECKER)
    return [error.message for error in validator.iter_errors(document)]


def test_citation_cff_is_valid():
    assert SCHEMA["$id"] == "https://citation-file-format.github.io/1.2.0/schema.json"
    assert errors(CITATION) == []


@pytest.mark.parametrize("change, message", [
    (lambda d: d.pop("authors"), "'authors' is a required property"),
    (lambda d: d.update({"date-released": "December 2026"}), "is not a 'date'"),
    (lambda d: d["references"][0].update({"type": "dissertation-ish"}), "is not one of"),
])
def test_an_invalid_citation_is_reported(change, message):
    document = json.loads(json.dumps(CITATION))
    change(document)
    assert any(message in line for line in errors(document)), errors(document)


def test_it_matches_the_package_and_the_crates():
    assert CITATION["version"] == tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert CITATION["license"] == project.LICENSE_ID.rsplit("/", 1)[-1]
    assert CITATION["authors"][0]["email"] == project.MAINTAINERS_EMAIL
    thesis = CITATION["references"][0]
    assert thesis["type"] == "thesis" and thesis["year"] == 1997 and " ".join(thesis["title"].split()) == \
        project.THESIS["name"]
