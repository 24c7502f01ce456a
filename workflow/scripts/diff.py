"""Snakemake wrapper: results/diff.md and results/diff.json (thesis_repro.diff)."""
from thesis_repro.config import load_workflow_config
from thesis_repro.diff import compute_diff, write_diff_reports
from thesis_repro.runner import guarded_job


def work(log):
    diff = compute_diff(load_workflow_config(snakemake.config), snakemake.params.results)
    write_diff_reports(diff, snakemake.output.markdown, snakemake.output.json)
    print(f"diff: exit code {diff.exit_code}", file=log)


guarded_job(snakemake.log[0], work)
