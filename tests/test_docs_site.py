"""The documentation site's generated pages: the results page with and without a run."""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "docs" / "_ext"))

import results_page  # noqa: E402


def test_without_a_run_the_page_says_make_run_has_not_been_run(tmp_path):
    run = tmp_path / "results" / "paper"
    found = results_page.write_page(tmp_path / "src", run)
    text = (tmp_path / "src" / results_page.PAGE).read_text()
    assert found == []
    assert "``make run`` has not been run" in text and "figure::" not in text
    assert not (tmp_path / "src" / results_page.FIGURE_DIR).exists()


def test_with_a_run_the_page_shows_its_figures_with_the_report_captions(tmp_path):
    run = tmp_path / "results" / "paper"
    (run / "figures").mkdir(parents=True)
    (run / "figures" / "figure3_impact_field.png").write_bytes(b"\x89PNG fake")
    found = results_page.write_page(tmp_path / "src", run)
    text = (tmp_path / "src" / results_page.PAGE).read_text()
    assert [f.path for f in found] == ["figures/figure3_impact_field.png"]
    assert ".. figure:: _figures/figure3_impact_field.png" in text
    assert "has not been run" not in text
    caption = (REPO / "workflow" / "report" / "figure3.rst").read_text().split()[0]
    assert caption in text
    assert (tmp_path / "src" / results_page.FIGURE_DIR / "figure3_impact_field.png").is_file()


def test_every_figure_has_a_report_caption():
    for fig in results_page.FIGURES:
        assert (REPO / "workflow" / "report" / fig.caption).is_file(), fig


def test_the_default_study_is_read_from_the_default_config():
    assert results_page.default_study() == "paper"
