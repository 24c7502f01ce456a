"""Chapter Three of the report: the absorber designs. Its Figures 8–12 are drawings, not
regenerated (each with the reason, :data:`thesis_repro.report.catalogue.NOT_COMPUTED`); the
designs themselves are the entries of ``config/designs.yaml``.
"""

from __future__ import annotations

from thesis_repro.report.chapter_two import not_computed_figure
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Section, text


def section(context: ReportContext) -> Section:
    """Chapter Three: its figures are drawings (not regenerated, with the reason)."""
    return Section("chapter-three", "Chapter Three: the absorber designs", [
        text("Chapter Three's figures are drawings of the designs; the designs themselves are the entries of "
             "<code>config/designs.yaml</code> (docs/fidelity-switches.md)."),
        *(not_computed_figure(n) for n in range(8, 13))])
