"""The README's and the user guide's examples run: every Python and shell block, on the tiny study.

Each fenced ``python`` or ``bash`` block of ``README.md`` and ``docs/guide/*.md`` runs in a
working directory that holds a copy of the repository's ``config/`` and the outputs of the
tiny study (``tests/data/tiny_config.yaml``) run under the default study's name, ``paper``,
so that an example written for ``results/paper/`` runs unchanged. The Python blocks of one
file share a namespace and run in order, as a reader would paste them; a shell block runs
under ``bash -euo pipefail`` with this environment's ``python`` and ``stochsep`` first on the
PATH.

A block that cannot run here (the full default study, a cluster) is preceded by the comment
``<!-- example: skip (reason) -->``. :data:`SKIPPED` lists every such block: adding or
removing an exemption is an edit of this file, in plain view.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "data" / "tiny_config.yaml"
DOCUMENTS = ("README.md", *sorted(str(p.relative_to(REPO)) for p in REPO.glob("docs/guide/*.md")))
LANGUAGES = {"python": "python", "bash": "bash", "sh": "bash", "shell": "bash"}
SKIP = re.compile(r"^\s*<!--\s*example:\s*skip\s*\((?P<reason>[^)]*)\)\s*-->\s*$")
FENCE = re.compile(r"^(?P<indent>\s*)```(?P<lang>[\w-]*)\s*$")

# Every block exempted from running, as (document, first line of the block's code, reason).
SKIPPED = {
    (
        "README.md",
        "make run    # the default study, end to end, into results/paper/ (creates .venv and installs on first use)",
        "runs the full default study and the full test suite",
    ),
    (
        "docs/guide/commands.md",
        "make run    # the default study, end to end, into results/paper/ (creates .venv and installs on first use)",
        "runs the full default study and the full test suite",
    ),
    (
        "docs/guide/own-study.md",
        "make run CONFIG=config/examples/own_study.yaml",
        "runs a whole study; the test runs the tiny one instead",
    ),
    (
        "docs/guide/own-study.md",
        'make run CONFIG="config/config.yaml config/release.yaml"',
        "runs the full default study with an overlay",
    ),
    (
        "docs/guide/scale.md",
        'make run CONFIG="config/config.yaml config/scale.yaml"',
        "10^9 trajectories; the benchmark runs 10^7 and 10^8",
    ),
    (
        "docs/guide/slurm.md",
        'pip install -e ".[dev]"                   # brings snakemake-executor-plugin-slurm',
        "needs a Slurm cluster",
    ),
    (
        "docs/guide/slurm.md",
        "snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml \\",
        "needs a Slurm cluster",
    ),
    (
        "docs/guide/slurm.md",
        "STOCHSEP_REQUIRE_SLURM=1 .venv/bin/pytest tests/test_slurm.py -m slurm -v",
        "starts a Slurm cluster; tests/test_slurm.py is that test",
    ),
}

# The tiny study's outputs that the examples read (the rest of its DAG is not run).
TARGETS = (
    "fields/impact_field.nc",
    "statistics/envelope.nc",
    "tables/impact_probability.csv",
    "sensitivity/sobol.nc",
    "release/release_limit.nc",
)


@dataclass(frozen=True)
class Block:
    """A fenced code block of a document."""

    document: str
    line: int  # 1-based line of the opening fence
    language: str
    code: str
    skip: str | None  # the reason of a skip comment before it


def blocks(document: str) -> list[Block]:
    """The fenced blocks of a Markdown document, dedented (fences may sit in list items)."""
    lines = (REPO / document).read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or not m["lang"]:
            i += 1
            continue
        indent, start = m["indent"], i
        body: list[str] = []
        i += 1
        while i < len(lines) and lines[i].strip() != "```":
            body.append(lines[i][len(indent) :] if lines[i].startswith(indent) else lines[i])
            i += 1
        prev = next((lines[j] for j in range(start - 1, -1, -1) if lines[j].strip()), "")
        skip = SKIP.match(prev)
        out.append(
            Block(document, start + 1, m["lang"], "\n".join(body), skip["reason"] if skip else None)
        )
        i += 1
    return out


def runnable(document: str) -> list[Block]:
    return [b for b in blocks(document) if b.language in LANGUAGES and b.skip is None]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    """A copy of config/ and the tiny study's outputs under results/paper/.

    The run's own compile step compiles (or loads from numba's cache) the kernel paths these
    targets need, within the run's timeout; the free-pitch path is not among them.
    """
    work = tmp_path_factory.mktemp("examples")
    shutil.copytree(REPO / "config", work / "config")
    cmd = [
        *(sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")),
        *("--configfile", str(TINY), "--config", "study=paper", "--directory", str(work)),
        *("--set-scatter", "evaluate=1", "sensitivity=1"),  # fewer, larger jobs: faster here
        *("--quiet", "all", "--cores", "2"),
        *(f"results/paper/{t}" for t in TARGETS),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=_env())
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return work


def _env() -> dict[str, str]:
    bindir = str(Path(sys.executable).parent)
    return {**os.environ, "PATH": f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}"}


def test_every_exemption_is_listed():
    found = {
        (b.document, b.code.splitlines()[0] if b.code else "", b.skip)
        for d in DOCUMENTS
        for b in blocks(d)
        if b.skip is not None
    }
    assert found == SKIPPED, (
        f"new exemptions: {sorted(found - SKIPPED)}; gone: {sorted(SKIPPED - found)}"
    )


def test_every_example_is_runnable_or_exempt():
    for d in DOCUMENTS:
        for b in blocks(d):
            if b.language in ("console", "shell-session", "py", "pycon"):
                pytest.fail(f"{d}:{b.line}: use ```bash or ```python, which this test runs")
    assert runnable("README.md"), "the README's library example is gone"
    assert runnable("docs/guide/outputs.md"), "the guide's xarray examples are gone"


@pytest.mark.parametrize("document", DOCUMENTS)
def test_examples_run(document, workdir, monkeypatch):
    monkeypatch.chdir(workdir)
    namespace: dict[str, object] = {"__name__": "__example__"}
    for b in runnable(document):
        where = f"{b.document}:{b.line}"
        if LANGUAGES[b.language] == "python":
            exec(compile(b.code, where, "exec"), namespace)
        else:
            proc = subprocess.run(
                ["bash", "-euo", "pipefail", "-c", b.code],
                cwd=workdir,
                capture_output=True,
                text=True,
                timeout=600,
                env=_env(),
            )
            assert proc.returncode == 0, f"{where}:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}"
