"""Do Chapter Five's conclusions still hold? Each conclusion as a test on computed statistics.

A conclusion is a quoted sentence of Chapter Five and a function that evaluates it on one
:class:`Source` of results: the thesis fidelity as the tables were run, the thesis fidelity
with one window for every design, or the corrected physics. The verdict (``holds``,
``does not hold``, ``not evaluable``) and its evidence sentence are generated from the
numbers; nothing here is written from memory. Statistics are the thesis's band sum/max
[in]; speeds in rev/min.

Each verdict also carries the ``quantities`` it rests on (named numbers, e.g. the speed of the
free end's peak or the margin of a champion over the runner-up), so that a study can follow
them over many model variants (:mod:`thesis_repro.studies.robustness`). The report renders the
verdicts on the workflow's results (:func:`workflow_sources`, :mod:`thesis_repro.report.corrected`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from thesis_repro.reproduction.results import Case, ResultSet
from thesis_repro.spectral import amplitude_spectrum

HOLDS, FAILS, NOT_EVALUABLE = "holds", "does not hold", "not evaluable"
#: The fidelity of the physics done right.
CORRECTED = "corrected"


@dataclass(frozen=True)
class Source:
    """Where a conclusion's numbers come from: ``case(design, rpm) → Case``, the band
    peaks ``peaks(case, point) → [(Hz, in)]`` and the displacement ``signal(case, point)``
    [in] of an ``ok`` case."""

    label: str
    case: Callable[[str, float], Case]
    peaks: Callable[[Case, int], list]
    signal: Callable[[Case, int], np.ndarray]


@dataclass(frozen=True)
class Verdict:
    """The outcome of one conclusion on one source, with the sentence that says why and the
    quantities it rests on (name → value, in the unit the name says: rpm, in, or 1)."""

    status: str
    evidence: str
    quantities: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Conclusion:
    """A conclusion of Chapter Five: the quoted text and its test."""

    quote: str
    test: Callable


def fraction_in_range(frequency_hz, amplitude, low_hz: float, high_hz: float, band=(150.0, 550.0)) -> float:
    """Share of the band's amplitude sum that lies in [low_hz, high_hz] (dimensionless)."""
    frequency_hz, amplitude = np.asarray(frequency_hz), np.asarray(amplitude)
    in_band = (frequency_hz >= band[0]) & (frequency_hz <= band[1])
    inside = in_band & (frequency_hz >= low_hz) & (frequency_hz <= high_hz)
    total = float(np.sum(amplitude[in_band]))
    return float(np.sum(amplitude[inside]) / total) if total > 0 else float("nan")


def _speeds_text(speeds) -> str:
    return ", ".join(f"{r:g}" for r in speeds) or "none"


def _series(source: Source, design: str, speeds, key: str) -> dict[float, float]:
    return {rpm: case.statistics[key] for rpm in speeds for case in [source.case(design, rpm)] if case.ok}


def _unavailable(source: Source, designs, speeds) -> str:
    missing = {}
    for design in designs:
        for rpm in speeds:
            case = source.case(design, rpm)
            if not case.ok:
                missing.setdefault((design, case.status), []).append(rpm)
    return "; ".join(f"{d} {status} at {_speeds_text(r)}" for (d, status), r in missing.items())


def _common(source: Source, designs, speeds, key: str) -> tuple[dict[str, dict], list[float], list[str]]:
    """The series of the designs that have results, their common speeds, and the designs left out."""
    series = {d: _series(source, d, speeds, key) for d in designs}
    left_out = [d for d, values in series.items() if not values]
    series = {d: values for d, values in series.items() if values}
    common = [rpm for rpm in speeds if series and all(rpm in s for s in series.values())]
    return series, common, left_out


def _left_out(source: Source, designs, speeds) -> str:
    return f" (no results: {_unavailable(source, designs, speeds)})" if designs else ""


def critical_range(source: Source, speeds, low: float = 4000.0, high: float = 5000.0) -> Verdict:
    """The free end's sums of both points peak within [low, high] rev/min."""
    peaks = {}
    for point in (10, 19):
        series = _series(source, "free_end", speeds, f"sum_{point}")
        if len(series) < 3:
            missing = _unavailable(source, ["free_end"], speeds)
            return Verdict(NOT_EVALUABLE, f"free end: results at {len(series)} speeds, 3 needed"
                                          + (f" ({missing})" if missing else ""))
        peaks[point] = max(series, key=series.get)
    inside = all(low <= rpm <= high for rpm in peaks.values())
    return Verdict(HOLDS if inside else FAILS, f"the free end's sum peaks at {peaks[10]:g} rev/min (point 10) and "
                                               f"{peaks[19]:g} rev/min (point 19)",
                   {"peak_rpm_10": float(peaks[10]), "peak_rpm_19": float(peaks[19])})


