"""Run many cases at once: group them into lane batches, integrate, split the results.

The analogue of :func:`thesis_repro.solver.inputs.kernel_inputs`
for a list of cases (effective case configurations, :func:`thesis_repro.config.case.case_config`
plus :func:`~thesis_repro.config.case.apply_overrides`): :func:`thesis_repro.solver.simulate.simulate_many`
plans the batches here and runs them; ``simulate(case)`` is a batch of one.

How cases become lanes and batches (:func:`plan`):

* **One trajectory, many windows.** Cases that differ only in their output window
  (solver ``t_skip``, ``window``, ``n_samples``, ``revolutions``) share one lane: the
  trajectory is integrated once and each case's window is recorded from it, exactly as
  its own run would have recorded it (samples, status, step count).
* **Batches** share the time base and the excitation switches: working dtype, moment
  truncation, time drift, first-stage zero force, dt, t_start, the sampling grid
  (sample_every, sample_offset), the force parameters (listing π) and the firing scheme.
* **Structures.** Within a batch every lane has the same chain length; lanes with
  different extra DOFs or coupling elements are padded to the union structure
  (``mix="pad"``: an extra DOF of inertia 1 that nothing drives stays at rest, a coupling
  with zero coefficients adds ±0) or batched per structure (``mix="structure"``).
* **Lane count** is one of :data:`LANE_COUNTS` (each a compiled specialisation), the
  smallest that holds the group or the largest, chunks sorted by speed and run length so
  that lanes of one speed share the forces and lanes of one batch end together.
"""

from __future__ import annotations

import time as wallclock
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from thesis_repro.model.absorbers.base import Assembly
from thesis_repro.solver import kernel
from thesis_repro.solver.inputs import KernelInputs, kernel_inputs, trajectory_key
from thesis_repro.solver.result import SimulationResult

#: Lane counts with a compiled specialisation; a batch uses one of them.
LANE_COUNTS = (1, 8, 16, 32)
#: Seconds spent before each batch's integration generating, compiling or loading its kernel
#: (numba compiles at the first call; reported apart from the kernel time).
COMPILE_SECONDS: list[float] = []


def _merge_couplings(lists):
    """An ordered union of coupling lists: every list is a subsequence of the result, so
    each lane's loads are still added in its own element order."""
    union = []
    for items in lists:
        position = 0
        for item in items:
            if item in union[position:]:
                position = union.index(item, position) + 1
            else:
                union.insert(position, item)
                position += 1
    return tuple(union)


@dataclass
class Lane:
    """One trajectory: its inputs (of the first case) and the (case index, window) pairs it fills."""

    inputs: KernelInputs
    assembly: Assembly
    initial: object
    members: list


@dataclass
class Batch:
    """Lanes integrated together by one compiled kernel."""

    spec: kernel.Spec
    lanes: list
    n_points: int
    n_dof: int
    couplings: tuple


def _absorber_region(n_base: int, n: int, n_dof: int, n_couplings: int):
    """Slot indices that absorbers change (point n_base−1 onwards, CD of the element before
    it, the extra DOFs, every coupling coefficient): always per lane, so that the
    specialisation of a structure does not depend on which designs share the batch."""
    region = set()
    for row in range(kernel.CHAIN_ROWS):
        for col in range(max(n_base - 2, 0), n):
            region.add(row * n + col)
    inert = kernel.CHAIN_ROWS * n
    for d in range(n_dof):
        point = d if d < n else d - n
        if d >= 2 * n or point >= n_base - 1:
            region.add(inert + d)
    region.update(range(inert + n_dof, inert + n_dof + 4 * n_couplings))
    return region


def lane_slots(inputs: KernelInputs, n_dof: int, couplings: tuple) -> np.ndarray:
    """One lane's coefficients in slot order, padded to the batch structure (float64 values
    of the working dtype): extra DOFs it lacks get inertia 1, couplings it lacks zeros."""
    inertia = np.ones(n_dof, dtype=np.float64)
    inertia[: inputs.n_dof] = inputs.dof_inertia
    coef = np.zeros((len(couplings), 4), dtype=np.float64)
    for row, item in enumerate(inputs.coupling_rows):
        coef[couplings.index(item)] = inputs.coef[row]
    return np.concatenate([inputs.chain.astype(np.float64).ravel(), inertia, coef.ravel()])


