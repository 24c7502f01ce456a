"""The HTML report, ``reports/index.html``: the thesis's tables and figures regenerated from our
runs beside the published values, the audit findings with our evidence, the corrected
physics and the analyses beyond the thesis (docs/report.md). It renders only: every section is
a module with ``section(context) -> Section`` (:mod:`.context`, :data:`.build.SECTIONS`), the
numbers come from :mod:`thesis_repro.reproduction` and :mod:`thesis_repro.studies`;
:func:`.build.build_report` builds the page.
"""
