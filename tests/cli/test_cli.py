"""The thesis-repro command line: simulate, designs, error handling."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from helpers import assert_git_commit
from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.storage.netcdf import result_dataset, write_atomic


def test_simulate_writes_netcdf_with_provenance(tmp_path, capsys):
    output = tmp_path / "ideal_10_6000.nc"
    assert main(["simulate", "ideal_10", "--rpm", "6000", "--set", "n_samples=64", "-o", str(output)]) == 0
    assert "us/step" in capsys.readouterr().err  # progress line
    with xr.open_dataset(output) as ds:
        assert ds["displacement"].dims == ("sample", "point")
        assert ds["displacement"].attrs["units"] == "in"
        assert ds["rotation"].attrs["units"] == "rad"
        assert ds["time"].attrs["units"] == "s"
        assert ds["displacement"].dtype == np.float32
        assert list(ds["point"].values) == list(range(1, 20))
        assert ds.sizes["sample"] == 64
        assert ds.attrs["design"] == "ideal_10"
        assert ds.attrs["fidelity"] == "thesis"
        assert ds.attrs["rpm"] == 6000
        assert ds.attrs["switch_float32"] == 1
        assert ds.attrs["solver_n_samples"] == 64
        assert ds.attrs["design_bdamp"] == 10.0
        assert len(ds.attrs["config_hash"]) == 64
        assert json.loads(ds.attrs["config_json"])["solver"]["n_samples"] == 64
        assert_git_commit(ds.attrs["code_git_commit"])
        assert ds.attrs["version_numba"]
        assert ds.attrs["us_per_step"] > 0
        assert ds.attrs["n_steps"] == int(ds["step"][-1])
        assert float(ds["listing_time"][0]) > 0.7


def test_designs_lists_parameters_with_units(capsys):
    assert main(["designs"]) == 0
    out = capsys.readouterr().out
    assert "ideal_100" in out and "bdamp = 100.0 lbf*in*s/rad" in out


@pytest.mark.parametrize("argv, fragment", [
    (["simulate", "ideal_7", "--rpm", "3000"], "design: 'ideal_7' is not defined; allowed: "),
    (["simulate", "free_end", "--rpm", "-3000"], "rpm"),
    (["simulate", "free_end", "--rpm", "3000", "--fidelity", "exact"], "--fidelity"),
    (["simulate", "free_end", "--rpm", "3000", "--set", "bdamp=-1"], "'bdamp'"),
    (["simulate", "free_end", "--rpm", "3000", "--set", "tskip=0.9"], "--set tskip"),
    (["simulate", "free_end", "--rpm", "6000", "--fidelity", "corrected", "--set", "n_samples=65536"],
     "do not fit"),
    # Hypothesis's falsifying example: rpm / 60 underflows to 0 (was a ZeroDivisionError)
    (["simulate", "free_end", "--rpm", "5e-324", "--fidelity", "corrected"], "rpm: 4.94066e-324 rev/min is too small"),
    (["simulate", "free_end", "--rpm", "1e-40"], "not a finite float32 time; allowed: rpm > 2.67e-35"),
    # a speed beyond float32's range: refused by the window rule, with no RuntimeWarning on the way
    (["simulate", "free_end", "--rpm", "1e40"], "allowed: 0 < rpm <= 6076.63 rev/min"),
])
@pytest.mark.filterwarnings("error")  # a bad argument prints its one-line error and nothing else
def test_bad_arguments_exit_with_message_and_write_nothing(tmp_path, capsys, argv, fragment):
    output = tmp_path / "out.nc"
    assert main(argv + ["-o", str(output)]) == EXIT_CONFIG
    err = capsys.readouterr().err
    assert fragment in err
    assert "Traceback" not in err
    assert not output.exists()


def test_help_on_every_command(capsys):
    for argv in (["--help"], ["simulate", "--help"], ["designs", "--help"]):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 0
    assert "KEY=VALUE" in capsys.readouterr().out


def test_failed_write_leaves_no_file(tmp_path, monkeypatch, make_case):
    from thesis_repro.solver.simulate import simulate

    case = make_case("free_end", 6000, "thesis")
    case.solver["n_samples"] = 8
    dataset = result_dataset(simulate(case), case)

    def broken(self, path, **kwargs):
        with open(path, "wb") as handle:
            handle.write(b"partial")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    target = tmp_path / "case.nc"
    with pytest.raises(OSError, match="disk full"):
        write_atomic(dataset, target)
    assert list(tmp_path.iterdir()) == []


def test_allow_incomplete_writes_the_short_window_and_records_the_choice(tmp_path, capsys):
    output = tmp_path / "short.nc"
    argv = ["simulate", "free_end", "--rpm", "6000", "--set", "t_skip=1.45", "-o", str(output)]
    assert main(argv) == EXIT_CONFIG  # negative control: rejected without the flag
    assert "allowed: 0 < rpm <=" in capsys.readouterr().err and not output.exists()

    assert main(argv + ["--allow-incomplete"]) == 0
    assert "[window_incomplete:" in capsys.readouterr().err
    with xr.open_dataset(output) as ds:
        assert ds.attrs["status"] == "window_incomplete"
        assert ds.attrs["window_incomplete_allowed"] == 1
        assert 0 < ds.sizes["sample"] < 4096


def test_a_run_that_still_ends_incomplete_fails_and_writes_nothing(tmp_path, capsys, monkeypatch):
    """If the run's window is incomplete although the check let it pass (the check disabled
    here), the CLI exits non-zero, writes nothing and the tracking store says failed."""
    from thesis_repro.cli.main import EXIT_INCOMPLETE
    from thesis_repro.storage.tracking import DB_ENV, INVOCATION_ENV, Store

    db = tmp_path / "tracking.sqlite"
    monkeypatch.setenv(DB_ENV, str(db))
    monkeypatch.delenv(INVOCATION_ENV, raising=False)
    monkeypatch.setattr("thesis_repro.execution.check_window", lambda case: None)
    output = tmp_path / "x.nc"
    code = main(["simulate", "free_end", "--rpm", "6000", "--set", "t_skip=1.45", "-o", str(output)])
    err = capsys.readouterr().err
    assert code == EXIT_INCOMPLETE, err
    assert "window incomplete" in err and "nothing written" in err and "Traceback" not in err
    assert not output.exists()
    [run] = Store(db).runs()
    assert run["status"] == "failed"


def test_simulate_takes_several_speeds_and_stats_several_files(tmp_path, capsys):
    """One command per design for a speed list (-o with {rpm}); stats of every file in one call;
    the kernel time is reported apart from the compile (or cache load) time."""
    pattern = tmp_path / "free_end_{rpm}.nc"
    assert main(["simulate", "free_end", "--rpm", "6000", "5500", "--set", "n_samples=64", "-o", str(pattern)]) == 0
    err = capsys.readouterr().err.splitlines()
    progress = [line for line in err if "steps, kernel" in line]
    assert len(progress) == 2 and all("us/step" in line for line in progress)
    assert any("compiling or loading the kernels" in line for line in err)  # reported apart, once per batch
    files = [tmp_path / "free_end_6000.nc", tmp_path / "free_end_5500.nc"]
    for path, rpm in zip(files, (6000, 5500), strict=False):
        with xr.open_dataset(path) as ds:
            assert ds.attrs["rpm"] == rpm
    assert main(["stats", *map(str, files), "--json"]) == 0
    documents = json.loads(capsys.readouterr().out)
    assert [d["rpm"] for d in documents] == [6000.0, 5500.0]
    assert documents[0]["sum_19"] != documents[1]["sum_19"]


@pytest.mark.parametrize("args, fragment", [
    (["--rpm", "6000", "5500", "-o", "x.nc"], "-o/--output: 'x.nc' names one file for 2 speeds; put {rpm} in it"),
    (["--rpm", "6000", "6000", "-o", "x_{rpm}.nc"], "--rpm: 6000 6000: a speed is given twice"),
])
def test_simulate_refuses_a_speed_list_it_cannot_write(tmp_path, capsys, monkeypatch, args, fragment):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "free_end", *args]) == EXIT_CONFIG
    assert fragment in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []  # nothing simulated, nothing written


def test_designs_columns_line_up_for_any_name_length(tmp_path, capsys):
    import yaml

    long_name = "annular_flywheel_8x3x1p5_castor"
    (tmp_path / "d.yaml").write_text(yaml.safe_dump({long_name: {"type": "flywheel", "ODF": 8.0, "IDF": 3.0,
                                                                 "Lf": 1.5}}))
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({"designs_file": str(tmp_path / "d.yaml")}))
    assert main(["designs", "--config", str(tmp_path / "c.yaml")]) == 0
    heads = [line for line in capsys.readouterr().out.splitlines() if line[:1] in ("*", " ") and line[2:3] != " "]
    names = {line.split()[1] if line.startswith("*") else line.split()[0] for line in heads}
    assert long_name in names and "free_end" in names          # the user's design beside the built-in ones
    columns = {line.index(" " + kind + " ") for line in heads for kind in ("flywheel", "theoretical_damper")
               if " " + kind + " " in line}
    assert len(columns) == 1, heads                             # every type starts in the same column


def test_progress_goes_through_logging_and_quiet_silences_it(tmp_path, capsys):
    output = tmp_path / "x.nc"
    argv = ["simulate", "free_end", "--rpm", "6000", "--set", "n_samples=8", "-o", str(output)]
    assert main(argv) == 0
    assert "together (lane batches) ..." in capsys.readouterr().err  # the library's INFO records, on the terminal
    assert main(["--quiet", *argv]) == 0
    assert capsys.readouterr().err == ""
    assert main(["--quiet", "simulate", "free_end", "--rpm", "1e5", "-o", str(tmp_path / "y.nc")]) == EXIT_CONFIG
    assert "allowed: 0 < rpm <=" in capsys.readouterr().err  # errors are never silenced
    import logging

    assert logging.getLogger("thesis_repro").handlers == []  # the CLI removed its handler
