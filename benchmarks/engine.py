"""Throughput benchmark of the trajectory engine; prints its figures.

    .venv/bin/python benchmarks/engine.py [--quick] [--threads N] [--compile-profile]
    .venv/bin/python benchmarks/engine.py --ab [REV] [--b REV_B] [--rounds N] [--reps N] [--paths P,Q]
    .venv/bin/python benchmarks/engine.py --flow [--rounds N] [--threads N]

Reports: the machine and its load; numba compilation time (first call in a fresh process with
an empty, private numba cache, so the shared cache of the tree is neither used nor touched; and
the same first call again with that cache filled); trajectories/s of ``stochsep.evaluate`` for
random paper stores (V ~ U[50, 80] m/s, alpha ~ U[0, 90] degree) without turbulence and with
strong turbulence at the config's altitude (150 m by default), with the split between array
building (``engine._build``) and the kernel (``engine._run``); a plain scipy ``solve_ivp`` loop
(RK45, rtol = atol = 1e-8, terminal event when the store leaves the tail region) on 500 cases;
their ratio; and the peak memory (RSS high-water mark) of an N = 10^6 evaluation measured in a
fresh subprocess (its VmHWM).

With ``--ab [REV]`` it prints only an A/B comparison of this tree with git revision REV (default
8ef3649, extracted once by ``benchmarks/identity.py``'s :func:`ab_tree` and imported from there
with this environment's packages): for each path (calm, strong turbulence, the pitch attitude
held calm and in strong turbulence, free on rk45 and on rk4, ``trajectory``, steered
innovations) the two trees run alternately, ``--rounds`` times each, every run a fresh process
with its own empty numba cache (``benchmarks/ab_child.py``); it prints per path the compile time
from the empty cache (the first, small call, imports included) and the rate (trajectories/s),
best over the rounds (each rate itself best of ``--reps`` calls), of both trees and their
ratios. With ``--b REV_B`` the B side is revision REV_B's tree (extracted the same way) instead
of this checkout, so that edits of the checkout during the run do not reach it (REV_B may also
be a directory holding a tree). With ``--warm`` each run uses its tree's kept numba cache
(``benchmarks/identity.py`` fills it), so that only the rates are compared: the compile column
then shows the import and cache load.

With ``--flow`` it prints only the cost of the aircraft's flow field (theory §4.4): the rate of
``stochsep.evaluate`` on the same calm samples without it, with the horseshoe vortex and with a
surveyed table (``config/flow_table_example.csv``), and on strong-turbulence samples without it
and with the horseshoe (on the turbulent lanes compiled with it), with the aircraft's plunge
(theory §4.5; on the turbulent lanes too) and with both, alternating in one process,
each the best of ``--rounds`` rounds of 3 calls, and the ratios to the rate without them.

With ``--compile-profile`` it prints only where the compile time of every kernel path goes
(one fresh process, empty private cache): seconds per path, the share in LLVM, and the
functions with the most exclusive compile seconds.

Timings are wall-clock, best of a few repetitions after a warm-up call (each figure, the
build and kernel split too). The machine may be shared:
compare figures taken at similar load (printed before and after).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PAPER_STORES = {"I": (33.0, 0.90, 0.30), "II": (41.5, 1.17, 0.30), "III": (57.0, 1.00, 0.40)}


def samples(n: int, seed: int = 1, turbulence: str | None = None):
    """Random paper stores over the envelope, as an xarray samples Dataset."""
    import numpy as np
    import xarray as xr

    rng = np.random.default_rng(seed)
    table = np.array(list(PAPER_STORES.values()))
    mld = table[rng.integers(0, len(table), n)]  # (no per-sample Python objects: small peak)
    data = {
        "mass": mld[:, 0],
        "length": mld[:, 1],
        "diameter": mld[:, 2],
        "airspeed": rng.uniform(50.0, 80.0, n),
        "alpha": rng.uniform(0.0, 90.0, n),
    }
    ds = xr.Dataset({k: ("sample", v) for k, v in data.items()}, coords={"sample": np.arange(n)})
    if turbulence is not None:
        ds["turbulence"] = ("sample", np.full(n, turbulence))
    return ds


def _best(reps: int, f, *args) -> float:
    """The shortest of ``reps`` wall-clock timings of ``f(*args)`` (s)."""
    best = math.inf
    for _ in range(reps):
        t0 = time.perf_counter()
        f(*args)
        best = min(best, time.perf_counter() - t0)
    return best


def load() -> str:
    """The 1, 5 and 15 minute load averages as text (``n/a`` where the OS has none)."""
    try:
        a, b, c = os.getloadavg()
        return f"load average {a:.2f} {b:.2f} {c:.2f}"
    except OSError:
        return "load average n/a"


def cpu_model() -> str:
    """The CPU model name from ``/proc/cpuinfo``, else :func:`platform.processor`."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def flow_field(rounds: int, threads: int, quick: bool) -> None:
    """The rates with the aircraft's flow field against those without, side by side (``--flow``)."""
    import stochsep

    base = stochsep.load_config()

    def with_flow(model: str, response: str = "none") -> dict:
        ff = {"model": model, "table": str(ROOT / "config" / "flow_table_example.csv")}
        if model != "table":
            ff["table"] = None
        ac = {**base["aircraft"], "flow_field": ff, "gust_response": response}
        return stochsep.load_config({**base, "aircraft": ac})

    n_calm = 20_000 if quick else 200_000
    n_turb = 5_000 if quick else 40_000
    cases = {
        "calm": (samples(n_calm), base),
        "calm, horseshoe": (samples(n_calm), with_flow("horseshoe")),
        "calm, table": (samples(n_calm), with_flow("table")),
        "strong": (samples(n_turb, turbulence="strong"), base),
        "strong, horseshoe": (samples(n_turb, turbulence="strong"), with_flow("horseshoe")),
        "strong, plunge": (samples(n_turb, turbulence="strong"), with_flow("none", "plunge")),
        "strong, both": (samples(n_turb, turbulence="strong"), with_flow("horseshoe", "plunge")),
    }
    for ds, cfg in cases.values():  # (compile each path first)
        stochsep.evaluate(ds.isel(sample=slice(0, 64)), cfg, threads=threads)
    best = dict.fromkeys(cases, math.inf)
    for _ in range(rounds):
        for name, (ds, cfg) in cases.items():
            run = lambda ds=ds, cfg=cfg: stochsep.evaluate(ds, cfg, threads=threads)  # noqa: E731
            best[name] = min(best[name], _best(3, run))
    print(
        "== the aircraft's flow field and plunge: trajectories/s, best of "
        f"{rounds} x 3 calls, one process"
    )
    for name, (ds, _cfg) in cases.items():
        ref = "strong" if name.startswith("strong") else "calm"
        rate = ds.sizes["sample"] / best[name]
        ratio = best[ref] / best[name]
        print(f"  {name:<20s} {rate:12,.0f}   {ratio:5.2f} x the {ref} rate without it")
    print(f"end: {load()}")


