"""The lane variants: LANES trajectories advanced in lockstep, one compiled loop per variant.

:func:`_lanes_variant` builds each variant (plain, turbulent, general, free on adaptive
steps, free on RK4's fixed steps) from the parts of :mod:`stochsep.core.lane_steps`, each
under its own name (numba's cache names a function's machine code by its qualified name).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import (
    _NO_Z,
    GUST_BUF,
)
from stochsep.core.aircraft import _door_ends, _door_rk
from stochsep.core.flow import _horseshoe_of
from stochsep.core.gusts import (
    GC_NF,
    GC_NU,
)
from stochsep.core.integrators import (
    _H_MIN,
    _TURN_MAX,
    _dp_next,
    _free_dp_step,
)
from stochsep.core.lane_rare import _lane_refine, _lane_take
from stochsep.core.lane_rk import (
    _general_stage,
    _lane_free_step,
    _lane_step,
)
from stochsep.core.lane_steps import (
    _A1X,
    _A1Z,
    _ACTIVE,
    _BTH,
    _CD,
    _CL,
    _CMQ,
    _CSD,
    _CTH,
    _DL,
    _DONE,
    _DTH,
    _DZ1,
    _GDX,
    _H,
    _KB,
    _KK,
    _KM,
    _LH,
    _MUNK,
    _NBF,
    _NF,
    _NIL,
    _OQ,
    _OTH,
    _PX,
    _PZ,
    _Q,
    _QD1,
    _REF,
    _REJ,
    _ROW,
    _SAX,
    _SAZ,
    _SKX,
    _SKZ,
    _STH,
    _T,
    _TBEST,
    _TH,
    _V,
    _VD0,
    _VD1,
    _VDM,
    _VX,
    _VZ,
    _WIN,
    LANES,
    _chunk_block,
    _gust_cap,
    _gust_plan,
    _lane_close_step,
    _lane_finish,
    _lane_flow,
    _lane_gusts,
    _lane_idle,
    _lane_next,
    _lane_state,
    _lane_window,
    _lanes_extend,
)
from stochsep.core.lane_turb import (
    _lanes_door,
    _lanes_window,
    _plunge_block,
    _turb_bounds,
)
from stochsep.core.layout import (
    FLOW_HORSESHOE,
    FLOW_NONE,
    G_DT,
    G_G,
    G_HCD0,
    G_HK,
    G_PITCH_DT,
    G_PITCH_TOL,
    G_PLUNGE,
    G_TMAX,
    MODE_HOERNER,
    N_SPAWN,
    O_THETA,
    ROUTE_FLOW,
    ROUTE_FREE,
    ROUTE_LANES,
)
from stochsep.core.rng import COLS


def _lanes_variant(TURB, GENERAL, FREE=False, DP=False, FLOW=FLOW_NONE):
    """The lane kernel for rows [lo, hi), compiled on its own for one set of flags.

    TURB, GENERAL, FREE (constants of the closure): none, every row is mode 0 without
    turbulence; TURB, every row is mode 0, with or without turbulence (each row's estimated gust
    points generated in a column block before the lanes start, and more before a step whose
    bound on the advance, ``slack`` in m/s in it, passes them); GENERAL, modes 0/1 and
    turbulence per lane (gust points generated stage by stage); FREE, calm rows of Hoerner's
    model with the attitude free, with DP on adaptive Dormand-Prince steps (:func:`_free_dp_step`,
    G_PITCH_TOL > 0), else on RK4's fixed steps (:func:`_lane_free_step`): two variants, so that
    each compiles one step loop (the driver is chosen by G_PITCH_TOL); FLOW (a FLOW_* model), the plain
    variant's calm rows of mode 0 with the aircraft's flow field of that model at the store
    (theory §4.4). Each variant
    loads the rows of its own route (ROUTE_LANES, ROUTE_FREE, ROUTE_FLOW). The kernel returns 0, or the
    step count at which the turbulent path found a stage outside the gust points generated for
    the step (the rows must then be run again on the general path).

    Each variant is a separate numba function rather than an ``inline="always"`` body in
    wrappers: numba's IR inliner deep-copies the callee block by block together with its whole
    variable scope, which is quadratic in the size of this function.

    The rows that no lane takes (:func:`_lane_eligible`) are skipped: the drivers run them on
    :func:`run_column` (:func:`run_batch`). A variant holds no call of the reference kernel, so
    that its compilation does not include :func:`run_one` (numba links a callee's IR into every
    caller and generates its machine code again there).
    """
    ROUTE = ROUTE_FREE if FREE else ROUTE_LANES if FLOW == FLOW_NONE else ROUTE_FLOW

    def _lanes(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo, hi, nl, slack):
        """Run rows [lo, hi), hi - lo <= COLS, on LANES lanes (see :func:`_lanes_variant`)."""
        if hi - lo > COLS:
            raise ValueError("lane kernel: more rows than a column block holds (COLS)")
        dt = G[G_PITCH_DT] if FREE else G[G_DT]
        tol = G[G_PITCH_TOL]
        hmax = G[G_DT]
        t_max = G[G_TMAX]
        g = G[G_G]
        hk = G[G_HK]
        hcd0 = G[G_HCD0]
        F = np.zeros(_NF * LANES)  # flat: row k of lane l at k * LANES + l
        L = np.zeros(_NIL * LANES, np.int64)
        # the general path's gust ring buffers (row LANES: zeros, for its calm lanes)
        if GENERAL:
            gbuf = np.zeros((LANES + 1, GUST_BUF, 2))
        else:
            gbuf = np.empty((LANES + 1, 1, 2))
        gst = np.zeros((LANES, 8))
        rngs = np.zeros((LANES, 4), np.uint64)
        nbuf = np.zeros(LANES, np.int64)
        # the free lanes' gust source for the Dormand-Prince stages (calm: never read)
        calm_gs = (1.0, 0, gbuf, nbuf, gust_table, rngs, gst, _NO_Z)
        # the chunk's column block: every row's stream and first gust points. The turbulent
        # path generates each row's estimated points (_gust_plan), its lanes read them in
        # place, and cap bounds the points a row may have before the path gives up; the
        # general path takes point 0 and the stream state into its lanes' ring buffers.
        U = np.empty(GC_NU * COLS, np.uint64)
        Fv = np.empty(GC_NF * COLS)
        ncol = np.ones(COLS, np.int64)  # points generated, by column
        cols = np.arange(lo, lo + COLS)  # the row of each column
        colof = np.arange(COLS)  # the column of each row
        cap = 1
        # the aircraft's plunge (theory §4.5) on the turbulent path: its points beside the gusts'
        plunge = TURB and G[G_PLUNGE] != 0.0
        if TURB:
            cap = _gust_cap(P, I, gust_table, lo, hi, t_max, slack, plunge)
            _gust_plan(P, I, gust_table, lo, hi, t_max, cap, ncol, cols, colof, plunge)
        cg = np.empty(2 * cap * COLS if GENERAL or TURB else 0)
        cp = np.empty(2 * cap * COLS if plunge else 0)
        w0s = np.empty(2 * COLS if plunge else 0)
        if GENERAL or TURB:
            _chunk_block(I, gust_table, seed_words, cols, hi - lo, U, Fv, cg, ncol, w0s)
        if plunge:
            _plunge_block(
                P, I, seed_words, (cols, hi - lo, ncol, cg, cp), w0s, gust_table,
                (np.zeros(N_SPAWN + 1, np.uint32), np.zeros(4, np.uint64), rngs[0]),
            )  # fmt: skip
        capf = float(cap)
        nxt = _lane_next(I, lo, hi, ROUTE)
        nact = 0
        src = (P, I, G, lo, gust_table)
        blk = (U, Fv, cg, colof, ncol, cp)
        lgs = (rngs, gst, gbuf, nbuf)
        kind = (FREE, DP, GENERAL, TURB, plunge)
        rates = ((g, hk, hcd0), (tb, tcl, tcd), calm_gs)
        for l in range(LANES):
            if nxt < hi:
                if not _lane_take(F, L, l, nxt, src, blk, lgs, kind, rates):
                    return 1  # (the wing beyond its column's points)
                nxt = _lane_next(I, nxt + 1, hi, ROUTE)
            else:
                _lane_idle(F, L, l)
            nact += L[_ACTIVE * LANES + l]
        hs, gf = _horseshoe_of(G)  # (the flow field's geometry, read once)
        steps = 0
        while nact > 0:
            steps += 1
            if TURB:
                # gust points for the whole step, up to a bound on its earth-x advance
                need, over = _turb_bounds(F, nl, slack, capf, plunge)
                if over > 0.0:
                    return steps  # (a row would need points beyond the block)
                if need > 0.0:
                    _lanes_extend(F, L, Fv, U, cg, ncol, cp)
                _lanes_window(F, L, cg)
                if plunge:
                    _lanes_door(F, L, nl, cg, cp)
                miss = 0
                for l in range(nl):
                    px, pz, vx, vz, t, V = _lane_state(F, l)
                    kk = F[_KK * LANES + l]
                    cl = F[_CL * LANES + l]
                    cd = F[_CD * LANES + l]
                    h = F[_H * LANES + l]
                    dxg = F[_GDX * LANES + l]
                    kb = F[_KB * LANES + l]
                    # stage 1 is in window cell 0 by the window's construction
                    door = (V, F[_VD0 * LANES + l], F[_VDM * LANES + l], F[_VD1 * LANES + l])
                    p1x, p1z, v1x, v1z, jmin, jmax = _lane_step(
                        (px, pz, vx, vz), t, h, door, (kk, cl, cd), (g, hk, hcd0), (tb, tcl, tcd),
                        True, _lane_window(F, l, dxg, kb), FLOW, _lane_flow(F, l, hs, gf, G),
                    )  # fmt: skip
                    miss += (
                        (jmin < 0.0)
                        | (jmax > _WIN - 2.0)
                        | (kb + jmax + 1.0 >= F[_NBF * LANES + l])
                    )
                    _lane_close_step(
                        F, l, (px, pz, vx, vz), (p1x, p1z, v1x, v1z), t, h,
                        (V, door[1], door[3], F[_DZ1 * LANES + l]), t_max, dt, True,
                    )  # fmt: skip
                if miss > 0:
                    return steps
            elif FREE and DP:
                for l in range(nl):
                    px, pz, vx, vz, t, V = _lane_state(F, l)
                    h = F[_H * LANES + l]
                    th = F[_TH * LANES + l]
                    q = F[_Q * LANES + l]
                    c0 = F[_CTH * LANES + l]
                    s0 = F[_STH * LANES + l]
                    a1x = F[_A1X * LANES + l]
                    a1z = F[_A1Z * LANES + l]
                    qd1 = F[_QD1 * LANES + l]
                    p1x, p1z, v1x, v1z, th1, q1, c1, s1, dth, a7x, a7z, qd7, num, den, _f = _free_dp_step(
                        (px, pz, vx, vz, th, q, c0, s0), (a1x, a1z, qd1), (t, h, tol),
                        (V, F[_KK * LANES + l], g, hk, hcd0), MODE_HOERNER, (tb, tcl, tcd),
                        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
                         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
                        (False, tb, tcl), False, calm_gs, FLOW_NONE, None,
                    )  # fmt: skip
                    acc = (not (num > den)) | (h <= _H_MIN)
                    hn = _dp_next(h, num, den, (F[_REJ * LANES + l] != 0.0) | (not acc), hmax)
                    F[_OTH * LANES + l] = th
                    F[_OQ * LANES + l] = q
                    F[_TH * LANES + l] = th1 if acc else th
                    F[_Q * LANES + l] = q1 if acc else q
                    F[_CTH * LANES + l] = c1 if acc else c0
                    F[_STH * LANES + l] = s1 if acc else s0
                    F[_DTH * LANES + l] = dth if acc else 0.0
                    F[_A1X * LANES + l] = a7x if acc else a1x
                    F[_A1Z * LANES + l] = a7z if acc else a1z
                    F[_QD1 * LANES + l] = qd7 if acc else qd1
                    F[_REJ * LANES + l] = 0.0 if acc else 1.0
                    _lane_close_step(
                        F,
                        l,
                        (px, pz, vx, vz),
                        (p1x, p1z, v1x, v1z),
                        t,
                        h,
                        _door_ends(t, h, V),
                        t_max,
                        hn,
                        acc,
                    )
                    # the closest end point moved to this step's end exactly when its time did
                    tn = t + h
                    bth = F[_BTH * LANES + l]
                    F[_BTH * LANES + l] = th1 if acc & (F[_TBEST * LANES + l] == tn) else bth
            elif FREE:
                for l in range(nl):
                    px, pz, vx, vz, t, V = _lane_state(F, l)
                    h = F[_H * LANES + l]
                    th = F[_TH * LANES + l]
                    p1x, p1z, v1x, v1z, th1, q1, c1, s1, dth = _lane_free_step(
                        (px, pz, vx, vz),
                        (th, F[_Q * LANES + l], F[_CTH * LANES + l], F[_STH * LANES + l]),
                        h, h / 6.0, V, F[_KK * LANES + l], (g, hk, hcd0),
                        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
                         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
                        (tb, tcl, tcd),
                    )  # fmt: skip
                    F[_OTH * LANES + l] = th
                    F[_OQ * LANES + l] = F[_Q * LANES + l]
                    F[_TH * LANES + l] = th1
                    F[_Q * LANES + l] = q1
                    F[_CTH * LANES + l] = c1
                    F[_STH * LANES + l] = s1
                    F[_DTH * LANES + l] = dth
                    _lane_close_step(
                        F,
                        l,
                        (px, pz, vx, vz),
                        (p1x, p1z, v1x, v1z),
                        t,
                        h,
                        _door_ends(t, h, V),
                        t_max,
                        dt,
                        True,
                    )
                    # the closest end point moved to this step's end exactly when its time did
                    tn = t + h
                    bth = F[_BTH * LANES + l]
                    F[_BTH * LANES + l] = th1 if F[_TBEST * LANES + l] == tn else bth
            elif not GENERAL:
                for l in range(nl):
                    px, pz, vx, vz, t, V = _lane_state(F, l)
                    kk = F[_KK * LANES + l]
                    cl = F[_CL * LANES + l]
                    cd = F[_CD * LANES + l]
                    h = F[_H * LANES + l]
                    fl = _lane_flow(F, l, hs, gf, G)  # (read only with a FLOW model)
                    p1x, p1z, v1x, v1z, _jmin, _jmax = _lane_step(
                        (px, pz, vx, vz), t, h, _door_rk(t, h, V), (kk, cl, cd), (g, hk, hcd0),
                        (tb, tcl, tcd), False,
                        (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), FLOW, fl,
                    )  # fmt: skip
                    _lane_close_step(
                        F,
                        l,
                        (px, pz, vx, vz),
                        (p1x, p1z, v1x, v1z),
                        t,
                        h,
                        _door_ends(t, h, V),
                        t_max,
                        dt,
                        True,
                    )
            else:
                # one lane loop per RK stage, the gust points generated stage by stage (the
                # stage a constant at each call: its branches fold, the loops vectorise)
                _lane_gusts(F, L, 0, nl, gust_table, gbuf, nbuf, gst, rngs)
                _general_stage(F, L, 0, nl, g, hk, hcd0, tb, tcl, tcd)
                _lane_gusts(F, L, 1, nl, gust_table, gbuf, nbuf, gst, rngs)
                _general_stage(F, L, 1, nl, g, hk, hcd0, tb, tcl, tcd)
                _lane_gusts(F, L, 2, nl, gust_table, gbuf, nbuf, gst, rngs)
                _general_stage(F, L, 2, nl, g, hk, hcd0, tb, tcl, tcd)
                _lane_gusts(F, L, 3, nl, gust_table, gbuf, nbuf, gst, rngs)
                _general_stage(F, L, 3, nl, g, hk, hcd0, tb, tcl, tcd)
                for l in range(nl):
                    px = F[_PX * LANES + l]
                    pz = F[_PZ * LANES + l]
                    vx = F[_VX * LANES + l]
                    vz = F[_VZ * LANES + l]
                    h6 = F[_H * LANES + l] / 6.0
                    _lane_close_step(
                        F, l, (px, pz, vx, vz),
                        (px + h6 * F[_SKX * LANES + l], pz + h6 * F[_SKZ * LANES + l],
                         vx + h6 * F[_SAX * LANES + l], vz + h6 * F[_SAZ * LANES + l]),
                        F[_T * LANES + l], F[_H * LANES + l],
                        _door_ends(F[_T * LANES + l], F[_H * LANES + l], F[_V * LANES + l]),
                        t_max, dt, True,
                    )  # fmt: skip
            # --- rare, scalar: refinement inside the step, end of trajectory, lane refill ---
            for l in range(LANES):
                if L[_ACTIVE * LANES + l] == 0:
                    continue
                if FREE and abs(F[_DTH * LANES + l]) > _TURN_MAX:  # (as run_one)
                    F[_CTH * LANES + l] = math.cos(F[_TH * LANES + l])
                    F[_STH * LANES + l] = math.sin(F[_TH * LANES + l])
                if F[_REF * LANES + l] != 0.0:
                    _lane_refine(F, L, l, (FREE, plunge), cg, cp)
                if F[_DONE * LANES + l] != 0.0:
                    _lane_finish(F, L, l, out, flags, P)
                    if FREE:
                        out[O_THETA, L[_ROW * LANES + l]] = F[_BTH * LANES + l]
                    if nxt < hi:
                        if not _lane_take(F, L, l, nxt, src, blk, lgs, kind, rates):
                            return steps
                        nxt = _lane_next(I, nxt + 1, hi, ROUTE)
                    else:
                        _lane_idle(F, L, l)
                    nact += L[_ACTIVE * LANES + l] - 1
        return 0

    # each variant under its own name. numba names a compiled function's machine code by its
    # module, qualified name and a per-process compilation count. Variants sharing the closure's
    # name could be cached, in two processes, under one symbol with two bodies, and a process
    # that loads both then runs one body for both (the free RK4 lanes ran the plain lanes' code
    # after one order of cached compilations)
    # (the names of the module attributes below)
    if FREE:
        name = "_lanes_free" if DP else "_lanes_free_rk4"
    else:
        name = "_lanes_turb" if TURB else "_lanes_general" if GENERAL else "_lanes_plain"
        name += "" if FLOW == FLOW_NONE else "_flow"
    _lanes.__name__ = _lanes.__qualname__ = name
    return njit(cache=True, error_model="numpy")(_lanes)


#: rows [lo, hi) when every row is mode 0 without turbulence
_lanes_plain = _lanes_variant(False, False)
#: calm rows [lo, hi) of mode 0 with the aircraft's flow field, the horseshoe vortex
_lanes_plain_flow = _lanes_variant(False, False, FLOW=FLOW_HORSESHOE)
#: rows [lo, hi) when every row is mode 0, turbulent or not
_lanes_turb = _lanes_variant(True, False)
#: the same with the aircraft's flow field, the horseshoe vortex
_lanes_turb_flow = _lanes_variant(True, False, FLOW=FLOW_HORSESHOE)
#: rows [lo, hi) with modes 0/1 and turbulence per lane
_lanes_general = _lanes_variant(False, True)
#: calm rows [lo, hi) of Hoerner's model with the attitude free, on adaptive steps
_lanes_free = _lanes_variant(False, False, True, True)
#: the same on RK4's fixed steps (pitch_method rk4)
_lanes_free_rk4 = _lanes_variant(False, False, True, False)
