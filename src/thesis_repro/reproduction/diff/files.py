"""The diff's files in the results directory: :func:`write_diff_reports` writes ``diff.md`` and
``diff.json``, :func:`read_diff` reads the JSON back for the report."""

from __future__ import annotations

import json
from pathlib import Path

from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.diff.cells import CellDiff, Comparison
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.reproduction.diff.json_document import diff_json
from thesis_repro.reproduction.diff.markdown import diff_markdown
from thesis_repro.reproduction.published import PublishedCell
from thesis_repro.reproduction.run_plan.plan import RunPlan
from thesis_repro.storage.atomic import write_text_atomic


def read_diff(path: Path | str, plan: RunPlan) -> Diff:
    """The diff written by :func:`write_diff_reports` (``results/diff.json``), for the report,
    which reads the diff rather than computing it again. ``plan`` is the run plan it was
    computed with (rebuilt from the configuration; it holds no results)."""
    path = Path(path)
    try:
        document = json.loads(path.read_text())
        cells = [CellDiff(PublishedCell(**record["cell"]), record["run"], record["flag"],
                          Comparison(**record["as_run"]), Comparison(**record["as_printed"]))
                 for record in document["cells"]]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ConfigError(f"{path}: not a diff written by thesis-repro ({error}); run snakemake") from None
    return Diff(cells, float(document["tolerance"]), plan, str(document["results_dir"]))


def write_diff_reports(diff: Diff, markdown_path: Path | str, json_path: Path | str) -> None:
    """Write the diff as Markdown and JSON (atomically), e.g. ``results/diff.md`` and ``results/diff.json``."""
    write_text_atomic(diff_markdown(diff), markdown_path)
    write_text_atomic(diff_json(diff), json_path)
