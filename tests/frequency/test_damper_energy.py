"""Every damper of the corrected model, by the energy it dissipates over one cycle of a prescribed motion.

For q(t) = X sin(ω t) the dampers of M q'' + C q' + K q = f dissipate W = π ω Xᵀ C X per cycle
[lbf·in]. Each prescribed motion below stretches a known set of dampers only, whose sizes are
computed by hand (:mod:`helpers.hand_physics`, the design's dimensions): the five bearings'
0.05 lbf·s/in, the shaft's CD(18) = 2ζ√(3EI m19/L³), bdamp, the roller's Petroff film and the
elastomer's loss modulus. A damper missing, doubled or misplaced changes W by its own size.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import hand_physics as hand
from thesis_repro.frequency.linear import linear_model

OMEGA = 2 * math.pi * 300.0   # rad/s; W/(π ω) does not depend on it, W does
BEARINGS = 5 * 0.05           # lbf·s/in, model.yaml


def dissipated(model, motion):
    """W = π ω Xᵀ C X [lbf·in] for the prescribed amplitudes ``motion`` {dof index: amplitude}."""
    x = np.zeros(model.n_dof)
    for dof, amplitude in motion.items():
        x[dof] = amplitude
    return math.pi * OMEGA * x @ model.damping @ x


def rear_point_mass(project_config, design):
    entry = project_config.design(design)
    kind = entry["type"]
    if kind == "roller":
        return hand.roller(entry, 3000)["point_mass"]
    if kind == "elastomer":
        e = hand.elastomer(entry, 3000)
        return e["disk_mass"] + e["ring_mass"]
    return hand.shaft_point()[0]


def rear_rotation_damper(project_config, design):
    """The damper [lbf·in·s/rad] that θ19 moving alone (extra DOF at rest) stretches."""
    entry = project_config.design(design)
    if entry["type"] == "roller":
        return hand.roller(entry, 3000)["friction"]
    if entry["type"] == "elastomer":
        return hand.elastomer(entry, 3000)["damping"]
    return entry["bdamp"]


DESIGNS = ["free_end", "ideal_10", "ideal_100", "roller_1", "roller_4", "elastomer_1"]


@pytest.mark.parametrize("design", DESIGNS)
def test_rigid_translation_stretches_the_bearings_and_bdamp(project_config, make_case, design):
    """Every point moves by 1 in together: only the ground dampers work (no inter-point damper)."""
    model = linear_model(make_case(design, 3000, "corrected"))
    entry = project_config.design(design)
    expected = BEARINGS + entry.get("bdamp", 0.0)
    assert dissipated(model, {p: 1.0 for p in range(19)}) == pytest.approx(math.pi * OMEGA * expected, rel=1e-12)


@pytest.mark.parametrize("design", DESIGNS)
def test_rear_point_alone_stretches_cd18(project_config, make_case, design):
    """y19 alone (0.001 in): CD(18), computed from the rear point's mass, plus bdamp."""
    model = linear_model(make_case(design, 3000, "corrected"))
    entry = project_config.design(design)
    expected = hand.internal_damper(rear_point_mass(project_config, design)) + entry.get("bdamp", 0.0)
    assert dissipated(model, {18: 1e-3}) == pytest.approx(math.pi * OMEGA * expected * 1e-6, rel=1e-12)


@pytest.mark.parametrize("design", DESIGNS)
def test_rear_rotation_alone_stretches_the_absorber_damper(project_config, make_case, design):
    """θ19 alone (0.01 rad): the roller's film, the elastomer's loss or bdamp; nothing for the free end."""
    model = linear_model(make_case(design, 3000, "corrected"))
    expected = rear_rotation_damper(project_config, design)
    assert dissipated(model, {37: 0.01}) == pytest.approx(math.pi * OMEGA * expected * 1e-4, rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("design", ["roller_1", "elastomer_1"])
def test_absorber_moving_with_the_case_dissipates_nothing(make_case, design):
    """θ19 and the extra DOF together: the film or layer is not sheared."""
    model = linear_model(make_case(design, 3000, "corrected"))
    assert dissipated(model, {37: 0.01, 38: 0.01}) == pytest.approx(0.0, abs=1e-18)
    assert dissipated(model, {38: 0.01}) > 0
