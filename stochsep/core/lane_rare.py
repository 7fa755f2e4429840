"""The lanes' rare, scalar work between steps: loading a trajectory and the refinement.

:func:`_lane_take` loads trajectory i into a lane for any lane variant (its kind a record of
the variant's constants), :func:`_lane_refine` minimises the distance to the tail inside the
step just taken (theory §6.2) when the step's ends say it has an interior minimum.
"""

from __future__ import annotations

from numba import njit

from stochsep.core.clearance import _hermite1, _refine
from stochsep.core.lane_rk import _lane_free_rates
from stochsep.core.lane_steps import (
    _BDZ,
    _BEST,
    _BPX,
    _BPZ,
    _BTH,
    _OH,
    _OPX,
    _OPZ,
    _OQ,
    _OQX,
    _OQZ,
    _OT,
    _OTH,
    _PX,
    _PZ,
    _Q,
    _TBEST,
    _TH,
    _V,
    _VD0,
    _VX,
    _VZ,
    LANES,
    _lane_cols_load,
    _lane_gusts_load,
    _lane_load,
    _lane_tail,
)
from stochsep.core.lane_turb import _lane_dz_at, _lane_plunge_load
from stochsep.core.layout import I_LEVEL


@njit(cache=True, inline="always", error_model="numpy")
def _lane_take(F, L, l, i, src, blk, lgs, kind, rates):
    """Load trajectory i into lane l, with what the variant's kind needs.

    Returns False when the turbulent path must give up (the wing of a plunging row beyond its
    column's points).

    ``src`` = (P, I, G, lo, gust_table): the batch and the block's first row; ``blk`` = (U,
    Fv, cg, colof, ncol, cp): the column block (:func:`stochsep.core.lane_steps._chunk_block`)
    and the plunge's; ``lgs`` = (rngs, gst, gbuf, nbuf): the general path's lane gusts;
    ``kind`` = (free, dp, general, turb, plunge): the variant's constants; ``rates`` = (env,
    tab, gs): the adaptive free step's first rates' environment, tables and calm gust source.
    """
    P, I, G, lo, gust_table = src
    U, Fv, cg, colof, ncol, cp = blk
    free, dp, general, turb, plunge = kind
    _lane_load(F, L, l, i, P, I, G, free)
    if free and dp:
        _lane_free_rates(F, l, rates[0], rates[1], rates[2])
    if general:
        _lane_gusts_load(F, L, l, i, lo, I, gust_table, (U, Fv, cg, colof), lgs)
    if turb:
        _lane_cols_load(F, L, l, i, lo, I, gust_table, ncol, colof)
        if plunge and I[I_LEVEL, i] >= 0:
            return _lane_plunge_load(F, L, l, i, P, cg, cp, ncol)
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _lane_refine(F, L, l, kind, cg, cp):
    """The closest approach inside lane l's step just taken (:func:`stochsep.core.clearance._refine`).

    The relative path's cubic between the step's ends; a nearer point than the best so far
    becomes the best, with its time, the plunge there (``kind`` = (free, plunge): with the
    plunge, ``cg``, ``cp`` the turbulent path's blocks) and, with a free attitude, theta on its
    cubic in the step, as run_one.
    """
    free, plunge = kind
    V = F[_V * LANES + l]
    path = (
        F[_OH * LANES + l], F[_OPX * LANES + l], F[_OPZ * LANES + l], F[_OQX * LANES + l],
        F[_OQZ * LANES + l], F[_PX * LANES + l], F[_PZ * LANES + l], F[_VX * LANES + l] - V,
        F[_VZ * LANES + l] - F[_VD0 * LANES + l],
    )  # fmt: skip
    dm, sm, x, z = _refine(path, _lane_tail(F, l))
    if dm < F[_BEST * LANES + l]:
        F[_BEST * LANES + l] = dm
        F[_TBEST * LANES + l] = F[_OT * LANES + l] + sm * F[_OH * LANES + l]
        F[_BPX * LANES + l] = x
        F[_BPZ * LANES + l] = z
        if plunge:
            F[_BDZ * LANES + l] = _lane_dz_at(F, L, l, F[_TBEST * LANES + l], cg, cp)
        if free:
            F[_BTH * LANES + l] = _hermite1(
                sm, F[_OH * LANES + l], F[_OTH * LANES + l], F[_OQ * LANES + l],
                F[_TH * LANES + l], F[_Q * LANES + l],
            )  # fmt: skip
