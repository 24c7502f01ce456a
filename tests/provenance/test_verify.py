"""``thesis-repro verify`` on the small workflow's run (a copy, tests/provenance/conftest.py):
it passes on what the run wrote, and fails, naming the case file and the command that
regenerates it, when a file is altered (and still parses), truncated or left without its
checksum; bad input is one line with exit status 2."""

from __future__ import annotations

import json
import shutil

import netCDF4
import pytest

from thesis_repro.cli.main import main
from thesis_repro.provenance import project
from thesis_repro.provenance.run_crate import build_run_crate
from thesis_repro.provenance.verify.rerun import sample
from thesis_repro.provenance.verify.source import Case

CASE = "runs/thesis/ideal_10/5500.nc"


def verify(capsys, *args) -> tuple[int, str]:
    status = main(["verify", *map(str, args)])
    captured = capsys.readouterr()
    return status, captured.out + captured.err


def alter(path):
    """Change one displacement value of a case file; the file still opens as NetCDF."""
    with netCDF4.Dataset(path, "a") as dataset:
        dataset["displacement"][0, 0] = dataset["displacement"][0, 0] * 1.5 + 1e-3


def test_a_crate_passes_with_every_sampled_case_rerun_bit_for_bit(small_run, capsys):
    build_run_crate(small_run / "results")
    status, out = verify(capsys, small_run / "results")
    assert status == 0, out
    assert "re-run: 6 cases in this environment, 6 match, 0 differ" in out
    assert out.count("re-run bit for bit") == 6 and "verify: everything checked matches" in out


@pytest.mark.parametrize("packed", [False, True])
def test_an_altered_case_file_fails_naming_it_and_its_regenerating_command(small_run, tmp_path, capsys, packed):
    crate = build_run_crate(small_run / "results", tmp_path / "run.zip", include_data=True).path if packed \
        else build_run_crate(small_run / "results").path
    alter(small_run / "results" / CASE)  # the packed crate keeps the original: it still passes
    status, out = verify(capsys, crate, "--hashes")
    if packed:
        assert status == 0, out
        return
    assert status == 1, out
    line = next(line for line in out.splitlines() if "DIFFERS" in line)
    assert CASE in line and f"snakemake -j2 --forcerun results/{CASE}" in line
    assert "verify: 1 file(s) do not match" in out


def test_results_without_a_crate_are_checked_against_their_run_records(small_run, capsys):
    results = small_run / "results"
    assert verify(capsys, results, "--hashes")[0] == 0
    alter(results / CASE)
    status, out = verify(capsys, results, "--hashes")
    assert status == 1 and f"DIFFERS {CASE}: data hash" in out, out
    (results / CASE).write_bytes((results / CASE).read_bytes()[:1000])  # truncated
    status, out = verify(capsys, results, "--hashes")
    assert status == 1 and f"DIFFERS {CASE}: unreadable as NetCDF" in out and "--forcerun" in out, out


def test_a_rerun_that_differs_fails(small_run, capsys):
    for record_path in (small_run / "results" / "runs").rglob("*.json"):  # as if the run had computed other numbers
        record = json.loads(record_path.read_text())
        record["tracking"]["row"]["data_sha256"] = "0" * 64
        record_path.write_text(json.dumps(record))
    status, out = verify(capsys, small_run / "results", "--sample", "1")
    # the thesis case must match its record bit for bit; the corrected one passes within the
    # tolerance of the file's data (identical here), whatever its record's hash says
    assert status == 1 and "re-run: 2 cases in this environment, 1 match, 1 differ" in out, out
    assert "DIFFERS runs/thesis/ideal_10/" in out and "is not the record's 000000000000" in out, out
    assert "match   runs/corrected/ideal_10/" in out and "re-run within 1e-09" in out, out


def test_a_missing_checksum_is_reported(small_run, capsys):
    build_run_crate(small_run / "results")
    metadata = small_run / "results" / project.METADATA_FILE
    graph = json.loads(metadata.read_text())
    log = min(path.relative_to(small_run / "results").as_posix()
              for path in (small_run / "results" / "logs" / "simulate").glob("*.log"))
    entity = next(e for e in graph["@graph"] if e["@id"] == log)
    del entity["sha256"]
    metadata.write_text(json.dumps(graph))
    status, out = verify(capsys, small_run / "results", "--hashes")
    assert status == 1 and f"{log}: the crate records no SHA-256" in out, out


def test_the_sample_covers_every_design_type_and_both_fidelities():
    def case(design_type, fidelity, steps, name):
        config = {"design": name, "rpm": 3000, "fidelity": fidelity, "absorber": {"type": design_type},
                  "switches": {}, "solver": {}, "model": {}}  # a case's JSON (what the sample reads of it)
        return Case(name, None, {"status": "ok", "n_steps": steps,
                                 "tracking": {"row": {"config_json": json.dumps(config)}}})

    cases = [case(t, f, steps, f"{t}-{f}-{steps}") for t in ("roller", "flywheel", "elastomer", "theoretical_damper")
             for f in ("thesis", "corrected") for steps in (3, 1, 2)]
    chosen = sample(cases, 8)
    assert sorted(c.relative for c in chosen) == sorted(f"{t}-{f}-1" for t in ("roller", "flywheel", "elastomer",
                                                                                "theoretical_damper")
                                                        for f in ("thesis", "corrected"))
    assert len(sample(cases, 3)) == 8  # never fewer than one per group
    assert len(sample(cases, 10)) == 10 and len(sample(cases, None)) == 24


@pytest.mark.parametrize("make, message", [
    (lambda tmp: tmp / "absent", "no such file or directory"),
    (lambda tmp: tmp, "neither a run crate"),
    (lambda tmp: (tmp / "ro-crate-metadata.json").write_text("{}") and tmp, "not an RO-Crate"),
    (lambda tmp: shutil.copy(project.REPOSITORY_ROOT / project.METADATA_FILE, tmp) and tmp,
     "the repository's Workflow RO-Crate, not a run crate"),
])
def test_bad_input_is_one_line(tmp_path, capsys, make, message):
    status, out = verify(capsys, make(tmp_path))
    assert status == 2 and len(out.strip().splitlines()) == 1 and message in out, out


def test_a_crate_of_another_project_and_missing_files_are_one_line(small_run, tmp_path, capsys):
    crate = build_run_crate(small_run / "results", tmp_path / "refers").path
    (small_run / "results" / CASE).unlink()
    status, out = verify(capsys, crate)
    assert status == 2 and "files the crate lists are missing (first: " in out and len(out.splitlines()) == 1, out
    metadata = crate / project.METADATA_FILE
    metadata.write_text(metadata.read_text().replace("thesis-repro: the reproduction", "another workflow"))
    status, out = verify(capsys, crate)
    assert status == 2 and "a crate of another project" in out and len(out.splitlines()) == 1, out
