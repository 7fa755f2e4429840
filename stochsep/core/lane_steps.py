"""The lanes' parts: their state rows, loading and refill, gusts, and one step of each kind.

The lane kernel (:mod:`stochsep.core.lanes`) advances LANES trajectories in lockstep; its
state is a flat float array ``F`` (row k of lane l at ``k * LANES + l``) and an int array
``L`` whose rows are named here. A lane's step is in :mod:`stochsep.core.lane_rk`;
:func:`_lane_close_step` is the clearance and end test of a step (theory §6.2, §6.3).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import (
    _GUST_MASK,
    GUST_AHEAD,
    _gust_fill,
    _gust_pos,
)
from stochsep.core.aircraft import _plunge_cols
from stochsep.core.clearance import (
    _seg_d2,
)
from stochsep.core.gusts import (
    GC_LIVE,
    GC_U,
    GC_W1,
    GC_W2,
    gust_col_extend,
    gust_cols_fill,
    gust_cols_params,
)
from stochsep.core.integrators import (
    _stage_x,
)
from stochsep.core.layout import (
    FLAG_IMPACT,
    G_DT,
    G_PITCH_DT,
    G_TMAX,
    I_LEVEL,
    I_MODE,
    I_ROUTE,
    I_SPAWN,
    N_SPAWN,
    O_CLEARANCE,
    O_DZA,
    O_STEPS,
    O_T,
    O_T_END,
    O_THETA,
    O_VZA0,
    O_X,
    O_Z,
    P_AX,
    P_AZ,
    P_BX,
    P_BZ,
    P_CD,
    P_CL,
    P_CLA,
    P_CMQ,
    P_COS_A,
    P_CS,
    P_DL,
    P_KK,
    P_KM,
    P_LH,
    P_MUNK,
    P_Q0,
    P_REACH,
    P_SIN_A,
    P_THETA,
    P_V,
    P_VX0,
    P_VZ0,
    P_X0,
    P_XLIM,
    P_XW0,
    P_Z0,
)
from stochsep.core.rng import COLS, streams_into_cols

# ---------------------------------------------------------------------------------------------
# Lane kernel: LANES trajectories advanced in lockstep, with lane refill.
#
# Per lane it performs exactly the floating-point operations of run_one, in the same order
# (no fastmath, no reassociation): its outputs are bit-identical to run_one's. The per-step
# arithmetic of all lanes sits in straight loops over the lane index that LLVM vectorises
# (and that the core overlaps): one trajectory's RK4 is a chain of dependent sqrt and divides,
# LANES independent trajectories fill the pipeline. Rare work (the safeguarded Newton
# refinement, gust grid generation, loading a new trajectory into a lane whose trajectory
# ended) is scalar.
#
# Three variants (run_batch picks one per column block): plain (mode 0, no turbulence: the whole RK4
# step in one lane loop); turbulent (mode 0, with or without turbulence: the chunk's streams
# are keyed and each row's estimated gust points generated up front in a column block, SIMD
# across the rows; before each step a row whose points end before a bound on the step's
# advance has its column extended, and the 8 grid points from the step's first cell on are
# copied into the lanes' window rows, so that the whole step is again one lane loop; the
# stages pick their cells from the window by selects, since a loop with indexed loads is not
# vectorised; a stage outside the window or the generated points makes the variant give up
# and the chunk is run on the general path); general (modes 0 and 1, one lane loop per RK
# stage with the gust points generated stage by stage into per-lane ring buffers, from the
# streams keyed in a column block).

#: trajectories advanced in lockstep by the lane kernel
LANES = 8
# float lane rows
# (each group of rows starts after the last row of the group before it: _after)


def _after(last: int, n: int) -> range:
    """The n lane rows after row ``last``."""
    return range(last + 1, last + 1 + n)


_PX, _PZ, _VX, _VZ, _T, _STEPS, _BEST, _TBEST, _BPX, _BPZ, _N0X, _N0Z = range(12)
_V, _KK, _CL, _CD, _REACH, _AX, _AZ, _EX, _EZ, _CA, _SA, _XLIM, _STH, _CTH = _after(_N0Z, 14)
_OPX, _OPZ, _OQX, _OQZ, _OT, _H, _REF, _DONE, _UG, _WG, _GDX, _IEE = _after(_CTH, 12)
#: the general path's previous RK stage (acceleration, x rate) and running RK4 sums
_PAX, _PAZ, _PKX, _SKX, _SKZ, _SAX, _SAZ = _after(_IEE, 7)
_GK, _GF, _KB, _NBF = _after(_SAZ, 4)
#: the turbulent path's gust window: grid points kb .. kb + _WIN - 1 of each lane, u then w
_WIN = 8
_WU = _NBF + 1
_WW = _WU + _WIN
#: the turbulent path's 1 / spacing (1/m), for its bound on a step's cells (a bound needs no
#: exact division; the stages' cells and fractions are run_one's, by division)
_IDX = _WW + _WIN
#: the free path's attitude (theta at the step's end and start, at the closest approach), pitch
#: rate and pitch coefficients (run_one's km, dl, munk, cmq0, csd, lh)
_TH, _OTH, _BTH, _Q, _KM, _DL, _MUNK, _CMQ, _CSD, _LH, _DTH = _after(_IDX, 11)
#: the step just taken (s), for the refinement inside it (_H is by then the next step's)
(_OH,) = _after(_DTH, 1)
#: the free path's pitch rate at the step's start; with the adaptive step (G_PITCH_TOL > 0)
#: the rates at the step's start (first same as last) and whether the last attempt failed
_OQ, _A1X, _A1Z, _QD1, _REJ = _after(_OH, 5)
#: the aircraft's lift coefficient (P_CLA), for its flow field at the store
(_CLA,) = _after(_REJ, 1)
#: the aircraft's plunge (theory §4.5; :mod:`stochsep.core.lane_turb`): the door's vertical
#: velocity at the step's start, at t + h/2 and t + h, its plunge d at t + h and at the closest
#: approach, dd(0); the wing's earth x at release, the grid cell's length in lags and
#: dxg / V (:func:`stochsep.core.aircraft._plunge_cell_of`), D at release, whether it plunges
_VD0, _VDM, _VD1, _DZ1, _BDZ, _VA0, _XW, _RLAG, _DXV, _D0, _PLG = _after(_CLA, 11)
#: the wing's cells at t + h/2 and t + h: for each, the plunge (dd, D) at the cell's start, the
#: gust w at its ends and the fraction (rows _WING + 5 m + 0 .. 4, m = 0, 1)
_WING = _PLG + 1
#: float rows of a lane
_NF = _WING + 10
# int lane rows
_ROW, _ACTIVE, _MODE, _TURB, _GLEV, _FLG, _GROW = range(7)
#: int rows of a lane
_NIL = _GROW + 1
#: ``nbuf`` of a lane without turbulence on the turbulent path (its grid never runs out)
_NO_END = 1 << 60
#: grid points generated beyond a step's bound per refill on the turbulent path
_STEP_AHEAD = 4
#: the turbulent path's bound on a step's earth-x advance is h (1.25 |vx| + |vz| + slack)
_SLACK = 10.0


@njit(cache=True, inline="always", error_model="numpy")
def _lane_h(F, l, G, dt):
    """Step size of lane l's next step, exactly as run_one computes it (step dt)."""
    t_max = G[G_TMAX]
    t = F[_T * LANES + l]
    h = dt
    if t + h > t_max:
        h = t_max - t
    F[_H * LANES + l] = h


