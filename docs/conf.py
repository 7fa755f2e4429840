"""Sphinx configuration of the stochsep documentation site (``make docs``).

The build is strict (``-W --keep-going -n``): a warning, a broken cross-reference or a missing
document fails it. Two pages are generated at every build, so they cannot go stale:
``reference/config.md`` from the config schema (``stochsep.schema_doc``), and the figure
part of ``results/index.md`` from ``results/<study>/`` when a run exists (``_ext/results_page.py``).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

import stochsep  # noqa: E402

project = "stochsep"
author = "the stochsep engineers"
copyright = "the stochsep engineers, MIT licence"
release = stochsep.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # the package's module name has hyphens
    "config_reference",
    "results_page",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
templates_path = ["_templates"]
autosummary_generate = True

# MyST: the theory manual's maths ($...$, $$...$$, amsmath environments), heading anchors for
# [text](page.md#anchor) links, and every MyST reference warning an error (the build uses -W).
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# API reference: numpy-style docstrings (their sections carry the types), hints in signatures.
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True
napoleon_preprocess_types = False
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": False}

# Nitpicky mode (-n) checks every cross-reference. Other projects' objects cannot be resolved
# (no intersphinx: the build runs offline), so references into them are not checked.
_EXTERNAL = r"(numpy|np|xarray|xr|pandas|pd|chaospy|scipy|matplotlib|numba|SALib|jsonschema)"
nitpick_ignore_regex = [(r"py:.*", _EXTERNAL + r"(\..*)?")]

# The docstrings' References sections list their sources as numpy style asks, without
# citing each one in the text.
suppress_warnings = ["ref.citation"]

html_theme = "furo"
html_title = f"stochsep {release}"
html_static_path = ["_static"]
html_show_sourcelink = False


def _docstring_ref_as_text(app: Any, env: Any, node: Any, contnode: Any) -> Any:
    """An unresolved Python reference inside the generated API pages is shown as text.

    The docstrings' type fields are free text in numpy style ("float64 array, shape (n,)",
    "loaded configuration"), which Sphinx would try to resolve word by word, and they refer to
    private helpers of the compiled core that the reference does not list. Inside a docstring
    or the API pages (``reference/api*``) such a reference renders as plain text; everywhere
    else (the pages written for this site) nitpicky mode still fails the build on it.
    """
    if node.get("refdomain") != "py":
        return None
    in_docstring = "docstring of" in str(node.source or "")
    refdoc = str(node.get("refdoc", ""))
    if in_docstring or refdoc == "reference/api" or refdoc.startswith("reference/api/"):
        return contnode
    return None


def setup(app: Any) -> None:
    """Connect the API pages' reference fallback."""
    app.connect("missing-reference", _docstring_ref_as_text)
