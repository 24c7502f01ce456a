"""``thesis-repro crate`` (a reproduction as a Workflow Run Crate), ``thesis-repro verify``
(check a crate or results against their recorded hashes, and re-run a sample) and
``thesis-repro repository-crate`` (the repository's Workflow RO-Crate); docs/provenance.md."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError
from thesis_repro.provenance import project
from thesis_repro.provenance.repository_crate import repository_text, stale_repository_crate
from thesis_repro.provenance.run_crate import build_run_crate
from thesis_repro.provenance.verify.command import verify

EXIT_STALE = 1


def command_crate(args: argparse.Namespace) -> int:
    """Write the run crate of a results directory."""
    results = args.results if args.results is not None else Path(load_config(args.config).results_dir)
    start = time.perf_counter()
    summary = build_run_crate(results, args.output, include_data=args.include_data, workdir=args.workdir,
                              agent=args.agent, agent_id=args.agent_id)
    print(f"wrote {summary.path}: {summary.jobs} jobs, {summary.files} files "
          f"({summary.recorded_hashes} hashes from their run records) in {time.perf_counter() - start:.1f} s")
    return 0


def command_verify(args: argparse.Namespace) -> int:
    """Check a crate or a results directory; exit 0 only when everything checked matches."""
    if args.sample is not None and args.sample < 1:
        raise ConfigError(f"--sample: {args.sample}; allowed: a whole number of cases >= 1")
    return verify(args.source, size=None if args.all else (args.sample or 8), hashes_only=args.hashes)


def command_repository_crate(args: argparse.Namespace) -> int:
    """Write (or with --check, compare) the repository's ro-crate-metadata.json."""
    path = project.REPOSITORY_ROOT / project.METADATA_FILE
    if args.check:
        if stale_repository_crate():
            print(f"{path}: not in step with the checkout; run `thesis-repro repository-crate`", file=sys.stderr)
            return EXIT_STALE
        print(f"{path}: in step with the checkout")
        return 0
    path.write_text(repository_text())
    print(f"wrote {path}")
    return 0


def add_commands(commands, add_config_argument) -> None:
    """Register ``crate``, ``verify`` and ``repository-crate`` on the ``thesis-repro`` parser."""
    crate = commands.add_parser("crate", help="write a reproduction's Workflow Run Crate",
                                description="Describe a results directory as a Workflow Run Crate (Provenance Run "
                                            "Crate 0.5): the workflow, every job, every output file with its size "
                                            "and SHA-256, the configuration, the pinned software, the host, the diff.")
    crate.add_argument("results", nargs="?", type=Path, default=None,
                       help="the results directory (default: the configuration's results_dir)")
    crate.add_argument("-o", "--output", type=Path, default=None, metavar="DIR|ZIP",
                       help="where to write the crate: a directory or a .zip file (default: the results directory "
                            "itself, the files referenced in place)")
    crate.add_argument("--include-data", action="store_true",
                       help="pack the output files into DIR or ZIP (default: refer to them where they are)")
    crate.add_argument("--workdir", type=Path, default=None,
                       help="where snakemake ran (its .snakemake/metadata has the jobs; default: the invocation's)")
    crate.add_argument("--agent", default=None, help="who ran the reproduction (default: the account name)")
    crate.add_argument("--agent-id", default=None, metavar="URI", help="their identifier, e.g. an ORCID URL")
    add_config_argument(crate)
    crate.set_defaults(handler=command_crate)

    check = commands.add_parser("verify", help="check a run crate or results: hashes, and a re-run sample",
                                description="Check every file against its recorded hashes and re-run a sample of the "
                                            "cases (one per design type and fidelity) in this environment: thesis "
                                            "fidelity bit for bit, corrected within its tolerance. Exit 0 only when "
                                            "everything checked matches.")
    check.add_argument("source", type=Path, metavar="CRATE_OR_RESULTS",
                       help="a run crate (directory or .zip) or a results directory")
    check.add_argument("--sample", type=int, default=None, metavar="N",
                       help="re-run N cases (default 8; at least one per design type and fidelity)")
    check.add_argument("--all", action="store_true", help="re-run every case")
    check.add_argument("--hashes", action="store_true",
                       help="re-run nothing: check every file against its crate and run-record hashes")
    check.set_defaults(handler=command_verify)

    repository = commands.add_parser("repository-crate", help="write the repository's ro-crate-metadata.json",
                                     description="Generate the repository's Workflow RO-Crate from the checkout.")
    repository.add_argument("--check", action="store_true",
                            help="write nothing; exit 1 when the file is not in step with the checkout")
    repository.set_defaults(handler=command_repository_crate)
