"""A regular (non-editable) install works like any library: from an empty directory, with the
shipped configuration, schemas and published tables found as package data.

The project is built and installed into a fresh virtual environment (the project itself with
``--no-deps``; its dependencies are those of the environment running the tests: a ``.pth`` file
names this interpreter's site directories, whether it is the system's or a user's venv — never
the system interpreter's through ``--system-site-packages``), and the installed copy, not the
checkout, answers.
"""

from __future__ import annotations

import os
import site
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

from helpers import REPO_ROOT


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The python of a fresh venv holding a wheel-built install of the project."""
    root = tmp_path_factory.mktemp("install")
    venv.EnvBuilder(system_site_packages=False, with_pip=False).create(root / "venv")
    python = root / "venv" / "bin" / "python"
    done = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps",
                           str(REPO_ROOT)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    # after the install, so that pip never sees (nor touches) this environment's packages; a .pth file's
    # directories are appended to sys.path, after the venv's own site-packages holding the wheel
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    (Path(purelib) / "running_environment.pth").write_text("\n".join(running_site_directories()) + "\n")
    return python


def running_site_directories() -> list[str]:
    """The site directories of the interpreter running the tests (a venv's own, or the system's),
    where its dependencies are installed."""
    directories = [*site.getsitepackages(), sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]]
    if site.ENABLE_USER_SITE:
        directories.append(site.getusersitepackages())
    return [d for d in dict.fromkeys(directories) if Path(d).is_dir()]


def run(python: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "THESIS_REPRO_TRACKING_DB")}
    return subprocess.run([str(python), *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_the_installed_copy_is_not_the_checkout(installed, tmp_path):
    done = run(installed, "-c", "import thesis_repro; print(thesis_repro.__file__)", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert str(REPO_ROOT) not in done.stdout and "site-packages" in done.stdout


def test_the_dependencies_are_those_of_the_running_environment(installed, tmp_path):
    """numba is imported from where this interpreter imports it (in a user's venv: the venv's, not the
    system's); the negative control is the venv without the .pth file, which finds no numba."""
    import numba

    done = run(installed, "-c", "import numba; print(numba.__file__)", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == numba.__file__
    bare = tmp_path / "bare"
    venv.EnvBuilder(system_site_packages=False, with_pip=False).create(bare)
    without = run(bare / "bin" / "python", "-c", "import numba", cwd=tmp_path)
    assert without.returncode != 0 and "No module named 'numba'" in without.stderr


def test_commands_work_from_an_empty_directory(installed, tmp_path):
    help_text = run(installed, "-m", "thesis_repro", "--help", cwd=tmp_path)
    assert help_text.returncode == 0 and "simulate" in help_text.stdout, help_text.stderr
    designs = run(installed, "-m", "thesis_repro", "designs", cwd=tmp_path)
    assert designs.returncode == 0, designs.stderr
    assert "free_end" in designs.stdout and "roller_9" in designs.stdout
    short = ("--set", "revolutions=10", "--set", "t_skip=0.05", "--set", "n_samples=64")  # 0.1 s of model time
    simulate = run(installed, "-m", "thesis_repro", "simulate", "free_end", "--rpm", "6000", *short, "-o", "x.nc",
                   cwd=tmp_path)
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
