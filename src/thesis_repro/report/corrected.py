"""The corrected physics: the comparison tables and figures under the corrected fidelity,
and the evidence-based answer to "do Chapter Five's conclusions still hold?" (the verdicts of
:mod:`thesis_repro.studies.conclusions`, rendered).

For each statistics table of the thesis, its designs (the runs of its printed blocks) are
shown as the workflow's corrected runs (float64, exact time, real moments, velocity damper,
the text's firing, one window for every design), with the change against the corrected free
end; the figure puts them beside the thesis-fidelity runs that reproduce the table.
"""

from __future__ import annotations

from thesis_repro.report import figures
from thesis_repro.report.catalogue import TABLES
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Figure, Section, Table, text
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS
from thesis_repro.studies.conclusions import (
    CORRECTED,
    FAILS,
    HOLDS,
    NOT_EVALUABLE,
    chapter_five,
    evaluate,
    workflow_sources,
)

#: Statistics tables with a comparison of designs against engine speed.
COMPARISON_TABLES = (3, 4, 5, 7, 8, 9, 11)
_VERDICT_CSS = {HOLDS: "ok", FAILS: "fail", NOT_EVALUABLE: "missing"}


def _label(key: str) -> str:
    statistic, point = key.split("_")
    return f"{statistic} {point}th"


class Corrected:
    """Builds the corrected-physics tables and figures from the results of ``context``."""

    def __init__(self, context: ReportContext):
        results = context.results
        self.results = results
        self.plan = results.plan
        self.speeds = [float(r) for r in results.config.speeds_rpm]

    def designs(self, table: int) -> list[str]:
        """The designs of ``table``'s printed blocks (their runs are named after them)."""
        plan = self.plan.tables.get(table)
        return list(dict.fromkeys(run for runs in (plan.blocks.values() if plan else []) for run in runs.values()))

    def _title(self, design: str) -> str:
        return self.results.config.design_title(design)

    def table(self, table: int) -> Table:
        """The corrected statistics [in] of ``table``'s designs per speed, with the change against the
        corrected free end."""
        rows, notes = [], {}
        designs = self.designs(table)
        for rpm in self.speeds:
            free = self.results.plain(CORRECTED, "free_end", rpm)
            row = [f"{rpm:g}"]
            for design in designs:
                case = self.results.plain(CORRECTED, design, rpm)
                if not case.ok:
                    mark = notes.setdefault(f"{case.status}: {case.reason}", str(len(notes) + 1))
                    row += [Cell(case.status.replace("_", " "), css="missing", mark=mark)] + [""] * 3
                    continue
                for key in STATISTIC_FIELDS:
                    change = ""
                    if design != "free_end" and free.ok:
                        change = f"{100 * (case.statistics[key] / free.statistics[key] - 1):+.1f} %"
                    row.append(Cell(f"{case.statistics[key]:.6f}", change))
            rows.append(row)
        return Table(f"corrected-table-{table}", f"Corrected physics: the designs of Table {table} ({TABLES[table]})",
                     ["rpm", *(_label(k) for _ in designs for k in STATISTIC_FIELDS)], rows,
                     header_groups=[("", 1), *((self._title(d), 4) for d in designs)],
                     notes=["Second line: change against the corrected free end at the same speed."]
                     + [f"[{m}] {t}" for t, m in notes.items()])

    def figure(self, table: int) -> Figure:
        """The four statistics [in] of ``table``'s designs against speed, corrected and thesis as run."""
        designs = self.designs(table)
        panels, secondary = {}, {"__label__": "thesis fidelity as run"}
        for key in ("sum_19", "max_19", "sum_10", "max_10"):
            ylabel = f"FFT amplitude {_label(key)} (in)"
            panels[ylabel] = {self._title(d): {c.rpm: c.statistics[key] for rpm in self.speeds
                                               for c in [self.results.plain(CORRECTED, d, rpm)] if c.ok}
                              for d in designs}
            secondary[ylabel] = {self._title(d): {c.rpm: c.statistics[key] for rpm in self.speeds
                                                  for c in [self.results.published_run(d, rpm)] if c.ok}
                                 for d in designs if d in self.plan.titles}
        return Figure(f"corrected-figure-{table}", f"Corrected physics: the designs of Table {table} against engine "
                      f"speed", figures.statistic_panels(panels, secondary=secondary),
                      caption="Solid: corrected fidelity (one window for every design). Dotted: the thesis-fidelity "
                              "runs that reproduce the published table.")

    def conclusions(self) -> Table:
        """Chapter Five's conclusions, each tested on the three sources."""
        sources = workflow_sources(self.results)
        rows, tally = [], {s.label: {HOLDS: 0, FAILS: 0, NOT_EVALUABLE: 0} for s in sources}
        for conclusion, verdicts in evaluate(chapter_five(), sources, self.speeds):
            row = [Cell(conclusion.quote, css="text")]
            for source, verdict in zip(sources, verdicts, strict=True):
                tally[source.label][verdict.status] += 1
                row.append(Cell(verdict.status, verdict.evidence, f"{_VERDICT_CSS[verdict.status]} text"))
            rows.append(row)
        summary = [f"{label}: {t[HOLDS]} hold, {t[FAILS]} do not hold, {t[NOT_EVALUABLE]} not evaluable"
                   for label, t in tally.items()]
        return Table("corrected-conclusions", "Do Chapter Five's conclusions still hold?",
                     ["conclusion (Chapter Five)", *(s.label for s in sources)], rows,
                     notes=["Each verdict and its evidence are computed from the statistics of the source (means "
                            "over the speeds every compared design has; 'lowers' = below the free end's statistic "
                            "at the same speed).", *summary])



def section(context: ReportContext) -> Section:
    """The corrected-physics section."""
    corrected = Corrected(context)
    blocks = [text("The same comparisons with the physics done right (docs/fidelity-switches.md): the "
                   "workflow's corrected-fidelity runs. Every design sees the same window, so a difference "
                   "between two designs is the designs' own."), corrected.conclusions()]
    for table in COMPARISON_TABLES:
        blocks += [corrected.table(table), corrected.figure(table)]
    return Section("section-corrected", "Corrected physics", blocks)
