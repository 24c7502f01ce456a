"""Provenance of a run: code version, environment, host."""

from __future__ import annotations

import functools
import importlib.metadata
import os
import platform
import socket
import subprocess
from pathlib import Path

#: The package's own folder: its git checkout (if any) is the code version of every result.
SOURCE_DIR = Path(__file__).resolve().parent
#: The commit recorded when the package is not run from a git checkout (an installed wheel).
NOT_A_CHECKOUT = "not a git checkout"

#: Packages whose versions are recorded with every result.
TRACKED_PACKAGES = ("thesis-repro", "numpy", "scipy", "numba", "llvmlite", "xarray", "netCDF4", "snakemake",
                    "matplotlib", "jinja2")


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(["git", *args], cwd=SOURCE_DIR, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


@functools.lru_cache(maxsize=1)
def code_version() -> dict:
    """``{"git_commit": sha or NOT_A_CHECKOUT, "git_dirty": bool}`` of the package's checkout.

    Generated results (``results/``, ``reports/``) are ignored by git, so running the
    workflow does not make the tree dirty.
    """
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no")
    return {"git_commit": commit or NOT_A_CHECKOUT, "git_dirty": bool(status) if status is not None else True}


@functools.lru_cache(maxsize=1)
def package_versions() -> dict:
    """Installed versions of :data:`TRACKED_PACKAGES` (``"not installed"`` if absent)."""
    versions = {}
    for name in TRACKED_PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    versions["python"] = platform.python_version()
    return versions


def host() -> dict:
    """Host name, platform and processor count."""

    return {"hostname": socket.gethostname(), "platform": platform.platform(), "cpu_count": os.cpu_count() or 0}
