"""``crate``, ``verify`` and ``repository-crate`` as a new user meets them (new processes, an
empty directory): plain-text help, and a refusal is one line with exit status 2."""

from __future__ import annotations

import subprocess
import sys

import pytest

COMMAND = (sys.executable, "-m", "thesis_repro")


def thesis_repro(*args, cwd):
    return subprocess.run([*COMMAND, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("name", ["crate", "verify", "repository-crate"])
def test_help_is_plain_text(name, tmp_path):
    done = thesis_repro(name, "--help", cwd=tmp_path)
    assert done.returncode == 0 and "usage: thesis-repro" in done.stdout
    assert "``" not in done.stdout and ":func:" not in done.stdout and ":mod:" not in done.stdout


@pytest.mark.parametrize("args, message", [
    (("crate",), "no runs/ folder; run `snakemake -j2` first"),
    (("crate", "elsewhere"), "no runs/ folder; run `snakemake -j2` first"),
    (("verify", "results"), "no such file or directory"),
    (("verify", ".", "--sample", "-3"), "--sample: -3"),
])
def test_a_refusal_is_one_line(args, message, tmp_path):
    done = thesis_repro(*args, cwd=tmp_path)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and message in done.stderr, done.stderr
    assert not list(tmp_path.iterdir())  # nothing written
