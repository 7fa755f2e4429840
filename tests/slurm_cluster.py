"""A throw-away, single-node *real* Slurm cluster for tests.

``slurm_cluster()`` is a context manager that

1. installs Debian's ``slurmctld slurmd slurm-client munge`` with apt if they are
   missing (only as root, only where ``apt-get`` exists, with a timeout),
2. writes a private ``slurm.conf`` for a one-node cluster on 127.0.0.1 into a fresh
   temporary directory (state, spool, logs, pid files, munge key and socket all live
   there). The only thing outside it is a symlink ``/etc/slurm/slurm.conf`` -> that
   file while the cluster runs (made only if no such file exists; removed on exit):
   the Slurm jobstep executor strips ``SLURM_CONF`` before its nested ``srun``, which
   then only finds the default path,
3. starts ``munged`` (as user ``munge``), ``slurmctld`` and ``slurmd`` (as root) in the
   background without systemd,
4. waits until ``sinfo`` reports the node ``idle``,
5. exports ``SLURM_CONF`` so every Slurm client started from this process (and from
   Snakemake, and from the batch jobs it submits) talks to this cluster, and yields a
   :class:`SlurmCluster`,
6. on exit -- also when the body raised -- cancels remaining jobs, stops the daemons by
   their pids, restores the environment and deletes the temporary directory.

Daemons left over by an earlier aborted run (recognised by their command line, which
names a ``stochsep-slurm-`` directory) are stopped before a new cluster starts.

Where the cluster cannot be had (not root, no apt-get, install failed) it raises
:class:`SlurmUnavailable`; the pytest fixture ``slurm`` turns that into a skip, or
into a failure when ``STOCHSEP_REQUIRE_SLURM=1`` (set that in CI so a broken setup
cannot pass silently as "skipped").

Slurm's accounting daemon is *not* run. Snakemake's Slurm executor must therefore be
told to poll with ``squeue`` (``--slurm-status-command squeue``); ``MinJobAge`` is
raised so finished jobs stay visible to ``squeue`` long enough. See
:data:`SNAKEMAKE_SLURM_ARGS`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import pwd
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

#: Packages that provide everything the harness runs.
APT_PACKAGES = ("slurmctld", "slurmd", "slurm-client", "munge")
#: Executables that must be on PATH afterwards.
REQUIRED_TOOLS = (
    "munged",
    "slurmctld",
    "slurmd",
    "sinfo",
    "sbatch",
    "squeue",
    "scontrol",
    "scancel",
)
#: Every run's directory starts with this; used to recognise our own stale daemons.
DIR_PREFIX = "stochsep-slurm-"
DEFAULT_PARTITION = "ci"
#: Non-default ports so a system-wide Slurm (if any) is never disturbed.
SLURMCTLD_PORT = 16817
SLURMD_PORT = 16818
#: Finished jobs stay in slurmctld (and so in ``squeue --states=all``) this long.
MIN_JOB_AGE = 900

#: Extra Snakemake arguments this accounting-less cluster needs. ``squeue`` is used
#: for status polling (there is no slurmdbd, so ``sacct`` fails and the plugin would
#: wait forever); the first status check comes after 2 s instead of the default 40 s.
#: The plugin (2.8.0) silently falls back to sacct when MinJobAge < 3 * the initial
#: interval, so MIN_JOB_AGE must stay well above that.
SNAKEMAKE_SLURM_ARGS = (
    "--slurm-status-command",
    "squeue",
    "--slurm-init-seconds-before-status-checks",
    "2",
    "--slurm-keep-successful-logs",
)

_DAEMON_NAMES = ("slurmd", "slurmctld", "munged", "slurmstepd")

#: Where Slurm clients look when SLURM_CONF is unset. The Slurm jobstep executor strips
#: every SLURM_* variable (SLURM_CONF too) before its nested ``srun``, so inside jobs
#: only this path works: while the cluster runs it is a symlink to our slurm.conf
#: (only if no real file is there; removed again on exit).
SYSTEM_CONF = Path("/etc/slurm/slurm.conf")


class SlurmUnavailable(RuntimeError):
    """The machine cannot host the test cluster (reason in the message)."""


@dataclasses.dataclass(frozen=True)
class SlurmCluster:
    base_dir: Path
    conf: Path
    hostname: str
    partition: str
    cpus: int
    real_memory_mb: int
    pids: dict[str, int]
    setup_seconds: float

    @property
    def env(self) -> dict[str, str]:
        """Environment variables a Slurm client needs to reach this cluster."""
        return {"SLURM_CONF": str(self.conf)}

    def log(self, name: str, lines: int = 40) -> str:
        """Last ``lines`` lines of one daemon log (``slurmctld``, ``slurmd``, ``munged``)."""
        return _tail(self.base_dir / "log" / f"{name}.log", lines)

    def logs(self, lines: int = 40) -> str:
        return "\n".join(
            f"----- {name}.log -----\n{self.log(name, lines)}"
            for name in ("slurmctld", "slurmd", "munged")
        )


# --------------------------------------------------------------------------- helpers


def _tail(path: Path, lines: int) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    except OSError as exc:
        return f"<{path}: {exc}>"


def _run(cmd, *, timeout: float, env=None, check=True) -> subprocess.CompletedProcess:
    return subprocess.run(
        cmd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        check=check,
        stdin=subprocess.DEVNULL,
    )


def _missing_tools() -> list[str]:
    return [t for t in REQUIRED_TOOLS if shutil.which(t) is None]


def ensure_installed(timeout: float = 600) -> None:
    """Install the Slurm/munge packages with apt if any tool is missing."""
    if not _missing_tools():
        return
    if os.geteuid() != 0:
        raise SlurmUnavailable(f"not root, and missing {', '.join(_missing_tools())}")
    if shutil.which("apt-get") is None:
        raise SlurmUnavailable(f"no apt-get, and missing {', '.join(_missing_tools())}")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    deadline = time.monotonic() + timeout
    steps = (
        ["apt-get", "update", "-qq"],
        ["apt-get", "install", "-y", "-qq", "--no-install-recommends", *APT_PACKAGES],
    )
    for cmd in steps:
        remaining = deadline - time.monotonic()
        try:
            proc = _run(cmd, timeout=max(remaining, 1), env=env, check=False)
        except subprocess.TimeoutExpired:
            raise SlurmUnavailable(f"`{' '.join(cmd)}` timed out after {timeout:.0f} s") from None
        if proc.returncode != 0:
            raise SlurmUnavailable(
                f"`{' '.join(cmd)}` failed ({proc.returncode}): {proc.stderr.strip()[-800:]}"
            )
    if _missing_tools():
        raise SlurmUnavailable(f"still missing after apt: {', '.join(_missing_tools())}")


def _proc_cmdline(pid: int) -> str:
    try:
        return (
            Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        )
    except OSError:
        return ""


def _proc_comm(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return ""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # a zombie is not alive for our purposes
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        return stat.rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def _stop_pid(pid: int, timeout: float = 10.0) -> None:
    """SIGTERM one pid, SIGKILL it if it is still there after ``timeout``."""
    for sig, wait in ((signal.SIGTERM, timeout), (signal.SIGKILL, 5.0)):
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            return
        end = time.monotonic() + wait
        while time.monotonic() < end:
            with contextlib.suppress(ChildProcessError):
                os.waitpid(pid, os.WNOHANG)  # reap our own children
            if not _alive(pid):
                return
            time.sleep(0.1)


def _stale_daemon_pids() -> list[int]:
    """Pids of daemons from an earlier run of this harness (any run, aborted or not)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        pid = int(entry.name)
        if pid == os.getpid():
            continue
        if _proc_comm(pid) in _DAEMON_NAMES and f"/{DIR_PREFIX}" in _proc_cmdline(pid):
            found.append(pid)
    return found


