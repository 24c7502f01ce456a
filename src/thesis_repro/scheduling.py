"""Which cases each simulation job of the workflow runs: full lane batches of one kernel family.

Every case the workflow simulates is listed once, by its case file relative to the results
directory (:func:`workflow_cases`): the plain runs (``runs/{fidelity}/{design}/{rpm}.nc``), the
variant runs of the published tables (``runs/{fidelity}/{design}/{variant}/{rpm}.nc``,
:mod:`thesis_repro.reproduction.run_plan`) and the cases of the quirk ablation
(``ablation/{switch}/runs/…``, :mod:`thesis_repro.studies.ablation`).

:func:`case_batches` plans them once, in the workflow's head: the lane batches of
:func:`thesis_repro.solver.batch.plan` over ALL cases — lanes of one kernel family (working
dtype, moment truncation, chain length: one compiled specialisation) packed across speeds,
designs, variants and ablation cases, each time base cut into the fewest batches of about
equal size, so that no lane runs alone or in a near-empty batch — and then the jobs: the
batches of each family shared among about ``2 × cores`` jobs in all (in proportion to the
family's expected RK4 steps, each job at most about ``max_cases_per_job`` cases: the
profiles set it), longest batch first to the least loaded job. A job then carries enough
work for its start-up (a few seconds locally, more under Slurm: docs/cluster.md) to be a
small fraction, and no trajectory is integrated twice (a lane is one trajectory, its
windows whole).

The plan travels to the job in its rule's ``params`` (:class:`JobPlan`: the case
configurations and the kernel batches), so a job never re-plans the workflow; Snakemake
leaves such an object out of its parameter comparison. The rule's ``params`` also carry the
:attr:`CaseBatch.fingerprint` of the job's whole family: a changed case configuration re-runs
the family's jobs, while another batch size or core count (another profile) re-runs nothing.
Outputs stay one NetCDF file and run record per case.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from typing import NamedTuple

from thesis_repro.config.case import Case
from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases
from thesis_repro.reproduction.run_plan.plan import RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.solver.batch import plan
from thesis_repro.solver.inputs import run_end_time, window_steps
from thesis_repro.solver.kernel import Spec, spec_hash
from thesis_repro.storage.layout import Layout, run_file
from thesis_repro.studies.ablation import ablated_switches, ablation_plan
from thesis_repro.studies.settings import ReportSettings

#: The layout relative to the results directory: how a case file is named.
RELATIVE = Layout(".")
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
    cases: dict[str, Case]

    def ablation_files(self, switch: str) -> list[str]:
        """The case files of ``switch``'s ablation (relative to the results directory)."""
        prefix = f"{RELATIVE.ablation(switch).results_dir.as_posix()}/"
        return [file for file in self.cases if file.startswith(prefix)]


class KernelBatch(NamedTuple):
    """One lane batch of a simulation job: the kernel ``spec`` it runs in
    (:func:`thesis_repro.solver.batch.family_spec` of its family) and its case ``files``."""

    spec: Spec
    files: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class JobPlan:
    """What a simulation job runs, planned by the workflow's head (:func:`case_batches`):
    its kernel ``batches`` and the effective case configuration of each case file. A plain
    class, not a tuple: Snakemake compares a rule's parameters of builtin types only, so this
    plan travels with the job without re-running it when it is packed differently."""

    batches: tuple[KernelBatch, ...]
    cases: dict


class CaseBatch(NamedTuple):
    """The cases of one simulation job: ``name`` (the rule's name), the ``fidelity`` of its
    cases (``"mixed"`` if several), their case ``files`` (relative to the results directory, in
    batch order), an upper bound of their RK4 ``steps`` (for the job's runtime), the
    ``fingerprint`` (SHA-256 of every case file and configuration hash of the job's whole
    kernel family), its :class:`JobPlan` and its ``work``: the expected steps of its kernel
    batches (each as long as its longest lane), what the jobs are balanced and ordered by."""

    name: str
    fidelity: str
    files: tuple[str, ...]
    steps: int
    fingerprint: str
    plan: JobPlan
    work: int


def workflow_cases(config: Config, settings: ReportSettings) -> WorkflowCases:
    """Every case the workflow simulates for ``config`` (:func:`thesis_repro.config.loader.load_workflow_config`)
    and the report ``settings`` (:func:`thesis_repro.studies.settings.load_report_settings`), each
    validated (output window, analysis settings) before anything runs."""
    cases: dict[str, Case] = {}
    for fidelity in config.fidelities:
        for design in config.designs:
            for case in prepare_cases(config, design, fidelity, config.speeds_rpm):
                cases[run_file(fidelity, design, case.rpm)] = case
    run_plan = build_plan(config)
    cases.update(run_plan.variants)
    ablation_plans = {}
    for switch in ablated_switches(config, settings):
        _, plan, _ = ablation_plan(config, settings, switch)
        ablation_plans[switch] = plan
        root = RELATIVE.ablation(switch).results_dir
        cases.update({(root / file).as_posix(): case for file, case in plan.variants.items()})
    return WorkflowCases(run_plan, ablation_plans, cases)


def max_cases_per_job(config: Config) -> int:
    """The configuration's ``max_cases_per_job`` (default :data:`DEFAULT_MAX_CASES_PER_JOB`)."""
    return int(config.max_cases_per_job or DEFAULT_MAX_CASES_PER_JOB)


def case_steps(case: Case) -> int:
    """An upper bound of the RK4 steps of ``case`` (the last step its output window may need)."""
    return window_steps(case)[1]


