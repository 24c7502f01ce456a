"""One statistics function with the case's real sample rate: `thesis-repro stats`, the design
tables and the tracking store give the same four numbers for a run sampled every 100 steps."""

from __future__ import annotations

import json

import pytest
import xarray as xr

from thesis_repro.cli.main import main
from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.config.loader import load_config
from thesis_repro.execution import run_cases
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS, read_rows, write_tables
from thesis_repro.spectral import case_statistics
from thesis_repro.storage.layout import design_table_paths
from thesis_repro.storage.tracking import Store


@pytest.fixture(scope="module")
def sampled_every_100(tmp_path_factory):
    """free_end at 6000 rev/min, corrected fidelity, one sample every 100 RK4 steps (10 kHz)."""
    root = tmp_path_factory.mktemp("sample_every")
    case = apply_overrides(case_config(load_config(), "free_end", 6000, "corrected"), ["sample_every=100"])
    store = Store(root / "tracking.sqlite")
    output = root / "runs" / "corrected" / "free_end" / "6000.nc"
    run_cases([case], [output], store=store, records=True)
    return root, output, store


def test_stats_tables_and_store_agree(sampled_every_100, capsys):
    root, output, store = sampled_every_100
    assert main(["stats", str(output), "--json"]) == 0
    from_cli = json.loads(capsys.readouterr().out)
    write_tables(root, "corrected", {"free_end": ["runs/corrected/free_end/6000.nc"]})
    from_table = read_rows(design_table_paths(root / "tables" / "corrected", "free_end")[0])
    (row,) = from_table.values()
    (run,) = store.runs()
    assert run["metric_settings"]["sample_rate_hz"] == 10000.0
    for name in STATISTIC_FIELDS:
        assert from_cli[name] == row[name] == run["metrics"][name], name


def test_the_sample_rate_matters(sampled_every_100):
    """Negative control: the thesis's 5000 Hz assumed for this window gives other numbers
    (its band covers other bins), so the agreement above is not an accident of the rate."""
    _, output, store = sampled_every_100
    (run,) = store.runs()
    with xr.open_dataset(output) as dataset:
        assumed = case_statistics(dataset, sample_rate_hz=5000.0)
    assert all(abs(assumed[name] - run["metrics"][name]) > 1e-3 * abs(run["metrics"][name])
               for name in ("sum_10", "sum_19"))
