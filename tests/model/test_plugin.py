"""A user's own package adds an absorber type through the ``thesis_repro.absorbers`` entry points.

The plugin is a tiny distribution written to a temporary folder (a module and its
``.dist-info`` with ``entry_points.txt``) and put on ``PYTHONPATH``, so that
``importlib.metadata`` finds it exactly as it finds an installed package. Its design runs
through ``thesis-repro simulate`` and through the Snakemake workflow, in new processes.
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
from helpers import REPO_ROOT

PLUGIN_TYPE = "damped_ring_plugin"
PLUGIN_SOURCE = '''
"""A ring on a viscous damper at point 19, packaged outside thesis-repro."""
from thesis_repro.model.absorbers.base import COUPLING_VISCOUS, Assembly, Coupling, Parameter, Switch

NAME = "damped_ring_plugin"
PARAMETERS = {
    "inertia": Parameter(unit="lbf*in*s^2", description="ring rotary inertia", minimum=0.0, exclusive_minimum=True),
    "damping": Parameter(unit="lbf*in*s/rad", description="ring damper", minimum=0.0),
}
SWITCHES = {
    "damped_ring_plugin_double_damping": Switch(allowed=(True, False), thesis=True, corrected=False,
                                                meaning="a quirk of the plugin's own: the damper counted twice"),
}


def assemble(model, params, switches, rpm):
    f = model.dtype.type
    n = model.n_points
    factor = 2 if switches["damped_ring_plugin_double_damping"] else 1
    return Assembly(chain=model, extra_dof_names=("ring_rotation",), extra_inertia=(f(params["inertia"]),),
                    couplings=(Coupling(COUPLING_VISCOUS, 2 * n - 1, 2 * n, (f(factor * params["damping"]),)),))
'''


@pytest.fixture(scope="module")
def plugin(tmp_path_factory) -> Path:
    """A folder holding the plugin distribution (to go on PYTHONPATH)."""
    root = tmp_path_factory.mktemp("plugin")
    (root / "ring_plugin").mkdir()
    (root / "ring_plugin" / "__init__.py").write_text(PLUGIN_SOURCE)
    info = root / "ring_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: ring-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[thesis_repro.absorbers]\n{PLUGIN_TYPE} = ring_plugin\n")
    return root


def user_config(directory: Path, fidelities=("corrected",)) -> Path:
    """A user's designs file with one design of the plugin type, and a config naming it."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "my_designs.yaml").write_text(yaml.safe_dump(
        {"ring": {"type": PLUGIN_TYPE, "title": "Damped ring", "inertia": 0.05, "damping": 2.0}}))
    config = {"designs_file": str(directory / "my_designs.yaml"), "designs": ["ring"], "speeds_rpm": [6000],
              "fidelities": list(fidelities), "results_dir": "results"}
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
                "--config", str(config), "--set", "n_samples=256", "-o", "ring.nc"], tmp_path, plugin)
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


def test_plugin_design_runs_through_the_workflow(plugin, tmp_path):
    config = user_config(tmp_path, fidelities=("thesis", "corrected"))
    targets = [f"results/tables/{fidelity}/ring.csv" for fidelity in ("thesis", "corrected")]
    done = run([*wf.SNAKEMAKE, "-s", str(REPO_ROOT / "Snakefile"), "--directory", str(tmp_path), "-j2",
                *targets, "--configfile", str(config)], tmp_path, plugin)  # --configfile takes several files: last
    assert done.returncode == 0, done.stderr[-3000:]
    for fidelity, double in (("thesis", 1), ("corrected", 0)):
        with xr.open_dataset(tmp_path / "results" / "runs" / fidelity / "ring" / "6000.nc") as ds:
            assert ds.attrs["design_type"] == PLUGIN_TYPE
            assert ds.attrs["switch_damped_ring_plugin_double_damping"] == double
        rows = (tmp_path / "results" / "tables" / fidelity / "ring.csv").read_text().splitlines()
        assert len(rows) == 2 and ",ok," in rows[1]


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
