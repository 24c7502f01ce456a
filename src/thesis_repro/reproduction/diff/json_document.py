"""The diff as JSON (``results/diff.json``, ``thesis-repro diff --format json``): the settings, the
exit code, the summary and every cell with both comparisons (NaN and infinity as null)."""

from __future__ import annotations

import json
import math
from dataclasses import asdict

from thesis_repro.reproduction.diff.cells import CellDiff
from thesis_repro.reproduction.diff.compute import Diff


def diff_json(diff: Diff) -> str:
    """The diff as JSON: settings, exit code, summary and every cell (NaN/inf as null)."""
    def clean(value):
        if isinstance(value, float) and not math.isfinite(value):
            return None
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items()}
        if isinstance(value, list):
            return [clean(v) for v in value]
        return value

    document = {"fidelity": diff.fidelity, "tolerance": diff.tolerance, "results_dir": diff.results_dir,
                "runs_file": diff.runs_file, "exit_code": diff.exit_code, "summary": diff.summary(),
                "cells": [_cell_record(d) for d in diff.cells]}
    return json.dumps(clean(document), indent=1) + "\n"


def _cell_record(d: CellDiff) -> dict:
    return {"cell": asdict(d.cell), "run": d.run, "flag": d.flag, "as_run": asdict(d.as_run),
            "as_printed": asdict(d.as_printed)}
