"""CF conventions check of written NetCDF files with the IOOS compliance checker.

Reusable by any test: ``assert_cf_clean(path)`` fails with the checker's messages when a file
has a failed high-priority (error-level) check of CF-1.10; medium and low priorities
(warnings, recommendations) are reported by :func:`cf_report` but do not fail it.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

CF = "cf:1.10"
LEVELS = {3: "error", 2: "warning", 1: "info"}


def _walk(results: Iterable) -> Iterable:
    for r in results:
        yield r
        yield from _walk(getattr(r, "children", None) or [])


def cf_report(path: str | os.PathLike[str]) -> dict[str, list[str]]:
    """Failed CF-1.10 checks of ``path`` by level ('error', 'warning', 'info').

    Each entry reads ``"<check name>: <message>"``. A check that raised inside the checker is
    listed as an error.
    """
    from compliance_checker.runner import CheckSuite

    suite = CheckSuite()
    suite.load_all_available_checkers()
    ds = suite.load_dataset(os.fspath(path))
    try:
        groups, crashed = suite.run_all(ds, [CF], skip_checks=[])[CF]
    finally:
        close = getattr(ds, "close", None)
        if close is not None:
            close()
    out: dict[str, list[str]] = {name: [] for name in LEVELS.values()}
    for r in groups:
        scored, possible = r.value if isinstance(r.value, tuple) else (int(r.value), 1)
        if possible == 0 or scored >= possible:
            continue
        level = LEVELS.get(int(r.weight), "info")
        name = r.name if isinstance(r.name, str) else " ".join(map(str, r.name))
        msgs = [m for m in r.msgs if m] or ["(no message)"]
        out[level] += [f"{name}: {m}" for m in msgs]
    out["error"] += [f"{name}: checker raised {exc!r}" for name, (exc, _tb) in crashed.items()]
    return out


def cf_errors(path: str | os.PathLike[str]) -> list[str]:
    """The messages of the failed error-level (high-priority) CF-1.10 checks of ``path``."""
    return cf_report(path)["error"]


def assert_cf_clean(path: str | os.PathLike[str]) -> None:
    """Fail with the checker's messages unless ``path`` has no CF-1.10 error."""
    errors = cf_errors(path)
    assert not errors, f"{path}: {len(errors)} CF-1.10 errors:\n" + "\n".join(errors)