@njit(cache=True, inline="always", error_model="numpy")
def _lane_finish(F, L, l, out, flags, P):
    i = L[_ROW * LANES + l]
    out[O_THETA, i] = P[P_THETA, i]
    out[O_VZA0, i] = F[_VA0 * LANES + l]  # (0 without the plunge)
    out[O_DZA, i] = F[_BDZ * LANES + l]
    best = math.sqrt(F[_BEST * LANES + l])
    reach = F[_REACH * LANES + l]
    ca = F[_CA * LANES + l]
    sa = F[_SA * LANES + l]
    out[O_CLEARANCE, i] = best - reach
    out[O_T, i] = F[_TBEST * LANES + l]
    out[O_X, i] = ca * F[_BPX * LANES + l] + sa * F[_BPZ * LANES + l]
    out[O_Z, i] = -sa * F[_BPX * LANES + l] + ca * F[_BPZ * LANES + l]
    out[O_T_END, i] = F[_T * LANES + l]
    out[O_STEPS, i] = F[_STEPS * LANES + l]
    fl = L[_FLG * LANES + l]
    if best <= reach:
        fl |= FLAG_IMPACT
    flags[i] = fl


@njit(cache=True, inline="always", error_model="numpy")
def _lane_eligible(I, i, route):
    """Whether trajectory i runs on a lane of this family (``route``: ROUTE_LANES ...).

    It does when its route (``I[I_ROUTE]``, written by :func:`stochsep.core.routing.route`) is
    the family's.

    The others (tabulated modes, a turbulent free row, a C_m table, or t_max <= 0) are run by
    :func:`run_column` before the lanes start, so that the lane loader holds no call: a call site
    passing a dozen arrays costs hundreds of nanoseconds per load in reference counting even when
    its branch is not taken.
    """
    return I[I_ROUTE, i] == route


