"""The HTML report: its builder on a small real results set, and the parts it is made of."""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest
import yaml

import helpers.report as report_support
from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.config.configuration import Sources
from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError
from thesis_repro.report.build import build_report
from thesis_repro.report.catalogue import FIGURES, TABLES
from thesis_repro.report.footer import workflow_config_hash
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.model_tables import mass_table
from thesis_repro.reproduction.results import Case
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.spectral import amplitude_spectrum
from thesis_repro.storage.layout import record_path
from thesis_repro.studies.ablation import LEFT_OUT, ablation_runs_document
from thesis_repro.studies.conclusions import (
    FAILS,
    HOLDS,
    NOT_EVALUABLE,
    Source,
    champion,
    exception_speeds,
    only_reducer,
)
from thesis_repro.studies.elastomer_divergence import rk4_amplification
from thesis_repro.studies.settings import load_report_settings
from thesis_repro.studies.spectrum_features import drift_ratio, increases_at, psplot_test_signal, spectral_peaks


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return report_support.small_results(tmp_path_factory)


@pytest.fixture(scope="module")
def page(small):
    return small.report.read_text()


def element(page: str, anchor: str) -> str:
    """The HTML of the element with id ``anchor`` (to its matching closing tag)."""
    start = page.index(f'id="{anchor}"')
    tag = page.rfind("<", 0, start)
    name = page[tag + 1:start].split()[0]
    depth, position = 0, tag
    for match in re.finditer(rf"<(/?){name}[\s>]", page[tag:]):
        depth += -1 if match.group(1) else 1
        if depth == 0:
            position = tag + match.end()
            break
    return page[tag:position]


# --------------------------------------------------------------------------------------------
# The page built from the small results set
# --------------------------------------------------------------------------------------------


def test_every_thesis_table_and_figure_has_an_anchor_and_a_contents_entry(page):
    contents = element(page, "contents")
    for number in TABLES:
        assert f'id="table-{number}"' in page
        assert f'href="#table-{number}">Table {number}</a>. {TABLES[number]}' in contents.replace("&#39;", "'")
    for number, title in FIGURES.items():
        assert f'id="figure-{number}"' in page
        assert f'href="#figure-{number}">Figure {number}</a>. {title}' in contents.replace("&#39;", "'")


def test_summary_has_the_numbers_of_thesis_repro_diff(small, page, capsys):
    main(["diff", "--format", "json", "--results", str(small.results), "--config", str(small.config_file)])
    summary = json.loads(capsys.readouterr().out)["summary"]
    table = element(page, "summary-diff")
    rows = re.findall(r"<tr>(.*?)</tr>", table, flags=re.S)[1:]
    cells = [re.findall(r"<td[^>]*>(.*?)</td>", row) for row in rows]
    expected = [row for row in summary if row["block"] == "all"]
    assert len(cells) == len(expected) == 9
    for found, row in zip(cells, expected, strict=True):
        assert found[0] == str(row["table"])
        assert found[4:6] == [percent(row["as_run_mean"]), percent(row["as_run_max"])]
        assert found[8:10] == [percent(row["as_printed_mean"]), percent(row["as_printed_max"])]


def test_numeric_table_shows_published_ours_and_error_coloured(page):
    table = element(page, "table-3")
    free_end_4000 = re.search(r"<td>4000</td>(.*?)</tr>", table, flags=re.S).group(1)
    assert '<td class="published">2.55505</td>' in free_end_4000
    assert re.search(r'<td class="ok">2\.5550\d\d<span class="sub">0\.00\d+ %</span>', free_end_4000)
    assert re.search(r'<td class="fail">\d\.\d{6}<span class="sub">\d+(\.\d+)? %</span>', free_end_4000)  # as printed
    assert '<td class="published flagged">0.144159<sup>' in table                # Ideal 100, 4000, max 10th
    assert "suspected typo: suspected typo (audit reproduction gives 0.145159)" in table
    elastomers = element(page, "table-5")
    assert re.search(r'<td class="unreproducible">—<sup>\[\d+\]</sup></td>', elastomers)
    assert "unreproducible: the printed elastomer program diverges to Inf/NaN within ~35 steps" in elastomers


