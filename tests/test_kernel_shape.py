"""The compiled core's shape (issue #29): parameters grouped in records, functions short.

A kernel function takes at most 12 parameters, what travels together grouped as records
(tuples: the tail chord, a step's path, the coefficients, the environment, the tables, the gust
source); a function is at most 150 lines; a file at most 800. The few that are not yet
are listed with their present size: the list may only shrink (an entry that grows fails, and
so does one that has come within the limit and is still listed).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parents[1] / "stochsep" / "core"

MAX_PARAMS = 12
MAX_LINES = 150
MAX_FILE_LINES = 800

#: (file, function): parameters, for the compiled entry points still over the limit (the lane
#: variants' closure and two parallel drivers take the batch's arrays one by one)
WIDE = {
    ("lanes.py", "_lanes"): 14,
    ("drivers.py", "_drive_columns"): 13,
}
#: (file, function): lines, for the functions still over the limit
LONG = {
    ("reference.py", "run_one"): 209,
    ("lanes.py", "_lanes_variant"): 301,
    ("lanes.py", "_lanes"): 259,
}


def _functions():
    for path in sorted(CORE.glob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                n = len(node.args.posonlyargs) + len(node.args.args) + len(node.args.kwonlyargs)
                yield (path.name, node.name), n, node.end_lineno - node.lineno + 1


def test_the_scan_sees_the_kernel():
    names = {key for key, _n, _l in _functions()}
    assert ("physics.py", "_rhs") in names and ("reference.py", "run_one") in names
    assert len(names) > 60


@pytest.mark.parametrize(("limit", "known", "index"), [(MAX_PARAMS, WIDE, 1), (MAX_LINES, LONG, 2)])
def test_no_function_grows_past_the_limits(limit, known, index):
    sizes = {row[0]: row[index] for row in _functions()}
    over = {key: size for key, size in sizes.items() if size > limit}
    new = {key: size for key, size in over.items() if key not in known}
    assert not new, f"over {limit}: {new}; group what travels together (a record) or split"
    grown = {key: (sizes.get(key), size) for key, size in known.items() if sizes.get(key, 0) > size}
    assert not grown, f"listed functions grew (now, listed): {grown}"
    done = [key for key in known if sizes.get(key, 0) <= limit]
    assert not done, f"within the limit now: remove {done} from the list"


def test_no_core_file_is_over_800_lines():
    long = {
        p.name: n
        for p in CORE.glob("*.py")
        if (n := len(p.read_text().splitlines())) > MAX_FILE_LINES
    }
    assert not long, long
