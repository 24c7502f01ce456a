"""The report's sections beyond the thesis: modes, Campbell diagram, RK4 against
the exact steady state, the dense sweep with order tracking, and the tuned absorbers.

Everything is read from the workflow's ``results/beyond/`` files (:mod:`.beyond_data`); a
file not computed yet is named instead. Sentences with numbers are generated from the data.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from thesis_repro.report import figures
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Figure, Section, Table, Text, text
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS
from thesis_repro.studies.beyond_thesis import AGREEMENT, resonance_evidence

#: Engine orders drawn as lines in the order-tracking figure.
TRACKED_ORDERS = (0.5, 1.0, 2.0, 3.0, 4.0)


def _open(path: Path) -> xr.Dataset | None:
    if not path.is_file():
        return None
    with xr.open_dataset(path) as dataset:
        return dataset.load()


def _missing(path: Path) -> Text:
    return text("Not computed yet: {} (run <code>snakemake -j2</code>).", path)


def _skipped(data: xr.Dataset | None) -> list[Text]:
    """The designs an analysis skipped (a rigid-body mode), named, from the dataset's ``skipped``."""
    if data is None or not data.attrs.get("skipped"):
        return []
    return [text("Skipped: {}.", line) for line in str(data.attrs["skipped"]).split("; ")]


