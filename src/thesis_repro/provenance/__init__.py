"""Publishable provenance (docs/provenance.md): the repository as a Workflow RO-Crate
(:mod:`~thesis_repro.provenance.repository_crate`), a reproduction as a Workflow Run Crate
(:mod:`~thesis_repro.provenance.run_crate`) and the check of a published reproduction
(:mod:`~thesis_repro.provenance.verify`)."""
