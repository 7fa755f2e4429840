"""The lanes' steps: one RK4 or Dormand-Prince step of each kind of lane (theory §4.3).

:func:`_lane_step` (the attitude held, constant coefficients, calm or from a gust window),
:func:`_lane_free_step` (RK4, free attitude), the general path's :func:`_general_stage` per
stage, and the first rates of the adaptive free step (:func:`_lane_free_rates`), each on
:mod:`stochsep.core.physics`'s right-hand sides and :mod:`stochsep.core.integrators`' stage
arithmetic; the lanes' state rows are :mod:`stochsep.core.lane_steps`'.
"""

from __future__ import annotations

from numba import njit

from stochsep.core.air import _with_flow
from stochsep.core.integrators import (
    _dp_stage,
    _rk4_acc,
    _rk4_sum,
    _stage,
    _stage_x,
    _turn,
)
from stochsep.core.lane_steps import (
    _A1X,
    _A1Z,
    _CD,
    _CL,
    _CMQ,
    _CSD,
    _CTH,
    _DL,
    _H,
    _KK,
    _KM,
    _LH,
    _MODE,
    _MUNK,
    _PAX,
    _PAZ,
    _PKX,
    _PX,
    _PZ,
    _Q,
    _QD1,
    _REJ,
    _SAX,
    _SAZ,
    _SKX,
    _SKZ,
    _STH,
    _UG,
    _V,
    _VX,
    _VZ,
    _WG,
    LANES,
    _win_gust,
)
from stochsep.core.layout import (
    FLOW_NONE,
    MODE_HOERNER,
)
from stochsep.core.physics import (
    _free_rhs,
    _rhs,
)


@njit(cache=True, inline="always", error_model="numpy")
def _lane_stage(x0, v0, ch, k, a, gust, ar, gusty, win, flow, fl):
    """RK4 stage 2-4 of :func:`_lane_step`: velocity v + ch a_prev, the air at its point, accel.

    ``x0`` = (px, pz, t, V): the step's start (door-relative position, m; time, s) and the
    airspeed (m/s); ``v0`` = (vx, vz) the step's start velocity; ``a`` = (ax, az) the previous
    stage's acceleration and ``k`` = (kx, kz) its position rates; ``gust`` = (ug, wg) the
    previous stage's gust (m/s); ``ar`` = (coef, env, tab) as :func:`_rhs`'s; ``flow``, ``fl``
    the flow field's model and record (:func:`stochsep.core.air._with_flow`). Returns the
    stage's velocity
    (m/s), acceleration (m/s^2), the gust (m/s; ``gust`` unchanged when not ``gusty``) and its
    window cell j (0 when not ``gusty``).
    """
    px, pz, t, V = x0
    vsx = _stage(v0[0], ch, a[0])
    vsz = _stage(v0[1], ch, a[1])
    ug, wg = gust
    j = 0.0
    if gusty:
        j, ug, wg = _win_gust(_stage_x(px, t, V, ch, k[0]), win)
    ux, uz = _with_flow(_stage(px, ch, k[0]), _stage(pz, ch, k[1]), ug, wg, flow, fl)
    a_x, a_z, _sa, _ca, _cl, _cd, _wn, _f = _rhs(
        vsx, vsz, ux, uz, ar[0], (False, 0.0, 0.0), MODE_HOERNER, ar[1], ar[2]
    )
    return vsx, vsz, a_x, a_z, ug, wg, j


