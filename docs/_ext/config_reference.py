"""Sphinx extension: write ``reference/config.md`` from the config schema at every build.

The page is generated into the source tree before Sphinx reads it (``builder-inited``), from
:func:`stochsep.schema_doc.config_reference_markdown`; it is never committed (.gitignore), so
the reference follows the schema with no step to forget.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from stochsep.schema_doc import SCHEMA_PATH, config_reference_markdown, load_schema

PAGE = Path("reference") / "config.md"

HEADER = """\
# Configuration reference

Every key that a study's config may set, generated from the JSON Schema
`stochsep/data/config.schema.yaml` (the contract that `stochsep.load_config` and the pipeline
enforce) when this site is built. A key left out takes its default; a value outside its
constraints stops the run with a `ConfigError` that names the key. Units are SI except
angles (degree); a description gives the unit in parentheses, `(1)` for a dimensionless
number. What each key means for the model, with examples, is in
[config/README.md](config-guide.md); the equations are in the [theory manual](../theory/index).

Keys are dotted paths; `<name>` stands for a name of your choosing (a store, a variant, a
sensitivity design) and `[]` for each item of a list.

"""


def write_page(srcdir: str | Path) -> Path:
    """Write the generated page under ``srcdir``; rewritten only when its text changes."""
    path = Path(srcdir) / PAGE
    text = HEADER + config_reference_markdown(load_schema(SCHEMA_PATH))
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return path


def _on_builder_inited(app: Any) -> None:
    write_page(app.srcdir)


def setup(app: Any) -> dict[str, Any]:
    """Register the page generator."""
    app.connect("builder-inited", _on_builder_inited)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