def plan(cases, initial_positions=None, *, lanes=None, mix="pad", division="exact", bake=True):
    """Group cases into lanes and batches (see the module docstring).

    ``lanes``: lane count of every batch (one of :data:`LANE_COUNTS`), default the smallest
    that holds the group, at most 16 (float32) or 8 (float64): measured best, NOTES.md.
    ``mix``: ``"pad"`` or ``"structure"``. ``division``: ``"exact"`` (bit-identical to the
    single-case kernel in both dtypes) or, float64 only, ``"reciprocal"``. ``bake``: share
    constant coefficients as compiled constants (True) or read every coefficient per lane.
    Returns (batches, inputs per case).
    """
    built = [kernel_inputs(case) for case in cases]
    inputs = [item for item, _ in built]
    initial_positions = initial_positions or [None] * len(cases)
    trajectories = OrderedDict()
    for index, ((item, assembly), initial) in enumerate(zip(built, initial_positions, strict=False)):
        start = None if initial is None else np.asarray(initial, dtype=item.dtype)
        if start is not None and start.shape != (item.n_dof,):
            raise ValueError(f"initial_positions: expected {item.n_dof} values (one per DOF), got shape {start.shape}")
        key = (trajectory_key(item.case), None if start is None else tuple(start.tolist()))
        if key not in trajectories:
            trajectories[key] = Lane(item, assembly, start, [])
        trajectories[key].members.append(index)
    groups = OrderedDict()
    for lane in trajectories.values():
        item = lane.inputs
        structure = (item.n_points,) if mix == "pad" else (item.n_points, item.n_dof, item.coupling_rows)
        groups.setdefault((item.time_base, structure), []).append(lane)
    batches = []
    for (shared, _), members in groups.items():
        float32 = shared[0]
        members.sort(key=lambda ln: (float(ln.inputs.speed), max(inputs[m].window[4] for m in ln.members)))
        widest = 16 if float32 else 8     # measured best (NOTES.md): float64 beyond 8 lanes leaves L1
        width = lanes or next((c for c in LANE_COUNTS if c >= len(members) and c <= widest), widest)
        for start in range(0, len(members), width):
            chunk = members[start:start + width]
            n = chunk[0].inputs.n_points
            n_dof = max(ln.inputs.n_dof for ln in chunk)
            couplings = _merge_couplings([ln.inputs.coupling_rows for ln in chunk])
            values = np.array([lane_slots(ln.inputs, n_dof, couplings) for ln in chunk])
            n_base = int(chunk[0].inputs.case["model"]["shaft"]["n_points"])
            # a batch of one reads every coefficient per lane: one compiled kernel per structure,
            # not one per set of values (tests and single runs change the model freely)
            baked = bake and len(chunk) > 1
            region = _absorber_region(n_base, n, n_dof, len(couplings)) if baked else None
            slots = []
            for index in range(values.shape[1]):
                column = values[:, index]
                same = bool(np.all(column == column[0]))
                if baked and same and index not in region:
                    slots.append(("c", float(column[0])))
                else:
                    slots.append(("l",))
            speeds = {float(ln.inputs.speed) for ln in chunk}
            first = chunk[0].inputs
            spec = kernel.Spec(float32=float32, lanes=width, n_points=n, n_dof=n_dof,
                               integer_moments=shared[1], division=division if not float32 or division != "reciprocal"
                               else "exact", shared_force=len(speeds) == 1,
                               piston_points=tuple(int(p) for p in first.piston_points), couplings=couplings,
                               slots=tuple(slots))
            batches.append(Batch(spec=spec, lanes=chunk, n_points=n, n_dof=n_dof, couplings=couplings))
    return batches, inputs


