"""Helpers for the tests that run the Snakemake workflow on a small configuration.

Every workflow runs in its own temporary ``--directory`` (never the repository root). The
small configuration is one design, two fidelities and three speeds with a shortened run
(40 revolutions: 0.4-0.48 s; 512 samples, 0.1 s; thesis t_skip 0.2 s, so that its window ends at
0.3 s): two simulation jobs, one lane batch of the three speeds per fidelity
(:mod:`thesis_repro.scheduling`), side by side under ``-j2``. Its tests check plumbing (files,
records, bytes, interruptions), not physics: the run is as short as the windows allow.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from helpers import REPO_ROOT

#: Snakemake of the running interpreter's environment (never whatever is first on PATH).
SNAKEMAKE = (sys.executable, "-m", "snakemake")
DESIGN = "ideal_10"
SPEEDS = (6000, 5500, 5000)
FIDELITIES = ("thesis", "corrected")
TARGETS = tuple(f"results/runs/{fidelity}/{DESIGN}/{rpm}.nc" for fidelity in FIDELITIES for rpm in SPEEDS)
#: The run records beside the case files (the rules declare both).
RECORDS = tuple(target.replace(".nc", ".json") for target in TARGETS)

#: The small configuration's run: revolutions and window length (samples) of both fidelities,
#: and the thesis fidelity's t_skip [s] (its window: the 512 samples after it).
SMALL_REVOLUTIONS = 40
SMALL_SAMPLES = 512
SMALL_THESIS_T_SKIP = 0.2

#: Give up on a workflow that has not finished after this long (a hang, not a timing check).
TIMEOUT_S = 900


def small_config(directory: Path, solver_changes: dict | None = None, **changes) -> Path:
    """Write the small workflow configuration (and its fidelities file) into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    fidelities = yaml.safe_load((REPO_ROOT / "config" / "fidelities.yaml").read_text())
    for entry in fidelities.values():
        entry["solver"].update(revolutions=SMALL_REVOLUTIONS, n_samples=SMALL_SAMPLES)
        entry["solver"].update(solver_changes or {})
    fidelities["thesis"]["solver"]["t_skip"] = SMALL_THESIS_T_SKIP
    (directory / "fidelities.yaml").write_text(yaml.safe_dump(fidelities))
    config = yaml.safe_load((REPO_ROOT / "config" / "config.yaml").read_text())
    config.update({"fidelities_file": str(directory / "fidelities.yaml"),
                   "designs": [DESIGN], "speeds_rpm": list(SPEEDS), "fidelities": list(FIDELITIES),
                   "results_dir": "results", **changes})
    path = directory / "small.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def command(workdir: Path, *args: str, targets=TARGETS + RECORDS) -> list[str]:
    """The snakemake command line for ``workdir`` with its small configuration."""
    return [*SNAKEMAKE, "-s", str(REPO_ROOT / "Snakefile"), "--directory", str(workdir), *args, *targets,
            "--configfile", str(workdir / "small.yaml")]


def environment() -> dict:
    """The environment of a workflow run: without an inherited tracking store or invocation."""
    env = dict(os.environ)
    env.pop("THESIS_REPRO_TRACKING_DB", None)
    env.pop("THESIS_REPRO_INVOCATION_ID", None)
    return env


def run(workdir: Path, *args: str, targets=TARGETS + RECORDS) -> subprocess.CompletedProcess:
    """Run snakemake to completion in ``workdir``."""
    return subprocess.run(command(workdir, *args, targets=targets), capture_output=True, text=True,
                          timeout=TIMEOUT_S, env=environment())


def simulating_a_later_case(workdir: Path) -> bool:
    """True when a case file is written and a simulation job is integrating its cases (its log
    says it started and not yet that it integrated them): that job's case files are still to
    come, so the workflow cannot be finished (the progress lines of
    :func:`thesis_repro.execution.run_cases`)."""
    if not any((workdir / target).exists() for target in TARGETS):
        return False
    for log in (workdir / "results" / "logs" / "simulate").rglob("*.log"):
        text = log.read_text()
        if "together (lane batches)" in text and "integrated" not in text:
            return True
    return False


