"""The configuration reference generated from the schema: every key is in it, none drifts."""

from __future__ import annotations

import re
from typing import Any

import pytest

from stochsep.schema_doc import config_reference_markdown, load_schema, schema_keys


def _paths(node: Any, prefix: str = "") -> set[str]:
    """Every key path of a schema, walked independently of stochsep.schema_doc."""
    out: set[str] = set()
    if not isinstance(node, dict):
        return out
    if "$ref" in node:  # local references only (#/$defs/...)
        target: Any = SCHEMA
        for part in node["$ref"][2:].split("/"):
            target = target[part]
        node = {**target, **node}
        node.pop("$ref")
    for name, sub in (node.get("properties") or {}).items():
        path = f"{prefix}.{name}" if prefix else name
        out.add(path)
        out |= _paths(sub, path)
    if isinstance(node.get("additionalProperties"), dict):
        path = f"{prefix}.<name>"
        out.add(path)
        out |= _paths(node["additionalProperties"], path)
    items = node.get("items")
    if isinstance(items, dict) and items.get("properties"):
        out |= _paths(items, f"{prefix}[]")
    return out


SCHEMA = load_schema()
REFERENCE = config_reference_markdown(SCHEMA)
ROWS = {m.group(1): m.group(0) for m in re.finditer(r"^\| `([^`]+)` \|.*$", REFERENCE, flags=re.M)}


def test_every_schema_key_is_in_the_generated_reference():
    expected = _paths(SCHEMA)
    assert len(expected) > 150  # the walk found the schema's keys, not a handful
    missing = sorted(expected - set(ROWS))
    assert not missing, f"schema keys missing from the configuration reference: {missing}"
    assert {k.path for k in schema_keys(SCHEMA)} == expected


def test_reference_has_no_key_the_schema_lacks():
    assert set(ROWS) <= _paths(SCHEMA)


@pytest.mark.parametrize(
    ("key", "parts"),
    [
        ("aircraft.mass", ["number", "`45000.0`", "> 0", "≤ 1000000", "aircraft mass (kg)"]),
        ("aero.model", ["enum", "`hoerner`", "one of hoerner, tabulated, cfd-paper"]),
        ("aircraft.tail.height", ["number \\| null", "`null`", "≥ -100"]),
        ("stores.<name>.mass", ["(required)", "store mass (kg)"]),
        ("figures.examples[].turbulence", ["`none`", "one of none, weak, moderate, strong"]),
        ("envelope.airspeed", ["array of number", "exactly 2 items", "each item > 0"]),
        (
            "study",
            ["string", "at most 64 characters", r"matches `^[A-Za-z0-9_][A-Za-z0-9_.-]*$(?!\n)`"],
        ),
    ],
)
def test_a_row_shows_type_default_bounds_and_description(key, parts):
    row = ROWS[key]
    for part in parts:
        assert part in row, (key, part, row)


def test_every_top_level_section_has_a_heading():
    for key in (SCHEMA["properties"]).keys():
        sub = SCHEMA["properties"][key]
        if isinstance(sub, dict) and (sub.get("properties") or sub.get("additionalProperties")):
            assert f"\n## {key}\n" in "\n" + REFERENCE, key


def test_a_new_key_appears_without_touching_the_generator():
    schema = {
        "type": "object",
        "properties": {
            "a": {
                "type": "object",
                "properties": {"b": {"type": "integer", "minimum": 1, "default": 3}},
            }
        },
    }
    text = config_reference_markdown(schema)
    assert "| `a.b` | integer | `3` | ≥ 1 |" in text


def test_pipes_in_descriptions_do_not_break_the_table():
    text = config_reference_markdown(
        {"properties": {"k": {"type": "number", "description": "|x| < 1"}}}
    )
    row = next(line for line in text.splitlines() if line.startswith("| `k`"))
    assert row.count(" | ") == 4 and "\\|x\\|" in row
