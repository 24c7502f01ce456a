"""A job imports only what it uses: a simulation job (thesis_repro.jobs.simulation) starts
without the plotting, templating, crate and sensitivity libraries the report and the studies
need (issue 21: every simulation job used to import matplotlib and jinja2 through jobs.py)."""

from __future__ import annotations

import subprocess
import sys

import pytest

HEAVY = ("matplotlib", "jinja2", "rocrate", "SALib")


def loaded_after_import(module: str) -> set[str]:
    """Which of :data:`HEAVY` a fresh interpreter holds after importing ``module``."""
    code = f"import sys, {module}; print(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_a_simulation_job_imports_no_report_or_study_library():
    assert loaded_after_import("thesis_repro.jobs.simulation") == set()


@pytest.mark.parametrize(("module", "library"), [("thesis_repro.jobs.pages", "jinja2"),
                                                  ("thesis_repro.jobs.pages", "matplotlib")])
def test_the_check_sees_a_heavy_import(module, library):
    """Negative control: the page jobs do load the templating and plotting libraries."""
    assert library in loaded_after_import(module)
