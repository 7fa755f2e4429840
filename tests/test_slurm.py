"""The workflow gives the same results under a REAL Slurm as locally.

Starts a single-node Slurm cluster on this machine (tests/slurm_cluster.py), runs the
workflow under test once through ``snakemake-executor-plugin-slurm`` with the shipped
profile ``workflow/profiles/slurm`` and once locally with ``--cores 2``, each in its
own temporary directory, and compares every file under ``results/``.

The workflow under test is the single parameter :data:`WORKFLOWS`: the real pipeline
(``Snakefile``) on the tiny study ``tests/data/tiny_config.yaml``, up to its impact field.

``run_workflow`` runs ``snakemake -s SNAKEFILE --configfile CONFIG --directory WORKDIR``.

Skips where no cluster can be had (not root / no apt-get / install failed); set
``STOCHSEP_REQUIRE_SLURM=1`` to make that a failure instead (CI).
"""

from __future__ import annotations

import dataclasses
import fnmatch
import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

try:
    from slurm_cluster import SNAKEMAKE_SLURM_ARGS, SlurmCluster, slurm_fixture
except ImportError:  # tests/ became a package
    from .slurm_cluster import SNAKEMAKE_SLURM_ARGS, SlurmCluster, slurm_fixture  # noqa: F401

REPO = Path(__file__).resolve().parents[1]
SLURM_PROFILE = REPO / "workflow" / "profiles" / "slurm"

#: Seconds a cold numba compile of the kernels may take (~80 s alone, over twice that on a
#: busy 2-core machine). The ``warm_kernels`` fixture (conftest.py) pays it once before any
#: timed run, the workflow's jobs sharing this checkout's numba cache; the limits below still
#: allow for it, in case a run cannot use the warmed cache.
COLD_COMPILE = 240
#: Hard limits per snakemake call: the streamed run has 4 evaluate jobs, two at a time on
#: the one-node cluster, each a fresh process (a few seconds of start-up). The warmed cache
#: keeps the compile out of them; the limits still allow for it.
LOCAL_TIMEOUT = 300 + COLD_COMPILE
SLURM_TIMEOUT = 600 + COLD_COMPILE


@dataclasses.dataclass(frozen=True)
class Workflow:
    name: str
    snakefile: Path
    configfile: Path | None = None
    #: passed to both runs, e.g. ("--set-scatter", "chunk=4") or targets
    extra_args: tuple[str, ...] = ()
    #: fnmatch patterns (relative to results/) that may differ, e.g. "**/*.log"
    ignore: tuple[str, ...] = ()


WORKFLOWS = [
    # The real pipeline on the tiny study, streamed: design -> 4 evaluate chunks that reduce
    # their trajectories to per-point partials (scattergather) -> summed statistics -> impact
    # field. Logs and Snakemake's benchmark records carry timestamps and are not compared.
    Workflow(
        "pipeline",
        snakefile=REPO / "Snakefile",
        configfile=REPO / "tests" / "data" / "tiny_streamed.yaml",
        # one thread per evaluate job: the one-node cluster's 2 CPUs run two chunks at a time
        extra_args=(
            "results/tiny-streamed/fields/impact_field.nc",
            "results/tiny-streamed/statistics/envelope.nc",
            "--set-threads",
            "evaluate=1",
        ),
        ignore=("*/logs/*", "*/benchmarks/*"),
    ),
]


class WorkflowFailed(AssertionError):
    pass


class WorkflowRun(subprocess.CompletedProcess):
    """A finished snakemake call; ``stdout`` holds its log, ``elapsed`` its seconds."""

    elapsed: float = 0.0