def parallel_jobs(workflow) -> int:
    """How many jobs a Snakemake ``workflow`` runs at once, for :func:`case_batches`: its cores
    (``-j``) when it runs its jobs itself; 2 on a cluster executor (where a job's own Snakemake
    must name the same jobs, whatever its cores: ``max_cases_per_job`` sets the job count) and
    when the cores are not known."""
    try:
        local = workflow.local_exec and not workflow.remote_exec
        cores = getattr(workflow.global_resources.get("_cores"), "value", None) if local else None
    except AttributeError:  # another Snakemake's workflow object
        cores = None
    return int(min(cores, 64)) if isinstance(cores, int) and cores > 0 else 2


def expected_steps(case: Case) -> int:
    """The RK4 steps ``case`` is expected to run (for balancing, not a bound): to its run end
    T9 (window ``before_end``), or until its window's last sample after ``t_skip``
    (``after_skip``: the listing's time drifts little), whichever is first."""
    _, last = window_steps(case)
    solver = case.solver
    if solver["window"] == "before_end":
        return last
    end = run_end_time(case) / solver["dt"]
    sampled = max(solver["t_skip"], 0.0) / solver["dt"] + solver["n_samples"] * solver["sample_every"]
    return int(min(end, sampled)) + 1


def case_batches(cases: dict[str, Case], max_cases: int, cores: int = 2) -> list[CaseBatch]:
    """The simulation jobs of ``cases`` (case file → configuration) for ``cores`` parallel jobs
    (Snakemake's ``-j``), each at most about ``max_cases`` cases (see the module docstring)."""
    if max_cases < 1:
        raise ConfigError(f"max_cases_per_job: must be an integer >= 1, not {max_cases!r}")
    files = list(cases)
    kernel_batches, _ = plan([cases[f] for f in files])
    families: dict[str, list] = {}
    for item in kernel_batches:
        families.setdefault(spec_hash(item.spec), []).append(item)

    def batch_files(item) -> tuple[str, ...]:
        return tuple(files[m] for lane in item.lanes for m in lane.members)

    def batch_cost(item) -> int:  # every lane of a kernel runs as long as its longest
        return max(expected_steps(cases[files[m]]) for lane in item.lanes for m in lane.members)

    work = {key: sum(map(batch_cost, members)) for key, members in families.items()}
    total = sum(work.values()) or 1
    jobs = []
    for key, members in families.items():
        family_files = sorted(f for item in members for f in batch_files(item))
        listing = "\n".join(f"{f} {cases[f].config_hash}" for f in family_files)
        fingerprint = hashlib.sha256(listing.encode()).hexdigest()
        wanted = max(round(2 * max(cores, 1) * work[key] / total), math.ceil(len(family_files) / max_cases), 1)
        parts: list[list] = [[] for _ in range(min(wanted, len(members)))]
        loads = [0] * len(parts)
        for item in sorted(members, key=batch_cost, reverse=True):  # longest first, to the least loaded job
            part = loads.index(min(loads))
            parts[part].append(item)
            loads[part] += batch_cost(item)
        spec = members[0].spec
        fidelities = sorted({cases[f].fidelity for f in family_files})
        fidelity = fidelities[0] if len(fidelities) == 1 else "mixed"
        kind = f"{'f32' if spec.float32 else 'f64'}{'int' if spec.integer_moments else ''}_{spec.n_points}p"
        for index, part in enumerate(parts):
            part.sort(key=lambda item: float(item.lanes[0].inputs.speed))
            batches = tuple(KernelBatch(item.spec, batch_files(item)) for item in part)
            job_files = tuple(f for item in batches for f in item.files)
            name = f"simulate_{_identifier(fidelity)}_{kind}_{index}"
            jobs.append(CaseBatch(name, fidelity, job_files, sum(case_steps(cases[f]) for f in job_files), fingerprint,
                                  JobPlan(batches, {f: cases[f] for f in job_files}), sum(map(batch_cost, part))))
    names = [job.name for job in jobs]
    if len(set(names)) != len(names):  # two families of one kind (other piston points): number them apart
        jobs = [job._replace(name=f"{job.name}_{k}") for k, job in enumerate(jobs)]
    return jobs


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


#: Budget per RK4 case-step for a job's runtime [µs]: about 3 x the measured job-level cost (0.61 µs
#: thesis, 0.55 µs corrected per case-step in the full reproduction; one case alone in a kernel
#: 0.71 µs float32 and 0.75 µs float64: README, docs/cluster.md), for a loaded or slower node.
RUNTIME_US_PER_STEP = 2.0
#: Budget for a job's start-up (Snakemake inside the allocation, imports, numba cache: 7-11 s
#: measured under Slurm here, 3-4 s locally) and its file writing.
RUNTIME_START_UP_S = 60.0


def runtime_minutes(steps: int) -> int:
    """The runtime [min] to request for a job of ``steps`` RK4 case-steps (Slurm's ``-t``): at
    :data:`RUNTIME_US_PER_STEP` plus :data:`RUNTIME_START_UP_S`, rounded up, at least 5."""
    return max(5, math.ceil((RUNTIME_START_UP_S + steps * RUNTIME_US_PER_STEP * 1e-6) / 60))


def batch_priority(batch: CaseBatch, batches: list[CaseBatch]) -> int:
    """Snakemake's ``priority`` of a simulation job: 1-50 by its :attr:`CaseBatch.work` against
    the longest job's, so that the longest jobs start first (beside the other rules' jobs, of
    priority 0) and the last job to finish is a short one."""
    longest = max(b.work for b in batches) or 1
    return 1 + round(49 * batch.work / longest)


def batch_runtime_minutes(batch: CaseBatch) -> int:
    """The runtime [min] to request for ``batch``: :func:`runtime_minutes` of its step bound."""
    return runtime_minutes(batch.steps)