def stop_stale_daemons() -> list[int]:
    pids = _stale_daemon_pids()
    # slurmd before slurmctld before munged, so no daemon loses its peer mid-shutdown
    order = {name: i for i, name in enumerate(_DAEMON_NAMES)}
    pids.sort(key=lambda p: order.get(_proc_comm(p), 99))
    for pid in pids:
        _stop_pid(pid)
    for old in Path(tempfile.gettempdir()).glob(f"{DIR_PREFIX}*"):
        shutil.rmtree(old, ignore_errors=True)
    _remove_conf_link(None)
    return pids


def _our_link(target_dir: Path | None) -> bool:
    """Whether SYSTEM_CONF is a symlink made by this harness (for ``target_dir``, or any)."""
    if not SYSTEM_CONF.is_symlink():
        return False
    target = os.readlink(SYSTEM_CONF)
    if target_dir is not None:
        return target == str(target_dir / "slurm.conf")
    return f"/{DIR_PREFIX}" in target


def _remove_conf_link(target_dir: Path | None) -> None:
    if _our_link(target_dir):
        with contextlib.suppress(FileNotFoundError):
            SYSTEM_CONF.unlink()


def _link_system_conf(conf: Path) -> None:
    if SYSTEM_CONF.exists() or SYSTEM_CONF.is_symlink():
        raise SlurmUnavailable(
            f"{SYSTEM_CONF} already exists (a real Slurm installation?); not replacing it"
        )
    SYSTEM_CONF.parent.mkdir(parents=True, exist_ok=True)
    SYSTEM_CONF.symlink_to(conf)


