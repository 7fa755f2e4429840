"""The compiled numba core: the trajectory kernel, the gust generator and the random streams.

The files, by concern (each a short module of numba functions on raw float arrays, SI units):

- :mod:`~stochsep.core.layout`: the names of every row, column and constant that crosses the
  boundary with :mod:`stochsep.engine` (``P_*``, ``I_*``, ``C_*``, ``G_*``, ``O_*``, ``R_*``,
  the flags, the gust buffer's size); no code.
- :mod:`~stochsep.core.rng`, :mod:`~stochsep.core.gusts`: the random streams (theory §5.4)
  and the exact Dryden gust generation (theory §5.2, §5.3).
- :mod:`~stochsep.core.physics`: the aerodynamic coefficients, force and moment, and the
  right-hand sides (theory §3.1, §3.2, §4.1, §4.2).
- :mod:`~stochsep.core.integrators`: RK4's stage arithmetic and Dormand-Prince 5(4)
  (theory §4.3).
- :mod:`~stochsep.core.air`: the air at a point (:func:`~stochsep.core.air._with_flow`, the
  one place where a stage's air velocity is made: the gust plus the aircraft's flow field) and
  the reference kernel's gust grid.
- :mod:`~stochsep.core.flow`: the aircraft's flow field at the store, the horseshoe vortex and
  the surveyed table (theory §4.4).
- :mod:`~stochsep.core.aircraft`: the aircraft's motion, the door's position and velocity at
  t (:func:`~stochsep.core.aircraft._door`).
- :mod:`~stochsep.core.clearance`: the distance to the tail chord and its minimum inside a
  step (theory §6.2).
- :mod:`~stochsep.core.reference`: the reference kernel :func:`run_one` (every mode, one
  trajectory; theory §6.3 for its end and outputs).
- :mod:`~stochsep.core.lane_steps`, :mod:`~stochsep.core.lane_rk` and
  :mod:`~stochsep.core.lanes`: the SIMD lane variants (their state rows, loading and gusts;
  their steps; the variants themselves).
- :mod:`~stochsep.core.routing`: routing by capability (plain NumPy): each row's features
  from its inputs, each variant's declared features, and the route written into the row
  (``I[I_ROUTE]``) that the lanes load by; a feature no variant declares runs on the
  reference kernel.
- :mod:`~stochsep.core.drivers`: :func:`fill_params` and the parallel drivers of the routed
  blocks (:func:`run_batch`, :func:`run_steered`).
- :mod:`~stochsep.core.kernel`: a re-export of the names above, for the tests and benchmarks.

Numba's on-disk cache checks only the source file of the function it compiled, not its callees
in other modules: after an edit of :mod:`stochsep.core.gusts` or :mod:`stochsep.core.rng` it
would load a kernel with the old callees inlined. So the cache directory is keyed by a hash of
every source file of this package (:data:`SOURCE_HASH`): an edit anywhere here selects a new,
empty directory, and stale machine code can never run. The directory is
``stochsep/core/__pycache__/numba-<hash>`` when that is writable, else
``~/.cache/stochsep/numba-<hash>``; with ``NUMBA_CACHE_DIR`` set it is
``$NUMBA_CACHE_DIR/numba-<hash>``.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

_HERE = Path(__file__).resolve().parent


def _source_hash() -> str:
    """The first 16 hex digits of the SHA-256 of this package's ``*.py`` files, by name."""
    h = hashlib.sha256()
    for path in sorted(_HERE.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


#: hash of the sources of :mod:`stochsep.core` that keys the numba cache directory
SOURCE_HASH = _source_hash()


def _cache_dir() -> Path:
    """The numba cache directory for these sources (see the module docstring)."""
    name = f"numba-{SOURCE_HASH}"
    base = os.environ.get("NUMBA_CACHE_DIR")
    if base:
        return Path(base) / name
    tree = _HERE / "__pycache__"
    try:
        tree.mkdir(exist_ok=True)
        if os.access(tree, os.W_OK):
            return tree / name
    except OSError:
        pass
    return Path.home() / ".cache" / "stochsep" / name


#: where numba caches the compiled kernels of this version of the sources
CACHE_DIR = _cache_dir()
# (read by numba when each cached function is declared, i.e. when the submodules are imported)
numba.config.CACHE_DIR = str(CACHE_DIR)  # type: ignore[attr-defined]
