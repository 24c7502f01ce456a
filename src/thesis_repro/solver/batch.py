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
* **Families.** Lanes of one working dtype, moment truncation, chain length and piston
  points form a *family* (:func:`family_key`) and share ONE compiled kernel
  (:func:`family_spec`), whatever their speeds and time bases: lanes with different extra
  DOFs or coupling elements are padded to the family's union structure (``mix="pad"``: an
  extra DOF of inertia 1 that nothing drives stays at rest, a coupling with zero
  coefficients adds ±0) or form families per structure (``mix="structure"``); coefficients
  that every lane of the family shares are baked in. A batch's specialisation therefore
  depends on its family, never on which lanes share the batch.
* **Lane count** is one of :data:`LANE_COUNTS` (each a compiled specialisation), the
  smallest that holds the family's largest group or the largest; each group (one time
  base) is sorted by speed and run length and cut into the fewest batches of about equal
  size (:func:`chunks`), so that lanes of one speed share the forces, lanes of one batch
  end together and no lane runs alone in a wide kernel.
"""

from __future__ import annotations

import time as wallclock
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from thesis_repro.model.absorbers.base import Assembly
from thesis_repro.solver import kernel
from thesis_repro.solver.inputs import KernelInputs, kernel_inputs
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


def _trajectories(cases, initial_positions):
    """The lanes of ``cases``: one :class:`Lane` per trajectory (cases that differ only in their
    output window, from the same initial positions, share one); and the inputs of every case."""
    built = [kernel_inputs(case) for case in cases]
    inputs = [item for item, _ in built]
    initial_positions = initial_positions or [None] * len(cases)
    trajectories = OrderedDict()
    for index, ((item, assembly), initial) in enumerate(zip(built, initial_positions, strict=False)):
        start = None if initial is None else np.asarray(initial, dtype=item.dtype)
        if start is not None and start.shape != (item.n_dof,):
            raise ValueError(f"initial_positions: expected {item.n_dof} values (one per DOF), got shape {start.shape}")
        key = (item.case.trajectory_key, None if start is None else tuple(start.tolist()))
        if key not in trajectories:
            trajectories[key] = Lane(item, assembly, start, [])
        trajectories[key].members.append(index)
    return list(trajectories.values()), inputs


def pistons(item: KernelInputs) -> tuple[tuple[int, ...], np.ndarray]:
    """The chain points a piston loads, in increasing order, and the firing phase [rad] of each
    (the lane's pairs reordered): the generated code is the same for every firing order, and
    each point still sees its own piston's force, computed alike."""
    order = np.argsort(item.piston_points, kind="stable")
    return tuple(int(p) for p in np.asarray(item.piston_points)[order]), np.asarray(item.phases)[order]


def family_key(item: KernelInputs, mix: str = "pad") -> tuple:
    """What the generated code of a lane structurally needs (its kernel *family*): working
    dtype, moment truncation, chain points, piston points, and with ``mix="structure"`` also
    its DOFs and coupling elements. Lanes of one family share one compiled kernel, whatever
    their speeds, time bases or coefficient values."""
    structure = () if mix == "pad" else (item.n_dof, item.coupling_rows)
    return (item.time_base[0], item.time_base[1], item.n_points, pistons(item)[0], structure)


def lane_width(float32: bool, n_lanes: int, lanes=None) -> int:
    """The lane count of a family's kernel: ``lanes`` if given, else the smallest of
    :data:`LANE_COUNTS` that holds ``n_lanes``, at most 16 (float32) or 8 (float64): measured
    best (NOTES.md): float64 beyond 8 lanes leaves L1."""
    widest = 16 if float32 else 8
    return lanes or next((c for c in LANE_COUNTS if c >= n_lanes and c <= widest), widest)


def family_spec(lanes: list, width: int, *, division: str = "exact", bake: bool = True) -> kernel.Spec:
    """The kernel specification of a family's ``lanes`` (all of the family, whichever batch they
    run in): the union structure of the lanes (extra DOFs, coupling elements in an order that
    keeps each lane's own), every coefficient that ALL of them share baked as a constant
    (outside the absorber region, :func:`_absorber_region`; a family of one lane reads every
    coefficient per lane), the forces shared when they all run at one speed. So the
    specialisation depends on the family, never on how its lanes are split into batches."""
    first = lanes[0].inputs
    float32 = bool(first.time_base[0])
    n = first.n_points
    n_dof = max(ln.inputs.n_dof for ln in lanes)
    couplings = _merge_couplings([ln.inputs.coupling_rows for ln in lanes])
    values = np.array([lane_slots(ln.inputs, n_dof, couplings) for ln in lanes])
    n_base = int(first.case.model["shaft"]["n_points"])
    # a family of one reads every coefficient per lane: one compiled kernel per structure,
    # not one per set of values (tests and single runs change the model freely)
    baked = bake and len(lanes) > 1
    region = _absorber_region(n_base, n, n_dof, len(couplings)) if baked else None
    slots = []
    for index in range(values.shape[1]):
        column = values[:, index]
        if baked and index not in region and bool(np.all(column == column[0])):
            slots.append(("c", float(column[0])))
        else:
            slots.append(("l",))
    return kernel.Spec(float32=float32, lanes=width, n_points=n, n_dof=n_dof, integer_moments=bool(first.time_base[1]),
                       division=division if not float32 or division != "reciprocal" else "exact",
                       shared_force=len({float(ln.inputs.speed) for ln in lanes}) == 1,
                       piston_points=pistons(first)[0], couplings=couplings,
                       slots=tuple(slots))


def chunks(members: list, width: int) -> list[list]:
    """``members`` (in order) in the fewest chunks of at most ``width``, of about equal size (so
    that no lane runs alone in a wide kernel when the group does not fill its last chunk)."""
    parts = -(-len(members) // width)
    return [members[k * len(members) // parts:(k + 1) * len(members) // parts] for k in range(parts)]


def lane_order(lane: Lane, inputs) -> tuple:
    """Sort key of a lane in its group: speed [rev/min], then the last step of its windows, so
    that lanes of one speed share the forces and lanes of one batch end together."""
    return (float(lane.inputs.speed), max(inputs[m].window[4] for m in lane.members))


def plan(cases, initial_positions=None, *, lanes=None, mix="pad", division="exact", bake=True, spec=None):
    """Group cases into lanes and batches (see the module docstring).

    ``lanes``: lane count of every batch (one of :data:`LANE_COUNTS`), default
    :func:`lane_width` of the largest group of a family. ``mix``: ``"pad"`` or ``"structure"``
    (:func:`family_key`). ``division``: ``"exact"`` (bit-identical to the single-case kernel in
    both dtypes) or, float64 only, ``"reciprocal"``. ``bake``: share constant coefficients as
    compiled constants (True) or read every coefficient per lane. ``spec``: run every case in
    batches of this specification (:func:`family_spec` of a larger family, e.g. the workflow's
    plan: :mod:`thesis_repro.scheduling`); its lanes must hold the cases' lanes.
    Returns (batches, inputs per case).
    """
    trajectories, inputs = _trajectories(cases, initial_positions)
    families = OrderedDict()
    for lane in trajectories:
        families.setdefault(family_key(lane.inputs, mix), []).append(lane)
    batches = []
    for members in families.values():
        groups = OrderedDict()   # lanes of one batch share the time base (dt, switches, sampling, excitation)
        for lane in members:
            groups.setdefault(lane.inputs.time_base, []).append(lane)
        if spec is not None:
            item = members[0].inputs
            if (spec.float32, spec.integer_moments, spec.n_points, spec.piston_points) != (
                    bool(item.time_base[0]), bool(item.time_base[1]), item.n_points, pistons(item)[0]):
                raise ValueError(f"{item.case.design} at {item.case.rpm} rev/min does not run in kernels of "
                                 f"this specification ({kernel.spec_hash(spec)})")
            family = spec
        else:
            width = lane_width(bool(members[0].inputs.time_base[0]), max(map(len, groups.values())), lanes)
            family = family_spec(members, width, division=division, bake=bake)
        for group in groups.values():
            group.sort(key=lambda ln: lane_order(ln, inputs))
            for chunk in chunks(group, family.lanes):
                batches.append(Batch(spec=family, lanes=chunk, n_points=family.n_points, n_dof=family.n_dof,
                                     couplings=family.couplings))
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
    solver = first.case.solver
    settings = kernel.Settings(f(solver["dt"]), f(0.5), f(2), f(6), f(solver["t_start"]), f(60),
                               float(solver["dt"]), float(solver["t_start"]),
                               bool(first.case.switches["time_drift"]),
                               bool(first.case.switches["first_stage_zero_force"]),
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
    phases = pistons(first)[1]
    kernel.integrate(spec, buffer.copy(), group_of_lane, group_speed, phases, first.force_params, settings,
                     lane_limit2, [window._replace(max_steps=1) for window in windows], out_positions.copy(),
                     out_time.copy(), out_step.copy(), out_q.copy(), out_u.copy())
    COMPILE_SECONDS.append(wallclock.perf_counter() - compile_start)
    start = wallclock.perf_counter()
    status, recorded, steps, batch_steps = kernel.integrate(
        spec, buffer, group_of_lane, group_speed, phases, first.force_params, settings, lane_limit2,
        windows, out_positions, out_time, out_step, out_q, out_u)
    wall = (wallclock.perf_counter() - start) / len(batch.lanes)
    results = []
    row = 0
    for k, (window, member) in enumerate(zip(windows, owners, strict=False)):
        item = inputs[member]
        n_dof = item.n_dof
        rec = int(recorded[k])
        dt = float(item.case.solver["dt"])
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
