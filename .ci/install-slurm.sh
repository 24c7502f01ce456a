#!/usr/bin/env bash
# Install what the single-node Slurm test (tests/workflow/test_slurm.py) needs: the Debian 12
# packages slurm-wlm (slurmctld, slurmd, client commands), munge (authentication daemon and key)
# and rsync (snakemake-storage-plugin-fs shells out to it). The packages start no service (no
# systemd here): the test starts and stops the daemons itself (tests/helpers/slurm_cluster.py).
# The Snakemake plugins are the project's `cluster` extra (pyproject.toml).
# Idempotent; measured on a fresh machine: about 15 s (apt-get update and the three packages).
# Needs root; without it (or without apt-get) nothing is installed and the test skips.
set -euo pipefail

if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
    echo "install-slurm.sh: not root or no apt-get: Slurm not installed (tests/workflow/test_slurm.py skips)"
    exit 0
fi
need=()
for pkg in slurm-wlm munge rsync; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || need+=("$pkg")
done
if [ "${#need[@]}" -gt 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${need[@]}"
else
    echo "install-slurm.sh: slurm-wlm munge rsync already installed"
fi
