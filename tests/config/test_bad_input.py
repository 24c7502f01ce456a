"""Malformed input is rejected before any simulation starts, through the command line.

Each case below breaks one thing (a file of a copied ``config/``, a command-line argument
or a ``--set`` override) and runs ``thesis-repro simulate`` on it with a tracking store
configured. Every one must: exit non-zero without a traceback; name the file (or the
command-line argument), the entry and the field; never call the simulator; and leave no
output file and no tracking store. tests/config/test_config.py checks the messages of the
loader itself; this suite checks the whole path a user takes, and adds the classes the
loader does not see (spectral settings, --set of the CLI, published tables, the workflow).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

import helpers.workflow as wf
from helpers import REPO_ROOT
from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.storage.tracking import DB_ENV, INVOCATION_ENV


def edit(name: str, change):
    """A setup step: change the parsed YAML file ``name`` of the config copy."""

    def setup(config_dir: Path):
        path = config_dir / name
        data = yaml.safe_load(path.read_text())
        change(data)
        path.write_text(yaml.safe_dump(data))

    return setup


def write(name: str, text: str):
    """A setup step: replace the file ``name`` of the config copy by ``text``."""
    return lambda config_dir: (config_dir / name).write_text(text)


@dataclass
class Bad:
    """One malformed input: a setup of the config copy, extra CLI arguments, and the
    fragments its message must contain (file, entry, field)."""

    id: str
    setup: object = None
    argv: list = field(default_factory=list)
    fragments: tuple = ()
    design: str = "ideal_10"
    rpm: str = "6000"


def solver(fidelity, **values):
    return edit("fidelities.yaml", lambda f: f[fidelity]["solver"].update(values))


BAD_INPUTS = [
    # YAML and files
    Bad("yaml syntax error in a data file", write("designs.yaml", "ideal_10: {type: theoretical_damper, bdamp: [1,\n"),
        fragments=("designs.yaml", "YAML syntax error", "line")),
    Bad("yaml syntax error in the workflow config", write("config.yaml", "designs: [ideal_10\nspeeds_rpm: 3000\n"),
        fragments=("config.yaml", "YAML syntax error")),
    Bad("missing config file", argv=["--config", "{tmp}/nowhere/config.yaml"],
        fragments=("nowhere/config.yaml", "not found")),
    Bad("missing data file", edit("config.yaml", lambda c: c.update(model_file="/nonexistent/model.yaml")),
        fragments=("/nonexistent/model.yaml", "not found")),
    Bad("workflow config is not a mapping", write("config.yaml", "- ideal_10\n- 3000\n"),
        fragments=("config.yaml", "mapping")),
    # designs
    Bad("unknown design type", edit("designs.yaml", lambda d: d["ideal_10"].update(type="warp_drive")),
        fragments=("designs.yaml", "design 'ideal_10'", "'type'", "'warp_drive'", "theoretical_damper")),
    Bad("unknown parameter name", edit("designs.yaml", lambda d: d["ideal_10"].update(bdmap=10.0)),
        fragments=("designs.yaml", "design 'ideal_10'", "'bdmap'", "allowed")),
    Bad("missing required parameter", edit("designs.yaml", lambda d: d["ideal_10"].pop("bdamp")),
        fragments=("designs.yaml", "design 'ideal_10'", "'bdamp'", "missing")),
    Bad("design not defined", edit("config.yaml", lambda c: c.update(designs=["ideal_7"])),
        fragments=("config.yaml", "designs", "'ideal_7'", "allowed")),
    # model
    Bad("zero mass", edit("model.yaml", lambda m: m["crank_web_masses"]["code"][0].update(mass=0.0)),
        fragments=("model.yaml", "crank_web_masses.code.0.mass")),
    Bad("negative mass", edit("model.yaml", lambda m: m["piston_mass_addition"].update(mass=-0.00239)),
        fragments=("model.yaml", "piston_mass_addition.mass")),
    Bad("negative stiffness", edit("model.yaml", lambda m: m["bearings"].update(stiffness=-1e6)),
        fragments=("model.yaml", "bearings.stiffness")),
    Bad("bearing at a point that does not exist", edit("model.yaml", lambda m: m["bearings"].update(points=[2, 25])),
        fragments=("model.yaml", "bearings.points", "point 25", "1 to 19")),
    # speeds
    Bad("rpm zero in the speed list", edit("config.yaml", lambda c: c.update(speeds_rpm=[0])),
        fragments=("config.yaml", "speeds_rpm.0")),
    Bad("rpm not a number in the speed list", edit("config.yaml", lambda c: c.update(speeds_rpm=["fast"])),
        fragments=("config.yaml", "speeds_rpm.0", "'fast'")),
    Bad("empty speed list", edit("config.yaml", lambda c: c.update(speeds_rpm=[])),
        fragments=("config.yaml", "speeds_rpm")),
    Bad("rpm zero on the command line", rpm="0", fragments=("rpm", "0", "positive")),
    Bad("rpm not a number on the command line", rpm="fast", fragments=("--rpm", "'fast'")),
    Bad("rpm so high that the window cannot fill", rpm="1e5", design="free_end",
        fragments=("rpm: 100000 rev/min", "holds only 0", "allowed: 0 < rpm <=")),
    Bad("rpm 1e9", rpm="1e9", design="free_end", fragments=("rpm: 1e+09 rev/min", "allowed: 0 < rpm <=")),
    Bad("rpm too high for the corrected window", rpm="1e5", argv=["--fidelity", "corrected"],
        fragments=("rpm: 100000 rev/min", "before_end", "allowed: 0 < rpm <=")),
    Bad("unknown workflow setting", edit("config.yaml", lambda c: c.update(spedes_rpm=[3000])),
        fragments=("config.yaml", "spedes_rpm")),
    Bad("unknown fidelity in the workflow config", edit("config.yaml", lambda c: c.update(fidelities=["exact"])),
        fragments=("config.yaml", "fidelities", "'exact'")),
    # solver
    Bad("dt zero", solver("thesis", dt=0.0), fragments=("fidelities.yaml", "thesis.solver.dt")),
    Bad("dt negative", solver("thesis", dt=-1e-6), fragments=("fidelities.yaml", "thesis.solver.dt")),
    Bad("dt too large for stability", solver("thesis", dt=1e-5), fragments=("fidelities.yaml", "thesis.solver.dt",
                                                                             "2e-06")),
    Bad("negative t_skip", solver("thesis", t_skip=-0.5), fragments=("fidelities.yaml", "thesis.solver.t_skip")),
    Bad("sample offset not below the sampling interval", solver("thesis", sample_offset=200),
        fragments=("fidelities.yaml", "thesis.solver", "sample_offset", "sample_every")),
    # spectral settings of the statistics
    Bad("band outside Nyquist in the fidelities file", solver("thesis", sample_every=1000),
        fragments=("fidelities.yaml", "thesis.solver.sample_every", "Nyquist", "500 Hz", "550")),
    Bad("band outside Nyquist by --set", argv=["--set", "sample_every=500", "--set", "dt=2e-6"],
        fragments=("--set sample_every=500", "thesis.solver.sample_every", "Nyquist", "allowed: sample_every <= 454")),
    Bad("N not a power of two in the fidelities file", solver("thesis", n_samples=4000),
        fragments=("fidelities.yaml", "thesis.solver.n_samples", "4000", "power of two")),
    Bad("N not a power of two by --set", argv=["--set", "n_samples=100"],
        fragments=("--set n_samples=100", "thesis.solver.n_samples", "power of two")),
    Bad("window does not fit the run", argv=["--fidelity", "corrected", "--set", "n_samples=8192"],
        fragments=("solver.window", "8192 samples", "do not fit")),
    # --set
    Bad("--set of an unknown key", argv=["--set", "bdmap=30"], fragments=("--set bdmap", "unknown key", "bdamp")),
    Bad("--set of an unknown dotted path", argv=["--set", "model.shaft.colour=red"],
        fragments=("--set model.shaft.colour", "'colour'")),
    Bad("--set without a value", argv=["--set", "bdamp"], fragments=("--set", "'bdamp'", "KEY=VALUE")),
    Bad("--set of a wrong type", argv=["--set", "float32=maybe"], fragments=("case", "switches.float32", "maybe")),
    Bad("--set dt=nan", argv=["--set", "dt=nan"], fragments=("case", "thesis.solver.dt", "nan", "not a finite number")),
    Bad("--set t_skip=inf", argv=["--set", "t_skip=inf"], fragments=("thesis.solver.t_skip", "not a finite number")),
    Bad("--set of a number beyond the int64 counters", argv=["--set", "n_samples=99999999999999999999999"],
        fragments=("thesis.solver.n_samples", "too large")),
    Bad("--set of a NaN model value", argv=["--set", "model.bearings.stiffness=nan"],
        fragments=("case model", "bearings.stiffness", "not a finite number")),
    Bad("--set of a zero amplitude bound", argv=["--set", "amplitude_limit=0"],
        fragments=("case", "solver.amplitude_limit")),
    Bad("--set of a negative design parameter", argv=["--set", "bdamp=-10"], design="ideal_10",
        fragments=("design 'ideal_10'", "'bdamp'", ">= 0.0")),
]


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if any simulation starts."""

    def refuse(*args, **kwargs):
        raise AssertionError("a simulation started on bad input")

    monkeypatch.setattr("thesis_repro.execution.simulate_many", refuse)
    monkeypatch.setattr("thesis_repro.solver.simulate.simulate_many", refuse)


