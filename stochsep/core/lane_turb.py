"""The turbulent lanes' parts of a step: the grid's bound, the gust window, the door's plunge.

Before each step of the turbulent lane variant (:mod:`stochsep.core.lanes`),
:func:`_turb_bounds` bounds the grid points the step can read, :func:`_lanes_window` copies
each lane's window of them, and with the aircraft's plunge (theory §4.5) :func:`_lanes_door`
gives the door's motion over the step.

The turbulent lane variant (:mod:`stochsep.core.lanes`) reads each row's gust grid points
from its column of the chunk's block (``cg``). The plunge's rate dd and its integral D at the
same grid points go into a second block ``cp`` of the same layout (dd of point k of column j
at ``2 (k COLS + j)``, D at the next index), filled as the gust points are generated
(:func:`_plunge_block`, :func:`stochsep.core.aircraft._plunge_cols`), each point by the ring buffer's one formula
(:func:`stochsep.core.aircraft._plunge_point`). Before each step :func:`_lanes_door` takes the
door's vertical velocity at the step's stage times (t + h/2 and t + h) and its plunge at t + h,
a part of a cell from the wing's grid point (:func:`stochsep.core.aircraft._plunge_point`):
exactly the reference kernel's :func:`stochsep.core.aircraft._door_at`, so the lanes' outputs
stay bit-identical to it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from stochsep.core.aircraft import (
    X_POLY,
    _aircraft_deviate,
    _lag_weights,
    _plunge_cell_of,
    _plunge_point,
    _psi_series,
    _weights_of,
    _wing_pos,
)
from stochsep.core.lane_steps import (
    _D0,
    _DXV,
    _DZ1,
    _GDX,
    _GF,
    _GK,
    _GROW,
    _H,
    _IDX,
    _KB,
    _NBF,
    _PLG,
    _PX,
    _RLAG,
    _STEP_AHEAD,
    _T,
    _V,
    _VA0,
    _VD0,
    _VD1,
    _VDM,
    _VX,
    _VZ,
    _WIN,
    _WING,
    _WU,
    _WW,
    _XW,
    LANES,
    _gust_pos_f,
)
from stochsep.core.layout import (
    I_LEVEL,
    I_SPAWN,
    N_SPAWN,
    P_LAG,
    P_PK1,
    P_PK2,
    P_PL3,
    P_V,
    P_XW0,
)
from stochsep.core.rng import COLS


@njit(cache=True, error_model="numpy")
def _plunge_block(P, I, seed_words, block, w0s, gust_table, scratch):
    """Start the plunge of every turbulent column of a chunk's block and fill its points.

    ``block`` = (cols, n, ncol, cg, cp): the row of each column, the columns, the points each
    has and the gusts' and plunge's blocks; ``w0s`` (``float64[2 COLS]``) the w filter's state
    at grid point 0 by column (s1 at ``2 j``, s2 at ``2 j + 1``). The rate at point 0 is the
    reference kernel's stationary start (:func:`stochsep.core.reference._plunge_start`):
    ``P_PK1 s1 + P_PK2 s2 + P_PL3 z_a``, z_a from the aircraft's stream; D = 0 there.
    ``scratch`` = (spawn_a, pool, rng) for that stream. The points after it as
    :func:`stochsep.core.aircraft._plunge_cols` gives them, a point at a time across the
    columns (a column without turbulence gets zeros).
    """
    cols, n, ncol, cg, cp = block
    spawn_a, pool, rng = scratch
    wt = np.zeros((5, COLS))  # each column's weights over a whole cell and dxg / V
    for j in range(n):
        cp[2 * j] = 0.0
        cp[2 * j + 1] = 0.0
        i = cols[j]
        level = I[I_LEVEL, i]
        if level < 0:
            continue  # (no plunge: zero weights, its points stay 0)
        for q in range(N_SPAWN):
            spawn_a[q] = np.uint32(I[I_SPAWN + q, i])
        za = _aircraft_deviate(seed_words, spawn_a, pool, rng)
        cp[2 * j] = P[P_PK1, i] * w0s[2 * j] + P[P_PK2, i] * w0s[2 * j + 1] + P[P_PL3, i] * za
        _dxg, r, dxv = _plunge_cell_of(gust_table[level, 0], P[P_LAG, i], P[P_V, i])
        wts = _lag_weights(1.0, r)
        for c in range(4):
            wt[c, j] = wts[c]
        wt[4, j] = dxv
    # point by point, SIMD across the columns that have it (they come first: _gust_plan)
    m = n
    for k in range(1, ncol[0] if n > 0 else 0):
        while m > 0 and ncol[m - 1] <= k:
            m -= 1
        b0 = 2 * (k - 1) * COLS
        b1 = b0 + 2 * COLS
        for j in range(m):
            wts = (wt[0, j], wt[1, j], wt[2, j], wt[3, j])
            cp[b1 + 2 * j], cp[b1 + 2 * j + 1] = _plunge_point(
                (cp[b0 + 2 * j], cp[b0 + 2 * j + 1]), cg[b0 + 2 * j + 1], cg[b1 + 2 * j + 1], wts,
                wt[4, j],
            )  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def _wing_cell(F, L, l, ts, cg, cp):
    """Lane l's wing at time ts (s): (dd, D) at its cell's start, w at the cell's ends, fraction."""
    k, f = _wing_pos(F[_XW * LANES + l] + F[_V * LANES + l] * ts, F[_IDX * LANES + l])
    q0 = 2 * (k * COLS + L[_GROW * LANES + l])
    q1 = q0 + 2 * COLS
    return (cp[q0], cp[q0 + 1]), cg[q0 + 1], cg[q1 + 1], f


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_at(F, L, l, ts, cg, cp):
    """The plunge (dd, D) (m/s, m) of lane l when its wing is where it is at time ts (s).

    As :func:`stochsep.core.aircraft._door_at`: :func:`~stochsep.core.aircraft._plunge_point`
    a fraction of the wing's cell on, its weights by :func:`~stochsep.core.aircraft._lag_weights`.
    """
    yD, w0, w1, f = _wing_cell(F, L, l, ts, cg, cp)
    wts = _lag_weights(f, F[_RLAG * LANES + l])
    return _plunge_point(yD, w0, w1, wts, F[_DXV * LANES + l])


