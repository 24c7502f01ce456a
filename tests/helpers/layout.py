"""The results layout spelled out by hand: where each product of
:class:`thesis_repro.storage.layout.Layout` lives (tests/storage/test_layout.py checks the class
against it, tests/architecture/test_rules_results_paths.py the rules)."""

#: Every product of a Layout of ``results`` (the method's arguments, if any) and where it lives.
EXPECTED = {
    "runs_root": ((), "results/runs"),
    "run": (("thesis", "free_end", 1500.0), "results/runs/thesis/free_end/1500.nc"),
    "runs_dir": (("thesis", "free_end"), "results/runs/thesis/free_end"),
    "tables_root": ((), "results/tables"),
    "tables_dir": (("corrected",), "results/tables/corrected"),
    "diff_markdown": ((), "results/diff.md"),
    "diff_json": ((), "results/diff.json"),
    "ablation_root": ((), "results/ablation"),
    "runs_file": ((), "results/runs.yaml"),
    "divergence": ((), "results/findings/elastomer_divergence.json"),
    "modes": ((), "results/beyond/modes.nc"),
    "campbell": ((), "results/beyond/campbell.nc"),
    "agreement": ((), "results/beyond/agreement.nc"),
    "sweep": (("roller_1",), "results/beyond/sweep/roller_1.nc"),
    "tuning": (("elastomer_1",), "results/beyond/tuning/elastomer_1.nc"),
    "grid_table": (("roller_map",), "results/study/roller_map.csv"),
    "grid_best": (("roller_map",), "results/study/roller_map.json"),
    "robustness_table": ((), "results/study/robustness.csv"),
    "robustness_outcomes": ((), "results/study/robustness.json"),
    "robustness_evaluation": ((3,), "results/study/robustness/evaluation_3.nc"),
    "robustness_rk4": ((), "results/study/robustness/rk4_check.nc"),
    "forensics_dir": ((), "results/forensics"),
    "forensics": (("runs/thesis/free_end/ab12/4500.nc",), "results/forensics/runs/thesis/free_end/ab12/4500.nc"),
    "forensics_summary": ((), "results/forensics/summary.json"),
    "forensics_ranking": (("table4",), "results/forensics/table4.csv"),
    "forensics_best": (("table4",), "results/forensics/table4.best.csv"),
    "log": (("tables/{fidelity}",), "results/logs/tables/{fidelity}.log"),
    "benchmark": (("design_tables/{fidelity}",), "results/benchmarks/design_tables/{fidelity}.tsv"),
    "tracking_store": ((), "results/tracking.sqlite"),
    "invocations_dir": ((), "results/tracking/invocations"),
    "invocation": ((7,), "results/tracking/invocations/7.json"),
    "run_crate": ((), "results/ro-crate-metadata.json"),
}
