"""The viscous roller damper: listing properties, Table 7, validation, the corrected model."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from helpers import assert_design_rejected
from thesis_repro.config.loader import validate_design
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers import roller
from thesis_repro.model.absorbers.base import COUPLING_CENTRIFUGAL, COUPLING_VISCOUS
from thesis_repro.model.crankshaft import build_crankshaft
from thesis_repro.reproduction.published import load_published
from thesis_repro.solver.inputs import kernel_inputs
from thesis_repro.solver.simulate import simulate
from thesis_repro.spectral import case_statistics
from thesis_repro.storage.netcdf import result_dataset

LISTING = {"roller_translation": "missing", "roller_petroff_radius": "diameter", "roller_properties": "listing"}
CORRECTED = {"roller_translation": "with_case", "roller_petroff_radius": "radius", "roller_properties": "consistent"}


def roller_params(project_config, name="roller_1", **change):
    design = copy.deepcopy(project_config.design(name))
    return {**{k: design[k] for k in roller.PARAMETERS if k in design}, **change}


def test_listing_properties_are_those_of_the_fortran_program(make_case):
    """Roller 1 at 4000 RPM. Expected: Mass(19), II(19), Mass(20), II(20), omega as printed
    (list-directed, 9 digits = the float32 exactly) by the listing's property block built with
    gfortran, REAL*4."""
    inputs, assembly = kernel_inputs(make_case("roller_1", 4000, "thesis"))
    chain, f = assembly.chain, np.float32
    assert chain.mass[18] == f("4.04500067E-02")
    assert chain.inertia[18] == f("4.12637740E-02")
    assert assembly.extra_inertia == (f("7.90581689E-05"),)
    assert inputs.dof_inertia[-1] == f("7.90581689E-05")
    viscous, centrifugal = assembly.couplings
    assert (viscous.kind, viscous.dof_a, viscous.dof_b) == (COUPLING_VISCOUS, 37, 38)  # θ19 = Y(75), θR = Y(77)
    assert (centrifugal.kind, centrifugal.dof_a) == (COUPLING_CENTRIFUGAL, 38)
    omega = f("418.878693")
    assert centrifugal.coefficients[1] == omega * omega
    # (viscous/clearen)*2*pi*Lr*ODR**3 and 2*excent*arm*Mass(20), left to right in float32
    pi, odr = f(3.14159), f(0.748)
    clearen, excent, arm = f("9.99987125E-04"), f("0.290935487"), f("7.37300014")
    assert viscous.coefficients[0] == f(145e-6) / clearen * 2 * pi * f(4) * (odr * odr * odr)
    assert centrifugal.coefficients[0] == 2 * excent * arm * f("7.39605865E-04")


@pytest.mark.parametrize("rpm", [1500, 4000])
def test_roller_1_reproduces_table_7(make_case, rpm):
    """Roller 1 (castor oil, 0.001 in) with the listing's skip restored at T_skip = 0.7 s."""
    case = make_case("roller_1", rpm, "thesis")
    assert case.solver["t_skip"] == 0.7
    result = simulate(case)
    assert result.status == "ok"
    ours = case_statistics(result_dataset(result, case))
    published = {f"{c.statistic}_{c.point}": c.value for c in load_published()
                 if c.table == 7 and c.design == "roller_1" and c.rpm == rpm}
    assert len(published) == 4
    for key, value in published.items():
        assert ours[key] == pytest.approx(value, rel=3e-5), key  # measured: 1.4e-5 (1500 rev/min, sum_10)