def test_designs_not_run_say_so(page):
    table = element(page, "table-4")
    assert re.search(r'<td class="missing">not run<sup>\[\d+\]</sup></td>', table)
    assert "design &#39;flywheel_1&#39; is not among the workflow&#39;s designs" in table
    figure = element(page, "figure-29")
    assert "Not drawn: Flywheel Design 1 (as run) at 4000, 4500 rev/min: not_selected" in figure
    tuning = element(page, "beyond-tuning-table")
    assert re.search(r'Flywheel Design 1</td><td class="missing">not run<span class="sub">not among the '
                     r'workflow&#39;s designs</span></td>', tuning)                      # not run by the workflow
    assert re.search(r'Elastomer Design 1</td><td class="missing">not computed</td>', tuning)  # run, not tuned yet
    ablation = element(page, "findings-ablation")
    assert re.search(r'<td class="code">flywheel_integer_dimensions</td><td>true</td><td>false</td><td>4</td>'
                     r'<td>flywheel_2</td><td class="missing">not run<sup>\[\*\]</sup></td>', ablation)


def test_diverged_cases_are_shown_not_fatal(page):
    notes = element(page, "findings-divergence")
    assert "2 case(s) diverged (elastomer_1)" in notes
    assert "diverged at step 7" in notes
    assert re.search(r"Elastomer Design 1.*?growing motion", element(page, "findings-stability"), flags=re.S)


def test_computed_figures_are_inline_svg_with_thesis_captions(page):
    for number in (5, 6, 7, 13, 14, 16, 18, 20, 22, 24, 28, 37, 38, 53):
        figure = element(page, f"figure-{number}")
        assert "<svg" in figure, number
        assert f"<strong>Figure {number}.</strong> <span class=\"title\">" in figure
    assert 'class="placeholder">Not regenerated: a chart of Fourier coefficients' in element(page, "figure-3")
    assert "<img" not in page


def test_corrected_physics_answers_chapter_five_from_numbers(page):
    table = element(page, "corrected-conclusions")
    verdicts = re.findall(r'<td class="(ok|fail|missing) text">(holds|does not hold|not evaluable)<span', table)
    assert len(verdicts) == 3 * 11
    assert all({"ok": "holds", "fail": "does not hold", "missing": "not evaluable"}[c] == v for c, v in verdicts)
    # evidence generated from the statistics
    assert re.search(r"\d+\.\d % of point 10&#39;s band sum at 4000 rev/min lies in 250–322 Hz", table)
    assert "ideal_100 lowers sum_19 below the free end&#39;s at 2 of 2 speeds" in table


def test_beyond_sections_read_the_workflow_data(page):
    assert "of 6 cases agree within 0.001 in all four statistics" in page  # 3 designs x 2 speeds, corrected
    assert "<svg" in element(page, "beyond-campbell-figure")
    assert "374.53 Hz at 5400 RPM, lies on engine order 4.161" in page
    assert "Not computed yet: the sweeps of ideal_100, elastomer_1" in page


def test_ablation_row_comes_from_its_own_runs(page):
    table = element(page, "findings-ablation")
    row = re.search(r"<td class=\"code\">firing</td>(.*?)</tr>", table, flags=re.S).group(1)
    cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
    assert cells[:4] == ["listing", "text", "3", "free_end"]
    assert cells[4] == cells[7] == "4"  # Free End block at 4000 rev/min: four statistics
    assert cells[10].startswith("× ")
    assert float(cells[8].rstrip(" %")) > 10 * float(cells[5].rstrip(" %"))
    assert "beyond the 0.1 % tolerance (largest error): firing (" in page  # the sentence follows the numbers