@njit(cache=True, inline="always", error_model="numpy")
def _lane_plunge_load(F, L, l, i, P, cg, cp, ncol):
    """The plunge side of loading turbulent row i into lane l: the door's state at release.

    Returns False when the wing's first cell is beyond its column's points (the path gives up).
    The store leaves the door with the aircraft's vertical velocity dd(0).
    """
    j = L[_GROW * LANES + l]
    dxg = F[_GDX * LANES + l]
    _dxg, r, dxv = _plunge_cell_of(dxg, P[P_LAG, i], P[P_V, i])
    F[_PLG * LANES + l] = 1.0
    F[_XW * LANES + l] = P[P_XW0, i]
    F[_RLAG * LANES + l] = r
    F[_DXV * LANES + l] = dxv
    k, _f = _wing_pos(P[P_XW0, i] + P[P_V, i] * 0.0, F[_IDX * LANES + l])
    if k + 1 >= ncol[j]:
        return False
    vd, d0 = _plunge_at(F, L, l, 0.0, cg, cp)
    F[_D0 * LANES + l] = d0
    F[_VD0 * LANES + l] = vd
    F[_VA0 * LANES + l] = vd
    F[_VZ * LANES + l] = F[_VZ * LANES + l] + vd
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _gathered(F, o, l):
    """(dd, D) of lane l from a wing cell gathered at ``F[o:]`` (rows o, o + LANES, ...).

    :func:`stochsep.core.aircraft._plunge_point` with the weights by their series.
    """
    r = F[_RLAG * LANES + l]
    f = F[o + 4 * LANES]
    return _plunge_point(
        (F[o], F[o + LANES]), F[o + 2 * LANES], F[o + 3 * LANES],
        _weights_of(f, r, _psi_series(f * r)), F[_DXV * LANES + l],
    )  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def _lanes_door(F, L, nl, cg, cp):
    """The door's vertical velocity at t + h/2 and t + h, and its plunge at t + h, of each lane.

    Into ``F[_VDM]``, ``F[_VD1]``, ``F[_DZ1]`` (zeros on a lane without the plunge): the wing's
    cells at both times gathered lane by lane (indexed loads), the lag's weights by their series
    in a loop that vectorises, and again with libm on the rare lanes whose cell is more than
    X_POLY lags long (:func:`stochsep.core.aircraft._lag_weights`: run_one's arithmetic).
    """
    nbig = 0
    for l in range(nl):
        t = F[_T * LANES + l]
        h = F[_H * LANES + l]
        for m in range(2):
            o = (_WING + 5 * m) * LANES + l
            if F[_PLG * LANES + l] == 0.0:
                for c in range(5):  # (a door that does not move: dd = D = 0)
                    F[o + c * LANES] = 0.0
                continue
            yD, w0, w1, f = _wing_cell(F, L, l, t + (0.5 * h if m == 0 else h), cg, cp)
            F[o] = yD[0]
            F[o + LANES] = yD[1]
            F[o + 2 * LANES] = w0
            F[o + 3 * LANES] = w1
            F[o + 4 * LANES] = f
            nbig += f * F[_RLAG * LANES + l] > X_POLY
    for l in range(nl):
        F[_VDM * LANES + l] = _gathered(F, _WING * LANES + l, l)[0]
        dd, D = _gathered(F, (_WING + 5) * LANES + l, l)
        F[_VD1 * LANES + l] = dd
        F[_DZ1 * LANES + l] = D - F[_D0 * LANES + l]
    if nbig > 0:
        for l in range(nl):
            if F[_PLG * LANES + l] != 0.0:
                t = F[_T * LANES + l]
                h = F[_H * LANES + l]
                F[_VDM * LANES + l] = _plunge_at(F, L, l, t + 0.5 * h, cg, cp)[0]
                dd, D = _plunge_at(F, L, l, t + h, cg, cp)
                F[_VD1 * LANES + l] = dd
                F[_DZ1 * LANES + l] = D - F[_D0 * LANES + l]


