"""The source of ``thesis-repro verify``: a run crate (a directory, or its ``.zip``) or a results
directory, with its case files and their run records; and :class:`Check`, the result of checking
one file."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import NamedTuple
from urllib.parse import unquote, urlparse

import numpy as np

from thesis_repro.config.case import Case as CaseConfig
from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance import project
from thesis_repro.provenance.run_crate import CONFIGURATION_FILE, README_FILE, WORKFLOW_FOLDER
from thesis_repro.storage.layout import Layout
from thesis_repro.storage.tracking.records import run_record_files

#: The crate's own files (not outputs of the run: they carry no checksum to check).
CRATE_OWN_FILES = (README_FILE, project.METADATA_FILE)


class Case(NamedTuple):
    """A case file of the source: its path relative to the results, where it is, its run record."""

    relative: str
    path: Path
    record: dict

    @property
    def row(self) -> dict:
        return self.record.get("tracking", {}).get("row", {})

    @property
    def case(self) -> CaseConfig:
        """The case configuration the run record's tracking row holds."""
        return CaseConfig.from_dict(json.loads(self.row["config_json"]))


class Source(NamedTuple):
    """What verify checks: the case files, every listed file with its SHA-256 (crates), and how a
    file is regenerated (``results_label``: the results directory as the workflow names it)."""

    label: str
    cases: list[Case]
    listed: dict[str, tuple[Path, str | None]]
    results_label: str


class Check(NamedTuple):
    """One checked file: ``ok`` or not, and what was found."""

    relative: str
    ok: bool
    detail: str


def _entity_path(crate_dir: Path, identifier: str) -> Path:
    if identifier.startswith("file://"):
        return Path(unquote(urlparse(identifier).path))
    return crate_dir / unquote(identifier)


def _crate_source(crate_dir: Path, label: str) -> Source:
    try:
        graph = {e["@id"]: e for e in json.loads((crate_dir / project.METADATA_FILE).read_text())["@graph"]}
        root = graph[graph[project.METADATA_FILE]["about"]["@id"]]
        workflow = graph[root["mainEntity"]["@id"]]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ProvenanceError(f"{label}: not an RO-Crate ({project.METADATA_FILE} unreadable: {error})") from None
    if str(workflow.get("name", "")).startswith(project.NAME) and CONFIGURATION_FILE not in graph:
        raise ProvenanceError(f"{label}: the repository's Workflow RO-Crate, not a run crate (write one with "
                              f"`thesis-repro crate RESULTS`)")
    if not str(workflow.get("name", "")).startswith(project.NAME):
        raise ProvenanceError(f"{label}: a crate of another project (its main workflow is "
                              f"{workflow.get('name', workflow['@id'])!r}, not thesis-repro's)")
    listed = {}
    for identifier, entity in graph.items():
        relative = entity.get("name", identifier) if identifier.startswith("file://") else unquote(identifier)
        if "File" not in np.atleast_1d(entity.get("@type", [])) or relative in CRATE_OWN_FILES or \
                relative.startswith(f"{WORKFLOW_FOLDER}/"):
            continue
        listed[relative] = (_entity_path(crate_dir, identifier), entity.get("sha256"))
    missing = [relative for relative, (path, _) in listed.items() if not path.is_file()]
    if missing:
        raise ProvenanceError(f"{label}: {len(missing)} of the {len(listed)} files the crate lists are missing "
                              f"(first: {missing[0]}); a published crate needs --include-data")
    cases = []
    for relative, (path, _) in sorted(listed.items()):
        record = relative[:-3] + ".json" if relative.endswith(".nc") else None
        if record in listed and Path(relative).parts[0] == "runs":
            cases.append(Case(relative, path, json.loads(listed[record][0].read_text())))
    configuration = json.loads((crate_dir / CONFIGURATION_FILE).read_text())
    return Source(label, cases, listed, str(configuration.get("results_dir", "results")))


def _results_source(results_dir: Path, label: str) -> Source:
    cases = []
    for record in run_record_files(results_dir):
        content = json.loads(record.read_text())
        path = record.with_name(content.get("netcdf", record.stem + ".nc"))
        cases.append(Case(path.relative_to(results_dir).as_posix(), path, content))
    if not cases:
        raise ProvenanceError(f"{label}: no run records under runs/ (not the results of `snakemake -j2`)")
    return Source(label, cases, {}, label)


def open_source(path: Path | str, workspace: Path) -> Source:
    """The :class:`Source` at ``path``: a crate directory, a crate ``.zip`` (extracted into
    ``workspace``) or a results directory; bad input raises :class:`ProvenanceError`."""
    path = Path(path)
    label = str(path)
    if path.is_file() and zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            archive.extractall(workspace)
        path = workspace
    if not path.exists():
        raise ProvenanceError(f"{label}: no such file or directory")
    if (path / project.METADATA_FILE).is_file():
        return _crate_source(path, label)
    if path.is_dir() and Layout(path).runs_root.is_dir():
        return _results_source(path, label)
    raise ProvenanceError(f"{label}: neither a run crate ({project.METADATA_FILE}, or its .zip) nor a results "
                          f"directory (runs/)")
