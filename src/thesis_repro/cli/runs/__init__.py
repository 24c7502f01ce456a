"""``thesis-repro runs [compare | invocations | integrations | rebuild]``: the tracking store on the
command line. :mod:`~thesis_repro.cli.runs.presentation` formats runs (the table, CSV, JSON, the
comparison of two runs); :mod:`~thesis_repro.cli.runs.commands` is the argument parser and the
command handlers.
"""
