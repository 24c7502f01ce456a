"""One sample of the robustness study: its model, its band statistics, its conclusions.

A sample is a vector of factors (:mod:`.sampling`). :func:`sample_overrides` turns it into the
case overrides ``PATH=VALUE`` of one design (the nominal value of each path times its factor;
an ``absorber.*`` factor only for the designs of its types), :func:`perturbed_model` and
:func:`perturbed_config` into a configuration whose model and design entry are those of the
overridden case
(:func:`thesis_repro.config.case.apply_overrides`, which re-validates them). Every design is
then evaluated at every speed of the study by the exact periodic steady state
(:func:`thesis_repro.frequency.steady_state.sweep`, all speeds of a design at once) and the
conclusions of :func:`thesis_repro.studies.conclusions.chapter_five` are tested on those
statistics (:func:`steady_source`: the free end's displacement, for the spectral conclusions,
from :func:`thesis_repro.frequency.steady_state.steady_state`). Statistics in inch.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cache

import numpy as np
import xarray as xr

from thesis_repro.config.case import Case as CaseConfig
from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.config.robustness import RobustnessStudy, nominal_value
from thesis_repro.frequency.modal import RigidBodyModeError
from thesis_repro.frequency.steady_state import steady_state, sweep
from thesis_repro.reproduction.results import Case
from thesis_repro.spectral import THESIS_POINTS, band_peaks
from thesis_repro.studies.conclusions import FAILS, HOLDS, NOT_EVALUABLE, Source, Verdict, chapter_five
from thesis_repro.studies.robustness.sampling import chunk_rows, factors, unit_sample

logger = logging.getLogger(__name__)

#: The band statistics of each point, in this order along ``statistic``.
STATISTICS = ("sum", "max")
#: Verdict codes stored in the evaluation files.
STATUS_CODES = {HOLDS: 1, FAILS: 0, NOT_EVALUABLE: -1}


def sample_overrides(study: RobustnessStudy, factors, case: CaseConfig, absorber: bool) -> list[str]:
    """The ``PATH=VALUE`` overrides of ``case`` for the sample ``factors`` (one per parameter):
    those of the model parameters (``absorber`` false) or those of the absorber parameters that
    apply to the case's design (``absorber`` true)."""
    kind = case.absorber["type"]
    return [f"{path}={nominal_value(case, path) * float(factor)!r}"
            for parameter, factor in zip(study.parameters, factors, strict=True)
            if bool(parameter.types) == absorber and parameter.applies_to(kind) for path in parameter.paths]


def perturbed_model(config: Config, study: RobustnessStudy, factors) -> Config:
    """``config`` with the model of the sample ``factors`` (its model parameters applied to the
    case of the study's first design, which re-validates the model)."""
    case = case_config(config, study.designs[0], study.speeds_rpm[0], study.fidelity)
    return config.with_model(apply_overrides(case, sample_overrides(study, factors, case, absorber=False)).model)


def perturbed_config(model_config: Config, study: RobustnessStudy, factors, design: str) -> Config:
    """``model_config`` (:func:`perturbed_model`) with ``design``'s entry of the sample ``factors``."""
    case = case_config(model_config, design, study.speeds_rpm[0], study.fidelity)
    overrides = sample_overrides(study, factors, case, absorber=True)
    if not overrides:
        return model_config
    return model_config.with_design_entries({design: apply_overrides(case, overrides).absorber})


def nominal_values(config: Config, study: RobustnessStudy) -> dict[str, float]:
    """The nominal value (in its unit) of each parameter that has one: a single model path."""
    case = case_config(config, study.designs[0], study.speeds_rpm[0], study.fidelity)
    return {p.name: nominal_value(case, p.paths[0]) for p in study.parameters if not p.types and len(p.paths) == 1}


@dataclass(frozen=True)
class SampleResult:
    """One sample: ``statistics`` (design, rpm, point, statistic) [in] (NaN where a design has
    no steady state), the designs without one (``skipped``: design → why) and the verdict of
    every conclusion."""

    statistics: np.ndarray
    skipped: dict
    verdicts: tuple[Verdict, ...]


def steady_source(model_config: Config, study: RobustnessStudy, factors, statistics: np.ndarray,
                  skipped: dict) -> Source:
    """The conclusions' :class:`~thesis_repro.studies.conclusions.Source` of one sample: the
    band statistics ``statistics`` of its designs, and the steady-state displacement [in] and
    band peaks of a case computed when a conclusion asks for them."""
    designs = list(study.designs)

    def case(design, rpm):
        if design not in designs:
            return Case(study.fidelity, design, rpm, "not_run", "not one of the study's designs")
        if design in skipped:
            return Case(study.fidelity, design, rpm, "skipped", skipped[design])
        if float(rpm) not in study.speeds_rpm:
            return Case(study.fidelity, design, rpm, "not_run", "not one of the study's speeds")
        values = statistics[designs.index(design), study.speeds_rpm.index(float(rpm))]
        return Case(study.fidelity, design, float(rpm), "ok",
                    statistics={f"{s}_{p}": float(values[i, j]) for i, p in enumerate(THESIS_POINTS)
                                for j, s in enumerate(STATISTICS)})

    @cache
    def displacement(design, rpm):
        machine = perturbed_config(model_config, study, factors, design)
        return steady_state(case_config(machine, design, float(rpm), study.fidelity), points=THESIS_POINTS)

    def signal(case, point):
        return displacement(case.design, case.rpm).displacement[:, THESIS_POINTS.index(point)]

    def peaks(case, point):
        return band_peaks(signal(case, point))

    return Source("steady state of the sample", case, peaks, signal)


