"""A regular (non-editable) install works like any library: from an empty directory, with the
shipped configuration, schemas and published tables found as package data.

The project is built and installed into a fresh virtual environment (its dependencies taken
from this environment through ``--system-site-packages``, the project itself with ``--no-deps``),
and the installed copy, not the checkout, answers.
"""

from __future__ import annotations

import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from helpers import REPO_ROOT


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The python of a fresh venv holding a wheel-built install of the project."""
    root = tmp_path_factory.mktemp("install")
    venv.EnvBuilder(system_site_packages=True, with_pip=False).create(root / "venv")
    python = root / "venv" / "bin" / "python"
    done = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps",
                           str(REPO_ROOT)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return python


def run(python: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "THESIS_REPRO_TRACKING_DB")}
    return subprocess.run([str(python), *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_the_installed_copy_is_not_the_checkout(installed, tmp_path):
    done = run(installed, "-c", "import thesis_repro; print(thesis_repro.__file__)", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert str(REPO_ROOT) not in done.stdout and "site-packages" in done.stdout


def test_commands_work_from_an_empty_directory(installed, tmp_path):
    help_text = run(installed, "-m", "thesis_repro", "--help", cwd=tmp_path)
    assert help_text.returncode == 0 and "simulate" in help_text.stdout, help_text.stderr
    designs = run(installed, "-m", "thesis_repro", "designs", cwd=tmp_path)
    assert designs.returncode == 0, designs.stderr
    assert "free_end" in designs.stdout and "roller_9" in designs.stdout
    simulate = run(installed, "-m", "thesis_repro", "simulate", "free_end", "--rpm", "6000", "-o", "x.nc", cwd=tmp_path)
    assert simulate.returncode == 0, simulate.stderr
    stats = run(installed, "-m", "thesis_repro", "stats", "x.nc", cwd=tmp_path)
    assert stats.returncode == 0 and "sum 10th" in stats.stdout, stats.stderr
    commit = run(installed, "-c", "import xarray as xr; print(xr.open_dataset('x.nc').attrs['code_git_commit'])",
                 cwd=tmp_path)
    assert commit.stdout.strip() == "not a git checkout"  # an installed wheel has no checkout


def test_a_user_config_directory_is_taken_with_config(installed, tmp_path):
    (tmp_path / "my_designs.yaml").write_text("heavy:\n  type: flywheel\n  ODF: 8.0\n  IDF: 3.0\n  Lf: 1.5\n")
    (tmp_path / "mine.yaml").write_text("designs_file: my_designs.yaml\ndesigns: [heavy]\n")
    done = run(installed, "-m", "thesis_repro", "designs", "--config", "mine.yaml", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "* heavy" in done.stdout and "free_end" in done.stdout  # the user's design beside the shipped ones
