"""``thesis-repro verify``: were these numbers made by this code with these settings?

The source is a run crate (a directory with ``ro-crate-metadata.json``, or its ``.zip``) or a
results directory. Two checks (docs/provenance.md):

* **hashes** (always; alone with ``--hashes``): every file a crate lists against its SHA-256 in
  the crate, and every case file against its run record: the file's SHA-256 as written, else
  the SHA-256 of its data variables (:func:`thesis_repro.storage.tracking.data_sha256`). A file
  that no longer matches is named with the command that regenerates it.
* **re-run** (unless ``--hashes``): a sample of the cases (by default one per design type and
  fidelity, the fastest of each; ``--sample N`` more, ``--all`` every case) is simulated again
  from its recorded configuration in this environment and its data hash compared with the
  record's. The thesis fidelity must match bit for bit; the corrected fidelity may differ in
  the last bits under other numpy/numba/LLVM versions and passes within
  :data:`~thesis_repro.provenance.verify.rerun.CORRECTED_RTOL` of each data variable's largest
  magnitude.

One module per job: ``source.py`` (opening a crate or a results directory: its case files and
listed files), ``hashes.py`` (the hash check), ``rerun.py`` (the sample and its re-run),
``command.py`` (:func:`~thesis_repro.provenance.verify.command.verify`: both, and the report).
"""
