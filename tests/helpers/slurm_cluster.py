"""Start and stop a throw-away single-node Slurm cluster without systemd.

Intended for tests (pytest fixtures) on a Debian 12 machine where the
``slurm-wlm`` and ``munge`` packages are installed and the caller is root.

Everything Slurm writes (``slurm.conf``, state, spool, logs, pid files) lives
below ``workdir``.  The daemons get the configuration with ``-f``; client
commands and ordinary batch jobs find it through the ``SLURM_CONF``
environment variable, which :attr:`Cluster.env` carries.

One exception, measured with snakemake-executor-plugin-slurm-jobstep 0.6.1:
inside each Slurm job the jobstep plugin removes every ``SLURM_*`` variable
except the job ids (``SLURM_CONF`` included) before its nested ``srun``,
which then fails with "Could not establish a configuration source".  So by
default (``link_etc_conf=True``) :func:`start` also creates the symlink
``/etc/slurm/slurm.conf -> workdir/slurm.conf`` when that path is free, and
:meth:`Cluster.stop` removes it again (only if it is still our symlink).

munge uses the package's own paths (``/etc/munge/munge.key``, socket in
``/run/munge``) because its daemon must run as the ``munge`` user and Slurm
finds it at the default socket.  A munged that is already answering is
reused and left running on :meth:`Cluster.stop`.

Example::

    import slurm_cluster
    reason = slurm_cluster.missing()
    if reason:
        pytest.skip(reason)
    cluster = slurm_cluster.start(tmp_path / "slurm")
    try:
        subprocess.run(["sbatch", "--wrap", "true"], env=cluster.env, check=True)
    finally:
        cluster.stop()
"""

from __future__ import annotations

import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Self

__all__ = [
    "REQUIRED_BINARIES",
    "Cluster",
    "SlurmNotInstalled",
    "SlurmStartError",
    "missing",
    "start",
]

#: Binaries that must be on PATH (or in /usr/sbin) for :func:`start`.
REQUIRED_BINARIES: tuple[str, ...] = (
    "munged",
    "munge",
    "unmunge",
    "slurmctld",
    "slurmd",
    "sinfo",
    "squeue",
    "sbatch",
    "srun",
    "scancel",
    "scontrol",
)

MUNGE_SOCKET = Path("/run/munge/munge.socket.2")
MUNGE_PIDFILE = Path("/run/munge/munged.pid")
MUNGE_KEY = Path("/etc/munge/munge.key")
#: Default config path compiled into the Debian Slurm 22.05 binaries.
ETC_CONF = Path("/etc/slurm/slurm.conf")
_SEARCH_PATH = os.pathsep.join(
    [os.environ.get("PATH", ""), "/usr/sbin", "/sbin", "/usr/bin", "/bin"]
)


class SlurmNotInstalled(RuntimeError):
    """Raised by :func:`start` when Slurm/munge cannot be used here.

    ``str(exc)`` is a one-line reason suitable for ``pytest.skip``.
    """


class SlurmStartError(RuntimeError):
    """Raised when the daemons do not come up; the message has the log tails."""


def _which(name: str) -> str | None:
    return shutil.which(name, path=_SEARCH_PATH)


def missing() -> str | None:
    """Return why a cluster cannot be started here, or ``None`` if it can.

    Checks the binaries, the munge key, the ``munge`` user and root.
    """
    absent = [b for b in REQUIRED_BINARIES if _which(b) is None]
    if absent:
        return (
            "Slurm/munge not installed (missing: "
            + ", ".join(absent)
            + "); run .ci/install-slurm.sh"
        )
    if os.geteuid() != 0:
        return "starting slurmd/munged needs root"
    try:
        pwd.getpwnam("munge")
    except KeyError:
        return "no 'munge' user (munge package not configured)"
    if not MUNGE_KEY.exists():
        return f"munge key {MUNGE_KEY} missing (munge package not configured)"
    return None


def _mem_total_mb() -> int:
    with open("/proc/meminfo", encoding="ascii") as fh:
        for line in fh:
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) // 1024
    raise SlurmStartError("cannot read MemTotal from /proc/meminfo")


def _tail(path: Path, lines: int = 25) -> str:
    try:
        text = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        return f"  ({path}: {exc})"
    return "\n".join("  " + line for line in text[-lines:]) or "  (empty)"


