"""Weak convergence of the turbulent impact probability in the step size and the gust grid.

    .venv/bin/python benchmarks/turbulence_convergence.py [--n N]

With turbulence the right-hand side is only piecewise smooth (linear interpolation between
gust grid points), and one realisation's trajectory is not the quantity of interest: the
impact probability and the spread of the clearance are. This script evaluates N random paper
stores (V ~ U[50, 80] m/s, alpha ~ U[0, 90] degree) with strong turbulence at the config's
altitude, for a fine reference (dt = 0.02 s, 1 m grid) and for coarser (dt, spacing) pairs,
with the same per-sample random streams. It prints, per pair: P(impact), its paired
difference from the reference with a 95 % interval, and the mean and standard deviation of the
turbulence-induced clearance change (turbulent minus calm min clearance of the same sample).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

PAIRS = [(0.02, 1.0), (0.05, 2.0), (0.2, 2.0), (0.2, 3.0), (0.2, 5.0)]


def main() -> None:
    """Evaluate the reference and each (dt, spacing) pair of :data:`PAIRS`; print the table."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=400_000, help="samples per pair")
    a = ap.parse_args()

    from engine import samples  # benchmarks/engine.py

    import stochsep
    from stochsep.config import set_key

    cfg0 = stochsep.load_config()
    calm = samples(a.n)
    strong = samples(a.n, turbulence="strong")
    alt = cfg0["turbulence"]["altitude"]
    print(f"strong turbulence at {alt:g} m, N = {a.n:,d} random paper stores")
    ref = None
    for dt, sp in PAIRS:
        cfg = set_key(set_key(cfg0, "integration.dt", dt), "turbulence.spacing", sp)
        t0 = time.perf_counter()
        c = stochsep.evaluate(calm, cfg)
        t = stochsep.evaluate(strong, cfg)
        secs = time.perf_counter() - t0
        imp = t["impact"].values.astype(float)
        dc = t["min_clearance"].values - c["min_clearance"].values
        line = (
            f"dt {dt:5.3f} s, spacing {sp:4.1f} m: P {100 * imp.mean():7.3f} %  "
            f"(calm {100 * c['impact'].values.mean():7.3f} %)  "
            f"clearance change mean {dc.mean():+.4f} m, s.d. {dc.std():.4f} m"
        )
        if ref is None:
            ref = imp
            line += "  [reference]"
        else:
            d = imp - ref
            half = 1.96 * d.std() / np.sqrt(a.n)
            line += f"  P - P_ref {100 * d.mean():+.3f} +/- {100 * half:.3f} points"
        print(line + f"  ({secs:.1f} s)", flush=True)


if __name__ == "__main__":
    main()