def run_cli(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as stop:  # argparse's own errors
        return stop.code


def test_the_suite_is_large_enough():
    assert len(BAD_INPUTS) >= 20
    assert len({bad.id for bad in BAD_INPUTS}) == len(BAD_INPUTS)


@pytest.mark.parametrize("bad", BAD_INPUTS, ids=[bad.id for bad in BAD_INPUTS])
def test_bad_input_is_rejected_before_any_simulation(bad, config_dir, tmp_path, monkeypatch, capsys, no_simulation):
    monkeypatch.setenv(DB_ENV, str(tmp_path / "results" / "tracking.sqlite"))
    monkeypatch.delenv(INVOCATION_ENV, raising=False)
    if bad.setup is not None:
        bad.setup(config_dir)
    output = tmp_path / "out" / "case.nc"
    argv = [arg.replace("{tmp}", str(tmp_path)) for arg in bad.argv]
    if "--config" not in argv:
        argv += ["--config", str(config_dir / "config.yaml")]
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))

    code = run_cli(["simulate", bad.design, "--rpm", bad.rpm, *argv, "-o", str(output)])

    err = capsys.readouterr().err
    assert code == EXIT_CONFIG, err
    assert "Traceback" not in err
    for fragment in bad.fragments:
        assert fragment in err, f"{fragment!r} not in {err!r}"
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before  # nothing written