def _read_pid(path: Path) -> int | None:
    try:
        return int(path.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # A zombie child of ours still answers kill(0); reap it if it is one.
    try:
        done, _ = os.waitpid(pid, os.WNOHANG)
        return done == 0
    except ChildProcessError:
        pass
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _kill_and_wait(pid: int, timeout: float = 10.0) -> None:
    """SIGTERM ``pid``, wait up to ``timeout`` s, then SIGKILL."""
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not _alive(pid):
            return
        time.sleep(0.1)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        return
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and _alive(pid):
        time.sleep(0.1)


def _munge_works() -> bool:
    try:
        cred = subprocess.run(
            ["munge", "-n"], capture_output=True, timeout=5, check=True
        ).stdout
        subprocess.run(
            ["unmunge"], input=cred, capture_output=True, timeout=5, check=True
        )
    except (subprocess.SubprocessError, OSError):
        return False
    return True


@dataclass
class Cluster:
    """A running single-node cluster started by :func:`start`."""

    workdir: Path
    conf: Path
    nodename: str
    partition: str
    cpus: int
    real_memory_mb: int
    pidfiles: dict[str, Path] = field(default_factory=dict)
    logfiles: dict[str, Path] = field(default_factory=dict)
    #: pids of the daemons this object started, by name (munged only if ours).
    pids: dict[str, int] = field(default_factory=dict)
    startup_seconds: float = 0.0
    #: the /etc/slurm/slurm.conf symlink this object created, if any.
    etc_link: Path | None = None
    _stopped: bool = False

    @property
    def env(self) -> dict[str, str]:
        """``os.environ`` plus ``SLURM_CONF``; pass as ``env=`` to subprocesses."""
        env = dict(os.environ)
        env["SLURM_CONF"] = str(self.conf)
        env["PATH"] = _SEARCH_PATH
        return env

    def run(self, *cmd: str, timeout: float = 30, check: bool = True) -> str:
        """Run a Slurm client command against this cluster; return stdout."""
        return subprocess.run(
            list(cmd),
            env=self.env,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=check,
        ).stdout

    def logs(self, lines: int = 25) -> str:
        """Tails of the daemon logs (for error messages)."""
        return "\n".join(
            f"--- {name} ({path}):\n{_tail(path, lines)}"
            for name, path in self.logfiles.items()
        )

    def _cancel_all_jobs(self, timeout: float = 15.0) -> None:
        try:
            ids = self.run("squeue", "-h", "-o", "%i", timeout=10).split()
            if ids:
                self.run("scancel", *ids, timeout=10, check=False)
            deadline = time.monotonic() + timeout
            while ids and time.monotonic() < deadline:
                time.sleep(0.5)
                ids = self.run("squeue", "-h", "-o", "%i", timeout=10).split()
        except (subprocess.SubprocessError, OSError):
            pass

    def stop(self) -> None:
        """Cancel remaining jobs and stop the daemons this object started.

        Uses the pids from the pid files (or those recorded at start).  Safe to
        call more than once; never raises for daemons that are already gone.
        """
        if self._stopped:
            return
        self._stopped = True
        if self.pids.get("slurmctld") and _alive(self.pids["slurmctld"]):
            self._cancel_all_jobs()
        for name in ("slurmd", "slurmctld", "munged"):
            pid = _read_pid(self.pidfiles[name]) if name in self.pidfiles else None
            recorded = self.pids.get(name)
            if name not in self.pids:
                continue  # not ours (a pre-existing munged)
            for p in {pid, recorded} - {None}:
                _kill_and_wait(p)  # type: ignore[arg-type]
        self._remove_etc_link()
        # The daemons are not our children: once dead they stay zombies until
        # PID 1 reaps them (measured: a few seconds here). Wait for that, so a
        # `pgrep slurm` right after stop() is empty; never fail on it.
        deadline = time.monotonic() + 10
        for p in self.pids.values():
            while Path(f"/proc/{p}").exists() and time.monotonic() < deadline:
                time.sleep(0.2)

    def _remove_etc_link(self) -> None:
        link = self.etc_link
        if link is None:
            return
        try:
            if link.is_symlink() and Path(os.readlink(link)) == self.conf:
                link.unlink()
        except OSError:
            pass
        self.etc_link = None

    def save(self) -> Path:
        """Write ``workdir/cluster.json`` so another process can :meth:`load` it."""
        path = self.workdir / "cluster.json"
        data = {
            "workdir": str(self.workdir),
            "conf": str(self.conf),
            "nodename": self.nodename,
            "partition": self.partition,
            "cpus": self.cpus,
            "real_memory_mb": self.real_memory_mb,
            "pidfiles": {k: str(v) for k, v in self.pidfiles.items()},
            "logfiles": {k: str(v) for k, v in self.logfiles.items()},
            "pids": self.pids,
            "startup_seconds": self.startup_seconds,
            "etc_link": str(self.etc_link) if self.etc_link else None,
        }
        path.write_text(json.dumps(data, indent=1))
        return path

    @classmethod
    def load(cls, workdir: str | os.PathLike[str]) -> Cluster:
        """Rebuild a :class:`Cluster` saved by :meth:`save` (e.g. to stop it)."""
        data = json.loads((Path(workdir) / "cluster.json").read_text())
        return cls(
            workdir=Path(data["workdir"]),
            conf=Path(data["conf"]),
            nodename=data["nodename"],
            partition=data["partition"],
            cpus=data["cpus"],
            real_memory_mb=data["real_memory_mb"],
            pidfiles={k: Path(v) for k, v in data["pidfiles"].items()},
            logfiles={k: Path(v) for k, v in data["logfiles"].items()},
            pids={k: int(v) for k, v in data["pids"].items()},
            startup_seconds=data["startup_seconds"],
            etc_link=Path(data["etc_link"]) if data["etc_link"] else None,
        )

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def write_conf(
    workdir: Path,
    nodename: str,
    cpus: int,
    real_memory_mb: int,
    partition: str = "debug",
    ctld_port: int = 6817,
    slurmd_port: int = 6818,
    min_job_age: int = 300,
) -> Path:
    """Write ``workdir/slurm.conf`` for one node and return its path."""
    d = workdir
    conf = d / "slurm.conf"
    conf.write_text(
        f"""# generated by slurm_cluster.py: single-node test cluster
ClusterName=testcluster
SlurmctldHost={nodename}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge={min_job_age}
DefMemPerCPU=1000
SchedulerType=sched/backfill
# sbatch jobs are otherwise scheduled in batches up to 3 s late (measured)
SchedulerParameters=batch_sched_delay=0
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool/slurmd
SlurmctldPidFile={d}/run/slurmctld.pid
SlurmdPidFile={d}/run/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName={nodename} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={real_memory_mb} State=UNKNOWN
PartitionName={partition} Nodes={nodename} Default=YES MaxTime=INFINITE State=UP
"""
    )
    return conf


def _start_munged(logfile: Path) -> int | None:
    """Start munged as the munge user unless one answers; return its pid if ours."""
    if _munge_works():
        return None
    munge = pwd.getpwnam("munge")
    for d in (MUNGE_SOCKET.parent, Path("/var/lib/munge"), Path("/var/log/munge")):
        d.mkdir(parents=True, exist_ok=True)
        os.chown(d, munge.pw_uid, munge.pw_gid)
    with open(logfile, "ab") as out:
        subprocess.run(
            [_which("munged") or "munged"],
            user=munge.pw_uid,
            group=munge.pw_gid,
            extra_groups=[],
            stdout=out,
            stderr=out,
            timeout=20,
            check=True,
        )  # daemonizes: returns once the socket is ready
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        pid = _read_pid(MUNGE_PIDFILE)
        if pid and _munge_works():
            return pid
        time.sleep(0.1)
    raise SlurmStartError(
        "munged did not come up:\n" + _tail(Path("/var/log/munge/munged.log"))
    )


def start(
    workdir: str | os.PathLike[str],
    *,
    timeout: float = 60.0,
    partition: str = "debug",
    ctld_port: int = 6817,
    slurmd_port: int = 6818,
    min_job_age: int = 300,
    link_etc_conf: bool = True,
) -> Cluster:
    """Configure and start munged, slurmctld and slurmd; wait for ``idle``.

    Raises :class:`SlurmNotInstalled` (reason for ``pytest.skip``) when the
    packages are absent, and :class:`SlurmStartError` with the daemon logs'
    tails when the node does not become idle within ``timeout`` seconds.
    On any error the daemons started so far are stopped again.

    ``link_etc_conf``: symlink ``/etc/slurm/slurm.conf`` to the generated
    config (needed for Snakemake's slurm-jobstep plugin, see module doc).
    Raises :class:`SlurmStartError` if that path holds a foreign file.
    """
    reason = missing()
    if reason:
        raise SlurmNotInstalled(reason)
    t0 = time.monotonic()
    wd = Path(workdir).resolve()
    for sub in ("state", "spool/slurmd", "run", "log"):
        (wd / sub).mkdir(parents=True, exist_ok=True)
    nodename = socket.gethostname().split(".")[0]
    cpus = os.cpu_count() or 1
    mem = int(_mem_total_mb() * 0.9)
    conf = write_conf(
        wd, nodename, cpus, mem, partition, ctld_port, slurmd_port, min_job_age
    )
    cluster = Cluster(
        workdir=wd,
        conf=conf,
        nodename=nodename,
        partition=partition,
        cpus=cpus,
        real_memory_mb=mem,
        pidfiles={
            "munged": MUNGE_PIDFILE,
            "slurmctld": wd / "run/slurmctld.pid",
            "slurmd": wd / "run/slurmd.pid",
        },
        logfiles={
            "munged": Path("/var/log/munge/munged.log"),
            "slurmctld": wd / "log/slurmctld.log",
            "slurmd": wd / "log/slurmd.log",
            "daemon stdout/stderr": wd / "log/daemons.out",
        },
    )
    out_path = wd / "log/daemons.out"
    try:
        if link_etc_conf:
            if ETC_CONF.is_symlink() and not ETC_CONF.exists():
                ETC_CONF.unlink()  # dangling link left by an earlier crash
            if ETC_CONF.exists() or ETC_CONF.is_symlink():
                if ETC_CONF.resolve() != conf:
                    raise SlurmStartError(
                        f"{ETC_CONF} exists and is not ours; remove it or pass "
                        "link_etc_conf=False (Snakemake jobs then cannot srun)"
                    )
            else:
                ETC_CONF.parent.mkdir(parents=True, exist_ok=True)
                ETC_CONF.symlink_to(conf)
            cluster.etc_link = ETC_CONF
        pid = _start_munged(out_path)
        if pid is not None:
            cluster.pids["munged"] = pid
        env = cluster.env
        for name, cmd in (
            ("slurmctld", [_which("slurmctld") or "slurmctld", "-c", "-f", str(conf)]),
            ("slurmd", [_which("slurmd") or "slurmd", "-f", str(conf), "-N", nodename]),
        ):
            with open(out_path, "ab") as out:
                rc = subprocess.run(
                    cmd, env=env, stdout=out, stderr=out, timeout=30, check=False
                ).returncode
            deadline = time.monotonic() + 10
            pid = None
            while time.monotonic() < deadline:
                pid = _read_pid(cluster.pidfiles[name])
                if pid and _alive(pid):
                    break
                time.sleep(0.1)
            if not pid or not _alive(pid):
                raise SlurmStartError(
                    f"{name} did not start (exit code {rc}):\n" + cluster.logs()
                )
            cluster.pids[name] = pid
        deadline = t0 + timeout
        state = ""
        while time.monotonic() < deadline:
            try:
                state = cluster.run("sinfo", "-h", "-o", "%T", timeout=10).strip()
            except subprocess.SubprocessError as exc:
                state = f"sinfo failed: {exc}"
            if state == "idle":
                break
            time.sleep(0.3)
        else:
            raise SlurmStartError(
                f"node not idle after {timeout:.0f}s (sinfo: {state!r}):\n"
                + cluster.logs()
            )
    except BaseException:
        cluster.stop()
        raise
    cluster.startup_seconds = time.monotonic() - t0
    cluster.save()
    return cluster


def _main(argv: list[str]) -> int:
    """CLI: ``up DIR`` (start, leave running), ``down DIR``, or ``smoke``."""
    import tempfile

    cmd = argv[0] if argv else "smoke"
    if cmd == "down" and len(argv) == 2:
        Cluster.load(argv[1]).stop()
        return 0
    why = missing()
    if why:
        print(why)
        return 2
    if cmd == "up" and len(argv) == 2:
        c = start(argv[1])
        print(f"up in {c.startup_seconds:.2f}s; export SLURM_CONF={c.conf}")
        return 0
    if cmd != "smoke":
        print("usage: slurm_cluster.py [smoke | up DIR | down DIR]")
        return 2
    with tempfile.TemporaryDirectory(prefix="slurm-") as tmp:
        c = start(tmp)
        try:
            print(f"cluster up in {c.startup_seconds:.2f}s: {c.conf}")
            print(c.run("sinfo"))
            t = time.monotonic()
            out = c.run("srun", "-t", "1", "hostname").strip()
            print(out, f"(srun {time.monotonic() - t:.2f}s)")
        finally:
            c.stop()
    return 0


if __name__ == "__main__":
    import sys

    sys.exit(_main(sys.argv[1:]))
