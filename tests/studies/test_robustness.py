"""The robustness study: indices recovered on toy models with known indices, the refusal when
RK4 and the steady state disagree, reproducibility with the seed, flipping thresholds, the
page, and bad study configurations rejected naming the field."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr
import yaml

from thesis_repro.config.loader import load_config
from thesis_repro.config.robustness import RobustnessStudy, UncertainParameter, robustness_study
from thesis_repro.errors import ConfigError, StudyRefusedError
from thesis_repro.jobs.robustness import robustness_outcomes_job
from thesis_repro.report.robustness_page import build_robustness_page
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.layout import Layout
from thesis_repro.studies.beyond_thesis import AGREEMENT
from thesis_repro.studies.conclusions import chapter_five
from thesis_repro.studies.robustness import evaluation, outcomes, rk4_check, sampling
from thesis_repro.studies.robustness.indices import probability, sobol_indices

STUDY_FILE = "config/studies/robustness.yaml"


def toy_study(bounds, base_samples=1024, seed=7, designs=("free_end",), speeds=(3000.0,)) -> RobustnessStudy:
    """A study of uniform factors with ``bounds`` [(low, high), …] (no model paths: the toy
    functions below take the factors directly)."""
    parameters = tuple(UncertainParameter(f"x{i + 1}", ("model.none",), (), "uniform", low, high, "toy")
                       for i, (low, high) in enumerate(bounds))
    return RobustnessStudy(parameters, base_samples, seed, 0.02, 1, 300, 0.95, 2, "corrected", tuple(designs),
                           tuple(speeds), None)


def indices_of(study, function):
    x = sampling.factors(study, sampling.unit_sample(study))
    return sobol_indices(sampling.problem(study), function(x), 0.95, study.seed)


def test_ishigami_indices_recovered():
    """Ishigami (a = 7, b = 0.1) on U(−π, π)³: S1 = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437)."""
    study = toy_study([(-math.pi, math.pi)] * 3)
    found = indices_of(study, lambda x: np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2
                       + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0]))
    np.testing.assert_allclose(found.first, [0.3139, 0.4424, 0.0], atol=0.05)
    np.testing.assert_allclose(found.total, [0.5576, 0.4424, 0.2437], atol=0.05)
    # x3 acts only through its interaction with x1: no first-order share, a clear total one
    assert found.first[2] < 0.05 < 0.15 < found.total[2]


def test_additive_indices_recovered_and_a_dummy_has_none():
    """y = x1 + 2 x2 on U(0, 1)², x3 unused: S1 = ST = (1/5, 4/5, 0)."""
    study = toy_study([(0.0, 1.0)] * 3)
    found = indices_of(study, lambda x: x[:, 0] + 2 * x[:, 1])
    np.testing.assert_allclose(found.first, [0.2, 0.8, 0.0], atol=0.03)
    np.testing.assert_allclose(found.total, [0.2, 0.8, 0.0], atol=0.03)
    swapped = indices_of(study, lambda x: 2 * x[:, 0] + x[:, 1])  # negative control: the roles change
    assert abs(swapped.first[0] - 0.2) > 0.4


def test_constant_and_missing_outputs():
    study = toy_study([(0.0, 1.0)] * 2, base_samples=8)
    rows = study.n_samples
    assert sobol_indices(sampling.problem(study), np.ones(rows), 0.95, 1).total == (0.0, 0.0)
    missing = sobol_indices(sampling.problem(study), np.r_[np.nan, np.ones(rows - 1)], 0.95, 1)
    assert "1 samples without a value" in missing.note and all(np.isnan(missing.first))


def test_probability_interval():
    holds = np.r_[np.ones(300), np.zeros(100)]
    rng = np.random.default_rng(0)
    rng.shuffle(holds)
    found = probability(holds, 4, 0.95, 1)
    assert found.value == 0.75 and found.low < 0.75 < found.high and found.high - found.low < 0.2
    assert probability(np.ones(8), 4, 0.95, 1).low == 1.0


def test_the_sample_is_reproducible_with_the_seed():
    study = toy_study([(0.5, 2.0)] * 4, base_samples=16, designs=("free_end", "ideal_100"),
                      speeds=(2000.0, 4000.0))
    again = toy_study([(0.5, 2.0)] * 4, base_samples=16, designs=("free_end", "ideal_100"), speeds=(2000.0, 4000.0))
    other = toy_study([(0.5, 2.0)] * 4, base_samples=16, seed=8, designs=("free_end", "ideal_100"),
                      speeds=(2000.0, 4000.0))
    np.testing.assert_array_equal(sampling.unit_sample(study), sampling.unit_sample(again))
    assert not np.array_equal(sampling.unit_sample(study), sampling.unit_sample(other))
    assert rk4_check.checked_cases(study) == rk4_check.checked_cases(again)
    assert len(rk4_check.checked_cases(study)) == math.ceil(0.02 * study.n_samples)


def test_chunks_cover_every_row_once():
    rows = [r for job in range(3) for r in sampling.chunk_rows(352, 3, job)]
    assert rows == list(range(352))


@pytest.fixture(scope="module")
def study_config():
    return load_config(STUDY_FILE)


def test_shipped_study_is_valid(study_config):
    study = robustness_study(study_config)
    assert study.n_samples == study.base_samples * (len(study.parameters) + 2)
    assert study.fidelity == "corrected" and study.designs == tuple(study_config.designs)
    assert all(p.reason for p in study.parameters)


def test_one_sample_is_reproducible_and_perturbed(study_config):
    """One sample evaluated twice gives the same numbers; the nominal model differs from it."""
    study = robustness_study(study_config)
    vector = sampling.factors(study, sampling.unit_sample(study))[5]
    first = evaluation.evaluate_sample(study_config, study, vector)
    second = evaluation.evaluate_sample(study_config, study, vector)
    np.testing.assert_array_equal(first.statistics, second.statistics)
    assert first.verdicts == second.verdicts
    nominal = evaluation.evaluate_sample(study_config, study, np.ones(len(study.parameters)))
    assert not np.allclose(nominal.statistics, first.statistics)
    assert np.isfinite(nominal.statistics).all() and len(nominal.verdicts) == len(chapter_five())


def test_overrides_are_the_case_overrides(study_config):
    study = robustness_study(study_config)
    vector = np.full(len(study.parameters), 2.0)
    machine = evaluation.perturbed_config(evaluation.perturbed_model(study_config, study, vector), study, vector,
                                          "roller_9")
    assert machine.model["bearings"]["stiffness"] == 2 * study_config.model["bearings"]["stiffness"]
    assert machine.model["crank_web_masses"]["code"][1]["mass"] == \
        2 * study_config.model["crank_web_masses"]["code"][1]["mass"]
    assert machine.design("roller_9")["viscous"] == 2 * study_config.design("roller_9")["viscous"]
    assert machine.design("elastomer_1") == study_config.design("elastomer_1")


# -- the refusal, the outcomes and the page, on synthetic evaluation files ------------------------


def synthetic(study: RobustnessStudy, rk4_relative: float):
    """An evaluation dataset of ``study`` whose conclusion 0 holds when x1 > 1.2 and an RK4 check
    differing from the steady state by ``rk4_relative``."""
    rows = [-1, *range(study.n_samples)]
    x = np.vstack([np.ones(len(study.parameters)), sampling.factors(study, sampling.unit_sample(study))])
    shape = (len(rows), len(study.designs), len(study.speeds_rpm), len(THESIS_POINTS), 2)
    statistics = (1.0 + x[:, :1, None, None, None]) * np.ones(shape)
    n = len(chapter_five())
    status = np.where(x[:, :1] > 1.2, 1, 0) * np.ones((1, n), dtype=np.int8)
    dataset = xr.Dataset(
        {"factor": (("sample", "parameter"), x), "steady": (("sample", "design", "rpm", "point", "statistic"),
                                                               statistics),
         "status": (("sample", "conclusion"), status.astype(np.int8)),
         "quantity_value": (("sample", "quantity"), x[:, :1] * 3.0)},
        coords={"sample": rows, "parameter": [p.name for p in study.parameters], "design": list(study.designs),
                "rpm": list(study.speeds_rpm), "point": list(THESIS_POINTS), "statistic": ["sum", "max"],
                "conclusion": np.arange(n), "quantity": ["0:margin"]})
    cases = rk4_check.checked_cases(study)
    rk4 = np.array([[[float(statistics[rows.index(r), study.designs.index(d), study.speeds_rpm.index(rpm), p, s])
                      / (1 + rk4_relative) for s in range(2)] for p in range(2)] for r, d, rpm in cases])
    steady = rk4 * (1 + rk4_relative)
    check = xr.Dataset({"rk4": (("case", "point", "statistic"), rk4),
                        "steady": (("case", "point", "statistic"), steady),
                        "row": (("case",), [c[0] for c in cases]),
                        "design": (("case",), np.array([c[1] for c in cases], dtype=object)),
                        "rpm": (("case",), [c[2] for c in cases]),
                        "status": (("case",), np.array(["ok"] * len(cases), dtype=object))},
                       coords={"point": list(THESIS_POINTS), "statistic": ["sum", "max"]})
    return dataset, check


def test_disagreement_beyond_the_tolerance_refuses():
    study = toy_study([(0.5, 2.0)] * 3, base_samples=64)
    evaluated, check = synthetic(study, 2 * AGREEMENT)
    with pytest.raises(StudyRefusedError, match="disagree beyond 0.001"):
        outcomes.agreement(check)
    evaluated, check = synthetic(study, AGREEMENT / 2)  # negative control: within the tolerance
    assert max(c["largest_relative"] for c in outcomes.agreement(check)) < AGREEMENT
    check["status"] = ("case", np.array(["diverged"] + ["ok"] * (check.sizes["case"] - 1), dtype=object))
    with pytest.raises(StudyRefusedError, match="diverged"):  # a run that did not finish cannot confirm
        outcomes.agreement(check)


def test_the_outcomes_job_refuses_and_writes_nothing(tmp_path, study_config):
    study = robustness_study(study_config)
    evaluated, check = synthetic(study, 5 * AGREEMENT)
    evaluated.to_netcdf(tmp_path / "evaluation_0.nc")
    check.to_netcdf(tmp_path / "rk4.nc")
    table, found = tmp_path / "robustness.csv", tmp_path / "robustness.json"
    with pytest.raises(SystemExit):
        robustness_outcomes_job(yaml.safe_load(open(STUDY_FILE)), [str(tmp_path / "evaluation_0.nc")],
                                str(tmp_path / "rk4.nc"), str(table), str(found), str(tmp_path / "log"))
    assert not table.exists() and not found.exists()
    assert "disagree" in (tmp_path / "log").read_text()


def test_outcomes_find_the_flip_and_the_page_renders(tmp_path, study_config):
    study = robustness_study(study_config)
    evaluated, check = synthetic(study, 0.0)
    found = outcomes.study_outcomes(study, evaluated, outcomes.agreement(check), {})
    first = found["conclusions"][0]
    assert first["nominal"]["status"] == "does not hold"
    expected = float(np.mean(evaluated["factor"].sel(sample=slice(0, None)).values[:, 0] > 1.2))
    assert first["probability"]["value"] == pytest.approx(expected)
    flips = {f["parameter"]: f for f in first["overturning"]}
    assert list(flips) == [study.parameters[0].name]  # only the factor that decides it
    assert flips[study.parameters[0].name]["threshold"] == pytest.approx(1.2, abs=0.1)
    totals = first["indices"]["holds"]["parameters"]
    assert totals[study.parameters[0].name]["ST"] > 0.8
    assert all(totals[p.name]["ST"] < 0.05 for p in study.parameters[1:])
    layout = Layout(tmp_path)
    outcomes.write_outcomes(found, layout.robustness_table, layout.robustness_outcomes)
    assert len(layout.robustness_table.read_text().splitlines()) == len(chapter_five()) + 1
    json.loads(layout.robustness_outcomes.read_text())
    page = build_robustness_page(study_config, tmp_path, layout.robustness_outcomes, tmp_path / "robustness.html")
    html = page.read_text()
    assert "robustness-conclusions" in html and "robustness-bands-roller_9" in html
    assert html.count("<svg") == len(chapter_five()) + len(study.designs) - 1


# -- bad study configurations ------------------------------------------------------------------------


def rejected_study(tmp_path, change, *fragments):
    data = yaml.safe_load(open(STUDY_FILE))
    change(data["robustness"])
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        robustness_study(load_config(path))
    for fragment in fragments:
        assert fragment in str(info.value), f"{fragment!r} not in {info.value}"


@pytest.mark.parametrize(("change", "fragments"), [
    (lambda s: s["sampler"].update(base_samples=48), ("robustness.sampler.base_samples", "power of two")),
    (lambda s: s["sampler"].update(seed=-1), ("robustness: sampler.seed",)),
    (lambda s: s["sampler"].update(method="lhs"), ("sampler.method", "'sobol'")),
    (lambda s: s.update(fidelity="thesis"), ("robustness: fidelity", "'corrected'")),
    (lambda s: s["rk4_check"].update(fraction=0), ("rk4_check.fraction",)),
    (lambda s: s["rk4_check"].pop("fraction"), ("rk4_check", "'fraction' is a required property")),
    (lambda s: s["rk4_check"].update(revolutions=301), ("robustness.rk4_check.revolutions", "whole 4-stroke")),
    (lambda s: s["rk4_check"].update(revolutions=100), ("robustness.rk4_check.revolutions", "150 plus")),
    (lambda s: s.update(samples=10), ("robustness: (top level)", "'samples' was unexpected")),
    (lambda s: s["parameters"]["bearing_stiffness"].update(factor=[2.0, 0.5]),
     ("robustness.parameters.bearing_stiffness.factor", "low < high")),
    (lambda s: s["parameters"]["bearing_stiffness"].update(factor=[0.0, 2.0]),
     ("parameters.bearing_stiffness.factor.0",)),
    (lambda s: s["parameters"]["bearing_stiffness"].update(paths=["model.bearings.stifness"]),
     ("robustness.parameters.bearing_stiffness.paths", "model.bearings.stifness", "allowed here: damping")),
    (lambda s: s["parameters"]["crank_web_masses"].update(paths=["model.crank_web_masses.code.5.mass"]),
     ("robustness.parameters.crank_web_masses.paths", "'5' does not exist", "indices 0 to 2")),
    (lambda s: s["parameters"]["roller_viscosity"].pop("types"),
     ("robustness.parameters.roller_viscosity.types", "absorber.viscous")),
    (lambda s: s["parameters"]["roller_viscosity"].update(types=["rollers"]),
     ("robustness.parameters.roller_viscosity.types", "'rollers'", "allowed: elastomer, flywheel")),
    (lambda s: s["parameters"]["roller_viscosity"].update(types=["elastomer"]),
     ("robustness.parameters.roller_viscosity.paths", "absorber.viscous")),
    (lambda s: s["parameters"]["bearing_stiffness"].update(distribution="normal"),
     ("parameters.bearing_stiffness.distribution",)),
    (lambda s: s["parameters"]["bearing_stiffness"].pop("reason"), ("'reason' is a required property",)),
])
def test_bad_study_configs_are_rejected_naming_the_field(tmp_path, change, fragments):
    rejected_study(tmp_path, change, *fragments)


def test_a_dotted_override_indexes_a_list(study_config):
    """The study's crank-web masses are list entries: ``--set model.crank_web_masses.code.1.mass=…``."""
    from thesis_repro.config.case import apply_overrides, case_config

    case = case_config(study_config, "free_end", 3000.0, "corrected")
    changed = apply_overrides(case, ["model.crank_web_masses.code.1.mass=0.005"])
    assert changed.model["crank_web_masses"]["code"][1]["mass"] == 0.005
    assert changed.model["crank_web_masses"]["code"][0] == case.model["crank_web_masses"]["code"][0]
    for bad, fragment in (("model.crank_web_masses.code.3.mass=1", "code.3 does not exist"),
                          ("model.crank_web_masses.code.x.mass=1", "code.x does not exist"),
                          ("model.crank_web_masses.code.3=1", "allowed here: indices 0 to 2")):
        with pytest.raises(ConfigError, match=fragment):
            apply_overrides(case, [bad])
