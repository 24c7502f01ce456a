"""The RK4 check of the robustness study: a declared share of its samples integrated in time.

:func:`checked_cases` draws, with the study's seed, ``ceil(rk4_check.fraction × samples)``
samples (at least one) and ``rk4_check.cases_per_sample`` distinct design × speed cases of
each; :func:`rk4_dataset` integrates them together on the batched engine
(:func:`thesis_repro.solver.simulate.simulate_many`, the corrected window after
``rk4_check.revolutions`` from rest, 300 by default) and reduces each to the band statistics with
the function the steady state uses (:func:`thesis_repro.spectral.band_statistics`), beside the
steady state of the same case (:func:`thesis_repro.frequency.steady_state.steady_state`).

Why longer runs than the fidelity's 150 revolutions: the transient from rest decays with the
shaft's light damping, and after 150 revolutions it is still above the agreement tolerance at some
cases (measured: the nominal free end at 6000 rev/min, 1.1e-3; a sample's roller_1 at 2500
rev/min, 1.01e-3; docs/robustness.md). The steady state is computed for the RK4 case's own
window. The comparison and the refusal are
:func:`thesis_repro.studies.robustness.outcomes.agreement`.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.config.robustness import RobustnessStudy
from thesis_repro.frequency.steady_state import steady_state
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


def rk4_dataset(config: Config, study: RobustnessStudy, factors: np.ndarray,
                cases: list[tuple[int, str, float]]) -> xr.Dataset:
    """RK4 band statistics [in] (case, point, statistic) of ``cases`` (:func:`checked_cases`),
    ``factors`` the study's factor rows; with the run ``status`` of each (``ok``, ``diverged``,
    ``window_incomplete``: NaN statistics)."""
    runs = []
    for row, design, rpm in cases:
        machine = perturbed_config(perturbed_model(config, study, factors[row]), study, factors[row], design)
        runs.append(apply_overrides(case_config(machine, design, float(rpm), study.fidelity),
                                    [f"revolutions={study.rk4_revolutions}"]))
    results = simulate_many(runs)
    statistics = np.full((len(cases), len(THESIS_POINTS), len(STATISTICS)), np.nan)
    steady = np.full_like(statistics, np.nan)
    for i, (case, result) in enumerate(zip(runs, results, strict=True)):
        exact = steady_state(case, points=THESIS_POINTS).statistics()
        steady[i] = [[exact[f"{s}_{point}"] for s in STATISTICS] for point in THESIS_POINTS]
        if result.status == "ok":
            for j, point in enumerate(THESIS_POINTS):
                found = band_statistics(result.displacement[:, point - 1].astype(np.float64))
                statistics[i, j] = [getattr(found, s) for s in STATISTICS]
    return xr.Dataset(
        {"rk4": (("case", "point", "statistic"), statistics, {"units": "in", "long_name": "band statistic of RK4"}),
         "steady": (("case", "point", "statistic"), steady,
                    {"units": "in", "long_name": "band statistic of the steady state, same case and window"}),
         "row": (("case",), np.array([c[0] for c in cases], dtype=np.int64)),
         "design": (("case",), np.array([c[1] for c in cases], dtype=object)),
         "rpm": (("case",), np.array([c[2] for c in cases], dtype=np.float64), {"units": "rev/min"}),
         "status": (("case",), np.array([r.status for r in results], dtype=object))},
        coords={"point": list(THESIS_POINTS), "statistic": list(STATISTICS)},
        attrs={"fidelity": study.fidelity, "revolutions": study.rk4_revolutions,
               "comment": "RK4 from rest, the corrected window (the last 4096 samples) of these revolutions"})
