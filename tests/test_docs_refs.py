"""References to the theory manual (docs/theory/) point at sections that exist.

The code, configs, schema, report captions and READMEs cite the manual as ``theory §N`` or
``theory §N.M``. Every such number must be a heading of ``docs/theory/*.md``, written exactly
as the heading writes it (``§4.2`` needs a ``## 4.2 `` heading, ``§4`` a ``# 4. `` one), and
no citation of the retired design specification may remain. Fast: text files only, no numba.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
THEORY = ROOT / "docs" / "theory"

#: Tracked text files that may cite the manual.
SUFFIXES = (".py", ".yaml", ".yml", ".smk", ".rst", ".md", ".csv", ".toml", ".cfg")
NAMES = ("Snakefile", "Makefile")

#: ``theory §4.2``, ``Theory §6``, ``theory §7.1, §10.2`` (a list continues the citation);
#: the raw text of each number is kept, to check that it is written exactly as its heading.
REF = re.compile(r"theory\s*§\s*[0-9][0-9.]*(?:\s*(?:,|and|or)\s*§\s*[0-9][0-9.]*)*", re.IGNORECASE)
NUMBER = re.compile(r"§(\s*)([0-9][0-9.]*)")

#: The retired design specification, cited as "<NAME> §8a", "<NAME>.md", "<NAME>'s", "<NAME>
#: section 4" (the name is spelled in two pieces so that this file does not cite it).
_SPEC = "MOD" + "EL"
SPEC_REF = re.compile(r"\b" + _SPEC + r"\b")

#: Paths allowed to keep citing the retired specification: empty, and to stay empty.
ALLOWED: tuple[str, ...] = ()

#: ``# 4. Title`` (a chapter) and ``## 4.2 Title``, ``### 4.2.1 Title`` (sections).
HEADING = re.compile(r"^(#{1,6}) (\d+(?:\.\d+)*)(\.?) \S")


def _tracked_files() -> list[Path]:
    """The repository's tracked text files (every file under the root without git)."""
    try:
        out = subprocess.run(
            ["git", "ls-files", "-z"],
            cwd=ROOT,
            capture_output=True,
            check=True,
            timeout=30,
        ).stdout.decode()
        paths = [ROOT / p for p in out.split("\0") if p]
    except (OSError, subprocess.SubprocessError):
        skip = {".git", ".venv", "results", "__pycache__", ".snakemake"}
        paths = [p for p in ROOT.rglob("*") if not (skip & set(p.relative_to(ROOT).parts))]
    return sorted(p for p in paths if p.is_file() and (p.suffix in SUFFIXES or p.name in NAMES))


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def _lines(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8", errors="replace").splitlines()


def headings() -> dict[str, tuple[int, str, int]]:
    """Section number -> (heading level, file, line) of every numbered heading of the manual."""
    found: dict[str, tuple[int, str, int]] = {}
    for path in sorted(THEORY.glob("*.md")):
        fence = False
        for i, line in enumerate(_lines(path), 1):
            if line.startswith(("```", "~~~")):
                fence = not fence
            m = None if fence else HEADING.match(line)
            if m is None:
                continue
            level, number, dot = len(m[1]), m[2], m[3]
            parts = number.split(".")
            if len(parts) != level or (level == 1) != (dot == "."):
                raise AssertionError(
                    f"{_rel(path)}:{i}: heading {line!r}: a chapter is '# N. Title', a "
                    "section '## N.M Title' (one '#' per component of its number)"
                )
            if number in found:
                other = found[number]
                raise AssertionError(
                    f"{_rel(path)}:{i}: section {number} is also {other[1]}:{other[2]}"
                )
            found[number] = (level, _rel(path), i)
    return found


def references() -> list[tuple[str, int, str]]:
    """Every ``theory §…`` citation in the tracked files: (file, line, number as written)."""
    refs = []
    for path in _tracked_files():
        for i, line in enumerate(_lines(path), 1):
            for m in REF.finditer(line):
                for n in NUMBER.finditer(m.group(0)):
                    number = n.group(2).rstrip(".")
                    refs.append((_rel(path), i, "§" + n.group(1) + number, number))
    return refs


def _key(number: str) -> tuple[int, ...] | None:
    try:
        return tuple(int(p) for p in number.split("."))
    except ValueError:
        return None


def test_manual_has_its_chapters():
    found = headings()
    chapters = sorted(int(n) for n, (level, _, _) in found.items() if level == 1)
    assert chapters == list(range(1, 11)), chapters
    for number, (_level, file, line) in found.items():
        chapter = number.split(".")[0]
        assert Path(file).name.startswith(f"{int(chapter):02d}-"), (
            f"{file}:{line}: section {number} is not in its chapter's file"
        )


def test_every_reference_is_a_heading():
    """A cited number must exist as a section of the manual (numerically)."""
    found = {_key(n): n for n in headings()}
    refs = references()
    assert refs, "no 'theory §' references found: is the repository root right?"
    bad = [
        f"{f}:{i}: {raw!r} cites §{num}, which is no heading of docs/theory/*.md"
        for f, i, raw, num in refs
        if _key(num) not in found
    ]
    assert not bad, "\n".join(bad)


def test_every_reference_is_written_as_its_heading():
    """``§4.2`` needs a ``## 4.2 `` heading, ``§4`` a ``# 4. `` one; no spaces, no zeros.

    A number that is no heading at all is the previous test's failure; here a citation whose
    section exists must spell the number exactly as its heading does (``§4.02`` or ``§ 4.2``
    name ``## 4.2`` but are not written as it).
    """
    found = headings()
    by_key = {_key(n): n for n in found}
    bad = []
    for f, i, raw, num in references():
        heading = by_key.get(_key(num))
        if heading is None:
            continue
        level, file, line = found[heading]
        form = f"# {heading}. " if level == 1 else f"{'#' * level} {heading} "
        if raw != f"§{heading}" or level != len(num.split(".")):
            bad.append(
                f"{f}:{i}: {raw!r} names the heading '{form}…' ({file}:{line}); "
                f"write it as '§{heading}'"
            )
    assert not bad, "\n".join(bad)


def _spec_citations() -> list[str]:
    hits = []
    for path in _tracked_files():
        rel = _rel(path)
        if rel in ALLOWED:
            continue
        for i, line in enumerate(_lines(path), 1):
            if SPEC_REF.search(line):
                hits.append(f"{rel}:{i}: {line.strip()[:120]}")
    return hits


def test_no_citation_of_the_retired_specification():
    """Cite the manual (``theory §N.M``), not the design specification it replaces."""
    hits = _spec_citations()
    assert not hits, "cite 'theory §N.M' instead:\n" + "\n".join(hits)


def test_manual_labels_and_refs_resolve():
    """MyST labels ``(sec-…)=`` are unique and every ``{ref}`` / ``{eq}`` target exists."""
    labels: dict[str, str] = {}
    eq_labels: dict[str, str] = {}
    uses = []
    for path in sorted(THEORY.glob("*.md")):
        for i, line in enumerate(_lines(path), 1):
            where = f"{_rel(path)}:{i}"
            m = re.match(r"^\(([A-Za-z0-9_-]+)\)=\s*$", line)
            if m:
                assert m[1] not in labels, f"{where}: label {m[1]} also at {labels[m[1]]}"
                labels[m[1]] = where
            m = re.match(r"^\s*\$\$ \(([A-Za-z0-9_-]+)\)\s*$", line)
            if m:
                assert m[1] not in eq_labels, f"{where}: equation {m[1]} also at {eq_labels[m[1]]}"
                eq_labels[m[1]] = where
            for role, target in re.findall(r"\{(ref|eq)\}`(?:[^`<]*<)?([^`>]+)>?`", line):
                uses.append((where, role, target))
    for where, role, target in uses:
        known = labels if role == "ref" else eq_labels
        assert target in known, f"{where}: {{{role}}} target {target!r} is not defined"