def run_batch(batch: Batch, inputs) -> list:
    """Integrate one batch; returns ``(case index, SimulationResult or None, status, steps)``
    per member window, with the batch wall time shared equally among its lanes."""
    spec = batch.spec
    first = batch.lanes[0].inputs
    dtype = first.dtype
    f = np.dtype(dtype).type
    buffer = kernel.new_buffer(spec)
    for index, lane in enumerate(batch.lanes):
        values = lane_slots(lane.inputs, batch.n_dof, batch.couplings)
        positions = np.zeros(batch.n_dof, dtype=dtype)
        if lane.initial is not None:
            positions[: lane.inputs.n_dof] = lane.initial
        kernel.fill_lane(spec, buffer, index, values, positions)
    speeds = []
    group_of_lane = np.zeros(spec.lanes, dtype=np.int64)
    for index, lane in enumerate(batch.lanes):
        speed = lane.inputs.speed
        if speed not in speeds:
            speeds.append(speed)
        group_of_lane[index] = speeds.index(speed)
    group_speed = np.array(speeds, dtype=dtype)
    lane_limit2 = np.full(spec.lanes, np.inf, dtype=dtype)
    for index, lane in enumerate(batch.lanes):
        lane_limit2[index] = lane.inputs.amplitude_limit * lane.inputs.amplitude_limit
    solver = first.case["solver"]
    settings = kernel.Settings(f(solver["dt"]), f(0.5), f(2), f(6), f(solver["t_start"]), f(60),
                               float(solver["dt"]), float(solver["t_start"]),
                               bool(first.case["switches"]["time_drift"]),
                               bool(first.case["switches"]["first_stage_zero_force"]),
                               int(solver["sample_every"]), int(solver["sample_offset"]))
    windows, owners = [], []
    for index, lane in enumerate(batch.lanes):
        for member in lane.members:
            windows.append(kernel.Window(index, *inputs[member].window))
            owners.append(member)
    total = sum(w.n_samples for w in windows)
    out_positions = np.zeros((total, spec.n_dof), dtype=dtype)
    out_time = np.zeros(total, dtype=dtype)
    out_step = np.zeros(total, dtype=np.int64)
    out_q = np.zeros((len(windows), spec.n_dof), dtype=dtype)
    out_u = np.zeros((len(windows), spec.n_dof), dtype=dtype)
    # generate and compile (or load from the cache) outside the timing: one step on copies
    compile_start = wallclock.perf_counter()
    kernel.integrate(spec, buffer.copy(), group_of_lane, group_speed, first.phases, first.force_params, settings,
                     lane_limit2, [window._replace(max_steps=1) for window in windows], out_positions.copy(),
                     out_time.copy(), out_step.copy(), out_q.copy(), out_u.copy())
    COMPILE_SECONDS.append(wallclock.perf_counter() - compile_start)
    start = wallclock.perf_counter()
    status, recorded, steps, batch_steps = kernel.integrate(
        spec, buffer, group_of_lane, group_speed, first.phases, first.force_params, settings, lane_limit2,
        windows, out_positions, out_time, out_step, out_q, out_u)
    wall = (wallclock.perf_counter() - start) / len(batch.lanes)
    results = []
    row = 0
    for k, (window, member) in enumerate(zip(windows, owners, strict=False)):
        item = inputs[member]
        n_dof = item.n_dof
        rec = int(recorded[k])
        dt = float(item.case["solver"]["dt"])
        code = int(status[k])
        result = SimulationResult(
            positions=out_positions[row:row + rec, :n_dof].copy(), listing_time=out_time[row:row + rec].copy(),
            step=out_step[row:row + rec].copy(), n_points=item.n_points,
            extra_dof_names=batch.lanes[window.lane].assembly.extra_dof_names,
            status={kernel.STATUS_OK: "ok", kernel.STATUS_WINDOW_INCOMPLETE: "window_incomplete",
                    kernel.STATUS_DIVERGED: "diverged"}[code],
            n_steps=int(steps[k]), wall_time_s=wall * int(steps[k]) / max(int(batch_steps), 1), dt=dt,
            final_positions=out_q[k, :n_dof].copy(), final_rates=out_u[k, :n_dof].copy(),
            effective=dict(batch.lanes[window.lane].assembly.effective), notes=batch.lanes[window.lane].assembly.notes)
        results.append((member, result))
        row += window.n_samples
    return results
