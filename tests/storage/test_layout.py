"""Results paths (thesis_repro.storage.layout)."""

from pathlib import Path

import pytest

from thesis_repro.storage.layout import results_root


def test_the_results_directory_is_found_from_a_declared_file():
    assert results_root("results/tables/thesis/free_end.csv", "tables/thesis/free_end.csv") == Path("results")
    staged = ".snakemake/storage/fs/store/results/diff.md"  # a storage plugin's local copy
    assert results_root(staged, "diff.md") == Path(".snakemake/storage/fs/store/results")
    assert results_root("diff.md", "diff.md") == Path(".")
    with pytest.raises(ValueError, match="not the results file"):
        results_root("results/tables/thesis/free_end.csv", "tables/corrected/free_end.csv")
