"""The sensitivity stage under its first name: the model and the steps, re-exported.

:mod:`stochsep.sensitivity_model` holds the model (designs, envelope metrics, seeds) and
:mod:`stochsep.sensitivity_steps` the pipeline steps; the report builder is
:func:`stochsep.reports.sensitivity_summary`. Existing imports from this module keep working.
"""

from __future__ import annotations

from stochsep.reports import sensitivity_summary
from stochsep.sensitivity_model import (
    OUTPUT_ATTRS,
    design_seed,
    envelope_metrics,
    expand_designs,
    fraction_below_zero,
)
from stochsep.sensitivity_steps import (
    step_pce,
    step_sens_evaluate,
    step_sens_figure,
    step_sens_gather,
    step_sens_sample,
    step_sens_summary,
    step_sobol,
)

__all__ = [
    "OUTPUT_ATTRS",
    "design_seed",
    "envelope_metrics",
    "expand_designs",
    "fraction_below_zero",
    "sensitivity_summary",
    "step_pce",
    "step_sens_evaluate",
    "step_sens_figure",
    "step_sens_gather",
    "step_sens_sample",
    "step_sens_summary",
    "step_sobol",
]