def energy_share(source: Source, speeds, rpm: float = 4000.0, band=(250.0, 322.0)) -> Verdict:
    """More than half of point 10's band sum lies in ``band`` [Hz] at ``rpm``."""
    case = source.case("free_end", rpm)
    if not case.ok:
        return Verdict(NOT_EVALUABLE, f"free end at {rpm:g} rev/min: {case.status} ({case.reason})")
    frequency, amplitude = amplitude_spectrum(source.signal(case, 10))
    share = fraction_in_range(frequency, amplitude, *band)
    return Verdict(HOLDS if share > 0.5 else FAILS, f"{100 * share:.1f} % of point 10's band sum at {rpm:g} rev/min "
                                                    f"lies in {band[0]:g}–{band[1]:g} Hz", {"share": share})


def peaks_thin_out(source: Source, speeds) -> Verdict:
    """Point 19 of the free end has fewer, larger band peaks at the top speed than at the lowest."""
    cases = {rpm: case for rpm in speeds for case in [source.case("free_end", rpm)] if case.ok}
    if len(cases) < 2:
        return Verdict(NOT_EVALUABLE, f"free end: {len(cases)} speeds with results")
    first, last = min(cases), max(cases)
    found = {r: source.peaks(cases[r], 19) for r in (first, last)}
    counts = {r: len(found[r]) for r in (first, last)}
    largest = {r: max((a for _, a in found[r]), default=0.0) for r in (first, last)}
    holds = counts[last] < counts[first] and largest[last] > largest[first]
    return Verdict(HOLDS if holds else FAILS, f"{counts[first]} peaks up to {largest[first]:.4f} in at "
                                              f"{first:g} rev/min, {counts[last]} up to {largest[last]:.4f} in at "
                                              f"{last:g} rev/min",
                   {"peaks_lowest_speed": float(counts[first]), "peaks_top_speed": float(counts[last]),
                    "largest_peak_lowest_speed": float(largest[first]), "largest_peak_top_speed": float(largest[last])})


def champion(source: Source, speeds, designs: tuple[str, ...], expected: str, key: str = "sum_19") -> Verdict:
    """``expected`` has the lowest mean ``key`` of the ``designs`` that have results, over their
    common speeds."""
    series, common, left_out = _common(source, designs, speeds, key)
    if expected not in series or len(series) < 2 or len(common) < 2:
        return Verdict(NOT_EVALUABLE, f"{len(series)} designs with results, {len(common)} common speeds"
                                      f"{_left_out(source, left_out or designs, speeds)}")
    means = {d: float(np.mean([series[d][r] for r in common])) for d in series}
    best = min(means, key=means.get)
    ranking = ", ".join(f"{d} {means[d]:.4f}" for d in sorted(means, key=means.get))
    runner_up = min(means[d] for d in means if d != expected)
    return Verdict(HOLDS if best == expected else FAILS, f"mean {key} in over {_speeds_text(common)} rev/min: "
                                                          f"{ranking}{_left_out(source, left_out, speeds)}",
                   {f"mean_{key}_{expected}": means[expected],
                    "relative_margin": runner_up / means[expected] - 1})


def only_reducer(source: Source, speeds, designs: tuple[str, ...], reducer: str, key: str = "sum_19") -> Verdict:
    """``reducer`` lowers ``key`` below the free end at most speeds and no other design at any."""
    free = _series(source, "free_end", speeds, key)
    series, _, left_out = _common(source, designs, speeds, key)
    if reducer not in series or len(series) < 2 or not free:
        return Verdict(NOT_EVALUABLE, f"{len(series)} designs with results{_left_out(source, left_out, speeds)}")
    lowered = {d: ([r for r in values if r in free and values[r] < free[r]], [r for r in values if r in free])
               for d, values in series.items()}
    mine, compared = lowered.pop(reducer)
    others = [f"{d} at {_speeds_text(lower)}" for d, (lower, _) in lowered.items() if lower]
    holds = len(mine) > len(compared) / 2 and not others
    others_lowering = sum(len(lower) for lower, _ in lowered.values())
    return Verdict(HOLDS if holds else FAILS,
                   f"{reducer} lowers {key} below the free end's at {len(mine)} of {len(compared)} speeds; "
                   f"of the other {len(lowered)} designs with results "
                   f"{'none does at any speed' if not others else 'these do: ' + '; '.join(others)}"
                   f"{_left_out(source, left_out, speeds)}",
                   {"speeds_lowered": float(len(mine)), "other_design_speeds_lowered": float(others_lowering)})


def exception_speeds(source: Source, speeds, design: str, other: str, key: str, expected, worse: bool) -> Verdict:
    """The speeds where ``design``'s ``key`` is above (``worse``) or below ``other``'s are exactly ``expected``."""
    series, common, _ = _common(source, (design, other), speeds, key)
    if len(series) < 2 or len(common) < 2:
        return Verdict(NOT_EVALUABLE, _unavailable(source, (design, other), speeds) or "too few speeds")
    found = [r for r in common if (series[design][r] > series[other][r]) == worse]
    expected = [float(r) for r in expected if r in common]
    relation = "above" if worse else "below"
    return Verdict(HOLDS if found == expected else FAILS,
                   f"{design}'s {key} is {relation} {other}'s at {_speeds_text(found)} of {_speeds_text(common)} "
                   f"rev/min (the thesis: {_speeds_text(expected)})",
                   {"speeds_differing_from_thesis": float(len(set(found) ^ set(expected)))})


