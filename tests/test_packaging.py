"""The tests run against the installed package of this checkout, with its data and one version."""

from __future__ import annotations

import importlib.metadata
import importlib.resources
from pathlib import Path

import stochsep

CHECKOUT = Path(__file__).resolve().parents[1]


def test_imported_package_is_this_checkouts():
    assert Path(stochsep.__file__).resolve().parent == CHECKOUT / "stochsep"


def test_package_data_is_installed():
    root = importlib.resources.files("stochsep")
    assert (root / "py.typed").is_file()
    assert (root / "data" / "config.schema.yaml").is_file()


def test_version_comes_from_the_distribution_metadata():
    assert stochsep.__version__ == importlib.metadata.version("stochsep")
    assert stochsep.__version__ != "0+unknown"
