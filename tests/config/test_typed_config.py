"""The typed configuration: a frozen Config whose derived tables are its own attributes, and a
frozen Case whose three identities are its properties, each the value today's cases had."""

from __future__ import annotations

import dataclasses
import hashlib

import pytest

from thesis_repro.config.case import WINDOW_KEYS, Case, apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError

#: (design, rpm [rev/min], fidelity, overrides) -> (config_hash, physics_hash, SHA-256 of the
#: trajectory_key), recorded with the code before Config and Case existed (commit 1d9a728:
#: config.case.config_hash, reproduction.run_plan.plan.physics_hash, solver.inputs.trajectory_key).
KNOWN_IDENTITIES = [
    (("free_end", 1500, "thesis", ()), ("6b55be5351c4eab38bdfa7a1cad4e99bc96d27414ba468663190daebbd99ca41",
                                        "7fc77d3702d206375c22e6be2f0740314da6b64eef3305f7bbf9a011aa0014a8",
                                        "7623e13a2130ede616474182c11f56c013c48aa82217c094a1a4996e769a69b6")),
    (("roller_9", 4000, "corrected", ()), ("a18363e56f5397f629e3a58362e77e7af7a4c30e2e57c05ec5c74c7c52f39a1c",
                                           "82b5377821bbe9a9a24ebaa967932ded313a4518583181df8452eced20a7a10f",
                                           "9e946dbe8af6eaaf9ad25db3a707657e6b46258befc59ce8cf50e4a0feb6cb8f")),
    (("elastomer_1", 3000, "thesis", ("t_skip=0.7",)),
     ("6d4cec5b4057c2d73885739c676f78a365d88cae570725cfcf75d8ab6cd3bb6a",
      "d753e84ae739bc72ac9f19619b1e17a287d081aa518f996819b51957d226c92d",
      "e77ca39d937629a672f3781d27ab7ae776567c9fd1dacbfe4aa105d4595bf714")),
    (("ideal_10", 2500.0, "corrected", ("model.bearings.stiffness=2e6", "bdamp=12")),
     ("4f4d7213ed307e07443cbd11299033ecc4664229f150b8c0eb9831569450ee2f",
      "580781d05162d12323b8a226e8f58132f193b327e4a8d003bced88738e1bcef4",
      "70a0750d4f8435927679ffeec3b3ad5133053d02cfdcfc31cb88d5b1a830fde4")),
]


@pytest.mark.parametrize("key, identities", KNOWN_IDENTITIES, ids=lambda v: str(v[0]) if len(v) == 4 else "")
def test_a_cases_identities_are_the_values_recorded_before_the_typed_case(project_config, key, identities):
    design, rpm, fidelity, overrides = key
    case = apply_overrides(case_config(project_config, design, rpm, fidelity), list(overrides))
    trajectory = hashlib.sha256(case.trajectory_key.encode()).hexdigest()
    assert (case.config_hash, case.physics_hash, trajectory) == identities


def test_each_identity_ignores_what_it_should_and_only_that(project_config):
    """config_hash sees everything; physics_hash not the names; trajectory_key not the window."""
    case = case_config(project_config, "roller_1", 3000, "corrected")
    renamed = dataclasses.replace(case, design="my_roller",
                                  absorber={**case.absorber, "title": "mine", "description": "a copy"})
    assert renamed.config_hash != case.config_hash
    assert renamed.physics_hash == case.physics_hash
    windowed = apply_overrides(case, ["t_skip=0.6", "n_samples=1024"])
    assert windowed.config_hash != case.config_hash and windowed.physics_hash != case.physics_hash
    assert windowed.trajectory_key == case.trajectory_key
    stiffer = apply_overrides(case, ["model.bearings.stiffness=2e6"])   # negative control: the physics
    assert len({stiffer.config_hash, stiffer.physics_hash, stiffer.trajectory_key} &
               {case.config_hash, case.physics_hash, case.trajectory_key}) == 0
    assert set(WINDOW_KEYS) == {"t_skip", "window", "n_samples", "revolutions"}


def test_a_case_is_frozen_and_plain_json_only_when_written(project_config):
    case = case_config(project_config, "ideal_10", 4000, "thesis")
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.rpm = 5000
    document = case.to_dict()
    assert list(document) == ["design", "rpm", "fidelity", "absorber", "switches", "solver", "model"]
    assert Case.from_dict(document) == case and Case.from_dict(document).config_hash == case.config_hash
    assert case.at_speed(5000).rpm == 5000 and case.rpm == 4000
    with pytest.raises(ConfigError, match="case: fields colour unknown"):
        Case.from_dict({**document, "colour": "red"})
    with pytest.raises(ConfigError, match="case: fields model missing"):
        Case.from_dict({k: v for k, v in document.items() if k != "model"})
    changed = apply_overrides(case, ["bdamp=30"])
    assert isinstance(changed, Case) and changed.absorber["bdamp"] == 30 and case.absorber["bdamp"] == 10.0


def test_the_configuration_keeps_its_derived_tables_out_of_the_users_mapping(project_config):
    assert isinstance(project_config, Config)
    for derived in ("model", "design_table", "fidelity_table", "sources"):
        assert derived not in project_config.settings
    assert project_config.designs == tuple(project_config.settings["designs"])
    assert project_config.speeds_rpm[0] == 1500 and project_config.fidelities == ("thesis", "corrected")
    assert project_config.results_dir == "results" and project_config.max_cases_per_job is None
    assert project_config.sources.designs[0].endswith("designs.yaml")
    with pytest.raises(dataclasses.FrozenInstanceError):
        project_config.design_table = {}
    document = project_config.to_dict()
    assert document["design_table"] is project_config.design_table
    assert document["sources"]["designs"] == list(project_config.sources.designs)


def test_a_derived_configuration_is_a_new_one(project_config):
    fewer = project_config.replace(speeds_rpm=[4000])
    assert fewer.speeds_rpm == (4000,) and project_config.speeds_rpm[0] == 1500
    entry = {"type": "theoretical_damper", "bdamp": 3.0}
    added = project_config.with_design_entries({"ideal_3": entry}, select=True)
    assert added.design("ideal_3") == entry and added.designs[-1] == "ideal_3"
    assert "ideal_3" not in project_config.design_table and "ideal_3" not in project_config.designs
    table_only = project_config.with_design_entries({"ideal_3": entry})
    assert "ideal_3" in table_only.design_table and "ideal_3" not in table_only.designs
    stiffer = project_config.with_model({**project_config.model, "bearings": {**project_config.model["bearings"],
                                                                              "stiffness": 2e6}})
    assert case_config(stiffer, "free_end", 3000, "corrected").model["bearings"]["stiffness"] == 2e6
    assert load_config() == project_config  # equal by value: the same files give the same configuration


def test_design_and_fidelity_lookups_name_the_allowed_entries(project_config):
    assert project_config.design("roller_1")["type"] == "roller"
    with pytest.raises(ConfigError) as info:
        project_config.design("roller_0")
    allowed = ", ".join(sorted(project_config.design_table))
    assert str(info.value) == f"design: 'roller_0' is not defined; allowed: {allowed}"
    assert project_config.fidelity("thesis")["switches"]["float32"] is True
    with pytest.raises(ConfigError, match="fidelity 'exact' is not defined; allowed: corrected, thesis"):
        project_config.fidelity("exact")
    assert project_config.design_title("roller_1") != "roller_1" and project_config.design_title("nope") == "nope"
