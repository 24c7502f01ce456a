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


def piped_into_closed_reader(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run a command whose standard output is a pipe the reader has already closed (as after
    ``| head`` has read its lines), so that its first write to stdout fails with EPIPE."""
    process = subprocess.Popen([*COMMAND, *args], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    process.stdout.close()  # before the interpreter has even started: every write to stdout is refused
    stderr = process.communicate(timeout=300)[1]
    return subprocess.CompletedProcess(process.args, process.returncode, "", stderr)


def test_every_command_piped_into_a_reader_that_went_away_ends_quietly(small):
    """``thesis-repro runs | head``: each command that prints ends with exit status 141 (as a
    program killed by SIGPIPE) and no traceback nor 'Exception ignored' on stderr."""
    cwd = small.root
    config = ("--config", str(small.config_file))
    commands = [("--help",), ("runs", "--help"), ("designs", *config), ("runs", *config),
                ("runs", "compare", "1", "2", *config), ("runs", "invocations", *config),
                ("runs", "integrations", *config), ("diff", *config),
                ("stats", "results/runs/thesis/free_end/4000.nc"),
                ("compare", "ideal_100", *config),
                ("simulate", "free_end", "--rpm", "6000", "--set", "n_samples=64", "-o", "piped.nc"),
                ("report", *config, "-o", "piped.html")]
    prints_nothing = {("simulate", "free_end")}  # -o FILE: its progress line goes to stderr
    for args in commands:
        done = piped_into_closed_reader(*args, cwd=cwd)
        assert "Traceback" not in done.stderr and "Exception ignored" not in done.stderr, (args, done.stderr)
        # argparse drops a help text it cannot write and exits 0
        expected = 0 if "--help" in args or tuple(args[:2]) in prints_nothing else 141
        assert done.returncode == expected, (args, done.returncode, done.stderr)
    assert_clean(thesis_repro("designs", *config, cwd=cwd), 0)  # control: a reader that stays, status 0


def test_compare_takes_a_design_the_results_hold_from_its_case_files(small):
    """After ``snakemake --configfile mine.yaml``, ``compare`` with a configuration that does not
    run the design (here: one that runs only the free end) compares the design the results
    hold, with the design entry of its case files, and says so in one line; a design the results
    do not hold is still refused in one line."""
    cwd = small.root
    partial = cwd / "only_free_end.yaml"
    partial.write_text(f"designs: [free_end]\nspeeds_rpm: [4000, 4500]\nresults_dir: {small.results}\n")
    done = thesis_repro("compare", "ideal_100", "--config", str(partial), cwd=cwd)
    assert_clean(done, 0)
    assert done.stderr.strip().splitlines() == [
        "note: ideal_100 is not among the configuration's designs; its design entry is taken from its case files "
        "(runs/corrected/ideal_100/4000.nc)"]
    assert "ideal_100: Ideal Damper = 100" in done.stdout and "than free_end (" in done.stdout
    assert "missing" not in done.stdout and "stale" not in done.stdout  # the entry reproduces the files' hashes
    refused = thesis_repro("compare", "ideal_10", "--config", str(partial), cwd=cwd)
    assert_clean(refused, 2)
    assert "DESIGN: 'ideal_10' is not run by the workflow" in refused.stderr
