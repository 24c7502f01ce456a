"""Sobol' indices of a model output and the probability that a conclusion holds, with intervals.

:func:`sobol_indices` is :func:`SALib.analyze.sobol.analyze` (first-order S1 and total ST,
with their bootstrap confidence half-widths) on the outputs of the Saltelli sample of
:mod:`.sampling`, in its row order. :func:`probability` is the share of samples in which a
conclusion holds with a bootstrap interval that resamples whole groups of D + 2 rows (the rows
of one base sample share columns, so they are not independent draws).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from SALib.analyze import sobol as sobol_analysis

#: Bootstrap resamples of the intervals.
RESAMPLES = 1000


@dataclass(frozen=True)
class Indices:
    """Sobol' indices of one output, per parameter in the study's order (dimensionless):
    first-order ``first``, total ``total`` and the half-widths of their intervals; ``note``
    says why they are zero or not computed (a constant output, samples without a value)."""

    first: tuple[float, ...]
    first_interval: tuple[float, ...]
    total: tuple[float, ...]
    total_interval: tuple[float, ...]
    note: str = ""

    def as_dict(self, names) -> dict:
        """``{parameter: {S1, S1_conf, ST, ST_conf}}`` (JSON)."""
        return {name: {"S1": s1, "S1_conf": c1, "ST": st, "ST_conf": ct}
                for name, s1, c1, st, ct in zip(names, self.first, self.first_interval, self.total,
                                                self.total_interval, strict=True)}


def sobol_indices(problem: dict, outputs, confidence: float, seed: int) -> Indices:
    """First-order and total indices of ``outputs`` (one value per row of the Saltelli sample
    of ``problem``), intervals at ``confidence``. A constant output has all indices 0; an output
    with a missing value (NaN) has none (NaN, with the count in ``note``)."""
    outputs = np.asarray(outputs, dtype=np.float64)
    count = problem["num_vars"]
    if outputs.ndim != 1 or outputs.size % (count + 2):
        raise ValueError(f"outputs: need N ({count} + 2) values of the Saltelli sample, got {outputs.shape}")
    missing = int(np.sum(~np.isfinite(outputs)))
    if missing:
        nan = (float("nan"),) * count
        return Indices(nan, nan, nan, nan, f"not computed: {missing} samples without a value")
    if np.ptp(outputs) == 0:
        zero = (0.0,) * count
        return Indices(zero, zero, zero, zero, "constant over the samples")
    found = sobol_analysis.analyze(problem, outputs, calc_second_order=False, num_resamples=RESAMPLES,
                                   conf_level=confidence, seed=seed)
    return Indices(*(tuple(float(v) for v in found[key]) for key in ("S1", "S1_conf", "ST", "ST_conf")))


@dataclass(frozen=True)
class Probability:
    """The share ``value`` of ``samples`` in which a conclusion holds, and the bounds ``low``,
    ``high`` of its interval (dimensionless)."""

    value: float
    low: float
    high: float
    samples: int


def probability(holds, group: int, confidence: float, seed: int) -> Probability:
    """Share of true values of ``holds`` (bool per row, in groups of ``group`` consecutive rows),
    with the percentile bootstrap interval at ``confidence`` over resampled groups."""
    holds = np.asarray(holds, dtype=np.float64)
    if holds.size == 0 or holds.size % group:
        raise ValueError(f"holds: need a multiple of {group} values, got {holds.size}")
    groups = holds.reshape(-1, group).mean(axis=1)
    rng = np.random.default_rng(seed)
    shares = groups[rng.integers(0, groups.size, size=(RESAMPLES, groups.size))].mean(axis=1)
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(shares, [tail, 100 - tail])
    return Probability(float(holds.mean()), float(low), float(high), int(holds.size))
