"""The repository contains what it cites: every repository path named in the code, the tests,
the workflow, the shipped configuration and the docs exists, and every ``file.md#anchor`` is a
heading of that file (a reader of a clone can follow each citation)."""

from __future__ import annotations

import re
from pathlib import Path

from helpers import REPO_ROOT

#: Where citations are looked for.
SCANNED = ("src", "tests", "workflow", "docs", "benchmarks", ".ci", "README.md", "Snakefile")
SUFFIXES = {".py", ".md", ".smk", ".yaml", ".yml", ".html", ".j2", ".toml", ""}
#: A repository path: a top-level folder of the repository, then a path (``{x}``, ``*`` and
#: ``NN`` are placeholders of a pattern), and an optional ``#anchor``.
CITED = re.compile(r"(?<![\w/.$-])((?:docs|workflow|src|tests|benchmarks|config|\.ci)/[\w./*{}-]*[\w/*}])(#[\w-]+)?")
#: A relative Markdown link of a document: ``](other.md#anchor)``.
LINK = re.compile(r"\]\(([\w./-]+\.md)?(#[\w-]+)?\)")


def anchors(markdown: str) -> set[str]:
    """The heading anchors of a Markdown document as GitHub makes them (lower case, punctuation
    dropped, spaces as hyphens)."""
    return {re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
            for heading in re.findall(r"^#+ (.+)$", markdown, flags=re.MULTILINE)}


def exists(root: Path, cited: str) -> bool:
    """True if ``cited`` (relative to ``root``; a pattern with ``{x}``, ``*`` or ``NN``) names
    at least one file or folder."""
    if not any(mark in cited for mark in "{*") and "NN" not in cited:
        return (root / cited).exists()
    pattern = re.sub(r"\{[^}]*\}", "*", cited).replace("NN", "[0-9][0-9]")
    return any(root.glob(pattern))


def broken_citations(root: Path, files) -> list[str]:
    """``file: citation (why)`` for every cited path or anchor of ``files`` that ``root`` lacks."""
    broken = []
    for path in files:
        text = path.read_text(errors="replace")
        found = [(m.group(1).rstrip("."), m.group(2)) for m in CITED.finditer(text)]
        if path.suffix == ".md":
            found += [(str((path.parent / (m.group(1) or path.name)).relative_to(root)), m.group(2))
                      for m in LINK.finditer(text) if m.group(1) or m.group(2)]
        for cited, anchor in found:
            if not exists(root, cited):
                broken.append(f"{path.relative_to(root)}: {cited} (no such path)")
            elif anchor and anchor[1:] not in anchors((root / cited).read_text()):
                broken.append(f"{path.relative_to(root)}: {cited}{anchor} (no such heading)")
    return broken


def scanned_files(root: Path) -> list[Path]:
    files = []
    for name in SCANNED:
        top = root / name
        candidates = [top] if top.is_file() else top.rglob("*")
        files += [p for p in candidates if p.is_file() and p.suffix in SUFFIXES and "__pycache__" not in p.parts]
    return [p for p in files if p.resolve() != Path(__file__).resolve()]  # its negative control cites made-up files


def test_every_cited_path_and_anchor_exists():
    assert broken_citations(REPO_ROOT, scanned_files(REPO_ROOT)) == []


def test_the_reproduction_notes_are_in_the_repository_and_cited_there():
    """The audit findings the code cites are the project's own document, not a file outside it."""
    notes = REPO_ROOT / "docs" / "reproduction-notes.md"
    assert "which-run-produced-which-table" in anchors(notes.read_text())
    for path in scanned_files(REPO_ROOT):
        assert "REPRODUCTION-NOTES" not in path.read_text(errors="replace"), path


def test_a_missing_path_or_heading_is_found(tmp_path):
    """Negative control: the scan reports a cited file that is missing and an anchor that is not
    a heading, and accepts the ones that exist."""
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "notes.md").write_text("# Notes\n\n## The FFT convention of PSPlot\n")
    cites = tmp_path / "docs" / "cites.md"
    cites.write_text("See docs/notes.md#the-fft-convention-of-psplot, docs/gone.md, docs/notes.md#no-such, "
                     "[here](notes.md#notes) and [there](notes.md#nowhere).\n")
    assert broken_citations(tmp_path, [cites]) == [
        "docs/cites.md: docs/gone.md (no such path)",
        "docs/cites.md: docs/notes.md#no-such (no such heading)",
        "docs/cites.md: docs/notes.md#nowhere (no such heading)",
    ]
