"""Which cases each simulation job of the workflow runs: batches of one fidelity and speed.

Every case the workflow simulates is listed once, by its case file relative to the results
directory (:func:`workflow_cases`): the plain runs (``runs/{fidelity}/{design}/{rpm}.nc``), the
variant runs of the published tables (``runs/{fidelity}/{design}/{variant}/{rpm}.nc``,
:mod:`thesis_repro.reproduction.run_plan`) and the cases of the quirk ablation
(``ablation/{switch}/runs/…``, :mod:`thesis_repro.studies.ablation`).

:func:`case_batches` groups them by (fidelity, speed) — every design, variant and ablation case
at one speed in one job, which the lane-batched solver integrates together
(:func:`thesis_repro.execution.solve_cases`) — and splits a group only when it holds more than
``max_cases_per_job`` cases (into about equal parts, never splitting the output windows of one
trajectory, so that no trajectory is integrated twice). A job then carries enough work for its start-up
(a few seconds locally, more under Slurm: docs/cluster.md) to be a small fraction, and the
number of jobs follows from the batch size. Outputs stay one NetCDF file and run record per case.

A batch is identified by its rule name; the job rebuilds the batches from the same
configuration and runs the one named (:func:`batch_named`), so no case list travels through the
rule's parameters. The rule's ``params`` carry only the :attr:`CaseBatch.fingerprint` of the
whole (fidelity, speed) group: a changed case configuration re-runs its group, while a changed
batch size (another profile) re-runs nothing.
"""

from __future__ import annotations

import hashlib
import math
import re
from typing import NamedTuple

from thesis_repro.config.case import config_hash
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases
from thesis_repro.reproduction.run_plan.plan import RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.solver.inputs import trajectory_key, window_steps
from thesis_repro.storage.layout import rpm_label, run_file
from thesis_repro.studies.ablation import ablated_switches, ablation_directory, ablation_plan
from thesis_repro.studies.settings import ReportSettings

#: Cases per job when the configuration does not say (``max_cases_per_job``; the profiles set it).
DEFAULT_MAX_CASES_PER_JOB = 64


class WorkflowCases(NamedTuple):
    """Every case of a workflow configuration.

    ``run_plan`` is the resolved plan of the published tables' runs, ``ablation_plans`` the
    plan of each ablated switch, ``cases`` maps each case file (relative to the results
    directory) to its effective case configuration, in plan order.
    """

    run_plan: RunPlan
    ablation_plans: dict[str, RunPlan]
    cases: dict[str, dict]

    def ablation_files(self, switch: str) -> list[str]:
        """The case files of ``switch``'s ablation (relative to the results directory)."""
        prefix = f"{ablation_directory('', switch).as_posix()}/"
        return [file for file in self.cases if file.startswith(prefix)]


class CaseBatch(NamedTuple):
    """The cases of one simulation job: ``name`` (the rule's name), the ``fidelity`` and speed
    ``rpm`` [rev/min] they share, their case ``files`` (relative to the results directory), an
    upper bound of their RK4 ``steps`` (for the job's runtime) and the ``fingerprint`` (SHA-256
    of every case file and configuration hash of the whole fidelity-and-speed group)."""

    name: str
    fidelity: str
    rpm: float
    files: tuple[str, ...]
    steps: int
    fingerprint: str


def workflow_cases(config: dict, settings: ReportSettings) -> WorkflowCases:
    """Every case the workflow simulates for ``config`` (:func:`thesis_repro.config.loader.load_workflow_config`)
    and the report ``settings`` (:func:`thesis_repro.studies.settings.load_report_settings`), each
    validated (output window, analysis settings) before anything runs."""
    cases: dict[str, dict] = {}
    for fidelity in config["fidelities"]:
        for design in config["designs"]:
            for case in prepare_cases(config, design, fidelity, config["speeds_rpm"]):
                cases[run_file(fidelity, design, case["rpm"])] = case
    run_plan = build_plan(config)
    cases.update(run_plan.variants)
    ablation_plans = {}
    for switch in ablated_switches(config, settings):
        _, plan, _ = ablation_plan(config, settings, switch)
        ablation_plans[switch] = plan
        root = ablation_directory("", switch)
        cases.update({(root / file).as_posix(): case for file, case in plan.variants.items()})
    return WorkflowCases(run_plan, ablation_plans, cases)


