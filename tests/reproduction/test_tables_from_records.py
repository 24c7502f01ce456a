"""The design tables take a case's band statistics from its run record, where the simulation
job put them (the same numbers as analysing the case file), and read the case file only when
the record has none for it."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.reproduction.band_tables import (
    RECORD_KEY,
    dataset_statistics,
    read_rows,
    record_statistics,
    run_statistics,
    write_tables,
)
from thesis_repro.solver.result import SimulationResult
from thesis_repro.storage.layout import design_table_paths, record_path
from thesis_repro.storage.netcdf import result_dataset, write_atomic
from thesis_repro.storage.run_records import write_run_record

FILE = "runs/corrected/free_end/6000.nc"


@pytest.fixture
def case_file(tmp_path):
    """A corrected free-end case file with a synthetic window (no simulation: the tables'
    plumbing is under test) and its run record holding its statistics, as a job writes them."""
    case = copy.deepcopy(case_config(load_config(), "free_end", 6000, "corrected"))
    solver = case.solver
    count, every = solver["n_samples"], solver["sample_every"]
    steps = np.arange(1, count + 1, dtype=np.int64) * every
    t = steps * solver["dt"]
    rng = np.random.default_rng(21)
    positions = rng.standard_normal((count, 38)) * 1e-4 + 1e-3 * np.sin(2 * np.pi * 300 * t)[:, None]
    result = SimulationResult(positions=positions, listing_time=t, step=steps, n_points=19, extra_dof_names=(),
                              status="ok", n_steps=int(steps[-1]), wall_time_s=1.0, dt=solver["dt"],
                              final_positions=positions[-1], final_rates=positions[-1])
    dataset = result_dataset(result, case)
    write_atomic(dataset, tmp_path / FILE)
    statistics = dataset_statistics(dataset, FILE)
    write_run_record(record_path(tmp_path / FILE), case, "ok", **{RECORD_KEY: record_statistics(statistics)})
    return tmp_path, statistics


def _row(root):
    write_tables(root, "corrected", {"free_end": [FILE]})
    (row,) = read_rows(design_table_paths(root / "tables" / "corrected", "free_end")[0]).values()
    return row


def test_the_record_holds_what_the_case_file_gives(case_file):
    root, statistics = case_file
    from_file = run_statistics(root / FILE, file=FILE)
    assert from_file == statistics and from_file.peaks  # the dataset as written and as read back
    row = _row(root)
    assert all(row[k] == statistics.row()[k] for k in ("sum_10", "max_10", "sum_19", "max_19"))


def test_the_tables_read_the_record_and_fall_back_to_the_file(case_file):
    root, statistics = case_file
    record_file = record_path(root / FILE)
    record = json.loads(record_file.read_text())
    record[RECORD_KEY]["row"]["sum_10"] = 2 * statistics.statistics["sum_10"]  # marks what the table read
    record_file.write_text(json.dumps(record))
    assert _row(root)["sum_10"] == 2 * statistics.statistics["sum_10"]
    record["config_hash"] = "another configuration"  # a stale record: the case file is analysed
    record_file.write_text(json.dumps(record))
    assert _row(root)["sum_10"] == statistics.statistics["sum_10"]
    del record[RECORD_KEY]  # a record without statistics (written before): the case file
    record_file.write_text(json.dumps(record))
    assert _row(root)["sum_10"] == statistics.statistics["sum_10"]
