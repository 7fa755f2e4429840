"""The configuration reference, rendered from the config schema (the documentation site's page).

The JSON Schema in ``stochsep/data/config.schema.yaml`` is the contract that
:func:`stochsep.load_config` enforces; this module walks it and renders every key as a row of a
Markdown table (type, default, bounds or allowed values, description with units), one table per
top-level section. The documentation build calls :func:`config_reference_markdown` each time,
so the reference cannot drift from the schema; ``tests/test_schema_doc.py`` checks that every
key of the schema is in it.

Key paths are dotted. A map with names of the user's choosing (``stores``, ``variants``,
``sensitivity.designs``) shows its entries as ``<name>``, and the items of an array of
objects (``figures.examples``) as ``[]``: ``stores.<name>.mass``, ``figures.examples[].store``.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

__all__ = ["KeyDoc", "config_reference_markdown", "load_schema", "schema_keys"]

SCHEMA_PATH = Path(__file__).with_name("data") / "config.schema.yaml"

_BOUNDS = (
    ("minimum", "≥"),
    ("exclusiveMinimum", ">"),
    ("maximum", "≤"),
    ("exclusiveMaximum", "<"),
)


@dataclass(frozen=True)
class KeyDoc:
    """One key of the configuration, as the reference prints it.

    Attributes
    ----------
    path : str
        Dotted key path, e.g. ``"aircraft.tail.height"`` or ``"stores.<name>.mass"``.
    type : str
        JSON types joined by ``|`` (``"number | null"``), ``"enum"`` for a choice, or
        ``"array of number"``.
    default : str
        The default as YAML flow text, ``"—"`` when there is none (required or optional).
    constraints : str
        Bounds, allowed values, lengths and patterns, e.g. ``"> 0, ≤ 2000"``.
    description : str
        The schema's description (units in parentheses), ``""`` when it has none.
    required : bool
        Whether the key must be given where its parent is given.
    leaf : bool
        False for an object that the reference expands into keys of its own.
    """

    path: str
    type: str
    default: str
    constraints: str
    description: str
    required: bool
    leaf: bool


def load_schema(path: str | Path = SCHEMA_PATH) -> dict[str, Any]:
    """The config schema as a dict (the packaged one by default)."""
    with open(path, encoding="utf-8") as fh:
        schema = yaml.safe_load(fh)
    if not isinstance(schema, dict):
        raise ValueError(f"{path}: not a JSON Schema object")
    return schema


def _resolve(node: Mapping[str, Any], root: Mapping[str, Any]) -> Mapping[str, Any]:
    """Follow a local ``$ref`` (``#/$defs/name``), merging the referring node's own keys."""
    seen = 0
    while "$ref" in node and seen < 32:
        ref = node["$ref"]
        if not isinstance(ref, str) or not ref.startswith("#/"):
            raise ValueError(f"only local $refs are supported, got {ref!r}")
        target: Any = root
        for part in ref[2:].split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
        seen += 1
    return node


def _flow(value: Any) -> str:
    """A value as one line of YAML flow text (what a user would write in the config)."""
    return json.dumps(value, ensure_ascii=False).replace('"', "")


def _type_of(node: Mapping[str, Any]) -> str:
    if "enum" in node:
        return "enum"
    if "const" in node:
        return "const"
    t = node.get("type")
    types = [t] if isinstance(t, str) else list(t or [])
    if not types:
        for key in ("anyOf", "oneOf"):
            if key in node:
                return " | ".join(_type_of(sub) for sub in node[key])
        return "any"
    out = []
    for name in types:
        if name == "array" and isinstance(node.get("items"), Mapping):
            out.append(f"array of {_type_of(node['items'])}")
        else:
            out.append(str(name))
    return " | ".join(out)


def _constraints(node: Mapping[str, Any]) -> str:
    parts: list[str] = []
    if "enum" in node:
        parts.append("one of " + ", ".join(_flow(v) for v in node["enum"]))
    if "const" in node:
        parts.append(f"= {_flow(node['const'])}")
    parts += [f"{sign} {_flow(node[key])}" for key, sign in _BOUNDS if key in node]
    items = node.get("items")
    if isinstance(items, Mapping) and not _is_object(items):
        inner = _constraints(items)
        if inner:
            parts.append(f"each item {inner}")
    lo, hi = node.get("minItems"), node.get("maxItems")
    if lo is not None and lo == hi:
        parts.append(f"exactly {lo} items")
    else:
        if lo is not None:
            parts.append(f"at least {lo} item{'s' if lo != 1 else ''}")
        if hi is not None:
            parts.append(f"at most {hi} items")
    if node.get("uniqueItems"):
        parts.append("items unique")
    for key, word in (("minLength", "at least"), ("maxLength", "at most")):
        if key in node:
            parts.append(f"{word} {node[key]} characters")
    if "pattern" in node:
        parts.append(f"matches `{node['pattern']}`")
    if "minProperties" in node:
        parts.append(f"at least {node['minProperties']} entries")
    return ", ".join(parts)


def _is_object(node: Mapping[str, Any]) -> bool:
    t = node.get("type")
    types = [t] if isinstance(t, str) else list(t or [])
    return "object" in types or "properties" in node


def _children(
    node: Mapping[str, Any], path: str, root: Mapping[str, Any]
) -> Iterator[tuple[str, Mapping[str, Any], bool]]:
    """The (path, schema, required) of the keys below an object or an array of objects."""
    required = set(node.get("required", ()))
    for name, sub in (node.get("properties") or {}).items():
        yield (f"{path}.{name}" if path else name), _resolve(sub, root), name in required
    extra = node.get("additionalProperties")
    if isinstance(extra, Mapping):
        yield f"{path}.<name>", _resolve(extra, root), False
    items = node.get("items")
    if isinstance(items, Mapping):
        items = _resolve(items, root)
        if _is_object(items) and (items.get("properties") or items.get("additionalProperties")):
            yield from _children(items, f"{path}[]", root)


def _expands(node: Mapping[str, Any]) -> bool:
    """Whether the reference lists keys below this node."""
    if _is_object(node):
        return bool(node.get("properties")) or isinstance(node.get("additionalProperties"), Mapping)
    items = node.get("items")
    return isinstance(items, Mapping) and _is_object(items) and bool(items.get("properties"))


def schema_keys(schema: Mapping[str, Any] | None = None) -> list[KeyDoc]:
    """Every key of the config schema, depth first in the schema's order.

    Parameters
    ----------
    schema : mapping, optional
        A JSON Schema of the config (default: the packaged one, :data:`SCHEMA_PATH`).

    Returns
    -------
    list of KeyDoc
        One entry per key at every depth: the leaves (``leaf=True``) and the objects that hold
        them (``leaf=False``), so ``aircraft``, ``aircraft.tail`` and ``aircraft.tail.height``
        are three entries.
    """
    root = load_schema() if schema is None else schema
    out: list[KeyDoc] = []

    def walk(node: Mapping[str, Any], path: str) -> None:
        for sub_path, sub, required in _children(node, path, root):
            expands = _expands(sub)
            out.append(
                KeyDoc(
                    path=sub_path,
                    type=_type_of(sub),
                    default=_flow(sub["default"]) if "default" in sub else "—",
                    constraints=_constraints(sub),
                    description=" ".join(str(sub.get("description", "")).split()),
                    required=required,
                    leaf=not expands,
                )
            )
            if expands:
                walk(sub, sub_path)

    walk(_resolve(root, root), "")
    return out


def _cell(text: str) -> str:
    """Text safe inside a Markdown table cell."""
    return text.replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    if text in ("", "—"):
        return text
    return "`" + text.replace("`", "'") + "`"


def config_reference_markdown(schema: Mapping[str, Any] | None = None, *, level: int = 2) -> str:
    """The configuration reference as Markdown (MyST or GitHub): a table per top-level section.

    Parameters
    ----------
    schema : mapping, optional
        A JSON Schema of the config (default: the packaged one).
    level : int
        Heading level of the sections (``2``: ``## aircraft``).

    Returns
    -------
    str
        Markdown with one heading per top-level key (the scalar top-level keys share one
        "top level" section) and one table row per key below it, objects included, each with
        its type, default, constraints and description.
    """
    root = load_schema() if schema is None else schema
    keys = schema_keys(root)
    hashes = "#" * level
    sections: dict[str, list[KeyDoc]] = {}
    for key in keys:
        top = key.path.split(".", 1)[0].split("[", 1)[0]
        section = top if (not key.leaf or "." in key.path or "[" in key.path) else ""
        if section == "" and any(k.path.startswith(top + ".") for k in keys):
            section = top
        sections.setdefault(section, []).append(key)
    lines: list[str] = []
    for section, rows in sections.items():
        title = section or "top level"
        lines += [f"{hashes} {title}", ""]
        head = next((r for r in rows if r.path == section), None)
        if head is not None and head.description:
            lines += [head.description, ""]
        lines += [
            "| key | type | default | constraints | description |",
            "|---|---|---|---|---|",
        ]
        for r in rows:
            flags = " (required)" if r.required else ""
            lines.append(
                "| "
                + " | ".join(
                    (
                        _cell(_code(r.path)),
                        _cell(r.type),
                        _cell(_code(r.default)),
                        _cell(r.constraints),
                        _cell(r.description + flags),
                    )
                )
                + " |"
            )
        lines.append("")
    return "\n".join(lines)
