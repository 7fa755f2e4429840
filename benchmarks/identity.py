"""Bit-identity check of the kernel: the sha256 of every output array of every path.

    .venv/bin/python benchmarks/identity.py [--n N] [--json FILE]
    .venv/bin/python benchmarks/identity.py --against 8ef3649 [--n N]

Runs every kernel path on fixed samples and prints, per path, the sha256 of each output
array (every variable of the Dataset :func:`stochsep.evaluate` or :func:`stochsep.trajectory`
returns, and ``out`` and ``flags`` of the reference kernel's driver ``run_serial``). Paths:
the constant angle calm, in weak and in strong turbulence and on mixed levels, with per-row
config keys; the attitude held (``pitch_attitude``) calm and strong; the attitude free with
rk45 and rk4, calm and (on the reference kernel) strong, and with a tabulated C_m; the table
aerodynamic modes (``aero.model: tabulated``, attitude held, angle of attack and free);
``trajectory`` (calm, strong, free); steered innovations; the aircraft's flow field (the
horseshoe: its calm lanes, the reference kernel's modes, ``trajectory``); and ``run_serial``.

With ``--against REV`` the same script runs, in a subprocess, on the tree of git revision REV
(extracted once by :func:`ab_tree` under ``$STOCHSEP_AB_DIR``, default
``~/.cache/stochsep-ab``, and imported from there with this environment's packages) and on
this tree, each with its own empty numba cache, and prints for each path whether every hash is
equal.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


# ------------------------------------------------------------------ another revision's tree
def ab_dir() -> Path:
    """Where the trees of other revisions are kept between runs."""
    return Path(os.environ.get("STOCHSEP_AB_DIR", Path.home() / ".cache" / "stochsep-ab"))


def ab_tree(rev: str) -> Path:
    """The source tree of git revision ``rev``, extracted (``git archive``) once and kept.

    The tree is imported by putting it first on ``PYTHONPATH`` (:func:`tree_env`): it runs
    with this environment's packages (numba, numpy, ...), so the two trees differ in their
    own sources only. No git worktree is registered.
    """
    full = subprocess.run(
        ["git", "rev-parse", "--verify", f"{rev}^{{commit}}"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    dest = ab_dir() / full[:12]
    if (dest / ".complete").exists():
        return dest
    dest.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(
        ["git", "archive", "--format=tar", full], cwd=ROOT, check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    (dest / ".complete").write_text(full + "\n")
    return dest


def tree_env(tree: Path, cache: str) -> dict[str, str]:
    """The environment of a child that imports stochsep from ``tree`` with numba cache ``cache``."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tree), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["NUMBA_CACHE_DIR"] = cache
    return env


# ------------------------------------------------------------------ the paths
def _digest(a) -> str:
    import numpy as np

    a = np.ascontiguousarray(np.asarray(a))
    h = hashlib.sha256(str(a.dtype).encode() + str(a.shape).encode())
    h.update(a.tobytes())
    return h.hexdigest()


def _dataset_hashes(ds) -> dict[str, str]:
    out = {name: _digest(ds[name].values) for name in sorted(ds.data_vars)}
    for name in sorted(ds.coords):
        out[f"coord:{name}"] = _digest(ds[name].values)
    return out


def _samples(n: int, seed: int, levels: tuple[str, ...]):
    """Random paper stores (V ~ U[50, 80] m/s, alpha ~ U[0, 90] degree) on the given levels."""
    import numpy as np
    import xarray as xr

    rng = np.random.default_rng(seed)
    table = np.array([(33.0, 0.90, 0.30), (41.5, 1.17, 0.30), (57.0, 1.00, 0.40)])
    mld = table[rng.integers(0, 3, n)]
    ds = xr.Dataset(
        {
            "mass": ("sample", mld[:, 0]),
            "length": ("sample", mld[:, 1]),
            "diameter": ("sample", mld[:, 2]),
            "airspeed": ("sample", rng.uniform(50.0, 80.0, n)),
            "alpha": ("sample", rng.uniform(0.0, 90.0, n)),
            "turbulence": ("sample", np.asarray(levels)[rng.integers(0, len(levels), n)]),
        },
        coords={"sample": np.arange(n)},
    )
    return ds