def max_cases_per_job(config: dict) -> int:
    """The configuration's ``max_cases_per_job`` (default :data:`DEFAULT_MAX_CASES_PER_JOB`)."""
    return int(config.get("max_cases_per_job", DEFAULT_MAX_CASES_PER_JOB))


def case_steps(case: dict) -> int:
    """An upper bound of the RK4 steps of ``case`` (the last step its output window may need)."""
    return window_steps(case)[1]


def case_batches(cases: dict[str, dict], max_cases: int) -> list[CaseBatch]:
    """The simulation jobs of ``cases`` (case file → configuration): one per fidelity and speed,
    split into about equal parts of about ``max_cases`` cases at most, each trajectory whole
    (:func:`_split`: a part may exceed ``max_cases`` by less than one trajectory's windows)."""
    if max_cases < 1:
        raise ConfigError(f"max_cases_per_job: must be an integer >= 1, not {max_cases!r}")
    groups: dict[tuple[str, float], list[str]] = {}
    for file, case in cases.items():
        groups.setdefault((case["fidelity"], float(case["rpm"])), []).append(file)
    batches = []
    for (fidelity, rpm), files in sorted(groups.items()):
        files = sorted(files)
        fingerprint = hashlib.sha256("\n".join(f"{f} {config_hash(cases[f])}" for f in files).encode()).hexdigest()
        for part, chunk in enumerate(_split(files, cases, math.ceil(len(files) / max_cases))):
            name = f"simulate_{_identifier(fidelity)}_{_identifier(rpm_label(rpm))}_{part}"
            batches.append(CaseBatch(name, fidelity, rpm, chunk, sum(case_steps(cases[f]) for f in chunk),
                                     fingerprint))
    return batches


def _split(files: list[str], cases: dict[str, dict], parts: int) -> list[tuple[str, ...]]:
    """``files`` in ``parts`` chunks of about equal size, in order, with every trajectory (the
    cases that differ only in their output window: :func:`~thesis_repro.solver.inputs.trajectory_key`)
    whole in one chunk, so that no trajectory is integrated by two jobs. A trajectory goes to
    the chunk where its first file would fall in an even split."""
    trajectories: dict[str, list[str]] = {}
    for file in files:
        trajectories.setdefault(trajectory_key(cases[file]), []).append(file)
    chunks: list[list[str]] = [[] for _ in range(parts)]
    placed = 0
    for members in trajectories.values():
        chunks[placed * parts // len(files)].extend(members)
        placed += len(members)
    return [tuple(chunk) for chunk in chunks if chunk]


def batch_named(batches: list[CaseBatch], name: str) -> CaseBatch:
    """The batch called ``name`` (a simulation rule's name); ConfigError naming the known ones."""
    for batch in batches:
        if batch.name == name:
            return batch
    raise ConfigError(f"no simulation job {name!r} in this configuration (the workflow was changed since the "
                      f"job was scheduled?); jobs: {', '.join(b.name for b in batches[:5])}"
                      f"{', …' if len(batches) > 5 else ''}")


def _identifier(text: str) -> str:
    """``text`` as part of a rule name (letters, digits and underscores)."""
    return re.sub(r"\W", "_", text)


#: Budget per RK4 step for a job's runtime: 3 x the 0.67 µs measured for float64 on an idle
#: project machine (benchmarks/kernel.py; float32: 0.54 µs), for a loaded or slower node.
RUNTIME_US_PER_STEP = 2.0
#: Budget for a job's start-up (Snakemake inside the allocation, imports, numba cache: 7-11 s
#: measured under Slurm here, 3-4 s locally) and its file writing.
RUNTIME_START_UP_S = 60.0


def runtime_minutes(steps: int) -> int:
    """The runtime [min] to request for a job of ``steps`` RK4 case-steps (Slurm's ``-t``): at
    :data:`RUNTIME_US_PER_STEP` plus :data:`RUNTIME_START_UP_S`, rounded up, at least 5."""
    return max(5, math.ceil((RUNTIME_START_UP_S + steps * RUNTIME_US_PER_STEP * 1e-6) / 60))


def batch_runtime_minutes(batch: CaseBatch) -> int:
    """The runtime [min] to request for ``batch``: :func:`runtime_minutes` of its step bound."""
    return runtime_minutes(batch.steps)