@njit(cache=True, inline="always", error_model="numpy")
def _lane_step(y, t, h, door, coef, env, tab, gusty, win, flow, fl):
    """One RK4 step of a constant-coefficient lane: :func:`run_one`'s stages, straight-line.

    ``y`` = (px, pz, vx, vz): the door-relative position (m) and earth velocity (m/s) at the
    step's start t (s); h (s) the step; ``door`` = (V, vd0, vdm, vd1): the door's velocity, V
    forward and vertically vd0, vdm, vd1 at t, t + h/2 and t + h (m/s; the aircraft's plunge,
    :func:`stochsep.core.aircraft._door_at`, zeros without it); ``coef``, ``env``, ``tab`` as
    :func:`_rhs`. ``gusty``
    (a constant of the caller): the gusts from the lane's window ``win`` = (dxg, kb, f, u0..u7,
    w0..w7), stage 1 in window cell 0 at fraction f (:func:`_win_gust`); otherwise calm.
    ``flow``, ``fl``: the aircraft's flow field's model (a constant) and record
    (:func:`stochsep.core.air._with_flow`; FLOW_NONE: none, and ``fl`` may be None).
    Returns the end state p1x, p1z, v1x, v1z and the lowest and highest window cell the stages
    used (0, 0 when calm).
    """
    px, pz, vx, vz = y
    h6 = h / 6.0
    ug = 0.0
    wg = 0.0
    if gusty:
        f = win[2]
        ug = win[3] + f * (win[4] - win[3])
        wg = win[11] + f * (win[12] - win[11])
    ux, uz = _with_flow(px, pz, ug, wg, flow, fl)
    a1x, a1z, _sa, _ca, _cl, _cd, _wn, _f = _rhs(
        vx, vz, ux, uz, coef, (False, 0.0, 0.0), MODE_HOERNER, env, tab
    )
    V, vd0, vdm, vd1 = door
    x0 = (px, pz, t, V)
    v0 = (vx, vz)
    vdx = V
    k1px = vx - vdx
    k1pz = vz - vd0
    ch = 0.5 * h
    v2x, v2z, a2x, a2z, ug, wg, j2 = _lane_stage(
        x0, v0, ch, (k1px, k1pz), (a1x, a1z), (ug, wg), (coef, env, tab), gusty, win, flow, fl
    )
    k2px = v2x - vdx
    k2pz = v2z - vdm
    v3x, v3z, a3x, a3z, ug, wg, j3 = _lane_stage(
        x0, v0, ch, (k2px, k2pz), (a2x, a2z), (ug, wg), (coef, env, tab), gusty, win, flow, fl
    )
    k3px = v3x - vdx
    k3pz = v3z - vdm
    v4x, v4z, a4x, a4z, ug, wg, j4 = _lane_stage(
        x0, v0, h, (k3px, k3pz), (a3x, a3z), (ug, wg), (coef, env, tab), gusty, win, flow, fl
    )
    k4px = v4x - vdx
    k4pz = v4z - vd1
    return (
        _rk4_sum(px, h6, k1px, k2px, k3px, k4px),
        _rk4_sum(pz, h6, k1pz, k2pz, k3pz, k4pz),
        _rk4_sum(vx, h6, a1x, a2x, a3x, a4x),
        _rk4_sum(vz, h6, a1z, a2z, a3z, a4z),
        min(min(min(0.0, j2), j3), j4),
        max(max(max(0.0, j2), j3), j4),
    )


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_stage(v0, rot0, ch, prev, kk, env, co, tab):
    """RK4 stage 2-4 of :func:`_lane_free_step` (calm, Hoerner): run_one's free stage.

    From the step's start, ``v0`` = (vx, vz) and ``rot0`` = (q, c0, s0) (c0, s0: cos and sin of
    theta), advanced by ch along the previous stage's rates ``prev`` = (pax, paz, pq, pth)
    (acceleration; q'; theta', its pitch rate). ``co``: the pitch coefficients (km, dl, munk,
    cmq0, csd, lh); ``env``, ``tab`` as :func:`_rhs`. Returns the stage's velocity, q, and its
    acceleration and q'.
    """
    vx, vz = v0
    q, c0, s0 = rot0
    pax, paz, pq, pth = prev
    vsx = _stage(vx, ch, pax)
    vsz = _stage(vz, ch, paz)
    cs, ss = _turn(c0, s0, ch * pth)
    qs = _stage(q, ch, pq)
    a_x, a_z, qd, _f = _free_rhs(
        vsx, vsz, 0.0, 0.0, (qs, ss, cs), kk, MODE_HOERNER, env, tab, co, (False, tab[0], tab[1])
    )
    return vsx, vsz, qs, a_x, a_z, qd


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_step(y, rot, h, h6, V, kk, env, co, tab):
    """One RK4 step of a calm free-attitude Hoerner lane: :func:`run_one`'s stages, straight-line.

    ``y`` = (px, pz, vx, vz) and ``rot`` = (th, q, c0, s0) at the step's start (c0, s0: cos and
    sin of theta); ``co``: the pitch coefficients, ``env``, ``tab`` (:func:`_lane_free_stage`).
    Returns the end state p1x, p1z, v1x, v1z, theta1, q1, the cos and sin of theta1 (turned on
    from c0, s0 by the step's change of theta) and that change.
    """
    px, pz, vx, vz = y
    th, q, c0, s0 = rot
    a1x, a1z, qd1, _f = _free_rhs(
        vx, vz, 0.0, 0.0, (q, s0, c0), kk, MODE_HOERNER, env, tab, co, (False, tab[0], tab[1])
    )
    ch = 0.5 * h
    v0 = (vx, vz)
    rot0 = (q, c0, s0)
    v2x, v2z, q2, a2x, a2z, qd2 = _lane_free_stage(
        v0, rot0, ch, (a1x, a1z, qd1, q), kk, env, co, tab
    )
    v3x, v3z, q3, a3x, a3z, qd3 = _lane_free_stage(
        v0, rot0, ch, (a2x, a2z, qd2, q2), kk, env, co, tab
    )
    v4x, v4z, q4, a4x, a4z, qd4 = _lane_free_stage(
        v0, rot0, h, (a3x, a3z, qd3, q3), kk, env, co, tab
    )
    dth = h6 * (q + 2.0 * q2 + 2.0 * q3 + q4)  # (_rk4_sum's increment)
    c1, s1 = _turn(c0, s0, dth)
    return (
        _rk4_sum(px, h6, vx - V, v2x - V, v3x - V, v4x - V),
        _rk4_sum(pz, h6, vz, v2z, v3z, v4z),
        _rk4_sum(vx, h6, a1x, a2x, a3x, a4x),
        _rk4_sum(vz, h6, a1z, a2z, a3z, a4z),
        th + dth,
        _rk4_sum(q, h6, qd1, qd2, qd3, qd4),
        c1,
        s1,
        dth,
    )


