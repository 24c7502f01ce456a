"""Chapter Four of the report: Tables 3–11 and Figures 13–56 in the thesis's order.

Our curves are the thesis-fidelity cases of each printed block's run (:mod:`thesis_repro.reproduction.run_plan`:
*as run*, the run that reproduces the table; *as printed*, the listing's own configuration,
dotted); the published values are overlaid as open markers. A block whose case is not
available (not run by the workflow, unreproducible, diverged, missing) is named in the
caption with the reason.
"""

from __future__ import annotations

from thesis_repro.report import figures
from thesis_repro.report.catalogue import FIGURES, FREE_END_ONLY, STATISTIC_FIGURES
from thesis_repro.report.chapter_two import FREE_END_RPM
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Figure, Section, text
from thesis_repro.report.numeric_tables import thesis_table
from thesis_repro.reproduction.results import Case
from thesis_repro.spectral import THESIS_BAND_HZ, THESIS_POINTS, amplitude_spectrum
from thesis_repro.studies.spectrum_features import (
    drift_ratio,
    increases_at,
    largest_peak_near,
    psplot_test_signal,
    spectral_peaks,
)

#: Speeds of Figure 21 (the thesis: "all the speeds were not included in the interest of clarity").
FIGURE_21_RPM = (1500, 3000, 4500, 5500)
#: Speeds of Figure 28 and of the peak tables 6 and 10 [rev/min].
FIGURE_28_RPM = (2500, 5500)
PEAK_TABLE_RPM = 4500
#: Figures of each statistics table, and the peak figures of Tables 6 and 10.
TABLE_FIGURES = {3: (24, 25, 26, 27, 28), 4: (29, 30, 31, 32), 5: (33, 34, 35, 36), 6: (37, 38),
                 7: (39, 40, 41, 42), 8: (43, 44, 45, 46), 9: (47, 48, 49, 50), 10: (51, 52),
                 11: (53, 54, 55, 56)}


def _missing_note(cases: list[Case]) -> str:
    """One sentence naming the cases without statistics, grouped by their reason."""
    groups: dict[tuple[str, str, str], list[float]] = {}
    for case in cases:
        if not case.ok:
            speeds = groups.setdefault((case.label, case.status, case.reason), [])
            if case.rpm not in speeds:
                speeds.append(case.rpm)
    if not groups:
        return ""
    parts = [f"{label} at {', '.join(f'{r:g}' for r in speeds)} rev/min: {status} ({reason})"
             for (label, status, reason), speeds in groups.items()]
    return " Not drawn: " + "; ".join(parts) + "."