@njit(cache=True, inline="always", error_model="numpy")
def _lane_next(I, nxt, hi, route):
    """The first trajectory index in [nxt, hi) of this lane family (:func:`_lane_eligible`), or hi."""
    while nxt < hi and not _lane_eligible(I, nxt, route):
        nxt += 1
    return nxt


@njit(cache=True, inline="always", error_model="numpy")
def _lane_load(F, L, l, i, P, I, G, free):
    """Load trajectory i (lane-eligible) into lane l. Gusts are started by the caller.

    With ``free`` (the free path) also its attitude, pitch rate and pitch coefficients, and the
    step is the pitch step.
    """
    level = I[I_LEVEL, i]
    L[_ROW * LANES + l] = i
    L[_ACTIVE * LANES + l] = 1
    L[_MODE * LANES + l] = I[I_MODE, i]
    L[_TURB * LANES + l] = 1 if level >= 0 else 0
    L[_GLEV * LANES + l] = max(level, 0)
    L[_FLG * LANES + l] = 0
    F[_V * LANES + l] = P[P_V, i]
    F[_KK * LANES + l] = P[P_KK, i]
    F[_CL * LANES + l] = P[P_CL, i]
    F[_CD * LANES + l] = P[P_CD, i]
    if I[I_MODE, i] != 0:
        F[_STH * LANES + l] = math.sin(P[P_THETA, i])
        F[_CTH * LANES + l] = math.cos(P[P_THETA, i])
    F[_REACH * LANES + l] = P[P_REACH, i]
    F[_AX * LANES + l] = P[P_AX, i]
    F[_AZ * LANES + l] = P[P_AZ, i]
    ex = P[P_BX, i] - P[P_AX, i]
    ez = P[P_BZ, i] - P[P_AZ, i]
    iee = 1.0 / (ex * ex + ez * ez)
    F[_EX * LANES + l] = ex
    F[_EZ * LANES + l] = ez
    F[_IEE * LANES + l] = iee
    F[_CA * LANES + l] = P[P_COS_A, i]
    F[_SA * LANES + l] = P[P_SIN_A, i]
    F[_XLIM * LANES + l] = P[P_XLIM, i]
    F[_CLA * LANES + l] = P[P_CLA, i]
    px = P[P_X0, i]
    pz = P[P_Z0, i]
    F[_PX * LANES + l] = px
    F[_PZ * LANES + l] = pz
    F[_VX * LANES + l] = P[P_VX0, i]
    F[_VZ * LANES + l] = P[P_VZ0, i]
    F[_T * LANES + l] = 0.0
    F[_STEPS * LANES + l] = 0.0
    d0, n0x, n0z = _seg_d2(px, pz, (P[P_AX, i], P[P_AZ, i], ex, ez, iee))
    F[_BEST * LANES + l] = d0
    F[_TBEST * LANES + l] = 0.0
    F[_BPX * LANES + l] = px
    F[_BPZ * LANES + l] = pz
    F[_N0X * LANES + l] = n0x
    F[_N0Z * LANES + l] = n0z
    F[_UG * LANES + l] = 0.0
    F[_WG * LANES + l] = 0.0
    F[_GDX * LANES + l] = 1.0  # (a turbulent lane's spacing is set when its gusts start)
    for k in (_VD0, _VDM, _VD1, _DZ1, _BDZ, _VA0, _D0, _PLG):  # (the door: straight and level)
        F[k * LANES + l] = 0.0
    F[_XW * LANES + l] = -1e300  # (no wing to bound the grid by)
    F[_RLAG * LANES + l] = 1.0
    F[_DXV * LANES + l] = 1.0
    if free:
        F[_TH * LANES + l] = P[P_THETA, i]
        F[_BTH * LANES + l] = P[P_THETA, i]
        F[_Q * LANES + l] = P[P_Q0, i]
        F[_KM * LANES + l] = P[P_KM, i]
        F[_DL * LANES + l] = P[P_DL, i]
        F[_MUNK * LANES + l] = P[P_MUNK, i]
        F[_CMQ * LANES + l] = P[P_CMQ, i]
        F[_CSD * LANES + l] = P[P_CS, i]
        F[_LH * LANES + l] = P[P_LH, i]
        _lane_h(F, l, G, G[G_PITCH_DT])
    else:
        _lane_h(F, l, G, G[G_DT])


