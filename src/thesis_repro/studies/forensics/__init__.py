"""The forensic search: which declared variation of the printed listings produced the
published cells that no run reproduces yet (issue 16).

A *search space* (``config/forensics/{block}.yaml``,
:data:`~thesis_repro.studies.forensics.space.FORENSICS_DIR`) names a *block* (a run of
``config/published/runs.yaml``, e.g. ``ideal_10``), the speeds of the block that are unexplained,
a base design and a finite list of *candidates*: products of ``--set`` values (``set``),
optionally crossed with axes whose keys change together (``together``, e.g. both moduli in MPa),
each crossed with every output window of ``windows``. Nothing here reads the published tables to
choose a candidate: every declared candidate is run, then all are ranked.

* **Cases.** A candidate at a speed is one ordinary case (``config.case.apply_overrides`` on the
  thesis fidelity), simulated by :func:`thesis_repro.execution.run_cases` (tracked, NetCDF, run
  record; a divergence is recorded, not an error) to
  ``{results}/forensics/runs/{fidelity}/{design}/{candidate id}/{rpm}.nc``. Identical candidates of
  two spaces (same design and overrides) are one case file. Candidates that differ only in their
  output window (:data:`~thesis_repro.studies.forensics.space.WINDOW_KEYS`) have the same
  *trajectory*: :func:`~thesis_repro.studies.forensics.cases.case_jobs` keeps them in one job,
  adjacent, so that a batched kernel can integrate them once.
* **Baselines.** A block whose cells are peak increases over another block (Table 6) needs that
  block's as-run case too; it is simulated under the same root at the path the workflow's run
  plan gives it.
* **Distance.** For each candidate a copy of the workflow's run plan points the block's as-run
  spec at the candidate's files, and :func:`thesis_repro.reproduction.diff.cells.compare_cells` (the
  diff's own comparison) compares every published cell of the block at the searched speeds
  (cells whose run, or whose peak-increase baseline, is the block). The distance is the maximum
  and the mean relative error over the cells the diff counts (not flagged, not a published 0);
  the candidate *reproduces* the block if no cell is outside the diff's tolerance or without a
  computed value. A candidate with a diverged case is ``diverged`` and ranked last.

Outputs (:func:`~thesis_repro.studies.forensics.ranking.write_forensics`):
``{results}/forensics/{block}.csv`` (every candidate, sorted), ``{block}.best.csv`` (the cells of
the best candidate) and ``summary.json``.

One job per module: :mod:`~thesis_repro.studies.forensics.space` (a search space and its
candidates), :mod:`~thesis_repro.studies.forensics.loading` (reading and validating the declared
spaces, before anything runs), :mod:`~thesis_repro.studies.forensics.cases` (the candidates' cases
and their jobs) and :mod:`~thesis_repro.studies.forensics.ranking` (the distance of every candidate
and the outputs).
"""
