"""The forensic search's cases: one ordinary case per candidate and speed, its file, the
baselines a block needs, and the Snakemake jobs (whole trajectories kept together)."""

from __future__ import annotations

from pathlib import Path

from thesis_repro.config.case import Case, apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.execution import run_cases
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.run_plan.plan import RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.solver.inputs import window_steps
from thesis_repro.storage.layout import Layout, run_file
from thesis_repro.studies.forensics.space import Candidate, SearchSpace


def candidate_case(config: Config, fidelity: str, candidate: Candidate, rpm) -> Case:
    """The effective case configuration of ``candidate`` at ``rpm`` (rev/min)."""
    return apply_overrides(case_config(config, candidate.design, rpm, fidelity), list(candidate.overrides))


def candidate_file(fidelity: str, candidate: Candidate, rpm) -> str:
    """The case file of ``candidate`` at ``rpm``, relative to ``{results}/forensics``."""
    return run_file(fidelity, candidate.design, rpm, candidate.id)


def block_cells(plan: RunPlan, block: str, speeds) -> list:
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


def _baselines(config: Config, plan: RunPlan, space: SearchSpace) -> dict[str, Case]:
    """Case files (relative paths of the workflow's plan) and configurations of the other runs
    that the block's cells need (the baselines of peak increases)."""
    needed: dict[str, Case] = {}
    for cell in block_cells(plan, space.block, space.speeds):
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


def forensic_cases(config: Config, spaces: list[SearchSpace], plan: RunPlan | None = None) -> dict[str, Case]:
    """Every case of the search: ``{path relative to {results}/forensics: case configuration}``,
    candidates (identical ones of two spaces once) and baselines, in job order."""
    plan = plan or build_plan(config)
    cases: dict[str, Case] = {}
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


def cases_of_files(config: Config, spaces: list[SearchSpace], paths: list[str]) -> list[dict]:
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


def run_forensic_cases(config: Config, spaces: list[SearchSpace], results_dir: Path | str, paths: list[str],
                       store=None) -> list[Path]:
    """Validate the cases ``paths`` (:func:`cases_of_files`), then simulate them through
    :func:`thesis_repro.execution.run_cases` with run records."""
    cases = cases_of_files(config, spaces, paths)
    layout = Layout(results_dir)
    return run_cases(cases, [layout.forensics(p) for p in paths], store=store, records=True)


def baseline_files(config: Config, spaces: list[SearchSpace]) -> list[str]:
    """The baseline case files of the search (relative to ``{results}/forensics``)."""
    plan = build_plan(config)
    files: dict[str, None] = {}
    for space in spaces:
        files.update(dict.fromkeys(_baselines(config, plan, space)))
    return list(files)
