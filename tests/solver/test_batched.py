"""Lanes of a batch are the single-case run bit for bit, lane by lane.

Every comparison is against :func:`thesis_repro.solver.simulate.simulate`, the batch of one,
which reads every coefficient per lane and is checked against the original program's output
(tests/solver/test_reference.py); a batch of several lanes bakes the coefficients its lanes
share into the compiled code, pads mixed structures and shares the forces of one speed —
different code, the same numbers: positions, listing time and step arrays bit for bit
(compared as integers), status and step count equal. Most runs are short (a few thousand
steps); the two tests marked ``slow`` run the thesis's 150 revolutions. A fresh machine
compiles each kernel specialisation once (~30 s each); later runs load them from the cache.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.errors import DivergenceError
from thesis_repro.solver import batch, kernel
from thesis_repro.solver.inputs import kernel_inputs
from thesis_repro.solver.simulate import simulate as simulate_single
from thesis_repro.solver.simulate import simulate_many


@pytest.fixture(scope="module")
def config():
    return load_config()


def short(config, design, rpm, fidelity, samples=12, **solver):
    """A short case: thesis windows start at T > 0.0005 s, corrected ones end after 1 revolution."""
    case = copy.deepcopy(case_config(config, design, rpm, fidelity))
    if case.solver["window"] == "after_skip":
        case.solver["t_skip"] = 0.0005
    else:
        case.solver["revolutions"] = 1
    case.solver["n_samples"] = samples
    case.solver.update(solver)
    return case


def single(case):
    """The batch of one: (status, n_steps, result or None)."""
    try:
        result = simulate_single(case)
    except DivergenceError as error:
        return "diverged", error.step, None
    return result.status, result.n_steps, result


def bits(array):
    array = np.ascontiguousarray(array)
    return array.view(np.uint32 if array.dtype.itemsize == 4 else np.uint64)


def assert_same(batched, case):
    status, steps, reference = single(case)
    assert batched.status == status, (case.design, case.rpm, batched.status, status)
    assert batched.n_steps == steps, (case.design, case.rpm, batched.n_steps, steps)
    if reference is not None:
        assert batched.positions.dtype == reference.positions.dtype
        assert batched.positions.shape == reference.positions.shape
        assert np.array_equal(bits(batched.positions), bits(reference.positions))
        assert np.array_equal(bits(batched.listing_time), bits(reference.listing_time))
        assert np.array_equal(batched.step, reference.step)
        assert batched.extra_dof_names == reference.extra_dof_names
        assert batched.n_points == reference.n_points


@pytest.mark.parametrize("fidelity", ["thesis", "corrected"])
def test_mixed_batch_of_every_design_type_and_speed(config, fidelity):
    """One padded batch mixing designs of every type (19-point chains) and speeds, plus a
    lane whose run ends before its window fills (window_incomplete)."""
    designs = ["free_end", "ideal_10", "flywheel_2", "roller_1", "roller_8", "ideal_100"]
    if fidelity == "corrected":
        designs += ["elastomer_1"]      # corrected: 19 points and a ring DOF, padded in
    speeds = [4000, 1500, 2500, 6000, 3000, 5000, 4500]
    cases = [short(config, d, rpm, fidelity) for d, rpm in zip(designs, speeds, strict=False)]
    incomplete = short(config, "flywheel_1", 2000, fidelity, samples=50)
    incomplete.solver["revolutions"] = 0.05 if fidelity == "thesis" else 0.3   # ends before 50 samples
    if fidelity == "corrected":
        incomplete.solver["window"] = "after_skip"
        incomplete.solver["t_skip"] = 0.0
    cases.append(incomplete)
    batches, _ = batch.plan(cases, lanes=8)
    assert len(batches) == 1 and not batches[0].spec.shared_force
    results = simulate_many(cases, lanes=8)
    assert results[-1].status == "window_incomplete"
    for case, result in zip(cases, results, strict=False):
        assert_same(result, case)


def test_lanes_sharing_the_speed(config):
    """Lanes of one speed share the piston forces (computed once per stage)."""
    cases = [short(config, d, 3000, "thesis") for d in ("free_end", "ideal_1", "flywheel_1", "roller_2")]
    batches, _ = batch.plan(cases, lanes=8)
    assert batches[0].spec.shared_force
    for case, result in zip(cases, simulate_many(cases, lanes=8), strict=False):
        assert_same(result, case)


@pytest.mark.parametrize("fidelity", ["thesis", "corrected"])
def test_elastomer(config, fidelity):
    """The elastomer: thesis = a 20th chain point (its own structure), which diverges within
    tens of steps; every lane reports its divergence step like the single-case run."""
    cases = [short(config, "elastomer_1", rpm, fidelity) for rpm in (1500, 4000, 6000)]
    cases.append(short(config, "elastomer_2", 3000, fidelity))
    results = simulate_many(cases, lanes=8)
    if fidelity == "thesis":
        assert all(r.status == "diverged" and r.n_steps < 100 for r in results)
    for case, result in zip(cases, results, strict=False):
        assert_same(result, case)


def test_a_diverging_lane_does_not_stop_the_others(config):
    """A lane beyond its amplitude limit is reported diverged at its step; the others run on."""
    cases = [short(config, d, rpm, "thesis", samples=15) for d, rpm in
             (("free_end", 4000), ("ideal_10", 3000), ("roller_1", 5000))]
    cases[1].solver["amplitude_limit"] = 1e-5    # trips after a few hundred steps
    results = simulate_many(cases, lanes=8)
    assert results[1].status == "diverged" and 0 < results[1].n_steps < results[0].n_steps
    assert results[0].status == results[2].status == "ok"
    for case, result in zip(cases, results, strict=False):
        assert_same(result, case)
    with pytest.raises(DivergenceError) as info:
        simulate_single(cases[1])
    assert info.value.step == results[1].n_steps


@pytest.mark.parametrize("fidelity", ["thesis", "corrected"])
def test_final_state_of_a_lane_is_that_of_its_single_run(config, fidelity):
    """The state when a window finishes, from a lane of an 8-lane batch and from the batch of one."""
    case = short(config, "ideal_10", 3500, fidelity, samples=10)
    alone = simulate_single(case)
    among = simulate_many([short(config, "free_end", 3500, fidelity, samples=7), case], lanes=8)[1]
    assert_same(among, case)
    assert np.array_equal(bits(among.final_positions), bits(alone.final_positions))
    assert np.array_equal(bits(among.final_rates), bits(alone.final_rates))


def test_initial_positions(config):
    """A deformed initial state (simulate's initial_positions) is honoured per lane."""
    case = short(config, "free_end", 4000, "thesis", samples=5)
    n_dof = kernel_inputs(case)[0].n_dof
    initial = np.linspace(-1e-4, 1e-4, n_dof)
    initial[3] = -0.0
    alone = simulate_single(case, initial_positions=initial)
    lanes = simulate_many([case, case], initial_positions=[None, initial], lanes=8)
    assert np.array_equal(bits(lanes[1].positions), bits(alone.positions))
    assert not np.array_equal(bits(lanes[0].positions), bits(alone.positions))  # the other lane starts at rest


def test_one_trajectory_many_windows(config):
    """Cases differing only in t_skip (thesis) share one lane; each window equals its own run."""
    base = short(config, "free_end", 4000, "thesis", samples=10)
    cases = []
    for t_skip in (0.0005, 0.001, 0.0015):
        case = copy.deepcopy(base)
        case.solver["t_skip"] = t_skip
        cases.append(case)
    other = copy.deepcopy(base)
    other.solver.update(window="before_end", revolutions=0.3)   # another window kind, same trajectory
    cases.append(other)
    batches, _ = batch.plan(cases, lanes=1)
    assert len(batches) == 1 and len(batches[0].lanes) == 1 and len(batches[0].lanes[0].members) == 4
    for case, result in zip(cases, simulate_many(cases, lanes=1), strict=False):
        assert_same(result, case)


def test_corrected_windows_of_one_trajectory(config):
    """Corrected: before_end windows of 1 and 2 revolutions and an after_skip window, one lane."""
    base = short(config, "roller_1", 3000, "corrected", samples=8)
    cases = [copy.deepcopy(base) for _ in range(3)]
    cases[1].solver["revolutions"] = 2
    cases[2].solver.update(window="after_skip", t_skip=0.01)
    batches, _ = batch.plan(cases, lanes=1)
    assert len(batches[0].lanes) == 1
    for case, result in zip(cases, simulate_many(cases, lanes=1), strict=False):
        assert_same(result, case)


def test_no_fma_contraction_in_float32(config):
    """The float32 source never calls the explicit FMA (only float64 exact division does)."""
    cases = [short(config, "roller_1", 3000, "thesis")]
    batches, _ = batch.plan(cases, lanes=8)
    source = kernel.generate_source(batches[0].spec)
    body = source[source.index("def run("):]
    assert "_div(" not in body and "_fma(" not in body


@pytest.mark.slow
def test_full_length_thesis_batch(config):
    """150 revolutions (1.5-6 M steps), default windows: a mixed batch equal lane by lane,
    the free end and ideal_100 lanes also being the Fortran reference runs."""
    cases = [copy.deepcopy(case_config(config, d, rpm, "thesis")) for d, rpm in
             (("free_end", 4000), ("ideal_100", 1500), ("roller_1", 6000), ("flywheel_2", 5000))]
    results = simulate_many(cases, lanes=8)
    for case, result in zip(cases, results, strict=False):
        assert result.positions.shape[0] > 0
        assert_same(result, case)


@pytest.mark.slow
def test_full_length_three_windows(config):
    """t_skip 0.7 / 0.8 / 0.9 s of one thesis trajectory in one run, each equal to its own run."""
    cases = []
    for t_skip in (0.7, 0.8, 0.9):
        case = copy.deepcopy(case_config(config, "ideal_10", 4000, "thesis"))
        case.solver["t_skip"] = t_skip
        cases.append(case)
    results = simulate_many(cases, lanes=1)
    for case, result in zip(cases, results, strict=False):
        assert result.status == "ok" and result.positions.shape == (4096, 38)
        assert_same(result, case)


def test_exact_division_rewrites(config):
    """float32: RN32(RN64(x * RN64(1/c))) == x / c; float64: the FMA-corrected quotient
    (Markstein) == x / c; for the kernel's divisors and random x over many binades."""
    from numba import njit

    @njit(error_model="numpy")
    def markstein(x, c, r, out):
        for i in range(x.shape[0]):
            q = x[i] * r
            out[i] = kernel._fma(kernel._fma(-q, c, x[i]), r, q)

    rng = np.random.default_rng(1997)
    for fidelity, dtype in (("thesis", np.float32), ("corrected", np.float64)):
        inputs, _ = kernel_inputs(case_config(config, "roller_1", 3000, fidelity))
        divisors = np.unique(np.concatenate([inputs.chain[kernel.DEMM, :-1], inputs.dof_inertia, [6.0]]).astype(dtype))
        for c in divisors:
            x = (rng.standard_normal(200_000) * np.exp2(rng.integers(-60, 60, 200_000))).astype(dtype)
            exact = x / c
            r = np.float64(1.0) / np.float64(c)
            if dtype is np.float32:
                ours = (x.astype(np.float64) * r).astype(np.float32)
            else:
                ours = np.empty_like(x)
                markstein(x, c, r, ours)
            assert np.array_equal(bits(ours), bits(exact)), (fidelity, c)
