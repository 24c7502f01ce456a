"""A new user's path end to end (docs/adding-an-absorber.md): their own designs file adds two designs
(an 8 x 3 x 1.5 in annular flywheel, a castor-oil roller given by its 0.02 in clearance) to the
shipped ones, a 3-speed config, ``snakemake -j2 --configfile mine.yaml`` to the report with the
section "Designs against the baseline", and ``thesis-repro compare`` answering in one command."""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys

import pytest
import xarray as xr

import helpers.workflow as wf

pytestmark = pytest.mark.slow

USER_DESIGNS = ("annulus_8x3x1p5", "castor_roller")


@pytest.fixture(scope="module")
def user(tmp_path_factory):
    directory, plugin, done = wf.user_workflow(tmp_path_factory)
    assert done.returncode == 0, done.stderr[-3000:]
    return directory, plugin, done


def thesis_repro(user, *args) -> subprocess.CompletedProcess:
    directory, plugin, _ = user
    env = {**wf.environment(), "PYTHONPATH": os.pathsep.join([str(plugin), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "thesis_repro", *args, "--config", str(directory / "mine.yaml")],
                          cwd=directory, capture_output=True, text=True, timeout=300, env=env)


def test_the_report_has_the_designs_against_the_baseline(user):
    directory, _, done = user
    page = (directory / "reports" / "mine.html").read_text()        # the config's report_file
    assert not (directory / "reports" / "index.html").exists()
    start = page.index('id="section-designs-against-baseline"')
    section = page[start:page.find('id="section-', start + 1)]
    for fidelity in ("thesis", "corrected"):
        table = section[section.index(f'id="designs-{fidelity}-sum"'):]
        table = table[:table.index("</table>")]
        for title in ("Annular flywheel 8 x 3 x 1.5 in", "Castor-oil roller, 0.02 in film"):
            assert title in table, (fidelity, title)
        assert " % lower" in table or " % higher" in table
    assert "published runs skipped" in done.stderr                 # the shipped designs it does not run


def test_the_workflow_report_reads_the_kernel_speed_from_the_run_records(user):
    """Rule report runs before the tracking store receives the invocation's runs (onsuccess): its
    speed finding reads the run records, inputs of the rule, so the workflow's own page has it."""
    directory, _, _ = user
    page = (directory / "reports" / "mine.html").read_text()
    results = directory / "results"
    records = [json.loads(p.read_text()) for p in sorted(results.rglob("*.json"))
               if "runs" in p.relative_to(results).parts and "forensics" not in p.relative_to(results).parts]
    speeds = [r["us_per_step"] for r in records if r["fidelity"] == "thesis" and r["status"] == "ok"]
    assert len(speeds) >= 3
    median = statistics.median(speeds)
    assert (f"median {median:.3f} µs per RK4 step over {len(speeds)} thesis-fidelity runs (their run records)"
            in page)
    assert "No run record of a thesis-fidelity run" not in page


def test_compare_answers_the_question_in_one_command(user):
    done = thesis_repro(user, "compare", *USER_DESIGNS, "--baseline", "free_end")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "change = design / free_end − 1 (lower is better)" in out
    for design in USER_DESIGNS:
        assert f"{design}: " in out
    assert out.count("point 19 sum: better at") == len(USER_DESIGNS)
    assert "than free_end (better)" in out or "than free_end (worse)" in out
    as_json = thesis_repro(user, "compare", *USER_DESIGNS, "--point", "19", "--fidelity", "thesis", "--format", "json")
    document = json.loads(as_json.stdout)
    rows = [r for r in document["rows"] if r["statistic"] == "sum"]
    assert len(rows) == len(USER_DESIGNS) * len(wf.USER_SPEEDS)    # one row per speed: no double counting
    assert all(r["status"] == "ok" and r["verdict"].endswith(("(better)", "(worse)")) for r in rows)
    sweep = thesis_repro(user, "compare", *USER_DESIGNS, "--source", "sweep", "--point", "19")
    assert sweep.returncode == 0 and "dense frequency-domain sweep" in sweep.stdout


def test_the_thesis_fidelity_says_it_truncates_the_flywheel(user):
    directory, _, _ = user
    logs = [path.read_text() for path in (directory / "results" / "logs" / "simulate").glob("*.log")]
    lines = [line for text in logs for line in text.splitlines() if "note: design annulus_8x3x1p5" in line]
    thesis = [line for line in lines if "(thesis fidelity)" in line]
    assert thesis and all("Lf = 1.5 in runs as 1 in" in line and "mass -33 %" in line for line in thesis)
    assert len(thesis) == len({text for text in logs if "annulus_8x3x1p5 (thesis fidelity)" in text})  # once a job
    assert not [line for line in lines if "(corrected fidelity)" in line]  # the corrected fidelity runs it as designed
    with xr.open_dataset(directory / "results" / "runs" / "thesis" / "annulus_8x3x1p5" / "3000.nc") as ds:
        assert (ds.attrs["design_Lf"], ds.attrs["effective_Lf"]) == (1.5, 1.0)


def test_a_new_design_is_a_config_entry(user):
    """A design of an existing type, defined only in the user's designs file (it adds to the shipped
    designs, which the workflow still finds: the free end runs beside it), runs end to end."""
    directory, _, _ = user
    for fidelity in ("thesis", "corrected"):
        for design in ("annulus_8x3x1p5", "free_end"):
            assert (directory / "results" / "tables" / fidelity / f"{design}.csv").exists(), (fidelity, design)
        with xr.open_dataset(directory / "results" / "runs" / fidelity / "annulus_8x3x1p5" / "6000.nc") as ds:
            assert ds.attrs["design_type"] == "flywheel"
            assert ds.attrs["design_ODF"] == 8.0


def test_a_corrected_only_workflow_runs_to_the_report(tmp_path):
    """fidelities: [corrected]: the published (thesis) runs are skipped with one line, not refused."""
    designs = tmp_path / "my_designs.yaml"
    designs.write_text(wf.guide_blocks("yaml")[0])
    wf.user_config(tmp_path, [designs], ["free_end", "annulus_8x3x1p5"], fidelities=("corrected",), speeds=(6000,))
    done = wf.run_user_workflow(tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    skipped = [line for line in done.stderr.splitlines() if "every published run skipped" in line]
    assert len(skipped) == 1 and "fidelity 'thesis' is not run by the workflow" in skipped[0]
    assert not (tmp_path / "results" / "tables" / "thesis").exists()
    page = (tmp_path / "reports" / "mine.html").read_text()
    assert 'id="designs-corrected-sum"' in page and 'id="designs-thesis-sum"' not in page
