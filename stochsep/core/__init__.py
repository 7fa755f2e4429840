"""The compiled numba core: the trajectory kernel, the gust generator and the random streams.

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