#: gust grid points generated for a row beyond :func:`_points_hint`'s estimate before the lanes
#: start (turbulent path); a row that needs more has its column extended in flight
_K_MARGIN = 5


@njit(cache=True, error_model="numpy")
def _points_hint(P, i, dx, t_max, xw):
    """A cheap estimate of the gust grid points that row i (constant coefficients) reads.

    The earth x at which a drag-only store has drifted from its release point back to the
    termination limit, over the spacing dx (m), plus 2.

    Drag only, from the airspeed: v = V / (1 + b V t), b = k_k C_D (1/m), so the door-relative
    drift is ``V t - ln(1 + b V t) / b``; it reaches D = x0 - x_lim when s = b V t solves
    ``s - ln(1 + s) = b D``, at earth x ``s / b - D``. Only the work depends on it (more points
    are generated when a row needs them), never a result: on the paper stores it is within
    -3.2 .. +2.4 points of the points read for 90 % of the rows. With the aircraft's plunge,
    ``xw`` is its wing's earth x at release (m; -1e300 without), which reaches ``xw + s / b``
    by then (the wing flies at V); the points are the farther of the two.
    """
    b = P[P_KK, i] * P[P_CD, i]
    d = max(P[P_X0, i] - P[P_XLIM, i], 1.0)
    xmax = max(abs(P[P_X0, i]), xw) + (abs(P[P_VX0, i]) + abs(P[P_VZ0, i])) * max(t_max, 0.0)
    if not b > 0.0:
        return int(xmax / dx) + 2
    c = b * d
    if c <= 0.5:  # (series inversion of s^2/2 - s^3/3 + ... = c; |error| < 1e-3 here)
        s = math.sqrt(2.0 * c) + 2.0 * c / 3.0 + math.sqrt(2.0) / 18.0 * c * math.sqrt(c)
    else:  # (fixed point s = c + ln(1 + s))
        s = c + math.log1p(c)
        for _ in range(6):
            s = c + math.log1p(s)
    return int(min(max(s / b - d, xw + s / b), xmax) / dx) + 2


@njit(cache=True, error_model="numpy")
def _gust_plan(P, I, gust_table, lo, hi, t_max, cap, kcol, cols, colof, plunge):
    """The turbulent path's column block layout: initial grid points per row and column order.

    Each row's initial grid points are its :func:`_points_hint` + _K_MARGIN, at least _WIN; _WIN
    zero points for a row without turbulence, which reads cells 0 .. _WIN - 1. The column order
    puts rows with more points first (a counting sort), so that :func:`gust_cols_fill` loops
    over fewer columns at each later point. Writes kcol[c] (points of column c), cols[c] (its
    row) and colof[i - lo]. With ``plunge`` a turbulent row's points reach its wing too.
    """
    n = hi - lo
    kmax = cap - _STEP_AHEAD - _WIN - 1
    need = np.empty(n, np.int64)
    cnt = np.zeros(kmax + 2, np.int64)
    for i in range(lo, hi):
        k = _WIN
        if I[I_LEVEL, i] >= 0:
            xw = P[P_XW0, i] if plunge else -1e300
            k = _points_hint(P, i, gust_table[I[I_LEVEL, i], 0], t_max, xw) + _K_MARGIN
            k = min(max(k, _WIN), kmax)
        need[i - lo] = k
        cnt[k] += 1
    # start of each count's run, larger counts first
    pos = 0
    for k in range(kmax + 1, -1, -1):
        c = cnt[k]
        cnt[k] = pos
        pos += c
    for j in range(n):
        c = cnt[need[j]]
        cnt[need[j]] = c + 1
        kcol[c] = need[j]
        cols[c] = lo + j
        colof[j] = c


@njit(cache=True, inline="always", error_model="numpy")
def _w_start(Fv, n, w0s):
    """The w filter's state at grid point 0 of columns 0 .. n - 1 into ``w0s`` (0 when not live)."""
    for j in range(n):
        live = Fv[GC_LIVE * COLS + j] != 0.0
        w0s[2 * j] = Fv[GC_W1 * COLS + j] if live else 0.0
        w0s[2 * j + 1] = Fv[GC_W2 * COLS + j] if live else 0.0


