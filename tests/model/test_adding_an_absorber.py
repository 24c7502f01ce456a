"""The worked example of docs/adding-an-absorber.md runs as written: its tuning rule, its type through
``simulate``, and (as an installed plugin) the whole small workflow to the report; a design of it
with a rigid-body mode is skipped by name by the frequency-domain analyses."""

from __future__ import annotations

import types

import numpy as np
import pytest
import yaml

import helpers.workflow as wf
from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config, validate_design
from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import RigidBodyModeError, modes
from thesis_repro.model.absorbers import registry as absorbers
from thesis_repro.solver.simulate import simulate
from thesis_repro.studies.beyond_thesis import modes_dataset, sweep_dataset


def example_module() -> types.ModuleType:
    """The example type, executed from the document's python block."""
    module = types.ModuleType("tuned_ring")
    exec(compile(wf.guide_blocks("python")[0], str(wf.GUIDE), "exec"), module.__dict__)
    return module


@pytest.fixture
def ring_config(monkeypatch):
    """The project configuration with the example type registered and the guide's ring_400 design, plus
    the same ring without its spring (ring_loose)."""
    module = example_module()
    monkeypatch.setitem(absorbers.absorber_types(), module.NAME, module)
    config = load_config()
    ring = yaml.safe_load(wf.guide_blocks("yaml")[2])["ring_400"]
    designs = {"ring_400": ring, "ring_loose": {**ring, "stiffness": 0.0}}
    for name, design in designs.items():
        validate_design(name, design, str(wf.GUIDE))
    return module, config.with_design_entries(designs)


def test_the_tuning_rule_puts_the_ring_mode_where_it_says(ring_config):
    """Undamped, the ring's mode is at f_t / (1 + μ) (θ19 is nearly rigid at 400 Hz); damped, its damping
    ratio is Den Hartog's ζ. The guide's design entry is the rule's output, rounded."""
    module, config = ring_config
    target, mu = 400.0, 0.05
    tuned = module.tuned_parameters(target, 0.002, mu)
    design = config.design("ring_400")
    assert design["stiffness"] == pytest.approx(tuned["stiffness"], rel=1e-4)
    assert design["damping"] == pytest.approx(tuned["damping"], rel=1e-2)
    config = config.with_design_entries({"undamped": {**design, "damping": 0.0}})
    for name, zeta in (("undamped", 0.0), ("ring_400", np.sqrt(3 * mu / (8 * (1 + mu) ** 3)))):
        found = modes(linear_model(case_config(config, name, 4000, "corrected")))
        ring_share = np.abs(found.shapes[-1])      # the ring's row (its DOF is the last)
        mode = int(np.argmax(ring_share))
        assert found.frequency_hz[mode] == pytest.approx(target / (1 + mu), rel=0.01), name
        assert found.damping_ratio[mode] == pytest.approx(zeta, abs=0.005), name
    free_end = modes(linear_model(case_config(config, "free_end", 4000, "corrected")))
    assert not np.any(np.abs(free_end.frequency_hz - target / (1 + mu)) < 50)  # negative control: the ring's mode


def test_worked_example_type_runs(ring_config, make_case):
    _, config = ring_config
    case = case_config(config, "ring_400", 6000, "corrected")
    case.solver["n_samples"] = 256
    result = simulate(case)
    assert result.extra_dof_names == ("ring_rotation",)
    ring = result.positions[:, 2 * result.n_points]
    assert np.all(np.isfinite(ring)) and np.max(np.abs(ring)) > 0  # the ring is driven by point 19


def test_a_rigid_body_mode_is_skipped_by_name(ring_config):
    """The ring on a damper alone has a zero eigenvalue: the modal table and the sweep leave it out with
    one line naming the design, and go on with the others (the free end, the spring-held ring)."""
    _, config = ring_config
    with pytest.raises(RigidBodyModeError, match="ring_rotation"):
        modes(linear_model(case_config(config, "ring_loose", 4000, "corrected")))
    table = modes_dataset(config, ["free_end", "ring_loose", "ring_400"], 4000, 4)
    assert list(table["design"].values) == ["free_end", "ring_400"]
    assert table.attrs["skipped"].startswith("design ring_loose: skipped by the frequency-domain analyses")
    assert "skipped" not in modes_dataset(config, ["free_end", "ring_400"], 4000, 4).attrs  # negative control
    swept = sweep_dataset(config, "ring_loose", [3000.0, 4000.0], 6.0)
    assert "design ring_loose" in swept.attrs["skipped"] and not swept.data_vars
    assert set(sweep_dataset(config, "ring_400", [3000.0, 4000.0], 6.0).data_vars) >= {"sum", "max"}


@pytest.mark.slow
def test_the_worked_example_runs_the_workflow_to_the_report(tmp_path_factory):
    """The guide's type installed as a plugin: snakemake -j2 writes the report, in which the tuned ring
    is compared with the free end and the loose ring's rigid-body mode is named, not fatal."""
    directory, _, done = wf.user_workflow(tmp_path_factory)
    assert done.returncode == 0, done.stderr[-3000:]
    page = (directory / "reports" / "mine.html").read_text()
    section = page[page.index('id="section-designs-against-baseline"'):]
    assert "Tuned ring, 400 Hz" in section[:section.find('id="section-', 1)]
    assert "Skipped: design ring_loose: skipped by the frequency-domain analyses" in page
    log = (directory / "results" / "logs" / "beyond" / "sweep.log").read_text()  # one job sweeps every design
    assert "design ring_loose" in log and "ring_rotation" in log
