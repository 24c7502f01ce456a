"""The full reproduction's wall time, from an empty results directory, and the job time per rule.

    python benchmarks/workflow.py [--cores 2] [--workdir DIR] [--keep] [-- EXTRA SNAKEMAKE ARGS]

Runs ``snakemake -j CORES`` of the repository's Snakefile in an empty working directory (a
temporary one unless ``--workdir``), as a new user gets it, and prints

* ``workflow_wall_s VALUE``: the wall time of the whole run [s];
* ``rule_job_s rule=NAME jobs=N VALUE``: the summed time of the jobs of each rule [s]
  (rules with numbered names, e.g. ``simulate_batch_3``, are summed under their stem),
  from the time stamps of Snakemake's own log, largest first;
* ``compile_s VALUE``: the time the simulation jobs spent generating, compiling or loading
  kernels (from the job logs), part of the job times above.

Numba's cache in the kernel cache directory (``THESIS_REPRO_KERNEL_CACHE``, default
``~/.cache/thesis_repro/kernels``) is used as it is: point the variable at an empty folder
to measure a cold start.
"""

from __future__ import annotations

import argparse
import datetime as dt
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
START = re.compile(r"^(?:local)?rule (\S+):$")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
FINISHED = re.compile(r"^Finished jobid: (\d+) \(Rule: (\S+)\)$")
COMPILING = re.compile(r"\(\+ ([\d.]+) s compiling or loading the kernels\)")


def job_times(log_text: str) -> dict[str, list[float]]:
    """Seconds per job, grouped by rule stem, from a Snakemake log (start and finish stamps)."""
    stamp, rule, started = None, None, {}
    per_rule: dict[str, list[float]] = defaultdict(list)
    for line in log_text.splitlines():
        if match := STAMP.match(line):
            stamp = dt.datetime.strptime(match.group(1), "%a %b %d %H:%M:%S %Y")
        elif match := START.match(line):
            rule = match.group(1)
        elif (match := JOBID.match(line)) and rule is not None:
            started[match.group(1)] = stamp
            rule = None
        elif (match := FINISHED.match(line)) and match.group(1) in started:
            stem = re.sub(r"_\d+$", "", match.group(2))
            per_rule[stem].append((stamp - started.pop(match.group(1))).total_seconds())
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
    for rule, times in sorted(job_times(log).items(), key=lambda item: -sum(item[1])):
        print(f"rule_job_s rule={rule} jobs={len(times)} {sum(times):.0f}")
    compile_s = sum(float(m.group(1)) for path in (workdir / "results" / "logs").rglob("*.log")
                    for m in COMPILING.finditer(path.read_text(errors="replace")))
    print(f"compile_s {compile_s:.1f}")
    if args.workdir is None and not args.keep:
        shutil.rmtree(workdir)


if __name__ == "__main__":
    main()
