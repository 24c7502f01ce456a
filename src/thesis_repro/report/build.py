"""Build ``reports/index.html``: the thesis's results regenerated from our runs, beside the
published values, as one self-contained page (inline SVG, inline CSS; opens offline).

:func:`build_report` gathers the sections (the diff summary, Chapters Two to Four with every
table and figure, the findings, the corrected physics, the designs against the baseline, the
analyses beyond the thesis),
renders them with the jinja2 templates of ``templates/`` and writes the page atomically.
``thesis-repro report`` (:func:`command_report`) is its command line.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import jinja2
from markupsafe import Markup

from thesis_repro.errors import ConfigError
from thesis_repro.report.beyond import Beyond
from thesis_repro.report.catalogue import FIGURES, TABLES
from thesis_repro.report.chapter_four import chapter_four, chapter_three
from thesis_repro.report.chapter_two import chapter_two
from thesis_repro.report.corrected import Corrected
from thesis_repro.report.designs_against_baseline import designs_against_baseline
from thesis_repro.report.document import Cell, Figure, Section, SvgIds, Table, Text, text
from thesis_repro.report.findings import Findings, tracked_runs
from thesis_repro.report.footer import collect
from thesis_repro.report.forensics import forensics_section
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.reproduction.diff.files import read_diff
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import DIFF_JSON, display_path
from thesis_repro.studies.settings import load_report_settings

#: Default output (the config's ``report_file`` unless it names another), relative to the working directory.
DEFAULT_OUTPUT = Path("reports") / "index.html"


def report_file(config: dict) -> Path:
    """Where the report of a workflow configuration goes: its ``report_file``, else :data:`DEFAULT_OUTPUT`."""
    return Path(config.get("report_file") or DEFAULT_OUTPUT)
TEMPLATE = "index.html.j2"


def template_files() -> list[str]:
    """The template files of the report (inputs of the workflow's report rule)."""
    directory = resources.files("thesis_repro.report") / "templates"
    return sorted(str(directory / entry.name) for entry in directory.iterdir() if entry.is_file())


def summary_section(diff: Diff) -> Section:
    """The diff at the top: per-table mean and max error as run and as printed (the numbers
    of ``thesis-repro diff``), then per block."""
    def row(entry):
        return [entry["table"], entry["block"],
                entry["cells"], entry["as_run_n"], percent(entry["as_run_mean"]), percent(entry["as_run_max"]),
                Cell(str(entry["as_run_outside"]), css="fail" if entry["as_run_outside"] else "ok"),
                entry["as_printed_n"], percent(entry["as_printed_mean"]), percent(entry["as_printed_max"]),
                entry["flagged"], entry["unreproducible"],
                Cell(str(entry["not_computed"]), css="missing" if entry["not_computed"] else "")]

    columns = ["table", "block", "cells", "n", "mean", "max", "outside", "n", "mean", "max", "flagged",
               "unreproducible", "not computed"]
    groups = [("", 3), ("as run", 4), ("as printed", 3), ("", 3)]
    summary = diff.summary()
    tables = Table("summary-diff", "Computed against published, per table", columns,
                   [row(e) for e in summary if e["block"] == "all"], header_groups=groups,
                   notes=[f"Tolerance {percent(diff.tolerance)} relative; exit code of thesis-repro diff: "
                          f"{diff.exit_code}. Means and maxima leave out flagged cells and published zeros."])
    blocks = Table("summary-blocks", "Per printed block", columns, [row(e) for e in summary if e["block"] != "all"],
                   header_groups=groups)
    if diff.failures:
        verdict = f"{len(diff.failures)} as-run cell(s) outside the tolerance."
    elif diff.not_computed:
        verdict = f"{len(diff.not_computed)} as-run cell(s) have no current result."
    else:
        verdict = "Every computed as-run cell is within the tolerance."
    return Section("section-summary", "The diff: computed against published", [
        text("<strong>{}</strong> The same numbers as <code>thesis-repro diff</code> ({} fidelity, runs file {}).",
             verdict, diff.fidelity, display_path(diff.runs_file)), tables, blocks])


# --------------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------------


def _cell(value) -> dict:
    if isinstance(value, Cell):
        return {"text": value.text, "sub": value.sub, "css": value.css, "mark": value.mark}
    return {"text": "" if value is None else str(value), "sub": "", "css": "", "mark": ""}


def _block(block, ids: SvgIds) -> dict:
    if isinstance(block, Figure):
        return {"kind": "figure", "item": block, "svg": ids.inline(block.svg) if block.svg else ""}
    if isinstance(block, Table):
        rows = [{"heading": row} if isinstance(row, str) else {"cells": [_cell(c) for c in row]} for row in block.rows]
        return {"kind": "table", "item": block, "rows": rows, "width": max(len(block.columns), 1)}
    if isinstance(block, Text):
        return {"kind": "text", "item": block}
    raise TypeError(f"not a report block: {block!r}")


def _section(section: Section, ids: SvgIds, level: int = 2) -> dict:
    return {"anchor": section.anchor, "title": section.title, "level": min(level, 6),
            "blocks": [_block(b, ids) for b in section.blocks],
            "subsections": [_section(s, ids, level + 1) for s in section.subsections]}


def _numbered(sections: list[Section]) -> tuple[dict[str, str], dict[str, str]]:
    """Anchors of the numbered thesis tables and figures found in the sections."""
    tables, figures = {}, {}

    def walk(section):
        for block in section.blocks:
            if isinstance(block, Table) and block.number:
                tables[block.number] = block.anchor
            elif isinstance(block, Figure) and block.number:
                figures[block.number] = block.anchor
        for sub in section.subsections:
            walk(sub)

    for section in sections:
        walk(section)
    return tables, figures


#: The report's lead paragraph (trusted HTML).
LEAD = Markup(
    "W. S. Pope (1997), <em>Investigation of a Bending Vibration Absorber and, or Damper for an Internal "
    "Combustion Engine Crankshaft</em> (M.S. thesis, University of Tennessee): every table and figure of "
    "Chapters Two to Four regenerated from this project's runs, beside the published values, with the findings "
    "of the reproduction audit, the corrected physics, and analyses beyond the thesis. Units: inch, "
    "pound-force, second; FFT amplitudes in inch (PSPlot convention).")


def render(sections: list[Section], provenance, title: str, lead: Markup = LEAD, catalogue: bool = True) -> str:
    """The page's HTML: ``title``, the ``lead`` paragraph (trusted HTML), the contents (with the
    thesis's tables and figures when ``catalogue``), the sections and the provenance footer.
    The page numbers its own figures' SVG ids (:class:`~thesis_repro.report.document.SvgIds`)."""
    tables, figures = _numbered(sections)
    ids = SvgIds()
    environment = jinja2.Environment(loader=jinja2.PackageLoader("thesis_repro.report", "templates"),
                                     autoescape=jinja2.select_autoescape(["html", "j2"]),
                                     undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    contents = {"tables": [(n, TABLES[n], tables.get(str(n))) for n in sorted(TABLES)] if catalogue else [],
                "figures": [(n, FIGURES[n], figures.get(str(n))) for n in sorted(FIGURES)] if catalogue else [],
                "sections": [(s.anchor, s.title, [(sub.anchor, sub.title) for sub in s.subsections])
                             for s in sections]}
    return environment.get_template(TEMPLATE).render(title=title, lead=lead,
                                                     sections=[_section(s, ids) for s in sections],
                                                     contents=contents, provenance=provenance)


# --------------------------------------------------------------------------------------------
# Entry points
# --------------------------------------------------------------------------------------------


def _case_files(results: ResultSet, results_dir: Path) -> list[str]:
    files = results.case_files()
    files += sorted(str(p.relative_to(results_dir)) for p in (results_dir / "ablation").glob("*/runs/**/*.nc"))
    return files


def build_report(config: dict, results_dir: Path | str, output: Path | str,
                 settings_file: Path | str | None = None) -> Path:
    """Build the report from the results in ``results_dir`` for the loaded workflow
    ``config`` and write it to ``output`` (atomically); ``settings_file`` defaults to the
    config's ``report_settings`` (:func:`~thesis_repro.studies.settings.report_settings_file`). Raises
    :class:`~thesis_repro.errors.ConfigError` if the results directory has no computed
    tables or a configuration is invalid."""
    results_dir = Path(results_dir)
    if not (results_dir / "tables").is_dir() or not (results_dir / DIFF_JSON).is_file():
        raise ConfigError(f"{results_dir}: no computed results (no tables/ directory or no {DIFF_JSON}): run "
                          f"`snakemake -j2` first, or pass --results DIR")
    settings = load_report_settings(config, settings_file)
    plan = build_plan(config)
    diff = read_diff(results_dir / DIFF_JSON, plan)  # as the diff rule wrote it
    results = ResultSet(config, results_dir, plan)
    sections = [
        summary_section(diff),
        chapter_two(config, results),
        chapter_three(),
        chapter_four(diff, results, settings.reference),
        Findings(config, settings, diff, results, tracked_runs(results_dir)).section(),
        forensics_section(results_dir),
        Corrected(results).section(),
        designs_against_baseline(results),
        Beyond(results, settings.reference).section(list(settings.tuning_designs), settings.tuned_designs(config)),
    ]
    provenance = collect(config, results_dir, _case_files(results, results_dir))
    html = render(sections, provenance, "Pope (1997) regenerated: crankshaft bending vibration absorbers")
    return write_text_atomic(html, output)