@njit(cache=True, inline="always", error_model="numpy")
def _lane_dz_at(F, L, l, ts, cg, cp):
    """Lane l's plunge d (m) at time ts (s) (0 without the plunge): the closest approach's."""
    if F[_PLG * LANES + l] == 0.0:
        return 0.0
    return _plunge_at(F, L, l, ts, cg, cp)[1] - F[_D0 * LANES + l]


@njit(cache=True, inline="always", error_model="numpy")
def _turb_bounds(F, nl, slack, capf, plunge):
    """Stage 1's cell of each lane and a bound on the grid points its step can read.

    Into ``F[_KB]``, ``F[_GF]`` (stage 1's cell and fraction) and ``F[_GK]`` (the bound on the
    step's earth-x advance, h (1.25 |vx| + |vz| + slack); with ``plunge`` also the wing's cell
    at t + h and the one after it). Returns (need, over): the lanes whose points end at or
    before the bound, and those whose bound is beyond the block's ``capf`` points.
    """
    need = 0.0
    over = 0.0
    for l in range(nl):
        t = F[_T * LANES + l]
        V = F[_V * LANES + l]
        h = F[_H * LANES + l]
        xe = F[_PX * LANES + l] + V * t
        kf, f = _gust_pos_f(xe, F[_GDX * LANES + l])
        F[_KB * LANES + l] = kf
        F[_GF * LANES + l] = f
        xb = xe + h * (1.25 * abs(F[_VX * LANES + l]) + abs(F[_VZ * LANES + l]) + slack)
        kb = np.floor(max(xb, 0.0) * F[_IDX * LANES + l]) + 1.0
        if plunge:
            kw = np.floor(max(F[_XW * LANES + l] + V * (t + h), 0.0) * F[_IDX * LANES + l]) + 2.0
            kb = max(kb, kw)
        F[_GK * LANES + l] = kb
        need += 1.0 if F[_NBF * LANES + l] <= kb else 0.0
        over += 1.0 if kb + (_STEP_AHEAD + _WIN) >= capf else 0.0
    return need, over


@njit(cache=True, inline="always", error_model="numpy")
def _lanes_window(F, L, cg):
    """Copy grid points kb .. kb + _WIN - 1 of each lane's column into its window rows."""
    for l in range(LANES):
        r = L[_GROW * LANES + l]
        k = int(F[_KB * LANES + l])
        for j in range(_WIN):
            q = 2 * ((k + j) * COLS + r)
            F[(_WU + j) * LANES + l] = cg[q]
            F[(_WW + j) * LANES + l] = cg[q + 1]
