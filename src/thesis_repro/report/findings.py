"""The findings section: each finding of the reproduction audit (docs/reproduction-notes.md) with
our own evidence — the quirk ablation, the per-table run windows, the flagged cells, the
elastomer divergence, the window artefacts and the rest. Every number is computed by the
workflow or by :mod:`thesis_repro.studies` (:mod:`~thesis_repro.studies.findings_evidence`,
:mod:`~thesis_repro.studies.spectrum_features`, :mod:`~thesis_repro.studies.ablation`); the
kernel's speed is read from the run records of the case files the report reads.
"""

from __future__ import annotations

import json

from thesis_repro.report.chapter_two import FREE_END_RPM
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Section, Table, text
from thesis_repro.report.numeric_tables import FLAG_NAMES
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.model_tables import mass_table
from thesis_repro.reproduction.run_plan.plan import KINDS
from thesis_repro.spectral import band_bins, frequency_resolution_hz
from thesis_repro.storage.layout import display_path
from thesis_repro.studies.ablation import ablated_switches, ablation_speeds, baseline_diff, override_text, read_ablation
from thesis_repro.studies.findings_evidence import kernel_speed, spread, window_artefacts
from thesis_repro.studies.spectrum_features import drift_ratio, largest_peak_near

NOT_COMPUTED = "not computed yet: run <code>snakemake -j2</code>"


def _summary_row(rows: list[dict], table: int, block: str = "all") -> dict | None:
    return next((r for r in rows if r["table"] == table and r["block"] == block), None)


def _error_cells(row: dict | None, kind: str = "as_run") -> list:
    if row is None or not row[f"{kind}_n"]:
        return [Cell("not run", css="missing"), "", ""]
    return [str(row[f"{kind}_n"]), percent(row[f"{kind}_mean"]), percent(row[f"{kind}_max"])]