def free_release_samples(m: int):
    """Random calm free releases as a samples Dataset (seed 17): the free-pitch accuracy draws.

    The paper's stores, airspeed uniform 50-80 m/s, alpha (the initial attitude) 0-90 degree,
    Munk factor 0-1, CG offset +-0.1 m and initial pitch rate +-60 degree/s.
    """
    import numpy as np
    import xarray as xr

    rng = np.random.default_rng(17)
    mld = np.array(list(PAPER_STORES.values()))[rng.integers(0, 3, m)]
    V, A = rng.uniform(50, 80, m), rng.uniform(0, 90, m)
    f_m, cg, q0 = rng.uniform(0, 1, m), rng.uniform(-0.1, 0.1, m), rng.uniform(-60, 60, m)
    return xr.Dataset(
        {
            "mass": ("sample", mld[:, 0]),
            "length": ("sample", mld[:, 1]),
            "diameter": ("sample", mld[:, 2]),
            "airspeed": ("sample", V),
            "alpha": ("sample", A),
            "aero.moment.munk_factor": ("sample", f_m),
            "aero.moment.cg_offset": ("sample", cg),
            "release.pitch_rate": ("sample", q0),
        }
    )


def free_pitch(quick: bool, threads: int) -> None:
    """aero.hold: free against the constant angle: rates, and the step's error against DOP853.

    The error is that of the minimum clearance over random free releases (Munk factor
    uniform 0-1, CG offset +-0.1 m, initial pitch rate +-60 deg/s) against
    :func:`stochsep.reference.reference_free_clearances` (DOP853, rtol = atol = 1e-10).
    """
    import numpy as np

    import stochsep
    from stochsep.core import kernel
    from stochsep.engine import _build, _kernel_inputs
    from stochsep.reference import reference_free_clearances

    base = stochsep.load_config()

    def cfg(hold: str, pitch_dt: float = 0.02, tol: float | None = None) -> dict:
        integ = {**base["integration"], "pitch_dt": pitch_dt, "pitch_method": "rk4"}
        if tol is not None:
            integ.update(pitch_method="rk45", pitch_tol=tol)
        return stochsep.load_config(
            {**base, "aero": {**base["aero"], "hold": hold}, "integration": integ}
        )

    n = 20_000 if quick else 100_000
    ds = samples(n)
    steps = (0.01, 0.02, 0.03, 0.05)
    tols = (1e-7, 1e-6, 3e-6, 1e-5)
    # the rows are measured in rounds, each round timing every row once, and each row's rate is
    # its best round: this machine's speed drifts over seconds by tens of percent, and rounds
    # spread a drift over every row alike rather than onto whichever row ran in a slow spell
    reps = 7
    print(
        f"== aero.hold: free (pitching dynamics), no turbulence, N = {n:,d}, best of {reps}"
        " rounds, each round timing every row once"
    )
    runs = [("angle_of_attack (dt 0.2 s)", cfg("angle_of_attack"))]
    runs += [("pitch_attitude (dt 0.2 s)", cfg("pitch_attitude"))]
    runs += [(f"free, rk4 at {h:g} s", cfg("free", h)) for h in steps]
    runs += [(f"free, rk45 at tol {tol:g}", cfg("free", tol=tol)) for tol in tols]
    for _label, c in runs:
        stochsep.evaluate(ds.isel(sample=slice(0, 64)), c)
    best = [math.inf] * len(runs)
    for _ in range(reps):
        for i, (_label, c) in enumerate(runs):
            best[i] = min(best[i], _best(1, stochsep.evaluate, ds, c))
    ref_rate = n / best[0]
    for (label, _c), t in zip(runs, best, strict=True):
        rate = n / t
        print(f"{label:>28s}: {rate:12,.0f} /s  ({rate / ref_rate:.3f} of the constant angle)")
    m = 60 if quick else 200
    rel = free_release_samples(m)
    ref = reference_free_clearances(base, rel)
    print(
        f"min_clearance error against DOP853, {m} random free releases ({(ref <= 0).mean():.1%} impacts):"
    )
    cases = [(f"rk4 at {h:<5g} s", cfg("free", h)) for h in (0.005, *steps, 0.1)]
    cases += [(f"rk45 at tol {tol:<5g}", cfg("free", tol=tol)) for tol in (1e-8, *tols, 1e-4)]
    for label, c in cases:
        d = np.abs(stochsep.evaluate(rel, c)["min_clearance"].values - ref)
        # the steps taken (the kernel's own output): per release, mean
        args = list(_kernel_inputs(_build(rel, c)))
        out = np.zeros((kernel.NOUT, m))
        kernel.run_batch(*args, out, np.zeros(m, np.int64))
        print(
            f"  {label}: max {d.max():.2e} m, 99th percentile {np.quantile(d, 0.99):.2e} m, "
            f"median {np.median(d):.2e} m, {out[kernel.O_STEPS].mean():.1f} steps"
        )
    _ = threads