def run_workflow(
    snakefile: str | os.PathLike,
    workdir: str | os.PathLike,
    *,
    configfile: str | os.PathLike | None = None,
    executor: str = "local",
    extra_args: Sequence[str] = (),
    timeout: float = 600,
    cores: int = 2,
    profile: str | os.PathLike | None = SLURM_PROFILE,
    slurm_args: Sequence[str] = SNAKEMAKE_SLURM_ARGS,
    env: dict[str, str] | None = None,
) -> WorkflowRun:
    """Run ``snakemake`` on ``snakefile`` in ``workdir`` and return the finished process.

    ``executor="local"`` runs with ``--cores {cores}``. ``executor="slurm"`` runs with
    ``--workflow-profile {profile}`` (which sets ``executor: slurm``) plus
    ``slurm_args`` (what this CI cluster without accounting needs) and
    ``--executor slurm``. The interpreter is this one (``sys.executable``) and its bin
    directory leads PATH, so batch jobs (sbatch ``--export=ALL``) use the same venv.
    Slurm clients find the cluster through ``SLURM_CONF`` in ``os.environ`` (set by
    the ``slurm`` fixture) or ``env``. Output goes to ``workdir/snakemake-<executor>.log``.
    Raises :class:`WorkflowFailed` with the log tail on a non-zero exit or after
    ``timeout`` seconds (the whole process group is killed then).
    """
    workdir = Path(workdir).resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(Path(snakefile).resolve()),
        "--directory",
        str(workdir),
    ]
    if configfile is not None:
        cmd += ["--configfile", str(Path(configfile).resolve())]
    if executor == "local":
        cmd += ["--cores", str(cores)]
    elif executor == "slurm":
        if profile is not None:
            cmd += ["--workflow-profile", str(Path(profile).resolve())]
        cmd += ["--executor", "slurm", *slurm_args]
    else:
        raise ValueError(f"executor must be 'local' or 'slurm', not {executor!r}")
    cmd += list(extra_args)

    run_env = dict(os.environ)
    run_env.pop("SNAKEMAKE_PROFILE", None)
    bindir = str(Path(sys.executable).parent)
    run_env["PATH"] = os.pathsep.join([bindir, run_env.get("PATH", "/usr/bin:/bin")])
    run_env.setdefault("STOCHSEP_SLURM_ACCOUNT", "")
    run_env.update(env or {})

    log = workdir / f"snakemake-{executor}.log"
    t0 = time.monotonic()
    with log.open("w") as out:
        proc = subprocess.Popen(
            cmd,
            cwd=workdir,
            env=run_env,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            # snakemake and everything it started locally; Slurm jobs are cancelled
            # by the cluster fixture's teardown.
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
            raise WorkflowFailed(
                f"snakemake ({executor}) timed out after {timeout:.0f} s: {cmd}\n" + _tail(log)
            ) from None
    elapsed = time.monotonic() - t0
    text = log.read_text(errors="replace")
    result = WorkflowRun(cmd, proc.returncode, stdout=text, stderr="")
    result.elapsed = elapsed
    if proc.returncode != 0:
        raise WorkflowFailed(
            f"snakemake ({executor}) exited {proc.returncode}: {cmd}\n" + _tail(log)
        )
    return result


def _tail(path: Path, lines: int = 60) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    except OSError as exc:
        return f"<{path}: {exc}>"


def _files(root: Path, ignore: Sequence[str]) -> set[str]:
    return {
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file()
        and not any(fnmatch.fnmatch(p.relative_to(root).as_posix(), pat) for pat in ignore)
    }


def _compare_netcdf(a: Path, b: Path) -> list[str]:
    """Data variables and coordinates identical (values, dims, dtypes); attrs ignored."""
    import xarray as xr

    problems = []
    with xr.open_dataset(a, decode_times=False) as da, xr.open_dataset(b, decode_times=False) as db:
        for kind, va, vb in (
            ("data variables", da.data_vars, db.data_vars),
            ("coordinates", da.coords, db.coords),
        ):
            if set(va) != set(vb):
                problems.append(f"{kind} differ: {sorted(map(str, va))} vs {sorted(map(str, vb))}")
                continue
            for name in va:
                x, y = va[name], vb[name]
                if x.dims != y.dims or x.shape != y.shape or x.dtype != y.dtype:
                    problems.append(
                        f"{name}: {x.dims}{x.shape}{x.dtype} vs {y.dims}{y.shape}{y.dtype}"
                    )
                    continue
                xv, yv = x.values, y.values
                equal_nan = xv.dtype.kind in "fc"
                if not np.array_equal(xv, yv, equal_nan=equal_nan):
                    problems.append(f"{kind[:-1]} {name!r} values differ")
        if dict(da.sizes) != dict(db.sizes):
            problems.append(f"dimension sizes differ: {dict(da.sizes)} vs {dict(db.sizes)}")
    return problems


def compare_results(a: Path, b: Path, *, ignore: Sequence[str] = ()) -> list[str]:
    """Every file under ``a`` and ``b`` (two results/ dirs); NetCDF compared by content."""
    fa, fb = _files(a, ignore), _files(b, ignore)
    problems = []
    if fa != fb:
        problems.append(f"only in {a}: {sorted(fa - fb)}; only in {b}: {sorted(fb - fa)}")
    for rel in sorted(fa & fb):
        if rel.endswith((".nc", ".nc4", ".netcdf")):
            problems += [f"{rel}: {p}" for p in _compare_netcdf(a / rel, b / rel)]
        elif (a / rel).read_bytes() != (b / rel).read_bytes():
            problems.append(f"{rel}: bytes differ")
    return problems


def _slurm_jobs(prefix: str = "stochsep_") -> list[tuple[str, str, str]]:
    out = subprocess.run(
        ["squeue", "--states=all", "-h", "-o", "%i|%j|%T"],
        capture_output=True,
        text=True,
        timeout=20,
        check=True,
    ).stdout
    rows = []
    for line in out.splitlines():
        jobid, name, state = [*line.split("|", 2), "", ""][:3]
        if name.startswith(prefix):
            rows.append((jobid, name, state))
    return rows


@pytest.mark.slurm
@pytest.mark.parametrize("workflow", WORKFLOWS, ids=[w.name for w in WORKFLOWS])
def test_slurm_matches_local(
    slurm: SlurmCluster, warm_kernels: float, workflow: Workflow, tmp_path: Path
):
    before = {r[0] for r in _slurm_jobs()}
    local = run_workflow(
        workflow.snakefile,
        tmp_path / "local",
        configfile=workflow.configfile,
        executor="local",
        extra_args=workflow.extra_args,
        timeout=LOCAL_TIMEOUT,
    )
    remote = run_workflow(
        workflow.snakefile,
        tmp_path / "slurm",
        configfile=workflow.configfile,
        executor="slurm",
        # fail fast instead of the profile's retries, to stay inside the time budget
        extra_args=(*workflow.extra_args, "--retries", "0"),
        timeout=SLURM_TIMEOUT,
        env={"STOCHSEP_SLURM_PARTITION": slurm.partition, "STOCHSEP_SLURM_ACCOUNT": ""},
    )
    print(
        f"slurm setup {slurm.setup_seconds:.1f} s, kernel warm-up {warm_kernels:.1f} s, "
        f"local run {local.elapsed:.1f} s, "
        f"slurm run {remote.elapsed:.1f} s"
    )

    # the jobs really went through Slurm, and all of them completed
    jobs = [r for r in _slurm_jobs() if r[0] not in before]
    assert jobs, "no Slurm job was submitted:\n" + remote.stdout[-3000:]
    assert all(state == "COMPLETED" for _, _, state in jobs), jobs
    assert any((tmp_path / "slurm" / ".snakemake" / "slurm_logs").rglob("*.log"))

    results_local = tmp_path / "local" / "results"
    results_slurm = tmp_path / "slurm" / "results"
    assert any(results_local.rglob("*")), "local run produced no results/"
    partials = list((results_slurm / "tiny-streamed/partials/envelope").glob("chunk-*.nc"))
    assert len(partials) == 4, partials
    problems = compare_results(results_local, results_slurm, ignore=workflow.ignore)
    assert not problems, "Slurm and local results differ:\n" + "\n".join(problems)