def evaluate_sample(config: Config, study: RobustnessStudy, factors) -> SampleResult:
    """Band statistics of every design × speed of the study and the verdicts of every
    conclusion, for the model of the sample ``factors``."""
    statistics = np.full((len(study.designs), len(study.speeds_rpm), len(THESIS_POINTS), len(STATISTICS)), np.nan)
    skipped = {}
    model_config = perturbed_model(config, study, factors)
    for i, design in enumerate(study.designs):
        try:
            swept = sweep(perturbed_config(model_config, study, factors, design), design, study.speeds_rpm,
                          max_order=0.5)
        except RigidBodyModeError as error:
            skipped[design] = f"no steady state: {error}"
            continue
        statistics[i] = np.stack([swept[s].sel(point=list(THESIS_POINTS)).values for s in STATISTICS], axis=-1)
    source = steady_source(model_config, study, factors, statistics, skipped)
    speeds = list(study.speeds_rpm)
    return SampleResult(statistics, skipped, tuple(c.test(source, speeds) for c in chapter_five()))


def evaluation_dataset(study: RobustnessStudy, rows, factors, results: list[SampleResult]) -> xr.Dataset:
    """The evaluations of the sample ``rows`` (row numbers; −1 is the nominal model) with their
    ``factors`` (n, D): ``steady`` (the band statistics) [in], ``status`` (1 holds, 0 does
    not, −1 not evaluable) and the verdicts' ``quantity_value`` (NaN where a verdict has none)."""
    names = sorted({f"{k}:{name}" for r in results for k, v in enumerate(r.verdicts) for name in v.quantities})
    quantities = np.full((len(results), len(names)), np.nan)
    for i, result in enumerate(results):
        for k, verdict in enumerate(result.verdicts):
            for name, value in verdict.quantities.items():
                quantities[i, names.index(f"{k}:{name}")] = value
    skipped = sorted({f"{d}: {why}" for r in results for d, why in r.skipped.items()})
    return xr.Dataset(
        {"factor": (("sample", "parameter"), np.asarray(factors, dtype=np.float64).reshape(len(results), -1),
                    {"units": "1"}),
         "steady": (("sample", "design", "rpm", "point", "statistic"), np.stack([r.statistics for r in results]),
                       {"units": "in", "long_name": "band statistic of the exact periodic steady state"}),
         "status": (("sample", "conclusion"), np.array([[STATUS_CODES[v.status] for v in r.verdicts]
                                                         for r in results], dtype=np.int8),
                    {"flag_values": "1 0 -1", "flag_meanings": "holds does_not_hold not_evaluable"}),
         "quantity_value": (("sample", "quantity"), quantities, {"long_name": "the quantities a verdict rests on"})},
        coords={"sample": np.asarray(rows, dtype=np.int64), "parameter": [p.name for p in study.parameters],
                "design": list(study.designs), "rpm": ("rpm", np.array(study.speeds_rpm), {"units": "rev/min"}),
                "point": list(THESIS_POINTS), "statistic": list(STATISTICS),
                "conclusion": np.arange(len(results[0].verdicts) if results else 0), "quantity": names},
        attrs={"fidelity": study.fidelity, **({"skipped": "; ".join(skipped)} if skipped else {})})


def evaluate_job(config: Config, study: RobustnessStudy, job: int) -> xr.Dataset:
    """The evaluation file of job ``job`` of ``study.jobs``: its share of the sample rows (and,
    in job 0, the nominal model as row −1)."""
    rows = list(chunk_rows(study.n_samples, study.jobs, job))
    sample = factors(study, unit_sample(study))
    chosen = ([-1] if job == 0 else []) + rows
    values = [np.ones(len(study.parameters)) if row == -1 else sample[row] for row in chosen]
    results = []
    for count, (row, vector) in enumerate(zip(chosen, values, strict=True), start=1):
        results.append(evaluate_sample(config, study, vector))
        if count % 10 == 0 or count == len(chosen):
            logger.info("%s", f"robustness job {job}: {count} of {len(chosen)} samples evaluated (row {row})")
    return evaluation_dataset(study, chosen, np.array(values), results)
