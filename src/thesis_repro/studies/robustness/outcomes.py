"""The robustness study's outcomes, from its evaluation files and its RK4 check.

:func:`agreement` compares every RK4-checked case with the steady state of the same case (the
same sample, design, speed and window) and raises :class:`~thesis_repro.errors.StudyRefusedError` when any of the
four band statistics differs by more than the tolerance of the report's agreement check
(:data:`thesis_repro.studies.beyond_thesis.AGREEMENT`, relative) or a checked run did not
finish: nothing is then written. Otherwise :func:`study_outcomes` gives, per conclusion, the
nominal model's verdict, the probability that it holds (:func:`.indices.probability`), the
Sobol' indices of its indicator and of each quantity it rests on (:func:`.indices.sobol_indices`),
and the parameters that can overturn it (:func:`overturning`); and the response bands: the
5 %, 50 % and 95 % quantiles of every band statistic over the samples, per design and speed.
:func:`write_outcomes` writes ``robustness.csv`` (a row per conclusion) and ``robustness.json``.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass

import numpy as np
import xarray as xr

from thesis_repro.config.robustness import RobustnessStudy
from thesis_repro.errors import StudyRefusedError
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.studies.beyond_thesis import AGREEMENT
from thesis_repro.studies.conclusions import chapter_five
from thesis_repro.studies.robustness.evaluation import STATISTICS, STATUS_CODES
from thesis_repro.studies.robustness.indices import probability, sobol_indices
from thesis_repro.studies.robustness.sampling import problem

#: Quantile bins of a parameter in which the share of samples holding is compared.
BINS = 6
#: Quantiles of the response bands [%].
BAND_QUANTILES = (5, 50, 95)
#: The row of the nominal model (every factor 1) in the evaluation files.
NOMINAL_ROW = -1
_NAMES = {code: name for name, code in STATUS_CODES.items()}


def combine(evaluations: list[xr.Dataset]) -> xr.Dataset:
    """The evaluation files of every job as one dataset ordered by row (the nominal first)."""
    return xr.concat(evaluations, dim="sample", join="outer", data_vars="all", coords="minimal",
                     compat="override").sortby("sample")


def _relative(value: float, reference: float) -> float:
    return value / reference - 1 if reference else float("inf")


def agreement(rk4: xr.Dataset, tolerance: float = AGREEMENT) -> list[dict]:
    """Each RK4-checked case beside the steady state of the same case and window: ``row``,
    ``design``, ``rpm``, ``status`` and, per statistic ``sum_10`` …, RK4, steady state and the
    relative difference steady / RK4 − 1. Raises StudyRefusedError naming the cases beyond
    ``tolerance`` (or whose run did not finish)."""
    cases, bad = [], []
    for i in range(rk4.sizes["case"]):
        row, design, rpm = int(rk4["row"][i]), str(rk4["design"].values[i]), float(rk4["rpm"][i])
        entry = {"row": row, "design": design, "rpm": rpm, "status": str(rk4["status"].values[i]), "statistics": {}}
        worst = 0.0
        for point in THESIS_POINTS:
            for statistic in STATISTICS:
                steady = float(rk4["steady"].sel(point=point, statistic=statistic)[i])
                value = float(rk4["rk4"].sel(point=point, statistic=statistic)[i])
                relative = steady / value - 1 if value else float("inf")
                worst = max(worst, abs(relative)) if np.isfinite(relative) else float("inf")
                entry["statistics"][f"{statistic}_{point}"] = {"rk4": value, "steady": steady, "relative": relative}
        entry["largest_relative"] = worst
        cases.append(entry)
        if entry["status"] != "ok" or not worst <= tolerance:
            bad.append(f"sample {row}, {design} at {rpm:g} rev/min ({entry['status']}: largest relative "
                       f"difference {worst:.2e})")
    if bad:
        raise StudyRefusedError(f"RK4 and the steady state disagree beyond {tolerance:g} (relative, the report's "
                                f"agreement tolerance) in {len(bad)} of {len(cases)} checked cases: "
                                + "; ".join(bad) + "; the study does not report")
    return cases


@dataclass(frozen=True)
class Flip:
    """A parameter whose value decides a conclusion: the share of samples holding goes from
    ``share_low`` (its lowest bin) to ``share_high`` (its highest) and crosses one half at the
    factor ``threshold`` (dimensionless; ``value`` in the parameter's unit when it has one
    nominal value, else None)."""

    parameter: str
    threshold: float
    value: float | None
    share_low: float
    share_high: float


def independent_rows(study: RobustnessStudy) -> np.ndarray:
    """The rows of the Saltelli sample that are independent draws: A and B of every base
    sample (the mixed rows AB_i repeat their columns)."""
    group = len(study.parameters) + 2
    starts = np.arange(study.base_samples) * group
    return np.sort(np.concatenate([starts, starts + group - 1]))


def overturning(study: RobustnessStudy, factors: np.ndarray, holds: np.ndarray, nominal_values: dict) -> list[Flip]:
    """The parameters that decide a conclusion, from the independent rows
    (:func:`independent_rows`) of the sample ``factors`` and ``holds``: the shares of holding
    samples in the lowest and the highest of :data:`BINS` quantile bins of the parameter lie on
    opposite sides of one half and differ significantly (two-proportion z-test, two standard
    errors). The threshold is the factor where the share, interpolated between the bins' median
    factors, first crosses one half."""
    rows = independent_rows(study)
    factors, holds = factors[rows], holds[rows]
    flips = []
    for j, parameter in enumerate(study.parameters):
        edges = np.quantile(factors[:, j], np.linspace(0, 1, BINS + 1))
        which = np.clip(np.searchsorted(edges, factors[:, j], side="right") - 1, 0, BINS - 1)
        counts = np.array([np.sum(which == b) for b in range(BINS)])
        if np.any(counts == 0):
            continue  # fewer distinct values than bins: no curve to cross
        centres = np.array([np.median(factors[which == b, j]) for b in range(BINS)])
        shares = np.array([holds[which == b].mean() for b in range(BINS)])
        pooled = (shares[0] * counts[0] + shares[-1] * counts[-1]) / (counts[0] + counts[-1])
        error = np.sqrt(pooled * (1 - pooled) * (1 / counts[0] + 1 / counts[-1]))
        if (shares[0] - 0.5) * (shares[-1] - 0.5) >= 0 or abs(shares[-1] - shares[0]) <= 2 * error:
            continue
        above = shares > 0.5
        b = int(np.flatnonzero(above[1:] != above[:-1])[0])
        weight = (0.5 - shares[b]) / (shares[b + 1] - shares[b])
        threshold = float(centres[b] + weight * (centres[b + 1] - centres[b]))
        nominal = nominal_values.get(parameter.name)
        flips.append(Flip(parameter.name, threshold, None if nominal is None else nominal * threshold,
                          float(shares[0]), float(shares[-1])))
    return flips


def _bands(study: RobustnessStudy, statistics: xr.DataArray, nominal: xr.DataArray) -> dict:
    """``{design: {"sum_10": {"p5": [...], "p50": [...], "p95": [...], "nominal": [...]}, …}}`` [in] per speed."""
    bands = {}
    for design in study.designs:
        entry = {}
        for point in THESIS_POINTS:
            for statistic in STATISTICS:
                values = statistics.sel(design=design, point=point, statistic=statistic).values
                quantiles = np.nanpercentile(values, BAND_QUANTILES, axis=0) if np.isfinite(values).any() \
                    else np.full((len(BAND_QUANTILES), values.shape[1]), np.nan)
                entry[f"{statistic}_{point}"] = {
                    **{f"p{q}": [float(v) for v in row] for q, row in zip(BAND_QUANTILES, quantiles, strict=True)},
                    "nominal": [float(v) for v in nominal.sel(design=design, point=point, statistic=statistic).values]}
        bands[design] = entry
    return bands


def study_outcomes(study: RobustnessStudy, evaluated: xr.Dataset, checked: list[dict],
                   nominal_values: dict) -> dict:
    """The study's outcomes as a JSON-ready mapping (see the module docstring). ``evaluated``
    holds the nominal row and every sample row; ``nominal_values`` maps a parameter with one
    nominal value to it (in its unit)."""
    rows = evaluated["sample"].values
    expected = np.arange(study.n_samples)
    if not np.array_equal(rows[rows != NOMINAL_ROW], expected) or NOMINAL_ROW not in rows:
        raise StudyRefusedError(f"the evaluation files hold rows {rows.min()}…{rows.max()} ({rows.size}); the study "
                                f"needs the nominal row and every row 0…{study.n_samples - 1}")
    samples = evaluated.sel(sample=expected)
    nominal = evaluated.sel(sample=NOMINAL_ROW)
    factors = samples["factor"].values
    sa_problem, group = problem(study), len(study.parameters) + 2
    names = [p.name for p in study.parameters]
    conclusions = []
    for k, conclusion in enumerate(chapter_five()):
        status = samples["status"].sel(conclusion=k).values
        holds = status == STATUS_CODES["holds"]
        share = probability(holds, group, study.confidence, study.seed)
        indices = {"holds": sobol_indices(sa_problem, holds.astype(float), study.confidence, study.seed)}
        nominal_quantities = {}
        for name in [str(q) for q in samples["quantity"].values if str(q).startswith(f"{k}:")]:
            label = name.split(":", 1)[1]
            indices[label] = sobol_indices(sa_problem, samples["quantity_value"].sel(quantity=name).values,
                                           study.confidence, study.seed)
            nominal_quantities[label] = float(nominal["quantity_value"].sel(quantity=name))
        conclusions.append({
            "index": k, "quote": conclusion.quote,
            "nominal": {"status": _NAMES[int(nominal["status"].sel(conclusion=k))], "quantities": nominal_quantities},
            "probability": {"value": share.value, "low": share.low, "high": share.high, "samples": share.samples},
            "not_evaluable": int(np.sum(status == STATUS_CODES["not evaluable"])),
            "indices": {label: {"note": found.note, "parameters": found.as_dict(names)}
                        for label, found in indices.items()},
            "overturning": [flip.__dict__ for flip in overturning(study, factors, holds, nominal_values)]})
    return {
        "study": {"fidelity": study.fidelity, "base_samples": study.base_samples, "samples": study.n_samples,
                  "seed": study.seed, "confidence": study.confidence, "designs": list(study.designs),
                  "speeds_rpm": list(study.speeds_rpm), "sampler": "Saltelli scheme on a scrambled Sobol' sequence "
                                                                    "(SALib), without second-order terms",
                  "parameters": [{"name": p.name, "paths": list(p.paths), "types": list(p.types),
                                  "distribution": p.distribution, "factor": [p.low, p.high], "reason": p.reason,
                                  "nominal": nominal_values.get(p.name)} for p in study.parameters],
                  "skipped": evaluated.attrs.get("skipped", "")},
        "rk4_check": {"fraction": study.rk4_fraction, "revolutions": study.rk4_revolutions, "cases": checked,
                      "tolerance": AGREEMENT,
                      "largest_relative": max(c["largest_relative"] for c in checked)},
        "conclusions": conclusions,
        "bands": {"rpm": list(study.speeds_rpm), "quantiles": list(BAND_QUANTILES),
                  "designs": _bands(study, samples["steady"], nominal["steady"])},
    }


def outcomes_from_files(study: RobustnessStudy, evaluation_files, rk4_file, nominal_values: dict) -> dict:
    """:func:`study_outcomes` of the evaluation files and the RK4 check file, after
    :func:`agreement` (which refuses before anything is computed)."""
    with xr.open_dataset(rk4_file) as dataset:
        checked = agreement(dataset.load())
    evaluations = []
    for path in evaluation_files:
        with xr.open_dataset(path) as dataset:
            evaluations.append(dataset.load())
    return study_outcomes(study, combine(evaluations), checked, nominal_values)


def outcomes_csv(outcomes: dict) -> str:
    """A row per conclusion: its probability of holding and interval, the nominal verdict, the
    parameter with the largest total index of its indicator, and the overturning parameters."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["conclusion", "quote", "nominal", "probability", "low", "high", "samples", "not_evaluable",
                     "most_influential", "total_index", "overturned_by"])
    for c in outcomes["conclusions"]:
        totals = {name: v["ST"] for name, v in c["indices"]["holds"]["parameters"].items() if np.isfinite(v["ST"])}
        top = max(totals, key=totals.get) if totals and max(totals.values()) > 0 else ""
        flips = "; ".join(f"{f['parameter']} at factor {f['threshold']:.3g}" for f in c["overturning"])
        p = c["probability"]
        writer.writerow([c["index"], c["quote"], c["nominal"]["status"], f"{p['value']:.4f}", f"{p['low']:.4f}",
                         f"{p['high']:.4f}", p["samples"], c["not_evaluable"], top,
                         f"{totals[top]:.4f}" if top else "", flips])
    return buffer.getvalue()


def _json_ready(value):
    """``value`` with every non-finite number as None (strict JSON has no NaN)."""
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write_outcomes(outcomes: dict, csv_path, json_path) -> None:
    """Write ``robustness.csv`` and ``robustness.json`` (atomically; non-finite numbers as null)."""
    write_text_atomic(outcomes_csv(outcomes), csv_path)
    write_text_atomic(json.dumps(_json_ready(outcomes), indent=1, allow_nan=False) + "\n", json_path)
