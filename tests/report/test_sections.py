"""The report renders only: every section is ``section(context) -> Section`` of one typed context,
the kernel's speed comes from the run records, and the SVG ids are numbered by the page."""

from __future__ import annotations

import dataclasses
import inspect
import json
import re
import shutil
import statistics

import pytest

import helpers.report as report_support
from helpers import REPO_ROOT
from thesis_repro.report import chapter_four, chapter_three, figures, findings
from thesis_repro.report.build import SECTIONS
from thesis_repro.report.context import ReportContext, report_context
from thesis_repro.report.document import Figure, Section, SvgIds
from thesis_repro.storage.layout import record_path

REPORT_PACKAGE = REPO_ROOT / "src" / "thesis_repro" / "report"


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return report_support.small_results(tmp_path_factory)


@pytest.fixture(scope="module")
def context(small):
    return report_context(small.config, small.results, small.settings_file)


def _subsection(section: Section, anchor: str) -> Section:
    found = [s for s in section.subsections if s.anchor == anchor]
    assert len(found) == 1, f"no subsection {anchor} in {section.anchor}"
    return found[0]


def _html(section: Section) -> str:
    return " ".join(block.html for block in section.blocks if hasattr(block, "html"))


def test_every_section_is_a_function_of_the_context_only():
    for module in SECTIONS:
        signature = inspect.signature(module.section)
        assert list(signature.parameters) == ["context"], module.__name__
        assert signature.parameters["context"].annotation in ("ReportContext", ReportContext), module.__name__
        assert signature.return_annotation in ("Section", Section), module.__name__
    # every module of the package that defines a section is one of the page's sections (none forgotten)
    defining = {path.stem for path in REPORT_PACKAGE.glob("*.py") if "\ndef section(" in path.read_text()}
    assert defining == {module.__name__.rpartition(".")[2] for module in SECTIONS}
    assert len(SECTIONS) == len(set(SECTIONS)) == 9


def test_the_sections_of_one_context_are_the_page(small, context):
    page = small.report.read_text()
    sections = [module.section(context) for module in SECTIONS]
    positions = [page.index(f'id="{s.anchor}"') for s in sections]
    assert positions == sorted(positions)  # in the page's order
    assert dataclasses.is_dataclass(context) and context.results_dir == small.results
    with pytest.raises(dataclasses.FrozenInstanceError):
        context.diff = None


def test_chapter_three_is_its_own_section(context):
    section = chapter_three.section(context)
    assert section.anchor == "chapter-three"
    drawn = [b for b in section.blocks if isinstance(b, Figure)]
    assert [f.number for f in drawn] == ["8", "9", "10", "11", "12"]
    assert all(f.missing.startswith("Not regenerated: ") and not f.svg for f in drawn)
    assert not hasattr(chapter_four, "chapter_three")


def _expected_speed(context: ReportContext) -> tuple[float, int]:
    """The median µs per step of the thesis-fidelity ok runs, read from the record files on disk."""
    values = []
    for file in context.case_files:
        record = json.loads(record_path(context.results_dir / file).read_text())
        if record["fidelity"] == "thesis" and record["status"] == "ok":
            values.append(record["us_per_step"])
    return statistics.median(values), len(values)


def test_the_speed_finding_reads_the_run_records_not_the_tracking_store(small, context, tmp_path):
    median, count = _expected_speed(context)
    expected = f"median {median:.3f} µs per RK4 step over {count} thesis-fidelity runs (their run records)"
    assert count >= 6  # the small set's thesis-fidelity plain runs, variants and ablation runs that ran
    speed = _subsection(findings.section(context), "finding-speed")
    assert expected in _html(speed)
    assert expected in small.report.read_text()
    # the same without any tracking store (the workflow's report job runs before onsuccess fills it)
    copy = tmp_path / "results"
    shutil.copytree(small.results, copy, ignore=shutil.ignore_patterns("tracking.sqlite*"))
    assert (small.results / "tracking.sqlite").is_file() and not (copy / "tracking.sqlite").exists()
    alone = report_context(small.config, copy, small.settings_file)
    assert alone.run_records == context.run_records
    assert expected in _html(_subsection(findings.section(alone), "finding-speed"))
    # negative control: without the run records the finding says so
    bare = dataclasses.replace(context, run_records=())
    assert "No run record of a thesis-fidelity run" in _html(_subsection(findings.section(bare), "finding-speed"))


def test_svg_ids_are_numbered_by_the_page_not_by_a_global_counter():
    def draw():
        return figures.line_plot([0.0, 1.0], {"a": [0.0, 1.0], "b": [1.0, 0.0]}, "x", "y")

    def ids(svg):
        return set(re.findall(r'\bid="([^"]+)"', svg))

    svg = draw()
    assert svg == draw()  # drawing keeps no state between figures
    assert ids(svg) and "url(#" in svg  # clip paths: ids and references to them
    page, other = SvgIds(), SvgIds()
    first, second = page.inline(svg), page.inline(svg)
    assert other.inline(svg) == first  # every page numbers its own figures from 1
    assert all(i.startswith("svg1-") for i in ids(first)) and all(i.startswith("svg2-") for i in ids(second))
    assert not ids(first) & ids(second)
    assert set(re.findall(r"url\(#([^)]+)\)", first)) <= ids(first)  # references follow their ids
    assert ids(svg) == {i.removeprefix("svg1-") for i in ids(first)}  # negative control: the raw SVGs share ids
    assert not hasattr(figures, "restart_ids")
