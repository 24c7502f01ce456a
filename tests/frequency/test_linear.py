"""The linear model describes the very machine the RK4 kernel integrates.

The kernel exposes no acceleration function, only whole RK4 steps. For a linear system
x' = A x one RK4 step maps x to x + h Φ(hA) x with Φ(z) = 1 + z/2 + z²/6 + z³/24, so a kernel
step equals an RK4 step of M⁻¹(−K q − C u) for random states (positions alone, rates alone,
both) exactly when the two A agree: the guarantee that the models can never differ.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import thesis_repro.frequency.linear
from helpers.beam import SPAN, second_moment_of_area, uniform_beam_case
from thesis_repro.frequency.linear import (
    check_speed_family,
    element_load_matrix,
    from_kernel_inputs,
    linear_model,
    models_by_speed,
    speed_family,
)
from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_SPRING,
    COUPLING_VISCOUS,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
)
from thesis_repro.solver import kernel
from thesis_repro.solver.batch import lane_slots
from thesis_repro.solver.inputs import kernel_inputs

TOLERANCE = 1e-12  # relative; measured agreement is 1e-16 … 1e-15


def kernel_step(inputs, q, u):
    """One RK4 step of the kernel (the batch of one of the case's structure) from (q, u), with
    the piston forces off (zero torque)."""
    couplings = inputs.coupling_rows
    count = kernel.coefficient_count(inputs.n_points, inputs.n_dof, len(couplings))
    spec = kernel.Spec(float32=inputs.dtype == np.float32, lanes=1, n_points=inputs.n_points, n_dof=inputs.n_dof,
                       integer_moments=bool(inputs.case.switches["integer_moments"]), division="exact",
                       shared_force=True, piston_points=tuple(int(p) for p in inputs.piston_points),
                       couplings=couplings, slots=(("l",),) * count)  # as a batch of one: every value per lane
    buffer = kernel.new_buffer(spec)
    kernel.fill_lane(spec, buffer, 0, lane_slots(inputs, inputs.n_dof, couplings), q, u)
    solver = inputs.case.solver
    settings = kernel.Settings(solver["dt"], 0.5, 2.0, 6.0, solver["t_start"], 60.0, solver["dt"], solver["t_start"],
                               False, False, 1, 0)
    no_force = inputs.force_params._replace(max_torque=0.0, small_force=0.0)
    n_dof = q.shape[0]
    out_q, out_u = np.zeros((1, n_dof)), np.zeros((1, n_dof))
    kernel.integrate(spec, buffer, np.zeros(1, np.int64), np.array([float(inputs.speed)]), inputs.phases, no_force,
                     settings, np.array([np.inf]), [kernel.Window(0, -1.0, 1e9, 0, 1, 1)], np.zeros((1, n_dof)),
                     np.zeros(1), np.zeros(1, np.int64), out_q, out_u)
    return out_q[0], out_u[0]


def linear_step(model, q, u, h):
    """The same RK4 step (kernel's stage and summation order) of q' = u, u' = M⁻¹(−Kq − Cu)."""
    def rates(q, u):
        return u, model.accelerations(q, u)
    k1 = rates(q, u)
    k2 = rates(q + h / 2 * k1[0], u + h / 2 * k1[1])
    k3 = rates(q + h / 2 * k2[0], u + h / 2 * k2[1])
    k4 = rates(q + h * k3[0], u + h * k3[1])
    return tuple(x + h * (a + d + 2 * (c + b)) / 6 for x, a, b, c, d in zip((q, u), k1, k2, k3, k4, strict=True))


def step_mismatch(inputs, model, rng):
    """Largest relative difference of the position and rate increments over three random states."""
    n = model.n_dof
    states = [(1e-6 * rng.standard_normal(n), np.zeros(n)),
              (np.zeros(n), 1e-3 * rng.standard_normal(n)),
              (1e-6 * rng.standard_normal(n), 1e-2 * rng.standard_normal(n))]
    worst = 0.0
    for q0, u0 in states:
        qk, uk = kernel_step(inputs, q0, u0)
        ql, ul = linear_step(model, q0, u0, inputs.case.solver["dt"])
        for kernel_value, linear_value, start in ((qk, ql, q0), (uk, ul, u0)):
            increment = linear_value - start
            worst = max(worst, np.max(np.abs((kernel_value - start) - increment)) / np.max(np.abs(increment)))
    return worst


def test_kernel_and_linear_model_take_the_same_step_for_every_design(project_config, make_case):
    rng = np.random.default_rng(7)
    for design in sorted(project_config.design_table):
        case = make_case(design, 3000, "corrected")
        inputs, _ = kernel_inputs(case)
        mismatch = step_mismatch(inputs, linear_model(case), rng)
        assert mismatch < TOLERANCE, f"{design}: kernel and linear model differ by {mismatch:.2e}"


def test_every_coupling_kind_is_linearised_as_the_kernel_applies_it(make_case):
    """Voigt (both sign conventions), the cross-DOF damper and the linear spring, attached to the
    free-end chain."""
    case = make_case("free_end", 3000, "corrected")
    inputs, assembly = kernel_inputs(case)
    n = assembly.chain.n_points
    theta18, theta19, y17, y18, y19 = 2 * n - 2, 2 * n - 1, n - 3, n - 2, n - 1
    inputs = inputs._replace(couplings=np.array([[COUPLING_VOIGT, theta19, theta18, -1],
                                    [COUPLING_VOIGT_LISTING, theta18, theta19, -1],
                                    [COUPLING_DAMPER_FORCE, y19, y18, y17],
                                    [COUPLING_VISCOUS, theta19, theta18, -1],
                                    [COUPLING_CENTRIFUGAL, theta19, theta19, -1],
                                    [COUPLING_SPRING, theta19, theta18, -1]], dtype=np.int64))
    inputs = inputs._replace(coef=np.array([[2.0, 3.0e4, 1.5, 40.0], [1.0, 2.0e4, 0.7, 10.0], [5.0, 0, 0, 0],
                               [3.0, 0, 0, 0], [1e-3, 1e5, 0, 0], [4.0e5, 0, 0, 0]]))
    names = tuple(f"dof{d}" for d in range(inputs.dof_inertia.shape[0]))
    mismatch = step_mismatch(inputs, from_kernel_inputs(inputs, names), np.random.default_rng(3))
    assert mismatch < TOLERANCE


def test_the_spring_coupling_acts_on_both_dofs_with_opposite_signs(make_case):
    """A torsional spring k (θ19 − θ_ring) to an extra ring DOF: the kernel's step equals the linear
    model's; the same model without the spring (negative control) misses it by orders of magnitude."""
    case = make_case("free_end", 3000, "corrected")
    inputs, assembly = kernel_inputs(case)
    n = assembly.chain.n_points
    theta19, ring = 2 * n - 1, 2 * n
    inputs = inputs._replace(dof_inertia=np.append(inputs.dof_inertia, 0.05),
                             couplings=np.array([[COUPLING_SPRING, theta19, ring, -1]], dtype=np.int64),
                             coef=np.array([[2.0e5, 0, 0, 0]]))
    names = tuple(f"dof{d}" for d in range(inputs.dof_inertia.shape[0]))
    model = from_kernel_inputs(inputs, names)
    assert model.stiffness[ring, ring] == 2.0e5 and model.stiffness[ring, theta19] == -2.0e5
    assert step_mismatch(inputs, model, np.random.default_rng(11)) < TOLERANCE
    without = from_kernel_inputs(inputs._replace(coef=np.zeros((1, 4))), names)
    assert step_mismatch(inputs, without, np.random.default_rng(11)) > 1000 * TOLERANCE


@pytest.mark.parametrize("entry", ["bearing_damper", "inter_point_damper", "stiffness"])
def test_the_comparison_sees_a_one_in_a_million_change(make_case, entry):
    """The step test can fail: perturbing one small entry by 1e-6 breaks it by orders of magnitude."""
    case = make_case("free_end", 3000, "corrected")
    inputs, _ = kernel_inputs(case)
    model = linear_model(case)
    damping, stiffness = model.damping.copy(), model.stiffness.copy()
    if entry == "bearing_damper":
        damping[1, 1] *= 1 + 1e-6      # c_y = 0.05 lbf·s/in at point 2, the smallest damper
    elif entry == "inter_point_damper":
        damping[3, 4] *= 1 + 1e-6
    else:
        stiffness[20, 20] *= 1 + 1e-6
    changed = dataclasses.replace(model, damping=damping, stiffness=stiffness)
    assert step_mismatch(inputs, changed, np.random.default_rng(5)) > 1000 * TOLERANCE


def test_element_matrix_is_the_euler_bernoulli_beam_element():
    """Eqs. (7)-(8) in flexibility form equal the textbook stiffness 2EI/L³ [[6, 3L, ...]]."""
    length, ei = 1.025, 3e7 * second_moment_of_area()
    flex_c, flex_g, flex_p = length ** 3 / (3 * ei), length / ei, length ** 2 / (2 * ei)
    loads = element_load_matrix(length, flex_c, flex_g, flex_p, 1.0, 1.0)
    ell = length
    textbook = ei / ell ** 3 * np.array([  # order (y_j, y_{j+1}, θ_j, θ_{j+1})
        [12, -12, 6 * ell, 6 * ell],
        [-12, 12, -6 * ell, -6 * ell],
        [6 * ell, -6 * ell, 4 * ell ** 2, 2 * ell ** 2],
        [6 * ell, -6 * ell, 2 * ell ** 2, 4 * ell ** 2]])
    np.testing.assert_allclose(-loads, textbook, rtol=1e-12, atol=1e-12 * np.abs(textbook).max())


def test_static_deflection_of_the_centre_loaded_beam(make_case):
    """K q = f for the thesis's static test: F l³/(48 EI) = 0.003466 in at the centre point."""
    force = 1000.0
    model = linear_model(uniform_beam_case(make_case, static_force=force))
    deflection = np.linalg.solve(model.stiffness, model.constant_load)[9]
    expected = force * SPAN ** 3 / (48 * 3e7 * second_moment_of_area())
    # exact for nodal loads, up to the end springs' compliance F/(2 k) = 5e-7 in
    assert deflection == pytest.approx(expected, rel=2e-4)


def test_thesis_fidelity_is_refused_naming_the_switch(make_case):
    with pytest.raises(ValueError, match="integer_moments"):
        linear_model(make_case("free_end", 3000, "thesis"))
    case = make_case("free_end", 3000, "corrected")
    case.switches["float32"] = True
    with pytest.raises(ValueError, match="float32"):
        linear_model(case)


def test_unknown_coupling_kind_is_refused(make_case):
    inputs, _ = kernel_inputs(make_case("free_end", 3000, "corrected"))
    inputs = inputs._replace(couplings=np.array([[99, 0, 1, -1]], dtype=np.int64))
    inputs = inputs._replace(coef=np.zeros((1, 4)))
    names = tuple(f"dof{d}" for d in range(inputs.dof_inertia.shape[0]))
    with pytest.raises(ValueError, match="kind 99"):
        from_kernel_inputs(inputs, names)


def test_piston_forces_act_along_minus_y_at_the_piston_points(make_case):
    model = linear_model(make_case("free_end", 3000, "corrected"))
    rows, columns = np.nonzero(model.piston_load)
    assert sorted(rows + 1) == [4, 8, 12, 16]  # mass points of the pistons
    assert np.all(model.piston_load[rows, columns] == -1.0)
    assert math.isclose(np.abs(model.piston_phases).max(), 3 * math.pi)  # the text's 4-1-3-2 phases


SHIPPED_DESIGNS = ("free_end", "ideal_10", "flywheel_2", "roller_1", "roller_7", "elastomer_1", "elastomer_2")


@pytest.mark.parametrize("design", SHIPPED_DESIGNS)
def test_speed_family_is_the_linear_model_at_every_speed(make_case, design):
    """One assembly, the Ω² entry updated: bit for bit the model built at each speed."""
    case = make_case(design, 1500, "corrected")
    family = speed_family(case)
    assert family.speed_dependent == design.startswith(("roller", "elastomer"))
    for rpm in (1500.0, 2210.0, 4000.0, 6000.0):
        assert check_speed_family(family, case, rpm)
        assert np.array_equal(family.at(rpm).stiffness, linear_model(make_case(design, rpm, "corrected")).stiffness)


def test_a_family_that_is_not_the_model_is_not_taken(make_case, monkeypatch):
    """Negative controls: a family one ulp off in its centrifugal coefficient, or checked against
    another machine, fails the check; a family whose Ω² rounds otherwise than the absorber's is
    not used by models_by_speed, which then builds each speed afresh."""
    case = make_case("roller_1", 1500, "corrected")
    family = speed_family(case)
    off = dataclasses.replace(family, coefficients=np.nextafter(family.coefficients, np.inf))
    assert check_speed_family(family, case, 6000.0)
    assert not check_speed_family(off, case, 6000.0)
    other = dataclasses.replace(case, absorber={**case.absorber, "viscous": 1e-4})
    assert not check_speed_family(family, other, 6000.0)
    exact = thesis_repro.frequency.linear.centrifugal_speed_squared
    monkeypatch.setattr(thesis_repro.frequency.linear, "centrifugal_speed_squared",
                        lambda rpm: exact(rpm) * (1 + 1e-15))
    model_at = models_by_speed(case, 6000.0)
    assert not check_speed_family(speed_family(case), case, 6000.0)
    assert np.array_equal(model_at(3000.0).stiffness, linear_model(make_case("roller_1", 3000, "corrected")).stiffness)