def chapter_five() -> list[Conclusion]:
    """The conclusions of Chapter Five that the statistics can test."""
    return [
        Conclusion("The 4000 RPM to 5000 RPM speed range was the critical speed range for the crankshaft's "
                   "vibrational characteristics.", lambda s, r: critical_range(s, r)),
        Conclusion("Most of the vibrational energy was in the 250 Hz to 322 Hz band for the tenth mass point.",
                   lambda s, r: energy_share(s, r)),
        Conclusion("The number of vibrational peaks decreased while their amplitudes increased for increasing "
                   "engine speed.", lambda s, r: peaks_thin_out(s, r)),
        Conclusion("The first of these champions was the theoretical damper of 100.",
                   lambda s, r: champion(s, r, ("ideal_1", "ideal_10", "ideal_100"), "ideal_100")),
        Conclusion("The theoretical damper was the only tested damper design to reduce the vibrational energy at "
                   "the nineteenth mass point.", lambda s, r: only_reducer(s, r, (
                       "ideal_100", "flywheel_1", "flywheel_2", "flywheel_3", "elastomer_1", "elastomer_2",
                       "roller_1", "roller_2", "roller_4", "roller_5", "roller_6", "roller_7", "roller_8",
                       "roller_9"), "ideal_100")),
        Conclusion("The vibration at the tenth mass point was decreased by the addition of the damper except at "
                   "3000 RPM, 3500 RPM, 5500 RPM, and 6000 RPM.", lambda s, r: exception_speeds(
                       s, r, "ideal_100", "free_end", "sum_10", (3000, 3500, 5500, 6000), worse=True)),
        Conclusion("Of the remaining designs, the 7.50 inch diameter by 1.25 inch thick flywheel added the least "
                   "amount of vibrational energy to the system at the nineteenth mass point.",
                   lambda s, r: champion(s, r, ("flywheel_1", "flywheel_2", "flywheel_3", "elastomer_1",
                                                "elastomer_2", "roller_1", "roller_2", "roller_4", "roller_5",
                                                "roller_6", "roller_7", "roller_8", "roller_9"), "flywheel_2")),
        Conclusion("At the tenth mass point, the vibration [of that flywheel] was decreased at 2000 RPM, 4000 RPM, "
                   "and 4500 RPM.", lambda s, r: exception_speeds(s, r, "flywheel_2", "free_end", "sum_10",
                                                                   (2000, 4000, 4500), worse=False)),
        Conclusion("The roller damper 9 design performed better than the second elastomer damper except at the "
                   "4500 RPM speed.", lambda s, r: exception_speeds(s, r, "roller_9", "elastomer_2", "sum_19",
                                                                     (4500,), worse=True)),
        Conclusion("[Roller design 9] decreased the vibration [at the tenth mass point] only at 2000 RPM.",
                   lambda s, r: exception_speeds(s, r, "roller_9", "free_end", "sum_10", (2000,), worse=False)),
        Conclusion("Roller design 9 ... performed the best of the roller dampers (Chapter Four).",
                   lambda s, r: champion(s, r, ("roller_1", "roller_2", "roller_4", "roller_5", "roller_6",
                                                "roller_7", "roller_8", "roller_9"), "roller_9")),
    ]


def workflow_sources(results: ResultSet) -> list[Source]:
    """The three sources the report tests the conclusions on, from the workflow's ``results``:
    the thesis fidelity as the tables were run (a design of the run plan by its published run,
    any other by its plain run), the thesis fidelity with one window for all designs (the plain
    runs), and the corrected physics (the plain :data:`CORRECTED` runs)."""
    plan = results.plan

    def as_run(design, rpm):
        if design in plan.titles:
            return results.published_run(design, rpm)
        return results.plain(plan.fidelity, design, rpm)

    def signal(case, point):
        return results.series(case, point)[2]

    return [Source("thesis fidelity, as the tables were run", as_run, results.peaks, signal),
            Source("thesis fidelity, one window for all designs",
                   lambda d, r: results.plain(plan.fidelity, d, r), results.peaks, signal),
            Source("corrected physics", lambda d, r: results.plain(CORRECTED, d, r), results.peaks, signal)]


def evaluate(conclusions: list[Conclusion], sources: list[Source], speeds) -> list[tuple[Conclusion, list[Verdict]]]:
    """Every conclusion tested on every source over ``speeds`` [rev/min]: ``(conclusion, one
    verdict per source)`` in the order given."""
    return [(conclusion, [conclusion.test(source, speeds) for source in sources]) for conclusion in conclusions]
