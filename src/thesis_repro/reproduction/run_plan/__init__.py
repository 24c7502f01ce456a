"""Run configurations of the published tables (``config/published/runs.yaml``).

For each block of a published table (table × printed design heading) the file names a
*run*, and each run has two *specs*: ``as_run`` (what reproduces the printed numbers,
from the reproduction audit) and ``as_printed`` (the Appendix A listing as printed). A spec
is a design of ``config/designs.yaml`` plus ``--set KEY=VALUE`` overrides, with optional
per-speed changes, or ``unreproducible: REASON``. See the comments at the top of the file.

:func:`build_plan` validates the file against the workflow configuration (every error
names the file, the entry and the field, before anything is simulated) and resolves each
spec at each workflow speed to one result file:

* a spec whose effective case configuration equals a plain workflow run uses that file,
  ``runs/{fidelity}/{design}/{rpm}.nc``;
* any other spec is a *variant*, ``runs/{fidelity}/{design}/{variant}/{rpm}.nc``, and
  identical variant configurations share one file (compared by :attr:`~thesis_repro.config.case.Case.physics_hash`).

Paths in a plan are relative to the results directory (``results/`` by default).

One job per module: :mod:`~thesis_repro.reproduction.run_plan.plan` holds the resolved plan
(:class:`~thesis_repro.reproduction.run_plan.plan.RunPlan`, its tables and resolutions),
:mod:`~thesis_repro.reproduction.run_plan.validation` checks the file's structure, and
:mod:`~thesis_repro.reproduction.run_plan.resolution` resolves it against the workflow
configuration (:func:`~thesis_repro.reproduction.run_plan.resolution.build_plan`).
"""
