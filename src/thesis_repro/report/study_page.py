"""The study page of a design grid: maps of the band statistics over the grid, and the best
design of every speed range, beside the report (``{report directory}/{grid name}.html``).

Every number comes from :func:`thesis_repro.studies.design_map.grid_study` (the workflow's plain
RK4 runs, compared with the baseline like ``thesis-repro compare``; the study page's job computes
and writes it, :func:`~thesis_repro.studies.design_map.write_grid_study`); nothing is computed here. A
map shows, per grid design, the change of the mean of a statistic over a speed range against the
baseline's mean over the same speeds (``mean(design) / mean(baseline) − 1``, in percent; blue is
lower, i.e. better). The first grid parameter runs down the map, the others across it.
"""

from __future__ import annotations

import itertools
import os
from pathlib import Path

from markupsafe import Markup

from thesis_repro.config.configuration import Config
from thesis_repro.config.design_grid import DesignGrid
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.report import figures
from thesis_repro.report.build import render, report_file
from thesis_repro.report.document import Cell, Figure, Section, Table, text
from thesis_repro.report.footer import collect
from thesis_repro.reproduction.comparison import STATISTICS, change_text
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import rpm_label, run_file
from thesis_repro.studies.design_map import GridStudy, required_grid

_STATISTIC_NAMES = {"sum": "band sum", "max": "band max"}


def study_page_file(config: Config) -> Path:
    """Where the study page of a configuration's grid goes: ``{grid name}.html`` beside the
    report (:func:`~thesis_repro.report.build.report_file`)."""
    return report_file(config).with_name(f"{required_grid(config).name}.html")


def _units(config: Config, grid: DesignGrid) -> dict[str, str]:
    parameters = absorber_type(config.design(grid.base)["type"]).PARAMETERS
    return {name: parameters[name].unit for name, _ in grid.parameters}


def _axis_labels(grid: DesignGrid, units: dict) -> tuple[list[str], list[str], str, str]:
    """Row labels (the first parameter's values), column labels (the combinations of the
    others) and the two axis names with units."""
    (first, first_values), rest = grid.parameters[0], grid.parameters[1:]
    rows = [f"{v:g}" for v in first_values]
    if not rest:
        return rows, [""], f"{first} ({units[first]})", ""
    columns = [", ".join(f"{v:g}" for v in combination)
               for combination in itertools.product(*(values for _, values in rest))]
    column_name = ", ".join(f"{name} ({units[name]})" for name, _ in rest)
    return rows, columns, f"{first} ({units[first]})", column_name


def _range_text(speed_range) -> str:
    low, high = (rpm_label(v) for v in speed_range)
    return f"{low} rev/min" if low == high else f"{low}–{high} rev/min"


def _maps_figure(study: GridStudy, fidelity: str, statistic: str, units: dict) -> Figure:
    grid = study.grid
    rows, columns, row_name, column_name = _axis_labels(grid, units)
    shape = (len(rows), len(columns))
    panels = {f"point {point}, {_range_text(speed_range)}":
              study.map(fidelity, speed_range, point, statistic).changes(grid.shape).reshape(shape)
              for point in THESIS_POINTS for speed_range in grid.speed_ranges}
    svg = figures.change_maps(panels, rows, columns, row_name, column_name, f"change against {grid.baseline}")
    return Figure(f"study-{fidelity}-{statistic}-maps",
                  f"{_STATISTIC_NAMES[statistic].capitalize()} over the grid against {grid.baseline}, "
                  f"{fidelity} fidelity", svg,
                  caption=f"Each cell: the mean {_STATISTIC_NAMES[statistic]} of a grid design over the range's "
                          f"speeds against {grid.baseline}'s mean over the same speeds, minus 1, in percent "
                          f"(blue: lower, i.e. better). A blank cell has no value (its run diverged or is missing).")


