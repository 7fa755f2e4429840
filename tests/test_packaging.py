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


def test_sensitivity_model_steps_and_report_are_separate_with_imports_at_the_top():
    import ast
    import inspect

    import stochsep.sensitivity_model as model
    import stochsep.sensitivity_steps as steps
    import stochsep.sensitivity_study as study
    from stochsep.reports import sensitivity_summary

    for mod in (model, steps):
        tree = ast.parse(inspect.getsource(mod))
        hidden = [
            (f.name, n.lineno)
            for f in ast.walk(tree)
            if isinstance(f, ast.FunctionDef)
            for n in ast.walk(f)
            if isinstance(n, (ast.Import, ast.ImportFrom))
        ]
        assert not hidden, f"{mod.__name__}: imports inside functions {hidden}"
        assert set(mod.__all__) <= set(dir(mod))
    assert all(name.startswith("step_") for name in steps.__all__)
    assert not any(name.startswith("step_") for name in model.__all__)
    # the first module name keeps working for users' scripts
    assert study.step_sobol is steps.step_sobol and study.expand_designs is model.expand_designs
    assert study.sensitivity_summary is sensitivity_summary
