"""roc-validator, offline, on a crate: every profile the crate declares that the validator
implements, at REQUIRED and RECOMMENDED level.

The validator fetches the crate's JSON-LD context (``https://w3id.org/ro/crate/1.1/context``)
over HTTP, through its own HTTP cache; without network (CI, these machines) the context check
fails and the metadata cannot be expanded into RDF, so no SHACL shape would be checked. The
tests seed a cache of their own under the crate's context URL and run the validator offline
against it: nothing is fetched, and every shape is checked.

The context served is the RO-Crate context document that the ``rocrate`` package ships
(``rocrate/data/ro-crate.jsonld``, RO-Crate 1.3's) with the four Bioschemas terms mapped as
RO-Crate 1.1 maps them (:data:`BIOSCHEMAS_1_1`; 1.3 moved them under
``https://bioschemas.org/terms/``, and the Workflow RO-Crate 1.0 profile checks the 1.1 IRIs).
Its schema.org terms are a superset of 1.1's with the same IRIs, so a term 1.1 does not define
(``sha256``) is expanded here and dropped by a 1.1 consumer; no shape of the profiles checks one.
"""

from __future__ import annotations

import importlib.resources
import json
from pathlib import Path

import requests
import urllib3
from requests_cache import CachedSession
from rocrate_validator import services
from rocrate_validator.models import Severity
from rocrate_validator.utils.http import HttpRequester

#: The validator's profile identifier for each profile URI a crate may declare.
PROFILES = {
    "https://w3id.org/ro/crate/1.1": "ro-crate-1.1",
    "https://w3id.org/workflowhub/workflow-ro-crate/1.0": "workflow-ro-crate-1.0",
    "https://w3id.org/ro/wfrun/process/0.5": "process-run-crate-0.5",
    "https://w3id.org/ro/wfrun/workflow/0.5": "workflow-run-crate-0.5",
    "https://w3id.org/ro/wfrun/provenance/0.5": "provenance-run-crate-0.5",
}
CONTEXT_URL = "https://w3id.org/ro/crate/1.1/context"
#: The Bioschemas terms of the RO-Crate 1.1 context (https://w3id.org/ro/crate/1.1/context).
BIOSCHEMAS_1_1 = {"ComputationalWorkflow": "https://bioschemas.org/ComputationalWorkflow",
                  "input": "https://bioschemas.org/ComputationalWorkflow#input",
                  "output": "https://bioschemas.org/ComputationalWorkflow#output",
                  "FormalParameter": "https://bioschemas.org/FormalParameter"}


def seed_cache(cache_path: Path) -> Path:
    """An HTTP cache for the validator at ``cache_path`` (requests-cache SQLite) holding the
    RO-Crate 1.1 context at :data:`CONTEXT_URL` (see the module docstring)."""
    document = json.loads(importlib.resources.files("rocrate").joinpath("data/ro-crate.jsonld").read_text())
    document["@id"] = CONTEXT_URL
    document["@context"].update(BIOSCHEMAS_1_1)
    context = json.dumps(document).encode()
    session = CachedSession(cache_name=str(cache_path), backend="sqlite", expire_after=-1)
    for url in (CONTEXT_URL,):
        response = requests.Response()
        response.status_code, response.url, response._content = 200, url, context
        response.headers["Content-Type"] = "application/ld+json"
        response.request = requests.Request("GET", url, headers={
            "Accept": "application/ld+json, application/json"}).prepare()
        response.encoding = "utf-8"
        response.raw = urllib3.HTTPResponse(body=context, headers=dict(response.headers), status=200,
                                            request_url=url, preload_content=True)
        session.cache.save_response(response)
    session.close()
    return cache_path


def declared_profiles(metadata: dict) -> list[str]:
    """The validator's identifiers of the profiles the crate declares (metadata descriptor's and
    root data entity's ``conformsTo``) that it implements; RO-Crate 1.1 always."""
    graph = {entity["@id"]: entity for entity in metadata["@graph"]}
    descriptor = graph["ro-crate-metadata.json"]
    root = graph[descriptor["about"]["@id"]]
    declared = []
    for entity in (descriptor, root):
        value = entity.get("conformsTo", [])
        declared += [ref["@id"].rstrip("/") for ref in (value if isinstance(value, list) else [value])]
    return sorted({PROFILES[uri] for uri in declared if uri in PROFILES} | {"ro-crate-1.1"})


def issues(crate: Path, profile: str, severity: str, cache: Path) -> list[str]:
    """The validator's issues for ``crate`` (a directory or a zip) against ``profile`` at
    ``severity`` (and above), offline against ``cache``: one line per issue."""
    HttpRequester._instance = None  # the requester is a process-wide singleton: use this cache
    settings = services.ValidationSettings(rocrate_uri=str(crate), profile_identifier=profile,
                                           requirement_severity=Severity[severity], offline=True,
                                           cache_path=cache)
    result = services.validate(settings)
    lines = [f"{issue.severity.name} {issue.check.identifier}: {issue.message}"
             + (f" ({issue.violatingEntity})" if getattr(issue, "violatingEntity", None) else "")
             for issue in result.get_issues()]
    return lines if lines or result.passed() else ["validation did not pass but reported no issue"]


#: The one level the tests validate at: the validator drops only the checks *below* the requested
#: severity (``requirements/shacl/checks.py``: ``check.severity < settings.requirement_severity``,
#: with OPTIONAL < RECOMMENDED < REQUIRED and ``requirement_severity_only`` off), so a RECOMMENDED
#: run reports every REQUIRED issue too; a separate REQUIRED run would check nothing more
#: (tests/provenance/test_run_crate.py's broken reference shows it at both levels).
EVERY_LEVEL = "RECOMMENDED"


def metadata_of(crate: Path) -> dict:
    """The crate's ro-crate-metadata.json."""
    return json.loads((crate / "ro-crate-metadata.json").read_text())