@njit(cache=True, error_model="numpy")
def _chunk_block(I, gust_table, seed_words, cols, n, U, Fv, cg, kcol, w0s):
    """Key the random streams of rows cols[0 .. n - 1] and generate their gust grid points.

    Points 0 .. kcol[c] - 1 go into a column block (row cols[c] in column c), SIMD across the
    rows.

    One call per chunk: :func:`stochsep.core.rng.streams_into_cols` gives each row's stream
    (bit-identical to run_one's :func:`init_stream_into`), :func:`gust_cols_fill` its first
    points (bit-identical to run_one's generator). Rows without turbulence get zero gusts and
    draw nothing; the rows that run_one evaluates are keyed too, unused.

    Parameters
    ----------
    U, Fv : numpy.ndarray
        ``uint64[GC_NU * COLS]``, ``float64[GC_NF * COLS]``: the block's stream and gust state
        (see :mod:`stochsep.core.gusts`).
    cg : numpy.ndarray
        ``float64[>= 2 * kcol[0] * COLS]``: grid point k of column c, u_g at ``2 (k COLS + c)``
        and w_g at the next index (m/s).
    w0s : numpy.ndarray
        ``float64[2 COLS]`` or empty: with room, receives the w filter's state at point 0 of
        each column (the aircraft's plunge starts from it, :mod:`stochsep.core.lane_plunge`).
    """
    streams_into_cols(seed_words, I[I_SPAWN : I_SPAWN + N_SPAWN], cols, n, U)
    gust_cols_params(gust_table, I[I_LEVEL], cols, n, Fv)
    k1 = kcol[0] if n > 0 else 0
    if w0s.size > 0:
        gust_cols_fill(Fv, U, cg, kcol, n, 0, min(k1, 1))
        _w_start(Fv, n, w0s)
        gust_cols_fill(Fv, U, cg, kcol, n, 1, k1)
    else:
        gust_cols_fill(Fv, U, cg, kcol, n, 0, k1)


@njit(cache=True, inline="always", error_model="numpy")
def _lane_gusts_load(F, L, l, i, lo, I, gust_table, block, lane_gusts):
    """The gust side of loading trajectory i into lane l on the general path.

    Take its stream state and grid point 0 from its column of :func:`_chunk_block`'s block (one
    point a column), or, without turbulence, point the lane at the zero buffer row with a grid
    that never runs out. ``block`` = (U, Fv, cg, colof): the column block's stream words,
    filter states, grid points and the column of each row; ``lane_gusts`` = (rngs, gst, gbuf,
    nbuf): the lanes' streams, filter states, ring buffers and point counts.
    """
    U, Fv, cg, colof = block
    rngs, gst, gbuf, nbuf = lane_gusts
    if I[I_LEVEL, i] >= 0:
        L[_GROW * LANES + l] = l
        j = colof[i - lo]
        F[_GDX * LANES + l] = gust_table[I[I_LEVEL, i], 0]
        for q in range(4):
            rngs[l, q] = U[q * COLS + j]
        for q in range(3):
            gst[l, q] = Fv[(GC_U + q) * COLS + j]
        gbuf[l, 0, 0] = cg[2 * j]
        gbuf[l, 0, 1] = cg[2 * j + 1]
        nbuf[l] = 1
    else:
        L[_GROW * LANES + l] = LANES
        nbuf[l] = _NO_END
        F[_GDX * LANES + l] = 1e300  # (grid cell 0 everywhere)
    F[_NBF * LANES + l] = nbuf[l]


@njit(cache=True, inline="always", error_model="numpy")
def _lane_cols_load(F, L, l, i, lo, I, gust_table, ncol, colof):
    """The gust side of loading trajectory i into lane l on the turbulent path.

    The lane reads its row's column of the chunk's block; without turbulence, cell 0 of it
    (zeros) always.
    """
    j = colof[i - lo]
    L[_GROW * LANES + l] = j
    if I[I_LEVEL, i] >= 0:
        F[_GDX * LANES + l] = gust_table[I[I_LEVEL, i], 0]
        F[_NBF * LANES + l] = ncol[j]
    else:
        F[_GDX * LANES + l] = 1e300
        F[_NBF * LANES + l] = _NO_END
    F[_IDX * LANES + l] = 1.0 / F[_GDX * LANES + l]


