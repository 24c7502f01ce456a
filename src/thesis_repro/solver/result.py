"""The result of one simulated case: its output window and how it ran."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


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
        status: ``"ok"``, ``"window_incomplete"`` (the run ended before the window filled) or
            ``"diverged"`` (only from :func:`thesis_repro.solver.simulate.simulate_many`; the
            samples before the divergence, ``n_steps`` the step at which it diverged).
        n_steps: RK4 steps taken.
        wall_time_s: kernel wall time [s] (compilation excluded), this case's share of its batch.
        dt: the RK4 step [s].
        final_positions, final_rates: the state when the case's window finished (working dtype).
        effective: values the absorber ran with in place of the design's own (a switch changed
            them), ``name -> value`` (:class:`~thesis_repro.model.absorbers.base.Assembly`).
        notes: one line per such change.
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
    final_positions: np.ndarray | None = None
    final_rates: np.ndarray | None = None
    effective: dict = field(default_factory=dict)
    notes: tuple = ()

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
