"""Sphinx extension: the results page's figures, from ``results/<study>/`` when a run exists.

At every build, :func:`write_page` writes ``results/latest.rst`` (never committed): the
default study's figures, copied from ``results/<study>/figures/`` and
``results/<study>/calibration/`` into the source tree, each with the caption that the
Snakemake report uses (``workflow/report/*.rst``). Where no run exists, the page says plainly
that ``make run`` has not been run in this checkout; the build passes either way.

``STOCHSEP_DOCS_RESULTS`` points the build at another run folder (a ``results/<study>``
directory), e.g. a run kept elsewhere; by default it is ``results/<study>`` of the
repository, with ``<study>`` from ``config/config.yaml``.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

REPO = Path(__file__).resolve().parents[2]
PAGE = Path("results") / "latest.rst"
FIGURE_DIR = Path("results") / "_figures"


@dataclass(frozen=True)
class Figure:
    """A figure of a run: its file under ``results/<study>/`` and its report caption."""

    path: str
    caption: str


# The run's figures in reading order, each with the Snakemake report's caption file.
FIGURES = (
    Figure("figures/figure3_impact_field.png", "figure3.rst"),
    Figure("figures/figure5_cfd_paper.png", "figure5.rst"),
    Figure("figures/example_trajectories.png", "examples.rst"),
    Figure("calibration/calibration.png", "calibration.rst"),
    Figure("figures/release_limit.png", "release_limit.rst"),
    Figure("figures/temperature.png", "temperature.rst"),
    Figure("figures/free_pitch.png", "free_pitch.rst"),
    Figure("figures/aircraft_models.png", "aircraft_models.rst"),
    Figure("figures/sobol_indices.png", "sobol_figure.rst"),
    Figure("figures/indicator_measures.png", "indicator.rst"),
)


def default_study(config: Path = REPO / "config" / "config.yaml") -> str:
    """The study name of the default config (its outputs live under ``results/<study>/``)."""
    with open(config, encoding="utf-8") as fh:
        return str((yaml.safe_load(fh) or {}).get("study", "default"))


def run_dir() -> Path:
    """The run folder the page shows: ``$STOCHSEP_DOCS_RESULTS`` or ``results/<study>``."""
    env = os.environ.get("STOCHSEP_DOCS_RESULTS")
    return Path(env) if env else REPO / "results" / default_study()


def _indent(text: str, by: str = "   ") -> str:
    return "\n".join(by + line if line.strip() else "" for line in text.strip().splitlines())


def page_text(run: Path, found: list[Figure], captions: dict[str, str]) -> str:
    """The page's reStructuredText for the figures ``found`` in ``run`` (none: the notice).

    Parameters
    ----------
    run : Path
        The run folder (``results/<study>``).
    found : list of Figure
        The figures that exist in it, in reading order.
    captions : dict
        Caption text (reStructuredText) by caption file name.

    Returns
    -------
    str
        A page titled "Figures of the latest run": each figure with its caption, or, when
        ``found`` is empty, a statement that ``make run`` has not been run in this checkout.
    """
    title = "Figures of the latest run"
    lines = [title, "=" * len(title), ""]
    if not found:
        lines += [
            "No figures: ``make run`` has not been run in the checkout this site was built",
            f"from (there is no ``results/{run.name}/figures/``). Run it, then ``make docs``,",
            "and this page shows the default study's figures with their captions. The",
            "numbers of the last recorded run are in :doc:`default-study`.",
            "",
        ]
        return "\n".join(lines)
    lines += [
        f"The figures of ``results/{run.name}/`` as this site was built, with the captions",
        "of the Snakemake report (``results/<study>/report.html``). The numbers of the last",
        "recorded run, with their discussion, are in :doc:`default-study`.",
        "",
    ]
    for fig in found:
        name = Path(fig.path).name
        lines += [
            f".. figure:: _figures/{name}",
            "   :width: 100%",
            f"   :alt: {name}",
            "",
            _indent(captions.get(fig.caption, f"``{fig.path}``")),
            "",
        ]
    return "\n".join(lines)


def write_page(srcdir: str | Path, run: Path | None = None) -> list[Figure]:
    """Copy the run's figures into the source tree and write the page; returns those found."""
    run = run_dir() if run is None else run
    srcdir = Path(srcdir)
    found = [f for f in FIGURES if (run / f.path).is_file()]
    target = srcdir / FIGURE_DIR
    if target.exists():
        shutil.rmtree(target)
    captions: dict[str, str] = {}
    if found:
        target.mkdir(parents=True)
        for fig in found:
            shutil.copyfile(run / fig.path, target / Path(fig.path).name)
            caption = REPO / "workflow" / "report" / fig.caption
            if caption.is_file():
                captions[fig.caption] = caption.read_text(encoding="utf-8")
    text = page_text(run, found, captions)
    page = srcdir / PAGE
    if not page.exists() or page.read_text(encoding="utf-8") != text:
        page.parent.mkdir(parents=True, exist_ok=True)
        page.write_text(text, encoding="utf-8")
    return found


def _on_builder_inited(app: Any) -> None:
    write_page(app.srcdir)


def setup(app: Any) -> dict[str, Any]:
    """Register the page generator."""
    app.connect("builder-inited", _on_builder_inited)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
