"""Ranking of the forensic search's candidates: each one's distance to the published cells of its
block (the diff's own comparison), and the outputs ``{block}.csv``, ``{block}.best.csv`` and
``summary.json`` (:func:`write_forensics`, :func:`read_forensics`)."""

from __future__ import annotations

import csv
import io
import json
import logging
import math
import time
from dataclasses import replace
from pathlib import Path

from thesis_repro.config.configuration import Config
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff.cells import COMPUTED, DEFAULT_TOLERANCE, EXEMPT_FLAGS, compare_cells
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.plan import Resolution, RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import Layout, record_path
from thesis_repro.studies.forensics.cases import block_cells, candidate_file, forensic_cases
from thesis_repro.studies.forensics.space import Candidate, SearchSpace

logger = logging.getLogger(__name__)

#: Columns of ``{block}.csv``.
RANKING_FIELDS: tuple[str, ...] = ("rank", "candidate", "entry", "label", "status", "reproduces", "max_rel_error",
                                   "mean_rel_error", "cells", "counted", "within", "outside", "not_computed",
                                   "diverged_speeds", "trajectory", "overrides")
#: Columns of ``{block}.best.csv``.
BEST_FIELDS: tuple[str, ...] = ("table", "design", "rpm", "point", "statistic", "frequency_hz", "published",
                                "computed", "rel_error", "status", "flag", "run")


def _candidate_plan(base: RunPlan, space: SearchSpace, candidate: Candidate, hashes: dict[str, str]) -> RunPlan:
    """The workflow's run plan with the block's as-run spec at the searched speeds pointing at
    ``candidate``'s case files."""
    resolutions = dict(base.resolutions)
    for rpm in space.speeds:
        path = candidate_file(base.fidelity, candidate, rpm)
        resolutions[(space.block, "as_run", rpm)] = Resolution(
            space.block, "as_run", rpm, "planned", design=candidate.design, overrides=candidate.overrides,
            note=f"forensic candidate {candidate.id}", path=path, config_hash=hashes[path])
    return replace(base, resolutions=resolutions, variants={})


def _score(compared, diverged: list) -> dict:
    """Distance and verdict of one candidate from its compared cells (as run)."""
    counted = [d for d in compared if d.counted and d.as_run.status in COMPUTED]
    errors = [d.as_run.rel_error for d in counted]
    outside = sum(1 for d in compared if d.flag not in EXEMPT_FLAGS and d.as_run.status in ("outside", "no_peak"))
    not_computed = sum(1 for d in compared if d.as_run.status not in (*COMPUTED, "no_peak"))
    within = sum(1 for d in compared if d.as_run.status == "ok")
    status = "diverged" if diverged else ("ok" if not not_computed else "incomplete")
    return {"status": status, "reproduces": status == "ok" and outside == 0 and bool(compared),
            "max_rel_error": max(errors) if errors and status == "ok" else None,
            "mean_rel_error": sum(errors) / len(errors) if errors and status == "ok" else None,
            "cells": len(compared), "counted": len(counted), "within": within, "outside": outside,
            "not_computed": not_computed, "diverged_speeds": " ".join(str(r) for r in diverged)}


def _sort_key(row: dict):
    """Reproducing first, then computed candidates by (cells outside, max, mean); diverged and
    incomplete ones last."""
    rank = {"ok": 0, "incomplete": 1, "diverged": 2}[row["status"]]
    big = math.inf
    return (rank, not row["reproduces"], row["outside"],
            big if row["max_rel_error"] is None else row["max_rel_error"],
            big if row["mean_rel_error"] is None else row["mean_rel_error"], row["candidate"])


def _csv(fields, rows) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(fields), lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in fields})
    return buffer.getvalue()


def output_files(layout: Layout, spaces: list[SearchSpace]) -> list[Path]:
    """The ranking outputs in ``layout``: the search's summary and, per block, its ranking and
    its best candidate's cells."""
    return [layout.forensics_summary,
            *(path for s in spaces for path in (layout.forensics_ranking(s.block), layout.forensics_best(s.block)))]


