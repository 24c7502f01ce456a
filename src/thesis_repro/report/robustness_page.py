"""The robustness study's page: do the thesis's conclusions survive an uncertain model?

Beside the report (``robustness.html``, or the study's ``report_file``), rendered from the
study's outcomes only (``results/study/robustness.json``, written by
:mod:`thesis_repro.studies.robustness.outcomes`); nothing is computed here. The page has the
study (its uncertain factors and the RK4 check), a table of the conclusions with the
probability that each holds, the Sobol' index bars of each conclusion's indicator with a table
of the indices of the quantities it rests on, and the response bands (median and 5–95 %
range of the band sums against speed) of every design against the free end.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
from markupsafe import Markup

from thesis_repro.config.configuration import Config
from thesis_repro.report import figures
from thesis_repro.report.build import render, report_file
from thesis_repro.report.document import Cell, Figure, Section, Table, text
from thesis_repro.report.footer import collect
from thesis_repro.storage.atomic import write_text_atomic

#: The design every design's response band is drawn against.
REFERENCE = "free_end"
_CSS = {"holds": "ok", "does not hold": "fail", "not evaluable": "missing"}


def robustness_page_file(config: Config) -> Path:
    """Where the page goes: the study's ``report_file``, else ``robustness.html`` beside the
    report (:func:`~thesis_repro.report.build.report_file`)."""
    named = (config.robustness or {}).get("report_file")
    return Path(named) if named else report_file(config).with_name("robustness.html")


def _number(value, digits: int = 3) -> str:
    return "–" if value is None else f"{value:.{digits}g}"


def _parameters_table(study: dict) -> Table:
    rows = [[p["name"], Cell(", ".join(p["paths"]), css="text"), ", ".join(p["types"]) or "all designs",
             p["distribution"], f"{p['factor'][0]:g} – {p['factor'][1]:g}", _number(p["nominal"], 6),
             Cell(p["reason"], css="text")] for p in study["parameters"]]
    return Table("robustness-parameters", "The uncertain factors",
                 ["factor", "multiplies", "applies to", "distribution", "range", "nominal value", "why"], rows,
                 notes=["Each factor multiplies the nominal value of its paths (config/model.yaml, "
                        "config/designs.yaml) through the case overrides (--set PATH=VALUE); the nominal value is "
                        "shown where the factor has one path of the model (unit: config/model.yaml)."])


def _rk4_text(check: dict) -> object:
    cases = check["cases"]
    return text("RK4 check: {} of the samples ({} design × speed cases drawn with the seed) were also integrated "
                "by RK4 on the batched engine ({} revolutions from rest); the largest relative difference of the "
                "four band statistics from the steady state is {}, within the tolerance {} of the report's "
                "agreement check (the study refuses to report beyond it).", f"{100 * check['fraction']:g} %",
                len(cases), check["revolutions"], f"{check['largest_relative']:.1e}", f"{check['tolerance']:g}")


def _flips_text(conclusion: dict, units: dict) -> str:
    flips = []
    for flip in conclusion["overturning"]:
        value = "" if flip["value"] is None else f" ({flip['value']:.4g}{units.get(flip['parameter'], '')})"
        direction = "holds above" if flip["share_high"] > flip["share_low"] else "holds below"
        flips.append(f"{flip['parameter']}: {direction} factor {flip['threshold']:.3g}{value}")
    return "; ".join(flips) or "none"


def _top(indices: dict, key: str = "ST") -> str:
    values = {name: v[key] for name, v in indices["parameters"].items() if v[key] is not None}
    if not values or max(values.values()) <= 0:
        return indices["note"] or "–"
    name = max(values, key=values.get)
    return f"{name} ({values[name]:.2f})"


def _conclusions_table(outcomes: dict) -> Table:
    rows = []
    for c in outcomes["conclusions"]:
        p = c["probability"]
        rows.append([Cell(c["quote"], css="text"), Cell(c["nominal"]["status"], css=_CSS[c["nominal"]["status"]]),
                     Cell(f"{100 * p['value']:.0f} %", f"{100 * p['low']:.0f}–{100 * p['high']:.0f} %",
                          css="ok" if p["low"] >= 0.5 else "fail" if p["high"] < 0.5 else ""),
                     _top(c["indices"]["holds"]), Cell(_flips_text(c, {}), css="text")])
    confidence = outcomes["study"]["confidence"]
    return Table("robustness-conclusions", "Do Chapter Five's conclusions survive an uncertain model?",
                 ["conclusion (Chapter Five)", "nominal model", "probability of holding",
                  "largest total index", "overturned by"], rows,
                 notes=[f"Probability: the share of the {outcomes['study']['samples']} samples in which the conclusion "
                        f"holds (corrected physics, steady state); second line: its {100 * confidence:g} % bootstrap "
                        "interval over the base samples.",
                        "Largest total index: the factor with the largest total Sobol' index of the indicator "
                        "'the conclusion holds' (the share of its variance that factor takes part in).",
                        "Overturned by: a factor whose lowest and highest values lead to opposite majorities; the "
                        "factor where the share of samples holding crosses one half (and the value, where the "
                        "factor has one nominal value)."])


def _indices_figure(conclusion: dict, names: list[str]) -> Figure:
    indices = conclusion["indices"]["holds"]
    series = {"first-order S1": [indices["parameters"][n]["S1"] for n in names],
              "total ST": [indices["parameters"][n]["ST"] for n in names]}
    note = f" ({indices['note']})" if indices["note"] else ""
    return Figure(f"robustness-indices-{conclusion['index']}",
                  f"Sobol' indices of “{conclusion['quote'][:70]}{'…' if len(conclusion['quote']) > 70 else ''}”",
                  figures.grouped_bars([n.replace("_", "\n") for n in names], series, "Sobol' index"),
                  caption=f"First-order and total indices of the indicator 'holds' (1) or not (0){note}; "
                          f"probability of holding {100 * conclusion['probability']['value']:.0f} %.")


def _quantities_table(outcomes: dict, names: list[str]) -> Table:
    rows = []
    for c in outcomes["conclusions"]:
        for label, found in c["indices"].items():
            if label == "holds":
                continue
            values = found["parameters"]
            rows.append([str(c["index"] + 1), label, _number(c["nominal"]["quantities"].get(label), 4),
                         *(Cell(_number(values[n]["ST"], 2), _number(values[n]["S1"], 2)) for n in names),
                         found["note"]])
    return Table("robustness-quantities", "Sobol' indices of the quantities each conclusion rests on",
                 ["conclusion", "quantity", "nominal", *names, "note"], rows,
                 notes=["Each cell: the total index ST, second line the first-order index S1. Conclusions are "
                        "numbered as in the table above (1 = first row). A quantity that is constant over the "
                        "samples has every index 0."])


def _band_figure(bands: dict, design: str, titles: dict) -> Figure:
    rpm = np.array(bands["rpm"])
    panels = {}
    for key in ("sum_10", "sum_19"):
        curves = {}
        for name in dict.fromkeys([design, REFERENCE]):
            if name not in bands["designs"]:
                continue
            entry = bands["designs"][name][key]
            curves[titles.get(name, name)] = tuple(np.array([np.nan if v is None else v for v in entry[q]])
                                                   for q in ("p5", "p50", "p95"))
        panels[f"band sum, point {key.split('_')[1]}"] = curves
    return Figure(f"robustness-bands-{design}", f"Response band of {titles.get(design, design)} against the free end",
                  figures.band_panels(rpm, panels, "FFT amplitude sum (in)"),
                  caption="Line: the median over the samples; shaded: 5–95 % of the samples (steady state, "
                          "corrected physics).")


def robustness_sections(config: Config, outcomes: dict, report_link: str) -> list[Section]:
    """The page's sections (see the module docstring)."""
    study = outcomes["study"]
    names = [p["name"] for p in study["parameters"]]
    titles = {name: entry.get("title", name) for name, entry in config.design_table.items()}
    intro = [text("{} samples (Saltelli's scheme, N = {} base samples of a scrambled Sobol' sequence, seed {}) of "
                  "{} uncertain factors; each sample's model is evaluated for every design ({}) at every speed ({} "
                  "rev/min) by the exact periodic steady state of the corrected physics, and every conclusion of "
                  "the report is tested on it. The study's files: <code>study/robustness.csv</code> and "
                  "<code>study/robustness.json</code> in the results directory; the report: <a href=\"{}\">{}</a>.",
                  study["samples"], study["base_samples"], study["seed"], len(names), len(study["designs"]),
                  ", ".join(f"{r:g}" for r in study["speeds_rpm"]), report_link, report_link),
             _rk4_text(outcomes["rk4_check"]), _parameters_table(study)]
    if study.get("skipped"):
        intro.append(text("Designs without a steady state (left out): {}.", study["skipped"]))
    conclusions = [_conclusions_table(outcomes), _quantities_table(outcomes, names),
                   *(_indices_figure(c, names) for c in outcomes["conclusions"])]
    bands = [_band_figure(outcomes["bands"], design, titles) for design in study["designs"] if design != REFERENCE]
    return [Section("robustness-study", "The study", intro),
            Section("robustness-outcomes", "The conclusions under uncertainty", conclusions),
            Section("robustness-bands", "Response bands", bands)]


def build_robustness_page(config: Config, results_dir: Path | str, outcomes_file: Path | str,
                          output: Path | str) -> Path:
    """Write the page of the outcomes in ``outcomes_file`` (``robustness.json`` of the results in
    ``results_dir``) to ``output`` (atomically)."""
    outcomes = json.loads(Path(outcomes_file).read_text())
    output = Path(output)
    link = Path(os.path.relpath(report_file(config).resolve(), output.resolve().parent)).as_posix()
    results_dir = Path(results_dir).resolve()
    title = "Robustness: do the conclusions survive an uncertain model?"
    lead = Markup(text("The conclusions of W. S. Pope (1997) that the report checks, evaluated over an uncertain "
                       "model: the probability that each holds, the factors it is sensitive to and the factors "
                       "that can overturn it. Units: inch, pound-force, second.").html)
    return write_text_atomic(render(robustness_sections(config, outcomes, link), collect(config, results_dir, []),
                                    title, lead, catalogue=False), output)
