"""The flywheel absorber: bit-exact thesis fidelity, the INTEGER quirk, validation."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import xarray as xr
import yaml

from helpers import assert_design_rejected, assert_matches_reference, read_reference
from thesis_repro.cli.main import main
from thesis_repro.config.loader import validate_design
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers import flywheel
from thesis_repro.model.crankshaft import build_crankshaft
from thesis_repro.solver.inputs import kernel_inputs
from thesis_repro.solver.simulate import simulate

REFERENCE = "flywheel_7.50x1_5000rpm_tskip0.7.dat.gz"
THESIS_SWITCHES = {"flywheel_integer_dimensions": True}
TEXT_SWITCHES = {"flywheel_integer_dimensions": False}


@pytest.fixture(scope="module")
def crankshaft(project_config):
    return build_crankshaft(project_config.model, np.float32)


def test_thesis_fidelity_reproduces_the_flywheel_program(make_case):
    """Flywheel Design 2 at 5000 RPM, T > 0.7 s: the original program's output bit for bit."""
    header, reference = read_reference(REFERENCE)
    case = make_case("flywheel_2", 5000, "thesis")
    assert header[0] == case.rpm  # Speed
    assert header[4] == 0.0          # bdamp: the flywheel listing adds no ground damper
    result = simulate(case)
    assert result.status == "ok"
    assert_matches_reference(result, reference)


def test_integer_quirk_runs_design_2_one_inch_thick(crankshaft):
    """Lf = 1.25 stores 1 with the switch on; off, the text's 1.25 in is used."""
    quirk = flywheel.assemble(crankshaft, {"ODF": 7.5, "IDF": 0.0, "Lf": 1.25}, THESIS_SWITCHES, 5000).chain
    one_inch = flywheel.assemble(crankshaft, {"ODF": 7.5, "IDF": 0.0, "Lf": 1.0}, TEXT_SWITCHES, 5000).chain
    text = flywheel.assemble(crankshaft, {"ODF": 7.5, "IDF": 0.0, "Lf": 1.25}, TEXT_SWITCHES, 5000).chain
    assert quirk.mass[18] == one_inch.mass[18] and quirk.inertia[18] == one_inch.inertia[18]
    assert text.mass[18] == pytest.approx(1.25 * quirk.mass[18], rel=1e-6)


def test_integer_quirk_halves_the_inner_diameter_by_integer_division(crankshaft):
    """IDF = 5.9 stores 5; the area uses 5 in, the inertia the radius 5/2 = 2 (INTEGER) in."""
    f = np.float32
    pi, ro = crankshaft.pi, crankshaft.mass_density
    chain = flywheel.assemble(crankshaft, {"ODF": 8.0, "IDF": 5.9, "Lf": 1.0}, THESIS_SWITCHES, 3000).chain
    mass = f(1) * (pi * (f(64) - f(25)) / 4) * ro                          # L*AREA*RO with IDF = 5
    inertia = mass * f(1) / 12 + f(1) * f(0.25) * pi * ro * (f(256) - f(16))  # (ODF/2)**4 - 2**4
    assert chain.mass[18] == mass
    assert chain.inertia[18] == inertia


def test_cd18_is_recomputed_from_the_flywheel_mass(crankshaft):
    """CD(18) = 2 ZETACS SQRT(3 EI Mass(19) / L**3), by hand in float32 in the listing's order."""
    f = np.float32
    chain = flywheel.assemble(crankshaft, {"ODF": 6.7, "IDF": 0.0, "Lf": 2.0}, THESIS_SWITCHES, 3000).chain
    ei = f(3.0e7) * f(3.14159) * (f(2.25) ** 4) / f(64)
    expected = f(2) * f(0.003) * np.sqrt(f(3) * ei * chain.mass[18] / (f(1.025) * f(1.025) * f(1.025)))
    assert chain.internal_damping[17] == pytest.approx(expected, rel=1e-6)  # float32 rounding of EI's order
    assert chain.internal_damping[17] > 2 * crankshaft.internal_damping[17]   # the disk is ~10x the segment
    assert np.array_equal(chain.internal_damping[:17], crankshaft.internal_damping[:17])


def test_thin_flywheel_truncating_to_zero_is_refused_in_thesis_fidelity_only(make_case):
    case = make_case("flywheel_1", 3000, "thesis")
    case.absorber["Lf"] = 0.5
    with pytest.raises(ConfigError, match="'Lf'.*INTEGER 0"):
        kernel_inputs(case)
    corrected = make_case("flywheel_1", 3000, "corrected")
    corrected.absorber["Lf"] = 0.5
    _, assembly = kernel_inputs(corrected)
    assert assembly.chain.mass[18] > 0