def _free_rows(ds, seed: int):
    """Free releases: Munk factor, CG offset and initial pitch rate per row."""
    import numpy as np

    rng = np.random.default_rng(seed)
    n = ds.sizes["sample"]
    ds = ds.copy()
    ds["aero.moment.munk_factor"] = ("sample", rng.uniform(0.0, 1.0, n))
    ds["aero.moment.cg_offset"] = ("sample", rng.uniform(-0.1, 0.1, n))
    ds["release.pitch_rate"] = ("sample", rng.uniform(-60.0, 60.0, n))
    return ds


def _config(base, tmp: Path, **aero):
    import stochsep

    cfg = {**base, "seed": 2024}
    integ = dict(base["integration"])
    if "pitch_method" in aero:
        integ["pitch_method"] = aero.pop("pitch_method")
    moment = aero.pop("moment", None)
    a = {**base["aero"], **aero}
    if moment is not None:
        a["moment"] = {**base["aero"]["moment"], **moment}
    if a.get("model") == "tabulated":
        a["table"] = str(ROOT / "tests" / "data" / "aero_table.csv")
    cfg["aero"] = a
    cfg["integration"] = integ
    cfg["free_pitch"] = {**base["free_pitch"], "enabled": False}
    return stochsep.load_config(cfg)


