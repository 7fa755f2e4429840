"""The integrators (theory §4.3): classical RK4's stage arithmetic and Dormand-Prince 5(4).

RK4: a stage's state :func:`_stage` and earth x :func:`_stage_x`, the combination
:func:`_rk4_sum` / :func:`_rk4_acc`, and the attitude's turn :func:`_turn` (a stage's cos and
sin of theta without libm). Dormand-Prince 5(4), the pair of scipy's RK45, for a free
attitude: the tableau, a stage :func:`_dp_stage`, the lanes' straight-line step
:func:`_free_dp_step` (the reference kernel loops over the same tableau), the error norm
:func:`_dp_err` and the step controller :func:`_dp_next`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import (
    _air_at,
)
from stochsep.core.aircraft import _door
from stochsep.core.physics import (
    _free_rhs,
)


@njit(cache=True, inline="always", error_model="numpy")
def _stage(y, ch, dy):
    """An RK4 stage's state: y + ch dy (ch = h/2 or h; the same arithmetic for every state)."""
    return y + ch * dy


#: a free attitude's cos and sin are taken from libm again after a step that turns it by more
#: than this (rad): the Taylor turn of :func:`_turn` is within 3e-13 up to here
_TURN_MAX = 0.25


@njit(cache=True, inline="always", error_model="numpy")
def _turn(c0, s0, d):
    """The cos and sin of theta0 + d (rad) from c0, s0 = cos, sin of theta0: a stage's attitude.

    The rotation by d with cos d and sin d from their Taylor polynomials to d^8 and d^9, in
    Estrin's form (error below 3e-10 for |d| <= 0.5 rad, 3e-14 for |d| <= 0.2 rad; d is a
    stage's change of theta from its step's start, or a whole step's), so that the lanes' step
    loop holds no libm call and vectorises; d = 0 turns by nothing, exactly.
    """
    d2 = d * d
    d4 = d2 * d2
    # Estrin's scheme: the terms in pairs, six operations deep where Horner's form is nine
    cd = (1.0 - 0.5 * d2) + d4 * ((1.0 / 24.0 - (1.0 / 720.0) * d2) + d4 * (1.0 / 40320.0))
    sd = d * (
        (1.0 - (1.0 / 6.0) * d2)
        + d4 * ((1.0 / 120.0 - (1.0 / 5040.0) * d2) + d4 * (1.0 / 362880.0))
    )
    return c0 * cd - s0 * sd, s0 * cd + c0 * sd


@njit(cache=True, inline="always", error_model="numpy")
def _stage_x(px, t, V, ch, kx):
    """Earth x (m) of the store at an RK4 stage (door-relative px; the door from :func:`_door`)."""
    return _stage(px, ch, kx) + _door(t + ch, V)[0]


@njit(cache=True, inline="always", error_model="numpy")
def _rk4_sum(y, h6, k1, k2, k3, k4):
    """The RK4 combination y + h/6 (k1 + 2 k2 + 2 k3 + k4), in this order."""
    return y + h6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit(cache=True, inline="always", error_model="numpy")
def _rk4_acc(acc, s, k):
    """Running RK4 sum after stage s (0-3) of k: k1, then + 2 k2, + 2 k3, + k4.

    The same additions in the same order as :func:`_rk4_sum` (1.0 * k is k exactly).
    """
    return k if s == 0 else acc + (1.0 if s == 3 else 2.0) * k


#: Dormand-Prince 5(4) (Dormand & Prince 1980, the pair of scipy's RK45): stage nodes c_i and
#: coefficients a_ij, the fifth-order weights b_i (b_2 = 0; the seventh stage is the end point,
#: first-same-as-last) and the error weights e_i = b_i - b^_i (e_2 = 0)
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0
_A64, _A65 = 49.0 / 176.0, -5103.0 / 18656.0
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4 = 71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0
_E5, _E6, _E7 = -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0
#: the same tableau as arrays, for :func:`run_one`'s loop over the stages (row i - 1: stage i's
#: node and coefficients; the last row is b, the end point's)
_DP_C = np.array([0.0, _C2, _C3, _C4, _C5, 1.0, 1.0])
_DP_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [_A21, 0.0, 0.0, 0.0, 0.0, 0.0],
        [_A31, _A32, 0.0, 0.0, 0.0, 0.0],
        [_A41, _A42, _A43, 0.0, 0.0, 0.0],
        [_A51, _A52, _A53, _A54, 0.0, 0.0],
        [_A61, _A62, _A63, _A64, _A65, 0.0],
        [_B1, 0.0, _B3, _B4, _B5, _B6],
    ]
)
_DP_E = np.array([_E1, 0.0, _E3, _E4, _E5, _E6, _E7])