def test_footer_names_code_config_and_tracked_runs(small, page):
    footer = element(page, "provenance")
    assert workflow_config_hash(small.config) in footer
    files = re.findall(r"<tr><td><code>(runs/[^<]+|ablation/[^<]+)</code></td><td>#(\d+)</td>", footer)
    case_files = {str(p.relative_to(small.results)): p for p in small.results.rglob("*.nc") if "runs" in p.parts}
    diverged = sorted(f for f, p in case_files.items()
                      if json.loads(record_path(p).read_text())["status"] == "diverged")
    traced = sorted(set(case_files) - set(diverged))  # a diverged case's status-only file has no run behind it
    assert diverged and sorted(f for f, _ in files) == traced
    assert f"{len(case_files)} case files read; {len(traced)} of them traced to runs" in footer


def test_rebuild_is_identical_and_atomic(small, page, tmp_path):
    output = tmp_path / "out" / "index.html"
    build_report(small.config, small.results, output, small.settings_file)
    assert [p.name for p in output.parent.iterdir()] == ["index.html"]
    strip = re.compile(r"<dt>Built</dt><dd>[^<]*</dd>")
    assert strip.sub("", output.read_text()) == strip.sub("", page)


def test_command_line_builds_the_page(small, tmp_path, capsys):
    output = tmp_path / "cli" / "report.html"
    code = main(["report", "--results", str(small.results), "-o", str(output), "--config", str(small.config_file)])
    assert code == 0 and output.is_file() and f"wrote {output}" in capsys.readouterr().out


def test_missing_results_are_a_clear_error(small, tmp_path, capsys):
    with pytest.raises(ConfigError, match=r"no computed results .*run `snakemake -j2`"):
        build_report(small.config, tmp_path / "nothing", tmp_path / "x.html")
    assert main(["report", "--results", str(tmp_path / "nothing"), "-o", str(tmp_path / "x.html"),
                 "--config", str(small.config_file)]) == EXIT_CONFIG
    assert "no computed results" in capsys.readouterr().err
    assert not (tmp_path / "x.html").exists()


# --------------------------------------------------------------------------------------------
# The parts
# --------------------------------------------------------------------------------------------


def test_table_two_reproduces_the_text_total_and_the_listing_masses(project_config):
    table = mass_table(project_config.model)
    assert table.total_weight_text == pytest.approx(35.1553, abs=5e-4)
    assert table.rows[4]["mass_code"] == pytest.approx(0.0045781)    # point 5: the listing's crank web
    assert table.rows[4]["mass_text"] == pytest.approx(0.002956)     # Table 2's
    assert table.rows[0]["mass_text"] == pytest.approx(0.003764, abs=5e-7)
    assert table.total_weight_code > table.total_weight_text


def _source(values: dict) -> Source:
    """A synthetic source: ``values[(design, rpm)] = {statistic: value}``."""
    def case(design, rpm):
        found = values.get((design, rpm))
        return Case("corrected", design, rpm, "ok" if found else "not_run", "" if found else "not run",
                    statistics=found or {})
    return Source("synthetic", case, lambda c, p: [], lambda c, p: np.zeros(4096))