@njit(cache=True, inline="always", error_model="numpy")
def _general_stage(F, L, s, nl, g, hk, hcd0, tb, tcl, tcd):
    """RK4 stage s (0-3) of the general path's lanes, their gusts at the stage in F[_UG, _WG].

    Stage s starts from the step's state advanced by ch = 0, h/2, h/2, h along the previous
    stage's acceleration; it leaves its own acceleration and x rate for the next stage and
    adds its rates to the running RK4 sums (:func:`_rk4_acc`).
    """
    for l in range(nl):
        vx = F[_VX * LANES + l]
        vz = F[_VZ * LANES + l]
        h = F[_H * LANES + l]
        ch = h if s == 3 else 0.5 * h
        pax = F[_PAX * LANES + l]
        paz = F[_PAZ * LANES + l]
        vsx = vx if s == 0 else _stage(vx, ch, pax)
        vsz = vz if s == 0 else _stage(vz, ch, paz)
        a_x, a_z, _sa, _ca, _cl, _cd, _wn, _f = _rhs(
            vsx, vsz, F[_UG * LANES + l], F[_WG * LANES + l],
            (F[_KK * LANES + l], F[_CL * LANES + l], F[_CD * LANES + l]),
            (L[_MODE * LANES + l] != 0, F[_STH * LANES + l], F[_CTH * LANES + l]),
            MODE_HOERNER, (g, hk, hcd0), (tb, tcl, tcd),
        )  # fmt: skip
        kx = vsx - F[_V * LANES + l]
        F[_PAX * LANES + l] = a_x
        F[_PAZ * LANES + l] = a_z
        F[_PKX * LANES + l] = kx
        F[_SKX * LANES + l] = _rk4_acc(F[_SKX * LANES + l], s, kx)
        F[_SKZ * LANES + l] = _rk4_acc(F[_SKZ * LANES + l], s, vsz)
        F[_SAX * LANES + l] = _rk4_acc(F[_SAX * LANES + l], s, a_x)
        F[_SAZ * LANES + l] = _rk4_acc(F[_SAZ * LANES + l], s, a_z)


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_rates(F, l, env, tab, gs):
    """The rates at lane l's loaded state: the adaptive free step's first (first same as last).

    ``env`` = (g, hk, hcd0) and ``tab`` as :func:`_rhs`; ``gs`` the (calm) gust source of
    :func:`_dp_stage`.
    """
    g, hk, hcd0 = env
    _v, _w, _q, _c, _s, a1x, a1z, qd1, _f = _dp_stage(
        (F[_PX * LANES + l], F[_PZ * LANES + l], F[_VX * LANES + l], F[_VZ * LANES + l],
         F[_Q * LANES + l], F[_CTH * LANES + l], F[_STH * LANES + l], 0.0),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (F[_V * LANES + l], F[_KK * LANES + l], g, hk, hcd0),
        MODE_HOERNER, tab,
        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
        (False, tab[0], tab[1]), False, gs, FLOW_NONE, None,
    )  # fmt: skip
    F[_A1X * LANES + l] = a1x
    F[_A1Z * LANES + l] = a1z
    F[_QD1 * LANES + l] = qd1
    F[_REJ * LANES + l] = 0.0