class ChapterFour:
    """Builds the subsections of Chapter Four from the diff and the results of ``context``."""

    def __init__(self, context: ReportContext):
        diff, results, reference = context.diff, context.results, context.settings.reference
        self.diff, self.results, self.reference = diff, results, reference
        self.plan = results.plan
        self.speeds = [float(r) for r in results.config.speeds_rpm]

    # -- helpers -----------------------------------------------------------------------------

    def _figure(self, number: int, svg: str, caption: str) -> Figure:
        return Figure(f"figure-{number}", FIGURES[number], svg, caption=caption, number=str(number))

    def _missing(self, number: int, reason: str) -> Figure:
        return Figure(f"figure-{number}", FIGURES[number], number=str(number), missing=f"Not drawn: {reason}")

    def _blocks(self, table: int) -> dict[str, dict[int, str]]:
        plan = self.plan.tables.get(table)
        return plan.blocks if plan else {}

    def _published(self, table: int, heading: str, statistic: str, point: int) -> dict:
        return {d.cell.rpm: d.cell.value for d in self.diff.cells
                if d.cell.table == table and d.cell.design == heading and d.cell.statistic == statistic
                and d.cell.point == point and d.cell.value is not None}

    # -- statistics against speed ------------------------------------------------------------

    def statistic_figure(self, number: int) -> Figure:
        """A figure of :data:`~thesis_repro.report.catalogue.STATISTIC_FIGURES`."""
        spec = STATISTIC_FIGURES[number]
        blocks = self._blocks(spec.table)
        if number in FREE_END_ONLY:
            blocks = {k: v for k, v in blocks.items() if k == "free_end"}
        ours, printed, published, cases = {}, {"__label__": "as printed"}, {}, []
        for heading, runs in blocks.items():
            for point in spec.points:
                run = runs[point]
                label = self.plan.titles[run] + (f", point {point}" if len(spec.points) > 1 else "")
                key = f"{spec.statistic}_{point}"
                for kind, target in (("as_run", ours), ("as_printed", printed)):
                    found = [self.results.published_run(run, rpm, kind) for rpm in self.speeds]
                    target[label] = {c.rpm: c.statistics[key] for c in found if c.ok}
                    if kind == "as_run":
                        cases += found
                published[label] = self._published(spec.table, heading, spec.statistic, point)
        what = "sum" if spec.statistic == "sum" else "maximum"
        points = " and ".join(f"{p}" for p in spec.points)
        svg = figures.statistic_vs_speed(ours, published, f"FFT amplitude {what}, point {points} (in)",
                                         secondary=printed)
        caption = (f"Table {spec.table}'s blocks, thesis fidelity: solid = as run (the run that reproduces the "
                   f"table), dotted = the listing as printed, open circles = published.{_missing_note(cases)}")
        return self._figure(number, svg, (spec.note + " " if spec.note else "") + caption)

    # -- the free end at 4000 rev/min (Figures 13-21) ----------------------------------------

    def figure_13(self) -> Figure:
        """Figure 13: the Appendix A test signal's spectrum [Hz], peaks against the known components."""
        known = [float(f) for f in self.reference["psplot_test_hz"]]
        signal = psplot_test_signal(known)
        frequency, amplitude = amplitude_spectrum(signal)
        found = spectral_peaks(signal, low_hz=0.0, high_hz=max(known) + 20.0, relative_height=0.2)
        offsets = [min(abs(f - k) for f in found) for k in known] if found else []
        svg = figures.spectrum_plot(frequency, {"PSPlot convention |X_k|": amplitude}, xlim=(0, 250),
                                    marks={f"{k:g} Hz (known component)": k for k in known},
                                    ylabel="FFT amplitude (signal units)")
        worst = f"{max(offsets):.2f}" if offsets else "—"
        return self._figure(13, svg, (
            f"The Appendix A test signal (five sines of amplitude 10 at {', '.join(f'{k:g}' for k in known)} Hz, "
            f"sampled every 0.0002 s, 4096 samples) analysed with thesis_repro.spectral. Our peaks lie within "
            f"{worst} Hz of the known frequencies (the DFT bin is 1.22 Hz; the thesis: within ±0.53 Hz)."))

    def _free_end(self) -> Case:
        return self.results.published_run("free_end", FREE_END_RPM)

    def time_figure(self, number: int, point: int) -> Figure:
        """Figures 14, 15: displacement [in] over time [s] of ``point``, free end at 4000 rev/min."""
        case = self._free_end()
        if not case.ok:
            return self._missing(number, f"{case.label} at {FREE_END_RPM} rev/min: {case.status} ({case.reason})")
        time_s, _, y = self.results.series(case, point)
        quoted = self.reference["free_end_4000_range_in"][point]
        svg = figures.time_history_plot(time_s, y, reference={f"{k}": v for k, v in quoted.items()})
        return self._figure(number, svg, (
            f"Point {point}, {case.label}, {case.file}: between {y.max():.6f} and {y.min():.6f} in, mean "
            f"{y.mean():.6f} in (the thesis text: between {quoted['high']} and {quoted['low']} in, mean "
            f"{quoted['mean']} in, dashed)."))

    def spectrum_figure(self, number: int, point: int, band_only: bool) -> Figure:
        """Figures 16–19: the PSPlot spectrum of ``point`` (whole, or the 150–550 Hz band), free end
        at 4000 rev/min."""
        case = self._free_end()
        if not case.ok:
            return self._missing(number, f"{case.label} at {FREE_END_RPM} rev/min: {case.status} ({case.reason})")
        time_s, listing_time, y = self.results.series(case, point)
        frequency, amplitude = amplitude_spectrum(y)
        quoted = self.reference["half_order_peak_hz"]
        if band_only:
            svg = figures.spectrum_plot(frequency, {f"point {point}": amplitude}, xlim=THESIS_BAND_HZ,
                                        band_hz=THESIS_BAND_HZ)
            found = spectral_peaks(y, low_hz=THESIS_BAND_HZ[0], high_hz=THESIS_BAND_HZ[1], relative_height=0.2)
            caption = (f"Band 150–550 Hz of point {point}, {case.file}; peaks above 20 % of the band maximum at "
                       f"{', '.join(f'{f:.2f}' for f in found)} Hz.")
            return self._figure(number, svg, caption)
        half = largest_peak_near(y, quoted["frequency_hz"], 5.0)
        ratio = drift_ratio(time_s, listing_time)
        svg = figures.spectrum_plot(frequency, {f"point {point}": amplitude}, band_hz=THESIS_BAND_HZ,
                                    xlim=(0, 1300), log=True,
                                    marks={f"{quoted['frequency_hz']} Hz (thesis: half order)":
                                           quoted["frequency_hz"]})
        return self._figure(number, svg, (
            f"Point {point}, {case.file}, PSPlot convention (0 Hz bin = the mean deflection). The half-order peak "
            f"is at {half:.2f} Hz: 0.5 × {FREE_END_RPM}/60 Hz × {ratio:.6f}, the listing's clock rate (thesis: "
            f"{quoted['frequency_hz']} Hz; exact time would give {0.5 * FREE_END_RPM / 60:.2f} Hz)."))

    def _peaks(self, case: Case, point: int) -> list:
        return self.results.peaks(case, point) if case.ok else []

    def figure_20(self) -> Figure:
        """Figure 20: band peaks [Hz, in] of both points, free end at 4000 rev/min."""
        case = self._free_end()
        if not case.ok:
            return self._missing(20, f"{case.label} at {FREE_END_RPM} rev/min: {case.status} ({case.reason})")
        panel = {f"point {p}": self._peaks(case, p) for p in THESIS_POINTS}
        svg = figures.peaks_plot({f"{case.label}, {FREE_END_RPM} rev/min": panel})
        return self._figure(20, svg, f"Band peaks (local maxima ≥ 1 % of the band maximum) of {case.file}.")

    def figure_21(self) -> Figure:
        """Figure 21: band peaks of point 19 of the free end at several speeds."""
        cases = [self.results.published_run("free_end", rpm) for rpm in FIGURE_21_RPM]
        panel = {f"{c.rpm:g} rev/min": self._peaks(c, 19) for c in cases if c.ok}
        if not panel:
            return self._missing(21, _missing_note(cases).strip())
        counts = ", ".join(f"{len(v)} at {k}" for k, v in panel.items())
        svg = figures.peaks_plot({"Free End (as run), point 19": panel})
        return self._figure(21, svg, (f"Band peaks of point 19: {counts} (thesis: as many as 28 peaks at 1500 "
                                      f"RPM, as few as 9 at 5500 RPM; our peak threshold is 1 % of the band "
                                      f"maximum).{_missing_note(cases)}"))

    def figure_28(self) -> Figure:
        """Figure 28: band peaks of point 19 of Table 3's blocks at 2500 and 5500 rev/min."""
        blocks = self._blocks(3)
        panels, cases = {}, []
        for rpm in FIGURE_28_RPM:
            panel = {}
            for runs in blocks.values():
                case = self.results.published_run(runs[19], rpm)
                if not case.ok:
                    cases.append(case)
                    case = self.results.published_run(runs[19], rpm, "as_printed")
                cases.append(case)
                if case.ok:
                    panel[case.label] = self._peaks(case, 19)
            panels[f"{rpm} rev/min, point 19"] = panel
        svg = figures.peaks_plot(panels)
        return self._figure(28, svg, ("Band peaks of point 19 of Table 3's blocks; a block that no run reproduces "
                                      f"at a speed is drawn as printed.{_missing_note(cases)}"))

    def peak_figure(self, number: int, table: int, increase: bool) -> Figure:
        """Figures 37, 51 (peaks of both points) and 38, 52 (increase over the free end)."""
        plan = self.plan.tables.get(table)
        if plan is None:
            return self._missing(number, f"Table {table} has no run configuration")
        panels, published, cases = {}, {}, []
        for point in THESIS_POINTS:
            title = f"point {point}, {PEAK_TABLE_RPM} rev/min"
            panel, reference = {}, {}
            found = {heading: self.results.published_run(runs[point], PEAK_TABLE_RPM)
                     for heading, runs in plan.blocks.items()}
            cases += found.values()
            base = found[plan.increase_over]
            for heading, case in found.items():
                cells = [d.cell for d in self.diff.cells if d.cell.table == table and d.cell.point == point
                         and d.cell.design == heading and d.cell.value is not None]
                label = self.plan.titles[plan.blocks[heading][point]]
                if increase:
                    if heading == plan.increase_over:
                        continue
                    printed = [(c.frequency_hz, c.value) for c in cells if c.statistic == "peak_increase"]
                    if case.ok and base.ok:
                        peaks = [f for f, _ in self._peaks(case, point)]
                        _, _, y = self.results.series(case, point)
                        _, _, y0 = self.results.series(base, point)
                        panel[label] = increases_at(y, y0, peaks)
                    reference[label] = printed
                else:
                    panel[label] = self._peaks(case, point)
                    reference[label] = [(c.frequency_hz, c.value) for c in cells if c.statistic == "peak"]
            panels[title], published[title] = panel, reference
        what = ("the increase of each band peak's amplitude over the free end's at the same bin"
                if increase else "band peaks")
        svg = figures.peaks_plot(panels, published=published,
                                 ylabel="amplitude increase (in)" if increase else "FFT amplitude (in)")
        note = f" {plan.note}." if plan.note else ""
        return self._figure(number, svg, (f"Table {table} at {PEAK_TABLE_RPM} rev/min: {what} (bars, as run), "
                                          f"published values as open circles on the run each printed column "
                                          f"holds.{note}{_missing_note(cases)}"))

    # -- sections ----------------------------------------------------------------------------

    def _table_figures(self, table: int) -> list[Figure]:
        found = []
        for number in TABLE_FIGURES[table]:
            if number in STATISTIC_FIGURES:
                found.append(self.statistic_figure(number))
            elif number == 28:
                found.append(self.figure_28())
            else:
                found.append(self.peak_figure(number, table, increase=number in (38, 52)))
        return found

    def free_end_section(self) -> Section:
        """Figures 13–23."""
        return Section("chapter-four-free-end", "PSPlot test and the free end: Figures 13–23", [
            self.figure_13(), self.time_figure(14, 10), self.time_figure(15, 19),
            self.spectrum_figure(16, 10, False), self.spectrum_figure(17, 19, False),
            self.spectrum_figure(18, 10, True), self.spectrum_figure(19, 19, True),
            self.figure_20(), self.figure_21(), self.statistic_figure(22), self.statistic_figure(23)])

    def table_section(self, table: int) -> Section:
        """Thesis table ``table`` (3–11) with its figures."""
        numbers = TABLE_FIGURES[table]
        return Section(f"chapter-four-table-{table}", f"Table {table} with Figures {numbers[0]}–{numbers[-1]}",
                       [thesis_table(self.diff, table), *self._table_figures(table)])


def section(context: ReportContext) -> Section:
    """Chapter Four: the free end, then Tables 3–11 with their figures."""
    builder = ChapterFour(context)
    return Section("chapter-four", "Chapter Four: results", [
        text("Every numeric table shows, per printed cell, the published value, ours <em>as run</em> (the run "
             "that reproduces the table, docs/reproduction-notes.md) and <em>as printed</em> (the Appendix A "
             "listing's own "
             "configuration), each with its relative error; green within the tolerance, red outside, amber outline "
             "= flagged cell, grey = not computed (footnotes give the reason)."),
    ], [builder.free_end_section(), *(builder.table_section(t) for t in range(3, 12))])