@njit(cache=True, inline="always", error_model="numpy")
def _lane_idle(F, L, l):
    """Mark lane l idle (no trajectory).

    It still steps with the others, so its gust grid is made one that never runs out (no point
    is generated for it, no bound check fails).
    """
    L[_ACTIVE * LANES + l] = 0
    L[_TURB * LANES + l] = 0
    F[_GDX * LANES + l] = 1e300
    F[_IDX * LANES + l] = 1e-300
    F[_NBF * LANES + l] = _NO_END


@njit(cache=True, error_model="numpy")
def _lanes_fill(F, L, gust_table, gbuf, nbuf, gst, rngs):
    """Generate the gust grid points that the turbulent lanes' cells (F[_GK]) need.

    Out of line: one call per RK stage at most, and only when some lane needs points.
    """
    for l in range(LANES):
        if L[_TURB * LANES + l] != 0:
            k = int(F[_GK * LANES + l])
            if nbuf[l] <= k + 1:
                _gust_fill(
                    gbuf, nbuf, l, k + 1 + GUST_AHEAD, gust_table, L[_GLEV * LANES + l], rngs, gst
                )


@njit(cache=True, error_model="numpy")
def _lanes_extend(F, L, Fv, U, cg, ncol, cp):
    """Generate points for the turbulent lanes whose row's points end at or before F[_GK].

    For every turbulent lane whose row's points end at or before the bound F[_GK], the points of
    its column up to F[_GK] + _STEP_AHEAD (out of line: rare, most trajectories end within the
    points that :func:`_chunk_block` generated), and on a lane with the aircraft's plunge the
    plunge's points in ``cp`` too (:mod:`stochsep.core.lane_plunge`).
    """
    for l in range(LANES):
        if L[_TURB * LANES + l] != 0:
            kb = int(F[_GK * LANES + l])
            if F[_NBF * LANES + l] <= kb:
                j = L[_GROW * LANES + l]
                k1 = kb + _STEP_AHEAD + 1
                gust_col_extend(Fv, U, cg, j, ncol[j], k1)
                if F[_PLG * LANES + l] != 0.0:
                    cell = (F[_IDX * LANES + l], F[_RLAG * LANES + l], F[_DXV * LANES + l])
                    _plunge_cols(cp, cg, j, ncol[j], k1, cell)
                ncol[j] = k1
                F[_NBF * LANES + l] = k1


@njit(cache=True, inline="always", error_model="numpy")
def _sel8(j, a0, a1, a2, a3, a4, a5, a6, a7):
    """a_j for j (a float) in 0..7 (a0 otherwise) by a chain of selects.

    No indexed load and no float-to-integer conversion, so that the lane loop around it
    vectorises (LLVM does not vectorise a loop with gathers here, and AVX2 has no packed
    double-to-int64 conversion).
    """
    v = a0
    v = a1 if j == 1.0 else v
    v = a2 if j == 2.0 else v
    v = a3 if j == 3.0 else v
    v = a4 if j == 4.0 else v
    v = a5 if j == 5.0 else v
    v = a6 if j == 6.0 else v
    v = a7 if j == 7.0 else v
    return v


@njit(cache=True, inline="always", error_model="numpy")
def _gust_pos_f(xe, dxg):
    """:func:`_gust_pos` with the cell as a float.

    ``floor(s)`` is ``int(s)`` exactly for 0 <= s < 2**53, so ``s - floor(s)`` is run_one's
    fraction bit for bit.
    """
    if xe < 0.0:
        xe = 0.0
    s = xe / dxg
    kf = np.floor(s)
    return kf, s - kf


@njit(cache=True, error_model="numpy")
def _win_gust(xe, win):
    """Window offset j (a float) of earth x's grid cell and the gust (u_g, w_g) there.

    ``win`` = (dxg, kb, f, u0..u7, w0..w7) as :func:`_lane_step`'s. Interpolated as run_one
    does from the window (grid points kb .. kb + 7, kb a float) of the lane; valid when 0 <= j
    <= 6 (the caller checks).
    """
    dxg, kb, _f, u0, u1, u2, u3, u4, u5, u6, u7, w0, w1, w2, w3, w4, w5, w6, w7 = win
    kf, f = _gust_pos_f(xe, dxg)
    j = kf - kb
    ua = _sel8(j, u0, u1, u2, u3, u4, u5, u6, u7)
    ub = _sel8(j + 1.0, u0, u1, u2, u3, u4, u5, u6, u7)
    wa = _sel8(j, w0, w1, w2, w3, w4, w5, w6, w7)
    wb = _sel8(j + 1.0, w0, w1, w2, w3, w4, w5, w6, w7)
    return j, ua + f * (ub - ua), wa + f * (wb - wa)


