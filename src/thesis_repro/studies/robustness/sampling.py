"""The seeded sample of the uncertain factors (Saltelli's scheme on a scrambled Sobol' sequence).

:func:`unit_sample` is SALib's Sobol' sampler on the unit hypercube, without second-order
terms: N (D + 2) rows, in groups of D + 2 per base sample (A, the D mixed rows AB_i, B), the
layout :func:`SALib.analyze.sobol.analyze` expects. :func:`factors` maps a unit sample to the
factors through each parameter's distribution (Sobol' indices do not depend on that monotone
map); :func:`nominal_unit` is the point where every factor is 1.
"""

from __future__ import annotations

import numpy as np
from SALib.sample import sobol as sobol_sampler

from thesis_repro.config.robustness import RobustnessStudy


def problem(study: RobustnessStudy) -> dict:
    """The SALib problem: the study's parameters on the unit interval."""
    return {"num_vars": len(study.parameters), "names": [p.name for p in study.parameters],
            "bounds": [[0.0, 1.0]] * len(study.parameters)}


def unit_sample(study: RobustnessStudy) -> np.ndarray:
    """(N (D + 2), D) points of [0, 1]^D, the same for the same seed and N."""
    return sobol_sampler.sample(problem(study), study.base_samples, calc_second_order=False, scramble=True,
                                seed=study.seed)


def factors(study: RobustnessStudy, units: np.ndarray) -> np.ndarray:
    """The factors (dimensionless) of unit points ``units`` (n, D), column by column."""
    units = np.atleast_2d(units)
    return np.column_stack([[p.factor(u) for u in units[:, j]] for j, p in enumerate(study.parameters)])




def chunk_rows(n_rows: int, jobs: int, job: int) -> range:
    """The rows of ``n_rows`` that evaluation job ``job`` (0 … ``jobs`` − 1) evaluates."""
    if not 0 <= job < jobs:
        raise ValueError(f"job: {job} is not in 0 … {jobs - 1}")
    bounds = np.linspace(0, n_rows, jobs + 1).round().astype(int)
    return range(int(bounds[job]), int(bounds[job + 1]))
