"""Rare-event benchmark: subset simulation against streamed Monte Carlo on release cells.

Prints, for store II in weak turbulence at 50 m/s (P of a few 1e-6), the subset-simulation
estimate, its CoV, its trajectory count and wall time, beside streamed Monte Carlo run to the
same CoV; then a table of cells where both estimators apply, with their 95 % intervals.

    .venv/bin/python benchmarks/reliability.py [--repeats N] [--n-per-level N] [--quick]

Wall times are best of ``--repeats`` (subset simulation: one run per seed, so the times are of
different seeds); the numba kernels are compiled (or loaded from the cache) before timing.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import time

import numba
import numpy as np

import stochsep
from stochsep.release import (
    Cell,
    _cell_config,
    clopper_pearson,
    estimate_cell,
    monte_carlo_counts,
    release_settings,
)


def _cell(s, store: str, level: str, airspeed: float) -> Cell:
    q = int(np.argmin(np.abs(s.airspeeds - airspeed)))
    if s.airspeeds[q] != airspeed:
        raise SystemExit(f"airspeed {airspeed} m/s is not on the axis {s.airspeeds}")
    return Cell(store, level, q, airspeed)


def _subset(cfg, s, cell, seed: int):
    c = dict(cfg)
    c["seed"] = int(cfg["seed"]) + seed  # another seed of the whole cell
    t0 = time.perf_counter()
    est = estimate_cell(stochsep.load_config(c), dataclasses.replace(s, method="subset"), cell, 2)
    return est, time.perf_counter() - t0


def main() -> None:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3, help="subset-simulation seeds (best-of)")
    ap.add_argument("--n-per-level", type=int, default=3000, help="subset samples per level")
    ap.add_argument("--quick", action="store_true", help="skip the table of other cells")
    args = ap.parse_args()
    cfg = _cell_config(stochsep.load_config("config/config.yaml"))
    # subset simulation runs until it reaches the failure domain (at most 20 levels)
    s = dataclasses.replace(
        release_settings(cfg), n_per_level=args.n_per_level, targets=(1e-6,), max_levels=20
    )
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"numba {numba.__version__}, {numba.get_num_threads()} threads"
    )
    cell = _cell(s, "II", "weak", 50.0)
    _subset(cfg, dataclasses.replace(s, n_per_level=100), cell, 99)  # compile / load kernels
    runs = [_subset(cfg, s, cell, k) for k in range(args.repeats)]
    print(f"\nstore II, weak turbulence, 50 m/s; subset simulation, {s.n_per_level} per level:")
    for k, (e, dt) in enumerate(runs):
        print(
            f"  seed {k}: P = {e['probability']:.3g} [{e['ci_lower']:.3g}, {e['ci_upper']:.3g}], "
            f"CoV {e['cov']:.3f}, {e['n_calls']:,} trajectories, {dt:.1f} s"
        )
    p_ss = float(np.mean([e["probability"] for e, _ in runs]))
    cov = float(np.mean([e["cov"] for e, _ in runs]))
    best = min(dt for _, dt in runs)
    calls = int(np.mean([e["n_calls"] for e, _ in runs]))
    n_mc = int((1.0 - p_ss) / (p_ss * cov**2))
    t0 = time.perf_counter()
    n, k = monte_carlo_counts(cfg, s, cell, n_mc, threads=2)
    dt_mc = time.perf_counter() - t0
    lo, hi = clopper_pearson(k, n, 0.95)
    print(
        f"  mean over seeds: P = {p_ss:.3g}, CoV {cov:.3f}, {calls:,} trajectories, "
        f"best wall {best:.1f} s (of {args.repeats})"
    )
    print(
        f"streamed Monte Carlo to the same CoV ({n_mc:,} needed): {n:,} trajectories, "
        f"{k} impacts, P = {k / n:.3g} [{lo:.3g}, {hi:.3g}], {dt_mc:.1f} s (one run)"
    )
    print(f"trajectories: Monte Carlo / subset simulation = {n / calls:.0f}")
    if args.quick:
        return
    print("\ncells where both apply (95 % intervals):")
    print(
        "| store | turbulence | airspeed (m/s) | Monte Carlo | trajectories | subset simulation | trajectories | agree |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for store, level, v, n_mc in (
        ("II", "none", 59.0, 200_000),
        ("II", "moderate", 48.0, 1_000_000),
        ("II", "weak", 53.0, 2_000_000),
        ("II", "weak", 51.0, 8_000_000),
    ):
        c = _cell(s, store, level, v)
        n, k = monte_carlo_counts(cfg, s, c, n_mc, threads=2)
        lo, hi = clopper_pearson(k, n, 0.95)
        e, _ = _subset(cfg, s, c, 0)
        agree = e["ci_lower"] <= hi and lo <= e["ci_upper"]
        print(
            f"| {store} | {level} | {v:g} | {k / n:.3g} [{lo:.3g}, {hi:.3g}] | {n:,} | "
            f"{e['probability']:.3g} [{e['ci_lower']:.3g}, {e['ci_upper']:.3g}] | "
            f"{e['n_calls']:,} | {'yes' if agree else 'NO'} |"
        )


if __name__ == "__main__":
    main()
