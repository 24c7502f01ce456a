"""Computations behind the report's findings section (:mod:`thesis_repro.report.findings`):
each returns numbers from our own results; the report only renders them.

Relative changes are dimensionless (|a/b − 1|); speeds in rev/min; statistics in inch.
"""

from __future__ import annotations

import statistics as stats_lib
from dataclasses import dataclass

from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS
from thesis_repro.reproduction.results import Case, ResultSet


@dataclass(frozen=True)
class Change:
    """The largest relative change between two sets of cases over their common speeds.

    ``largest`` is max |a/b − 1| over the speeds and the four statistics, ``at`` its
    (rpm, statistic); ``speeds`` the speeds compared (empty: nothing to compare).
    """

    largest: float | None
    at: tuple[float, str] | None
    speeds: tuple[float, ...]


def largest_change(cases: list[Case], references: list[Case]) -> Change:
    """max |statistic(case) / statistic(reference) − 1| over speed-matched ``ok`` pairs."""
    pairs = [(a, b) for a, b in zip(cases, references, strict=False) if a.ok and b.ok]
    if not pairs:
        return Change(None, None, ())
    changes = [(abs(a.statistics[k] / b.statistics[k] - 1), (a.rpm, k)) for a, b in pairs for k in STATISTIC_FIELDS]
    value, at = max(changes)
    return Change(value, at, tuple(a.rpm for a, _ in pairs))


def window_artefacts(results: ResultSet, dampers: tuple[str, ...] = ("ideal_1", "ideal_10", "ideal_100"),
                     baseline: str = "free_end") -> dict[str, Change]:
    """Thesis fidelity: how much each damper changes the free end with the same window (the
    plain runs, the listing's T_skip), and how much the window itself changes the free end
    (the plain run against the free end's as-run window). Keys: the damper designs and
    ``"window"``."""
    speeds = [float(r) for r in results.config.speeds_rpm]
    free = [results.plain(results.plan.fidelity, baseline, rpm) for rpm in speeds]
    found = {d: largest_change([results.plain(results.plan.fidelity, d, rpm) for rpm in speeds], free)
             for d in dampers}
    found["window"] = largest_change(free, [results.published_run(baseline, rpm) for rpm in speeds])
    return found


def spread(results: ResultSet, designs: tuple[str, ...], fidelity: str) -> Change:
    """max |a/b − 1| between any design of ``designs`` and the first, plain runs of ``fidelity``."""
    speeds = [float(r) for r in results.config.speeds_rpm]
    first = [results.plain(fidelity, designs[0], rpm) for rpm in speeds]
    changes = [largest_change([results.plain(fidelity, d, rpm) for rpm in speeds], first) for d in designs[1:]]
    changes = [c for c in changes if c.largest is not None]
    if not changes:
        return Change(None, None, ())
    return max(changes, key=lambda c: c.largest)


def kernel_speed(records, fidelity: str) -> tuple[float, int] | None:
    """(median µs per RK4 step, number of runs) of the ``ok`` runs of ``fidelity`` among the run
    ``records`` (:mod:`thesis_repro.storage.run_records`: each with its ``status``, ``fidelity``
    and ``us_per_step``); None without one."""
    values = [r["us_per_step"] for r in records
              if r["fidelity"] == fidelity and r["status"] == "ok" and r.get("us_per_step")]
    return (float(stats_lib.median(values)), len(values)) if values else None