#: the adaptive step's controller: bounds on a step's change, its safety factor, and the step
#: (s) below which a step is taken whatever its error estimate
_FAC_MIN = 0.2
_FAC_MAX = 10.0
_SAFETY = 0.9
_H_MIN = 1e-6


@njit(cache=True, inline="always", error_model="numpy")
def _dp_stage(y, inc, ae, cmode, tab, co, cmtab, gusty, gs, flow, fl):
    """A Dormand-Prince stage of a free attitude at t + ch, from the step's start.

    The start advanced by the stage's increments (dx, dz of the door-relative position, for the
    air at the stage; dvx, dvz, dq; dth of theta, the cos and sin turned by :func:`_turn`).

    The arguments travel in records (tuples; a call of more than 30 arguments is compiled as a
    call with ``*args``, which numba's inliner refuses): y = (px, pz, vx, vz, q, c0, s0, t) of
    the step's start, inc = (ch, dx, dz, dvx, dvz, dq, dth), ae = (V, kk, g, hk, hcd0), tab and
    cmtab the aerodynamic and C_m tables (:func:`_rhs`, :func:`_pitch_rhs`), co = (km, dl,
    munk, cmq0, csd, lh), and the gust source gs = (dxg, row, bufs, nbuf, gust_table, rngs,
    gst, Z) of :func:`_gust_at`, read only with ``gusty`` (the gust at the stage's earth x; an
    argument of its own, so that a literal False prunes the branch and ``gs`` need not type
    there), and the flow field's model ``flow`` and record ``fl``
    (:func:`stochsep.core.air._with_flow`).
    Returns the stage's velocity (m/s), q (rad/s), cos and sin of theta,
    acceleration (m/s^2), q' (rad/s^2) and flag (:func:`_free_rhs`).
    """
    px, pz, vx, vz, q, c0, s0, t = y
    ch, dx, dz, dvx, dvz, dq, dth = inc
    V, kk, g, hk, hcd0 = ae
    vsx = vx + dvx
    vsz = vz + dvz
    qs = q + dq
    cs, ss = _turn(c0, s0, dth)
    pxs = px + dx
    ug, wg = _air_at(pxs, pz + dz, pxs + _door(t + ch, V)[0], gusty, gs, flow, fl)
    a_x, a_z, qd, f = _free_rhs(
        vsx, vsz, ug, wg, (qs, ss, cs), kk, cmode, (g, hk, hcd0), tab, co, cmtab
    )
    return vsx, vsz, qs, cs, ss, a_x, a_z, qd, f


@njit(cache=True, inline="always", error_model="numpy")
def _dp_err(e, y0, y1, tol):
    """The squared RMS error estimate of a step as a ratio num / den, with no division.

    scipy's RK45 norm: err^2 = mean over the six states of (e_i / s_i)^2 on the scales s_i =
    tol (1 + max(|y0_i|, |y1_i|)), written over the common denominator den = 6 prod s_j^2 as
    num = sum e_i^2 prod_(j != i) s_j^2 (the step is accepted when num <= den; the controller
    takes the one division, :func:`_dp_next`). The divisions of the plain form would all lie on
    the chain from one step to the next. With tol >= 1e-12 (the config's floor) and the states'
    magnitudes, den lies far inside the float range. e, y0, y1: tuples of the six states'
    error estimates, start and end values.
    """
    s0 = tol + tol * max(abs(y0[0]), abs(y1[0]))
    s1 = tol + tol * max(abs(y0[1]), abs(y1[1]))
    s2 = tol + tol * max(abs(y0[2]), abs(y1[2]))
    s3 = tol + tol * max(abs(y0[3]), abs(y1[3]))
    s4 = tol + tol * max(abs(y0[4]), abs(y1[4]))
    s5 = tol + tol * max(abs(y0[5]), abs(y1[5]))
    a0 = s0 * s0
    a1 = s1 * s1
    a2 = s2 * s2
    a3 = s3 * s3
    a4 = s4 * s4
    a5 = s5 * s5
    p01 = a0 * a1
    p23 = a2 * a3
    p45 = a4 * a5
    num = (
        (e[0] * e[0]) * (a1 * (p23 * p45))
        + (e[1] * e[1]) * (a0 * (p23 * p45))
        + (e[2] * e[2]) * (a3 * (p01 * p45))
        + (e[3] * e[3]) * (a2 * (p01 * p45))
        + (e[4] * e[4]) * (a5 * (p01 * p23))
        + (e[5] * e[5]) * (a4 * (p01 * p23))
    )
    return num, 6.0 * (p01 * (p23 * p45))