def write_forensics(config: Config, spaces: list[SearchSpace], results_dir: Path | str,
                    tolerance: float = DEFAULT_TOLERANCE) -> Path:
    """Tabulate every simulated case of the search and rank each space's candidates by their
    distance to the block's published cells (see the module docstring). Cases without a run
    record are counted as not run. Returns the path of ``summary.json``."""
    started = time.perf_counter()
    plan = build_plan(config)
    layout = Layout(results_dir)
    root = layout.forensics_dir
    cases = forensic_cases(config, spaces, plan)
    hashes = {path: case.config_hash for path, case in cases.items()}
    ran = {p for p in cases if record_path(root / p).is_file()}
    by_design: dict[str, list[str]] = {}
    for path in cases:
        if path in ran:
            by_design.setdefault(path.split("/")[2], []).append(path)
    write_tables(root, plan.fidelity, by_design)
    results = ResultSet(config, root, plan)
    summary = {"tolerance": tolerance, "fidelity": plan.fidelity, "results_dir": str(root),
               "measure": "relative error |computed - published| / |published| of the diff, over the cells it "
                          "counts (not flagged, not a published 0); reproduces = no cell outside the diff's "
                          "tolerance and every cell computed",
               "blocks": {}}
    for space in spaces:
        cells = block_cells(plan, space.block, space.speeds)
        rows = []
        for candidate in space.candidates:
            paths = {rpm: candidate_file(plan.fidelity, candidate, rpm) for rpm in space.speeds}
            if not all(p in ran for p in paths.values()):
                rows.append({"candidate": candidate.id, "entry": candidate.entry, "label": candidate.label,
                             "status": "not_run", "reproduces": False, "max_rel_error": None, "mean_rel_error": None,
                             "cells": len(cells), "counted": 0, "within": 0, "outside": 0, "not_computed": len(cells),
                             "diverged_speeds": "", "trajectory": candidate.trajectory,
                             "overrides": " ".join(candidate.overrides)})
                continue
            diverged = [rpm for rpm, p in paths.items()
                        if json.loads(record_path(root / p).read_text()).get("status") == "diverged"]
            results.plan = _candidate_plan(plan, space, candidate, hashes)
            compared = compare_cells(results.plan, results, cells, tolerance)
            row = {"candidate": candidate.id, "entry": candidate.entry, "label": candidate.label,
                   **_score(compared, diverged), "trajectory": candidate.trajectory,
                   "overrides": " ".join(candidate.overrides), "_compared": compared}
            rows.append(row)
        rows.sort(key=lambda r: (r["status"] == "not_run", _sort_key(r) if r["status"] != "not_run" else ()))
        for index, row in enumerate(rows, start=1):
            row["rank"] = index
        write_text_atomic(_csv(RANKING_FIELDS, rows), layout.forensics_ranking(space.block))
        best = rows[0]
        best_cells = [_best_cell(d) for d in best.get("_compared", [])]
        write_text_atomic(_csv(BEST_FIELDS, best_cells), layout.forensics_best(space.block))
        statuses = [r["status"] for r in rows]
        summary["blocks"][space.block] = {
            "space": space.source.split("/")[-1], "description": space.description,
            "speeds_rpm": list(space.speeds), "space_size": len(space.candidates), "cases": space.size,
            "trajectories": len({(c.trajectory, rpm) for c in space.candidates for rpm in space.speeds}),
            "ran": sum(1 for s in statuses if s != "not_run"), "diverged": statuses.count("diverged"),
            "incomplete": statuses.count("incomplete"), "not_run": statuses.count("not_run"),
            "cells": len(cells),
            "best": {k: best[k] for k in ("candidate", "entry", "label", "status", "max_rel_error", "mean_rel_error",
                                          "within", "outside", "cells", "overrides")},
            "reproduces": bool(best["reproduces"]),
            "reproducing": [r["candidate"] for r in rows if r["reproduces"]],
        }
    summary["elapsed_s"] = round(time.perf_counter() - started, 1)
    path = write_text_atomic(json.dumps(summary, indent=1, default=_json_default) + "\n", layout.forensics_summary)
    for block, entry in summary["blocks"].items():
        logger.info("%s: %s/%s candidates ran, %s diverged; best %s (max %s), reproduces: %s", block, entry["ran"],
                    entry["space_size"], entry["diverged"], entry["best"]["label"], entry["best"]["max_rel_error"],
                    entry["reproduces"])
    return path


def _json_default(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    raise TypeError(f"not JSON serialisable: {value!r}")


def _best_cell(d) -> dict:
    c = d.cell
    return {"table": c.table, "design": c.design, "rpm": c.rpm, "point": c.point, "statistic": c.statistic,
            "frequency_hz": c.frequency_hz, "published": c.value_text, "computed": d.as_run.value,
            "rel_error": d.as_run.rel_error, "status": d.as_run.status, "flag": d.flag or "", "run": d.run or ""}


def read_forensics(results_dir: Path | str) -> dict | None:
    """``summary.json`` of the search with each block's ranking rows (``ranking``) and best
    candidate's cells (``best_cells``), or ``None`` if the search has not been run."""
    layout = Layout(results_dir)
    if not layout.forensics_summary.is_file():
        return None
    summary = json.loads(layout.forensics_summary.read_text())
    for block, entry in summary["blocks"].items():
        for key, file in (("ranking", layout.forensics_ranking(block)), ("best_cells", layout.forensics_best(block))):
            entry[key] = list(csv.DictReader(file.open())) if file.is_file() else []
    return summary
