"""The worked example of docs/adding-an-absorber.md runs as written."""

from __future__ import annotations

import re
import types

import numpy as np

from helpers import REPO_ROOT
from thesis_repro.config.loader import validate_design
from thesis_repro.model.absorbers import registry as absorbers
from thesis_repro.solver.simulate import simulate

DOC = REPO_ROOT / "docs" / "adding-an-absorber.md"


def example_module() -> types.ModuleType:
    """The example type, executed from the document's python block."""
    source = re.search(r"```python\n(.*?)```", DOC.read_text(), re.S).group(1)
    module = types.ModuleType("tuned_ring")
    exec(compile(source, str(DOC), "exec"), module.__dict__)
    return module


def run_example(monkeypatch, make_case, damping):
    module = example_module()
    monkeypatch.setitem(absorbers.absorber_types(), module.NAME, module)
    design = {"type": "tuned_ring", "inertia": 0.05, "damping": damping}
    validate_design("tuned", design, "test")
    case = make_case("free_end", 6000, "corrected")
    case["design"], case["absorber"] = "tuned", design
    case["solver"]["n_samples"] = 256
    return simulate(case)


def test_worked_example_type_runs(monkeypatch, make_case):
    """The ring (0.05 lbf·in·s² on 2 lbf·in·s/rad) is a low-pass of θ19 with corner c/J = 40 rad/s:
    it follows the rear point's slow tilt and little of its vibration (measured std ratio 0.097)."""
    result = run_example(monkeypatch, make_case, 2.0)
    assert result.extra_dof_names == ("ring_rotation",)
    ring = result.positions[:, 2 * result.n_points]
    rear = result.rotation[:, 18]
    assert np.all(np.isfinite(ring))
    assert 0.05 < np.std(ring) / np.std(rear) < 0.2
    assert rear.min() < ring.min() and ring.max() < rear.max()


def test_without_its_damper_the_example_ring_is_inert(monkeypatch, make_case):
    """Negative control: c = 0 leaves the ring at rest and the crankshaft as the free end's, bit for bit."""
    result = run_example(monkeypatch, make_case, 0.0)
    assert np.array_equal(result.positions[:, 2 * result.n_points], np.zeros(256))
    free_end = make_case("free_end", 6000, "corrected")
    free_end["solver"]["n_samples"] = 256
    assert np.array_equal(result.positions[:, :2 * result.n_points], simulate(free_end).positions)