class Findings:
    """Builds the findings' evidence from the results of ``context``."""

    def __init__(self, context: ReportContext):
        config, settings, diff, results = context.config, context.settings, context.diff, context.results
        self.config, self.settings, self.diff, self.results = config, settings, diff, results
        self.run_records = context.run_records
        self.plan = results.plan
        self.summary = diff.summary()

    # -- the ablation --------------------------------------------------------------------------

    def ablation(self) -> list:
        """The ablation table and the sentence it supports: which switches, turned off alone, move
        the tables beyond the diff's tolerance (largest error of the blocks ablated)."""
        table, worst = self.ablation_table()
        beyond = [f"{s} ({percent(v)})" for s, v in worst.items() if v > self.diff.tolerance]
        within = [f"{s} ({percent(v)})" for s, v in worst.items() if v <= self.diff.tolerance]
        if not worst:
            return [table]
        return [table, text("Turned off alone, these switches move the ablated blocks beyond the {} tolerance "
                            "(largest error): {}. These leave them within it: {}.", percent(self.diff.tolerance),
                            ", ".join(beyond) or "none", ", ".join(within) or "none")]

    def ablation_table(self) -> tuple[Table, dict]:
        """Per ablated switch: the table error with every switch on and with this one off; and the
        largest error with each computed switch off (relative)."""
        rows, notes, worst = [], [], {}
        baselines = {}
        ablated = ablated_switches(self.config, self.settings)
        for switch, group in self.settings.ablation_switches.items():
            thesis = self.config.fidelity(self.plan.fidelity)["switches"][switch]
            head = [Cell(switch, css="code"), override_text(thesis), override_text(group.switches[switch])]
            if switch not in ablated:
                rows.append([*head, ", ".join(map(str, group.tables)), ", ".join(group.runs),
                             Cell("not run", css="missing", mark="*"), "", "", "", "", "", ""])
                continue
            if group.name not in baselines:
                try:
                    baselines[group.name] = baseline_diff(self.config, self.settings, group,
                                                          self.results.results_dir).summary()
                except ValueError as error:  # ConfigError: no tables yet
                    baselines[group.name] = []
                    notes.append(f"baseline of group {group.name}: {error}")
            computed = read_ablation(self.results.results_dir, switch)
            for table in group.tables:
                base = _summary_row(baselines[group.name], table)
                off = _summary_row(computed["summary"], table) if computed else None
                factor = ""
                if off and off["as_run_n"]:
                    worst[switch] = max(worst.get(switch, 0.0), off["as_run_max"])
                if base and off and base["as_run_n"] and off["as_run_n"] and base["as_run_mean"]:
                    factor = f"× {off['as_run_mean'] / base['as_run_mean']:.3g}"
                rows.append([*head, f"{table}", ", ".join(group.runs),
                             *_error_cells(base), *(_error_cells(off) if computed else
                                                    [Cell("not computed", css="missing"), "", ""]), factor])
        speeds = ", ".join(f"{r:g}" for r in ablation_speeds(self.config, self.settings)) or "no speed"
        notes.insert(0, f"Each switch is turned alone, in the as-run configuration of the listed blocks, at "
                        f"{speeds} rev/min ({display_path(self.settings.source)}); errors are relative, over the "
                        f"printed cells of those blocks at those speeds that a run reproduces (flagged cells "
                        f"excluded), computed by thesis_repro.reproduction.diff. “× k”: mean error with the "
                        f"switch off over the mean error as run.")
        if len(ablated) < len(self.settings.ablation_switches):
            notes.append("[*] not run: the workflow does not run every design of the group's blocks, or none of "
                         "the ablation speeds.")
        return Table("findings-ablation", "Quirk ablation: the table error with one switch turned off",
                     ["switch", "thesis", "turned to", "table", "blocks", "n", "mean", "max", "n", "mean", "max",
                      "mean ratio"], rows,
                     header_groups=[("", 5), ("as run (every quirk on)", 3), ("this switch off", 3), ("", 1)],
                     notes=notes), worst

    # -- run windows ---------------------------------------------------------------------------

    def windows_table(self) -> Table:
        """Every printed block: its run as run and as printed, and the diff's error of each."""
        rows = []
        for number, table in sorted(self.plan.tables.items()):
            for heading, runs in table.blocks.items():
                row = _summary_row(self.summary, number, heading)
                for run in dict.fromkeys(runs.values()):
                    rows.append([str(number), heading, run, Cell(self.plan.describe(run, "as_run"), css="code"),
                                 *_error_cells(row)[1:], Cell(self.plan.describe(run, "as_printed"), css="code"),
                                 *_error_cells(row, "as_printed")[1:]])
        return Table("findings-windows", "Per-table run windows: what reproduces each printed block",
                     ["table", "block", "run", "as run (design and --set overrides by speed)", "mean", "max",
                      "as printed (the listing)", "mean", "max"], rows,
                     notes=[f"From {display_path(self.plan.source)} (resolved by thesis_repro.reproduction.run_plan); "
                            f"errors from the diff summary, as in thesis-repro diff."])

    # -- flagged cells -------------------------------------------------------------------------

    def flagged_table(self) -> Table:
        """The published cells flagged as typos or inconsistent copies, with our values."""
        rows = []
        for d in self.diff.cells:
            if d.flag not in ("typo", "inconsistent"):
                continue
            found = d.as_run
            ours = f"{found.value:.6f}" if found.value is not None else found.status
            css = {"ok": "ok", "outside": "fail", "unreproducible": "unreproducible"}.get(found.status, "missing")
            rows.append([str(d.cell.table), d.cell.design, f"{d.cell.rpm}", f"{d.cell.point}",
                         d.cell.statistic + (f" {d.cell.frequency_hz:g} Hz" if d.cell.frequency_hz else ""),
                         d.cell.value_text, Cell(ours, percent(found.rel_error), css),
                         Cell(FLAG_NAMES[d.flag], css="text"), Cell(d.cell.note, css="text")])
        notes = [f"Table {n}: {t.note}" for n, t in sorted(self.plan.tables.items()) if t.note]
        return Table("findings-typos", "Suspected typos and inconsistent printed copies",
                     ["table", "block", "rpm", "point", "statistic", "published", "ours (as run)", "flag",
                      "transcription note"], rows,
                     notes=["Flagged cells are left out of the diff's means and never fail it.", *notes])

    def reduced_precision(self) -> list:
        """How the cells printed to reduced precision compare (within one unit of the last digit)."""
        cells = [d for d in self.diff.cells if d.flag == "reduced_precision"]
        if not cells:
            return []
        blocks = sorted({f"Table {d.cell.table} {d.cell.design}" for d in cells})
        agree = sum(d.as_run.status == "ok" for d in cells)
        computed = sum(d.as_run.status in ("ok", "outside") for d in cells)
        return [text("{} cells ({}) are printed with two or more trailing zeros (rounded to 3–4 significant "
                     "figures); {} of the {} computed ones agree with ours within one unit of their last "
                     "significant printed digit.", len(cells), ", ".join(blocks), agree, computed)]

    # -- evidence paragraphs -------------------------------------------------------------------

    def drift(self) -> list:
        """The listing's clock rate and the half-order peak [Hz] of the free end at 4000 rev/min."""
        case = self.results.published_run("free_end", FREE_END_RPM)
        if not case.ok:
            return [text("Not computed: {} at {} rev/min is {} ({}).", case.label, FREE_END_RPM, case.status,
                         case.reason)]
        time_s, listing_time, y = self.results.series(case, 10)
        ratio = drift_ratio(time_s, listing_time)
        quoted = self.settings.reference["half_order_peak_hz"]
        half = largest_peak_near(y, quoted["frequency_hz"], 5.0)
        return [text("In the window of {} ({}), the listing's time T advances {} s per second of real time "
                     "(2⁻²¹ s per half step instead of 5·10⁻⁷ s: {}). The half-order peak of point 10 is at "
                     "{} Hz (the thesis: {} Hz; exact time: {} Hz).", case.label, case.file, f"{ratio:.6f}",
                     f"{2 ** -21 / 5e-7:.6f}", f"{half:.2f}", quoted["frequency_hz"],
                     f"{0.5 * FREE_END_RPM / 60:.2f}")]

    def window_artefacts(self) -> list:
        """Damper effect with one window against the free end's window effect (relative changes)."""
        found = window_artefacts(self.results)
        rows = []
        for key, change in found.items():
            label = ("the free end's own window: T_skip as printed vs as run" if key == "window"
                     else f"{key} vs free end, same window")
            if change.largest is None:
                rows.append([label, Cell("not run", css="missing"), "", ""])
            else:
                rows.append([label, percent(change.largest), f"{change.at[0]:g} rev/min, {change.at[1]}",
                             f"{len(change.speeds)}"])
        return [Table("findings-window-artefacts", "Window artefacts: damper effect against window effect",
                      ["comparison (thesis fidelity)", "largest change", "where", "speeds"], rows, notes=[
                          "Damper rows: the plain thesis-fidelity runs (the listing's T_skip for both) — the whole "
                          "effect of the damper. Window row: the free end at the listing's T_skip against the "
                          "free end at its as-run T_skip (the window the published Free End block was computed "
                          "with). Where the window row exceeds a damper row, a published 'damper vs free end' "
                          "difference is mostly the window."])]

    def roller_spread(self) -> list:
        """The largest relative spread of the roller designs with one window."""
        rows = []
        for label, designs in (("water rollers 7, 8, 9", ("roller_7", "roller_8", "roller_9")),
                               ("oil rollers 1, 2, 4, 5, 6", ("roller_1", "roller_2", "roller_4", "roller_5",
                                                              "roller_6"))):
            change = spread(self.results, designs, self.plan.fidelity)
            rows.append([label, Cell("not run", css="missing") if change.largest is None else percent(change.largest),
                         "" if change.at is None else f"{change.at[0]:g} rev/min, {change.at[1]}"])
        return [Table("findings-rollers", "Roller designs with the same window", ["designs (thesis fidelity, plain "
                                                                                    "runs)", "largest spread",
                                                                                    "where"], rows)]

    def divergence(self) -> list:
        """The printed elastomer program's divergence and the RK4 stability of its machine."""
        path = self.results.layout.divergence
        if not path.is_file():
            return [text(f"Elastomer divergence evidence: {NOT_COMPUTED}.")]
        evidence = json.loads(path.read_text())
        printed_rows, stability_rows = [], []
        for entry in evidence["designs"].values():
            for run in entry["printed"]:
                printed_rows.append([entry["title"], f"{run['rpm']:g}",
                                     Cell(f"diverged at step {run['step']} (t = {run['time_s']:.1e} s)", css="fail")
                                     if run["diverged"] else Cell(f"no divergence ({run['status']})", css="ok")])
            for label, found in entry["stability"].items():
                growing = found["max_real_lambda_dt"] > 0
                stability_rows.append([entry["title"], Cell(label, css="code"), f"{found['max_abs_lambda_dt']:.3g}",
                                       f"{found['max_real_lambda_dt']:.2e}",
                                       Cell(f"{found['max_amplification']:.6g}",
                                            css="ok" if found["stable"] else "fail"),
                                       "growing motion" if growing else ("RK4 step too large" if not found["stable"]
                                                                         else "stable")])
        workflow = self._workflow_divergence()
        return [Table("findings-divergence", "The printed elastomer program", ["design", "rpm", "RK4 run"],
                      printed_rows, notes=[f"thesis_repro.solver.simulate at dt = 1 µs, thesis fidelity; "
                          f"amplitude limit "
                                           f"as configured. {workflow}"]),
                Table("findings-stability", "Why: RK4 stability of the elastomer machine (linearised)",
                      ["design", "machine", "max |λ|·dt", "max Re λ·dt", "max |R(λ·dt)|", "verdict"],
                      stability_rows,
                      notes=["|R(z)| = |1 + z + z²/2 + z³/6 + z⁴/24| > 1 grows at every RK4 step (limit on the "
                             "imaginary axis |λ|·dt = 2.83); Re λ > 0 is a motion the machine itself amplifies. "
                             "Eigenvalues of thesis_repro.frequency.linear (float64, real moments)."])]

    def _workflow_divergence(self) -> str:
        diverged = [c for d in self.config.designs for rpm in self.config.speeds_rpm
                    for c in [self.results.plain(self.plan.fidelity, d, float(rpm))] if c.status == "diverged"]
        if not diverged:
            return "The workflow's own thesis-fidelity runs have no diverged case."
        designs = sorted({c.design for c in diverged})
        return (f"The workflow's own thesis-fidelity runs: {len(diverged)} case(s) diverged "
                f"({', '.join(designs)}), recorded in their run records; Table 5's elastomer cells are therefore "
                f"unreproducible.")

    def masses(self) -> list:
        """Total weights [lb] of the three mass sets of Table 2."""
        table = mass_table(self.config.model)
        return [text("Total weight by Table 2's own arithmetic {} lb; in the programs (the listing's segment mass "
                     "and crank webs) {} lb; the listing's segment with Table 2's crank webs {} lb (Table 2). The "
                     "ablation row crank_web_masses above shows what Table 2's crank webs do to the tables.",
                     f"{table.total_weight_text:.4f}", f"{table.total_weight_code:.4f}",
                     f"{table.total_weight_table2:.4f}")]

    def mu(self) -> list:
        """The elastomer damping coefficient [lbf·s/in²] as the listing and the text compute it."""
        rows = []
        for name, entry in self.config.design_table.items():
            if entry["type"] == "elastomer":
                gpp, frequency = entry["Gpp"], entry["test_frequency"]
                rows.append([name, f"{gpp:g}", f"{gpp / 2 * 3.14159 * frequency:.4g}",
                             f"{gpp / (2 * 3.14159 * frequency):.4g}"])
        return [Table("findings-mu", "The elastomer's damping coefficient μ as the listing and the text compute it",
                      ["design", "G'' (lbf/in²)", "listing: (G''/2)·π·100", "text: G''/(2π·100)"], rows)]

    def fft(self) -> list:
        """The PSPlot band bins [Hz] and the peak tables' errors."""
        low, high = band_bins()
        df = frequency_resolution_hz()
        rows = [[f"{t}", *_error_cells(_summary_row(self.summary, t))] for t in (6, 10)]
        return [text("thesis_repro.spectral: bins {}…{} ({} – {} Hz, df = {} Hz), plain |X_k| without 1/N, "
                     "no window.", low, high, f"{low * df:.2f}", f"{high * df:.2f}", f"{df:.6f}"),
                Table("findings-peaks", "Individual peaks (Tables 6 and 10) with this convention, as run",
                      ["table", "n", "mean", "max"], rows)]

    def listing_misses(self) -> list:
        """Per table: the error as run and as printed (the diff summary)."""
        rows = []
        for table in sorted({d.cell.table for d in self.diff.cells}):
            row = _summary_row(self.summary, table)
            rows.append([f"{table}", *(c for kind in KINDS for c in _error_cells(row, kind))])
        return [Table("findings-as-printed", "The listings as printed against the runs that reproduce the tables",
                      ["table", "n", "mean", "max", "n", "mean", "max"], rows,
                      header_groups=[("", 1), ("as run", 3), ("as printed", 3)])]

    def speed(self) -> list:
        """Our kernel's median µs per RK4 step (the run records of the case files the report reads)."""
        found = kernel_speed(self.run_records, self.plan.fidelity)
        if found is None:
            return [text("No run record of a thesis-fidelity run with its kernel time.")]
        return [text("Our kernel: median {} µs per RK4 step over {} thesis-fidelity runs (their run records).",
                     f"{found[0]:.3f}", found[1])]