@njit(cache=True, inline="always", error_model="numpy")
def _free_dp_step(y, k1, step, ae, cmode, tab, co, cmtab, gusty, gs, flow, fl):
    """One Dormand-Prince 5(4) step of h seconds of a free attitude, from (p, v, theta, q).

    The rates at the step's start (a1x, a1z, qd1) are the previous step's last stage (FSAL).
    The free lanes call it (``gusty`` False); :func:`run_one` takes the same arithmetic as a
    loop over the stages (the coefficients of ``_DP_A`` and ``_DP_E`` times h, the sums in
    this order, without the zero terms), so that it compiles one stage, and the lanes' bitwise
    test holds the two equal.
    Returns the fifth-order end state p1x, p1z, v1x, v1z, theta1, q1, the cos and sin of
    theta1 (turned from c0, s0 by the step's change of theta), that change, the rates at the
    end (a7x, a7z, qd7), the squared RMS of the error estimate over the six states on the
    scales tol (1 + |y|) as num, den (:func:`_dp_err`; the step is accepted when num <= den),
    and the stages' flags.
    y = (px, pz, vx, vz, theta, q, c0, s0), k1 = (a1x, a1z, qd1), step = (t, h, tol): the
    step's start (s), length (s) and tolerance; ae, tab, co, cmtab, gusty, gs, flow and fl as
    :func:`_dp_stage`'s.
    """
    px, pz, vx, vz, th, q, c0, s0 = y
    a1x, a1z, qd1 = k1
    t, h, tol = step
    V = ae[0]
    y0 = (px, pz, vx, vz, q, c0, s0, t)
    # the tableau times h, once a step: off the chain from one stage to the next
    b21 = h * _A21
    b31, b32 = h * _A31, h * _A32
    b41, b42, b43 = h * _A41, h * _A42, h * _A43
    b51, b52, b53, b54 = h * _A51, h * _A52, h * _A53, h * _A54
    b61, b62, b63, b64, b65 = h * _A61, h * _A62, h * _A63, h * _A64, h * _A65
    w1, w3, w4, w5, w6 = h * _B1, h * _B3, h * _B4, h * _B5, h * _B6
    e1, e3, e4, e5, e6, e7 = h * _E1, h * _E3, h * _E4, h * _E5, h * _E6, h * _E7
    k1x = vx - V
    v2x, v2z, q2, _c, _s, a2x, a2z, qd2, f2 = _dp_stage(
        y0, (
            _C2 * h,
            b21 * k1x,
            b21 * vz,
            b21 * a1x,
            b21 * a1z,
            b21 * qd1,
            b21 * q,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    k2x = v2x - V
    v3x, v3z, q3, _c, _s, a3x, a3z, qd3, f3 = _dp_stage(
        y0, (
            _C3 * h,
            b31 * k1x + b32 * k2x,
            b31 * vz + b32 * v2z,
            b31 * a1x + b32 * a2x,
            b31 * a1z + b32 * a2z,
            b31 * qd1 + b32 * qd2,
            b31 * q + b32 * q2,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    k3x = v3x - V
    v4x, v4z, q4, _c, _s, a4x, a4z, qd4, f4 = _dp_stage(
        y0, (
            _C4 * h,
            b41 * k1x + b42 * k2x + b43 * k3x,
            b41 * vz + b42 * v2z + b43 * v3z,
            b41 * a1x + b42 * a2x + b43 * a3x,
            b41 * a1z + b42 * a2z + b43 * a3z,
            b41 * qd1 + b42 * qd2 + b43 * qd3,
            b41 * q + b42 * q2 + b43 * q3,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    k4x = v4x - V
    v5x, v5z, q5, _c, _s, a5x, a5z, qd5, f5 = _dp_stage(
        y0, (
            _C5 * h,
            b51 * k1x + b52 * k2x + b53 * k3x + b54 * k4x,
            b51 * vz + b52 * v2z + b53 * v3z + b54 * v4z,
            b51 * a1x + b52 * a2x + b53 * a3x + b54 * a4x,
            b51 * a1z + b52 * a2z + b53 * a3z + b54 * a4z,
            b51 * qd1 + b52 * qd2 + b53 * qd3 + b54 * qd4,
            b51 * q + b52 * q2 + b53 * q3 + b54 * q4,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    k5x = v5x - V
    v6x, v6z, q6, _c, _s, a6x, a6z, qd6, f6 = _dp_stage(
        y0, (
            h,
            b61 * k1x + b62 * k2x + b63 * k3x + b64 * k4x + b65 * k5x,
            b61 * vz + b62 * v2z + b63 * v3z + b64 * v4z + b65 * v5z,
            b61 * a1x + b62 * a2x + b63 * a3x + b64 * a4x + b65 * a5x,
            b61 * a1z + b62 * a2z + b63 * a3z + b64 * a4z + b65 * a5z,
            b61 * qd1 + b62 * qd2 + b63 * qd3 + b64 * qd4 + b65 * qd5,
            b61 * q + b62 * q2 + b63 * q3 + b64 * q4 + b65 * q5,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    k6x = v6x - V
    dx = w1 * k1x + w3 * k3x + w4 * k4x + w5 * k5x + w6 * k6x
    dz = w1 * vz + w3 * v3z + w4 * v4z + w5 * v5z + w6 * v6z
    dth = w1 * q + w3 * q3 + w4 * q4 + w5 * q5 + w6 * q6
    v7x, v7z, q7, c7, s7, a7x, a7z, qd7, f7 = _dp_stage(
        y0, (
            h,
            dx,
            dz,
            w1 * a1x + w3 * a3x + w4 * a4x + w5 * a5x + w6 * a6x,
            w1 * a1z + w3 * a3z + w4 * a4z + w5 * a5z + w6 * a6z,
            w1 * qd1 + w3 * qd3 + w4 * qd4 + w5 * qd5 + w6 * qd6,
            dth,
        ), ae, cmode, tab, co, cmtab, gusty, gs, flow, fl,
    )  # fmt: skip
    p1x = px + dx
    p1z = pz + dz
    th1 = th + dth
    num, den = _dp_err(
        (
            e1 * k1x + e3 * k3x + e4 * k4x + e5 * k5x + e6 * k6x + e7 * (v7x - V),
            e1 * vz + e3 * v3z + e4 * v4z + e5 * v5z + e6 * v6z + e7 * v7z,
            e1 * a1x + e3 * a3x + e4 * a4x + e5 * a5x + e6 * a6x + e7 * a7x,
            e1 * a1z + e3 * a3z + e4 * a4z + e5 * a5z + e6 * a6z + e7 * a7z,
            e1 * q + e3 * q3 + e4 * q4 + e5 * q5 + e6 * q6 + e7 * q7,
            e1 * qd1 + e3 * qd3 + e4 * qd4 + e5 * qd5 + e6 * qd6 + e7 * qd7,
        ),
        (px, pz, vx, vz, th, q),
        (p1x, p1z, v7x, v7z, th1, q7),
        tol,
    )
    f = f2 | f3 | f4 | f5 | f6 | f7
    return p1x, p1z, v7x, v7z, th1, q7, c7, s7, dth, a7x, a7z, qd7, num, den, f


@njit(cache=True, inline="always", error_model="numpy")
def _dp_next(h, num, den, rejected, hmax):
    """The adaptive step's next length (s) after a step of h with error num / den (:func:`_dp_err`).

    h times 0.9 err^(-1/4) (err = sqrt(num / den); the exponent by square roots, so that the
    lanes' loop holds no libm call; 1/5 is the asymptotic choice of a fifth-order pair), within
    [0.2, 10] times h, at most 1 after a rejection (``rejected``: this step's or the one
    before), and at most hmax.
    """
    fac = _FAC_MAX if num == 0.0 else _SAFETY * math.sqrt(math.sqrt(math.sqrt(den / num)))
    fac = min(_FAC_MAX, max(_FAC_MIN, fac))
    if rejected:
        fac = min(fac, 1.0)
    return min(h * fac, hmax)
