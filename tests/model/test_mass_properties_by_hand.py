"""Every absorber type's assembly (corrected fidelity) against mass properties computed by hand.

The expected values come from :mod:`helpers.hand_physics` (textbook formulas from each
design's dimensions, the roller's cavities summed one by one): nothing of the package's
geometry code is used for them. Measured agreement: 2e-16 relative or better (float64, the
same formulas in another order); the bound 1e-12 leaves room for the order of operations
only, while every mutation of a formula changes a value by far more than 1e-6.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from helpers import hand_physics as hand
from thesis_repro.model.absorbers import elastomer, flywheel, roller, theoretical_damper
from thesis_repro.model.crankshaft import build_crankshaft

REL = 1e-12
CORRECTED = {
    "flywheel": {"flywheel_integer_dimensions": False},
    "roller": {"roller_translation": "with_case", "roller_petroff_radius": "radius", "roller_properties": "consistent"},
    "elastomer": {"elastomer_joint": "elastomer_only", "elastomer_disk_moment": "beam",
                  "elastomer_ring_damping_sign": "dissipative", "elastomer_mu_precedence": False,
                  "elastomer_geometry": "exact"},
}
ROLLERS = ["roller_1", "roller_2", "roller_4", "roller_8"]


@pytest.fixture(scope="module")
def shaft(project_config):
    """The plain corrected crankshaft chain (float64, exact π)."""
    return build_crankshaft(project_config.model, np.float64, listing_pi=False)


def params_of(project_config, design, module, **change):
    entry = copy.deepcopy(project_config.design(design))
    return {**{k: entry[k] for k in module.PARAMETERS if k in entry}, **change}


def assert_rest_of_chain_untouched(chain, shaft):
    assert np.array_equal(chain.mass[:18], shaft.mass[:18])
    assert np.array_equal(chain.inertia[:18], shaft.inertia[:18])
    assert np.array_equal(chain.internal_damping[:17], shaft.internal_damping[:17])


# ------------------------------------------------------------------------------- flywheel

@pytest.mark.parametrize("design, bore", [("flywheel_1", None), ("flywheel_2", None), ("flywheel_3", None),
                                          ("flywheel_1", 3.0), ("flywheel_3", 5.5)])
def test_flywheel_disk_or_annulus(project_config, shaft, design, bore):
    """m = ρπ(OD² − ID²)L/4, J = m((OD² + ID²)/16 + L²/12); CD(18) = 2ζ√(3EI m/L³) from the new mass."""
    change = {} if bore is None else {"IDF": bore}
    params = params_of(project_config, design, flywheel, **change)
    chain = flywheel.assemble(shaft, params, CORRECTED["flywheel"], 3000).chain
    expected = hand.flywheel(params)
    assert chain.mass[18] == pytest.approx(expected["mass"], rel=REL)
    assert chain.inertia[18] == pytest.approx(expected["inertia"], rel=REL)
    assert chain.internal_damping[17] == pytest.approx(hand.internal_damper(expected["mass"]), rel=REL)
    assert_rest_of_chain_untouched(chain, shaft)


def test_the_plain_shaft_point_is_a_steel_cylinder(shaft):
    """Point 19 of the plain shaft (no web, no piston): the 2.25 in × 1.025 in cylinder."""
    mass, inertia = hand.shaft_point()
    assert shaft.mass[18] == pytest.approx(mass, rel=REL)
    assert shaft.inertia[18] == pytest.approx(inertia, rel=REL)
    assert shaft.bending_stiffness[0] == pytest.approx(hand.shaft_ei(), rel=REL)


# --------------------------------------------------------------------------------- roller

@pytest.mark.parametrize("design", ROLLERS)
def test_roller_case_tube_core_eccentricity_and_arm(project_config, shaft, design):
    """Case, rollers riding with it, the roller DOF, Petroff friction and the pendulum term."""
    params = params_of(project_config, design, roller)
    assembly = roller.assemble(shaft, params, CORRECTED["roller"], 4000)
    expected = hand.roller(params, 4000)
    chain = assembly.chain
    assert chain.mass[18] == pytest.approx(expected["point_mass"], rel=REL)
    assert chain.inertia[18] == pytest.approx(expected["point_inertia"], rel=REL)
    assert chain.internal_damping[17] == pytest.approx(hand.internal_damper(expected["point_mass"]), rel=REL)
    (roller_inertia,) = assembly.extra_inertia
    assert roller_inertia == pytest.approx(expected["roller_dof_inertia"], rel=REL)
    viscous, centrifugal = assembly.couplings
    assert (viscous.dof_a, viscous.dof_b) == (37, 38)           # θ19 and the roller angle
    assert viscous.coefficients[0] == pytest.approx(expected["friction"], rel=REL)
    assert (centrifugal.dof_a, centrifugal.dof_b) == (38, 38)
    assert centrifugal.coefficients[0] == pytest.approx(expected["centrifugal"], rel=REL)
    assert centrifugal.coefficients[1] == pytest.approx(expected["omega_squared"], rel=REL)
    assert_rest_of_chain_untouched(chain, shaft)


def test_roller_without_translation_keeps_only_the_case(project_config, shaft):
    """``roller_translation = missing``: point 19 is the cut case alone (mass and inertia)."""
    params = params_of(project_config, "roller_1", roller)
    switches = {**CORRECTED["roller"], "roller_translation": "missing"}
    chain = roller.assemble(shaft, params, switches, 4000).chain
    expected = hand.roller(params, 4000)
    assert chain.mass[18] == pytest.approx(expected["case_mass"], rel=REL)
    assert chain.inertia[18] == pytest.approx(expected["case_inertia"], rel=REL)


@pytest.mark.parametrize("n_rollers", [3, 6])
def test_roller_count_enters_every_sum(project_config, shaft, n_rollers):
    """3 or 6 cavities: the sums over the real cavity positions still agree (Σcos² = n/2 for n >= 3;
    two rollers are not axisymmetric: their Σcos² is 0 or 2 by the bending direction, n/2 only on average)."""
    params = params_of(project_config, "roller_2", roller, n_rollers=n_rollers, d=2.5)
    assembly = roller.assemble(shaft, params, CORRECTED["roller"], 2500)
    expected = hand.roller(params, 2500)
    assert assembly.chain.inertia[18] == pytest.approx(expected["point_inertia"], rel=REL)
    assert assembly.extra_inertia[0] == pytest.approx(expected["roller_dof_inertia"], rel=REL)
    assert assembly.couplings[1].coefficients[0] == pytest.approx(expected["centrifugal"], rel=REL)


# ------------------------------------------------------------------------------- elastomer

def voigt_torque(coupling, sin_difference, rate_difference):
    """Torque [lbf·in] of a Voigt coupling as base.COUPLING_VOIGT documents it: A'(G' r/h Δsinθ + μ r/h Δω)."""
    area, modulus, ratio, loss = coupling.coefficients
    return area * (modulus * ratio * sin_difference + loss * rate_difference)


@pytest.mark.parametrize("design", ["elastomer_1", "elastomer_2"])
def test_elastomer_disk_ring_and_layer(project_config, shaft, design):
    params = params_of(project_config, design, elastomer)
    assembly = elastomer.assemble(shaft, params, CORRECTED["elastomer"], 3000)
    expected = hand.elastomer(params, 3000)
    chain = assembly.chain
    assert chain.n_points == 19 and assembly.extra_dof_names == ("ring_rotation",)
    assert chain.mass[18] == pytest.approx(expected["disk_mass"] + expected["ring_mass"], rel=REL)
    assert chain.inertia[18] == pytest.approx(expected["disk_inertia"], rel=REL)
    assert assembly.extra_inertia[0] == pytest.approx(expected["ring_inertia"], rel=REL)
    centrifugal, layer = assembly.couplings
    assert (layer.dof_a, layer.dof_b) == (37, 38)                 # θ19 (disk) and the ring
    assert voigt_torque(layer, 1.0, 0.0) == pytest.approx(expected["stiffness"], rel=REL)
    assert voigt_torque(layer, 0.0, 1.0) == pytest.approx(expected["damping"], rel=REL)
    assert centrifugal.dof_a == 38
    assert centrifugal.coefficients[0] == pytest.approx(expected["centrifugal"], rel=REL)
    assert centrifugal.coefficients[1] == pytest.approx(expected["omega_squared"], rel=REL)
    assert_rest_of_chain_untouched(chain, shaft)


# ----------------------------------------------------------------------- theoretical damper

@pytest.mark.parametrize("mode, spring, damper", [("velocity", 0.0, 1.0), ("displacement", 1.0, 0.0),
                                                  ("none", 0.0, 0.0)])
def test_theoretical_damper_terms(shaft, mode, spring, damper):
    """bdamp = 30: rotational damper 30 lbf·in·s/rad always; translation per the switch."""
    chain = theoretical_damper.assemble(shaft, {"bdamp": 30.0}, {"bdamp_translation": mode}, 3000).chain
    assert chain.ground_rot_damping[18] == 30.0
    assert chain.ground_damping[18] - shaft.ground_damping[18] == 30.0 * damper
    assert chain.ground_stiffness[18] - shaft.ground_stiffness[18] == 30.0 * spring
    assert np.array_equal(chain.ground_rot_damping[:18], np.zeros(18))
    assert np.array_equal(chain.ground_damping[:18], shaft.ground_damping[:18])
