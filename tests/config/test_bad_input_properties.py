"""Property-based bad input: generated ``--set`` overrides, speeds, design entries and
workflow configuration files, through ``thesis-repro simulate`` in-process.

Every generated input must either be accepted or be rejected with exit status 2 and a
message that starts ``thesis-repro: error:``, names the field and holds no traceback.
Nothing is simulated: :func:`thesis_repro.execution.run_cases` (the only writer of case
files) is replaced by a recorder, so a rejected input provably reaches no simulation and
no output; an accepted input's cases must pass the checks a real run relies on (the case
validation, a window that fills, the analysis settings) -- the check of accepted inputs is
validation, not a run, so that 300 examples per property take seconds (the short real runs
are in tests/cli and tests/solver). Profiles (300 examples in CI, fixed seed): tests/conftest.py.
"""

from __future__ import annotations

import contextlib
import io
import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.control import currently_in_test_context

from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.config.case import validate_case
from thesis_repro.config.loader import DEFAULTS_DIR
from thesis_repro.solver.window import check_window

#: A bad input prints its one-line error and nothing else: a numpy RuntimeWarning on the way
#: (an overflow in a cast, an invalid value) fails the property.
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

SHORT_KEYS = ["bdamp", "dt", "t_skip", "t_start", "n_samples", "sample_every", "sample_offset", "revolutions",
              "amplitude_limit", "window", "float32", "time_drift", "integer_moments", "firing", "rpm",
              "crank_web_masses", "listing_pi"]
DOTTED_KEYS = ["model.bearings.stiffness", "model.bearings.points", "model.shaft.n_points", "solver.dt",
               "absorber.bdamp", "model.excitation", "model.nothing", "switches.float32", "a.b.c", "model."]
OTHER_KEYS = ["", " ", "bdmap", "tskip", "type", "design", "=", "ümlaut"]

#: Values that broke programs before: wrong types, NaN/inf, huge, negative and empty.
TRICKY_TEXT = ["", " ", "nan", "NaN", "inf", "-inf", "1e400", "-1e400", "1e308", "-0", "0", "true", "no", "maybe",
               "null", "~", "[1, 2]", "{a: 1}", "[", "'", "9" * 30, "-" + "9" * 30, "0x10", "1_000", "2e6", "0.9",
               "1e-300", "after_skip", "before_end", "listing", "code"]

values = st.one_of(
    st.sampled_from(TRICKY_TEXT),
    st.floats(min_value=0.0, max_value=200.0).map(repr),  # plausible: some are accepted
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**30), max_value=10**30).map(str),
    st.text(max_size=12).filter(lambda s: "\n" not in s and "\r" not in s),
)
keys = st.one_of(st.sampled_from(SHORT_KEYS + DOTTED_KEYS + OTHER_KEYS),
                 st.text(alphabet="abcdefghijklmnopqrstuvwxyz_.", min_size=1, max_size=20))
speeds = st.one_of(st.sampled_from(["3000", "6000", "1e5", "1e9", "0", "-3000", "nan", "inf", "", "fast", "1e-9"]),
                   st.floats(allow_nan=True, allow_infinity=True).map(repr))

PROPERTY = settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


class Recorder:
    """Stands in for run_cases: records the cases a command would simulate."""

    def __init__(self):
        self.calls = []

    def __call__(self, cases, outputs, **options):
        self.calls.append((cases, outputs, options))
        return []


def run(argv: list[str], monkeypatch) -> tuple[int, str, Recorder]:
    """``thesis-repro ARGV`` in-process with run_cases recorded: (exit status, stderr, recorder)."""
    recorder = Recorder()
    monkeypatch.setattr("thesis_repro.cli.cases.run_cases", recorder)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as stop:  # argparse's own usage errors (exit 2 with its message)
            code = stop.code
    return code, err.getvalue(), recorder


def assert_accepted_or_rejected(code: int, err: str, recorder: Recorder, names: list[str]) -> None:
    """Accepted: the cases pass what a run relies on. Rejected: status 2, a message naming one
    of ``names``, no traceback, and no case reached run_cases."""
    assert "Traceback" not in err
    if currently_in_test_context():
        event("accepted" if code == 0 else "rejected")  # shown by --hypothesis-show-statistics
    if code == 0:
        [(cases, outputs, _)] = recorder.calls
        for case in cases:
            validate_case(case)
            check_window(case)
            assert math.isfinite(case.rpm) and case.rpm > 0
        return
    assert code == EXIT_CONFIG, err
    assert recorder.calls == [], "a rejected input reached the simulation"
    assert err.startswith(("thesis-repro: error:", "usage:")), err
    message = err.lower()
    assert any(name.lower() in message for name in names if name), f"no field of {names} named in {err!r}"


