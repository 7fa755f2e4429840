"""The trajectory kernel's names in one place: a re-export of its modules (see :mod:`stochsep.core`).

The kernel is split by concern into :mod:`~stochsep.core.physics`,
:mod:`~stochsep.core.integrators`, :mod:`~stochsep.core.air`, :mod:`~stochsep.core.clearance`,
:mod:`~stochsep.core.reference`, :mod:`~stochsep.core.lane_steps`, :mod:`~stochsep.core.lanes`
and :mod:`~stochsep.core.drivers`; the arrays that cross the boundary are named in
:mod:`~stochsep.core.layout`. This module defines nothing: it keeps ``stochsep.core.kernel.X``
working for the tests and benchmarks that use it.
"""

from __future__ import annotations

from stochsep.core.air import _gust_fill, _start_gusts_key
from stochsep.core.clearance import _hermite, _refine, _refine_sequential, _seg_d2
from stochsep.core.drivers import (
    _CHUNK,
    _blocks,
    calm_batch,
    draw_innovations,
    fill_params,
    run_batch,
    run_batch_calm,
    run_serial,
    run_steered,
)
from stochsep.core.integrators import _TURN_MAX, _turn
from stochsep.core.lane_steps import (
    _SLACK,
    _STEP_AHEAD,
    _WIN,
    LANES,
    _gust_cap,
    _gust_plan,
    _points_hint,
)
from stochsep.core.lanes import (
    _lanes_free,
    _lanes_free_rk4,
    _lanes_general,
    _lanes_plain,
    _lanes_turb,
)
from stochsep.core.layout import (
    FLAG_CM_TABLE,
    FLAG_IMPACT,
    FLAG_SHORT,
    FLAG_TABLE,
    G_PITCH_TOL,
    MODE_HOERNER,
    NI,
    NOUT,
    NP,
    NP_FREE,
    O_STEPS,
    O_THETA,
    P_THETA,
)
from stochsep.core.physics import _free_rhs
from stochsep.core.reference import run_one, workspace
from stochsep.core.rng import COLS

__all__ = [
    "COLS",
    "FLAG_CM_TABLE",
    "FLAG_IMPACT",
    "FLAG_SHORT",
    "FLAG_TABLE",
    "G_PITCH_TOL",
    "LANES",
    "MODE_HOERNER",
    "NI",
    "NOUT",
    "NP",
    "NP_FREE",
    "O_STEPS",
    "O_THETA",
    "P_THETA",
    "_CHUNK",
    "_SLACK",
    "_STEP_AHEAD",
    "_TURN_MAX",
    "_WIN",
    "_blocks",
    "_free_rhs",
    "_gust_cap",
    "_gust_fill",
    "_gust_plan",
    "_hermite",
    "_lanes_free",
    "_lanes_free_rk4",
    "_lanes_general",
    "_lanes_plain",
    "_lanes_turb",
    "_points_hint",
    "_refine",
    "_refine_sequential",
    "_seg_d2",
    "_start_gusts_key",
    "_turn",
    "calm_batch",
    "draw_innovations",
    "fill_params",
    "run_batch",
    "run_batch_calm",
    "run_one",
    "run_serial",
    "run_steered",
    "workspace",
]
