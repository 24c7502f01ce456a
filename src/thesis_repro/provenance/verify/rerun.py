"""The re-run check of ``thesis-repro verify``: a sample of the cases simulated again from their
recorded configurations in this environment, compared with their records (the thesis fidelity
bit for bit, the corrected one within :data:`CORRECTED_RTOL`)."""

from __future__ import annotations

import json
from collections import defaultdict

import numpy as np
import xarray as xr

from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance.verify.source import Case, Check
from thesis_repro.solver.simulate import simulate_many
from thesis_repro.storage.netcdf import result_dataset
from thesis_repro.storage.provenance import package_versions
from thesis_repro.storage.tracking import data_sha256

#: Largest difference of a re-run corrected case from its file, relative to each data
#: variable's largest magnitude: float64 rounding under another compiler, not physics.
CORRECTED_RTOL = 1e-9
#: The packages whose versions decide the bits of a re-run.
NUMERIC_PACKAGES = ("numpy", "numba", "llvmlite", "python")


def sample(cases: list[Case], size: int | None) -> list[Case]:
    """The cases to re-run: every one for ``size`` None; else one per (design type, fidelity),
    the fewest RK4 steps of each first (a diverged case, whose re-run checks only its divergence
    step, after the cases that ran to the end), round robin over the groups up to ``size`` (at least one
    per group)."""
    runnable = [c for c in cases if c.record.get("status") in ("ok", "diverged") and c.row.get("config_json")]
    if size is None:
        return runnable
    groups = defaultdict(list)
    for case in sorted(runnable, key=lambda c: (c.record.get("status") != "ok",  # a diverged case only if no other
                                                c.record.get("n_steps") or c.row.get("n_steps") or 0, c.relative)):
        groups[(case.case.absorber["type"], case.case.fidelity)].append(case)
    chosen, rank = [], 0
    while len(chosen) < max(size, len(groups)) and any(rank < len(g) for g in groups.values()):
        chosen += [g[rank] for _, g in sorted(groups.items()) if rank < len(g)]
        rank += 1
    return chosen[:max(size, len(groups))]


def _versions_note(case: Case) -> str:
    recorded = json.loads(case.row.get("package_versions") or "{}")
    here = package_versions()
    changed = [f"{name} {recorded.get(name)} -> {here.get(name)}" for name in NUMERIC_PACKAGES
               if recorded.get(name) != here.get(name)]
    return ("; expected with other versions than the run's: " + ", ".join(changed)) if changed else \
        "; same numpy/numba/llvmlite/python versions as the run: not expected"


def _close(case: Case, dataset: xr.Dataset) -> float:
    """The largest difference of ``dataset`` from the stored case file, relative to each data
    variable's largest magnitude."""
    worst = 0.0
    with xr.open_dataset(case.path, mask_and_scale=False, decode_times=False, decode_timedelta=False) as stored:
        for name in dataset.data_vars:
            new, old = np.asarray(dataset[name].values, float), np.asarray(stored[name].values, float)
            if new.shape != old.shape:
                return float("inf")
            scale = float(np.max(np.abs(old))) or 1.0
            worst = max(worst, float(np.max(np.abs(new - old))) / scale)
    return worst


def rerun(cases: list[Case]) -> list[Check]:
    """Simulate ``cases`` again from their recorded configurations and compare."""
    configurations = []
    for case in cases:
        configuration = case.case
        if configuration.config_hash != case.row.get("config_hash"):
            raise ProvenanceError(f"{case.relative}: its run record's configuration does not have its config hash")
        configurations.append(configuration)
    checks = []
    for case, configuration, result in zip(cases, configurations, simulate_many(configurations), strict=True):
        if case.record.get("status") == "diverged":
            same = result.status == "diverged" and result.n_steps == case.record.get("step")
            checks.append(Check(case.relative, same, f"re-run diverged at step {result.n_steps} "
                                                     f"(recorded {case.record.get('step')})"))
            continue
        dataset = result_dataset(result, configuration)
        data = data_sha256(dataset)
        if data == case.row.get("data_sha256"):
            checks.append(Check(case.relative, True, "re-run bit for bit (data hash)"))
        elif configuration.fidelity == "corrected" and (worst := _close(case, dataset)) <= CORRECTED_RTOL:
            checks.append(Check(case.relative, True, f"re-run within {CORRECTED_RTOL:g} (largest relative difference "
                                                     f"{worst:.1e}){_versions_note(case)}"))
        else:
            checks.append(Check(case.relative, False, f"re-run data hash {data[:12]}… is not the record's "
                                                      f"{case.row.get('data_sha256', '')[:12]}…{_versions_note(case)}"))
    return checks