@pytest.mark.parametrize("change, fragments", [
    ({"IDF": 7.92}, ["'IDF'", "smaller than the outer diameter"]),
    ({"IDF": 9.0}, ["'IDF'", "smaller than the outer diameter"]),
    ({"ODF": -1.0}, ["'ODF'", "> 0.0"]),
    ({"ODF": 0.0}, ["'ODF'", "> 0.0"]),
    ({"Lf": 0.0}, ["'Lf'", "> 0.0"]),
    ({"IDF": -0.5}, ["'IDF'", ">= 0.0"]),
    ({"Lf": "thick"}, ["'Lf'", "not a finite number"]),
    ({"ODF": float("nan")}, ["'ODF'", "not a finite number"]),
    ({"Lf": None}, ["'Lf'", "not a finite number"]),
    ({"thickness": 1.0}, ["'thickness'", "not a parameter of type 'flywheel'"]),
])
def test_bad_flywheel_entries_are_rejected(project_config, change, fragments):
    assert_design_rejected(project_config, "flywheel_1", change, fragments)


def test_missing_flywheel_field_is_rejected(project_config):
    design = copy.deepcopy(project_config.design("flywheel_3"))
    del design["IDF"]
    with pytest.raises(ConfigError, match="design 'flywheel_3'.*required field 'IDF'"):
        validate_design("flywheel_3", design, "designs.yaml")


USER_FLYWHEEL = {"type": "flywheel", "title": "Annular flywheel 8 x 3 x 1.5", "ODF": 8.0, "IDF": 3.0, "Lf": 1.5}


def test_truncation_is_reported_with_designed_and_effective_values(crankshaft):
    """The 8 x 3 x 1.5 in annulus under the INTEGER quirk runs 1 in thick with a 1 in bore radius in
    the inertia: one note with the mass and inertia change, and the effective values."""
    assembly = flywheel.assemble(crankshaft, USER_FLYWHEEL, THESIS_SWITCHES, 4000)
    assert assembly.effective == {"Lf": 1.0, "IDF_inertia": 2.0}
    [note] = assembly.notes
    for fragment in ("flywheel_integer_dimensions", "Lf = 1.5 in runs as 1 in", "IDF/2 = 1.5 in runs as 1 in",
                     "mass -33 %", "rotary inertia -34 %", "corrected fidelity"):
        assert fragment in note, (fragment, note)


@pytest.mark.parametrize("design, switches", [
    ({**USER_FLYWHEEL}, TEXT_SWITCHES),                                   # the switch off
    ({**USER_FLYWHEEL, "IDF": 2.0, "Lf": 1.0}, THESIS_SWITCHES),          # whole inches, even bore
])
def test_a_design_that_runs_as_designed_has_no_note(crankshaft, design, switches):
    """Negative controls: nothing is said when nothing changes."""
    assembly = flywheel.assemble(crankshaft, design, switches, 4000)
    assert assembly.notes == () and assembly.effective == {}


def test_simulate_says_so_in_one_line_and_the_file_records_both_values(tmp_path, capsys):
    """The CLI with a user's designs file: one note line on stderr in the thesis fidelity, none in the
    corrected one; the NetCDF holds design_Lf (as designed) and effective_Lf (as run)."""
    (tmp_path / "mine_designs.yaml").write_text(yaml.safe_dump({"annulus": USER_FLYWHEEL}))
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump({"designs_file": str(tmp_path / "mine_designs.yaml")}))
    expected = {"thesis": (1, 1.0, 2.0), "corrected": (0, 1.5, 3.0)}
    for fidelity, (notes, lf, idf_inertia) in expected.items():
        output = tmp_path / f"{fidelity}.nc"
        assert main(["simulate", "annulus", "--rpm", "4000", "--fidelity", fidelity, "--config",
                     str(tmp_path / "mine.yaml"), "--set", "n_samples=64", "-o", str(output)]) == 0
        lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("note:")]
        assert len(lines) == notes, lines
        with xr.open_dataset(output) as ds:
            assert ds.attrs["design_Lf"] == 1.5
            assert ds.attrs["effective_Lf"] == lf
            assert ds.attrs.get("effective_IDF_inertia", ds.attrs["effective_IDF"]) == idf_inertia
            assert ("runs as 1 in" in ds.attrs["design_changes"]) == bool(notes)