@njit(cache=True, inline="always", error_model="numpy")
def _lane_gusts(F, L, stage, nl, gust_table, gbuf, nbuf, gst, rngs):
    """u_g, w_g of every turbulent lane at the earth x of RK4 stage ``stage`` (as run_one).

    Three passes: the grid cell of every lane (straight arithmetic), one out-of-line call that
    generates missing grid points when any lane needs them, and the interpolation.
    """
    need = 0
    for l in range(nl):
        px = F[_PX * LANES + l]
        V = F[_V * LANES + l]
        t = F[_T * LANES + l]
        h = F[_H * LANES + l]
        if stage == 0:
            xe = px + V * t
        else:
            xe = _stage_x(px, t, V, h if stage == 3 else 0.5 * h, F[_PKX * LANES + l])
        k, f = _gust_pos(xe, F[_GDX * LANES + l])
        F[_GK * LANES + l] = k
        F[_GF * LANES + l] = f
        need += L[_TURB * LANES + l] * (nbuf[l] <= k + 1)
    if need > 0:
        _lanes_fill(F, L, gust_table, gbuf, nbuf, gst, rngs)
    for l in range(LANES):
        if L[_TURB * LANES + l] != 0:
            k = int(F[_GK * LANES + l])
            f = F[_GF * LANES + l]
            i0 = k & _GUST_MASK
            i1 = (k + 1) & _GUST_MASK
            F[_UG * LANES + l] = gbuf[l, i0, 0] + f * (gbuf[l, i1, 0] - gbuf[l, i0, 0])
            F[_WG * LANES + l] = gbuf[l, i0, 1] + f * (gbuf[l, i1, 1] - gbuf[l, i0, 1])


@njit(cache=True, inline="always", error_model="numpy")
def _lane_state(F, l):
    """Lane l's door-relative position (m), velocity (m/s), time (s) and airspeed (m/s)."""
    return (
        F[_PX * LANES + l],
        F[_PZ * LANES + l],
        F[_VX * LANES + l],
        F[_VZ * LANES + l],
        F[_T * LANES + l],
        F[_V * LANES + l],
    )


@njit(cache=True, inline="always", error_model="numpy")
def _lane_tail(F, l):
    """Lane l's tail record (ax, az, ex, ez, iee) of :mod:`stochsep.core.clearance`."""
    return (
        F[_AX * LANES + l],
        F[_AZ * LANES + l],
        F[_EX * LANES + l],
        F[_EZ * LANES + l],
        F[_IEE * LANES + l],
    )


@njit(cache=True, inline="always", error_model="numpy")
def _lane_close_step(F, l, y0, y1, t, h, door, t_max, dt, acc):
    """End-point clearance and the refinement / termination tests of a step from y0 to y1.

    ``y0``, ``y1`` = (px, pz, vx, vz): the door-relative position (m) and earth velocity (m/s)
    at the step's start and end, t (s) its start and h (s) its size; ``door`` = (V, vd0, vd1,
    dz1): the door's velocity (V, vd0) at the start and (V, vd1) at the end (m/s), and its
    plunge at the end (m; :func:`stochsep.core.aircraft._door_at`). Also the size of the lane's
    next step (as :func:`_lane_h`, dt the unclipped one). ``acc``: whether the step is taken
    (True but for a rejected adaptive step, which leaves the lane's state, time and step count
    as they were and only sets the next step's size).
    """
    px, pz, vx, vz = y0
    p1x, p1z, v1x, v1z = y1
    V, vd0, vd1, dz1 = door
    q0x = vx - V
    q0z = vz - vd0
    q1x = v1x - V
    q1z = v1z - vd1
    d1, n1x, n1z = _seg_d2(p1x, p1z, _lane_tail(F, l))
    best = F[_BEST * LANES + l]
    better = (d1 < best) & acc
    tn = t + h if acc else t
    F[_BEST * LANES + l] = d1 if better else best
    F[_TBEST * LANES + l] = tn if better else F[_TBEST * LANES + l]
    F[_BPX * LANES + l] = p1x if better else F[_BPX * LANES + l]
    F[_BPZ * LANES + l] = p1z if better else F[_BPZ * LANES + l]
    F[_BDZ * LANES + l] = dz1 if better else F[_BDZ * LANES + l]
    F[_VD0 * LANES + l] = vd1 if acc else vd0
    ref = (F[_N0X * LANES + l] * q0x + F[_N0Z * LANES + l] * q0z < 0.0) & (
        n1x * q1x + n1z * q1z > 0.0
    )
    F[_REF * LANES + l] = 1.0 if ref & acc else 0.0
    F[_OPX * LANES + l] = px
    F[_OPZ * LANES + l] = pz
    F[_OQX * LANES + l] = q0x
    F[_OQZ * LANES + l] = q0z
    F[_OT * LANES + l] = t
    F[_OH * LANES + l] = h
    F[_PX * LANES + l] = p1x if acc else px
    F[_PZ * LANES + l] = p1z if acc else pz
    F[_VX * LANES + l] = v1x if acc else vx
    F[_VZ * LANES + l] = v1z if acc else vz
    F[_N0X * LANES + l] = n1x if acc else F[_N0X * LANES + l]
    F[_N0Z * LANES + l] = n1z if acc else F[_N0Z * LANES + l]
    F[_T * LANES + l] = tn
    F[_STEPS * LANES + l] = F[_STEPS * LANES + l] + (1.0 if acc else 0.0)
    done = acc & (
        (F[_CA * LANES + l] * p1x + F[_SA * LANES + l] * p1z < F[_XLIM * LANES + l])
        | (not (tn < t_max - 1e-12))
    )
    F[_DONE * LANES + l] = 1.0 if done else 0.0
    hn = t_max - tn if tn + dt > t_max else dt
    F[_H * LANES + l] = hn


