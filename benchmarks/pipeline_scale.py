"""End-to-end throughput of the real Snakemake pipeline at scale; prints its figures.

    .venv/bin/python benchmarks/pipeline_scale.py [--sizes 1e7 1e8] [--cores 2] [--scatter 4]
    .venv/bin/python benchmarks/pipeline_scale.py --config config/scale.yaml   # the 10^9 study

Each study is the default config with levels none + strong (three stores on the 61 x 181
grid), the realisations per turbulent point chosen for the requested number of trajectories,
sensitivity off and no variants. The numba cache is warmed first (``step_compile``), so the
figures are those of a warm start. For each study it prints: the wall time of the whole
``snakemake --cores N`` run, trajectories/s end to end, the peak RSS (max_rss of Snakemake's
``benchmark:`` records) of each rule, and the disk used by the study's results.
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
GRID_POINTS = 3 * 61 * 181  # stores x airspeed x alpha


def study_config(n: float, scatter: int) -> dict:
    """A default-config study of about ``n`` trajectories (levels none + strong)."""
    reps = max(1, round(n / GRID_POINTS) - 1)
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["study"] = f"scale-{n:.0e}".replace("+", "")
    cfg["envelope"]["levels"] = ["none", "strong"]
    cfg["envelope"]["realizations"] = reps
    cfg["sensitivity"]["enabled"] = False
    cfg["variants"] = {}
    cfg["scatter"]["evaluate"] = scatter
    return cfg


def merged(base: dict, over: dict) -> dict:
    """``over`` merged into ``base`` key by key, as Snakemake merges config files."""
    out = dict(base)
    for k, v in over.items():
        out[k] = merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def disk_usage(path: Path) -> int:
    """Total size (bytes) of the files under ``path``."""
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def rule_peaks(results: Path) -> dict[str, float]:
    """Largest max_rss (MB) per rule, from the ``benchmark:`` TSVs under ``results``."""
    peaks: dict[str, float] = {}
    for tsv in (results / "benchmarks").rglob("*.tsv"):
        rule = tsv.relative_to(results / "benchmarks").parts[0].removesuffix(".tsv")
        with tsv.open() as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                try:
                    rss = float(row["max_rss"])
                except (KeyError, ValueError):
                    continue
                peaks[rule] = max(peaks.get(rule, 0.0), rss)
    return peaks


def run(cfg_path: Path, work: Path, cores: int) -> float:
    """Wall-clock time (s) of the workflow's ``all`` target for ``cfg_path`` in ``work``.

    Exits with the end of Snakemake's output if the run fails.
    """
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(ROOT / "Snakefile"),
        "--configfile",
        str(cfg_path),
        "--directory",
        str(work),
        "--cores",
        str(cores),
        "--quiet",
        "all",
    ]
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(proc.stdout[-3000:] + proc.stderr[-3000:])
    return dt


def main() -> None:
    """Run the pipeline at each of ``--sizes`` (or the ``--config`` study) and report."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="*", type=float, default=[1e7, 1e8])
    ap.add_argument("--config", type=Path, help="run this config instead of --sizes")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--scatter", type=int, default=4)
    ap.add_argument("--keep", action="store_true", help="keep the working directories")
    args = ap.parse_args()

    import stochsep
    from stochsep.pipeline import run_trajectories, step_compile
    from stochsep.study import runs

    t0 = time.perf_counter()
    step_compile(str(Path(tempfile.mkdtemp()) / "compile.txt"))
    print(f"numba cache warm-up: {time.perf_counter() - t0:.1f} s")
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    cases = []
    if args.config:
        base = yaml.safe_load((ROOT / "config/config.yaml").read_text())
        cases.append((args.config.stem, merged(base, yaml.safe_load(args.config.read_text()))))
    else:
        cases += [(f"{n:.0e}", study_config(n, args.scatter)) for n in args.sizes]
    print(
        "| study | trajectories | wall (s) | trajectories/s | disk (MB) | peak RSS by rule (MB) |"
    )
    print("|---|---|---|---|---|---|")
    for name, cfg in cases:
        work = Path(tempfile.mkdtemp(prefix=f"stochsep-scale-{name}-"))
        cfg_path = work / "config.yaml"
        cfg_path.write_text(yaml.safe_dump(cfg))
        loaded = stochsep.load_config(cfg_path)
        n = sum(run_trajectories(loaded, r) for r in runs(loaded))
        dt = run(cfg_path, work, args.cores)
        results = work / "results" / loaded["study"]
        peaks = rule_peaks(results)
        disk = disk_usage(results) / 1e6
        rss = ", ".join(f"{k} {v:.0f}" for k, v in sorted(peaks.items(), key=lambda kv: -kv[1]))
        print(f"| {name} | {n:,} | {dt:.1f} | {n / dt:,.0f} | {disk:.1f} | {rss} |", flush=True)
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print(f"  kept {work}")


if __name__ == "__main__":
    main()