class Beyond:
    """Builds the subsections from the analyses beyond the thesis (``beyond/`` in the results of ``context``)."""

    def __init__(self, context: ReportContext):
        results, reference = context.results, context.settings.reference
        self.results = results
        self.reference = reference
        self.layout = results.layout
        self.config = results.config

    def _title(self, design: str) -> str:
        return self.config.design_title(design)

    # -- modes and Campbell --------------------------------------------------------------------

    def modes(self) -> Section:
        """Natural frequencies [Hz] and damping ratios of every design, mode shapes of the first."""
        path = self.layout.modes
        data = _open(path)
        if data is None:
            return Section("beyond-modes", "Natural frequencies and mode shapes", [_missing(path)])
        rows = [[self._title(str(d)), *(Cell(f"{f:.1f}", f"ζ = {z:.3g}") if np.isfinite(f) else ""
                                        for f, z in zip(data["frequency_hz"].sel(design=d).values,
                                                        data["damping_ratio"].sel(design=d).values, strict=True))]
                for d in data["design"].values]
        table = Table("beyond-modes-table", f"Lowest damped modes at {data.attrs['rpm']:g} rev/min (corrected machine)",
                      ["design", *(f"mode {m} (Hz)" for m in data["mode"].values)], rows,
                      notes=["thesis_repro.frequency.modal on the linear model of thesis_repro.frequency.linear "
                             "(the RK4 kernel's own "
                             "arrays): damped frequency, damping ratio ζ below."])
        first = str(data["design"].values[0])
        shapes = {f"mode {m}: {data['frequency_hz'].sel(design=first, mode=m).item():.0f} Hz":
                  data["shape"].sel(design=first, mode=m).values for m in data["mode"].values[:4]}
        figure = Figure("beyond-mode-shapes", f"Mode shapes of {self._title(first)}",
                        figures.mode_shapes_plot(data["point"].values, shapes),
                        caption="Displacement part of the four lowest damped modes, largest component 1.")
        return Section("beyond-modes", "Natural frequencies and mode shapes", [table, figure, *_skipped(data)])

    def campbell(self) -> Section:
        """The Campbell diagram [Hz against rev/min] with the thesis's and the literature's values, the
        critical speeds, and the sentence on the thesis's 374.53 Hz."""
        path = self.layout.campbell
        data = _open(path)
        if data is None:
            return Section("beyond-campbell", "Campbell diagram", [_missing(path)])
        resonance = self.reference["resonance"]
        marks = [(resonance["rpm"], resonance["frequency_hz"], f"thesis: {resonance['frequency_hz']} Hz at "
                                                                 f"{resonance['rpm']} RPM")]
        marks += [(entry.get("rpm"), entry["frequency_hz"], entry["source"]) for entry in self.reference["literature"]]
        panels = {self._title(str(d)): (data["rpm"].values, data["frequency_hz"].sel(design=d).values)
                  for d in data["design"].values}
        svg = figures.campbell_plot(panels, data["order"].values, data["rpm"].values, marks=marks)
        figure = Figure("beyond-campbell-figure", "Campbell diagram: natural frequencies and engine orders", svg,
                        caption=f"Damped natural frequencies (coloured) of the corrected machine against speed; grey: "
                                f"engine orders {data['order'].values[0]:g}–{data['order'].values[-1]:g} (solid "
                                f"integer, dotted half orders); shaded: the 150–550 Hz band; star: the thesis's "
                                f"resonance; crosses and dashed lines: the literature values of Chapter One.")
        rows = [[self._title(str(d)), f"{o:g}", f"{m}", f"{r:.0f}", f"{f:.1f}", f"{z:.3g}"] for d, o, m, r, f, z in zip(
            data["critical_design"].values, data["critical_order"].values, data["critical_mode"].values,
            data["critical_rpm"].values, data["critical_frequency_hz"].values, data["critical_damping_ratio"].values,
            strict=True)]
        designs = [str(d) for d in data["design"].values]
        without = [self._title(d) for d in designs if d not in set(map(str, data["critical_design"].values))]
        critical = Table("beyond-critical-speeds", "Critical speeds (order line = natural frequency)",
                         ["design", "order", "mode", "rpm", "Hz", "ζ"], rows,
                         notes=[f"No crossing in {data['rpm'].values[0]:g}–{data['rpm'].values[-1]:g} rev/min: "
                                f"{', '.join(without) or 'none'}."])
        return Section("beyond-campbell", "Campbell diagram",
                       [figure, critical, self._resonance_text(data), *_skipped(data)])

    def _resonance_text(self, data: xr.Dataset):
        found = resonance_evidence(data, self.reference["resonance"])
        rpm, hz, order, nearest_order = found.rpm, found.frequency_hz, found.order, found.nearest_order
        design, nearest = found.design, found.nearest_hz
        return text("The thesis's resonance, {} Hz at {} RPM, lies on engine order {} ({} × {} RPM / 60 = {} Hz; "
                    "with the listing's clock at 0.953674 × real time the order-{} excitation is at {} Hz). The "
                    "{}'s natural frequency nearest to it at {} RPM is {} Hz ({} % away): the thesis's peak is a "
                    "forced response, not a resonance of this model.", hz, f"{rpm:g}", f"{order:.3f}",
                    f"{nearest_order:g}", f"{rpm:g}", f"{nearest_order * rpm / 60:.1f}", f"{nearest_order:g}",
                    f"{0.953674 * nearest_order * rpm / 60:.1f}", self._title(design), f"{rpm:g}", f"{nearest:.1f}",
                    f"{100 * (nearest / hz - 1):+.0f}")

    # -- RK4 against the frequency domain ------------------------------------------------------

    def agreement(self) -> Section:
        """RK4 against the exact steady state: the largest relative difference per design and statistic."""
        path = self.layout.agreement
        data = _open(path)
        if data is None or data.sizes.get("case", 0) == 0:
            blocks = [_missing(path)] if data is None else [text("No corrected-fidelity RK4 run to compare."),
                                                            *_skipped(data)]
            return Section("beyond-agreement", "RK4 against the exact steady state", blocks)
        rows = []
        worst_all = 0.0
        for design in dict.fromkeys(map(str, data["design"].values)):
            mine = data.where(data["design"] == design, drop=True)
            worst = {k: float(np.max(np.abs(mine[f"relative_{k}"].values))) for k in STATISTIC_FIELDS}
            worst_all = max(worst_all, *worst.values())
            rows.append([self._title(design), f"{mine.sizes['case']}",
                         *(Cell(f"{worst[k]:.1e}", css="ok" if worst[k] <= AGREEMENT else "fail")
                           for k in STATISTIC_FIELDS)])
        within = int(np.sum(np.all([np.abs(data[f"relative_{k}"].values) <= AGREEMENT for k in STATISTIC_FIELDS],
                                   axis=0)))
        table = Table("beyond-agreement-table", "Largest relative difference, steady state vs RK4, per design",
                      ["design", "speeds", *(f"{k.replace('_', ' ')}th" for k in STATISTIC_FIELDS)], rows,
                      notes=[data.attrs.get("comment", "")])
        return Section("beyond-agreement", "RK4 against the exact steady state", [
            text("Band statistics of the workflow's corrected RK4 runs against the exact periodic steady state "
                 "(thesis_repro.frequency.steady_state), same sample times: {} of {} cases agree within {} in all four "
                 "statistics; the largest difference is {}.", within, data.sizes["case"], f"{AGREEMENT:g}",
                 f"{worst_all:.1e}"), table, *_skipped(data)])

    # -- dense sweep ---------------------------------------------------------------------------

    def sweep(self) -> Section:
        """The dense sweep of the band sums [in] with the RK4 runs, order tracking and waterfall."""
        designs = list(self.config.designs)
        found = {d: _open(self.layout.sweep(d)) for d in designs}
        missing = [d for d, data in found.items() if data is None]
        blocks = [text("Not computed yet: the sweeps of {} (run <code>snakemake -j2</code>).", ", ".join(missing))
                  ] if missing else []
        blocks += [line for data in found.values() for line in _skipped(data)]
        found = {d: data for d, data in found.items() if data is not None and not data.attrs.get("skipped")}
        if not found:
            return Section("beyond-sweep", "Dense sweep and order tracking", blocks)
        for point in (19, 10):
            curves = {self._title(d): (data["rpm"].values, data["sum"].sel(point=point).values)
                      for d, data in found.items()}
            marks = {self._title(d): {c.rpm: c.statistics[f"sum_{point}"] for rpm in self.config.speeds_rpm
                                      for c in [self.results.plain("corrected", d, float(rpm))] if c.ok}
                     for d in found}
            blocks.append(Figure(f"beyond-sweep-{point}", f"Dense sweep: band sum at point {point}",
                                 figures.sweep_plot(curves, marks, f"FFT amplitude sum, point {point} (in)",
                                                    log=True),
                                 caption="Lines: the exact steady state every "
                                         f"{np.diff(next(iter(found.values()))['rpm'].values[:2])[0]:g} rev/min; "
                                         "circles: the workflow's corrected RK4 runs."))
        rows = []
        for design, data in found.items():
            total = data["sum"].sel(point=19)
            rows.append([self._title(design), f"{float(total.min()):.3f}", f"{float(total.max()):.3f}",
                         f"{float(total.rpm.values[int(np.argmax(total.values))]):g}", f"{float(total.mean()):.3f}"])
        blocks.append(Table("beyond-sweep-table", "Dense sweep of the band sum at point 19",
                            ["design", "min (in)", "max (in)", "at rpm", "mean (in)"], rows))
        first = next(iter(found.values()))
        orders = first["order"].values
        lines = {f"order {o:g}": first["order_amplitude"].sel(order=o, point=19).values for o in TRACKED_ORDERS
                 if o in orders}
        blocks.append(Figure("beyond-order-tracking", f"Order tracking of {self._title(next(iter(found)))}, point 19",
                             figures.sweep_plot({k: (first["rpm"].values, v) for k, v in lines.items()}, {},
                                                "order amplitude (in)", log=True),
                             caption="Amplitude of single engine orders of the exact steady state against speed."))
        panels = {self._title(d): (data["rpm"].values, data["order_amplitude"].sel(point=19).values)
                  for d, data in found.items()}
        blocks.append(Figure("beyond-waterfall", "Waterfall: order amplitude at point 19 over speed and order",
                             figures.order_maps(panels, orders),
                             caption="Each panel one design (log colour scale, rasterised inside the SVG)."))
        return Section("beyond-sweep", "Dense sweep and order tracking", blocks)

    # -- tuning --------------------------------------------------------------------------------

    def tuning(self, designs: list[str], tuned: list[str]) -> Section:
        """The tuned absorbers: ``designs`` are the tuning designs of the report configuration,
        ``tuned`` those the workflow runs (and so tunes)."""
        found = {d: _open(self.layout.tuning(d)) for d in tuned}
        rows, sentences, groups, series = [], [], [], {}
        for design in designs:
            if design not in tuned:
                rows.append([self._title(design), Cell("not run", "not among the workflow's designs", "missing"),
                             "", "", "", "", ""])
        for design, data in found.items():
            if data is None:
                rows.append([self._title(design), Cell("not computed", css="missing"), "", "", "", "", ""])
                continue
            series[self._title(design)] = list(data["objective"].values)
            for index in data["range"].values:
                entry = data.sel(range=index)
                span = f"{entry['range_low'].item():g}–{entry['range_high'].item():g}"
                if span not in groups:
                    groups.append(span)
                parameters = ", ".join(f"{p} = {v:.4g} {u}" for p, v, u in zip(
                    data["parameter"].values, entry["best"].values, data["unit"].values, strict=True))
                check = entry["check_steady"].item() / entry["check_rk4"].item() - 1
                gain = entry["objective"].item() / entry["baseline_objective"].item() - 1
                rows.append([self._title(design), span, Cell(parameters, css="text"),
                             f"{entry['start_objective'].item():.3f} → {entry['objective'].item():.3f}",
                             Cell(f"{entry['baseline_objective'].item():.3f}", f"{100 * gain:+.1f} %",
                                  "ok" if gain < 0 else "fail"),
                             f"{entry['check_rpm'].item():g}", f"{check:+.1e}"])
        if series:
            baseline = next(d for d in found.values() if d is not None)
            series["Free End"] = list(baseline["baseline_objective"].values)
            for index, span in enumerate(groups):
                label, value = min(((label, values[index]) for label, values in series.items()),
                                   key=lambda item: item[1])
                sentences.append(f"{span} rev/min: {label}, J = {value:.3f} in "
                                 f"({100 * (value / series['Free End'][index] - 1):+.1f} % against the free end)")
            for design, data in found.items():
                if data is not None:
                    shapes = "; ".join(
                        f"{data['range_low'].values[i]:g}–{data['range_high'].values[i]:g}: " + ", ".join(
                            f"{p} {v:.3g}"
                            for p, v in zip(data["parameter"].values, data["best"].values[i], strict=True))
                        for i in range(data.sizes["range"]))
                    sentences.append(f"best {self._title(design)} by range: {shapes}")
        blocks = [Table("beyond-tuning-table", "Tuned absorbers inside the thesis's envelope",
                        ["design", "range (rev/min)", "best parameters", "J start → best (in)", "free end J (in)",
                         "RK4 check at (rev/min)", "steady/RK4 − 1"], rows,
                        notes=["J = mean band sum at point 19 over 16 speeds of the range (exact steady state, "
                               "thesis_repro.frequency.tuning, Powell); second line of the free-end column: the tuned "
                               "design's J against it."])]
        if series:
            blocks.insert(0, text("Lowest J per speed range, tuned designs and the free end — {}.",
                                  ". ".join(sentences)))
            blocks.append(Figure("beyond-tuning-figure", "Best objective per speed range",
                                 figures.grouped_bars(groups, series, "J: mean band sum, point 19 (in)"),
                                 caption="Each tuned design's best J and the free end's, per speed range."))
        return Section("beyond-tuning", "Tuning the absorbers for a speed range", blocks)



def section(context: ReportContext) -> Section:
    """The section: modes, Campbell diagram, agreement, sweep, and the tuning of the report
    settings' tuning designs (those the workflow runs are tuned)."""
    settings = context.settings
    designs, tuned = list(settings.tuning_designs), settings.tuned_designs(context.config)
    beyond = Beyond(context)
    return Section("section-beyond", "Beyond the thesis", [
        text("Analyses the thesis had no tool for (docs/beyond-the-thesis.md), for every design the workflow "
             "runs, on the corrected machine.")],
        [beyond.modes(), beyond.campbell(), beyond.agreement(), beyond.sweep(), beyond.tuning(designs, tuned)])
