"""The forensic search: which declared variation of the printed listings produced the
published cells that no run reproduces yet (issue 16).

A *search space* (``config/forensics/{block}.yaml``, :data:`FORENSICS_DIR`) names a *block* (a
run of ``config/published/runs.yaml``, e.g. ``ideal_10``), the speeds of the block that are
unexplained, a base design and a finite list of *candidates*: products of ``--set`` values
(``set``), optionally crossed with axes whose keys change together (``together``, e.g. both
moduli in MPa), each crossed with every output window of ``windows``. Nothing here reads the
published tables to choose a candidate: every declared candidate is run, then all are ranked.

* **Cases.** A candidate at a speed is one ordinary case (``config.case.apply_overrides`` on the
  thesis fidelity), simulated by :func:`thesis_repro.execution.run_cases` (tracked, NetCDF, run
  record; a divergence is recorded, not an error) to
  ``{results}/forensics/runs/{fidelity}/{design}/{candidate id}/{rpm}.nc``. Identical candidates of
  two spaces (same design and overrides) are one case file. Candidates that differ only in their
  output window (:data:`WINDOW_KEYS`) have the same *trajectory*: :func:`case_jobs` keeps them in
  one job, adjacent, so that a batched kernel can integrate them once.
* **Baselines.** A block whose cells are peak increases over another block (Table 6) needs that
  block's as-run case too; it is simulated under the same root at the path the workflow's run
  plan gives it.
* **Distance.** For each candidate a copy of the workflow's run plan points the block's as-run
  spec at the candidate's files, and :func:`thesis_repro.reproduction.diff.compare_cells` (the
  diff's own comparison) compares every published cell of the block at the searched speeds
  (cells whose run, or whose peak-increase baseline, is the block). The distance is the maximum
  and the mean relative error over the cells the diff counts (not flagged, not a published 0);
  the candidate *reproduces* the block if no cell is outside the diff's tolerance or without a
  computed value. A candidate with a diverged case is ``diverged`` and ranked last.

Outputs (:func:`write_forensics`): ``{results}/forensics/{block}.csv`` (every candidate, sorted),
``{block}.best.csv`` (the cells of the best candidate) and ``summary.json``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import logging
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

from thesis_repro.config.case import apply_overrides, case_config, config_hash, override_keys
from thesis_repro.config.loader import DEFAULTS_DIR, read_yaml
from thesis_repro.errors import ConfigError
from thesis_repro.execution import run_cases
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.reproduction.diff import COMPUTED, DEFAULT_TOLERANCE, EXEMPT_FLAGS, compare_cells
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan import Resolution, RunPlan, build_plan
from thesis_repro.solver.inputs import window_steps
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import record_path, run_file

__all__ = [
    "FORENSICS_DIR",
    "WINDOW_KEYS",
    "Candidate",
    "SearchSpace",
    "baseline_files",
    "case_jobs",
    "cases_of_files",
    "forensic_cases",
    "forensics_directory",
    "load_spaces",
    "spaces_directory",
    "output_files",
    "read_forensics",
    "run_forensic_cases",
    "write_forensics",
]

logger = logging.getLogger(__name__)

#: The shipped search spaces, one file per unexplained block.
FORENSICS_DIR = DEFAULTS_DIR / "forensics"
#: Overrides that change only the output window of a case (where the run stops and which samples
#: it keeps), never its trajectory: candidates differing only in these share one integration.
WINDOW_KEYS: tuple[str, ...] = ("t_skip", "window", "revolutions")
#: Cases per Snakemake job (whole trajectories are never split across jobs).
CASES_PER_JOB = 24
#: Columns of ``{block}.csv``.
RANKING_FIELDS: tuple[str, ...] = ("rank", "candidate", "entry", "label", "status", "reproduces", "max_rel_error",
                                   "mean_rel_error", "cells", "counted", "within", "outside", "not_computed",
                                   "diverged_speeds", "trajectory", "overrides")
#: Columns of ``{block}.best.csv``.
BEST_FIELDS: tuple[str, ...] = ("table", "design", "rpm", "point", "statistic", "frequency_hz", "published",
                                "computed", "rel_error", "status", "flag", "run")

_SPACE_KEYS = {"block", "speeds_rpm", "design", "description", "windows", "candidates", "cases_per_job"}
_ENTRY_KEYS = {"name", "set", "together", "windows"}


@dataclass(frozen=True)
class Candidate:
    """One declared configuration of a block: a design and its ``--set`` overrides.

    ``settings`` change the trajectory, ``window`` only the output window
    (:data:`WINDOW_KEYS`); both are ``((key, value), ...)`` in declaration order. ``id`` names
    the candidate's case directory; ``trajectory`` is shared by its window-only variants.
    """

    design: str
    settings: tuple[tuple[str, object], ...]
    window: tuple[tuple[str, object], ...]
    entry: str
    #: the settings that differ from the design's configured values (what the trajectory depends on)
    changes: tuple[tuple[str, object], ...] | None = None

    @property
    def overrides(self) -> tuple[str, ...]:
        """The ``--set KEY=VALUE`` overrides (settings, then window)."""
        return tuple(f"{k}={_text(v)}" for k, v in (*self.settings, *self.window))

    @property
    def id(self) -> str:
        """``c`` + 10 hex digits of the design and the overrides (order-independent)."""
        return "c" + _digest([self.design, sorted(self.overrides)])

    @property
    def trajectory(self) -> str:
        """``t`` + 10 hex digits of the design and the settings that change it: equal for
        window-only variants (and for a setting spelled out at its configured value)."""
        changes = self.settings if self.changes is None else self.changes
        return "t" + _digest([self.design, sorted(f"{k}={_text(v)}" for k, v in changes)])

    @property
    def label(self) -> str:
        """The overrides as one line (``bdamp=100 bdamp_translation=velocity t_skip=0.8``)."""
        return " ".join(self.overrides) or "(the design as configured)"


@dataclass(frozen=True)
class SearchSpace:
    """A declared search space (see the module docstring); ``speeds`` in rev/min as the workflow
    writes them."""

    source: str
    block: str
    speeds: tuple
    design: str
    description: str
    candidates: tuple[Candidate, ...]
    cases_per_job: int

    @property
    def size(self) -> int:
        """Number of cases: candidates x speeds."""
        return len(self.candidates) * len(self.speeds)


def _text(value) -> str:
    """``--set`` text of a value (``true``, ``0.7``, ``velocity``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _digest(value) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()[:10]


#: The search's folder in the results directory.
RESULTS_FOLDER = "forensics"


def forensics_directory(results_dir: Path | str) -> Path:
    """``{results}/forensics``: the search's case files, rankings and summary."""
    return Path(results_dir) / RESULTS_FOLDER


# --------------------------------------------------------------------------------------------
# Loading and validation of the declared spaces (before anything runs)
# --------------------------------------------------------------------------------------------


def _values(value, where: str) -> list:
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{where}: must be a non-empty list of values")
    for item in value:
        if isinstance(item, (dict, list)) or item is None:
            raise ConfigError(f"{where}: {item!r} is not a scalar value (number, true/false or a name)")
    return value


def _window(value, where: str) -> tuple[tuple[str, object], ...]:
    if not isinstance(value, dict) or not value:
        raise ConfigError(f"{where}: a window is a mapping of {', '.join(WINDOW_KEYS)} to values, e.g. {{t_skip: 0.7}}")
    for key, item in value.items():
        if key not in WINDOW_KEYS:
            raise ConfigError(f"{where}: {key!r} is not a window setting; allowed: {', '.join(WINDOW_KEYS)}")
        _values([item], f"{where}.{key}")
    return tuple(value.items())


def _windows(value, where: str) -> list[tuple]:
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{where}: must be a non-empty list of windows, e.g. [{{t_skip: 0.7}}]")
    return [_window(w, f"{where}[{i}]") for i, w in enumerate(value)]


def _entry_candidates(entry, where: str, design: str, default_windows: list, allowed: set) -> list[Candidate]:
    if not isinstance(entry, dict):
        raise ConfigError(f"{where}: must be a mapping with keys among: {', '.join(sorted(_ENTRY_KEYS))}")
    for key in entry:
        if key not in _ENTRY_KEYS:
            raise ConfigError(f"{where}: unknown field {key!r}; allowed: {', '.join(sorted(_ENTRY_KEYS))}")
    name = entry.get("name")
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{where}.name: must be a non-empty text (what the entry varies)")
    axes: list[list[tuple]] = []
    settings = entry.get("set") or {}
    if not isinstance(settings, dict):
        raise ConfigError(f"{where}.set: must map override keys to lists of values")
    for key, values in settings.items():
        _check_key(key, f"{where}.set", allowed)
        axes.append([((key, v),) for v in _values(values, f"{where}.set.{key}")])
    together = entry.get("together") or []
    if not isinstance(together, list):
        raise ConfigError(f"{where}.together: must be a list of axes, each a list of mappings KEY: VALUE")
    for index, axis in enumerate(together):
        here = f"{where}.together[{index}]"
        if not isinstance(axis, list) or not axis or not all(isinstance(a, dict) and a for a in axis):
            raise ConfigError(f"{here}: must be a non-empty list of mappings KEY: VALUE (alternatives)")
        for alternative in axis:
            for key, value in alternative.items():
                _check_key(key, here, allowed)
                _values([value], f"{here}.{key}")
        axes.append([tuple(a.items()) for a in axis])
    windows = _windows(entry["windows"], f"{where}.windows") if "windows" in entry else default_windows
    candidates = []
    for combination in itertools.product(*axes):
        chosen = tuple(item for part in combination for item in part)
        keys = [k for k, _ in chosen]
        if len(set(keys)) != len(keys):
            raise ConfigError(f"{where}: a key is set twice in one candidate ({', '.join(keys)})")
        for window in windows:
            candidates.append(Candidate(design, chosen, window, name.strip()))
    return candidates


def _check_key(key, where: str, allowed: set) -> None:
    if key in WINDOW_KEYS:
        raise ConfigError(f"{where}: {key!r} changes only the output window; declare it under 'windows'")
    if key not in allowed:
        raise ConfigError(f"{where}: {key!r} is not an override of the design; allowed: {', '.join(sorted(allowed))}")


def load_space(path: Path | str, config: dict, fidelity: str, published_speeds: dict | None = None) -> SearchSpace:
    """Read and validate one search space file against the workflow ``config``.

    Every error names the file and the field: unknown fields, an unknown block (not a run of the
    runs file) or design, a speed the workflow does not run, an override key that is not a
    parameter, solver setting or switch of the design, a duplicate candidate.
    """
    source = str(path)
    document = read_yaml(Path(path))
    if not isinstance(document, dict):
        raise ConfigError(f"{source}: must be a mapping with keys among: {', '.join(sorted(_SPACE_KEYS))}")
    for key in document:
        if key not in _SPACE_KEYS:
            raise ConfigError(f"{source}: unknown field {key!r}; allowed: {', '.join(sorted(_SPACE_KEYS))}")
    for key in ("block", "speeds_rpm", "design", "windows", "candidates"):
        if key not in document:
            raise ConfigError(f"{source}: required field {key!r} is missing")
    block = document["block"]
    if published_speeds is not None and block not in published_speeds:
        raise ConfigError(f"{source}: block: {block!r} is not a run of the runs file; allowed: "
                          f"{', '.join(sorted(published_speeds))}")
    design = document["design"]
    if design not in config["design_table"]:
        raise ConfigError(f"{source}: design: {design!r} is not defined in {config['sources']['designs']}; "
                          f"allowed: {', '.join(sorted(config['design_table']))}")
    speeds = document["speeds_rpm"]
    if not isinstance(speeds, list) or not speeds:
        raise ConfigError(f"{source}: speeds_rpm: must be a non-empty list of rev/min")
    resolved = []
    for rpm in speeds:
        speed = next((r for r in config["speeds_rpm"] if r == rpm and not isinstance(rpm, bool)), None)
        if speed is None:
            raise ConfigError(f"{source}: speeds_rpm: {rpm!r} is not among the workflow's speeds_rpm "
                              f"({', '.join(map(str, config['speeds_rpm']))})")
        resolved.append(speed)
    per_job = document.get("cases_per_job", CASES_PER_JOB)
    if isinstance(per_job, bool) or not isinstance(per_job, int) or per_job < 1:
        raise ConfigError(f"{source}: cases_per_job: {per_job!r} must be a positive integer")
    entries = document["candidates"]
    if not isinstance(entries, list) or not entries:
        raise ConfigError(f"{source}: candidates: must be a non-empty list of entries")
    allowed = set(override_keys(case_config(config, design, resolved[0], fidelity))) - {"rpm", *WINDOW_KEYS}
    windows = _windows(document["windows"], f"{source}: windows")
    base = case_config(config, design, resolved[0], fidelity)
    paths = override_keys(base)

    def configured(key):
        value = base
        for part in paths[key]:
            value = value[part]
        return value

    candidates: list[Candidate] = []
    seen: dict[str, str] = {}
    for index, entry in enumerate(entries):
        where = f"{source}: candidates[{index}]"
        for candidate in _entry_candidates(entry, where, design, windows, allowed):
            candidate = replace(candidate, changes=tuple((k, v) for k, v in candidate.settings if configured(k) != v))
            if candidate.id in seen:
                raise ConfigError(f"{where}: candidate {candidate.label!r} is declared twice "
                                  f"(also in {seen[candidate.id]})")
            seen[candidate.id] = where
            candidates.append(candidate)
    return SearchSpace(source, block, tuple(resolved), design, str(document.get("description", "")).strip(),
                       tuple(candidates), per_job)


def spaces_directory(config: dict) -> Path:
    """The directory of the search spaces: the workflow's ``forensics_spaces`` or :data:`FORENSICS_DIR`."""
    return Path(config.get("forensics_spaces") or FORENSICS_DIR)


def load_spaces(config: dict, directory: Path | str | None = None, runs: list[str] | None = None) -> list[SearchSpace]:
    """Every search space of ``directory`` (``*.yaml``, by file name; default
    :func:`spaces_directory`), validated.

    ``runs`` are the run names of the runs file (checked if given). Two spaces of one block are
    refused.
    """
    directory = Path(directory) if directory is not None else spaces_directory(config)
    if not directory.is_dir():
        raise ConfigError(f"{directory}: no such directory of forensic search spaces")
    fidelity = "thesis" if "thesis" in config["fidelities"] else config["fidelities"][0]
    known = dict.fromkeys(runs) if runs is not None else None
    spaces: list[SearchSpace] = []
    for path in sorted(directory.glob("*.yaml")):
        space = load_space(path, config, fidelity, known)
        if any(s.block == space.block for s in spaces):
            raise ConfigError(f"{path}: block {space.block!r} already has a search space")
        spaces.append(space)
    return spaces


# --------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------


def candidate_case(config: dict, fidelity: str, candidate: Candidate, rpm) -> dict:
    """The effective case configuration of ``candidate`` at ``rpm`` (rev/min)."""
    return apply_overrides(case_config(config, candidate.design, rpm, fidelity), list(candidate.overrides))


def candidate_file(fidelity: str, candidate: Candidate, rpm) -> str:
    """The case file of ``candidate`` at ``rpm``, relative to ``{results}/forensics``."""
    return run_file(fidelity, candidate.design, rpm, candidate.id)


def _block_cells(plan: RunPlan, block: str, speeds) -> list:
    """The published cells that the block's as-run cases determine at ``speeds``: cells whose
    run is the block, and peak increases whose baseline run is the block."""
    cells = []
    for cell in load_published():
        table = plan.tables.get(cell.table)
        if table is None or cell.rpm not in speeds or cell.value is None:
            continue
        run = table.run_for(cell.design, cell.point)
        base = table.run_for(table.increase_over, cell.point) if cell.statistic == "peak_increase" else None
        if block in (run, base):
            cells.append(cell)
    return cells


def _baselines(config: dict, plan: RunPlan, space: SearchSpace) -> dict[str, dict]:
    """Case files (relative paths of the workflow's plan) and configurations of the other runs
    that the block's cells need (the baselines of peak increases)."""
    needed: dict[str, dict] = {}
    for cell in _block_cells(plan, space.block, space.speeds):
        table = plan.tables[cell.table]
        for run in (table.run_for(cell.design, cell.point),
                    table.run_for(table.increase_over, cell.point) if cell.statistic == "peak_increase" else None):
            if run is None or run == space.block:
                continue
            resolution = plan.resolve(run, "as_run", cell.rpm)
            if resolution.status != "planned":
                raise ConfigError(f"{space.source}: the cells of block {space.block!r} at {cell.rpm} rev/min need "
                                  f"run {run!r}, which is {resolution.status} ({resolution.reason})")
            case = plan.variants.get(resolution.path)
            if case is None:
                case = apply_overrides(case_config(config, resolution.design, cell.rpm, plan.fidelity),
                                       list(resolution.overrides))
            needed[resolution.path] = case
    return needed


def forensic_cases(config: dict, spaces: list[SearchSpace], plan: RunPlan | None = None) -> dict[str, dict]:
    """Every case of the search: ``{path relative to {results}/forensics: case configuration}``,
    candidates (identical ones of two spaces once) and baselines, in job order."""
    plan = plan or build_plan(config)
    cases: dict[str, dict] = {}
    for space in spaces:
        for candidate in space.candidates:
            for rpm in space.speeds:
                path = candidate_file(plan.fidelity, candidate, rpm)
                if path not in cases:
                    cases[path] = candidate_case(config, plan.fidelity, candidate, rpm)
        for path, case in _baselines(config, plan, space).items():
            cases.setdefault(path, case)
    return cases


def case_jobs(spaces: list[SearchSpace], fidelity: str = "thesis", extra: list[str] = ()) -> list[tuple[str, ...]]:
    """The case files of the search in jobs: every trajectory (a candidate's window-only
    variants at one speed) whole and adjacent in one job, a job filled up to its space's
    ``cases_per_job``; ``extra`` files (the baselines) form the last job. Needs no case
    configuration (cheap enough for the workflow to call when it is parsed)."""
    jobs: list[tuple[str, ...]] = []
    seen: set[str] = set()
    for space in spaces:
        groups: dict[tuple, list[str]] = {}
        for candidate in space.candidates:
            for rpm in space.speeds:
                path = candidate_file(fidelity, candidate, rpm)
                if path not in seen:
                    seen.add(path)
                    groups.setdefault((candidate.trajectory, rpm), []).append(path)
        current: list[str] = []
        for paths in groups.values():
            if current and len(current) + len(paths) > space.cases_per_job:
                jobs.append(tuple(current))
                current = []
            current.extend(paths)
        if current:
            jobs.append(tuple(current))
    rest = [p for p in extra if p not in seen]
    if rest:
        jobs.append(tuple(rest))
    return jobs


def cases_of_files(config: dict, spaces: list[SearchSpace], paths: list[str]) -> list[dict]:
    """The validated case configurations of the case files ``paths`` (relative to
    ``{results}/forensics``); ConfigError naming the file for an unknown file or a window that
    cannot fill."""
    plan = build_plan(config)
    index = {candidate_file(plan.fidelity, c, rpm): (c, rpm) for s in spaces for c in s.candidates for rpm in s.speeds}
    baselines = {}
    if any(p not in index for p in paths):
        for space in spaces:
            baselines.update(_baselines(config, plan, space))
    unknown = [p for p in paths if p not in index and p not in baselines]
    if unknown:
        raise ConfigError(f"not case files of the forensic search: {', '.join(unknown)}")
    cases = []
    for path in paths:
        case = candidate_case(config, plan.fidelity, *index[path]) if path in index else baselines[path]
        try:
            window_steps(case)
        except ValueError as error:
            raise ConfigError(f"forensic case {path}: {error}") from None
        cases.append(case)
    return cases


def run_forensic_cases(config: dict, spaces: list[SearchSpace], results_dir: Path | str, paths: list[str],
                       store=None) -> list[Path]:
    """Validate the cases ``paths`` (:func:`cases_of_files`), then simulate them through
    :func:`thesis_repro.execution.run_cases` with run records."""
    cases = cases_of_files(config, spaces, paths)
    root = forensics_directory(results_dir)
    return run_cases(cases, [root / p for p in paths], store=store, records=True)


def baseline_files(config: dict, spaces: list[SearchSpace]) -> list[str]:
    """The baseline case files of the search (relative to ``{results}/forensics``)."""
    plan = build_plan(config)
    files: dict[str, None] = {}
    for space in spaces:
        files.update(dict.fromkeys(_baselines(config, plan, space)))
    return list(files)


# --------------------------------------------------------------------------------------------
# Ranking
# --------------------------------------------------------------------------------------------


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


def output_files(spaces: list[SearchSpace]) -> list[str]:
    """The ranking outputs relative to ``{results}/forensics``: ``summary.json`` and, per block,
    ``{block}.csv`` and ``{block}.best.csv``."""
    return ["summary.json", *(f"{s.block}{suffix}" for s in spaces for suffix in (".csv", ".best.csv"))]


def write_forensics(config: dict, spaces: list[SearchSpace], results_dir: Path | str,
                    tolerance: float = DEFAULT_TOLERANCE) -> Path:
    """Tabulate every simulated case of the search and rank each space's candidates by their
    distance to the block's published cells (see the module docstring). Cases without a run
    record are counted as not run. Returns the path of ``summary.json``."""
    started = time.perf_counter()
    plan = build_plan(config)
    root = forensics_directory(results_dir)
    cases = forensic_cases(config, spaces, plan)
    hashes = {path: config_hash(case) for path, case in cases.items()}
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
        cells = _block_cells(plan, space.block, space.speeds)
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
        write_text_atomic(_csv(RANKING_FIELDS, rows), root / f"{space.block}.csv")
        best = rows[0]
        best_cells = [_best_cell(d) for d in best.get("_compared", [])]
        write_text_atomic(_csv(BEST_FIELDS, best_cells), root / f"{space.block}.best.csv")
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
    path = write_text_atomic(json.dumps(summary, indent=1, default=_json_default) + "\n", root / "summary.json")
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
    root = forensics_directory(results_dir)
    path = root / "summary.json"
    if not path.is_file():
        return None
    summary = json.loads(path.read_text())
    for block, entry in summary["blocks"].items():
        for key, name in (("ranking", f"{block}.csv"), ("best_cells", f"{block}.best.csv")):
            file = root / name
            entry[key] = list(csv.DictReader(file.open())) if file.is_file() else []
    return summary

