"""The RK4 check of the robustness study: a declared share of its samples integrated in time.

:func:`checked_cases` draws, with the study's seed, ``ceil(rk4_check.fraction × samples)``
samples (at least one) and ``rk4_check.cases_per_sample`` distinct design × speed cases of
each; :func:`rk4_dataset` integrates them together on the batched engine
(:func:`thesis_repro.solver.simulate.simulate_many`: 150 revolutions from rest, the corrected
window) and reduces each to the band statistics with the function the steady state uses
(:func:`thesis_repro.spectral.band_statistics`). The comparison with the steady state, and the
refusal, are :func:`thesis_repro.studies.robustness.outcomes.agreement`.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from thesis_repro.config.case import case_config
from thesis_repro.config.robustness import RobustnessStudy
from thesis_repro.solver.simulate import simulate_many
from thesis_repro.spectral import THESIS_POINTS, band_statistics
from thesis_repro.studies.robustness.evaluation import STATISTICS, perturbed_config, perturbed_model

#: Offset of the check's random stream from the study's seed (the sampler uses the seed itself).
_STREAM = 1


def checked_cases(study: RobustnessStudy) -> list[tuple[int, str, float]]:
    """``(sample row, design, rpm)`` of every case the RK4 check integrates, in row order."""
    rng = np.random.default_rng([study.seed, _STREAM])
    count = max(1, math.ceil(study.rk4_fraction * study.n_samples))
    rows = sorted(int(r) for r in rng.choice(study.n_samples, size=min(count, study.n_samples), replace=False))
    pairs = [(d, r) for d in study.designs for r in study.speeds_rpm]
    per_sample = min(study.rk4_cases_per_sample, len(pairs))
    return [(row, *pairs[int(k)]) for row in rows for k in sorted(rng.choice(len(pairs), per_sample, replace=False))]


def rk4_dataset(config: dict, study: RobustnessStudy, factors: np.ndarray,
                cases: list[tuple[int, str, float]]) -> xr.Dataset:
    """RK4 band statistics [in] (case, point, statistic) of ``cases`` (:func:`checked_cases`),
    ``factors`` the study's factor rows; with the run ``status`` of each (``ok``, ``diverged``,
    ``window_incomplete``: NaN statistics)."""
    runs = []
    for row, design, rpm in cases:
        machine = perturbed_config(perturbed_model(config, study, factors[row]), study, factors[row], design)
        runs.append(case_config(machine, design, float(rpm), study.fidelity))
    results = simulate_many(runs)
    statistics = np.full((len(cases), len(THESIS_POINTS), len(STATISTICS)), np.nan)
    for i, result in enumerate(results):
        if result.status == "ok":
            for j, point in enumerate(THESIS_POINTS):
                found = band_statistics(result.displacement[:, point - 1].astype(np.float64))
                statistics[i, j] = [getattr(found, s) for s in STATISTICS]
    return xr.Dataset(
        {"rk4": (("case", "point", "statistic"), statistics, {"units": "in", "long_name": "band statistic of RK4"}),
         "row": (("case",), np.array([c[0] for c in cases], dtype=np.int64)),
         "design": (("case",), np.array([c[1] for c in cases], dtype=object)),
         "rpm": (("case",), np.array([c[2] for c in cases], dtype=np.float64), {"units": "rev/min"}),
         "status": (("case",), np.array([r.status for r in results], dtype=object))},
        coords={"point": list(THESIS_POINTS), "statistic": list(STATISTICS)},
        attrs={"fidelity": study.fidelity, "comment": "RK4: 150 revolutions from rest, the corrected window"})