def test_corrected_roller_run_is_finite_and_plausible(make_case):
    thesis = simulate(make_case("roller_1", 4000, "thesis"))
    case = make_case("roller_1", 4000, "corrected")
    result = simulate(case)
    assert result.status == "ok" and result.extra_dof_names == ("roller",)
    assert np.all(np.isfinite(result.positions))
    # Small deflections, about twice the listing's (the corrected case carries the rollers' mass
    # and its film is 1/8 as stiff): measured std ratios 1.90 (y19) and 2.15 (θ19) at 4000 rev/min.
    # The physics of the corrected roller is checked independently in test_mass_properties_by_hand
    # and test_small_systems_by_hand; these bounds pin the scale of the full run.
    for ours, listing, measured in ((result.displacement[:, 18], thesis.displacement[:, 18], 1.90),
                                    (result.rotation[:, 18], thesis.rotation[:, 18], 2.15)):
        assert np.std(ours) / np.std(listing) == pytest.approx(measured, rel=0.1)
    assert np.max(np.abs(result.displacement)) == pytest.approx(3.23e-3, rel=0.1)  # in, measured 3.228e-3
    relative = result.positions[:, 38] - result.rotation[:, 18]
    assert np.max(np.abs(relative)) == pytest.approx(5.73e-4, rel=0.1)  # rad: the roller slips in its film
    stats = case_statistics(result_dataset(result, case))
    assert all(np.isfinite(v) and v > 0 for v in stats.values())


def test_corrected_roller_filling_its_cavity_restores_the_solid_disk(project_config):
    """ODR → ODC, IDR = 0: case + rollers have the mass and inertia of the uncut disk."""
    crankshaft = build_crankshaft(project_config.model, np.float64, listing_pi=False)
    odc = 0.75
    odr = odc * (1 - 1e-12)
    params = roller_params(project_config, ODR=odr, tube_wall=odr / 2)
    assembly = roller.assemble(crankshaft, params, CORRECTED, 4000)
    rho, pi = crankshaft.mass_density, crankshaft.pi
    disk_mass = rho * pi / 4 * params["ODF"] ** 2 * params["Lf"]
    disk_inertia = disk_mass * (3 * params["ODF"] ** 2 / 4 + params["Lf"] ** 2) / 12
    assert assembly.chain.mass[18] == pytest.approx(disk_mass, rel=1e-9)
    assert assembly.chain.inertia[18] + assembly.extra_inertia[0] == pytest.approx(disk_inertia, rel=1e-9)
    assert assembly.couplings[1].coefficients[0] == 0  # no bore, no eccentric mass


def test_corrected_roller_translation_carries_the_rollers(project_config):
    crankshaft = build_crankshaft(project_config.model, np.float64, listing_pi=False)
    params = roller_params(project_config)
    missing = roller.assemble(crankshaft, params, {**CORRECTED, "roller_translation": "missing"}, 4000).chain
    carried = roller.assemble(crankshaft, params, CORRECTED, 4000).chain
    tube = params["ODR"] ** 2 - (params["ODR"] - 2 * params["tube_wall"]) ** 2
    roller_mass = crankshaft.mass_density * params["Lr"] * np.pi / 4 * (tube + (params["ODR"] - 0.0625) ** 2 / 2)
    assert carried.mass[18] - missing.mass[18] == pytest.approx(4 * roller_mass, rel=1e-12)
    assert carried.internal_damping[17] > missing.internal_damping[17]  # CD(18) from the carried mass


def test_petroff_radius_switch_is_a_factor_eight(project_config):
    crankshaft = build_crankshaft(project_config.model, np.float64)
    params = roller_params(project_config)
    by_diameter = roller.assemble(crankshaft, params, LISTING, 3000).couplings[0].coefficients[0]
    by_radius = roller.assemble(crankshaft, params, {**LISTING, "roller_petroff_radius": "radius"},
                                3000).couplings[0].coefficients[0]
    assert by_diameter == pytest.approx(8 * by_radius, rel=1e-12)