def test_a_bad_published_table_row_is_named_by_the_cli(tmp_path, monkeypatch, capsys):
    """A malformed row of a published-table CSV: ``thesis-repro diff`` stops with the file,
    the line and the field, exit status 2, and prints no diff."""
    published = tmp_path / "published"
    shutil.copytree(REPO_ROOT / "config" / "published", published)
    path = published / "table03.csv"
    lines = path.read_text().splitlines()
    cells = lines[5].split(",")
    cells[6] = "0.12.3"  # the value column
    lines[5] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    monkeypatch.setattr("thesis_repro.reproduction.published.default_directory", lambda: published)
    results = tmp_path / "results"
    (results / "tables" / "thesis").mkdir(parents=True)
    before = sorted(tmp_path.rglob("*"))

    code = run_cli(["diff", "--results", str(results)])

    out, err = capsys.readouterr()
    assert code == EXIT_CONFIG, err
    assert "Traceback" not in err and out == ""
    assert "table03.csv: line 6: field 'value'" in err
    assert sorted(tmp_path.rglob("*")) == before


# --- the workflow: rejected while snakemake reads its configuration, before any job ---------


@pytest.mark.parametrize("changes, fragments", [
    ({"n_samples": 1000}, ["fidelities.yaml", "thesis.solver.n_samples", "power of two"]),
    ({"sample_every": 2000}, ["fidelities.yaml", "thesis.solver.sample_every", "Nyquist"]),
    ({"n_samples": 8192}, ["fidelities.yaml", "thesis.solver", "8192 samples", "allowed: 0 < rpm <=", "ideal_10"]),
], ids=["N not a power of two", "band outside Nyquist", "window does not fit"])
def test_workflow_rejects_bad_solver_settings_before_any_job(tmp_path, changes, fragments):
    wf.small_config(tmp_path, solver_changes=changes)
    done = wf.run(tmp_path, "-j2")
    output = done.stdout + done.stderr
    assert done.returncode != 0
    for fragment in fragments:
        assert fragment in output, f"{fragment!r} not in {output[-2000:]!r}"
    assert "Traceback" not in output
    assert not (tmp_path / "results").exists()  # no result, no log, no tracking store


def test_workflow_types_command_line_config_values_and_names_their_source(tmp_path):
    """The README's ``snakemake --config 'speeds_rpm=[4000]'``: Snakemake passes ['4000'], the
    loader reads it as the number the schema asks for; a bad value names ``--config``."""
    import subprocess

    wf.small_config(tmp_path)
    target = ("results/runs/thesis/ideal_10/4000.json",)

    def dry_run(value):
        return subprocess.run(wf.command(tmp_path, "-n", targets=target) + ["--config", f"speeds_rpm={value}"],
                              capture_output=True, text=True, timeout=wf.TIMEOUT_S, env=wf.environment())

    good = dry_run("[4000]")
    assert good.returncode == 0, good.stderr[-2000:]
    bad = dry_run("[fast]")
    output = bad.stdout + bad.stderr
    assert bad.returncode != 0
    assert "snakemake --config speeds_rpm=['fast']: speeds_rpm.0: 'fast' is not of type 'number'" in output
    assert "small.yaml" not in output.split("configuration error")[-1] and "Traceback" not in output
    assert not (tmp_path / "results").exists()