def test_conclusion_tests_follow_the_numbers():
    speeds = [1000.0, 2000.0, 3000.0]
    data = {(d, r): {"sum_19": v + 0.01 * i, "sum_10": 1.0} for d, v in
            (("free_end", 2.0), ("ideal_100", 1.5), ("flywheel_2", 2.5), ("roller_9", 3.0)) for i, r in
            enumerate(speeds)}
    source = _source(data)
    assert champion(source, speeds, ("ideal_100", "flywheel_2"), "ideal_100").status == HOLDS
    assert champion(source, speeds, ("ideal_100", "flywheel_2"), "flywheel_2").status == FAILS
    assert champion(source, speeds, ("elastomer_1", "flywheel_2"), "elastomer_1").status == NOT_EVALUABLE
    assert only_reducer(source, speeds, ("ideal_100", "flywheel_2", "roller_9"), "ideal_100").status == HOLDS
    data[("roller_9", 2000.0)]["sum_19"] = 1.0
    verdict = only_reducer(_source(data), speeds, ("ideal_100", "flywheel_2", "roller_9"), "ideal_100")
    assert verdict.status == FAILS and "roller_9 at 2000" in verdict.evidence
    found = exception_speeds(_source(data), speeds, "roller_9", "free_end", "sum_19", (2000,), worse=False)
    assert found.status == HOLDS
    assert exception_speeds(_source(data), speeds, "roller_9", "free_end", "sum_19", (3000,), worse=False).status \
        == FAILS


def test_ablation_document_changes_only_the_groups_as_run_specs(project_config):
    settings = load_report_settings(project_config)
    group = settings.ablation_switches["firing"]
    runs = yaml.safe_load(open(build_plan(project_config).source))
    document = ablation_runs_document(runs, group, "firing")
    assert document["runs"]["free_end"]["as_run"]["set"] == ["t_skip=0.9", "firing=text"]
    assert document["runs"]["ideal_100"]["as_run"]["set"] == ["firing=text"]
    assert document["runs"]["ideal_10"]["as_run"] == {"unreproducible": LEFT_OUT}
    assert all(entry["as_printed"] == {"unreproducible": LEFT_OUT} for entry in document["runs"].values())
    assert runs["runs"]["free_end"]["as_run"]["set"] == ["t_skip=0.9"]  # the original is not changed


@pytest.mark.parametrize("change, fragment", [
    (lambda s: s["ablation"]["groups"]["core"]["switches"].update(floa32=False), "'floa32' is not a switch"),
    (lambda s: s["ablation"]["groups"]["core"]["switches"].update(firing="listing"), "fidelity's own value"),
    (lambda s: s["ablation"]["groups"]["core"].update(runs=["free_end", "ideal_7"]), "'ideal_7' is not a run"),
    (lambda s: s["beyond"].update(sweep_rpm=[1500, 6000, 7]), "beyond.sweep_rpm: the step 7"),
    (lambda s: s["tuning"]["designs"]["flywheel_1"].update(ODF=[8.0, 2.0]), "tuning.designs.flywheel_1.ODF: low"),
    (lambda s: s["tuning"]["designs"].update(flywheel_9={"ODF": [2, 8]}), "tuning.designs.flywheel_9: not a design"),
    # the structure and types, by the JSON schema (src/thesis_repro/config/schemas/report.schema.yaml)
    (lambda s: s["beyond"].update(n_modes=0), "beyond.n_modes: 0 is less than the minimum of 1"),
    (lambda s: s["beyond"].update(n_modes=True), "beyond.n_modes: True is not of type 'integer'"),
    (lambda s: s["beyond"].update(modes_rpm=float("nan")), "beyond.modes_rpm: nan is not a finite number"),
    (lambda s: s["ablation"]["groups"]["core"].update(tables=[2]), "ablation.groups.core.tables.0: 2 is not one of"),
    (lambda s: s["tuning"].update(ranges_rpm=[[1500, 3000, 4500]]),
     "tuning.ranges_rpm.0: [1500, 3000, 4500] is too long"),
    (lambda s: s.update(tunnig={}), "'tunnig' was unexpected"),
])
def test_bad_report_settings_are_rejected_naming_the_field(project_config, tmp_path, change, fragment):
    from thesis_repro.studies.settings import REPORT_SETTINGS_FILE

    settings = yaml.safe_load(REPORT_SETTINGS_FILE.read_text())
    change(settings)
    path = tmp_path / "report.yaml"
    path.write_text(yaml.safe_dump(settings))
    with pytest.raises(ConfigError, match=re.escape(fragment)):
        load_report_settings(project_config, path)


