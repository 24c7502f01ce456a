"""Whether a case's output window fills before its run ends, decided without simulating.

The kernel's clock (the listing time T [s], :func:`thesis_repro.solver.kernel.integrate`)
does not depend on the physics: after RK4 step n it is either ``t_start + n dt`` computed
in float64 and cast to the working dtype (exact clock), or ``t_start`` plus 2n half steps
``D1*.5`` accumulated in the working dtype (``time_drift``). The samples, and the step at
which the run ends (T > T9, ``max_steps``, or the last sample), follow from the clock
alone. :func:`window_fill` computes them with the kernel's own settings and options: in
closed form for the exact clock, by replaying the accumulation (:func:`replay_clock`, the
kernel's operations in the kernel's dtype) for the drifting one, so its sample count is the
kernel's. :func:`check_window` rejects a case whose window cannot fill, naming the
admissible speeds [rev/min].
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
from numba import njit

from thesis_repro.config.case import Case
from thesis_repro.errors import ConfigError
from thesis_repro.solver.inputs import MAX_STEPS, ClockOptions, ClockSettings, kernel_clock

_JIT = dict(cache=True, error_model="numpy")


@njit(**_JIT)
def replay_clock(settings, options):
    """The kernel's drifting clock (``T = T + D1*.5`` twice per step), sampling and stopping
    tests, without the physics (``settings`` and ``options`` as the kernel receives them).

    Returns ``(n_recorded, first_sample_step, last_step, time_before_last_step)``: the
    samples the kernel records, the step of its first sample (-1 if none), the step at which
    it stops, and the listing time T [s] after the step before it (the largest T the run-end
    test sees before the last step).
    """
    half_step = settings.dt * settings.half
    time = settings.t_start
    previous = time
    recorded = 0
    first = -1
    step = 0
    while step < options.max_steps:
        previous = time
        time = time + half_step  # RK stage 2
        time = time + half_step  # RK stage 4
        step += 1
        if step % options.sample_every == options.sample_offset:
            if time > settings.t_skip and step >= options.first_sample_step and recorded < options.n_samples:
                if recorded == 0:
                    first = step
                recorded += 1
                if recorded == options.n_samples:
                    break
        if time > settings.t_end:
            break
        if time == previous:
            # T + D1*.5 rounds back to T: the clock has stopped for good, the run goes on to
            # max_steps and only the step count decides the remaining samples.
            if time > settings.t_skip:
                start = max(step + 1, options.first_sample_step)
                next_sample = start + (options.sample_offset - start) % options.sample_every
                if next_sample <= options.max_steps:
                    taken = min((options.max_steps - next_sample) // options.sample_every + 1,
                                options.n_samples - recorded)
                    if recorded == 0:
                        first = next_sample
                    recorded += taken
                    if recorded == options.n_samples:
                        return recorded, first, next_sample + (taken - 1) * options.sample_every, time
            return recorded, first, options.max_steps, time
    return recorded, first, step, previous


class WindowFill(NamedTuple):
    """What the kernel's output window of a case will hold."""

    n_samples: int          # samples the window asks for
    recorded: int           # samples the run records
    first_sample_step: int  # RK4 step of the first sample (-1 if none)
    last_step: int          # RK4 step at which the run stops
    time_needed_s: float    # listing time T [s] the run must reach before its last sample (inf: never fills;
                            # nan: not computed, see window_fill)

    @property
    def complete(self) -> bool:
        """True when the run records every sample of the window."""
        return self.recorded == self.n_samples


def _first_step_beyond(clock, threshold) -> int | None:
    """The smallest step n >= 1 with ``clock(n) > threshold`` (``clock`` nondecreasing), or
    None when no step of the int64 step counter gets there."""
    if clock(1) > threshold:
        return 1
    high = 2
    while not clock(high) > threshold:
        if high >= MAX_STEPS:
            return None
        high = min(2 * high, MAX_STEPS)
    low = high // 2  # clock(low) <= threshold < clock(high)
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (low, middle) if clock(middle) > threshold else (middle, high)
    return high


