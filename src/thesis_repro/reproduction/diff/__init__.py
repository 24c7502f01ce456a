"""Computed statistics against the published tables: ``thesis-repro diff`` and ``stats``.

One job per module: :mod:`~thesis_repro.reproduction.diff.cells` compares each published cell
with its computed value (the statuses, flags and tolerances), :mod:`~thesis_repro.reproduction.diff.compute`
builds the :class:`~thesis_repro.reproduction.diff.compute.Diff` of a results directory and its
summary; the writers :mod:`~thesis_repro.reproduction.diff.markdown`,
:mod:`~thesis_repro.reproduction.diff.csv_table` and :mod:`~thesis_repro.reproduction.diff.json_document`
format it, and :mod:`~thesis_repro.reproduction.diff.files` writes and reads ``results/diff.md`` and
``results/diff.json``.
"""