@PROPERTY
@given(key=keys, value=values, design=st.sampled_from(["free_end", "ideal_10", "roller_1", "flywheel_1"]),
       fidelity=st.sampled_from(["thesis", "corrected"]))
def test_generated_set_overrides_are_accepted_or_named(key, value, design, fidelity, tmp_path, monkeypatch):
    output = tmp_path / "out.nc"
    code, err, recorder = run(["simulate", design, "--rpm", "3000", "--fidelity", fidelity,
                               "--set", f"{key}={value}", "-o", str(output)], monkeypatch)
    field = key.strip().split(".")[-1] or "KEY=VALUE"
    # a bad value may also surface as the rule it breaks (window, Nyquist, power of two), named by its field
    assert_accepted_or_rejected(code, err, recorder, [field, key.strip(), "--set", "rpm", "n_samples",
                                                      "sample_every", "solver", "window"])
    assert not output.exists()


@PROPERTY
@given(rpm=speeds, fidelity=st.sampled_from(["thesis", "corrected"]))
def test_generated_speeds_are_accepted_or_named(rpm, fidelity, tmp_path, monkeypatch):
    code, err, recorder = run(["simulate", "free_end", "--rpm", rpm, "--fidelity", fidelity,
                               "-o", str(tmp_path / "out.nc")], monkeypatch)
    assert_accepted_or_rejected(code, err, recorder, ["rpm"])


PARAMETER_NAMES = ["bdamp", "ODF", "TF", "IDIR", "ODIR", "ODD", "mass", "radius", "type", "title", "colour", ""]


def design_values():
    return st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**30), 10**30),
                     st.sampled_from(["", "ten", None, True, [], {}, [1.0]]))


@PROPERTY
@given(kind=st.sampled_from(["theoretical_damper", "flywheel", "elastomer", "roller", "warp_drive", "", None, 3]),
       parameters=st.dictionaries(st.sampled_from(PARAMETER_NAMES), design_values(), max_size=4))
def test_generated_design_entries_are_accepted_or_named(kind, parameters, tmp_path, monkeypatch):
    base = yaml.safe_load((DEFAULTS_DIR / "designs.yaml").read_text())
    template = next(d for d in base.values() if d.get("type") == kind) if kind in {
        d.get("type") for d in base.values()} else {}
    entry = {**template, "type": kind, **parameters}
    designs = tmp_path / "mine.yaml"
    designs.write_text(yaml.safe_dump({"mine": entry}))
    config = tmp_path / "config.yaml"
    config.write_text(yaml.safe_dump({"designs_file": str(designs)}))
    code, err, recorder = run(["simulate", "mine", "--rpm", "3000", "--config", str(config),
                               "-o", str(tmp_path / "out.nc")], monkeypatch)
    assert_accepted_or_rejected(code, err, recorder, ["design 'mine'", "mine.yaml"])


WORKFLOW_KEYS = ["designs", "speeds_rpm", "fidelities", "results_dir", "max_cases_per_job", "model_file",
                 "fidelities_file", "designs_file", "spedes_rpm", ""]


@PROPERTY
@given(document=st.one_of(
    st.text(max_size=60),
    st.dictionaries(st.sampled_from(WORKFLOW_KEYS),
                    st.one_of(design_values(), st.lists(st.one_of(design_values(), st.text(max_size=8)), max_size=3),
                              st.text(max_size=10)), max_size=4).map(yaml.safe_dump),
))
def test_generated_configuration_files_are_accepted_or_named(document, tmp_path, monkeypatch):
    config = tmp_path / "config.yaml"
    config.write_text(document)
    code, err, recorder = run(["simulate", "free_end", "--rpm", "3000", "--config", str(config),
                               "-o", str(tmp_path / "out.nc")], monkeypatch)
    assert_accepted_or_rejected(code, err, recorder, [str(config), "design", "--config"])


def test_the_properties_can_fail(tmp_path, monkeypatch):
    """Negative control: an input that is wrongly accepted, or a rejection that does not name
    the field, fails the property's check."""
    code, err, recorder = run(["simulate", "free_end", "--rpm", "3000", "--set", "dt=nan",
                               "-o", str(tmp_path / "out.nc")], monkeypatch)
    assert code == EXIT_CONFIG
    with pytest.raises(AssertionError, match="no field"):
        assert_accepted_or_rejected(code, err, recorder, ["bdamp"])
    bad_case = Recorder()
    bad_case.calls.append(([{"rpm": float("nan")}], [Path("x.nc")], {}))
    with pytest.raises(Exception):  # noqa: B017 - any failure of the accepted-case checks
        assert_accepted_or_rejected(0, "", bad_case, ["rpm"])