def section(context: ReportContext) -> Section:
    """The findings of docs/reproduction-notes.md, each with its evidence."""
    def finding(anchor, title, statement, blocks):
        return Section(f"finding-{anchor}", title, [text("<strong>Audit finding.</strong> " + statement), *blocks])

    evidence = Findings(context)
    ablation = evidence.ablation()
    return Section("section-findings", "Findings of the reproduction audit, with our evidence", [
        text("Each finding of the reproduction audit (docs/reproduction-notes.md) with the evidence computed "
             "by this project. The quirk ablation below turns one listing quirk off at a time.")], [
        finding("ablation", "The listing quirks, one at a time", "The listings ran with implicit INTEGER "
                "moments, static zero-initialised locals, the 90° firing, a displacement damper term, the "
                "code's crank-web masses, the flywheel's INTEGER thickness and the roller listing's properties, "
                "all in single precision; reproducing the tables needs float32 throughout.", ablation),
        finding("precision", "Single precision and the drifting clock", "T = T + D1*.5 in single precision "
                "advances 2⁻²¹ s per half step for 0.5 s ≤ T < 8 s: the listing's clock runs at 0.953674 × "
                "real time, every excitation frequency is 4.6 % low (the 31.73 Hz half order at 4000 RPM).",
                evidence.drift()),
        finding("masses", "Crank-web masses of the code and of Table 2", "The listings use Mass(5) = 0.0045781 "
                "and Mass(9) = 0.00735787, not Table 2's 0.002956 and 0.004578.", evidence.masses()),
        finding("mu", "Operator precedence in the elastomer program", "mu = Gpp / 2*pi*100 evaluates left to "
                "right.", evidence.mu()),
        finding("fft", "The FFT convention of PSPlot", "4096 samples at an assumed 5000 Hz, plain |X_k|, band "
                "bins 123…451 (one bin past 550 Hz); individual peaks reproduce to all printed digits.",
                evidence.fft()),
        finding("windows", "Which run produced which table", "Each table needs its own window (T_skip) and, "
                "for some blocks, another damper value; some blocks no run reproduces.", [evidence.windows_table()]),
        finding("as-printed", "The listings as printed miss the tables", "Run exactly as printed (the "
                "listings' windows), the programs miss the tables by 5–40 %.", evidence.listing_misses()),
        finding("typos", "Typing errors and misprinted headings", "Ideal 100 at 4000 RPM max 10th, Flywheel 1 "
                "at 3500 RPM max 10th and Roller 4 at 5500 RPM max 19th look like typos; Table 6's "
                "tenth-point columns are swapped; Table 9 prints \"Roller Design 7\" twice.",
                [evidence.flagged_table(), *evidence.reduced_precision()]),
        finding("elastomer", "The printed elastomer program diverges", "Table 5 cannot come from the printed "
                "program: it diverges to Inf/NaN within ~35 steps (the disk–ring beam element is far too stiff "
                "for dt = 1 µs), and the listing has further sign and term errors.", evidence.divergence()),
        finding("window-artefacts", "Window artefacts in the damper comparisons", "With the same window, "
                "bdamp = 1, 10, 100 change the free-end statistics by at most 0.04 %, 0.4 %, 3.3 %: many "
                "'damper vs free end' differences of the thesis are window artefacts.",
                evidence.window_artefacts()),
        finding("rollers", "The roller designs are nearly one result", "Water rollers 7, 8, 9 are physically "
                "one result; rollers 1–6 are within 0.3 % of each other.", evidence.roller_spread()),
        finding("speed", "Run time", "The original program runs at about 1 µs per RK4 step (gfortran -O2).",
                evidence.speed()),
    ])

