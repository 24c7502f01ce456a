"""What every crate of the project says about it: name, license, authors, the cited thesis
and the profiles the crates conform to (one place, read by both crates and matched by
CITATION.cff, tests/provenance/test_citation.py)."""

from __future__ import annotations

from pathlib import Path

from thesis_repro.storage.layout import CRATE_METADATA

#: The repository root of a checkout (src/thesis_repro/provenance/ → the root, where the
#: Snakefile is); an installed wheel has none.
REPOSITORY_ROOT = Path(__file__).resolve().parents[3]
#: The project's name, also the id of its SoftwareApplication entity: a crate of thesis-repro has it.
NAME = "thesis-repro"
PROJECT_ID = "#thesis-repro"
DESCRIPTION = ("A reproducible re-run of W. S. Pope (1997), Investigation of a Bending Vibration Absorber and, "
               "or Damper for an Internal Combustion Engine Crankshaft: a 19-point lumped-mass crankshaft model "
               "integrated with RK4, every absorber design x engine speed x fidelity, the thesis's tables and the "
               "diff.")
LICENSE_ID = "https://spdx.org/licenses/MIT"
LICENSE_NAME = "MIT License"
#: The contact of the software's authors: the address of the repository's commits.
MAINTAINERS_EMAIL = "maintainers@users.noreply.thesisrepro.example"
#: The authors of the software (the repository's committers), also the crates' authors and publisher.
AUTHORS = ({"@id": "#thesis-repro-maintainers", "@type": "Organization", "name": "thesis-repro maintainers",
            "email": MAINTAINERS_EMAIL, "url": f"mailto:{MAINTAINERS_EMAIL}"},)
#: The thesis the workflow reproduces (the cited work).
THESIS = {"@id": "#pope-1997", "@type": ["CreativeWork", "Thesis"],
          "name": "Investigation of a Bending Vibration Absorber and, or Damper for an Internal Combustion "
                  "Engine Crankshaft",
          "author": {"@id": "#walter-scott-pope"}, "datePublished": "1997-05",
          "inSupportOf": "Master of Science", "sourceOrganization": {"@id": "#utk"}}
THESIS_PEOPLE = ({"@id": "#walter-scott-pope", "@type": "Person", "name": "Walter Scott Pope",
                  "affiliation": {"@id": "#utk"}},
                 {"@id": "#utk", "@type": "Organization", "name": "The University of Tennessee at Knoxville",
                  "url": "https://www.utk.edu"})

RO_CRATE = "https://w3id.org/ro/crate/1.1"
WORKFLOW_RO_CRATE = "https://w3id.org/workflowhub/workflow-ro-crate/1.0"
PROCESS_RUN_CRATE = "https://w3id.org/ro/wfrun/process/0.5"
WORKFLOW_RUN_CRATE = "https://w3id.org/ro/wfrun/workflow/0.5"
PROVENANCE_RUN_CRATE = "https://w3id.org/ro/wfrun/provenance/0.5"
#: The Bioschemas ComputationalWorkflow profile the main workflow follows (Workflow RO-Crate SHOULD).
BIOSCHEMAS_WORKFLOW = "https://bioschemas.org/profiles/ComputationalWorkflow/1.0-RELEASE"
#: The crates' metadata file name (the repository's, and the run crate's in the results directory).
METADATA_FILE = CRATE_METADATA


def repository_file(relative: str) -> Path:
    """A file of the repository checkout (``Snakefile``, ``workflow/rules/…``)."""
    return REPOSITORY_ROOT / relative


def workflow_files(root: Path = REPOSITORY_ROOT) -> list[str]:
    """The workflow's definition, relative to the repository root: the Snakefile, every rule
    file and every job script (sorted), so that a crate lists exactly the rules there are."""
    files = ["Snakefile", *(p.relative_to(root).as_posix() for p in sorted((root / "workflow").rglob("*"))
                            if p.is_file() and p.suffix in (".smk", ".py", ".yaml")
                            and "__pycache__" not in p.parts)]
    return files
