"""Under CI (environment variable ``CI`` = true, as ``.ci/run`` and CI services set it) every
skipped test that is not in :data:`ALLOWED_CI_SKIPS` fails the run.

The hooks are re-exported by ``tests/conftest.py``; a skip is matched by the test's node id
without its parameters (``tests/config/test_config.py::test_bad_case``).
"""

from __future__ import annotations

import os

import pytest

#: The only skips a CI run may have: test (node id without parameters) -> why it may skip there.
ALLOWED_CI_SKIPS = {
    "tests/reproduction/test_published_tables.py::test_values_match_the_thesis_text":
        "the thesis OCR text (/work/shared/thesis, or $THESIS_TEXT) is not redistributed with the repository",
    "tests/studies/test_forensics_found.py::test_found_configuration_reproduces_its_block":
        "parametrized by the forensic configurations found so far (config/published/runs.yaml); while the search "
        "has found none the parameter set is empty (tests/studies/test_forensics.py checks that runs.yaml and "
        "the search agree)",
}

_skipped: list = []


def under_ci() -> bool:
    """True when the environment variable ``CI`` says the suite runs in continuous integration."""
    return os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def unexpected_skips() -> list:
    """Reports of the skipped tests that :data:`ALLOWED_CI_SKIPS` does not allow."""
    return [report for report in _skipped if report.nodeid.split("[")[0] not in ALLOWED_CI_SKIPS]


def pytest_runtest_logreport(report):
    """Collect every skipped test (in setup or call; xfail excluded)."""
    if report.skipped and not hasattr(report, "wasxfail"):
        _skipped.append(report)


def pytest_sessionfinish(session, exitstatus):
    """Fail a CI run that had an unexpected skip."""
    if under_ci() and unexpected_skips() and session.exitstatus == pytest.ExitCode.OK:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """Name the unexpected skips and their reasons."""
    if not under_ci() or not unexpected_skips():
        return
    terminalreporter.section("skips not allowed under CI (tests/helpers/ci_skips.py ALLOWED_CI_SKIPS)", red=True)
    for report in unexpected_skips():
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        terminalreporter.line(f"{report.nodeid}: {reason}")
