"""The kernel's inputs of one case, built from its effective configuration.

The output window:

* ``after_skip`` (thesis): the first ``n_samples`` samples whose listing time T exceeds
  ``t_skip``, samples every ``sample_every`` steps counted from step ``sample_offset``;
  the run ends at T9 = revolutions / (rpm/60) or after the last sample, whichever is first.
* ``before_end`` (corrected): the last ``n_samples`` samples at or before
  t = revolutions / (rpm/60).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from thesis_repro.config.case import Case
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers.base import Assembly
from thesis_repro.model.absorbers.registry import assemble
from thesis_repro.model.crankshaft import build_crankshaft
from thesis_repro.model.excitation import ForceParameters, firing_phases, force_parameters
from thesis_repro.solver import kernel

#: The kernel counts RK4 steps in int64: no run is longer.
MAX_STEPS = int(np.iinfo(np.int64).max)


def run_end_time(case: Case) -> float:
    """End of the run, T9 = revolutions / (rpm / 60) [s] (the listing's ``T9``).

    Raises :class:`ConfigError` naming ``rpm`` and the smallest admissible speed when T9 is not a
    finite time, here or in the kernel's working dtype (a speed so small that rpm / 60 underflows
    or T9 overflows, e.g. 5e-324 rev/min)."""
    revolutions, rpm = case.solver["revolutions"], case.rpm
    dtype = np.float32 if case.switches["float32"] else np.float64
    speed = rpm / 60.0
    end = revolutions / speed if speed > 0 else math.inf
    with np.errstate(over="ignore", divide="ignore", invalid="ignore", under="ignore"):
        kernel_end = dtype(revolutions) / (dtype(rpm) / dtype(60))
    if not (math.isfinite(end) and np.isfinite(kernel_end)):
        lowest = 60.0 * revolutions / float(np.finfo(dtype).max)
        raise ConfigError(f"rpm: {rpm:g} rev/min is too small: the run end T9 = revolutions / (rpm / 60) is not a "
                          f"finite {np.dtype(dtype).name} time; allowed: rpm > {lowest * 1.01:.3g} rev/min with "
                          f"these solver settings ({revolutions} revolutions)")
    return end


def window_steps(case: Case) -> tuple[int, int]:
    """(first_sample_step, max_steps) of the case's output window."""
    solver = case.solver
    every, offset, count = solver["sample_every"], solver["sample_offset"], solver["n_samples"]
    end = run_end_time(case) / solver["dt"]
    end_steps = int(math.floor(end + 1e-9)) if end < MAX_STEPS else MAX_STEPS
    if solver["window"] == "before_end":
        last = ((end_steps - offset) // every) * every + offset
        first = last - (count - 1) * every
        if first < 1:
            shortest = (count - 1) * every + 1  # the first sample at step 1 or later
            needed_steps = shortest + (offset - shortest) % every
            limit = 60.0 * solver["revolutions"] / (needed_steps * solver["dt"])
            raise ConfigError(f"rpm: {case.rpm:g} rev/min: solver.window before_end: {count} samples every "
                              f"{every} steps do not fit in {end_steps} steps ({solver['revolutions']} revolutions); "
                              f"allowed: 0 < rpm <= {limit:.6g} rev/min with these solver settings")
        return first, last
    # after_skip: the drifting time T runs slower than real time; allow for it generously.
    return 0, min(2 * end_steps + 10 * every, MAX_STEPS)


class ClockSettings(NamedTuple):
    """A case's clock as the kernel runs it, scalars of the working dtype: dt [s], the
    listing's literals half, two, six [-], t_start, t_skip, t_end [s], amplitude_limit
    [in or rad], speed [rev/min], sixty [s/min]."""

    dt: np.floating
    half: np.floating
    two: np.floating
    six: np.floating
    t_start: np.floating
    t_skip: np.floating
    t_end: np.floating
    amplitude_limit: np.floating
    speed: np.floating
    sixty: np.floating


class ClockOptions(NamedTuple):
    """A case's sampling and stopping rules (ints and switches, as the kernel applies them)."""

    sample_every: int
    sample_offset: int
    first_sample_step: int
    n_samples: int
    max_steps: int
    integer_moments: bool
    time_drift: bool
    first_stage_zero_force: bool


def kernel_clock(case: Case) -> tuple[ClockSettings, ClockOptions]:
    """The kernel's clock settings (s, in, rev/min, in the working dtype) and integer options of a
    case: its clock, output window and stopping rules (see :mod:`thesis_repro.solver.window`)."""
    switches, solver = case.switches, case.solver
    f = np.dtype(np.float32 if switches["float32"] else np.float64).type
    first_step, max_steps = window_steps(case)
    # a speed beyond the dtype's range (1e40 rev/min in float32) casts to inf, quietly: its window
    # records nothing, and check_window refuses it naming rpm and the admissible speeds
    with np.errstate(over="ignore"):
        settings = ClockSettings(
            f(solver["dt"]), f(0.5), f(2), f(6), f(solver["t_start"]),
            f(solver["t_skip"]) if solver["window"] == "after_skip" else f(-1.0),
            f(solver["revolutions"]) / (f(case.rpm) / f(60)),  # T9 = 150 / ((Speed) / 60)
            f(solver["amplitude_limit"]), f(case.rpm), f(60),
        )
    options = ClockOptions(
        int(solver["sample_every"]), int(solver["sample_offset"]), int(first_step),
        int(solver["n_samples"]), int(max_steps), bool(switches["integer_moments"]),
        bool(switches["time_drift"]), bool(switches["first_stage_zero_force"]),
    )
    return settings, options


class KernelInputs(NamedTuple):
    """What the RK4 kernel needs of one case, in the working dtype (float32 for the thesis
    fidelity, float64 otherwise) unless noted. The same arrays feed the lane-batched kernel
    (:mod:`thesis_repro.solver.batch`) and the linear model
    (:func:`thesis_repro.frequency.linear.from_kernel_inputs`).
    """

    case: Case                  # the effective case configuration
    dtype: type                 # np.float32 or np.float64
    chain: np.ndarray           # (CHAIN_ROWS, n) chain matrix (rows: thesis_repro.solver.kernel)
    dof_inertia: np.ndarray     # (n_dof,) mass [lbf·s²/in] or rotary inertia [lbf·in·s²] per DOF
    couplings: np.ndarray       # (n_couplings, 4) int64: kind, dof_a, dof_b, dof_c
    coef: np.ndarray            # (n_couplings, 4) coupling coefficients (units per kind)
    force_params: ForceParameters  # the Force subroutine's constants
    piston_points: np.ndarray   # (n_pistons,) int64, 0-based chain points loaded by a piston
    phases: np.ndarray          # (n_pistons,) firing phase of each piston [rad]
    speed: np.floating          # engine speed [rev/min]
    amplitude_limit: np.floating  # a norm of the positions beyond this is a divergence [in or rad]
    window: tuple               # t_skip [s], t_end [s], first_sample_step, n_samples, max_steps
    time_base: tuple            # what the lanes of one batch must share (dtype, switches, dt, sampling, excitation)

    @property
    def n_points(self) -> int:
        """Chain points of the case."""
        return int(self.chain.shape[1])

    @property
    def n_dof(self) -> int:
        """DOFs of the case (2 n + extra)."""
        return int(self.dof_inertia.shape[0])

    @property
    def coupling_rows(self) -> tuple:
        """The coupling elements as hashable (kind, dof_a, dof_b, dof_c) tuples."""
        return tuple(tuple(int(v) for v in row) for row in self.couplings)


def kernel_inputs(case: Case) -> tuple[KernelInputs, Assembly]:
    """The kernel inputs of a case and the absorber assembly they were built from."""
    switches, solver = case.switches, case.solver
    dtype = np.float32 if switches["float32"] else np.float64
    f = np.dtype(dtype).type
    listing_pi = switches["listing_pi"]
    model = build_crankshaft(case.model, dtype, listing_pi=listing_pi,
                             crank_web_masses=switches["crank_web_masses"])
    assembly = assemble(model, case.absorber, switches, case.rpm)
    chain = assembly.chain
    extra_inertia = np.asarray(assembly.extra_inertia, dtype=dtype)
    dof_inertia = np.concatenate([chain.mass, chain.inertia, extra_inertia]).astype(dtype)
    force_params = force_parameters(case.model["excitation"], dtype, listing_pi=listing_pi)
    piston_points, phases = firing_phases(case.model["excitation"], switches["firing"], force_params.pi)
    couplings = assembly.couplings
    coupling_index = np.array([(c.kind, c.dof_a, c.dof_b, c.dof_c) for c in couplings],
                              dtype=np.int64).reshape(-1, 4)
    coef = np.zeros((len(couplings), 4), dtype=dtype)
    for row, c in enumerate(couplings):
        coef[row, :len(c.coefficients)] = [dtype(v) for v in c.coefficients]
    first_step, max_steps = window_steps(case)
    window = (f(solver["t_skip"]) if solver["window"] == "after_skip" else f(-1.0),
              f(solver["revolutions"]) / (f(case.rpm) / f(60)),  # T9 = 150 / ((Speed) / 60)
              int(first_step), int(solver["n_samples"]), int(max_steps))
    time_base = (bool(switches["float32"]), bool(switches["integer_moments"]), bool(switches["time_drift"]),
                 bool(switches["first_stage_zero_force"]), float(solver["dt"]), float(solver["t_start"]),
                 int(solver["sample_every"]), int(solver["sample_offset"]),
                 tuple(float(v) for v in force_params), tuple(int(p) for p in piston_points),
                 tuple(float(p) for p in phases))
    return KernelInputs(
        case=case, dtype=dtype, chain=kernel.chain_matrix(chain), dof_inertia=dof_inertia,
        couplings=coupling_index, coef=coef, force_params=force_params, piston_points=piston_points,
        phases=phases, speed=f(case.rpm), amplitude_limit=f(solver["amplitude_limit"]), window=window,
        time_base=time_base,
    ), assembly
