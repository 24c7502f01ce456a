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


def test_worked_example_type_runs(monkeypatch, make_case):
    module = example_module()
    monkeypatch.setitem(absorbers.absorber_types(), module.NAME, module)
    design = {"type": "tuned_ring", "inertia": 0.05, "damping": 2.0}
    validate_design("tuned", design, "test")
    case = make_case("free_end", 6000, "corrected")
    case["design"], case["absorber"] = "tuned", design
    case["solver"]["n_samples"] = 256
    result = simulate(case)
    assert result.extra_dof_names == ("ring_rotation",)
    ring = result.positions[:, 2 * result.n_points]
    assert np.all(np.isfinite(ring)) and np.max(np.abs(ring)) > 0  # the ring is driven by point 19
