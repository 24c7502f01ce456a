"""Bad input is rejected before any simulation, with the file, entry and field named."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.config.loader import DEFAULT_CONFIG, load_config, load_workflow_config, merge_config, read_yaml
from thesis_repro.errors import ConfigError


def edit(path: Path, change) -> None:
    data = yaml.safe_load(path.read_text())
    change(data)
    path.write_text(yaml.safe_dump(data))


def rejected(config_dir, *fragments):
    with pytest.raises(ConfigError) as info:
        load_config(config_dir / "config.yaml")
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return message


def test_repository_config_is_valid(project_config):
    assert project_config.designs[:4] == ("free_end", "ideal_1", "ideal_10", "ideal_100")
    assert set(project_config.designs) == set(project_config.design_table)  # every thesis design runs
    assert len(project_config.designs) == 17
    assert set(project_config.fidelities) == {"thesis", "corrected"}


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.yaml")


def test_yaml_syntax_error(config_dir):
    (config_dir / "designs.yaml").write_text("free_end: {type: theoretical_damper, bdamp: [1,\n")
    rejected(config_dir, "designs.yaml", "YAML syntax error")


@pytest.mark.parametrize("change, fragments", [
    (lambda d: d["free_end"].update(type="warp_drive"), ["design 'free_end'", "type", "theoretical_damper"]),
    (lambda d: d["free_end"].update(colour=3), ["design 'free_end'", "'colour'", "allowed"]),
    (lambda d: d["ideal_1"].pop("bdamp"), ["design 'ideal_1'", "'bdamp'", "missing"]),
    (lambda d: d["ideal_1"].update(bdamp=-1.0), ["design 'ideal_1'", "'bdamp'", ">= 0.0"]),
    (lambda d: d["ideal_1"].update(bdamp="ten"), ["design 'ideal_1'", "'bdamp'", "not a finite number"]),
    (lambda d: d["ideal_1"].update(bdamp=True), ["'bdamp'", "not a finite number"]),
])
def test_bad_design_entries(config_dir, change, fragments):
    edit(config_dir / "designs.yaml", change)
    rejected(config_dir, "designs.yaml", *fragments)


@pytest.mark.parametrize("change, fragments", [
    (lambda c: c.update(speeds_rpm=[1500, -5]), ["speeds_rpm.1", "-5"]),
    (lambda c: c.update(speeds_rpm=[0]), ["speeds_rpm.0"]),
    (lambda c: c.update(speeds_rpm=["fast"]), ["speeds_rpm.0", "'fast'"]),
    (lambda c: c.update(speeds_rpm=[]), ["speeds_rpm"]),
    (lambda c: c.update(designs=["free_end", "ideal_7"]), ["'ideal_7'", "allowed"]),
    (lambda c: c.update(fidelities=["exact"]), ["'exact'", "corrected, thesis"]),
    (lambda c: c.update(spedes_rpm=[1]), ["spedes_rpm"]),
])
def test_bad_workflow_settings(config_dir, change, fragments):
    edit(config_dir / "config.yaml", change)
    rejected(config_dir, "config.yaml", *fragments)


@pytest.mark.parametrize("change, fragments", [
    (lambda m: m["shaft"].update(outer_diameter=-2.25), ["shaft.outer_diameter"]),
    (lambda m: m["crank_web_masses"]["code"][0].update(mass=0.0), ["crank_web_masses.code.0.mass"]),
    (lambda m: m["bearings"].update(stiffness=-1e6), ["bearings.stiffness"]),
    (lambda m: m["bearings"].update(points=[2, 6, 25]), ["bearings.points", "point 25", "1 to 19"]),
    (lambda m: m["excitation"].update(rod_length="long"), ["excitation.rod_length"]),
    (lambda m: m["shaft"].pop("youngs_modulus"), ["youngs_modulus"]),
])
def test_bad_model(config_dir, change, fragments):
    edit(config_dir / "model.yaml", change)
    rejected(config_dir, "model.yaml", *fragments)


@pytest.mark.parametrize("change, fragments", [
    (lambda f: f["thesis"]["solver"].update(dt=0.0), ["thesis.solver.dt"]),
    (lambda f: f["thesis"]["solver"].update(dt=1e-5), ["thesis.solver.dt", "2e-06"]),
    (lambda f: f["thesis"]["solver"].update(sample_offset=200), ["sample_offset", "sample_every"]),
    (lambda f: f["thesis"]["switches"].update(float32="maybe"), ["thesis.switches.float32"]),
    (lambda f: f["thesis"]["switches"].update(firing="random"), ["firing", "'random'", "listing, text"]),
    (lambda f: f["thesis"]["switches"].update(bdamp_translation="spring"), ["bdamp_translation"]),
    (lambda f: f["corrected"]["solver"].update(window="middle"), ["corrected.solver.window"]),
])
def test_bad_fidelity(config_dir, change, fragments):
    edit(config_dir / "fidelities.yaml", change)
    rejected(config_dir, "fidelities.yaml", *fragments)


def test_overrides_short_names_and_paths(project_config):
    case = case_config(project_config, "ideal_10", 3000, "thesis")
    changed = apply_overrides(case, ["bdamp=30", "t_skip=0.9", "float32=false", "model.bearings.stiffness=2e6"])
    assert changed.absorber["bdamp"] == 30
    assert changed.solver["t_skip"] == 0.9
    assert changed.switches["float32"] is False
    assert changed.model["bearings"]["stiffness"] == 2e6
    assert case.absorber["bdamp"] == 10.0  # the input is not modified
    assert changed.config_hash != case.config_hash
    assert apply_overrides(case, []).config_hash == case.config_hash


@pytest.mark.parametrize("assignment, fragments", [
    ("bogus=1", ["--set bogus", "allowed", "bdamp", "t_skip"]),
    ("model.bearings.colour=1", ["colour"]),
    ("bdamp", ["KEY=VALUE"]),
    ("bdamp=-3", ["'bdamp'", ">= 0.0"]),
    ("dt=-1", ["solver.dt"]),
    ("rpm=0", ["rpm"]),
])
def test_bad_overrides(project_config, assignment, fragments):
    case = case_config(project_config, "ideal_10", 3000, "thesis")
    with pytest.raises(ConfigError) as info:
        apply_overrides(case, [assignment])
    for fragment in fragments:
        assert fragment in str(info.value)


@pytest.mark.parametrize("design, rpm, fidelity, fragment", [
    ("ideal_7", 3000, "thesis", "allowed: .*free_end"),
    ("free_end", -100, "thesis", "rpm"),
    ("free_end", "fast", "thesis", "rpm"),
    ("free_end", 3000, "exact", "allowed: corrected, thesis"),
])
def test_bad_case(project_config, design, rpm, fidelity, fragment):
    with pytest.raises(ConfigError, match=fragment):
        case_config(project_config, design, rpm, fidelity)


def test_an_undefined_design_is_one_error_wherever_it_is_named(project_config):
    """The case builder and the frequency-domain analyses refuse an undefined design with the
    same message (:meth:`Config.design`), naming the field and the allowed designs."""
    from thesis_repro.frequency.campbell import campbell
    from thesis_repro.frequency.steady_state import sweep
    from thesis_repro.frequency.tuning import tune

    expected = f"design: 'ideal_7' is not defined; allowed: {', '.join(sorted(project_config.design_table))}"
    calls = [lambda: project_config.design("ideal_7"),
             lambda: case_config(project_config, "ideal_7", 3000, "corrected"),
             lambda: campbell(project_config, "ideal_7", [3000.0, 4000.0]),
             lambda: sweep(project_config, "ideal_7", [3000.0]),
             lambda: tune(project_config, "ideal_7", {"bdamp": (1.0, 10.0)})]
    for call in calls:
        with pytest.raises(ConfigError) as info:
            call()
        assert str(info.value) == expected
    assert project_config.design("ideal_10")["type"] == "theoretical_damper"  # negative control: a defined design


def test_command_line_config_values_are_typed_as_the_schema_says():
    """snakemake --config 'speeds_rpm=[4000]' passes ['4000']: it is read as a number."""
    from thesis_repro.config.loader import load_workflow_config

    command_line = {"speeds_rpm": ["4000", "4500.5"], "max_cases_per_job": "2"}
    config = load_workflow_config(command_line, command_line=command_line)
    assert config.speeds_rpm == (4000, 4500.5) and config.max_cases_per_job == 2
    assert config.designs[0] == "free_end"  # text stays text


@pytest.mark.parametrize("value, fragment", [
    (["fast"], "speeds_rpm.0: 'fast' is not of type 'number'"),
    ("4000", "speeds_rpm: '4000' is not of type 'array'"),
    (["-5"], "speeds_rpm.0: -5 is less than or equal to the minimum of 0"),
])
def test_a_bad_command_line_value_names_the_command_line(value, fragment):
    from thesis_repro.config.loader import load_workflow_config

    command_line = {"speeds_rpm": value}
    with pytest.raises(ConfigError) as info:
        load_workflow_config(command_line, command_line=command_line)
    message = str(info.value)
    assert f"snakemake --config speeds_rpm={value!r}: {fragment}" in message
    assert "config.yaml" not in message  # the value did not come from a file
    with pytest.raises(ConfigError) as info:  # negative control: from a file, the file is named
        load_workflow_config(command_line)
    assert "config/config.yaml" in str(info.value)


def test_a_users_partial_config_and_designs_file_extend_the_defaults(tmp_path):
    """A user's file names only what it changes; its designs file adds a design and overrides one,
    and the shipped designs (and the published runs' designs) stay defined."""
    (tmp_path / "my_designs.yaml").write_text(yaml.safe_dump({
        "annulus": {"type": "flywheel", "ODF": 8.0, "IDF": 3.0, "Lf": 1.5},
        "ideal_10": {"type": "theoretical_damper", "title": "my ideal 10", "bdamp": 12.0}}))
    user = {"designs_file": str(tmp_path / "my_designs.yaml"), "designs": ["free_end", "annulus"],
            "speeds_rpm": [3000]}
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump(user))
    cli = load_config(tmp_path / "mine.yaml")                     # thesis-repro --config mine.yaml
    snakemake = load_workflow_config(merge_config(read_yaml(DEFAULT_CONFIG), user))  # snakemake --configfile
    assert cli == snakemake                                        # one loader: the same configuration
    table = cli.design_table
    assert table["annulus"]["Lf"] == 1.5 and table["ideal_10"]["bdamp"] == 12.0  # added, overridden
    assert {"free_end", "ideal_100", "roller_9"} <= set(table)     # the shipped designs stay
    assert cli.fidelities == ("thesis", "corrected") and cli.model["shaft"]["n_points"] == 19
    assert cli.sources.designs[-1] == str(tmp_path / "my_designs.yaml")
