"""The repository as a Workflow RO-Crate 1.0: ``ro-crate-metadata.json`` at its root.

The Snakefile is the main entity (language Snakemake), its rule files and job scripts are
parts of the crate, the shipped configuration files (``config/*.yaml``) are the workflow's
input parameters, with the license, the authors and the thesis as the cited work. The file is
generated from the checkout (:func:`repository_metadata`), never edited by hand:
``thesis-repro repository-crate`` writes it, ``--check`` (and tests/provenance/) fails when a
rule file, script or configuration file was added or removed without regenerating it.
"""

from __future__ import annotations

import json
from pathlib import Path

from rocrate.model.contextentity import ContextEntity
from rocrate.rocrate import ROCrate

from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance import project
from thesis_repro.provenance.run_crate import RO_CRATE_VERSION

#: The date of the repository crate (RO-Crate requires one; a fixed date keeps the file in step
#: with the checkout rather than with the clock): the release of this version.
RELEASE_DATE = "2026-12-18"
#: Files of the repository the crate lists besides the workflow and its configuration.
DOCUMENTS = {"README.md": ("text/markdown", "how to install, reproduce, publish and verify"),
             "CITATION.cff": ("application/x-yaml", "how to cite the software (Citation File Format 1.2.0)"),
             "LICENSE": ("text/plain", "the license"),
             "requirements.lock": ("text/plain", "the pinned versions of every dependency"),
             "pyproject.toml": ("text/plain", "the package and its dependencies")}


def configuration_files(root: Path = project.REPOSITORY_ROOT) -> list[str]:
    """The shipped configuration files the workflow reads (``config/*.yaml``, relative to the root)."""
    return [f"config/{p.name}" for p in sorted((root / "config").glob("*.yaml"))]


def repository_metadata(root: Path = project.REPOSITORY_ROOT) -> dict:
    """The JSON-LD of the repository's Workflow RO-Crate, built from the checkout at ``root``."""
    if not (root / "Snakefile").is_file():
        raise ProvenanceError(f"{root}: no Snakefile (the repository crate is generated from a checkout)")
    crate = ROCrate(version=RO_CRATE_VERSION)
    files = project.workflow_files(root)
    workflow = crate.add_workflow(root / files[0], files[0], main=True, lang="snakemake", properties={
        "name": "thesis-repro: the reproduction of Pope (1997)", "description": project.DESCRIPTION,
        "encodingFormat": "text/plain", "conformsTo": {"@id": project.BIOSCHEMAS_WORKFLOW},
        "creator": {"@id": project.AUTHORS[0]["@id"]}, "license": {"@id": project.LICENSE_ID},
        "citation": {"@id": project.THESIS["@id"]}})
    for name in files[1:]:
        crate.add_file(root / name, name, properties={
            "encodingFormat": "text/x-python" if name.endswith(".py") else "text/plain"})
    parameters = []
    for name in configuration_files(root):
        parameter = crate.add(ContextEntity(crate, f"#param-{Path(name).stem}", properties={
            "@type": "FormalParameter", "name": Path(name).stem, "additionalType": "File",
            "encodingFormat": "application/x-yaml", "defaultValue": name}))
        crate.add_file(root / name, name,
                       properties={"encodingFormat": "application/x-yaml", "exampleOfWork": parameter})
        parameters.append(parameter)
    workflow["input"] = parameters
    for name, (media, description) in DOCUMENTS.items():
        if not (root / name).is_file():
            raise ProvenanceError(f"{root / name}: missing (the repository crate lists it)")
        properties = {"encodingFormat": media, "description": description}
        if name == "README.md":
            properties["about"] = {"@id": "./"}
        crate.add_file(root / name, name, properties=properties)
    for entity in (project.THESIS, *project.THESIS_PEOPLE, *project.AUTHORS):
        crate.add(ContextEntity(crate, entity["@id"], properties={k: v for k, v in entity.items() if k != "@id"}))
    crate.add(ContextEntity(crate, project.LICENSE_ID, properties={"@type": "CreativeWork",
                                                                   "name": project.LICENSE_NAME}))
    root_entity = crate.root_dataset
    root_entity["name"] = project.NAME
    root_entity["description"] = project.DESCRIPTION
    root_entity["license"] = {"@id": project.LICENSE_ID}
    root_entity["datePublished"] = RELEASE_DATE
    root_entity["author"] = root_entity["publisher"] = {"@id": project.AUTHORS[0]["@id"]}
    root_entity["citation"] = {"@id": project.THESIS["@id"]}
    return crate.metadata.generate()


def repository_text(root: Path = project.REPOSITORY_ROOT) -> str:
    """``ro-crate-metadata.json`` of the repository as it should be (JSON text)."""
    return json.dumps(repository_metadata(root), indent=1) + "\n"


def stale_repository_crate(root: Path = project.REPOSITORY_ROOT) -> bool:
    """Whether the repository's ``ro-crate-metadata.json`` differs from what the checkout gives."""
    path = root / project.METADATA_FILE
    return not path.is_file() or path.read_text() != repository_text(root)