@njit(cache=True, error_model="numpy")
def _gust_cap(P, I, gust_table, lo, hi, t_max, slack, plunge):
    """Grid points per row of the turbulent path's column block.

    The points that the step bounds can ask for in t_max at the chunk's largest release speed
    (with room for a store that speeds up, 1.5 V + 30 m/s) and the finest spacing, with room for
    the window. A row that needs more makes the path give up (the general path has no such
    limit). With ``plunge`` the span starts at the farther of the release point and the wing.
    """
    vmax = 0.0
    x0 = 0.0
    dx = 1e300
    for i in range(lo, hi):
        if I[I_LEVEL, i] >= 0:
            vmax = max(vmax, abs(P[P_VX0, i]) + abs(P[P_VZ0, i]))
            x0 = max(x0, abs(P[P_X0, i]))
            if plunge:
                x0 = max(x0, P[P_XW0, i])
            dx = min(dx, gust_table[I[I_LEVEL, i], 0])
    if dx == 1e300:
        return _STEP_AHEAD + 3 * _WIN
    span = max(x0 + max(t_max, 0.0) * (1.25 * (1.5 * vmax + 30.0) + slack), 0.0)
    return int(span / dx) + _STEP_AHEAD + 3 * _WIN


@njit(cache=True, inline="always", error_model="numpy")
def _lane_window(F, l, dxg, kb):
    """Lane l's gust window as :func:`stochsep.core.lane_rk._lane_step` takes it.

    (dxg, kb, f, u0..u7, w0..w7): the grid spacing (m), the window's first cell, stage 1's
    fraction in it and the window's grid points (m/s).
    """
    return (
        dxg, kb, F[_GF * LANES + l],
        F[_WU * LANES + l], F[(_WU + 1) * LANES + l], F[(_WU + 2) * LANES + l],
        F[(_WU + 3) * LANES + l], F[(_WU + 4) * LANES + l], F[(_WU + 5) * LANES + l],
        F[(_WU + 6) * LANES + l], F[(_WU + 7) * LANES + l],
        F[_WW * LANES + l], F[(_WW + 1) * LANES + l], F[(_WW + 2) * LANES + l],
        F[(_WW + 3) * LANES + l], F[(_WW + 4) * LANES + l], F[(_WW + 5) * LANES + l],
        F[(_WW + 6) * LANES + l], F[(_WW + 7) * LANES + l],
    )  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def _lane_flow(F, l, hs, gf, G):
    """Lane l's record of the aircraft's flow field (:func:`stochsep.core.flow._flow_model`).

    (V, C_L,A, cos alpha_A, sin alpha_A, hs, gf, G), with the geometry ``hs``, ``gf`` read once
    per block (:func:`stochsep.core.flow._horseshoe_of`).
    """
    return (
        F[_V * LANES + l],
        F[_CLA * LANES + l],
        F[_CA * LANES + l],
        F[_SA * LANES + l],
        hs,
        gf,
        G,
    )
