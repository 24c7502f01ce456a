"""Run one case: build the model and absorber from the case config, call the kernel.

The kernel (:mod:`thesis_repro.kernel`) is generic; this module turns an effective case
configuration (:func:`thesis_repro.config.case_config`) into its inputs, including the
output window:

* ``after_skip`` (thesis): the first ``n_samples`` samples whose listing time T exceeds
  ``t_skip``, samples every ``sample_every`` steps counted from step ``sample_offset``;
  the run ends at T9 = revolutions / (rpm/60) or after the last sample, whichever is first.
* ``before_end`` (corrected): the last ``n_samples`` samples at or before
  t = revolutions / (rpm/60).
"""

from __future__ import annotations

import math
import time as wallclock
from dataclasses import dataclass

import numpy as np

from . import kernel
from .absorbers import assemble
from .excitation import firing_phases, force_parameters
from .model import build_crankshaft


class DivergenceError(RuntimeError):
    """The state became non-finite or exceeded the amplitude limit."""

    def __init__(self, message: str, step: int, time_s: float):
        super().__init__(message)
        self.step = step
        self.time_s = time_s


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


def run_end_time(case: dict) -> float:
    """End of the run, T9 = revolutions / (rpm / 60) [s] (the listing's ``T9``)."""
    return case["solver"]["revolutions"] / (case["rpm"] / 60.0)


def window_steps(case: dict) -> tuple[int, int]:
    """(first_sample_step, max_steps) of the case's output window."""
    solver = case["solver"]
    every, offset, count = solver["sample_every"], solver["sample_offset"], solver["n_samples"]
    end_steps = int(math.floor(run_end_time(case) / solver["dt"] + 1e-9))
    if solver["window"] == "before_end":
        last = ((end_steps - offset) // every) * every + offset
        first = last - (count - 1) * every
        if first < 1:
            raise ValueError(f"solver.window before_end: {count} samples every {every} steps do not fit "
                             f"in {end_steps} steps ({solver['revolutions']} revolutions at {case['rpm']} rev/min)")
        return first, last
    # after_skip: the drifting time T runs slower than real time; allow for it generously.
    return 0, 2 * end_steps + 10 * every


def kernel_inputs(case: dict):
    """Everything :func:`thesis_repro.kernel.integrate` needs, built from the case."""
    switches, solver = case["switches"], case["solver"]
    dtype = np.float32 if switches["float32"] else np.float64
    f = np.dtype(dtype).type
    listing_pi = switches["listing_pi"]
    model = build_crankshaft(case["model"], dtype, listing_pi=listing_pi,
                             crank_web_masses=switches["crank_web_masses"])
    assembly = assemble(model, case["absorber"], switches, case["rpm"])
    chain = assembly.chain
    n = chain.n_points
    extra_inertia = np.asarray(assembly.extra_inertia, dtype=dtype)
    dof_inertia = np.concatenate([chain.mass, chain.inertia, extra_inertia]).astype(dtype)
    force_params = force_parameters(case["model"]["excitation"], dtype, listing_pi=listing_pi)
    piston_points, phases = firing_phases(case["model"]["excitation"], switches["firing"], force_params.pi)
    couplings = assembly.couplings
    coupling_index = np.array([(c.kind, c.dof_a, c.dof_b, c.dof_c) for c in couplings],
                              dtype=np.int64).reshape(-1, 4)
    coef = np.zeros((len(couplings), 4), dtype=dtype)
    for row, c in enumerate(couplings):
        coef[row, :len(c.coefficients)] = [dtype(v) for v in c.coefficients]
    first_step, max_steps = window_steps(case)
    settings = kernel.Settings(
        f(solver["dt"]), f(0.5), f(2), f(6), f(solver["t_start"]),
        f(solver["t_skip"]) if solver["window"] == "after_skip" else f(-1.0),
        f(solver["revolutions"]) / (f(case["rpm"]) / f(60)),  # T9 = 150 / ((Speed) / 60)
        f(solver["amplitude_limit"]), f(case["rpm"]), f(60),
    )
    options = kernel.Options(
        int(solver["sample_every"]), int(solver["sample_offset"]), int(first_step),
        int(solver["n_samples"]), int(max_steps), bool(switches["integer_moments"]),
        bool(switches["time_drift"]), bool(switches["first_stage_zero_force"]),
    )
    n_dof = 2 * n + extra_inertia.shape[0]
    return dict(
        q=np.zeros(n_dof, dtype=dtype), u=np.zeros(n_dof, dtype=dtype), chain=kernel.chain_matrix(chain),
        dof_inertia=dof_inertia,
        couplings=coupling_index, coef=coef, force_params=force_params,
        piston_points=piston_points, phases=phases, settings=settings, options=options,
        dt_exact=float(solver["dt"]), t_start_exact=float(solver["t_start"]),
    ), assembly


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
        initial = np.asarray(initial_positions, dtype=inputs["q"].dtype)
        if initial.shape != inputs["q"].shape:
            raise ValueError(f"initial_positions: expected {inputs['q'].shape[0]} values (one per DOF), "
                             f"got shape {initial.shape}")
        inputs["q"][:] = initial
    options = inputs["options"]
    dtype = inputs["q"].dtype
    positions = np.zeros((options.n_samples, inputs["q"].shape[0]), dtype=dtype)
    listing_time = np.zeros(options.n_samples, dtype=dtype)
    steps = np.zeros(options.n_samples, dtype=np.int64)

    def run(q, u, opts):
        return kernel.integrate(
            q, u, inputs["chain"], inputs["dof_inertia"], inputs["couplings"], inputs["coef"],
            inputs["force_params"], inputs["piston_points"], inputs["phases"], inputs["settings"], opts,
            inputs["dt_exact"], inputs["t_start_exact"], positions, listing_time, steps)

    run(inputs["q"].copy(), inputs["u"].copy(), options._replace(max_steps=1))  # compile or load the cache
    start = wallclock.perf_counter()
    status, recorded, n_steps = run(inputs["q"], inputs["u"], options)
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
        n_steps=int(n_steps), wall_time_s=wall, dt=dt,
    )
