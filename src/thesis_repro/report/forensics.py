"""The report's findings of the forensic search (issue 16; :mod:`thesis_repro.studies.forensics`).

One subsection per searched block: what was searched and why (the space file's description and
its entries), the search's counts, the ranking's top candidates with their distances (the
diff's relative errors), the best candidate's cells against the published values, and a plain
statement of what was and was not found. It reads ``results/forensics/`` only; without it the
section says the search was not run.
"""

from __future__ import annotations

import math
from pathlib import Path

from thesis_repro.report import figures
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Figure, Section, Table, text
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.studies.forensics.ranking import read_forensics

#: Candidates shown per block in the ranking table.
TOP = 10


def _float(value) -> float | None:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) else None


def best_plot(cells: list[dict]) -> str:
    """The best candidate's cells, computed against published [in], one marker kind per
    statistic, with the line computed = published."""
    figure, axes = figures._axes(5.2, 4.0)
    kinds: dict[str, list[tuple[float, float]]] = {}
    for cell in cells:
        published, computed = _float(cell["published"]), _float(cell["computed"])
        if published is not None and computed is not None:
            key = f"{cell['statistic']} {cell['point']}th (table {cell['table']})"
            kinds.setdefault(key, []).append((published, computed))
    values = [v for points in kinds.values() for p in points for v in p]
    for (label, points), marker in zip(sorted(kinds.items()), "osD^v<>ph*", strict=False):
        axes.plot([p for p, _ in points], [c for _, c in points], marker=marker, linestyle="", fillstyle="none",
                  markersize=5, label=label)
    if values:
        low, high = min(values), max(values)
        axes.plot([low, high], [low, high], color="grey", linewidth=0.8, linestyle="--", label="computed = published")
    axes.set_xlabel("published (in)")
    axes.set_ylabel("best candidate (in)")
    figures._legend(axes, loc="upper left")
    return figures.to_svg(figure)


def _ranking_table(block: str, entry: dict) -> Table:
    rows = []
    for row in entry["ranking"][:TOP]:
        reproduces = row["reproduces"] == "True"
        rows.append([row["rank"], Cell(row["label"]), row["entry"],
                     Cell(row["status"], css="ok" if row["status"] == "ok" else "missing"),
                     percent(_float(row["max_rel_error"])), percent(_float(row["mean_rel_error"])),
                     f"{row['within']}/{row['cells']}",
                     Cell("yes" if reproduces else "no", css="ok" if reproduces else "fail")])
    return Table(f"forensics-{block}-ranking", f"{block}: the {min(TOP, len(entry['ranking']))} nearest candidates",
                 ["rank", "candidate (--set)", "entry", "status", "max error", "mean error", "cells within",
                  "reproduces"],
                 rows, notes=[f"Distance = the diff's relative error over the block's counted cells at "
                              f"{', '.join(map(str, entry['speeds_rpm']))} rev/min; every candidate is in "
                              f"results/forensics/{block}.csv."])


def _statement(block: str, entry: dict) -> str:
    best = entry["best"]
    searched = (f"{entry['space_size']} candidates ({entry['cases']} cases, {entry['trajectories']} distinct "
                f"trajectories) searched; {entry['ran']} ran, {entry['diverged']} diverged")
    if entry["not_run"]:
        searched += f", {entry['not_run']} not run yet"
    if entry["reproduces"]:
        return (f"Found: {searched}. The candidate {best['label']} reproduces every published cell of the block "
                f"within the diff's tolerance (max {percent(best['max_rel_error'])}, mean "
                f"{percent(best['mean_rel_error'])}); it is the block's as-run configuration in runs.yaml.")
    if best["status"] != "ok":
        return (f"Not found: {searched}. No candidate ran to a result at every speed (best: {best['label']}, "
                f"{best['status']}); the block stays unreproducible.")
    return (f"Not found: {searched}. The nearest candidate, {best['label']}, is {percent(best['max_rel_error'])} "
            f"off at worst ({percent(best['mean_rel_error'])} on average; {best['outside']} of {best['cells']} cells "
            f"outside the tolerance); the block stays unreproducible.")


def forensics_section(results_dir: Path | str) -> Section:
    """The findings of the forensic search, or a note that it was not run."""
    summary = read_forensics(results_dir)
    title = "Forensic search: what produced the unreproduced cells"
    if summary is None:
        return Section("section-forensics", title, [text(
            "Not run. <code>snakemake -j2 forensics</code> runs every declared candidate of "
            "<code>config/forensics/*.yaml</code> and ranks them (results/forensics/); it is not part of the "
            "default target.")])
    intro = text("Every declared variation of the printed listings (config/forensics/*.yaml, each motivated in "
                 "its comments) was run through the normal case path at every unexplained speed of its block and "
                 "ranked by the diff's own measure ({}); the published tables were read only to rank. Tolerance "
                 "{}.", summary["measure"], percent(summary["tolerance"]))
    overview_rows = []
    subsections = []
    for block, entry in summary["blocks"].items():
        best = entry["best"]
        overview_rows.append([block, entry["space_size"], entry["cases"], entry["ran"], entry["diverged"],
                              Cell(best["label"]), percent(best["max_rel_error"]), percent(best["mean_rel_error"]),
                              Cell("yes" if entry["reproduces"] else "no",
                                   css="ok" if entry["reproduces"] else "fail")])
        blocks = [text("{}", entry["description"]),
                  text("<strong>{}</strong>", _statement(block, entry)),
                  _ranking_table(block, entry)]
        if entry["best_cells"]:
            blocks.append(Figure(f"forensics-{block}-best", f"{block}: best candidate against the published cells",
                                 best_plot(entry["best_cells"]),
                                 caption=f"{best['label']}: each published cell of the block (x) and its computed "
                                         f"value (y); on the dashed line they agree."))
        else:
            blocks.append(Figure(f"forensics-{block}-best", f"{block}: best candidate against the published cells",
                                 missing="no candidate has computed cells"))
        subsections.append(Section(f"section-forensics-{block}", f"Forensics: {block}", blocks))
    overview = Table("forensics-overview", "The search per block",
                     ["block", "candidates", "cases", "ran", "diverged", "best candidate", "max error", "mean error",
                      "reproduces"], overview_rows)
    return Section("section-forensics", title, [intro, overview], subsections)


def section(context: ReportContext) -> Section:
    """The section of the forensic search's findings (:func:`forensics_section` of the context's results)."""
    return forensics_section(context.results_dir)
