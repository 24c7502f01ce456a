"""Every results path comes from one place (thesis_repro.storage.layout.Layout): its products
where docs/architecture.md and the rules' outputs put them, spelled out here by hand."""

from __future__ import annotations

import dataclasses
import inspect
from pathlib import Path

import pytest

from helpers.layout import EXPECTED
from thesis_repro.storage.layout import Layout, record_path, run_file


def product(layout: Layout, name: str, args: tuple):
    value = getattr(layout, name)
    return value(*args) if callable(value) else value


def products() -> list[str]:
    """Every public method and property of Layout that names a path (not the joiners)."""
    return sorted(name for name, member in inspect.getmembers(Layout)
                  if not name.startswith("_") and name not in ("path", "table", "ablation", "results_dir")
                  and (isinstance(member, property) or inspect.isfunction(member)))


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_every_product_lives_where_the_workflow_puts_it(name):
    args, expected = EXPECTED[name]
    assert product(Layout("results"), name, args) == Path(expected)


def test_every_product_is_spelled_out_here_and_no_two_share_a_path():
    assert products() == sorted(EXPECTED)  # a new product gets its expected place above
    paths = [product(Layout("results"), name, args) for name, (args, _) in EXPECTED.items()]
    assert len(set(paths)) == len(paths)


def test_a_case_file_and_a_table_are_named_as_the_relative_layout_names_them():
    layout = Layout(Path("/scratch") / "results")
    assert layout.run("thesis", "roller_1", 1500.5, "as_printed") == \
        Path("/scratch/results/runs/thesis/roller_1/as_printed/1500.5.nc")
    assert layout.run("thesis", "roller_1", 3000) == layout.path(run_file("thesis", "roller_1", 3000))
    assert record_path(layout.run("thesis", "roller_1", 3000)) == \
        Path("/scratch/results/runs/thesis/roller_1/3000.json")
    assert layout.table("thesis", "free_end") == (Path("/scratch/results/tables/thesis/free_end.csv"),
                                                  Path("/scratch/results/tables/thesis/free_end.peaks.csv"),
                                                  Path("/scratch/results/tables/thesis/free_end.nc"))


def test_an_ablation_is_laid_out_as_a_results_directory():
    ablation = Layout("results").ablation("firing")
    assert ablation == Layout("results/ablation/firing")
    assert ablation.runs_file == Path("results/ablation/firing/runs.yaml")
    assert ablation.diff_json == Path("results/ablation/firing/diff.json")
    assert ablation.table("thesis", "free_end")[0] == Path("results/ablation/firing/tables/thesis/free_end.csv")


def test_a_layout_is_a_frozen_value():
    layout = Layout("results")
    assert layout == Layout(Path("results")) and hash(layout) == hash(Layout(Path("results")))
    assert layout != Layout("elsewhere")
    assert isinstance(layout.results_dir, Path)
    with pytest.raises(dataclasses.FrozenInstanceError):
        layout.results_dir = Path("elsewhere")
