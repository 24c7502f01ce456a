"""Under CI a skip that is not declared in helpers.ci_skips.ALLOWED_CI_SKIPS fails the run."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from helpers import REPO_ROOT
from helpers.ci_skips import ALLOWED_CI_SKIPS

SKIPPING = '''
import pytest

def test_runs():
    pass

@pytest.mark.skip(reason="a tool is missing")
def test_quietly_skipped():
    pass
'''


def run_pytest(tmp_path, ci):
    (tmp_path / "test_sample.py").write_text(SKIPPING)
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO_ROOT / "tests"), env.get("PYTHONPATH", "")])
    if ci is not None:
        env["CI"] = ci
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "helpers.ci_skips",
                           "--rootdir", str(tmp_path), str(tmp_path / "test_sample.py")],
                          cwd=tmp_path, env=env, capture_output=True, text=True)


@pytest.mark.parametrize("ci", ["true", "1"])
def test_an_undeclared_skip_fails_a_ci_run(tmp_path, ci):
    done = run_pytest(tmp_path, ci)
    assert done.returncode == pytest.ExitCode.TESTS_FAILED, done.stdout
    assert "skips not allowed under CI" in done.stdout
    assert "test_sample.py::test_quietly_skipped: Skipped: a tool is missing" in done.stdout


@pytest.mark.parametrize("ci", [None, "false"])
def test_outside_ci_a_skip_is_only_reported(tmp_path, ci):
    done = run_pytest(tmp_path, ci)
    assert done.returncode == 0, done.stdout
    assert "1 passed, 1 skipped" in done.stdout


def test_every_allowed_skip_names_a_test_and_a_reason():
    for node, reason in ALLOWED_CI_SKIPS.items():
        path, function = node.split("::")
        assert f"def {function}(" in (REPO_ROOT / path).read_text(), node
        assert len(reason) > 20, node


def test_the_ci_script_runs_the_suite_under_ci():
    script = (REPO_ROOT / ".ci" / "run").read_text()
    assert 'export CI="${CI:-true}"' in script.split("python -m pytest")[0]
    assert "apt-get install -y chromium" in script  # so the browser test need not (and may not) skip
