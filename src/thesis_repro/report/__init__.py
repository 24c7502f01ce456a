"""The HTML report, ``reports/index.html``: the thesis's tables and figures regenerated from our
runs beside the published values, the audit findings with our evidence, the corrected
physics and the analyses beyond the thesis (docs/report.md). :func:`.build.build_report`
builds it; :mod:`.jobs` are the workflow's jobs that compute the data of its sections.
"""