def run_paths(n: int) -> dict[str, dict[str, str]]:
    """The sha256 of every output of every path (see the module docstring)."""
    import numpy as np

    import stochsep
    from stochsep import engine
    from stochsep.core import kernel, layout

    base = stochsep.load_config()
    tmp = Path(tempfile.mkdtemp(prefix="stochsep-identity-"))
    cm = tmp / "cm.csv"
    cm.write_text(
        "alpha_deg, cm\n"
        + "".join(
            f"{float(a)!r}, {float(-0.004 * a + 1e-6 * a**2)!r}\n"
            for a in np.linspace(-180.0, 180.0, 73)
        )
    )
    calm = _samples(n, 11, ("none",))
    weak = _samples(n, 12, ("weak",))
    strong = _samples(n, 13, ("strong",))
    mixed = _samples(n, 14, ("none", "weak", "moderate", "strong"))
    small = max(n // 10, 50)
    free_calm = _free_rows(_samples(n, 15, ("none",)), 1)
    free_strong = _free_rows(_samples(small, 16, ("strong",)), 2)
    rows = calm.copy()
    rng = np.random.default_rng(3)
    rows["aircraft.mass"] = ("sample", rng.uniform(35_000.0, 70_000.0, n))
    rows["atmosphere.isa_offset"] = ("sample", rng.uniform(-20.0, 30.0, n))
    rows["aircraft.tail.height"] = ("sample", rng.uniform(-1.008, -0.608, n))
    rows["release.velocity.0"] = ("sample", rng.uniform(-2.0, 0.0, n))

    const = _config(base, tmp)
    held = _config(base, tmp, hold="pitch_attitude")
    rk45 = _config(base, tmp, hold="free", pitch_method="rk45")
    rk4 = _config(base, tmp, hold="free", pitch_method="rk4")
    cm_free = _config(base, tmp, hold="free", moment={"table": str(cm)})
    tab = _config(base, tmp, model="tabulated")
    tab_held = _config(base, tmp, model="tabulated", hold="pitch_attitude")
    tab_free = _config(base, tmp, model="tabulated", hold="free")
    isa = stochsep.load_config({**const, "atmosphere": {**const["atmosphere"], "density": None}})

    res: dict[str, dict[str, str]] = {}

    def ev(name, ds, cfg, **kw):
        try:
            res[name] = _dataset_hashes(stochsep.evaluate(ds, cfg, **kw))
        except Exception as e:  # (reported as a path that differs, the others still run)
            res[name] = {"error": f"{type(e).__name__}: {e}"}

    ev("calm", calm, const)
    ev("weak", weak, const)
    ev("strong", strong, const)
    ev("mixed levels", mixed, const)
    ev("per-row config keys", rows, isa)
    ev("held pitch attitude, calm", calm, held)
    ev("held pitch attitude, strong", strong, held)
    ev("held pitch attitude, mixed levels", mixed, held)
    ev("free rk45, calm", free_calm, rk45)
    ev("free rk4, calm", free_calm, rk4)
    ev("free rk45, strong (reference kernel)", free_strong, rk45)
    ev("free rk4, strong (reference kernel)", free_strong, rk4)
    cm_rows = calm.isel(sample=slice(0, small)).copy()
    cm_rows["release.pitch_rate"] = ("sample", rng.uniform(-60.0, 60.0, small))
    ev("free rk45, C_m table", cm_rows, cm_free)
    ev("table, angle of attack, mixed levels", mixed.isel(sample=slice(0, small)), tab)
    ev("table, pitch attitude, mixed levels", mixed.isel(sample=slice(0, small)), tab_held)
    ev("table, free, calm", free_calm.isel(sample=slice(0, small)), tab_free)
    st = strong.isel(sample=slice(0, small))
    ev("steered innovations, strong", st, const, innovations=engine.innovations(st, const))
    sth = mixed.isel(sample=slice(0, small))
    ev(
        "steered innovations, held, mixed levels",
        sth,
        held,
        innovations=engine.innovations(sth, held),
    )
    one = {"mass": 41.5, "length": 1.17, "diameter": 0.3, "airspeed": 61.0, "alpha": 35.0}
    for name, cfg, turb in (
        ("trajectory, calm", const, "none"),
        ("trajectory, strong", const, "strong"),
        ("trajectory, held, strong", held, "strong"),
        ("trajectory, free rk45", rk45, "none"),
        ("trajectory, free rk4, strong", rk4, "strong"),
        ("trajectory, table", tab, "moderate"),
    ):
        res[name] = _dataset_hashes(stochsep.trajectory(cfg, **one, turbulence=turb, seed=3))
    if "flow_field" in base["aircraft"]:  # (the aircraft's flow field; trees before it lack it)

        def flow(cfg, model="horseshoe"):
            return stochsep.load_config(
                {**cfg, "aircraft": {**cfg["aircraft"], "flow_field": {"model": model}}}
            )

        ev("horseshoe, calm (its lanes)", calm, flow(const))
        ev("horseshoe, mixed levels", mixed.isel(sample=slice(0, small)), flow(const))
        ev("horseshoe, held, calm", calm.isel(sample=slice(0, small)), flow(held))
        ev("horseshoe, free rk45, calm", free_calm.isel(sample=slice(0, small)), flow(rk45))
        res["trajectory, horseshoe"] = _dataset_hashes(
            stochsep.trajectory(flow(const), **one, turbulence="none", seed=3)
        )
    for name, ds, cfg in (
        ("run_serial (reference kernel), held, mixed levels", mixed, held),
        ("run_serial (reference kernel), free rk45, calm", free_calm, rk45),
    ):
        args = list(engine._kernel_inputs(engine._build(ds.isel(sample=slice(0, small)), cfg)))
        m = args[0].shape[1]
        out = np.zeros((kernel.NOUT, m))
        flags = np.zeros(m, np.int64)
        kernel.run_serial(*args, out, flags)
        # (by row name: a row a tree does not have is new there, not a difference)
        rows = {f"out.{r}": getattr(layout, r, None) for r in _OUT_ROWS}
        res[name] = {k: _digest(out[j]) for k, j in rows.items() if j is not None}
        res[name]["flags"] = _digest(flags)
    if hasattr(layout, "G_PLUNGE"):
        # the aircraft's plunge (theory §4.5): new against trees without it
        def plunge(c):
            return stochsep.load_config(
                {**c, "aircraft": {**c["aircraft"], "gust_response": "plunge"}}
            )

        ev("plunge, mixed levels", mixed.isel(sample=slice(0, small)), plunge(const))
        ev("plunge, free rk45, strong", free_strong.isel(sample=slice(0, small)), plunge(rk45))
        res["trajectory, plunge"] = _dataset_hashes(
            stochsep.trajectory(plunge(const), **one, turbulence="strong", seed=3)
        )
    return res


#: the kernel's output rows by name (those a tree lacks are skipped)
_OUT_ROWS = (
    "O_CLEARANCE", "O_T", "O_X", "O_Z", "O_T_END", "O_STEPS", "O_THETA", "O_VZA0", "O_DZA",
)  # fmt: skip


# ------------------------------------------------------------------ the command line
def _paths_source() -> str:
    """The text of this script from its paths' section to the command line's (the paths it runs)."""
    text = Path(__file__).read_text()
    return text[text.index("-- the paths\n") : text.index("def _child(")]


def _child(n: int) -> None:
    import stochsep

    res = run_paths(n)
    print(json.dumps({"stochsep": stochsep.__file__, "paths": res}))


def tree_cache(tree: Path) -> str | None:
    """The kept numba cache of an extracted tree, or None for a tree with its own checkout.

    The cache directory is keyed by the hash of the tree's core sources (and numba's index by
    the source path), so it never serves another tree's code; kept, a rerun compiles nothing.
    A tree not under :func:`ab_dir` (this checkout, or a copy) uses its usual cache,
    ``stochsep/core/__pycache__``, shared with its tests.
    """
    if ab_dir().resolve() not in tree.resolve().parents:
        return None
    cache = ab_dir() / "numba-cache"
    cache.mkdir(parents=True, exist_ok=True)
    return str(cache)


def run_in_tree(tree: Path, argv: list[str], env: dict, what: str) -> dict:
    """Run ``argv`` in a fresh process on ``tree`` and return its last stdout line as JSON.

    The child must print a JSON object with the file ``stochsep`` was imported from; it is
    checked to be the tree's own (``what`` names the caller in the errors).
    """
    done = subprocess.run(
        [sys.executable, *argv], cwd=tree, env=env, capture_output=True, text=True
    )
    if done.returncode:
        sys.stderr.write(done.stderr)
        raise SystemExit(f"{what}: the child on {tree} failed")
    got = json.loads(done.stdout.strip().splitlines()[-1])
    want = tree / "stochsep" / "__init__.py"
    if Path(got["stochsep"]).resolve() != want.resolve():
        raise SystemExit(f"{what}: the child imported {got['stochsep']}, not {want}")
    return got


def _run_tree(tree: Path, n: int) -> dict:
    kept = tree_cache(tree)
    env = tree_env(tree, kept or "")
    if kept is None:
        env.pop("NUMBA_CACHE_DIR")
    argv = [str(HERE / "identity.py"), "--child", "--n", str(n)]
    return run_in_tree(tree, argv, env, "identity")["paths"]


def main() -> None:
    """Print the hashes of this tree, or compare them with another revision's."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--n", type=int, default=4000, help="samples per path (default 4000)")
    ap.add_argument("--against", metavar="REV", help="compare with git revision REV's tree")
    ap.add_argument("--json", metavar="FILE", help="also write the hashes to FILE")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        _child(a.n)
        return
    if a.against is None:
        sys.path.insert(0, str(ROOT))
        res = run_paths(a.n)
        for path, hashes in res.items():
            print(f"== {path}")
            for k, v in hashes.items():
                print(f"  {k:>16s} {v}")
        if a.json:
            Path(a.json).write_text(json.dumps(res, indent=1) + "\n")
        return
    old_tree = ab_tree(a.against)
    print(f"{a.against}: {old_tree}; this tree: {ROOT}; n = {a.n}", flush=True)
    # the other tree's hashes are kept beside it, keyed by n and the source of the paths
    key = hashlib.sha256(_paths_source().encode()).hexdigest()[:12]
    kept = old_tree / f".identity-{a.n}-{key}.json"
    if kept.exists():
        old = json.loads(kept.read_text())
        print(f"(its hashes from {kept})")
    else:
        old = _run_tree(old_tree, a.n)
        kept.write_text(json.dumps(old) + "\n")
    new = _run_tree(ROOT, a.n)
    bad = 0
    for path in sorted(set(old) | set(new), key=lambda p: list(old).index(p) if p in old else 999):
        o, w = old.get(path), new.get(path)
        if o is None:  # (a path of an input the other tree does not have: new, not a difference)
            print(f"      new  {path} ({len(w or {})} arrays)")
            continue
        if w is None:
            print(f"  missing  {path} (this tree lacks it)")
            bad += 1
            continue
        # (an array of the old tree that is missing or changed differs; one only the new tree
        # writes is a new output, listed but not a difference)
        diff = [k for k in sorted(o) if o[k] != w.get(k)]
        added = sorted(set(w) - set(o))
        print(f"  {'equal' if not diff else 'DIFFER':>7s}  {path}  ({len(o)} arrays)", end="")
        print(f": {', '.join(diff)}" if diff else "", end="")
        print(f"; new here: {', '.join(added)}" if added else "")
        bad += bool(diff)
    print(f"{len(old)} paths, {bad} differ" if bad else f"all {len(old)} paths bit-identical")
    if a.json:
        Path(a.json).write_text(json.dumps({"old": old, "new": new}, indent=1) + "\n")
    raise SystemExit(1 if bad else 0)


if __name__ == "__main__":
    main()
