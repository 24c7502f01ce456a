"""``thesis-repro stats`` and the per-design tables, on one real thesis-fidelity run."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from thesis_repro.cli.main import main
from thesis_repro.reproduction.band_tables import (
    STATISTIC_FIELDS,
    read_peaks,
    read_rows,
    run_statistics,
    write_design_table,
)
from thesis_repro.reproduction.published import load_published
from thesis_repro.spectral import case_statistics


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """Ideal Damper = 100 at 6000 rev/min, thesis fidelity (the shortest run of Table 3)."""
    path = tmp_path_factory.mktemp("run") / "ideal_100_6000.nc"
    assert main(["simulate", "ideal_100", "--rpm", "6000", "-o", str(path)]) == 0
    return path


def test_stats_prints_the_four_statistics(run_file, capsys):
    assert main(["stats", str(run_file)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "ideal_100 at 6000 rev/min, thesis fidelity, t_skip 0.7 s" in lines[0]
    printed = {f"{line.split()[0]}_{line.split()[1][:-2]}": float(line.split()[2]) for line in lines[1:]}
    with xr.open_dataset(run_file) as dataset:
        expected = case_statistics(dataset)
    assert set(printed) == set(STATISTIC_FIELDS)
    for name in STATISTIC_FIELDS:
        assert printed[name] == pytest.approx(expected[name], abs=5e-7)


def test_stats_json_reproduces_table_3(run_file, capsys):
    assert main(["stats", str(run_file), "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert (document["design"], document["rpm"], document["fidelity"]) == ("ideal_100", 6000.0, "thesis")
    published = {f"{c.statistic}_{c.point}": c.value for c in load_published()
                 if (c.table, c.design, c.rpm) == (3, "ideal_100", 6000)}
    assert set(published) == set(STATISTIC_FIELDS)
    for name, value in published.items():
        assert document[name] == pytest.approx(value, rel=1e-5), name  # measured: 3.3e-6 (max_10)


def test_design_table_round_trip(run_file, tmp_path):
    stats = run_statistics(run_file, file="runs/thesis/ideal_100/6000.nc")
    assert stats.variant == "plain" and stats.status == "ok"
    frequencies = [f for _, f, _ in stats.peaks]
    assert frequencies and min(frequencies) >= 150 and max(frequencies) <= 551
    rows_path, peaks_path, nc_path = write_design_table([stats], tmp_path, "ideal_100")
    row = read_rows(rows_path)["runs/thesis/ideal_100/6000.nc"]
    assert row["config_hash"] == stats.config_hash
    assert [row[k] for k in STATISTIC_FIELDS] == [stats.statistics[k] for k in STATISTIC_FIELDS]
    assert len(read_peaks(peaks_path)[("runs/thesis/ideal_100/6000.nc", 19)]) == \
        sum(1 for p, _, _ in stats.peaks if p == 19)
    with xr.open_dataset(nc_path) as table:
        assert table["sum_19"].attrs["units"] == "in"
        np.testing.assert_array_equal(table["max_10"].values, [stats.statistics["max_10"]])
        assert table.sizes["peak"] == len(stats.peaks)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ideal_100.csv", "ideal_100.nc", "ideal_100.peaks.csv"]


def test_variant_name_comes_from_the_path(run_file):
    assert run_statistics(run_file, file="runs/thesis/free_end/as_run/1500.nc").variant == "as_run"


def test_stats_of_a_missing_file(tmp_path, capsys):
    assert main(["stats", str(tmp_path / "none.nc")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_stats_of_a_file_that_is_not_a_case(tmp_path, capsys):
    path = tmp_path / "other.nc"
    xr.Dataset({"x": ("t", np.zeros(3))}).to_netcdf(path)
    assert main(["stats", str(path)]) == 2
    assert "not a thesis-repro case file" in capsys.readouterr().err
    text = tmp_path / "text.nc"
    text.write_text("not netcdf")
    assert main(["stats", str(text)]) == 2
    err = capsys.readouterr().err
    assert f"{text}: not a NetCDF file of thesis-repro" in err
    assert err.count("\n") == 1 and "engine" not in err  # one line, not xarray's backend message


def test_stats_of_an_incomplete_window(run_file, tmp_path, capsys):
    with xr.open_dataset(run_file) as dataset:
        short = dataset.isel(sample=slice(0, 1000)).load()
    short.attrs["status"] = "window_incomplete"
    path = tmp_path / "short.nc"
    short.to_netcdf(path)
    assert main(["stats", str(path)]) == 2
    assert "window did not fill" in capsys.readouterr().err
    assert np.isnan(run_statistics(path).statistics["sum_10"])


def test_stats_of_a_diverged_case(make_case, tmp_path, capsys):
    """The workflow's status-only file of a diverged case: a one-line answer with its error."""
    from thesis_repro.execution import run_cases

    path = tmp_path / "elastomer_1_3000.nc"
    run_cases([make_case("elastomer_1", 3000, "thesis")], [path], records=True)
    assert main(["stats", str(path)]) == 2
    err = capsys.readouterr().err
    assert "the case diverged" in err and "at step" in err and "Traceback" not in err