def _best_table(study: GridStudy, fidelity: str, units: dict, titles: dict) -> Table:
    grid = study.grid
    names = [name for name, _ in grid.parameters]
    body = []
    for speed_range in grid.speed_ranges:
        for point in THESIS_POINTS:
            for statistic in STATISTICS:
                best = study.map(fidelity, speed_range, point, statistic).best
                prefix = [_range_text(speed_range), str(point), _STATISTIC_NAMES[statistic]]
                if best is None:
                    body.append([*prefix, Cell("no design compared at every speed of the range", css="missing"),
                                 *([""] * (len(names) + 3))])
                    continue
                values = grid.values_of(best.design)
                body.append([*prefix, titles.get(best.design, best.design), *(f"{values[n]:g}" for n in names),
                             f"{best.mean_value:.6f}", f"{best.mean_baseline:.6f}",
                             Cell(change_text(best.relative, grid.baseline),
                                  css="ok" if best.relative < 0 else "fail")])
    return Table(f"study-{fidelity}-best", f"Best design per speed range, {fidelity} fidelity",
                 ["speeds", "point", "statistic", "best design", *(f"{n} ({units[n]})" for n in names),
                  "its mean (in)", f"{grid.baseline} mean (in)", "change"], body,
                 notes=["Best: the lowest mean of the statistic over the range among the grid designs compared "
                        f"with {grid.baseline} at every speed of the range."])


def _coverage(study: GridStudy, fidelity: str) -> list:
    """A line per grid design with a speed lacking a value in this fidelity (why)."""
    lacking = {c.design for m in study.maps if m.fidelity == fidelity for c in m.cells if not c.complete}
    return [text("{} has no value at every speed: {}.", design, study.reasons.get(design, "missing"))
            for design in sorted(lacking)]


def _fidelity_section(study: GridStudy, fidelity: str, units: dict, titles: dict) -> Section:
    blocks = [_best_table(study, fidelity, units, titles), *_coverage(study, fidelity),
              *(_maps_figure(study, fidelity, statistic, units) for statistic in STATISTICS)]
    return Section(f"study-{fidelity}", f"{fidelity.capitalize()} fidelity", blocks)


def study_sections(config: Config, study: GridStudy, report_link: str) -> list[Section]:
    """The page's sections: what the grid is, then per fidelity the best designs and the maps."""
    grid = study.grid
    units = _units(config, grid)
    titles = {name: entry.get("title", name) for name, entry in config.design_table.items()}
    parameters = "; ".join(f"{name} = {', '.join(f'{v:g}' for v in values)} {units[name]}"
                           for name, values in grid.parameters)
    speeds = config.speeds_rpm
    intro = [
        text("The grid {}: design {} ({}) with {} — {} designs, each run at {} speeds ({}–{} rev/min) in the "
             "{} fidelity; every grid design is compared with {} over each speed range ({}).",
             grid.name, grid.base, titles.get(grid.base, grid.base), parameters, len(grid.designs), len(speeds),
             rpm_label(min(speeds)), rpm_label(max(speeds)), " and ".join(study.fidelities), grid.baseline,
             "; ".join(_range_text(r) for r in grid.speed_ranges)),
        text("Band statistics: the sum and the largest FFT amplitude of the displacement of mass points 10 and 19 "
             "in 150–550 Hz (in), from the workflow's plain RK4 runs "
             "(<code>runs/{{fidelity}}/{{design}}/{{rpm}}.nc</code>), as in <code>thesis-repro compare</code>. "
             "The study's table is <code>study/{}.csv</code> in the results directory, its best designs "
             "<code>study/{}.json</code>. The full report of this configuration: <a href=\"{}\">{}</a>.",
             grid.name, grid.name, report_link, report_link),
    ]
    return [Section("study-grid", "The study", intro),
            *(_fidelity_section(study, fidelity, units, titles) for fidelity in study.fidelities)]


def build_study_page(config: Config, study: GridStudy, results_dir: Path | str, output: Path | str) -> Path:
    """Write the study page of ``study`` (``config``'s design grid, computed by
    :func:`~thesis_repro.studies.design_map.write_grid_study` from the results in
    ``results_dir``) to ``output`` (atomically)."""
    grid = study.grid
    results_dir, output = Path(results_dir), Path(output)
    report = report_file(config)
    link = Path(os.path.relpath(report.resolve(), output.resolve().parent)).as_posix()
    files = [run_file(f, d, rpm) for f in study.fidelities for d in [grid.baseline, *grid.designs]
             for rpm in config.speeds_rpm]
    provenance = collect(config, results_dir, files)
    title = f"Study {grid.name}: {grid.base} over {' × '.join(name for name, _ in grid.parameters)}"
    lead = Markup(text("Maps of the band statistics over the design grid {} and the best design of every speed "
                       "range, against {}; part of the reproduction of W. S. Pope (1997). Units: inch, "
                       "pound-force, second.", grid.name, grid.baseline).html)
    return write_text_atomic(render(study_sections(config, study, link), provenance, title, lead, catalogue=False),
                             output)