def _exact_clock_fill(settings: ClockSettings, options: ClockOptions, dt: float, t_start: float,
                      dtype) -> tuple[int, int, int, float]:
    """:func:`replay_clock`'s answer for the exact clock T(n) = t_start + n dt [s], in closed form."""
    working = np.dtype(dtype).type

    def clock(n: int):
        return working(t_start + float(n) * dt) if n > 0 else settings.t_start

    every, offset, count = options.sample_every, options.sample_offset, options.n_samples
    crossing = _first_step_beyond(clock, settings.t_skip)
    if crossing is None:
        return 0, -1, options.max_steps, math.inf
    start = max(crossing, options.first_sample_step, 1)
    first = start + (offset - start) % every
    last_sample = first + (count - 1) * every
    needed = float(clock(last_sample - 1))
    ended = _first_step_beyond(clock, settings.t_end)
    stop = options.max_steps if ended is None else min(ended, options.max_steps)
    if first > stop:
        return 0, -1, stop, needed
    recorded = min(count, (stop - first) // every + 1)
    return recorded, first, (last_sample if recorded == count else stop), needed


@functools.lru_cache(maxsize=4096)
def _replayed(settings: ClockSettings, options: ClockOptions) -> tuple[int, int, int, float]:
    """:func:`replay_clock` once per distinct clock: the workflow's cases share a few dozen
    (the designs of one speed and fidelity run one clock), and a replay is up to millions of steps."""
    recorded, first, last, before = replay_clock(settings, options)
    return int(recorded), int(first), int(last), float(before)


def window_fill(case: Case, until_filled: bool = False) -> WindowFill:
    """The output window the kernel will record for ``case`` (an effective case configuration).

    ``time_needed_s`` is computed for the exact clock always and for the drifting clock only
    with ``until_filled`` (a second replay, without the run's end).
    """
    settings, options = kernel_clock(case)
    dtype = np.float32 if case.switches["float32"] else np.float64
    solver = case.solver
    if not options.time_drift:
        recorded, first, last, needed = _exact_clock_fill(settings, options, float(solver["dt"]),
                                                          float(solver["t_start"]), dtype)
        return WindowFill(options.n_samples, recorded, first, last, needed)
    recorded, first, last, _ = _replayed(settings, options)
    needed = math.nan
    if until_filled:
        endless = _replayed(settings._replace(t_end=np.dtype(dtype).type(np.inf)),
                            options._replace(max_steps=MAX_STEPS))
        needed = float(endless[3]) if int(endless[0]) == options.n_samples else math.inf
    return WindowFill(options.n_samples, int(recorded), int(first), int(last), needed)


def admissible_rpm(fill: WindowFill, revolutions: float) -> float:
    """The highest speed [rev/min] at which a run ending at T9 = revolutions / (rpm / 60)
    [rev, s] still reaches the listing time the window needs (0 when no speed does)."""
    if not math.isfinite(fill.time_needed_s):
        return 0.0
    return math.inf if fill.time_needed_s <= 0 else 60.0 * revolutions / fill.time_needed_s


def check_window(case: Case) -> WindowFill:
    """Raise :class:`ConfigError` when the output window of ``case`` cannot fill before the run
    ends, naming the admissible speeds [rev/min]; return the window otherwise."""
    fill = window_fill(case)
    if fill.complete:
        return fill
    fill = window_fill(case, until_filled=True)
    solver = case.solver
    window = (f"{fill.n_samples} samples every {solver['sample_every']} steps of {solver['dt']} s "
              + (f"after T > t_skip = {solver['t_skip']} s" if solver["window"] == "after_skip"
                 else "before the end"))
    limit = admissible_rpm(fill, solver["revolutions"])
    allowed = (f"allowed: 0 < rpm <= {math.floor(limit * 1000) / 1000:g} rev/min with these solver settings"
               if limit > 0 else "no speed fills it with these solver settings (n_samples, sample_every, t_skip, dt)")
    raise ConfigError(f"rpm: {case.rpm:g} rev/min: the output window ({window}) holds only {fill.recorded} "
                      f"of them when the run ends at T9 = {solver['revolutions']} revolutions / (rpm / 60); {allowed}")
