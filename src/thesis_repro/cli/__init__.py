"""The ``thesis-repro`` command line (:mod:`.main`), one module per group of subcommands.
"""
