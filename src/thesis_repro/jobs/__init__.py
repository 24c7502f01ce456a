"""Every Snakemake entry point: one function per rule, called by ``workflow/scripts/*.py``;
one module per kind of job, so that a job imports only what it uses (a simulation job neither
matplotlib nor jinja2).

Each job loads the workflow configuration (:func:`thesis_repro.config.loader.load_workflow_config`),
does its work and writes its outputs; a configuration error, a bad value, a divergence that
is not a result or a tracking-store problem ends the job with a one-line message in its log
and on stderr (:func:`guarded_job`), never a traceback. This package and :mod:`thesis_repro.cli`
are the only ones that may import every layer.
"""
