"""Every command of the command line, run once as a new user would: in new processes, with no
--db and no other flag they do not need, from an empty directory and from a folder with results.

A command may refuse (exit status 2 with one line naming what is missing), never crash with a
traceback; the help texts are plain text (no reST markup).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import helpers.report as report_support

COMMAND = (sys.executable, "-m", "thesis_repro")
SUBCOMMANDS = ("simulate", "designs", "stats", "diff", "compare", "runs", "report")


def thesis_repro(*args: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([*COMMAND, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def assert_clean(done: subprocess.CompletedProcess, status: int) -> None:
    """Exit status ``status`` and no traceback; a refusal is one line of stderr."""
    assert "Traceback" not in done.stdout + done.stderr, done.stderr
    assert done.returncode == status, done.stderr
    if status == 2 and "usage:" not in done.stderr:
        assert len(done.stderr.strip().splitlines()) == 1, done.stderr


@pytest.mark.parametrize("args", [("--help",), *((name, "--help") for name in SUBCOMMANDS),
                                  ("runs", "compare", "--help"), ("runs", "invocations", "--help"),
                                  ("runs", "integrations", "--help")])
def test_help_is_plain_text(args, tmp_path):
    done = thesis_repro(*args, cwd=tmp_path)
    assert_clean(done, 0)
    assert "usage: thesis-repro" in done.stdout
    assert "``" not in done.stdout and ":func:" not in done.stdout and ":mod:" not in done.stdout


@pytest.mark.parametrize("args, status", [
    (("designs",), 0),
    (("runs",), 2),
    (("runs", "compare", "1", "2"), 2),
    (("runs", "invocations"), 2),
    (("runs", "integrations"), 2),
    (("diff",), 2),
    (("report",), 2),
    (("stats", "missing.nc"), 2),
    (("compare", "ideal_10"), 2),
    (("simulate", "free_end", "--rpm", "6000", "--set", "n_samples=64", "-o", "x.nc"), 0),
])
def test_every_command_from_an_empty_directory(args, status, tmp_path):
    done = thesis_repro(*args, cwd=tmp_path)
    assert_clean(done, status)
    if status == 2:
        assert "run `snakemake -j2`" in done.stderr or "no such file" in done.stderr
    leftovers = {p.name for p in tmp_path.iterdir()}
    assert leftovers == ({"x.nc"} if args[0] == "simulate" else set())  # a refusal writes nothing


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return report_support.small_results(tmp_path_factory)


def test_every_command_with_results(small):
    """From the folder holding results/ (relative paths, as after `snakemake -j2` in a checkout)."""
    cwd = small.root
    config = ("--config", str(small.config_file))
    assert_clean(thesis_repro("designs", *config, cwd=cwd), 0)
    runs = thesis_repro("runs", *config, cwd=cwd)
    assert_clean(runs, 0)
    assert "free_end" in runs.stdout
    assert_clean(thesis_repro("runs", "compare", "1", "2", *config, cwd=cwd), 0)
    assert_clean(thesis_repro("runs", "invocations", *config, cwd=cwd), 0)
    integrations = thesis_repro("runs", "integrations", *config, cwd=cwd)
    assert_clean(integrations, 0)
    assert "every trajectory integrated once" in integrations.stdout
    diff = thesis_repro("diff", *config, cwd=cwd)
    assert diff.returncode in (0, 4) and "Traceback" not in diff.stderr  # 4: cells the small set does not compute
    assert "Computed vs published tables" in diff.stdout
    stats = thesis_repro("stats", "results/runs/thesis/free_end/4000.nc", cwd=cwd)
    assert_clean(stats, 0)
    assert "sum 10th" in stats.stdout
    compare = thesis_repro("compare", "ideal_100", "elastomer_1", "--point", "19", *config, cwd=cwd)
    assert_clean(compare, 0)
    assert "than free_end (" in compare.stdout and "point 19 sum: better at" in compare.stdout
    report = thesis_repro("report", *config, "-o", "again.html", cwd=cwd)
    assert_clean(report, 0)
    assert (cwd / "again.html").read_text().startswith("<!DOCTYPE html>")