def test_the_report_schema_allows_the_statistics_tables_only():
    """The schema's table list is the run plan's statistics tables (Table 2 is model data)."""
    from thesis_repro.config.loader import SCHEMA_DIR, read_yaml
    from thesis_repro.reproduction.run_plan.plan import STATISTICS_TABLES

    schema = read_yaml(SCHEMA_DIR / "report.schema.yaml")
    tables = schema["properties"]["ablation"]["properties"]["groups"]["additionalProperties"]["properties"]["tables"]
    assert tuple(tables["items"]["enum"]) == STATISTICS_TABLES


def test_psplot_test_signal_peaks_at_its_components():
    known = [20, 60, 100, 140, 180]
    found = spectral_peaks(psplot_test_signal(known), low_hz=0, high_hz=200, relative_height=0.2)
    assert len(found) == len(known)
    assert max(abs(f - k) for f, k in zip(found, known, strict=True)) < 1.22 / 2


def test_drift_ratio_and_increases():
    assert drift_ratio([1.0, 2.0], [0.5, 1.4536740]) == pytest.approx(0.953674)
    with pytest.raises(ValueError, match="time_s"):
        drift_ratio([1.0], [1.0])
    t = np.arange(4096) / 5000.0
    base = np.sin(2 * np.pi * 250.0 * t)
    [(f, increase)] = increases_at(2 * base, base, [250.0])
    assert f == pytest.approx(250.0, abs=1.23) and increase == pytest.approx(amplitude_spectrum(base)[1].max())


def test_rk4_amplification_bounds():
    assert rk4_amplification([2j * np.sqrt(2)], 1.0)[0] == pytest.approx(1.0)
    assert rk4_amplification([-1.0], 1.0)[0] < 1 < rk4_amplification([3j], 1.0)[0]
    assert rk4_amplification([-2.7853], 1.0)[0] == pytest.approx(1.0, abs=1e-3)


def test_config_hash_ignores_the_sources(tmp_path):
    config = load_config()
    moved = dataclasses.replace(config, sources=Sources("/elsewhere/model.yaml", "/elsewhere/fidelities.yaml", ()))
    assert workflow_config_hash(config) == workflow_config_hash(moved)
    assert workflow_config_hash(config) != workflow_config_hash(config.replace(speeds_rpm=[4000]))


def test_ids_are_unique_in_the_page(page):
    """The inline SVGs carry per-figure id prefixes (figures.to_svg): no id repeats."""
    ids = re.findall(r'\bid="([^"]+)"', page)
    assert page.count("<svg") >= 40 and len(ids) > 1000  # the check has something to check
    repeated = sorted({i for i in ids if ids.count(i) > 1}) if len(set(ids)) != len(ids) else []
    assert repeated == []


def test_no_absolute_path_of_the_machine_in_the_report_or_the_diff(small, page):
    """Paths are shown relative to the project (config/…) or the results directory."""
    import sys
    from pathlib import Path

    from helpers import REPO_ROOT
    from thesis_repro.config.loader import DEFAULTS_DIR
    from thesis_repro.storage.layout import display_path

    roots = {str(small.root), str(REPO_ROOT), str(REPO_ROOT.resolve()), str(DEFAULTS_DIR), str(Path.cwd()),
             sys.prefix, "/tmp/"}
    for name, text in (("report", page), ("diff.md", (small.results / "diff.md").read_text())):
        found = sorted(root for root in roots if root in text)
        assert found == [], f"{name} shows absolute paths: {found}"
    assert "config/published/runs.yaml" in page  # the run configurations file, as the project names it
    # negative control: display_path does turn the machine's paths into project-relative ones
    assert display_path(DEFAULTS_DIR / "published" / "runs.yaml") == "config/published/runs.yaml"
    assert display_path(small.results / "runs" / "a.nc", small.results) == "runs/a.nc"