@pytest.mark.parametrize("change, fragments", [
    ({"ODR": 0.75}, ["'ODR'", "smaller than the cavity diameter", "clearance"]),
    ({"ODR": 0.8}, ["'ODR'", "smaller than the cavity diameter"]),
    ({"tube_wall": 0.4}, ["'tube_wall'", "bore"]),
    ({"ODC": 1.25, "ODR": 1.2}, ["'ODC'", "case thickness"]),
    ({"Lr": 8.5}, ["'Lr'", "case diameter"]),
    ({"n_rollers": 4.5}, ["'n_rollers'", "whole number"]),
    ({"n_rollers": 1}, ["'n_rollers'", ">= 2.0"]),
    ({"n_rollers": 60}, ["'n_rollers', 'ODC', 'Lr'", "volume"]),
    ({"d": 8.5}, ["'d'", "rotary inertia"]),
    ({"d": -1.0}, ["'d'", ">= 0.0"]),
    ({"viscous": -1e-6}, ["'viscous'", ">= 0.0"]),
    ({"ODR": 0.0}, ["'ODR'", "> 0.0"]),
    ({"viscous": "castor oil"}, ["'viscous'", "not a finite number"]),
    ({"clearance": 0.001}, ["fields 'ODR', 'clearance': give exactly one", "both are given"]),
])
def test_bad_roller_entries_are_rejected(project_config, change, fragments):
    assert_design_rejected(project_config, "roller_1", change, fragments)


def test_missing_roller_field_is_rejected(project_config):
    design = copy.deepcopy(project_config.design("roller_9"))
    del design["ODC"]
    with pytest.raises(ConfigError, match="design 'roller_9'.*required field 'ODC'"):
        validate_design("roller_9", design, "designs.yaml")


def test_thesis_roller_designs_map_clearances_to_roller_diameters(project_config):
    """Chapter Four: fluids and radial clearances of Rollers 1, 2, 4–9 (no design 3)."""
    expected = {1: (145e-6, 0.001), 2: (145e-6, 0.005), 4: (3.5e-6, 0.01), 5: (3.5e-6, 0.005),
                6: (3.5e-6, 0.001), 7: (0.145e-6, 0.001), 8: (0.145e-6, 0.05), 9: (0.145e-6, 0.01)}
    designs = project_config.design_table
    assert "roller_3" not in designs
    for number, (viscosity, clearance) in expected.items():
        design = designs[f"roller_{number}"]
        assert design["viscous"] == viscosity
        assert (design["ODC"] - design["ODR"]) / 2 == pytest.approx(clearance, rel=1e-9)


def test_a_roller_may_be_given_by_its_radial_clearance(project_config, make_case):
    """Roller Design 1 written as the designer thinks of it, a 0.001 in film, is the listing's ODR = 0.748 in."""
    design = {k: v for k, v in project_config.design("roller_1").items() if k != "ODR"}
    design["clearance"] = 0.001
    validate_design("roller_1_by_clearance", design, "my_designs.yaml")
    assert roller.roller_diameter(design) == pytest.approx(0.748, abs=1e-15)
    for fidelity in ("thesis", "corrected"):
        listing = make_case("roller_1", 4000, fidelity)
        by_clearance = dataclasses.replace(copy.deepcopy(listing), absorber={**design})
        (a, _), (b, _) = kernel_inputs(listing), kernel_inputs(by_clearance)
        np.testing.assert_allclose(b.coef, a.coef, rtol=1e-12)
        np.testing.assert_allclose(b.dof_inertia, a.dof_inertia, rtol=1e-12)
    thicker = {**design, "clearance": 0.01}       # negative control: the clearance does change the roller
    case = make_case("roller_1", 4000, "corrected")
    case = dataclasses.replace(case, absorber=thicker)
    assert not np.allclose(kernel_inputs(case)[0].coef, kernel_inputs(make_case("roller_1", 4000, "corrected"))[0].coef)


@pytest.mark.parametrize("change, fragments", [
    ({"ODR": None}, ["fields 'ODR', 'clearance': give exactly one", "neither is given"]),
    ({"ODR": None, "clearance": 0.375}, ["field 'clearance'", "leaves no roller", "< ODC/2"]),
])
def test_bad_clearance_entries_are_rejected(project_config, change, fragments):
    design = {k: v for k, v in project_config.design("roller_1").items() if change.get(k, 0) is not None}
    design.update({k: v for k, v in change.items() if v is not None})
    with pytest.raises(ConfigError) as error:
        validate_design("castor_roller", design, "my_designs.yaml")
    for fragment in ["design 'castor_roller'", *fragments]:
        assert fragment in str(error.value)