def run_and_kill(workdir: Path, signal_number: int, *args: str) -> tuple[int, list[str]]:
    """Start ``snakemake -j2`` in ``workdir``, wait until a job provably runs with work left
    (:func:`simulating_a_later_case`), then send ``signal_number`` to snakemake and its jobs
    (its process group, as Ctrl-C does). The moment is the test's, not a race with the jobs.

    Returns the exit status and the target files that existed when the signal was sent.
    """
    log = open(workdir / f"killed-{signal_number}.log", "w")
    # SIGINT at its default in snakemake: a suite started in the background by a shell without job
    # control (`cmd &` in a script, some CI runners) inherits SIGINT ignored, and Python then never
    # installs its KeyboardInterrupt handler, so the signal would do nothing
    process = subprocess.Popen(command(workdir, "-j2", *args), stdout=log, stderr=subprocess.STDOUT,
                               start_new_session=True, env=environment(),
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + TIMEOUT_S
    try:
        while not simulating_a_later_case(workdir):
            if process.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"snakemake ended (status {process.returncode}) or hung before a job "
                                     f"integrated its cases after a first case file; see {log.name}")
            time.sleep(0.02)
        present = [target for target in TARGETS if (workdir / target).exists()]
        os.killpg(process.pid, signal_number)
        status = process.wait(timeout=TIMEOUT_S)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        log.close()
    return status, present


def data_variables(path: Path) -> dict[str, np.ndarray]:
    """Every data variable and coordinate of a result file, as stored (no CF decoding)."""
    with xr.open_dataset(path, decode_cf=False) as dataset:
        return {name: np.array(dataset[name].values) for name in [*dataset.data_vars, *dataset.coords]}


def results(workdir: Path) -> dict[str, dict[str, np.ndarray]]:
    """The data of every target file of a workflow directory."""
    return {target: data_variables(workdir / target) for target in TARGETS}


def assert_identical(actual: dict, expected: dict) -> None:
    """Bit-for-bit equality of the data of two workflow results (same dtypes, shapes, bytes)."""
    assert sorted(actual) == sorted(expected)
    for target in expected:
        assert sorted(actual[target]) == sorted(expected[target]), target
        for name, values in expected[target].items():
            other = actual[target][name]
            assert other.dtype == values.dtype and other.shape == values.shape, (target, name)
            assert other.tobytes() == values.tobytes(), f"{target}: {name} differs"


_REFERENCE: dict[str, tuple[Path, dict]] = {}


def reference(tmp_path_factory) -> tuple[Path, dict]:
    """An uninterrupted ``snakemake -j2`` run of the small configuration (once per session):
    its directory and its data."""
    if "j2" not in _REFERENCE:
        workdir = tmp_path_factory.mktemp("reference")
        small_config(workdir)
        done = run(workdir, "-j2")
        assert done.returncode == 0, done.stderr[-3000:]
        _REFERENCE["j2"] = (workdir, results(workdir))
    return _REFERENCE["j2"]


# --------------------------------------------------------------------------------------------
# A new user's workflow: their own designs file(s), a small config, the whole workflow to the report
# --------------------------------------------------------------------------------------------

#: The user's guide, whose code and YAML blocks the user-workflow tests run as written.
GUIDE = REPO_ROOT / "docs" / "adding-an-absorber.md"
USER_SPEEDS = (3000, 4500, 6000)


def guide_blocks(language: str) -> list[str]:
    """The fenced ``language`` blocks of docs/adding-an-absorber.md, in order."""
    import re

    return re.findall(rf"```{language}\n(.*?)```", GUIDE.read_text(), re.S)


