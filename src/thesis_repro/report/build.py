"""Build ``reports/index.html``: the thesis's results regenerated from our runs, beside the
published values, as one self-contained page (inline SVG, inline CSS; opens offline).

:func:`build_report` gathers the sections (:data:`SECTIONS`: the diff summary, Chapters Two to
Four with every table and figure, the findings, the forensic search, the corrected physics, the
designs against the baseline, the analyses beyond the thesis), each ``section(context)`` of one
:class:`~thesis_repro.report.context.ReportContext`, renders them with the jinja2 templates of
``templates/`` and writes the page atomically.
``thesis-repro report`` (:func:`command_report`) is its command line.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import jinja2
from markupsafe import Markup

from thesis_repro.config.configuration import Config
from thesis_repro.report import (
    beyond,
    chapter_four,
    chapter_three,
    chapter_two,
    corrected,
    designs_against_baseline,
    findings,
    forensics,
    summary,
)
from thesis_repro.report.catalogue import FIGURES, TABLES
from thesis_repro.report.context import report_context
from thesis_repro.report.document import Cell, Figure, Section, SvgIds, Table, Text
from thesis_repro.report.footer import collect
from thesis_repro.storage.atomic import write_text_atomic

#: The report's sections in the page's order: each a module with ``section(context) -> Section``
#: (:mod:`thesis_repro.report.context`).
SECTIONS = (summary, chapter_two, chapter_three, chapter_four, findings, forensics, corrected,
            designs_against_baseline, beyond)

#: Default output (the config's ``report_file`` unless it names another), relative to the working directory.
DEFAULT_OUTPUT = Path("reports") / "index.html"


def report_file(config: Config) -> Path:
    """Where the report of a workflow configuration goes: its ``report_file``, else :data:`DEFAULT_OUTPUT`."""
    return Path(config.report_file or DEFAULT_OUTPUT)


TEMPLATE = "index.html.j2"


def template_files() -> list[str]:
    """The template files of the report (inputs of the workflow's report rule)."""
    directory = resources.files("thesis_repro.report") / "templates"
    return sorted(str(directory / entry.name) for entry in directory.iterdir() if entry.is_file())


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


def build_report(config: Config, results_dir: Path | str, output: Path | str,
                 settings_file: Path | str | None = None) -> Path:
    """Build the report from the results in ``results_dir`` for the loaded workflow
    ``config`` and write it to ``output`` (atomically): every section of :data:`SECTIONS` from
    one :class:`~thesis_repro.report.context.ReportContext` (``settings_file`` as for
    :func:`~thesis_repro.report.context.report_context`). Raises
    :class:`~thesis_repro.errors.ConfigError` if the results directory has no computed
    tables or a configuration is invalid."""
    context = report_context(config, results_dir, settings_file)
    sections = [module.section(context) for module in SECTIONS]
    provenance = collect(config, context.results_dir, list(context.case_files))
    html = render(sections, provenance, "Pope (1997) regenerated: crankshaft bending vibration absorbers")
    return write_text_atomic(html, output)
