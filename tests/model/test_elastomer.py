"""The elastomer damper: the printed listing diverges, the corrected model is stable.

docs/reproduction-notes.md#the-elastomer-program-diverges: the printed program diverges to
Inf/NaN within ~35 steps (the disk–ring beam element is far too stiff for dt = 1 µs). Each of
its departures from the text is a switch; these tests pin down which of them make the run diverge.
"""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.cli.main import EXIT_DIVERGED, main
from thesis_repro.config.case import apply_overrides
from thesis_repro.errors import ConfigError, DivergenceError
from thesis_repro.solver.inputs import kernel_inputs
from thesis_repro.solver.simulate import simulate

ELASTOMER_SWITCHES = ("elastomer_joint", "elastomer_disk_moment", "elastomer_ring_damping_sign",
                      "elastomer_mu_precedence", "elastomer_geometry")


@pytest.mark.parametrize("design", ["elastomer_1", "elastomer_2"])
def test_printed_listing_diverges_within_35_steps(make_case, design):
    case = make_case(design, 4000, "thesis")
    with pytest.raises(DivergenceError) as info:
        simulate(case)
    assert info.value.step <= 35
    assert f"at step {info.value.step}" in str(info.value)


def test_diverged_run_writes_no_file(tmp_path, capsys):
    output = tmp_path / "el.nc"
    assert main(["simulate", "elastomer_1", "--rpm", "3000", "-o", str(output)]) == EXIT_DIVERGED
    assert "diverged" in capsys.readouterr().err
    assert not output.exists()


@pytest.mark.parametrize("design, measured", [("elastomer_1", 1.217), ("elastomer_2", 1.065)])
def test_corrected_elastomer_is_stable_and_bounded(make_case, design, measured):
    """The rear point moves about as much as the free end's (the soft layer decouples the ring):
    measured max |y19| ratios to the free end 1.217 and 1.065 at 4000 rev/min."""
    case = make_case(design, 4000, "corrected")
    result = simulate(case)
    assert result.status == "ok"
    assert result.extra_dof_names == ("ring_rotation",)
    assert np.all(np.isfinite(result.positions))
    free_end = simulate(make_case("free_end", 4000, "corrected"))
    ratio = np.abs(result.displacement[:, 18]).max() / np.abs(free_end.displacement[:, 18]).max()
    assert ratio == pytest.approx(measured, rel=0.05)


@pytest.mark.parametrize("switch, stays_unstable", [
    ("elastomer_joint", True),           # the stiff disk-ring beam element alone diverges
    ("elastomer_mu_precedence", True),   # mu = 251.3 makes the damper far too stiff for dt
    ("elastomer_disk_moment", True),     # +ML(19) without MR(19)
    ("elastomer_geometry", False),       # the listing's arm and ring geometry alone are stable
])
def test_which_listing_quirk_alone_diverges(make_case, switch, stays_unstable):
    case = make_case("elastomer_2", 4000, "corrected")
    thesis = make_case("elastomer_2", 4000, "thesis").switches
    case.switches[switch] = thesis[switch]
    case.solver["revolutions"] = 20
    case.solver["n_samples"] = 512
    if stays_unstable:
        with pytest.raises(DivergenceError):
            simulate(case)
    else:
        assert np.all(np.isfinite(simulate(case).positions))


def test_listing_layout_has_the_ring_as_point_20(make_case):
    inputs, assembly = kernel_inputs(make_case("elastomer_2", 4000, "thesis"))
    assert assembly.chain.n_points == 20
    assert assembly.extra_dof_names == ()
    inputs, assembly = kernel_inputs(make_case("elastomer_2", 4000, "corrected"))
    assert assembly.chain.n_points == 19
    assert assembly.extra_dof_names == ("ring_rotation",)


@pytest.mark.parametrize("assignment, fragment", [
    ("IDIR=12", "'IDIR'"),
    ("ODIR=12", "'ODIR'"),
    ("thick=0", "'thick'"),
    ("Gp=-2", "'Gp'"),
])
def test_impossible_elastomer_is_rejected(make_case, assignment, fragment):
    with pytest.raises(ConfigError, match=fragment):
        apply_overrides(make_case("elastomer_2", 4000, "corrected"), [assignment])
