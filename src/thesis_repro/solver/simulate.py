"""Run one case: build the model and absorber from the case config, call the kernel.

The kernel (:mod:`thesis_repro.solver.kernel`) is generic; this module turns an effective case
configuration (:func:`thesis_repro.config.case.case_config`) into its inputs, including the
output window:

* ``after_skip`` (thesis): the first ``n_samples`` samples whose listing time T exceeds
  ``t_skip``, samples every ``sample_every`` steps counted from step ``sample_offset``;
  the run ends at T9 = revolutions / (rpm/60) or after the last sample, whichever is first.
* ``before_end`` (corrected): the last ``n_samples`` samples at or before
  t = revolutions / (rpm/60).
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field

import numpy as np

from thesis_repro.errors import DivergenceError
from thesis_repro.solver import kernel
from thesis_repro.solver.inputs import kernel_inputs


@dataclass
class SimulationResult:
    """Output of one case.

    Attributes:
        positions: (n_samples, n_dof) positions of every DOF (in for translations, rad
            for rotations), working dtype.
        listing_time: (n_samples,) the time variable T as the program printed it [s].
        step: (n_samples,) RK4 step number of each sample.
        n_points: chain points; DOFs 0…n−1 are displacements, n…2n−1 rotations.
        extra_dof_names: names of the DOFs after 2n.
        status: ``"ok"`` or ``"window_incomplete"`` (the run ended before the window filled).
        n_steps: RK4 steps taken.
        wall_time_s: kernel wall time [s] (compilation excluded).
        dt: the RK4 step [s].
        effective: values the absorber ran with in place of the design's own (a switch changed
            them), ``name -> value`` (:class:`~thesis_repro.model.absorbers.base.Assembly`).
        notes: one line per such change.
        compile_time_s: wall time [s] of compiling the kernel or loading it from numba's cache
            (a one-step call before the timed run; not part of ``wall_time_s``).
    """

    positions: np.ndarray
    listing_time: np.ndarray
    step: np.ndarray
    n_points: int
    extra_dof_names: tuple
    status: str
    n_steps: int
    wall_time_s: float
    dt: float
    effective: dict = field(default_factory=dict)
    notes: tuple = ()
    compile_time_s: float = 0.0

    @property
    def true_time(self) -> np.ndarray:
        """Real elapsed time of each sample, t = step × dt [s] (the listing's T drifts)."""
        return self.step.astype(np.float64) * self.dt

    @property
    def displacement(self) -> np.ndarray:
        """(n_samples, n_points) vertical displacement of every mass point [in]."""
        return self.positions[:, : self.n_points]

    @property
    def rotation(self) -> np.ndarray:
        """(n_samples, n_points) rotation of every mass point [rad]."""
        return self.positions[:, self.n_points: 2 * self.n_points]

    @property
    def us_per_step(self) -> float:
        """Kernel wall time per RK4 step [µs]."""
        return 1e6 * self.wall_time_s / max(self.n_steps, 1)








def simulate(case: dict, initial_positions=None) -> SimulationResult:
    """Integrate one case and return its output window.

    ``initial_positions`` (optional, one value per DOF: displacements [in], rotations
    [rad], extra DOFs [rad]) starts the run from a deformed, resting state; the default is
    the listing's zero state.

    Raises :class:`DivergenceError` if the state turns non-finite or exceeds
    ``solver.amplitude_limit`` (nothing is returned, so nothing can be written).
    """
    inputs, assembly = kernel_inputs(case)
    if initial_positions is not None:
        initial = np.asarray(initial_positions, dtype=inputs.q.dtype)
        if initial.shape != inputs.q.shape:
            raise ValueError(f"initial_positions: expected {inputs.q.shape[0]} values (one per DOF), "
                             f"got shape {initial.shape}")
        inputs.q[:] = initial
    options = inputs.options
    dtype = inputs.q.dtype
    positions = np.zeros((options.n_samples, inputs.q.shape[0]), dtype=dtype)
    listing_time = np.zeros(options.n_samples, dtype=dtype)
    steps = np.zeros(options.n_samples, dtype=np.int64)

    def run(q, u, opts):
        return kernel.integrate(
            q, u, inputs.chain, inputs.dof_inertia, inputs.couplings, inputs.coef,
            inputs.force_params, inputs.piston_points, inputs.phases, inputs.settings, opts,
            inputs.dt_exact, inputs.t_start_exact, positions, listing_time, steps)

    compile_start = wallclock.perf_counter()
    run(inputs.q.copy(), inputs.u.copy(), options._replace(max_steps=1))  # compile or load the cache
    start = wallclock.perf_counter()
    status, recorded, n_steps = run(inputs.q, inputs.u, options)
    wall = wallclock.perf_counter() - start
    dt = float(case["solver"]["dt"])
    if status == kernel.STATUS_DIVERGED:
        raise DivergenceError(
            f"{case['design']} at {case['rpm']} rev/min ({case['fidelity']}): the state diverged "
            f"(non-finite or beyond amplitude_limit = {case['solver']['amplitude_limit']}) at step {n_steps} "
            f"(t = {n_steps * dt:.6f} s)", n_steps, n_steps * dt)
    return SimulationResult(
        positions=positions[:recorded], listing_time=listing_time[:recorded], step=steps[:recorded],
        n_points=assembly.chain.n_points, extra_dof_names=assembly.extra_dof_names,
        status="ok" if status == kernel.STATUS_OK else "window_incomplete",
        n_steps=int(n_steps), wall_time_s=wall, dt=dt, effective=dict(assembly.effective), notes=assembly.notes,
        compile_time_s=start - compile_start,
    )
