"""Run cases: one case, or many at once in lane batches (:mod:`thesis_repro.solver.batch`).

:func:`simulate_many` integrates every case of a list together: cases that share the time
base and excitation switches run in the lanes of one compiled kernel
(:mod:`thesis_repro.solver.kernel`), cases that differ only in their output window share one
trajectory. :func:`simulate` is the batch of one. Each returns
:class:`~thesis_repro.solver.result.SimulationResult` per case.
"""

from __future__ import annotations

from thesis_repro.config.case import Case
from thesis_repro.errors import DivergenceError
from thesis_repro.solver.batch import plan, run_batch
from thesis_repro.solver.result import SimulationResult


def simulate_many(cases, initial_positions=None, *, batches=None, **options) -> list:
    """Integrate every case; returns one :class:`SimulationResult` per case, in order.

    A diverged case does not stop the others: its result has ``status == "diverged"``,
    ``n_steps`` the step at which the state turned non-finite or exceeded
    ``solver.amplitude_limit``, and the samples recorded before. ``options`` go to :func:`plan`.
    ``batches`` (optional): the lane batches planned elsewhere, ``(spec, case indices)`` each
    (the workflow's plan, :mod:`thesis_repro.scheduling`): the cases of each run in kernels of
    its ``spec``. ``wall_time_s`` is the batch's wall time shared among its lanes (so
    ``us_per_step`` is per case-step).
    """
    results = [None] * len(cases)
    groups = [(None, list(range(len(cases))))] if batches is None else batches
    for spec, members in groups:
        planned, inputs = plan([cases[m] for m in members],
                               None if initial_positions is None else [initial_positions[m] for m in members],
                               spec=spec, **options)
        for batch in planned:
            for member, result in run_batch(batch, inputs):
                results[members[member]] = result
    return results


def simulate(case: Case, initial_positions=None, **options) -> SimulationResult:
    """Integrate one case (a batch of one) and return its output window.

    ``initial_positions`` (optional, one value per DOF: displacements [in], rotations
    [rad], extra DOFs [rad]) starts the run from a deformed, resting state; the default is
    the listing's zero state. Raises :class:`~thesis_repro.errors.DivergenceError` if the
    state turns non-finite or exceeds ``solver.amplitude_limit`` (nothing is returned, so
    nothing can be written).
    """
    result = simulate_many([case], None if initial_positions is None else [initial_positions],
                           lanes=1, **options)[0]
    if result.status == "diverged":
        raise divergence_error(case, result)
    return result


def divergence_error(case: Case, result: SimulationResult) -> DivergenceError:
    """The error of a diverged case: design, speed, fidelity, the step and time [s] it diverged at."""
    return DivergenceError(
        f"{case.design} at {case.rpm} rev/min ({case.fidelity}): the state diverged "
        f"(non-finite or beyond amplitude_limit = {case.solver['amplitude_limit']}) at step {result.n_steps} "
        f"(t = {result.n_steps * result.dt:.6f} s)", result.n_steps, result.n_steps * result.dt)
