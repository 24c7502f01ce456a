"""A user's own package adds an absorber type through the ``thesis_repro.absorbers`` entry points.

The plugin is a tiny distribution written to a temporary folder (a module and its
``.dist-info`` with ``entry_points.txt``, helpers.workflow.write_plugin) and put on ``PYTHONPATH``,
so that ``importlib.metadata`` finds it exactly as it finds an installed package. Its design runs
through ``thesis-repro simulate`` (here) and through the Snakemake workflow (the shared user
workflow, helpers.workflow.user_workflow, which installs it beside the guide's plugin), in new processes.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import xarray as xr
import yaml

import helpers.workflow as wf

PLUGIN_TYPE = wf.DAMPED_RING_TYPE


@pytest.fixture(scope="module")
def plugin(tmp_path_factory) -> Path:
    """A folder holding the plugin distribution (to go on PYTHONPATH)."""
    return wf.write_plugin(tmp_path_factory.mktemp("plugin"), "ring_plugin", wf.DAMPED_RING_SOURCE, PLUGIN_TYPE)


def user_config(directory: Path) -> Path:
    """A user's designs file with one design of the plugin type, and a config naming it."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "my_designs.yaml").write_text(yaml.safe_dump({"ring": wf.DAMPED_RING}))
    config = {"designs_file": str(directory / "my_designs.yaml"), "designs": ["ring"], "speeds_rpm": [6000],
              "fidelities": ["corrected"], "results_dir": "results"}
    (directory / "mine.yaml").write_text(yaml.safe_dump(config))
    return directory / "mine.yaml"


def run(args, cwd: Path, plugin: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(plugin), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def test_plugin_design_runs_through_simulate(plugin, tmp_path):
    config = user_config(tmp_path)
    listed = run([sys.executable, "-m", "thesis_repro", "designs", "--config", str(config)], tmp_path, plugin)
    assert listed.returncode == 0, listed.stderr
    assert "ring" in listed.stdout and PLUGIN_TYPE in listed.stdout
    done = run([sys.executable, "-m", "thesis_repro", "simulate", "ring", "--rpm", "6000", "--fidelity", "corrected",
                "--config", str(config), "--set", "n_samples=256", "--set", "revolutions=6", "-o", "ring.nc"],
               tmp_path, plugin)  # 6 revolutions: the 256-sample window (0.05 s) fits in the 0.06 s run
    assert done.returncode == 0, done.stderr
    with xr.open_dataset(tmp_path / "ring.nc") as ds:
        assert ds.attrs["design_type"] == PLUGIN_TYPE
        assert ds.attrs["switch_damped_ring_plugin_double_damping"] == 0  # the corrected value of its own switch
        assert list(ds["absorber_dof"].values) == ["ring_rotation"]
        assert float(abs(ds["absorber_rotation"]).max()) > 0  # the ring is driven by point 19


def test_without_the_plugin_the_type_is_unknown(tmp_path):
    """Negative control: the same design without the plugin on the path is rejected by name."""
    config = user_config(tmp_path)
    done = subprocess.run([sys.executable, "-m", "thesis_repro", "designs", "--config", str(config)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert f"{PLUGIN_TYPE!r} is not an absorber type" in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.slow
def test_plugin_design_runs_through_the_workflow(tmp_path_factory):
    """The plugin's design in the shared user workflow (helpers.workflow.user_workflow, the plugin on
    PYTHONPATH): each fidelity takes its own value of the plugin's switch, and its tables have a row
    per speed."""
    directory, _, done = wf.user_workflow(tmp_path_factory)
    assert done.returncode == 0, done.stderr[-3000:]
    for fidelity, double in (("thesis", 1), ("corrected", 0)):
        with xr.open_dataset(directory / "results" / "runs" / fidelity / "damped_ring" / "6000.nc") as ds:
            assert ds.attrs["design_type"] == PLUGIN_TYPE
            assert ds.attrs["switch_damped_ring_plugin_double_damping"] == double
        rows = (directory / "results" / "tables" / fidelity / "damped_ring.csv").read_text().splitlines()
        assert len(rows) == 1 + len(wf.USER_SPEEDS) and all(",ok," in row for row in rows[1:])


def test_a_plugin_breaking_the_protocol_is_named(tmp_path):
    """A plugin without SWITCHES is refused with its entry point named, not a traceback."""
    root = tmp_path / "broken"
    (root / "broken_plugin").mkdir(parents=True)
    (root / "broken_plugin" / "__init__.py").write_text(textwrap.dedent('''
        NAME = "broken"
        PARAMETERS = {}
        def assemble(model, params, switches, rpm):
            raise AssertionError
    '''))
    info = root / "broken_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[thesis_repro.absorbers]\nbroken = broken_plugin\n")
    done = run([sys.executable, "-m", "thesis_repro", "designs"], tmp_path, root, timeout=120)
    assert done.returncode != 0
    assert "absorber plugin 'broken'" in done.stderr and "SWITCHES" in done.stderr
    assert "Traceback" not in done.stderr
