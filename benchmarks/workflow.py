"""The full reproduction's wall time, from an empty results directory, and the job time per rule.

    python benchmarks/workflow.py [--cores 2] [--workdir DIR] [--keep] [-- EXTRA SNAKEMAKE ARGS]

Runs ``snakemake -j CORES`` of the repository's Snakefile in an empty working directory (a
temporary one unless ``--workdir``), as a new user gets it, and prints

* ``workflow_wall_s VALUE``: the wall time of the whole run [s];
* ``rule_job_s rule=NAME jobs=N VALUE``: the summed wall time of the jobs of each rule [s], and
  ``rule_max_rss_mb rule=NAME jobs=N VALUE``: the largest peak memory of one of its jobs [MB]
  (what a cluster allocation must hold beside Snakemake itself), and ``rule_longest_job_s
  rule=NAME VALUE``, from Snakemake's own benchmark files of the jobs (``{results}/benchmarks/``:
  ``{rule}.tsv``, or ``{rule}/{job}.tsv`` for a rule of several jobs), largest time first;
* ``compile_s VALUE``: the time the simulation jobs spent generating, compiling or loading
  kernels (from the job logs), part of the job times above.

Numba's cache in the kernel cache directory (``THESIS_REPRO_KERNEL_CACHE``, default
``~/.cache/thesis_repro/kernels``) is used as it is: point the variable at an empty folder
to measure a cold start.
"""

from __future__ import annotations

import argparse
import csv
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
COMPILING = re.compile(r"\(\+ ([\d.]+) s compiling or loading the kernels\)")


def rule_benchmarks(directory: Path) -> dict[str, list[tuple[float, float]]]:
    """``(s, max_rss MB)`` of every job, grouped by rule, from the benchmark files under
    ``directory``: ``{rule}.tsv`` for a rule of one job, ``{rule}/{job}.tsv`` for the others."""
    per_rule: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for path in sorted(directory.rglob("*.tsv")):
        rule = path.relative_to(directory).parts[0].removesuffix(".tsv")
        with path.open() as handle:
            for row in csv.DictReader(handle, delimiter="\t"):
                rss = float(row["max_rss"]) if row["max_rss"] not in ("", "-", "NA") else float("nan")
                per_rule[rule].append((float(row["s"]), rss))
    return per_rule


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--workdir", type=Path, help="working directory (default: a new temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary working directory")
    parser.add_argument("extra", nargs="*", help="more snakemake arguments (after --)")
    args = parser.parse_args()
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="thesis-repro-workflow-"))
    workdir.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
               "-j", str(args.cores), *args.extra]
    print("#", " ".join(command), flush=True)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.perf_counter() - start
    log = done.stdout + done.stderr
    (workdir / "benchmark-snakemake.log").write_text(log)
    if done.returncode != 0:
        print(log[-3000:], file=sys.stderr)
        raise SystemExit(f"snakemake failed (exit {done.returncode}); log in {workdir}/benchmark-snakemake.log")
    print(f"workflow_wall_s {wall:.1f}")
    benchmarks = rule_benchmarks(workdir / "results" / "benchmarks")
    for rule, jobs in sorted(benchmarks.items(), key=lambda item: -sum(s for s, _ in item[1])):
        print(f"rule_job_s rule={rule} jobs={len(jobs)} {sum(s for s, _ in jobs):.1f}")
    for rule, jobs in sorted(benchmarks.items()):
        print(f"rule_max_rss_mb rule={rule} jobs={len(jobs)} {max(rss for _, rss in jobs):.0f}")
        print(f"rule_longest_job_s rule={rule} {max(s for s, _ in jobs):.1f}")
    compile_s = sum(float(m.group(1)) for path in (workdir / "results" / "logs").rglob("*.log")
                    for m in COMPILING.finditer(path.read_text(errors="replace")))
    print(f"compile_s {compile_s:.1f}")
    if args.workdir is None and not args.keep:
        shutil.rmtree(workdir)


if __name__ == "__main__":
    main()
