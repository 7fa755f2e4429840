"""One measurement of ``benchmarks/engine.py --ab``: a kernel path's cold compile and its rate.

    python benchmarks/ab_child.py PATH N REPS

Run by the A/B mode in a fresh process whose ``PYTHONPATH`` puts one tree first and whose
``NUMBA_CACHE_DIR`` is a new, empty directory: it imports ``stochsep`` from that tree (it
does not add this checkout to ``sys.path``), runs PATH once on a small batch (the compile
from the empty cache, plus the small run itself), then times PATH on N trajectories REPS
times, and prints one JSON line: the file stochsep was imported from, the compile seconds,
and the best rate (trajectories/s). The calls are the public API (``stochsep.evaluate``,
``stochsep.trajectory``, ``stochsep.engine.innovations``), so that any revision runs them.
"""

from __future__ import annotations

import json
import math
import sys
import time

#: the A/B paths, in the order printed
PATHS = ("calm", "strong", "held", "held strong", "free rk45", "free rk4", "trajectory", "steered")


def _samples(n: int, seed: int, level: str):
    import numpy as np
    import xarray as xr

    rng = np.random.default_rng(seed)
    table = np.array([(33.0, 0.90, 0.30), (41.5, 1.17, 0.30), (57.0, 1.00, 0.40)])
    mld = table[rng.integers(0, 3, n)]
    return xr.Dataset(
        {
            "mass": ("sample", mld[:, 0]),
            "length": ("sample", mld[:, 1]),
            "diameter": ("sample", mld[:, 2]),
            "airspeed": ("sample", rng.uniform(50.0, 80.0, n)),
            "alpha": ("sample", rng.uniform(0.0, 90.0, n)),
            "turbulence": ("sample", np.full(n, level)),
        },
        coords={"sample": np.arange(n)},
    )


def _config(path: str):
    import stochsep

    base = stochsep.load_config()
    aero = dict(base["aero"])
    integ = dict(base["integration"])
    if path.startswith("held"):
        aero["hold"] = "pitch_attitude"
    elif path.startswith("free"):
        aero["hold"] = "free"
        integ["pitch_method"] = path.split()[1]
    return stochsep.load_config({**base, "aero": aero, "integration": integ})


def _job(path: str, n: int):
    """A function of no arguments that runs ``path`` on n trajectories (n calls for trajectory)."""
    import stochsep
    from stochsep import engine

    cfg = _config(path)
    if path == "trajectory":
        import numpy as np

        rng = np.random.default_rng(7)
        cases = [
            (float(v), float(a), str(level))
            for v, a, level in zip(
                rng.uniform(50.0, 80.0, n),
                rng.uniform(0.0, 90.0, n),
                np.array(["none", "strong"])[rng.integers(0, 2, n)],
                strict=True,
            )
        ]

        def run() -> None:
            for k, (v, a, level) in enumerate(cases):
                stochsep.trajectory(
                    cfg,
                    mass=41.5,
                    length=1.17,
                    diameter=0.3,
                    airspeed=v,
                    alpha=a,
                    turbulence=level,
                    sample=k,
                )

        return run
    level = "strong" if path in ("strong", "held strong", "steered") else "none"
    ds = _samples(n, 1, level)
    if path == "steered":
        Z = engine.innovations(ds, cfg)
        return lambda: stochsep.evaluate(ds, cfg, innovations=Z)
    return lambda: stochsep.evaluate(ds, cfg)


def main() -> None:
    """Measure one path (see the module docstring)."""
    path, n, reps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    t0 = time.perf_counter()
    import stochsep

    small = _job(path, 4 if path == "trajectory" else 64)
    small()
    compile_s = time.perf_counter() - t0
    job = _job(path, n)
    best = math.inf
    for _ in range(reps):
        t1 = time.perf_counter()
        job()
        best = min(best, time.perf_counter() - t1)
    print(json.dumps({"stochsep": stochsep.__file__, "compile": compile_s, "rate": n / best}))


if __name__ == "__main__":
    main()
