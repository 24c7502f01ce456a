"""The report section "Designs against the baseline", and the report's path and settings from the
config (report_file, report_settings), on the small real results set of helpers.report."""

from __future__ import annotations

import re

import pytest
import yaml

import helpers.report as report_support
from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.reproduction.comparison import compare_runs
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return report_support.small_results(tmp_path_factory)


def section(page: str) -> str:
    start = page.index('id="section-designs-against-baseline"')
    following = page.find('id="section-', start + 1)   # the next top-level section (subsections: designs-…)
    return page[start:following if following > 0 else len(page)]


def test_the_section_compares_every_design_in_both_fidelities(small):
    html = section(small.report.read_text())
    for fidelity in ("thesis", "corrected"):
        for statistic in ("sum", "max"):
            assert f'id="designs-{fidelity}-{statistic}"' in html
        for point in (10, 19):
            assert f'id="designs-{fidelity}-ratio-{point}"' in html and "<svg" in html
    assert "Ideal Damper = 100" in html and "Elastomer Design 1" in html
    assert "Free End</td>" not in html                       # the baseline is not compared with itself
    assert "diverged" in html                                  # the printed elastomer program's runs
    assert "dense sweep of Ideal Damper = 100 is not available" in html  # the small set sweeps the free end only


def test_the_section_has_the_numbers_of_thesis_repro_compare(small):
    """Each cell of the corrected band-sum table is the compare command's change at that speed."""
    html = section(small.report.read_text())
    config = small.config
    comparison = compare_runs(ResultSet(config, small.results, build_plan(config)), ["ideal_100"],
                              fidelity="corrected")
    table = html[html.index('id="designs-corrected-sum"'):]
    table = table[:table.index("</table>")]
    row = table[table.index("Ideal Damper = 100"):table.index("</tr>", table.index("Ideal Damper = 100"))]
    for result in comparison.rows_of("ideal_100", 10, "sum"):
        side = "lower" if result.relative < 0 else "higher"
        assert f"{100 * abs(result.relative):.3g} % {side}" in row
    assert re.search(r"better at [^<]*; worse at [^<]*(rev/min|no speed)", row)


def test_two_configs_give_two_reports(small, tmp_path):
    """report_file and report_settings of the config: the page goes where the config says, built with
    the settings file it names; a bad settings file is refused by name (so it is read)."""
    base = yaml.safe_load(small.config_file.read_text())
    for name in ("first", "second"):
        config = tmp_path / f"{name}.yaml"
        config.write_text(yaml.safe_dump({**base, "report_file": str(tmp_path / name / "report.html"),
                                          "report_settings": str(small.settings_file)}))
        assert main(["report", "--config", str(config), "--results", str(small.results)]) == 0
        assert (tmp_path / name / "report.html").read_text().startswith("<!DOCTYPE html>")
    broken = tmp_path / "broken_report.yaml"
    broken.write_text("ablation: {}\n")
    config = tmp_path / "broken.yaml"
    config.write_text(yaml.safe_dump({**base, "report_file": str(tmp_path / "broken.html"),
                                      "report_settings": str(broken)}))
    assert main(["report", "--config", str(config), "--results", str(small.results)]) == EXIT_CONFIG
    assert not (tmp_path / "broken.html").exists()
