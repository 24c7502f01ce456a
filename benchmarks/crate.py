"""The run crate's build time and verify's time on a results directory of a workflow run.

    python benchmarks/crate.py RESULTS [--workdir DIR] [--rerun]

Writes the crate into RESULTS (as the workflow's last step does) and prints

* ``crate_build_s VALUE``: :func:`thesis_repro.provenance.run_crate.build_run_crate` [s], the
  package already imported; ``crate_files N``, ``crate_recorded_hashes N`` (case files whose
  SHA-256 came from their run records), ``crate_jobs N``;
* ``verify_hashes_s VALUE``: ``thesis-repro verify RESULTS --hashes`` in-process [s] (every file
  re-read); with ``--rerun`` also ``verify_s VALUE``, the default sample re-run included.

Measured on the full reproduction (1362 files, 60 jobs) in docs/provenance.md.
"""

from __future__ import annotations

import argparse
import time

from thesis_repro.provenance.run_crate import build_run_crate
from thesis_repro.provenance.verify.command import verify


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results")
    parser.add_argument("--workdir", default=None)
    parser.add_argument("--rerun", action="store_true")
    args = parser.parse_args()
    start = time.perf_counter()
    summary = build_run_crate(args.results, workdir=args.workdir)
    print(f"crate_build_s {time.perf_counter() - start:.2f}")
    print(f"crate_files {summary.files}\ncrate_recorded_hashes {summary.recorded_hashes}\ncrate_jobs {summary.jobs}")
    start = time.perf_counter()
    status = verify(args.results, hashes_only=True, out=lambda line: None)
    print(f"verify_hashes_s {time.perf_counter() - start:.2f} (exit {status})")
    if args.rerun:
        start = time.perf_counter()
        status = verify(args.results, out=lambda line: None)
        print(f"verify_s {time.perf_counter() - start:.2f} (exit {status})")


if __name__ == "__main__":
    main()