def _real_memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            total = int(line.split()[1]) // 1024
            # leave headroom; slurmd drains a node that has less than configured
            return max(total - max(total // 20, 256), 256)
    raise SlurmUnavailable("cannot read MemTotal from /proc/meminfo")


def write_slurm_conf(
    base: Path, *, hostname: str, partition: str, cpus: int, real_memory_mb: int, munge_socket: Path
) -> Path:
    for sub in ("state", "spool", "log", "run"):
        (base / sub).mkdir(parents=True, exist_ok=True)
    def_mem = max(real_memory_mb // max(cpus, 1) // 4, 100)
    conf = f"""\
# Generated by tests/slurm_cluster.py -- single-node throw-away cluster
ClusterName=stochsep-ci
SlurmctldHost={hostname}(127.0.0.1)
SlurmctldPort={SLURMCTLD_PORT}
SlurmdPort={SLURMD_PORT}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={munge_socket}
StateSaveLocation={base}/state
SlurmdSpoolDir={base}/spool/%n
SlurmctldPidFile={base}/run/slurmctld.pid
SlurmdPidFile={base}/run/slurmd.pid
SlurmctldLogFile={base}/log/slurmctld.log
SlurmdLogFile={base}/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# no cgroups, no systemd
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SlurmdParameters=config_overrides
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU={def_mem}
# keep finished jobs visible to squeue (no accounting => no sacct)
MinJobAge={MIN_JOB_AGE}
KillWait=5
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=60
NodeName={hostname} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={real_memory_mb} State=UNKNOWN
PartitionName={partition} Nodes={hostname} Default=YES MaxTime=INFINITE State=UP
"""
    path = base / "slurm.conf"
    path.write_text(conf)
    return path


def _start_munged(base: Path) -> tuple[subprocess.Popen, Path]:
    mdir = base / "munge"
    mdir.mkdir(mode=0o700)
    pw = pwd.getpwnam("munge")
    os.chown(mdir, pw.pw_uid, pw.pw_gid)
    key = mdir / "munge.key"
    if shutil.which("mungekey"):
        _run(["mungekey", "--create", f"--keyfile={key}"], timeout=30)
    else:
        key.write_bytes(os.urandom(1024))
    os.chown(key, pw.pw_uid, pw.pw_gid)
    os.chmod(key, 0o400)
    sock = mdir / "munge.socket"
    log = base / "log" / "munged.log"
    log.touch()
    os.chown(log, pw.pw_uid, pw.pw_gid)
    cmd = [
        "munged",
        "--foreground",
        "--force",
        f"--key-file={key}",
        f"--socket={sock}",
        f"--pid-file={mdir / 'munged.pid'}",
        f"--log-file={log}",
        f"--seed-file={mdir / 'munged.seed'}",
        "--num-threads=2",
    ]
    proc = subprocess.Popen(
        cmd,
        user=pw.pw_uid,
        group=pw.pw_gid,
        extra_groups=[],
        cwd=mdir,
        stdin=subprocess.DEVNULL,
        stdout=log.open("ab"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    _wait_for(lambda: sock.exists(), 15, "munged socket", proc, log)
    return proc, sock


def _wait_for(
    pred,
    timeout: float,
    what: str,
    proc: subprocess.Popen | None = None,
    log: Path | None = None,
    interval: float = 0.2,
):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        result = pred()
        if result:
            return result
        if proc is not None and proc.poll() is not None:
            raise RuntimeError(
                f"{what}: process exited with {proc.returncode}\n" + (_tail(log, 30) if log else "")
            )
        time.sleep(interval)
    raise RuntimeError(
        f"timed out after {timeout:.0f} s waiting for {what}\n" + (_tail(log, 30) if log else "")
    )


def _start_daemon(name: str, args: list[str], base: Path) -> subprocess.Popen:
    out = (base / "log" / f"{name}.stdout").open("ab")
    return subprocess.Popen(
        [name, *args],
        stdin=subprocess.DEVNULL,
        stdout=out,
        stderr=subprocess.STDOUT,
        cwd=base,
        start_new_session=True,
    )


def _node_state(env: dict[str, str], hostname: str) -> str:
    try:
        proc = _run(
            ["sinfo", "-h", "-N", "-n", hostname, "-o", "%t"], timeout=10, env=env, check=False
        )
    except subprocess.TimeoutExpired:
        return ""
    return proc.stdout.strip() if proc.returncode == 0 else ""


def _cancel_all_jobs(env: dict[str, str]) -> None:
    with contextlib.suppress(Exception):
        _run(["scancel", "--full", "--user", "root"], timeout=15, env=env, check=False)
    end = time.monotonic() + 15
    while time.monotonic() < end:
        try:
            proc = _run(["squeue", "-h", "-o", "%i"], timeout=10, env=env, check=False)
        except subprocess.TimeoutExpired:
            return
        if proc.returncode != 0 or not proc.stdout.strip():
            return
        time.sleep(0.5)


# ----------------------------------------------------------------------- public API


@contextlib.contextmanager
def slurm_cluster(
    *,
    partition: str = DEFAULT_PARTITION,
    install_timeout: float = 600,
    start_timeout: float = 60,
    cpus: int | None = None,
) -> Iterator[SlurmCluster]:
    """Run a single-node Slurm cluster on localhost for the duration of the block."""
    if os.geteuid() != 0:
        raise SlurmUnavailable("needs root (runs slurmctld/slurmd/munged)")
    if not Path("/proc/self/cmdline").exists():
        raise SlurmUnavailable("needs Linux /proc")
    t0 = time.monotonic()
    ensure_installed(install_timeout)
    try:
        pwd.getpwnam("munge")  # created by the munge package
    except KeyError:
        raise SlurmUnavailable("munge is installed but there is no 'munge' user") from None
    stop_stale_daemons()

    hostname = socket.gethostname().split(".")[0]
    cpus = cpus or os.cpu_count() or 1
    mem = _real_memory_mb()
    base = Path(tempfile.mkdtemp(prefix=DIR_PREFIX))
    os.chmod(base, 0o755)  # munged (user munge) must traverse to its own subdir
    (base / "log").mkdir()
    procs: dict[str, subprocess.Popen] = {}
    old_env = {k: os.environ.get(k) for k in ("SLURM_CONF",)}
    env = dict(os.environ)
    try:
        procs["munged"], sock = _start_munged(base)
        conf = write_slurm_conf(
            base,
            hostname=hostname,
            partition=partition,
            cpus=cpus,
            real_memory_mb=mem,
            munge_socket=sock,
        )
        _link_system_conf(conf)
        env["SLURM_CONF"] = str(conf)
        os.environ["SLURM_CONF"] = str(conf)
        procs["slurmctld"] = _start_daemon("slurmctld", ["-D", "-c", "-f", str(conf)], base)
        _wait_for(
            lambda: (
                _run(["scontrol", "ping"], timeout=10, env=env, check=False).stdout.find("UP") >= 0
            ),
            start_timeout,
            "slurmctld to answer `scontrol ping`",
            procs["slurmctld"],
            base / "log" / "slurmctld.log",
            interval=0.3,
        )
        procs["slurmd"] = _start_daemon("slurmd", ["-D", "-f", str(conf), "-N", hostname], base)

        def idle():
            state = _node_state(env, hostname)
            if state.startswith(("drain", "inval", "fail")):
                raise RuntimeError(
                    f"node came up as {state!r}\n" + _tail(base / "log" / "slurmctld.log", 30)
                )
            return state == "idle"

        _wait_for(
            idle,
            start_timeout,
            f"node {hostname} to become idle in sinfo",
            procs["slurmd"],
            base / "log" / "slurmd.log",
            interval=0.3,
        )
        cluster = SlurmCluster(
            base_dir=base,
            conf=conf,
            hostname=hostname,
            partition=partition,
            cpus=cpus,
            real_memory_mb=mem,
            pids={k: p.pid for k, p in procs.items()},
            setup_seconds=time.monotonic() - t0,
        )
        yield cluster
    finally:
        if "slurmctld" in procs and procs["slurmctld"].poll() is None:
            _cancel_all_jobs(env)
        for name in ("slurmd", "slurmctld", "munged"):
            proc = procs.get(name)
            if proc is not None:
                _stop_pid(proc.pid)
                with contextlib.suppress(Exception):
                    proc.wait(timeout=1)
        # anything of ours still around (e.g. a slurmstepd that outlived slurmd)
        for pid in _stale_daemon_pids():
            if str(base) in _proc_cmdline(pid):
                _stop_pid(pid)
        _remove_conf_link(base)
        for key, value in old_env.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
        shutil.rmtree(base, ignore_errors=True)


def _must_have_slurm() -> bool:
    return os.environ.get("STOCHSEP_REQUIRE_SLURM", "").lower() in ("1", "true", "yes")


@pytest.fixture(scope="session", name="slurm")
def slurm_fixture() -> Iterator[SlurmCluster]:
    """Session-wide test cluster; skips (or fails, with STOCHSEP_REQUIRE_SLURM=1)."""
    try:
        cm = slurm_cluster()
        cluster = cm.__enter__()
    except SlurmUnavailable as exc:
        if _must_have_slurm():
            pytest.fail(f"Slurm test cluster unavailable: {exc}")
        pytest.skip(f"Slurm test cluster unavailable: {exc}")
    try:
        yield cluster
    except BaseException as exc:  # pragma: no cover - pytest does not throw in here
        if not cm.__exit__(type(exc), exc, exc.__traceback__):
            raise
    else:
        cm.__exit__(None, None, None)
