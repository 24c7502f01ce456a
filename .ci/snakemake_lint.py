"""CI: `snakemake --lint` with the lints this workflow keeps on purpose silenced, each with its reason.

Snakemake has no per-rule suppression, so this runs the linter, prints every lint it finds,
accepts those in ACCEPTED (printing the reason once) and exits 1 if any other lint remains.
"""

import subprocess
import sys

#: Lint title -> why the workflow keeps it.
ACCEPTED = {
    "Specify a conda environment or container for each rule.":
        "every rule runs in the one environment installed from requirements.lock (README); no conda on the machines",
}


def main() -> int:
    done = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], capture_output=True, text=True)
    findings = [line.strip()[2:].rstrip(":") for line in done.stdout.splitlines() + done.stderr.splitlines()
                if line.strip().startswith("* ")]
    if done.returncode not in (0, 1) or (done.returncode == 1 and not findings):
        print(done.stdout + done.stderr)
        return 1
    other = sorted({f for f in findings if f not in ACCEPTED})
    for title, reason in ACCEPTED.items():
        count = findings.count(title)
        if count:
            print(f"snakemake --lint: {count} x '{title}' accepted: {reason}")
    for title in other:
        print(f"snakemake --lint: {findings.count(title)} x '{title}'")
    return 1 if other else 0


if __name__ == "__main__":
    sys.exit(main())