#: A second plugin type, packaged outside thesis-repro (tests/model/test_plugin.py): a ring on a viscous
#: damper at point 19, with a quirk switch of its own whose thesis and corrected values differ.
DAMPED_RING_TYPE = "damped_ring_plugin"
DAMPED_RING_SOURCE = '''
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
#: The damped ring design of the plugin type (inertia lbf*in*s^2, damping lbf*in*s/rad).
DAMPED_RING = {"type": DAMPED_RING_TYPE, "title": "Damped ring", "inertia": 0.05, "damping": 2.0}


def write_plugin(root: Path, package: str, source: str, entry_name: str) -> Path:
    """A plugin distribution in ``root`` (module + ``.dist-info`` with its entry point), to go on
    PYTHONPATH so that ``importlib.metadata`` finds it as it finds an installed package."""
    (root / package).mkdir(parents=True, exist_ok=True)
    (root / package / "__init__.py").write_text(source)
    info = root / f"{package}-0.1.dist-info"
    info.mkdir(exist_ok=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package.replace('_', '-')}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[thesis_repro.absorbers]\n{entry_name} = {package}\n")
    return root


def user_config(directory: Path, designs_files: list[Path], designs: list[str], fidelities=FIDELITIES,
                speeds=USER_SPEEDS) -> Path:
    """``mine.yaml`` in ``directory``: the user's designs files and designs, short runs (a fidelities
    file: 90 revolutions, thesis t_skip 0.05 s, the full 4096-sample window that the frequency-domain
    analyses need) and coarse report grids (a report settings file), its own report file."""
    directory.mkdir(parents=True, exist_ok=True)
    fidelities_table = yaml.safe_load((REPO_ROOT / "config" / "fidelities.yaml").read_text())
    for entry in fidelities_table.values():
        entry["solver"].update(revolutions=90)
    fidelities_table["thesis"]["solver"]["t_skip"] = 0.05
    (directory / "fidelities.yaml").write_text(yaml.safe_dump(fidelities_table))
    settings = yaml.safe_load((REPO_ROOT / "config" / "report.yaml").read_text())
    settings["beyond"].update(campbell_rpm=[1500, 6000, 500], sweep_rpm=[1500, 6000, 250], n_modes=4)
    (directory / "report_settings.yaml").write_text(yaml.safe_dump(settings))
    config = {"designs_file": [str(p) for p in designs_files], "designs": list(designs), "speeds_rpm": list(speeds),
              "fidelities": list(fidelities), "fidelities_file": str(directory / "fidelities.yaml"),
              "report_settings": str(directory / "report_settings.yaml"), "report_file": "reports/mine.html",
              "results_dir": "results", "max_cases_per_job": 3}
    (directory / "mine.yaml").write_text(yaml.safe_dump(config))
    return directory / "mine.yaml"


def run_user_workflow(directory: Path, plugin: Path | None = None) -> subprocess.CompletedProcess:
    """``snakemake -j2 --configfile mine.yaml`` in ``directory`` (the default target: the report)."""
    env = environment()
    if plugin is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(plugin), env.get("PYTHONPATH", "")])
    return subprocess.run([*SNAKEMAKE, "-s", str(REPO_ROOT / "Snakefile"), "--directory", str(directory), "-j2",
                           "--configfile", str(directory / "mine.yaml")], capture_output=True, text=True,
                          timeout=TIMEOUT_S, env=env)


_USER: dict[str, tuple[Path, Path, subprocess.CompletedProcess]] = {}


def user_workflow(tmp_path_factory) -> tuple[Path, Path, subprocess.CompletedProcess]:
    """The guide's path, run once per session: its designs file (a flywheel and a roller given by its
    clearance) and its worked example type installed as a plugin with two designs (the tuned ring of
    the guide, and the same ring without its spring: a rigid-body mode), and a second plugin's type
    with a switch of its own (:data:`DAMPED_RING`, design ``damped_ring``), beside the free end; both
    fidelities, three speeds, ``snakemake -j2`` to the report. Returns (directory, plugin, process):
    ``plugin`` is the folder holding both plugin distributions (to go on PYTHONPATH)."""
    if "run" not in _USER:
        directory = tmp_path_factory.mktemp("user")
        designs = directory / "my_designs.yaml"
        designs.write_text(guide_blocks("yaml")[0])
        rings = yaml.safe_load(guide_blocks("yaml")[2])
        rings["ring_loose"] = {**rings["ring_400"], "title": "Ring on a damper alone", "stiffness": 0.0}
        rings["damped_ring"] = DAMPED_RING
        (directory / "rings.yaml").write_text(yaml.safe_dump(rings))
        plugin = write_plugin(directory / "plugin", "tuned_ring_plugin", guide_blocks("python")[0], "tuned_ring")
        write_plugin(plugin, "ring_plugin", DAMPED_RING_SOURCE, DAMPED_RING_TYPE)
        names = [*yaml.safe_load(designs.read_text()), *rings]
        user_config(directory, [designs, directory / "rings.yaml"], ["free_end", *names])
        _USER["run"] = (directory, plugin, run_user_workflow(directory, plugin))
    return _USER["run"]
