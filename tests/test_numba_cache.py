"""numba's on-disk cache: every cached kernel under its own name, and the same results loaded.

numba names a compiled function's machine code by its module, qualified name and a count of
the compilations in the process that compiled it. Two cached functions with one qualified name
(closures of one factory) can be stored, by two processes, under one symbol with two bodies; a
process that loads both then runs one body for both.
"""

from __future__ import annotations

import importlib
import json
import os
import pkgutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from numba.core.registry import CPUDispatcher

import stochsep.core
from stochsep import turbulence
from stochsep.core import kernel

#: every module of the compiled core (the kernel is split by concern over several files)
CORE_MODULES = [
    importlib.import_module(f"stochsep.core.{m.name}")
    for m in pkgutil.iter_modules(stochsep.core.__path__)
]

ROOT = Path(__file__).resolve().parents[1]


def test_every_cached_kernel_has_its_own_name():
    dispatchers = {
        id(obj): obj
        for module in (*CORE_MODULES, turbulence)
        for obj in vars(module).values()
        if isinstance(obj, CPUDispatcher)
    }
    names = Counter((f.py_func.__module__, f.py_func.__qualname__) for f in dispatchers.values())
    assert len(names) > 20  # (the kernel's functions are all seen)
    assert [n for n, k in names.items() if k > 1] == []
    lanes = (
        kernel._lanes_plain,
        kernel._lanes_turb,
        kernel._lanes_general,
        kernel._lanes_free,
        kernel._lanes_free_rk4,
    )
    assert [f.py_func.__qualname__ for f in lanes] == [
        "_lanes_plain",
        "_lanes_turb",
        "_lanes_general",
        "_lanes_free",
        "_lanes_free_rk4",
    ]


_RUN = """
import hashlib, json, sys
import numpy as np, xarray as xr
import stochsep
rng = np.random.default_rng(5)
n = 4000
ds = xr.Dataset({
    "mass": ("sample", rng.uniform(60.0, 120.0, n)),
    "length": ("sample", rng.uniform(0.6, 1.2, n)),
    "diameter": ("sample", rng.uniform(0.3, 0.5, n)),
    "airspeed": ("sample", rng.uniform(50.0, 80.0, n)),
    "alpha": ("sample", rng.uniform(0.0, 90.0, n)),
})
base = stochsep.load_config()
paths = {
    "const": ("angle_of_attack", "rk45"),
    "rk45": ("free", "rk45"),
    "rk4": ("free", "rk4"),
}
out = {}
for name in sys.argv[1].split(","):
    hold, method = paths[name]
    cfg = stochsep.load_config({
        **base,
        "aero": {**base["aero"], "hold": hold},
        "integration": {**base["integration"], "pitch_method": method},
    })
    mc = stochsep.evaluate(ds, cfg)["min_clearance"].values
    out[name] = hashlib.sha256(mc.tobytes()).hexdigest()
print(json.dumps(out))
"""


def _run(paths: str, cache: Path) -> dict[str, str]:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    done = subprocess.run(
        [sys.executable, "-c", _RUN, paths],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_kernels_loaded_from_the_cache_in_any_order_give_their_own_results(tmp_path):
    # the order of cached compilations in which, before each lane variant had its own name,
    # the free RK4 lanes ran the plain lanes' code (every min_clearance 0) in a process that
    # loaded the constant angle's lanes first
    first = _run("rk45", tmp_path)
    first.update(_run("const", tmp_path))
    first.update(_run("const,rk45,rk4", tmp_path))
    assert _run("const,rk4", tmp_path) == {"const": first["const"], "rk4": first["rk4"]}
    assert _run("rk4,rk45,const", tmp_path) == first