# ------------------------------------------------------------------ subprocess workers
def _child_compile() -> None:
    t0 = time.perf_counter()
    import stochsep

    t_import = time.perf_counter() - t0
    ds = samples(64)
    ds_t = samples(64, turbulence="strong")
    t1 = time.perf_counter()
    stochsep.evaluate(ds)
    t_calm = time.perf_counter() - t1
    stochsep.evaluate(ds_t)
    t_first = time.perf_counter() - t1
    t2 = time.perf_counter()
    stochsep.evaluate(ds)
    stochsep.evaluate(ds_t)
    t_second = time.perf_counter() - t2
    out = {"import": t_import, "calm": t_calm, "first": t_first, "second": t_second}
    print(json.dumps(out))


def _child_compile_profile() -> None:
    """Warm every kernel path with this process's (empty) cache: where the compile time goes.

    Prints the seconds per path, the time in llvmlite's binding calls (LLVM parsing, optimising
    and emitting code: numba's ``numba:llvm_lock`` event), and the functions with the most
    exclusive compile seconds: a function's
    compile span (numba's ``numba:compile`` event) less its callees' spans nested in it. The
    rest of a span is numba's own front end: bytecode analysis, IR inlining, type inference
    and lowering to LLVM IR.
    """
    from numba.core import event

    spans: list[tuple[str, float, str]] = []

    class _Spans(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            fn = ev.data["dispatcher"].py_func
            spans.append(("start", time.perf_counter(), f"{fn.__module__}.{fn.__qualname__}"))

        def on_end(self, ev: event.Event) -> None:
            spans.append(("end", time.perf_counter(), ""))

    from stochsep.engine import warm

    llvm: list[float] = []
    t0 = time.perf_counter()
    with (
        event.install_listener("numba:compile", _Spans()),
        event.install_timer("numba:llvm_lock", llvm.append),
    ):
        seconds = warm()
    total = time.perf_counter() - t0
    own: dict[str, float] = {}
    stack: list[list] = []
    for kind, t, name in spans:
        if kind == "start":
            stack.append([name, t, 0.0])
            continue
        name, start, inner = stack.pop()
        own[name] = own.get(name, 0.0) + (t - start) - inner
        if stack:
            stack[-1][2] += t - start
    top = sorted(own.items(), key=lambda kv: -kv[1])[:12]
    print(json.dumps({"paths": seconds, "total": total, "llvm": sum(llvm), "top": top}))


def _child_memory(n: int, threads: int | None, turbulence: str | None) -> None:
    import resource

    import stochsep

    stochsep.evaluate(samples(64, turbulence=turbulence))  # compile / load the cache first
    ds = samples(n, turbulence=turbulence)
    before = _peak_now(resource)
    rss_now = _rss_now()
    t0 = time.perf_counter()
    res = stochsep.evaluate(ds, threads=threads)
    dt = time.perf_counter() - t0
    peak = _peak_now(resource)
    print(
        json.dumps(
            {
                "peak_kib": peak,
                "before_peak_kib": before,
                "before_rss_kib": rss_now,
                "seconds": dt,
                "impact": float(res["impact"].mean()),
            }
        )
    )


def _peak_now(resource) -> int:
    """Peak RSS of this process (KiB): VmHWM, the high-water mark of its own address space.

    Not ``ru_maxrss``: Linux carries the RSS high-water mark of the address space a process
    leaves at exec into it, and a child that Python's subprocess starts by vfork + exec leaves
    its parent's, so ``ru_maxrss`` reports at least the parent's peak (the benchmark's own
    process, about 1 GB after its N = 10^6 runs).
    """
    hwm = _status_kib("VmHWM")
    return hwm if hwm >= 0 else int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def _rss_now() -> int:
    return _status_kib("VmRSS")


def _status_kib(field: str) -> int:
    """A KiB field of /proc/self/status (-1 where there is none)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1])
    except OSError:
        pass
    return -1


def _run_child(args: list[str], env: dict[str, str] | None = None) -> dict:
    out = subprocess.run(
        [sys.executable, __file__, *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        cwd=ROOT,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def compile_profile() -> None:
    """Print where the compile time of every kernel path goes (:func:`_child_compile_profile`)."""
    print("== numba compilation of every kernel path, one process, private empty cache")
    with tempfile.TemporaryDirectory() as cache:
        prof = _run_child(["--child", "compile-profile"], {"NUMBA_CACHE_DIR": cache})
    total = prof["total"]
    paths = ", ".join(f"{k} {v:.1f} s" for k, v in prof["paths"].items())
    print(f"all paths in one process: {total:.1f} s ({paths})")
    llvm = prof["llvm"]
    print(
        f"LLVM (llvmlite binding calls: parsing, optimising, emitting code): {llvm:.1f} s "
        f"({llvm / total:.0%}); numba's front end the rest"
    )
    print("exclusive compile seconds (a function's span less its callees'), largest first:")
    for name, sec in prof["top"]:
        print(f"  {sec:6.1f} s  {sec / total:4.0%}  {name}")


# ------------------------------------------------------------------ A/B against another revision
#: trajectories per timed call of each A/B path (calls of trajectory())
AB_SIZES = {
    "calm": 200_000,
    "strong": 50_000,
    "held": 50_000,
    "held strong": 50_000,
    "free rk45": 50_000,
    "free rk4": 50_000,
    "trajectory": 200,
    "steered": 20_000,
}


def _ab_run(tree: Path, path: str, n: int, reps: int, warm: bool = False) -> dict:
    """One fresh process of ``ab_child.py`` on ``tree`` with an empty numba cache.

    With ``warm`` the tree's kept cache instead (:func:`identity.tree_cache`): the rates
    without the compile.
    """
    from identity import run_in_tree, tree_cache, tree_env

    with tempfile.TemporaryDirectory(prefix="stochsep-ab-cache-") as cache:
        env = tree_env(tree, cache)
        if warm:
            kept = tree_cache(tree)
            if kept is None:
                env.pop("NUMBA_CACHE_DIR")
            else:
                env["NUMBA_CACHE_DIR"] = kept
        argv = [str(ROOT / "benchmarks" / "ab_child.py"), path, str(n), str(reps)]
        return run_in_tree(tree, argv, env, f"ab {path}")


def ab(
    rev: str,
    rounds: int,
    reps: int,
    paths: list[str],
    scale: float,
    rev_b: str | None = None,
    warm: bool = False,
) -> None:
    """Print the A/B comparison of this tree (or ``rev_b``'s) with ``rev`` (module docstring)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ab_child import PATHS
    from identity import ab_tree

    unknown = sorted(set(paths) - set(PATHS))
    if unknown:
        raise SystemExit(f"ab: unknown paths {unknown}; known: {list(PATHS)}")
    old = ab_tree(rev)
    if rev_b is None:
        new = ROOT
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        ).stdout.strip()
        name = f"this tree ({head}{' + changes' if dirty else ''})"
    elif Path(rev_b).is_dir():
        new = Path(rev_b).resolve()
        name = f"the tree {new}"
    else:
        new = ab_tree(rev_b)
        name = f"{rev_b} ({new})"
    print(f"== A/B: A = {rev} ({old}), B = {name}")
    cache = "its tree's kept numba cache (no compile)" if warm else "an empty numba cache"
    print(
        f"each run a fresh process with {cache}; {rounds} rounds, A and B alternating "
        f"(B first in even rounds); rates best of {reps} calls per run"
    )
    res: dict[tuple[str, str], list[dict]] = {}
    for r in range(rounds):
        for path in paths:
            n = max(1, int(AB_SIZES[path] * scale))
            order = (("A", old), ("B", new)) if r % 2 == 0 else (("B", new), ("A", old))
            for side, tree in order:
                got = _ab_run(tree, path, n, reps, warm)
                res.setdefault((path, side), []).append(got)
                print(
                    f"  round {r + 1} {side} {path:>10s}: compile {got['compile']:6.1f} s, "
                    f"{got['rate']:12,.0f} /s  ({load()})",
                    flush=True,
                )
    print(f"== best of {rounds} rounds (ratios B / A; targets: compile <= 0.5, rate >= 0.9)")
    print(
        f"{'path':>10s} | {'compile A':>9s} {'compile B':>9s} {'B/A':>5s} | "
        f"{'rate A /s':>11s} {'rate B /s':>11s} {'B/A':>5s}"
    )
    for path in paths:
        a, b = res[(path, "A")], res[(path, "B")]
        ca, cb = min(x["compile"] for x in a), min(x["compile"] for x in b)
        ra, rb = max(x["rate"] for x in a), max(x["rate"] for x in b)
        print(
            f"{path:>10s} | {ca:8.1f}s {cb:8.1f}s {cb / ca:5.2f} | {ra:11,.0f} {rb:11,.0f} "
            f"{rb / ra:5.2f}"
        )
    print(f"end: {load()}")


# ------------------------------------------------------------------ scipy reference loop
def scipy_loop(n: int, seed: int = 3) -> float:
    """Plain solve_ivp (RK45, rtol = atol = 1e-8) per case; returns cases/s.

    Each case runs until the store leaves the tail region (aircraft-frame x below trailing-edge
    x - R - 1 m) or t_max.
    """
    from scipy.integrate import solve_ivp

    import stochsep
    from stochsep.aero import hoerner_coefficients
    from stochsep.engine import aircraft_pitch

    cfg = stochsep.load_config()
    rho = 1.189
    g = 9.80665
    te_x = cfg["aircraft"]["tail"]["trailing_edge"][0]
    t_max = cfg["integration"]["t_max"]
    ds = samples(n, seed)
    m, L, D = (ds[k].values for k in ("mass", "length", "diameter"))
    V, A = ds["airspeed"].values, ds["alpha"].values
    pitch = aircraft_pitch(V, cfg, rho)
    t0 = time.perf_counter()
    for i in range(n):
        cl, cd = hoerner_coefficients(math.radians(A[i]))
        k = rho * L[i] * D[i] / (2.0 * m[i])
        R = 0.5 * math.hypot(L[i], D[i])
        c, s = math.cos(pitch[i]), math.sin(pitch[i])
        x_lim = te_x - R - 1.0
        Vi = V[i]

        def rhs(_t, y, k=k, cl=cl, cd=cd, Vi=Vi):
            vx, vz = y[2], y[3]
            wn = math.hypot(vx, vz)
            return [vx - Vi, vz, k * wn * (-cd * vx - cl * vz), k * wn * (-cd * vz + cl * vx) - g]

        def leave(_t, y, c=c, s=s, x_lim=x_lim):
            return c * y[0] + s * y[1] - x_lim

        leave.terminal = True
        leave.direction = -1
        solve_ivp(
            rhs,
            (0.0, t_max),
            [0.0, 0.0, Vi, 0.0],
            method="RK45",
            rtol=1e-8,
            atol=1e-8,
            events=leave,
        )
    return n / (time.perf_counter() - t0)


# ------------------------------------------------------------------ main
def main() -> None:
    """Run the engine benchmarks (or, with ``--child``, one measurement in a subprocess)."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--quick", action="store_true", help="smaller sizes (smoke run)")
    ap.add_argument("--threads", type=int, default=None, help="numba threads (default: all)")
    ap.add_argument(
        "--compile-profile",
        action="store_true",
        help="only profile the compilation of every kernel path (one process, empty cache)",
    )
    ap.add_argument(
        "--ab",
        nargs="?",
        const="8ef3649",
        metavar="REV",
        help="only compare with git revision REV (default 8ef3649), side by side",
    )
    ap.add_argument(
        "--b", default=None, metavar="REV_B", help="A/B: B is revision REV_B (default this tree)"
    )
    ap.add_argument(
        "--warm",
        action="store_true",
        help="A/B: each tree's kept numba cache, the rates only (its compile column is the load)",
    )
    ap.add_argument("--rounds", type=int, default=3, help="A/B rounds (default 3)")
    ap.add_argument("--reps", type=int, default=3, help="A/B timed calls per run (default 3)")
    ap.add_argument("--paths", default=None, help="A/B paths, comma-separated (default all)")
    ap.add_argument(
        "--scale", type=float, default=1.0, help="A/B: scale the timed calls' sizes (default 1)"
    )
    ap.add_argument(
        "--flow", action="store_true", help="only the rates with the aircraft's flow field"
    )
    ap.add_argument("--child", nargs="*", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child is not None:
        if a.child[0] == "compile":
            _child_compile()
        elif a.child[0] == "compile-profile":
            _child_compile_profile()
        else:
            th = None if a.child[2] == "none" else int(a.child[2])
            _child_memory(int(a.child[1]), th, None if a.child[3] == "none" else a.child[3])
        return

    import numba
    import numpy as np

    sizes = [10_000, 100_000] if a.quick else [10_000, 100_000, 1_000_000]
    sizes_t = [100_000] if a.quick else [100_000, 1_000_000]
    n_mem = 100_000 if a.quick else 1_000_000
    n_ivp = 50 if a.quick else 500
    threads = a.threads if a.threads is not None else numba.config.NUMBA_NUM_THREADS

    print("== machine")
    print(
        f"nproc {os.cpu_count()}, CPU {cpu_model()}, numba {numba.__version__}, "
        f"numba threads {threads} (of {numba.config.NUMBA_NUM_THREADS}), python {platform.python_version()}"
    )
    print(f"start: {load()}")
    if a.ab is not None:
        sys.path.insert(0, str(ROOT / "benchmarks"))
        from ab_child import PATHS

        paths = list(PATHS) if a.paths is None else [p.strip() for p in a.paths.split(",")]
        ab(a.ab, a.rounds, a.reps, paths, a.scale, a.b, a.warm)
        return
    if a.compile_profile:
        compile_profile()
        return
    if a.flow:
        flow_field(a.rounds, threads, a.quick)
        return

    print("== numba compilation (fresh process, private empty cache, then cached)")
    with tempfile.TemporaryDirectory() as cache:
        env = {"NUMBA_CACHE_DIR": cache}
        cold = _run_child(["--child", "compile"], env)
        warm = _run_child(["--child", "compile"], env)
    print(
        f"cold: first evaluate() of a calm study {cold['calm']:.1f} s; with a strong-turbulence "
        f"one after it (the turbulent lane driver) {cold['first']:.1f} s "
        f"(import {cold['import']:.1f} s; a second call takes {cold['second']:.3f} s)"
    )
    print(f"cached: first calls {warm['first']:.2f} s (loading the on-disk cache)")
    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        code = (
            "import sys; from stochsep.pipeline import step_compile; step_compile(sys.argv[1], 2)"
        )
        record = Path(cache) / "compile.txt"
        subprocess.run(
            [sys.executable, "-c", code, str(record)],
            env={**os.environ, "NUMBA_CACHE_DIR": cache},
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
        wall = time.perf_counter() - t0
        per_path = "; ".join(record.read_text().splitlines()[1:-1])
    print(
        f"compile_kernels (every kernel path, 2 processes), empty cache: {wall:.1f} s wall ({per_path})"
    )

    import stochsep
    from stochsep import engine

    cfg = stochsep.load_config()
    stochsep.evaluate(samples(64), cfg)
    stochsep.evaluate(samples(64, turbulence="strong"), cfg)

    print(
        "== stochsep.evaluate, trajectories/s (best of repeats; build = engine._build, "
        "kernel = engine._run)"
    )
    rates = {}
    for label, turb, ns in (
        ("no turbulence", None, sizes),
        ("strong turbulence, 150 m", "strong", sizes_t),
    ):
        for n in ns:
            ds = samples(n, turbulence=turb)
            reps = 4 if n <= 100_000 else 3
            best = math.inf
            for _ in range(reps):
                t0 = time.perf_counter()
                stochsep.evaluate(ds, cfg, threads=threads)
                best = min(best, time.perf_counter() - t0)
            arrays = engine._build(ds, cfg)
            t_build = _best(reps, engine._build, ds, cfg)
            t_kern = _best(reps, engine._run, arrays, threads, False, 1 << 16)
            t_kern1 = _best(reps, engine._run, arrays, 1, False, 1 << 16)
            rates[(turb, n)] = n / best
            print(
                f"{label:>26s}  N = {n:>9,d}: evaluate {n / best:12,.0f} /s  ({best:.3f} s; "
                f"build {t_build:.3f} s, kernel {t_kern:.3f} s = {n / t_kern:,.0f} /s, "
                f"kernel 1 thread {n / t_kern1:,.0f} /s)"
            )
    print(f"after evaluate runs: {load()}")

    n_row = sizes[-1]
    print(
        f"== config keys per row (aircraft.mass, atmosphere.isa_offset, aircraft.tail.height, "
        f"release.velocity.0 per trajectory), no turbulence, N = {n_row:,d}"
    )
    cfg_isa = stochsep.load_config({"atmosphere": {"density": None}})
    ds = samples(n_row)
    rng = np.random.default_rng(3)
    rows = ds.copy()
    rows["aircraft.mass"] = ("sample", rng.uniform(35_000.0, 70_000.0, n_row))
    rows["atmosphere.isa_offset"] = ("sample", rng.uniform(-20.0, 30.0, n_row))
    rows["aircraft.tail.height"] = ("sample", rng.uniform(-1.008, -0.608, n_row))
    rows["release.velocity.0"] = ("sample", rng.uniform(-2.0, 0.0, n_row))
    stochsep.evaluate(rows.isel(sample=slice(0, 64)), cfg_isa)
    t_plain = _best(3, stochsep.evaluate, ds, cfg_isa)
    t_rows = _best(3, stochsep.evaluate, rows, cfg_isa)
    print(
        f"stores only {n_row / t_plain:12,.0f} /s;  with 4 config keys per row "
        f"{n_row / t_rows:12,.0f} /s  (ratio {t_plain / t_rows:.2f})"
    )

    free_pitch(a.quick, threads)

    print(f"== scipy solve_ivp loop (RK45, rtol = atol = 1e-8, leave-tail event), {n_ivp} cases")
    ivp = scipy_loop(n_ivp)
    n_top = sizes[-1]
    print(
        f"solve_ivp {ivp:,.0f} /s;  evaluate(N = {n_top:,d}) / solve_ivp = "
        f"{rates[(None, n_top)] / ivp:,.0f}x"
    )

    print(f"== peak memory of an N = {n_mem:,d} evaluation (fresh subprocess, VmHWM)")
    for turb in ("none", "strong"):
        m = _run_child(["--child", "memory", str(n_mem), str(threads), turb])
        print(
            f"turbulence {turb:>6s}: peak RSS {m['peak_kib'] / 1024:.0f} MiB (process before the "
            f"call: RSS {m['before_rss_kib'] / 1024:.0f} MiB, peak {m['before_peak_kib'] / 1024:.0f} MiB; "
            f"call {m['seconds']:.2f} s)"
        )
    print(f"end: {load()}")
    _ = np


if __name__ == "__main__":
    main()
