"""Compiled trajectory kernel: a point-mass store in the vertical plane, batched over stores.

Everything here works on raw float arrays in SI units (m, s, kg, rad) and knows nothing of
files or configuration; :mod:`stochsep.engine` builds the arrays once at the boundary.

Model (MODEL.md §5, §7). Earth (air-mass) frame E, x forward, z up. The door moves at
``(V t, 0)``; the kernel integrates the store's position *relative to the door*
``p = r - (V t, 0)`` and its earth-frame velocity ``v``::

    w   = v - u_g(x_E)                       relative wind, x_E = p_x + V t
    a   = (rho S / 2m) |w| (-C_D w + C_L J w) - (0, g),     J w = (-w_z, w_x)
    p'  = v - (V, 0),   v' = a

Fixed-step classical RK4; a free attitude (MODEL.md §8a) by default on adaptive Dormand-Prince
5(4) steps instead (:func:`_free_dp_step`, G_PITCH_TOL > 0; each lane with its own step, a
rejected step retried from the same state). Between steps the relative path is the cubic Hermite interpolant of
(p, p') at the two ends (fourth-order accurate, like the integrator), and the distance to the
tail chord (a fixed segment in the door-relative frame, because the aircraft flies straight at
constant attitude) is minimised over it whenever the distance has an interior minimum in the
step (its derivative changes sign from negative to positive). That is a continuous check: a
store that crosses the tail between two steps is caught.

The arrays that cross the boundary with :mod:`stochsep.engine` are laid out by name in
:mod:`stochsep.core.layout`: the per-trajectory parameter columns ``P[:, i]`` (float64, shape
(NP, n), or (NP_FREE, n) with the pitching model's rows), the integer columns ``I[:, i]``
(shape (NI, n): aerodynamic mode, turbulence row in ``gust_table`` or -1, the four 32-bit
spawn-key words of the trajectory's random stream), the globals ``G`` and the outputs
``out[:, i]`` (shape (NOUT, n): min clearance, t_closest, x_closest, z_closest in aircraft
axes, t_end, steps, theta at the closest approach).
``flags[i]``: bit 0 impact, bit 1 angle of attack left the aerodynamic table, bit 3 it left
the C_m table (FLAG_IMPACT, FLAG_TABLE, FLAG_CM_TABLE).

Each equation is written once, as an inlined function that every variant calls: the
translation's right-hand side :func:`_rhs` (held angle, Hoerner or tabulated coefficients),
the pitch acceleration :func:`_pitch_rhs`, an RK4 stage's state :func:`_stage` and earth x
:func:`_stage_x`, and the combination :func:`_rk4_sum` / :func:`_rk4_acc`. The stage sequence
is a loop over the four stages in :func:`run_one` (the reference), one stage function called
per stage on the general lane path (:func:`_general_stage`, one lane loop per stage because
its gusts are generated stage by stage), and the straight-line :func:`_lane_step` of the plain
and turbulent lane paths (the whole step in registers, one lane loop) and
:func:`_lane_free_step` of the free-attitude lanes. The adaptive free step's stage
:func:`_dp_stage` and controller :func:`_dp_next` are shared; its stage sequence is
straight-line in the lanes (:func:`_free_dp_step`) and a loop over the tableau in
:func:`run_one`, as RK4's is. A new state is added to :func:`run_one`'s
loop and, if the lanes carry it, to those.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange

from stochsep.core.gusts import (
    GC_NF,
    GC_NU,
    GC_U,
    P_ZERO,
    draw_uw_innovations,
    gust_col_extend,
    gust_cols_fill,
    gust_cols_params,
    gust_fill_uw,
    gust_fill_uw_given,
    gust_start_uw,
    gust_start_uw_given,
)
from stochsep.core.layout import (
    G_CM_N,
    G_DT,
    G_G,
    G_HCD0,
    G_HK,
    G_PITCH_DT,
    G_PITCH_TOL,
    G_TMAX,
    I_LEVEL,
    I_MODE,
    MODE_FREE_HOERNER,
    MODE_HOERNER,
    NG,
    NI,
    NOUT,
    NP,
    NP_FREE,
    NREC,
    O_CLEARANCE,
    O_STEPS,
    O_T,
    O_T_END,
    O_THETA,
    O_X,
    O_Z,
    P_AX,
    P_AZ,
    P_BX,
    P_BZ,
    P_CD,
    P_CL,
    P_CMQ,
    P_COS_A,
    P_CS,
    P_DL,
    P_KK,
    P_KM,
    P_LH,
    P_MUNK,
    P_Q0,
    P_R,
    P_REACH,
    P_SIN_A,
    P_THETA,
    P_V,
    P_VX0,
    P_VZ0,
    P_X0,
    P_XLIM,
    P_Z0,
    R_CLEARANCE,
    R_Q,
    R_T,
    R_THETA,
    R_UG,
    R_VX,
    R_VZ,
    R_WG,
    R_X,
    R_Z,
)
from stochsep.core.rng import COLS, init_stream_into, streams_into_cols

__all__ = [
    "COLS",
    "FLAG_CM_TABLE",
    "FLAG_IMPACT",
    "FLAG_SHORT",
    "FLAG_TABLE",
    "LANES",
    "NI",
    "NOUT",
    "NP",
    "NP_FREE",
    "calm_batch",
    "draw_innovations",
    "fill_params",
    "run_batch",
    "run_batch_calm",
    "run_chunk",
    "run_one",
    "run_serial",
    "run_steered",
    "workspace",
]

FLAG_IMPACT = 1
FLAG_TABLE = 2
#: flag bit: the angle of attack left the tabulated C_m(alpha) (aero.moment.table; clamped)
FLAG_CM_TABLE = 8
#: (steered runs) the trajectory needed more gust grid points than its innovations hold
FLAG_SHORT = 4
#: gust ring-buffer length (grid points); points are generated lazily as the store advances
_GUST_BUF = 1024
_GUST_MASK = _GUST_BUF - 1


@njit(cache=True, inline="always", error_model="numpy")
def _seg_d2(px, pz, ax, az, ex, ez, iee):
    """Squared distance from point p to segment a + [0, 1] e, and a vector from it to p.

    The vector is the (unnormalised) one from the segment's nearest point to p (zero when the
    distance is zero).

    ``iee`` is 1 / |e|^2. Only the sign of the vector's dot products is used (the direction in
    which the distance changes), so it needs no normalisation, and minima of the squared distance
    are minima of the distance: the hot loop needs no sqrt and no division here.
    """
    u = ((px - ax) * ex + (pz - az) * ez) * iee
    if u < 0.0:
        u = 0.0
    elif u > 1.0:
        u = 1.0
    dx = px - (ax + u * ex)
    dz = pz - (az + u * ez)
    d2 = dx * dx + dz * dz
    if d2 > 0.0:
        return d2, dx, dz
    return 0.0, 0.0, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _pchip_eval(x, breaks, coef):
    """Evaluate a piecewise cubic (scipy PPoly layout, coef shape (4, m-1)) at x."""
    m = breaks.shape[0]
    lo = 0
    hi = m - 2
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if breaks[mid] <= x:
            lo = mid
        else:
            hi = mid - 1
    dx = x - breaks[lo]
    return ((coef[0, lo] * dx + coef[1, lo]) * dx + coef[2, lo]) * dx + coef[3, lo]


@njit(cache=True, inline="always", error_model="numpy")
def _hoerner(sa, ca, k, cd0):
    """Hoerner's crossflow C_L, C_D (Eq. 4) from sin and cos of the angle of attack.

    Takes k and cd0 = C_D0 + dC_D0 (1). :func:`stochsep.aero.hoerner_coefficients` is the numpy
    form.
    """
    a = abs(sa)
    return k * sa * a * ca, k * (a * a * a) + cd0


@njit(cache=True, inline="always", error_model="numpy")
def _table_alpha(sa, ca, breaks, bit):
    """The angle atan2(sa, ca) (rad) clamped to a table's breakpoints, and ``bit`` if clamped."""
    a = math.atan2(sa, ca)
    if a < breaks[0]:
        return breaks[0], bit
    if a > breaks[breaks.shape[0] - 1]:
        return breaks[breaks.shape[0] - 1], bit
    return a, 0


@njit(cache=True, error_model="numpy")
def _table_coefficients(sa, ca, tb, tcl, tcd):
    """C_L, C_D from the tabulated aerodynamics at alpha = atan2(sa, ca), and a range flag.

    Out of line: only the reference kernel runs tabulated rows, and the lanes' calls of
    :func:`_rhs` (with the Hoerner model, a constant) then hold no table code.
    """
    a, flag = _table_alpha(sa, ca, tb, FLAG_TABLE)
    return _pchip_eval(a, tb, tcl), _pchip_eval(a, tb, tcd), flag


@njit(cache=True, inline="always", error_model="numpy")
def _crossflow(wx, wz, wn, st, ct, kk, hk, hcd0):
    """Hoerner's aerodynamic acceleration (m/s^2) on the attitude (st, ct), in normal-force form.

    MODEL.md §5 with Eq. 4's C_L = k sin(alpha)|sin(alpha)| cos(alpha) and C_D = k|sin(alpha)|^3
    + cd0 multiplied out: with S = st wx - ct wz = |w| sin(alpha) (the crossflow) and
    C = ct wx + st wz = |w| cos(alpha), kk |w| (-C_D w + C_L w_perp) is
    -kk (k S|S| (st, -ct) + cd0 |w| w): the crossflow force normal to the axis, the parasitic
    drag along the wind. No division, and no square root before the crossflow's products (a
    shorter chain of dependent operations per RK stage than the lift/drag form).

    Returns the acceleration (ax, az) without gravity, S and C (m/s).
    """
    S = st * wx - ct * wz
    C = ct * wx + st * wz
    n = hk * S * abs(S)
    c = hcd0 * wn
    return -kk * (n * st + c * wx), kk * (n * ct - c * wz), S, C


@njit(cache=True, inline="always", error_model="numpy")
def _rhs(vx, vz, ug, wg, kk, cl, cd, held, cmode, st, ct, g, hk, hcd0, tb, tcl, tcd):
    """The translation's right-hand side: earth-frame acceleration (m/s^2) of the store.

    MODEL.md §5: a = kk |w| (-C_D w + C_L w_perp) - g e_z with the relative wind w = v - u_g.
    With ``held`` the coefficients follow the attitude (st, ct: sin, cos of theta; the angle of
    attack is theta - gamma_w): ``cmode`` MODE_HOERNER, Hoerner's crossflow model, otherwise the
    table; without it they are the row's constants ``cl``, ``cd`` (the angle of attack held).
    Every kernel variant's translation calls this one function, or, for a free attitude,
    :func:`_free_rhs`; Hoerner's model with the attitude held takes its acceleration from
    :func:`_crossflow`, as the free attitude does, so that ``free`` without a moment reduces
    to ``pitch_attitude`` exactly.

    Returns
    -------
    ax, az : float
        Acceleration (m/s^2).
    sa, ca : float
        sin and cos of the angle of attack (0, 1 when not ``held`` or |w| = 0).
    cl, cd : float
        The coefficients used.
    wn : float
        |w| (m/s).
    flag : int
        FLAG_TABLE when the angle of attack left the table (clamped), else 0.
    """
    wx = vx - ug
    wz = vz - wg
    wn = math.sqrt(wx * wx + wz * wz)
    flag = 0
    sa = 0.0
    ca = 1.0
    if held and wn > 0.0:
        cg = wx / wn
        sg = wz / wn
        sa = st * cg - ct * sg  # sin(theta - gamma)
        ca = ct * cg + st * sg  # cos(theta - gamma)
        if cmode == MODE_HOERNER:
            cl, cd = _hoerner(sa, ca, hk, hcd0)
            a_x, a_z, _S, _C = _crossflow(wx, wz, wn, st, ct, kk, hk, hcd0)
            return a_x, a_z - g, sa, ca, cl, cd, wn, flag
        cl, cd, flag = _table_coefficients(sa, ca, tb, tcl, tcd)
    f = kk * wn
    return f * (-cd * wx - cl * wz), f * (-cd * wz + cl * wx) - g, sa, ca, cl, cd, wn, flag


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
    """Earth x (m) of the store at an RK4 stage (door-relative px, the door at V t): its gusts."""
    return px + ch * kx + V * (t + ch)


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


#: gust grid points generated per refill beyond the one needed (amortises the call)
_GUST_AHEAD = 7


@njit(cache=True, error_model="numpy")
def _gust_fill(bufs, nbuf, j, kmax, gust_table, row, rngs, gst):
    """Generate gust grid points of generator j up to index kmax into its ring buffer ``bufs[j]``.

    Out of line: rare; see :func:`stochsep.core.gusts.gust_fill_uw`.
    """
    if nbuf[j] <= kmax:
        gust_fill_uw(gust_table, row, rngs, gst, bufs, j, nbuf[j] - 1, kmax, _GUST_MASK)
        nbuf[j] = kmax + 1


@njit(cache=True, error_model="numpy")
def _gust_fill_one(bufs, nbuf, kmax, gust_table, row, rngs, gst, Z):
    """:func:`_gust_fill` of run_one's generator 0, from the innovations ``Z`` when it has rows.

    Out of line: rare. ``Z`` (``float64[K, 3]``) with K = 0 selects the seeded stream.
    """
    if Z.shape[0] == 0:
        # (generator 0 as a run-time int64: a literal 0 compiles a second specialisation of
        # _gust_fill, Literal[int](0), about 4 s)
        _gust_fill(bufs, nbuf, np.int64(0), kmax, gust_table, row, rngs, gst)
    elif nbuf[0] <= kmax:
        gust_fill_uw_given(gust_table, row, Z, gst, bufs, 0, nbuf[0] - 1, kmax, _GUST_MASK)
        nbuf[0] = kmax + 1


@njit(cache=True, inline="always", error_model="numpy")
def _gust_pos(xe, dxg):
    """Grid cell k and fraction f of earth x (x < 0 clamps to 0)."""
    if xe < 0.0:
        xe = 0.0
    s = xe / dxg
    k = int(s)
    return k, s - k


@njit(cache=True, inline="always", error_model="numpy")
def _hermite(s, h, p0x, p0z, q0x, q0z, p1x, p1z, q1x, q1z):
    """Cubic Hermite position and its s-derivative at s in [0, 1] over a step of h seconds."""
    s2 = s * s
    s3 = s2 * s
    h00 = 2.0 * s3 - 3.0 * s2 + 1.0
    h10 = (s3 - 2.0 * s2 + s) * h
    h01 = -2.0 * s3 + 3.0 * s2
    h11 = (s3 - s2) * h
    d00 = 6.0 * s2 - 6.0 * s
    d10 = (3.0 * s2 - 4.0 * s + 1.0) * h
    d11 = (3.0 * s2 - 2.0 * s) * h
    x = h00 * p0x + h10 * q0x + h01 * p1x + h11 * q1x
    z = h00 * p0z + h10 * q0z + h01 * p1z + h11 * q1z
    dx = d00 * p0x + d10 * q0x - d00 * p1x + d11 * q1x
    dz = d00 * p0z + d10 * q0z - d00 * p1z + d11 * q1z
    return x, z, dx, dz


@njit(cache=True, inline="always", error_model="numpy")
def _hermite1(s, h, y0, d0, y1, d1):
    """Cubic Hermite of a scalar at s in [0, 1] from its values and rates at a step's ends.

    In the form y0 + (3 s^2 - 2 s^3)(y1 - y0) + ..., which is y0 exactly when the scalar does
    not move (y1 = y0, no rates): an attitude held stays its value.
    """
    s2 = s * s
    s3 = s2 * s
    return y0 + (
        (3.0 * s2 - 2.0 * s3) * (y1 - y0) + (s3 - 2.0 * s2 + s) * h * d0 + (s3 - s2) * h * d1
    )


@njit(cache=True, inline="always", error_model="numpy")
def _slope(s, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee):
    """Squared distance at s on the Hermite path and the sign-carrying slope of the distance."""
    x, z, dx, dz = _hermite(s, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
    dm, nmx, nmz = _seg_d2(x, z, ax, az, ex, ez, iee)
    return dm, nmx * dx + nmz * dz


@njit(cache=True, inline="always", error_model="numpy")
def _slope2(s, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee):
    """:func:`_slope` and the slope's s-derivative, for Newton's method.

    With ``n = p(s) - c(s)`` (c: nearest point of the chord) the slope is ``g = n . p'``; its
    derivative is ``g' = |p'_n|^2 + n . p''``, where ``p'_n`` is p' itself when the nearest point
    is an end point and the component of p' normal to the chord when it is interior.
    """
    x, z, dx, dz = _hermite(s, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
    a00 = 12.0 * s - 6.0
    a10 = (6.0 * s - 4.0) * h
    a11 = (6.0 * s - 2.0) * h
    ddx = a00 * px + a10 * q0x - a00 * p1x + a11 * q1x
    ddz = a00 * pz + a10 * q0z - a00 * p1z + a11 * q1z
    u = ((x - ax) * ex + (z - az) * ez) * iee
    pp = dx * dx + dz * dz
    if u <= 0.0:
        nx = x - ax
        nz = z - az
    elif u >= 1.0:
        nx = x - (ax + ex)
        nz = z - (az + ez)
    else:
        nx = x - (ax + u * ex)
        nz = z - (az + u * ez)
        pe = dx * ex + dz * ez
        pp = pp - pe * pe * iee
    return nx * nx + nz * nz, nx * dx + nz * dz, pp + nx * ddx + nz * ddz


@njit(cache=True, error_model="numpy")
def _refine(h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee):
    """Interior distance minimum over a step: the root of the distance's slope on [0, 1].

    The slope ``g(s) = (p(s) - c(s)) . p'(s)`` (c: nearest point of the chord, p: the Hermite
    path) is half the derivative of the squared distance: continuous, negative at s = 0 and
    positive at s = 1 when this is called, with a simple root at the minimum, including a path
    that crosses the chord (the distance is 0 there). The root is bracketed and found by
    Newton's method on g (analytic g', quadratic convergence: about 3-4 evaluations), started
    from the secant point of the bracket and kept inside it: a Newton point that leaves the
    bracket, or a non-positive g', falls back to the bisection point. It stops when the bracket
    is below 1e-13 (in s), the distance is exactly 0, or a Newton correction is below 1e-8 (its
    point is then taken: with quadratic convergence it lies within about 1e-15 of the root).
    Returns (squared distance, s in [0, 1], x, z) at the minimiser.
    """
    lo = 0.0
    hi = 1.0
    _dlo, glo, _ = _slope2(0.0, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee)
    _dhi, ghi, _ = _slope2(1.0, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee)
    sm = 0.5
    if glo < 0.0 and ghi > 0.0:
        sm = (lo * ghi - hi * glo) / (ghi - glo)
        for _ in range(100):
            dm, gm, gp = _slope2(sm, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee)
            if dm == 0.0 or gm == 0.0:
                break
            if gm < 0.0:
                lo = sm
            else:
                hi = sm
            if hi - lo <= 1e-13:
                break
            sn = sm - gm / gp if gp > 0.0 else 2.0
            if not (lo < sn < hi):
                sn = 0.5 * (lo + hi)
            elif abs(sn - sm) <= 1e-8:
                sm = sn  # quadratic convergence: this point is within ~1e-15 of the root
                break
            sm = sn
    x, z, _dx, _dz = _hermite(sm, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
    dm, _nmx, _nmz = _seg_d2(x, z, ax, az, ex, ez, iee)
    return dm, sm, x, z


@njit(cache=True, error_model="numpy")
def _refine_sequential(h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee):
    """Bisection (40 halvings of [0, 1]) for the same minimum as :func:`_refine`; for tests."""
    lo = 0.0
    hi = 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        dm, gm = _slope(mid, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee)
        if dm == 0.0:
            lo = mid
            hi = mid
            break
        if gm < 0.0:
            lo = mid
        else:
            hi = mid
    sm = 0.5 * (lo + hi)
    x, z, _dx, _dz = _hermite(sm, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
    dm, _nmx, _nmz = _seg_d2(x, z, ax, az, ex, ez, iee)
    return dm, sm, x, z


@njit(cache=True, inline="always", error_model="numpy")
def _start_gusts_key(spawn, gp, seed_words, pool, rng, gstate, buf, nbuf, j=0):
    """Start the gust stream keyed (seed_words, spawn) and write grid point 0 into buf."""
    init_stream_into(seed_words, spawn, pool, rng)
    u, w = gust_start_uw(gp, rng, gstate)
    buf[0, 0] = u
    buf[0, 1] = w
    nbuf[j] = 1


@njit(cache=True, inline="always", error_model="numpy")
def _start_gusts(ip, gp, seed_words, spawn, pool, rng, gstate, buf, nbuf, j):
    """Key the trajectory's stream (spawn key ip[2:6]) and write gust grid point 0."""
    for q in range(4):
        spawn[q] = np.uint32(ip[2 + q])
    _start_gusts_key(spawn, gp, seed_words, pool, rng, gstate, buf, nbuf, j)


@njit(cache=True, inline="always", error_model="numpy")
def _start_gusts_given(gp, Z, gstate, buf, nbuf):
    """Write gust grid point 0 of run_one's generator from the innovations ``Z[0]``."""
    u, w = gust_start_uw_given(gp, Z, gstate)
    buf[0, 0] = u
    buf[0, 1] = w
    nbuf[0] = 1


@njit(cache=True, inline="always", error_model="numpy")
def _gust_at(xe, dxg, bufs, nbuf, gust_table, row, rngs, gst, Z):
    """(u_g, w_g) at earth x ``xe`` (m): the gust grid of ring buffer 0, extended as needed."""
    k, f = _gust_pos(xe, dxg)
    if nbuf[0] <= k + 1:
        _gust_fill_one(bufs, nbuf, k + 1 + _GUST_AHEAD, gust_table, row, rngs, gst, Z)
    buf = bufs[0]
    i0 = k & _GUST_MASK
    i1 = (k + 1) & _GUST_MASK
    return buf[i0, 0] + f * (buf[i1, 0] - buf[i0, 0]), buf[i0, 1] + f * (buf[i1, 1] - buf[i0, 1])


@njit(cache=True, inline="always", error_model="numpy")
def _pitch_rhs(sa, ca, cl, cd, wn, q, km, dl, munk, cmq0, cs, lh, cmt, cmb, cmc):
    """Pitch acceleration q' (rad/s^2) of a free attitude, from :func:`_rhs`'s outputs, and a flag.

    The form of the tabulated aerodynamics (:func:`_free_rhs`; Hoerner's model has its own).

    MODEL.md §8a: ``q' = km |w| (|w| C_m + C_mq q lh)`` with ``C_m = -C_N dl + munk sin 2
    alpha`` (C_N = C_L cos alpha + C_D sin alpha, the normal-force coefficient), plus with
    ``cmt`` the tabulated C_m(alpha) (breaks ``cmb``, pieces ``cmc``; the engine then sets
    dl = munk = 0), and ``C_mq = cmq0 - cs |sin alpha|``; 0 when |w| = 0. The coefficients are
    the row's P_KM, P_DL, P_MUNK, P_CMQ, P_CS and P_LH (:mod:`stochsep.core.layout`). The flag
    is FLAG_CM_TABLE when alpha left the C_m table (clamped to its range), else 0.
    """
    flag = 0
    if wn > 0.0:
        cn = cl * ca + cd * sa  # normal-force coefficient
        cm = -cn * dl + munk * (2.0 * sa * ca)
        if cmt:
            a, flag = _table_alpha(sa, ca, cmb, FLAG_CM_TABLE)
            cm = cm + _pchip_eval(a, cmb, cmc)
        cmq = cmq0 - cs * abs(sa)
        return km * wn * (wn * cm + cmq * q * lh), flag
    return 0.0, flag


@njit(cache=True, inline="always", error_model="numpy")
def _free_rhs(vx, vz, ug, wg, q, st, ct, kk, cmode, g, hk, hcd0, tb, tcl, tcd, km, dl, munk, cmq0, cs, lh, cmt, cmb, cmc):  # fmt: skip
    """The right-hand side of a free attitude: acceleration (m/s^2), q' (rad/s^2) and a flag.

    Hoerner's model (``cmode`` MODE_HOERNER) in normal-force form (:func:`_crossflow`): q' =
    km (-dl S (k|S| + cd0 |w|) + 2 munk S C + (cmq0 |w| - cs |S|) q lh), which is
    :func:`_pitch_rhs` with C_N |w|^2 = S (k|S| + cd0 |w|), |w|^2 sin 2 alpha = 2 S C and
    |w| |sin alpha| = |S|, plus km |w|^2 C_m(alpha) with a C_m table (``cmt``). The tabulated
    aerodynamics go through :func:`_rhs` and :func:`_pitch_rhs`. The flag is :func:`_rhs`'s
    and :func:`_pitch_rhs`'s.
    """
    if cmode == MODE_HOERNER:
        wx = vx - ug
        wz = vz - wg
        wn = math.sqrt(wx * wx + wz * wz)
        a_x, a_z, S, C = _crossflow(wx, wz, wn, st, ct, kk, hk, hcd0)
        aS = abs(S)
        qd = km * (-dl * S * (hk * aS + hcd0 * wn) + 2.0 * munk * S * C + (cmq0 * wn - cs * aS) * q * lh)  # fmt: skip
        flag = 0
        if cmt and wn > 0.0:
            a, flag = _table_alpha(S, C, cmb, FLAG_CM_TABLE)
            qd = qd + km * (wn * wn) * _pchip_eval(a, cmb, cmc)
        return a_x, a_z - g, qd, flag
    a_x, a_z, sa, ca, cl, cd, wn, f = _rhs(
        vx, vz, ug, wg, kk, 0.0, 0.0, True, cmode, st, ct, g, hk, hcd0, tb, tcl, tcd
    )
    qd, fm = _pitch_rhs(sa, ca, cl, cd, wn, q, km, dl, munk, cmq0, cs, lh, cmt, cmb, cmc)
    return a_x, a_z, qd, f | fm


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
def _dp_stage(y, inc, ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z):  # fmt: skip
    """A Dormand-Prince stage of a free attitude at t + ch, from the step's start.

    The start advanced by the stage's increments (dx of the door-relative x for its gust; dvx,
    dvz, dq; dth of theta, the cos and sin turned by :func:`_turn`). ``gusty``: the gust at the
    stage's earth x.

    The floats travel in tuples (a call of more than 30 arguments is compiled as a call with
    ``*args``, which numba's inliner refuses): y = (px, pz, vx, vz, q, c0, s0, t) of the step's
    start, inc = (ch, dx, dvx, dvz, dq, dth), ae = (V, kk, g, hk, hcd0), co = (km, dl, munk,
    cmq0, csd, lh). Returns the stage's velocity (m/s), q (rad/s), cos and sin of theta,
    acceleration (m/s^2), q' (rad/s^2) and flag (:func:`_free_rhs`).
    """
    px, _pz, vx, vz, q, c0, s0, t = y
    ch, dx, dvx, dvz, dq, dth = inc
    V, kk, g, hk, hcd0 = ae
    vsx = vx + dvx
    vsz = vz + dvz
    qs = q + dq
    cs, ss = _turn(c0, s0, dth)
    ug = 0.0
    wg = 0.0
    if gusty:
        ug, wg = _gust_at(px + dx + V * (t + ch), dxg, bufs, nbuf, gust_table, row, rngs, gst, Z)
    a_x, a_z, qd, f = _free_rhs(
        vsx, vsz, ug, wg, qs, ss, cs, kk, cmode, g, hk, hcd0, tb, tcl, tcd,
        co[0], co[1], co[2], co[3], co[4], co[5], cmt, cmb, cmc,
    )  # fmt: skip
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
def _free_dp_step(y, k1, t, h, tol, ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z):  # fmt: skip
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
    y = (px, pz, vx, vz, theta, q, c0, s0), k1 = (a1x, a1z, qd1); ae and co as
    :func:`_dp_stage`'s.
    """
    px, pz, vx, vz, th, q, c0, s0 = y
    a1x, a1z, qd1 = k1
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
    v2x, _v2z, q2, _c, _s, a2x, a2z, qd2, f2 = _dp_stage(
        y0, (
            _C2 * h,
            b21 * k1x,
            b21 * a1x,
            b21 * a1z,
            b21 * qd1,
            b21 * q,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    k2x = v2x - V
    v3x, v3z, q3, _c, _s, a3x, a3z, qd3, f3 = _dp_stage(
        y0, (
            _C3 * h,
            b31 * k1x + b32 * k2x,
            b31 * a1x + b32 * a2x,
            b31 * a1z + b32 * a2z,
            b31 * qd1 + b32 * qd2,
            b31 * q + b32 * q2,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    k3x = v3x - V
    v4x, v4z, q4, _c, _s, a4x, a4z, qd4, f4 = _dp_stage(
        y0, (
            _C4 * h,
            b41 * k1x + b42 * k2x + b43 * k3x,
            b41 * a1x + b42 * a2x + b43 * a3x,
            b41 * a1z + b42 * a2z + b43 * a3z,
            b41 * qd1 + b42 * qd2 + b43 * qd3,
            b41 * q + b42 * q2 + b43 * q3,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    k4x = v4x - V
    v5x, v5z, q5, _c, _s, a5x, a5z, qd5, f5 = _dp_stage(
        y0, (
            _C5 * h,
            b51 * k1x + b52 * k2x + b53 * k3x + b54 * k4x,
            b51 * a1x + b52 * a2x + b53 * a3x + b54 * a4x,
            b51 * a1z + b52 * a2z + b53 * a3z + b54 * a4z,
            b51 * qd1 + b52 * qd2 + b53 * qd3 + b54 * qd4,
            b51 * q + b52 * q2 + b53 * q3 + b54 * q4,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    k5x = v5x - V
    v6x, v6z, q6, _c, _s, a6x, a6z, qd6, f6 = _dp_stage(
        y0, (
            h,
            b61 * k1x + b62 * k2x + b63 * k3x + b64 * k4x + b65 * k5x,
            b61 * a1x + b62 * a2x + b63 * a3x + b64 * a4x + b65 * a5x,
            b61 * a1z + b62 * a2z + b63 * a3z + b64 * a4z + b65 * a5z,
            b61 * qd1 + b62 * qd2 + b63 * qd3 + b64 * qd4 + b65 * qd5,
            b61 * q + b62 * q2 + b63 * q3 + b64 * q4 + b65 * q5,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    k6x = v6x - V
    dx = w1 * k1x + w3 * k3x + w4 * k4x + w5 * k5x + w6 * k6x
    dth = w1 * q + w3 * q3 + w4 * q4 + w5 * q5 + w6 * q6
    v7x, v7z, q7, c7, s7, a7x, a7z, qd7, f7 = _dp_stage(
        y0, (
            h,
            dx,
            w1 * a1x + w3 * a3x + w4 * a4x + w5 * a5x + w6 * a6x,
            w1 * a1z + w3 * a3z + w4 * a4z + w5 * a5z + w6 * a6z,
            w1 * qd1 + w3 * qd3 + w4 * qd4 + w5 * qd5 + w6 * qd6,
            dth,
        ), ae, cmode, tb, tcl, tcd, co, cmt, cmb, cmc, gusty, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
    )  # fmt: skip
    p1x = px + dx
    p1z = pz + (w1 * vz + w3 * v3z + w4 * v4z + w5 * v5z + w6 * v6z)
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


@njit(cache=True, error_model="numpy")
def run_one(p, ip, G, tb, tcl, tcd, gust_table, seed_words, out, rec, ws):
    """Integrate one trajectory (the reference implementation; see :func:`run_batch`).

    Parameters
    ----------
    p : float64 array, shape (NP,) or (NP_FREE,)
        Parameter row (:mod:`stochsep.core.layout`; NP_FREE rows for a free attitude).
    ip : int64 array, shape (NI,)
        Integer row.
    G : float64 array, shape (NG,) or (NG + 5 n - 4,)
        Globals (the pitch step only read for a free attitude), followed by a tabulated
        C_m(alpha) of n breakpoints when ``G[G_CM_N]`` = n > 0 (:mod:`stochsep.core.layout`).
    tb, tcl, tcd : float64 arrays, shapes (m,), (4, m-1), (4, m-1)
        Aerodynamic table as piecewise cubics over alpha (rad); unused unless a table mode.
    gust_table : float64 array, shape (n_levels, n_gust_params)
        Gust-model parameter vectors (see :func:`stochsep.turbulence.gust_parameters`).
    seed_words : uint32 array
        The study seed as 32-bit words (the stream's SeedSequence entropy).
    out : float64 array, shape (NOUT,)
        Written: min clearance, t_closest, x_closest, z_closest, t_end, steps, theta_closest.
    rec : float64 array, shape (n_rec, 8) or (n_rec, NREC)
        When n_rec > 0, row j receives the state after j steps: t, door-relative x, z,
        earth-frame vx, vz, u_g, w_g at the store, clearance, and with NREC columns the
        attitude theta (rad) and pitch rate q (rad/s); recording stops at n_rec rows.
    ws : Workspace
        Scratch arrays from :func:`workspace`, reused across trajectories (no allocation in
        the loop). Its last entry ``Z`` (``float64[K, 3]``) holds the gust innovations of a
        steered run (:func:`run_steered`); K = 0 (the default) draws them from the seeded stream.

    Returns
    -------
    int
        Flags: bit 0 impact, bit 1 the angle of attack left the aerodynamic table, bit 3 it
        left the C_m table.
    """
    V = p[P_V]
    kk = p[P_KK]
    cl = p[P_CL]
    cd = p[P_CD]
    theta = p[P_THETA]
    reach = p[P_REACH]
    ax = p[P_AX]
    az = p[P_AZ]
    ex = p[P_BX] - ax
    ez = p[P_BZ] - az
    iee = 1.0 / (ex * ex + ez * ez)
    ca = p[P_COS_A]
    sa = p[P_SIN_A]
    x_lim = p[P_XLIM]
    mode = ip[I_MODE]
    level = ip[I_LEVEL]
    dt = G[G_DT]
    t_max = G[G_TMAX]
    g = G[G_G]
    hk = G[G_HK]
    hcd0 = G[G_HCD0]
    flags = 0
    free = mode >= MODE_FREE_HOERNER
    cmode = mode - 2 if free else mode  # the coefficient model: Hoerner or table
    sth = 0.0
    cth = 0.0
    if mode != 0:
        sth = math.sin(theta)
        cth = math.cos(theta)
    q = 0.0
    km = dl = munk = cmq0 = csd = lh = 0.0
    if free:
        dt = G[G_PITCH_DT]
        q = p[P_Q0]
        km = p[P_KM]
        dl = p[P_DL]
        munk = p[P_MUNK]
        cmq0 = p[P_CMQ]
        csd = p[P_CS]
        lh = p[P_LH]
    th = theta

    turbulent = level >= 0
    bufs, nbuf, gst, pool, rngs, spawn, _p, _i, _o, Z = ws
    row = max(level, 0)
    dxg = gust_table[row, 0]
    if turbulent:
        if Z.shape[0] > 0:
            _start_gusts_given(gust_table[row], Z, gst[0], bufs[0], nbuf)
        else:
            _start_gusts(
                ip, gust_table[row], seed_words, spawn, pool, rngs[0], gst[0], bufs[0], nbuf, 0
            )

    t = 0.0
    px = p[P_X0]
    pz = p[P_Z0]
    vx = p[P_VX0]
    vz = p[P_VZ0]
    ug = 0.0
    wg = 0.0
    if turbulent:
        ug, wg = _gust_at(px, dxg, bufs, nbuf, gust_table, row, rngs, gst, Z)
    d0, n0x, n0z = _seg_d2(px, pz, ax, az, ex, ez, iee)
    best = d0  # squared distances until the end
    tbest = 0.0
    bpx = px
    bpz = pz
    bth = th
    nrec = rec.shape[0]
    if nrec > 0:
        rec[0, R_T] = t
        rec[0, R_X] = px
        rec[0, R_Z] = pz
        rec[0, R_VX] = vx
        rec[0, R_VZ] = vz
        rec[0, R_UG] = ug
        rec[0, R_WG] = wg
        rec[0, R_CLEARANCE] = math.sqrt(d0) - reach
        if rec.shape[1] >= NREC:
            rec[0, R_THETA] = th
            rec[0, R_Q] = q
    # the tabulated C_m(alpha) of a free attitude, from G's tail (layout.G_CM_N)
    ncm = int(G[G_CM_N]) if free else 0
    cmt = ncm > 0
    cmb = tb
    cmc = tcl
    if cmt:
        cmb = G[NG : NG + ncm]
        cmc = G[NG + ncm : NG + ncm + 4 * (ncm - 1)].reshape((4, ncm - 1))
    steps = 0
    c0 = 1.0
    s0 = 0.0
    if free:
        c0 = math.cos(th)
        s0 = math.sin(th)
    # a free attitude's adaptive Dormand-Prince 5(4) (G_PITCH_TOL > 0): its next step, whether
    # the last attempt was rejected, and the rates at the step's start (first same as last)
    dp = free and G[G_PITCH_TOL] > 0.0
    tol = G[G_PITCH_TOL]
    K = np.empty((6, 7))  # the stages' rates of (x, z, vx, vz, theta, q)
    inc = np.empty(6)  # a stage's increments of them
    hmax = G[G_DT]
    hdp = dt
    rejected = False
    a1x = a1z = qd1 = 0.0
    if dp:
        _v, _w, _q, _c, _s, a1x, a1z, qd1, f = _dp_stage(
            (px, pz, vx, vz, q, c0, s0, 0.0), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            (V, kk, g, hk, hcd0), cmode, tb, tcl, tcd, (km, dl, munk, cmq0, csd, lh),
            cmt, cmb, cmc, turbulent, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
        )  # fmt: skip
        flags |= f
    while t < t_max - 1e-12:
        h = hdp if dp else dt
        if t + h > t_max:
            h = t_max - t
        qa = q  # (the pitch rate at the step's start: theta's path over the step)
        if dp:
            # _free_dp_step's stages as a loop (one inlined stage, a seventh of the code to
            # compile), each sum in its order and without its zero terms: the same arithmetic
            K[0, 0] = vx - V
            K[1, 0] = vz
            K[2, 0] = a1x
            K[3, 0] = a1z
            K[4, 0] = q
            K[5, 0] = qd1
            y0 = (px, pz, vx, vz, q, c0, s0, t)
            c1 = s1 = a7x = a7z = qd7 = 0.0
            f = 0
            for i in range(1, 7):
                for r in range(6):
                    acc = (h * _DP_A[i, 0]) * K[r, 0]
                    for j in range(1, i):
                        if _DP_A[i, j] != 0.0:
                            acc = acc + (h * _DP_A[i, j]) * K[r, j]
                    inc[r] = acc
                vsx, vsz, qs, cs, ss, a_x, a_z, qd, fs = _dp_stage(
                    y0, (_DP_C[i] * h, inc[0], inc[2], inc[3], inc[5], inc[4]),
                    (V, kk, g, hk, hcd0), cmode, tb, tcl, tcd, (km, dl, munk, cmq0, csd, lh),
                    cmt, cmb, cmc, turbulent, dxg, row, bufs, nbuf, gust_table, rngs, gst, Z,
                )  # fmt: skip
                f |= fs
                K[0, i] = vsx - V
                K[1, i] = vsz
                K[2, i] = a_x
                K[3, i] = a_z
                K[4, i] = qs
                K[5, i] = qd
                if i == 6:
                    p1x = px + inc[0]
                    p1z = pz + inc[1]
                    v1x = vsx
                    v1z = vsz
                    dth = inc[4]
                    th1 = th + dth
                    q1 = qs
                    c1 = cs
                    s1 = ss
                    a7x = a_x
                    a7z = a_z
                    qd7 = qd
            for r in range(6):
                acc = (h * _DP_E[0]) * K[r, 0]
                for j in range(2, 7):
                    acc = acc + (h * _DP_E[j]) * K[r, j]
                inc[r] = acc  # (the error estimates, in the order of the states)
            num, den = _dp_err(
                (inc[0], inc[1], inc[2], inc[3], inc[4], inc[5]),
                (px, pz, vx, vz, th, q),
                (p1x, p1z, v1x, v1z, th1, q1),
                tol,
            )
            ok = not (num > den) or h <= _H_MIN  # (the step is taken)
            hdp = _dp_next(h, num, den, rejected or not ok, hmax)
            if not ok:
                rejected = True
                continue
            rejected = False
            flags |= f
            a1x = a7x
            a1z = a7z
            qd1 = qd7
            c0 = c1
            s0 = s1
            if abs(dth) > _TURN_MAX:
                c0 = math.cos(th1)
                s0 = math.sin(th1)
            q = q1
        else:
            # --- classical RK4 on (p, v) (and (theta, q) when free); gusts at the stage's earth x.
            # Stage s starts from the step's state advanced by ch = 0, h/2, h/2, h along the
            # previous stage's rates; the sums accumulate k1 + 2 k2 + 2 k3 + k4 as _rk4_sum does.
            # A free attitude's stages take the cos and sin of their theta by turning those of the
            # step's start (:func:`_turn`), and the step's end turns them on by the step's change
            # of theta (from libm after a turn of more than _TURN_MAX): no libm call in the lanes'
            # step loop (:func:`_lane_free_step`).
            a_x = a_z = kx = qs = qd = 0.0
            skx = skz = sax = saz = sq = sqd = 0.0
            cs = c0
            ss = s0
            for s in range(4):
                ch = h if s == 3 else 0.5 * h
                if s == 0:
                    vsx = vx
                    vsz = vz
                    xs = px + V * t
                    qs = q
                else:
                    vsx = _stage(vx, ch, a_x)
                    vsz = _stage(vz, ch, a_z)
                    xs = _stage_x(px, t, V, ch, kx)
                    cs, ss = _turn(c0, s0, ch * qs)  # (theta + ch q of the previous stage)
                    qs = _stage(q, ch, qd)
                if turbulent:
                    ug, wg = _gust_at(xs, dxg, bufs, nbuf, gust_table, row, rngs, gst, Z)
                if free:
                    a_x, a_z, qd, f = _free_rhs(
                        vsx, vsz, ug, wg, qs, ss, cs, kk, cmode, g, hk, hcd0, tb, tcl, tcd,
                        km, dl, munk, cmq0, csd, lh, cmt, cmb, cmc,
                    )  # fmt: skip
                else:
                    a_x, a_z, _sa, _ca, _cl, _cd, _wn, f = _rhs(
                        vsx, vsz, ug, wg, kk, cl, cd, mode != 0, mode,
                        sth, cth, g, hk, hcd0, tb, tcl, tcd,
                    )  # fmt: skip
                flags |= f
                kx = vsx - V
                skx = _rk4_acc(skx, s, kx)
                skz = _rk4_acc(skz, s, vsz)
                sax = _rk4_acc(sax, s, a_x)
                saz = _rk4_acc(saz, s, a_z)
                sq = _rk4_acc(sq, s, qs)
                sqd = _rk4_acc(sqd, s, qd)
            h6 = h / 6.0
            p1x = px + h6 * skx
            p1z = pz + h6 * skz
            v1x = vx + h6 * sax
            v1z = vz + h6 * saz
            th1 = th
            if free:
                dth = h6 * sq
                th1 = th + dth
                c0, s0 = _turn(c0, s0, dth)
                if abs(dth) > _TURN_MAX:
                    c0 = math.cos(th1)
                    s0 = math.sin(th1)
                q = q + h6 * sqd
        q0x = vx - V
        q0z = vz
        q1x = v1x - V
        q1z = v1z
        # --- continuous clearance check over the step ---
        d1, n1x, n1z = _seg_d2(p1x, p1z, ax, az, ex, ez, iee)
        if d1 < best:
            best = d1
            tbest = t + h
            bpx = p1x
            bpz = p1z
            bth = th1
        if n0x * q0x + n0z * q0z < 0.0 and n1x * q1x + n1z * q1z > 0.0:
            # the distance has an interior minimum: safeguarded Newton on its derivative
            dm, sm, x, z = _refine(h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z, ax, az, ex, ez, iee)
            if dm < best:
                best = dm
                tbest = t + sm * h
                bpx = x
                bpz = z
                bth = _hermite1(sm, h, th, qa, th1, q)  # (cubic in the step, as the path)
        t += h
        steps += 1
        px = p1x
        pz = p1z
        vx = v1x
        vz = v1z
        th = th1
        n0x = n1x
        n0z = n1z
        if nrec > 0 and steps < nrec:
            rec[steps, R_T] = t
            rec[steps, R_X] = px
            rec[steps, R_Z] = pz
            rec[steps, R_VX] = vx
            rec[steps, R_VZ] = vz
            if turbulent:
                ug, wg = _gust_at(px + V * t, dxg, bufs, nbuf, gust_table, row, rngs, gst, Z)
            rec[steps, R_UG] = ug if turbulent else 0.0
            rec[steps, R_WG] = wg if turbulent else 0.0
            rec[steps, R_CLEARANCE] = math.sqrt(d1) - reach
            if rec.shape[1] >= NREC:
                rec[steps, R_THETA] = th
                rec[steps, R_Q] = q
        # --- termination: aft of the trailing edge by more than R + 1 m ---
        if ca * px + sa * pz < x_lim:
            break
    best = math.sqrt(best)
    out[O_CLEARANCE] = best - reach
    out[O_T] = tbest
    out[O_X] = ca * bpx + sa * bpz
    out[O_Z] = -sa * bpx + ca * bpz
    out[O_T_END] = t
    out[O_STEPS] = steps
    out[O_THETA] = bth
    if best <= reach:
        flags |= FLAG_IMPACT
    return flags


@njit(cache=True, error_model="numpy")
def workspace():
    """Scratch arrays for :func:`run_one` and :func:`run_column`.

    For :func:`run_one`: gust ring buffer, counter, gust state, RNG pool, RNG state and spawn
    key; one parameter, integer and output column for :func:`run_column`; and the (empty)
    gust innovations, which select the seeded stream.
    """
    return (
        np.empty((1, _GUST_BUF, 2)),
        np.zeros(1, np.int64),
        np.zeros((1, 8)),
        np.zeros(4, np.uint64),
        np.zeros((1, 4), np.uint64),
        np.zeros(4, np.uint32),
        np.zeros(NP_FREE),
        np.zeros(NI, np.int64),
        np.zeros(NOUT),
        np.zeros((0, 3)),
    )


@njit(cache=True, inline="always", error_model="numpy")
def run_column(P, I, i, G, tb, tcl, tcd, gust_table, seed_words, out, rec, ws):
    """:func:`run_one` on column i of P (NP, n) and I (NI, n), writing column i of out (NOUT, n).

    Returns the flags. The column goes through ``ws``'s contiguous scratch rows.
    """
    prow = ws[6]
    irow = ws[7]
    orow = ws[8]
    for k in range(P.shape[0]):
        prow[k] = P[k, i]
    for k in range(NI):
        irow[k] = I[k, i]
    fl = run_one(prow, irow, G, tb, tcl, tcd, gust_table, seed_words, orow, rec, ws)
    for k in range(NOUT):
        out[k, i] = orow[k]
    return fl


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
_PX, _PZ, _VX, _VZ, _T, _STEPS, _BEST, _TBEST, _BPX, _BPZ, _N0X, _N0Z = range(12)
_V, _KK, _CL, _CD, _REACH, _AX, _AZ, _EX, _EZ, _CA, _SA, _XLIM, _STH, _CTH = range(12, 26)
_OPX, _OPZ, _OQX, _OQZ, _OT, _H, _REF, _DONE, _UG, _WG, _GDX, _IEE = range(26, 38)
#: the general path's previous RK stage (acceleration, x rate) and running RK4 sums
_PAX, _PAZ, _PKX, _SKX, _SKZ, _SAX, _SAZ = range(38, 45)
_GK, _GF, _KB, _NBF = range(45, 49)
#: the turbulent path's gust window: grid points kb .. kb + _WIN - 1 of each lane, u then w
_WIN = 8
_WU = 49
_WW = _WU + _WIN
#: the turbulent path's 1 / spacing (1/m), for its bound on a step's cells (a bound needs no
#: exact division; the stages' cells and fractions are run_one's, by division)
_IDX = _WW + _WIN
#: the free path's attitude (theta at the step's end and start, at the closest approach), pitch
#: rate and pitch coefficients (run_one's km, dl, munk, cmq0, csd, lh)
_TH, _OTH, _BTH, _Q, _KM, _DL, _MUNK, _CMQ, _CSD, _LH, _DTH = range(_IDX + 1, _IDX + 12)
#: the step just taken (s), for the refinement inside it (_H is by then the next step's)
_OH = _IDX + 12
#: the free path's pitch rate at the step's start; with the adaptive step (G_PITCH_TOL > 0)
#: the rates at the step's start (first same as last) and whether the last attempt failed
_OQ, _A1X, _A1Z, _QD1, _REJ = range(_IDX + 13, _IDX + 18)
_NF = _IDX + 18
# int lane rows
_ROW, _ACTIVE, _MODE, _TURB, _GLEV, _FLG, _GROW = range(7)
_NIL = 7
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
def _lane_eligible(I, i, t_max, free):
    """Whether trajectory i runs on a lane: mode 0 or 1 and at least one step to take.

    With ``free`` (the free path): a calm Hoerner row with the attitude free instead (the
    caller, :func:`_blocks`, sends no free row to it when there is a C_m table). The others
    (tabulated modes, a turbulent free row, or t_max <= 0) are run by :func:`run_column` before
    the lanes start, so that the lane loader holds no call: a call site passing a dozen arrays
    costs hundreds of nanoseconds per load in reference counting even when its branch is not
    taken.
    """
    if free:
        return I[I_MODE, i] == MODE_FREE_HOERNER and I[I_LEVEL, i] < 0 and 0.0 < t_max - 1e-12
    return I[I_MODE, i] <= MODE_HOERNER and 0.0 < t_max - 1e-12


@njit(cache=True, inline="always", error_model="numpy")
def _lane_next(I, nxt, hi, t_max, free):
    """The first lane-eligible trajectory index in [nxt, hi), or hi."""
    while nxt < hi and not _lane_eligible(I, nxt, t_max, free):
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
    px = P[P_X0, i]
    pz = P[P_Z0, i]
    F[_PX * LANES + l] = px
    F[_PZ * LANES + l] = pz
    F[_VX * LANES + l] = P[P_VX0, i]
    F[_VZ * LANES + l] = P[P_VZ0, i]
    F[_T * LANES + l] = 0.0
    F[_STEPS * LANES + l] = 0.0
    d0, n0x, n0z = _seg_d2(px, pz, P[P_AX, i], P[P_AZ, i], ex, ez, iee)
    F[_BEST * LANES + l] = d0
    F[_TBEST * LANES + l] = 0.0
    F[_BPX * LANES + l] = px
    F[_BPZ * LANES + l] = pz
    F[_N0X * LANES + l] = n0x
    F[_N0Z * LANES + l] = n0z
    F[_UG * LANES + l] = 0.0
    F[_WG * LANES + l] = 0.0
    F[_GDX * LANES + l] = 1.0  # (a turbulent lane's spacing is set when its gusts start)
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
def _points_hint(P, i, dx, t_max):
    """A cheap estimate of the gust grid points that row i (constant coefficients) reads.

    The earth x at which a drag-only store has drifted from its release point back to the
    termination limit, over the spacing dx (m), plus 2.

    Drag only, from the airspeed: v = V / (1 + b V t), b = k_k C_D (1/m), so the door-relative
    drift is ``V t - ln(1 + b V t) / b``; it reaches D = x0 - x_lim when s = b V t solves
    ``s - ln(1 + s) = b D``, at earth x ``s / b - D``. Only the work depends on it (more points
    are generated when a row needs them), never a result: on the paper stores it is within
    -3.2 .. +2.4 points of the points read for 90 % of the rows.
    """
    b = P[P_KK, i] * P[P_CD, i]
    d = max(P[P_X0, i] - P[P_XLIM, i], 1.0)
    xmax = abs(P[P_X0, i]) + (abs(P[P_VX0, i]) + abs(P[P_VZ0, i])) * max(t_max, 0.0)
    if not b > 0.0:
        return int(xmax / dx) + 2
    c = b * d
    if c <= 0.5:  # (series inversion of s^2/2 - s^3/3 + ... = c; |error| < 1e-3 here)
        s = math.sqrt(2.0 * c) + 2.0 * c / 3.0 + math.sqrt(2.0) / 18.0 * c * math.sqrt(c)
    else:  # (fixed point s = c + ln(1 + s))
        s = c + math.log1p(c)
        for _ in range(6):
            s = c + math.log1p(s)
    return int(min(s / b - d, xmax) / dx) + 2


@njit(cache=True, error_model="numpy")
def _gust_plan(P, I, gust_table, lo, hi, t_max, cap, kcol, cols, colof):
    """The turbulent path's column block layout: initial grid points per row and column order.

    Each row's initial grid points are its :func:`_points_hint` + _K_MARGIN, at least _WIN; _WIN
    zero points for a row without turbulence, which reads cells 0 .. _WIN - 1. The column order
    puts rows with more points first (a counting sort), so that :func:`gust_cols_fill` loops
    over fewer columns at each later point. Writes kcol[c] (points of column c), cols[c] (its
    row) and colof[i - lo].
    """
    n = hi - lo
    kmax = cap - _STEP_AHEAD - _WIN - 1
    need = np.empty(n, np.int64)
    cnt = np.zeros(kmax + 2, np.int64)
    for i in range(lo, hi):
        k = _WIN
        if I[I_LEVEL, i] >= 0:
            k = _points_hint(P, i, gust_table[I[I_LEVEL, i], 0], t_max) + _K_MARGIN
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


@njit(cache=True, error_model="numpy")
def _chunk_block(I, gust_table, seed_words, cols, n, U, Fv, cg, kcol):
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
    """
    streams_into_cols(seed_words, I[2:6], cols, n, U)
    gust_cols_params(gust_table, I[1], cols, n, Fv)
    gust_cols_fill(Fv, U, cg, kcol, n, 0, kcol[0] if n > 0 else 0)


@njit(cache=True, inline="always", error_model="numpy")
def _lane_gusts_load(F, L, l, i, lo, I, gust_table, U, Fv, cg, colof, rngs, gst, gbuf, nbuf):
    """The gust side of loading trajectory i into lane l on the general path.

    Take its stream state and grid point 0 from its column of :func:`_chunk_block`'s block (one
    point a column), or, without turbulence, point the lane at the zero buffer row with a grid
    that never runs out.
    """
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
                    gbuf, nbuf, l, k + 1 + _GUST_AHEAD, gust_table, L[_GLEV * LANES + l], rngs, gst
                )


@njit(cache=True, error_model="numpy")
def _lanes_extend(F, L, Fv, U, cg, ncol):
    """Generate points for the turbulent lanes whose row's points end at or before F[_GK].

    For every turbulent lane whose row's points end at or before the bound F[_GK], the points of
    its column up to F[_GK] + _STEP_AHEAD (out of line: rare, most trajectories end within the
    points that :func:`_chunk_block` generated).
    """
    for l in range(LANES):
        if L[_TURB * LANES + l] != 0:
            kb = int(F[_GK * LANES + l])
            if F[_NBF * LANES + l] <= kb:
                j = L[_GROW * LANES + l]
                k1 = kb + _STEP_AHEAD + 1
                gust_col_extend(Fv, U, cg, j, ncol[j], k1)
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
def _lane_close_step(F, l, px, pz, vx, vz, p1x, p1z, v1x, v1z, t, h, V, t_max, dt, acc):
    """End-point clearance and the refinement / termination tests of a step to (p1, v1).

    Also the size of the lane's next step (as :func:`_lane_h`, dt the unclipped one). ``acc``:
    whether the step is taken (True but for a rejected adaptive step, which leaves the lane's
    state, time and step count as they were and only sets the next step's size).
    """
    q0x = vx - V
    q0z = vz
    q1x = v1x - V
    q1z = v1z
    d1, n1x, n1z = _seg_d2(
        p1x,
        p1z,
        F[_AX * LANES + l],
        F[_AZ * LANES + l],
        F[_EX * LANES + l],
        F[_EZ * LANES + l],
        F[_IEE * LANES + l],
    )
    best = F[_BEST * LANES + l]
    better = (d1 < best) & acc
    tn = t + h if acc else t
    F[_BEST * LANES + l] = d1 if better else best
    F[_TBEST * LANES + l] = tn if better else F[_TBEST * LANES + l]
    F[_BPX * LANES + l] = p1x if better else F[_BPX * LANES + l]
    F[_BPZ * LANES + l] = p1z if better else F[_BPZ * LANES + l]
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


@njit(cache=True, inline="always", error_model="numpy")
def _lane_stage(px, t, V, vx, vz, ch, kx, ax, az, ug, wg, kk, cl, cd, g, hk, hcd0, tb, tcl, tcd, gusty, win):  # fmt: skip
    """RK4 stage 2-4 of :func:`_lane_step`: velocity v + ch a_prev, gust at its earth x, accel.

    Returns the stage's velocity (m/s), acceleration (m/s^2), the gust (m/s; ``ug``, ``wg``
    unchanged when not ``gusty``) and its window cell j (0 when not ``gusty``).
    """
    vsx = _stage(vx, ch, ax)
    vsz = _stage(vz, ch, az)
    j = 0.0
    if gusty:
        j, ug, wg = _win_gust(_stage_x(px, t, V, ch, kx), win)
    a_x, a_z, _sa, _ca, _cl, _cd, _wn, _f = _rhs(
        vsx, vsz, ug, wg, kk, cl, cd, False, MODE_HOERNER, 0.0, 0.0, g, hk, hcd0, tb, tcl, tcd
    )
    return vsx, vsz, a_x, a_z, ug, wg, j


@njit(cache=True, inline="always", error_model="numpy")
def _lane_step(px, pz, vx, vz, t, h, h6, V, kk, cl, cd, g, hk, hcd0, tb, tcl, tcd, gusty, win):
    """One RK4 step of a constant-coefficient lane: :func:`run_one`'s stages, straight-line.

    ``gusty`` (a constant of the caller): the gusts from the lane's window ``win`` = (dxg, kb,
    f, u0..u7, w0..w7), stage 1 in window cell 0 at fraction f (:func:`_win_gust`); otherwise
    calm. Returns the end state p1x, p1z, v1x, v1z and the lowest and highest window cell the
    stages used (0, 0 when calm).
    """
    ug = 0.0
    wg = 0.0
    if gusty:
        f = win[2]
        ug = win[3] + f * (win[4] - win[3])
        wg = win[11] + f * (win[12] - win[11])
    a1x, a1z, _sa, _ca, _cl, _cd, _wn, _f = _rhs(
        vx, vz, ug, wg, kk, cl, cd, False, MODE_HOERNER, 0.0, 0.0, g, hk, hcd0, tb, tcl, tcd
    )
    k1px = vx - V
    ch = 0.5 * h
    v2x, v2z, a2x, a2z, ug, wg, j2 = _lane_stage(
        px, t, V, vx, vz, ch, k1px, a1x, a1z, ug, wg, kk, cl, cd, g, hk, hcd0, tb, tcl, tcd, gusty, win
    )  # fmt: skip
    k2px = v2x - V
    v3x, v3z, a3x, a3z, ug, wg, j3 = _lane_stage(
        px, t, V, vx, vz, ch, k2px, a2x, a2z, ug, wg, kk, cl, cd, g, hk, hcd0, tb, tcl, tcd, gusty, win
    )  # fmt: skip
    k3px = v3x - V
    v4x, v4z, a4x, a4z, ug, wg, j4 = _lane_stage(
        px, t, V, vx, vz, h, k3px, a3x, a3z, ug, wg, kk, cl, cd, g, hk, hcd0, tb, tcl, tcd, gusty, win
    )  # fmt: skip
    k4px = v4x - V
    return (
        _rk4_sum(px, h6, k1px, k2px, k3px, k4px),
        _rk4_sum(pz, h6, vz, v2z, v3z, v4z),
        _rk4_sum(vx, h6, a1x, a2x, a3x, a4x),
        _rk4_sum(vz, h6, a1z, a2z, a3z, a4z),
        min(min(min(0.0, j2), j3), j4),
        max(max(max(0.0, j2), j3), j4),
    )


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_stage(vx, vz, q, c0, s0, ch, pax, paz, pq, pth, kk, g, hk, hcd0, co, tb, tcl, tcd):  # fmt: skip
    """RK4 stage 2-4 of :func:`_lane_free_step` (calm, Hoerner): run_one's free stage.

    From the step's start (vx, vz, q; c0, s0: cos and sin of theta) advanced by ch along the
    previous stage's rates (pax, paz: acceleration; pq: q'; pth: theta', its pitch rate).
    ``co``: the pitch coefficients (km, dl, munk, cmq0, csd, lh). Returns the stage's velocity,
    q, and its acceleration and q'.
    """
    vsx = _stage(vx, ch, pax)
    vsz = _stage(vz, ch, paz)
    cs, ss = _turn(c0, s0, ch * pth)
    qs = _stage(q, ch, pq)
    a_x, a_z, qd, _f = _free_rhs(
        vsx, vsz, 0.0, 0.0, qs, ss, cs, kk, MODE_HOERNER, g, hk, hcd0, tb, tcl, tcd,
        co[0], co[1], co[2], co[3], co[4], co[5], False, tb, tcl,
    )  # fmt: skip
    return vsx, vsz, qs, a_x, a_z, qd


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_step(px, pz, vx, vz, th, q, c0, s0, h, h6, V, kk, g, hk, hcd0, co, tb, tcl, tcd):
    """One RK4 step of a calm free-attitude Hoerner lane: :func:`run_one`'s stages, straight-line.

    ``c0``, ``s0``: cos and sin of theta at the step's start; ``co``: the pitch coefficients
    (:func:`_lane_free_stage`). Returns the end state p1x, p1z, v1x, v1z, theta1, q1, the
    cos and sin of theta1 (turned on from c0, s0 by the step's change of theta) and that change.
    """
    a1x, a1z, qd1, _f = _free_rhs(
        vx, vz, 0.0, 0.0, q, s0, c0, kk, MODE_HOERNER, g, hk, hcd0, tb, tcl, tcd,
        co[0], co[1], co[2], co[3], co[4], co[5], False, tb, tcl,
    )  # fmt: skip
    ch = 0.5 * h
    v2x, v2z, q2, a2x, a2z, qd2 = _lane_free_stage(
        vx, vz, q, c0, s0, ch, a1x, a1z, qd1, q, kk, g, hk, hcd0, co, tb, tcl, tcd
    )
    v3x, v3z, q3, a3x, a3z, qd3 = _lane_free_stage(
        vx, vz, q, c0, s0, ch, a2x, a2z, qd2, q2, kk, g, hk, hcd0, co, tb, tcl, tcd
    )
    v4x, v4z, q4, a4x, a4z, qd4 = _lane_free_stage(
        vx, vz, q, c0, s0, h, a3x, a3z, qd3, q3, kk, g, hk, hcd0, co, tb, tcl, tcd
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
            F[_KK * LANES + l], F[_CL * LANES + l], F[_CD * LANES + l],
            L[_MODE * LANES + l] != 0, MODE_HOERNER,
            F[_STH * LANES + l], F[_CTH * LANES + l], g, hk, hcd0, tb, tcl, tcd,
        )  # fmt: skip
        kx = vsx - F[_V * LANES + l]
        F[_PAX * LANES + l] = a_x
        F[_PAZ * LANES + l] = a_z
        F[_PKX * LANES + l] = kx
        F[_SKX * LANES + l] = _rk4_acc(F[_SKX * LANES + l], s, kx)
        F[_SKZ * LANES + l] = _rk4_acc(F[_SKZ * LANES + l], s, vsz)
        F[_SAX * LANES + l] = _rk4_acc(F[_SAX * LANES + l], s, a_x)
        F[_SAZ * LANES + l] = _rk4_acc(F[_SAZ * LANES + l], s, a_z)


@njit(cache=True, error_model="numpy")
def _gust_cap(P, I, gust_table, lo, hi, t_max, slack):
    """Grid points per row of the turbulent path's column block.

    The points that the step bounds can ask for in t_max at the chunk's largest release speed
    (with room for a store that speeds up, 1.5 V + 30 m/s) and the finest spacing, with room for
    the window. A row that needs more makes the path give up (the general path has no such
    limit).
    """
    vmax = 0.0
    x0 = 0.0
    dx = 1e300
    for i in range(lo, hi):
        if I[I_LEVEL, i] >= 0:
            vmax = max(vmax, abs(P[P_VX0, i]) + abs(P[P_VZ0, i]))
            x0 = max(x0, abs(P[P_X0, i]))
            dx = min(dx, gust_table[I[I_LEVEL, i], 0])
    if dx == 1e300:
        return _STEP_AHEAD + 3 * _WIN
    span = max(x0 + max(t_max, 0.0) * (1.25 * (1.5 * vmax + 30.0) + slack), 0.0)
    return int(span / dx) + _STEP_AHEAD + 3 * _WIN


@njit(cache=True, inline="always", error_model="numpy")
def _lane_free_rates(F, l, g, hk, hcd0, tb, tcl, tcd, gbuf, nbuf, gust_table, rngs, gst):
    """The rates at lane l's loaded state: the adaptive free step's first (first same as last)."""
    _v, _w, _q, _c, _s, a1x, a1z, qd1, _f = _dp_stage(
        (F[_PX * LANES + l], F[_PZ * LANES + l], F[_VX * LANES + l], F[_VZ * LANES + l],
         F[_Q * LANES + l], F[_CTH * LANES + l], F[_STH * LANES + l], 0.0),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (F[_V * LANES + l], F[_KK * LANES + l], g, hk, hcd0),
        MODE_HOERNER, tb, tcl, tcd,
        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
        False, tb, tcl, False, 1.0, 0, gbuf, nbuf, gust_table, rngs, gst, _NO_Z,
    )  # fmt: skip
    F[_A1X * LANES + l] = a1x
    F[_A1Z * LANES + l] = a1z
    F[_QD1 * LANES + l] = qd1
    F[_REJ * LANES + l] = 0.0


def _lanes_variant(TURB, GENERAL, FREE=False, DP=False):
    """The lane kernel for rows [lo, hi), compiled on its own for one set of flags.

    TURB, GENERAL, FREE (constants of the closure): none, every row is mode 0 without
    turbulence; TURB, every row is mode 0, with or without turbulence (each row's estimated gust
    points generated in a column block before the lanes start, and more before a step whose
    bound on the advance, ``slack`` in m/s in it, passes them); GENERAL, modes 0/1 and
    turbulence per lane (gust points generated stage by stage); FREE, calm rows of Hoerner's
    model with the attitude free, with DP on adaptive Dormand-Prince steps (:func:`_free_dp_step`,
    G_PITCH_TOL > 0), else on RK4's fixed steps (:func:`_lane_free_step`): two variants, so that
    each compiles one step loop (the driver is chosen by G_PITCH_TOL). The kernel returns 0, or the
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
            gbuf = np.zeros((LANES + 1, _GUST_BUF, 2))
        else:
            gbuf = np.empty((LANES + 1, 1, 2))
        gst = np.zeros((LANES, 8))
        rngs = np.zeros((LANES, 4), np.uint64)
        nbuf = np.zeros(LANES, np.int64)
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
        if TURB:
            cap = _gust_cap(P, I, gust_table, lo, hi, t_max, slack)
            _gust_plan(P, I, gust_table, lo, hi, t_max, cap, ncol, cols, colof)
        if GENERAL or TURB:
            cg = np.empty(2 * cap * COLS)
            _chunk_block(I, gust_table, seed_words, cols, hi - lo, U, Fv, cg, ncol)
        else:
            cg = np.empty(0)
        capf = float(cap)
        nxt = _lane_next(I, lo, hi, t_max, FREE)
        nact = 0
        for l in range(LANES):
            if nxt < hi:
                _lane_load(F, L, l, nxt, P, I, G, FREE)
                if FREE and DP:
                    _lane_free_rates(
                        F, l, g, hk, hcd0, tb, tcl, tcd, gbuf, nbuf, gust_table, rngs, gst
                    )
                if GENERAL:
                    _lane_gusts_load(
                        F, L, l, nxt, lo, I, gust_table, U, Fv, cg, colof, rngs, gst, gbuf, nbuf
                    )
                if TURB:
                    _lane_cols_load(F, L, l, nxt, lo, I, gust_table, ncol, colof)
                nxt = _lane_next(I, nxt + 1, hi, t_max, FREE)
            else:
                _lane_idle(F, L, l)
            nact += L[_ACTIVE * LANES + l]
        steps = 0
        while nact > 0:
            steps += 1
            if TURB:
                # gust points for the whole step, up to a bound on its earth-x advance
                need = 0.0
                over = 0.0
                for l in range(nl):
                    xe = F[_PX * LANES + l] + F[_V * LANES + l] * F[_T * LANES + l]
                    dxg = F[_GDX * LANES + l]
                    kf, f = _gust_pos_f(xe, dxg)  # (stage 1's cell and fraction)
                    F[_KB * LANES + l] = kf
                    F[_GF * LANES + l] = f
                    xb = xe + F[_H * LANES + l] * (
                        1.25 * abs(F[_VX * LANES + l]) + abs(F[_VZ * LANES + l]) + slack
                    )
                    kb = np.floor(max(xb, 0.0) * F[_IDX * LANES + l]) + 1.0
                    F[_GK * LANES + l] = kb
                    need += 1.0 if F[_NBF * LANES + l] <= kb else 0.0
                    over += 1.0 if kb + (_STEP_AHEAD + _WIN) >= capf else 0.0
                if over > 0.0:
                    return steps  # (a row would need points beyond the block)
                if need > 0.0:
                    _lanes_extend(F, L, Fv, U, cg, ncol)
                for l in range(LANES):
                    r = L[_GROW * LANES + l]
                    k = int(F[_KB * LANES + l])
                    for j in range(_WIN):
                        q = 2 * ((k + j) * COLS + r)
                        F[(_WU + j) * LANES + l] = cg[q]
                        F[(_WW + j) * LANES + l] = cg[q + 1]
                miss = 0
                for l in range(nl):
                    px, pz, vx, vz, t, V = _lane_state(F, l)
                    kk = F[_KK * LANES + l]
                    cl = F[_CL * LANES + l]
                    cd = F[_CD * LANES + l]
                    h = F[_H * LANES + l]
                    dxg = F[_GDX * LANES + l]
                    kb = F[_KB * LANES + l]
                    u0 = F[_WU * LANES + l]
                    u1 = F[(_WU + 1) * LANES + l]
                    u2 = F[(_WU + 2) * LANES + l]
                    u3 = F[(_WU + 3) * LANES + l]
                    u4 = F[(_WU + 4) * LANES + l]
                    u5 = F[(_WU + 5) * LANES + l]
                    u6 = F[(_WU + 6) * LANES + l]
                    u7 = F[(_WU + 7) * LANES + l]
                    w0 = F[_WW * LANES + l]
                    w1 = F[(_WW + 1) * LANES + l]
                    w2 = F[(_WW + 2) * LANES + l]
                    w3 = F[(_WW + 3) * LANES + l]
                    w4 = F[(_WW + 4) * LANES + l]
                    w5 = F[(_WW + 5) * LANES + l]
                    w6 = F[(_WW + 6) * LANES + l]
                    w7 = F[(_WW + 7) * LANES + l]
                    # stage 1 is in window cell 0 by the window's construction
                    p1x, p1z, v1x, v1z, jmin, jmax = _lane_step(
                        px, pz, vx, vz, t, h, h / 6.0, V, kk, cl, cd, g, hk, hcd0,
                        tb, tcl, tcd, True,
                        (dxg, kb, F[_GF * LANES + l], u0, u1, u2, u3, u4, u5, u6, u7,
                         w0, w1, w2, w3, w4, w5, w6, w7),
                    )  # fmt: skip
                    miss += (
                        (jmin < 0.0)
                        | (jmax > _WIN - 2.0)
                        | (kb + jmax + 1.0 >= F[_NBF * LANES + l])
                    )
                    _lane_close_step(
                        F, l, px, pz, vx, vz, p1x, p1z, v1x, v1z, t, h, V, t_max, dt, True
                    )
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
                        (px, pz, vx, vz, th, q, c0, s0), (a1x, a1z, qd1), t, h, tol,
                        (V, F[_KK * LANES + l], g, hk, hcd0), MODE_HOERNER, tb, tcl, tcd,
                        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
                         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
                        False, tb, tcl, False, 1.0, 0, gbuf, nbuf, gust_table, rngs, gst, _NO_Z,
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
                        F, l, px, pz, vx, vz, p1x, p1z, v1x, v1z, t, h, V, t_max, hn, acc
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
                        px, pz, vx, vz, th, F[_Q * LANES + l],
                        F[_CTH * LANES + l], F[_STH * LANES + l], h, h / 6.0, V,
                        F[_KK * LANES + l], g, hk, hcd0,
                        (F[_KM * LANES + l], F[_DL * LANES + l], F[_MUNK * LANES + l],
                         F[_CMQ * LANES + l], F[_CSD * LANES + l], F[_LH * LANES + l]),
                        tb, tcl, tcd,
                    )  # fmt: skip
                    F[_OTH * LANES + l] = th
                    F[_OQ * LANES + l] = F[_Q * LANES + l]
                    F[_TH * LANES + l] = th1
                    F[_Q * LANES + l] = q1
                    F[_CTH * LANES + l] = c1
                    F[_STH * LANES + l] = s1
                    F[_DTH * LANES + l] = dth
                    _lane_close_step(
                        F, l, px, pz, vx, vz, p1x, p1z, v1x, v1z, t, h, V, t_max, dt, True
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
                    p1x, p1z, v1x, v1z, _jmin, _jmax = _lane_step(
                        px, pz, vx, vz, t, h, h / 6.0, V, kk, cl, cd, g, hk, hcd0,
                        tb, tcl, tcd, False,
                        (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                         0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                    )  # fmt: skip
                    _lane_close_step(
                        F, l, px, pz, vx, vz, p1x, p1z, v1x, v1z, t, h, V, t_max, dt, True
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
                        F, l, px, pz, vx, vz,
                        px + h6 * F[_SKX * LANES + l], pz + h6 * F[_SKZ * LANES + l],
                        vx + h6 * F[_SAX * LANES + l], vz + h6 * F[_SAZ * LANES + l],
                        F[_T * LANES + l], F[_H * LANES + l], F[_V * LANES + l], t_max, dt, True,
                    )  # fmt: skip
            # --- rare, scalar: refinement inside the step, end of trajectory, lane refill ---
            for l in range(LANES):
                if L[_ACTIVE * LANES + l] == 0:
                    continue
                if FREE and abs(F[_DTH * LANES + l]) > _TURN_MAX:  # (as run_one)
                    F[_CTH * LANES + l] = math.cos(F[_TH * LANES + l])
                    F[_STH * LANES + l] = math.sin(F[_TH * LANES + l])
                if F[_REF * LANES + l] != 0.0:
                    V = F[_V * LANES + l]
                    dm, sm, x, z = _refine(
                        F[_OH * LANES + l],
                        F[_OPX * LANES + l],
                        F[_OPZ * LANES + l],
                        F[_OQX * LANES + l],
                        F[_OQZ * LANES + l],
                        F[_PX * LANES + l],
                        F[_PZ * LANES + l],
                        F[_VX * LANES + l] - V,
                        F[_VZ * LANES + l],
                        F[_AX * LANES + l],
                        F[_AZ * LANES + l],
                        F[_EX * LANES + l],
                        F[_EZ * LANES + l],
                        F[_IEE * LANES + l],
                    )
                    if dm < F[_BEST * LANES + l]:
                        F[_BEST * LANES + l] = dm
                        F[_TBEST * LANES + l] = F[_OT * LANES + l] + sm * F[_OH * LANES + l]
                        F[_BPX * LANES + l] = x
                        F[_BPZ * LANES + l] = z
                        if FREE:  # (cubic in the step, as run_one)
                            F[_BTH * LANES + l] = _hermite1(
                                sm,
                                F[_OH * LANES + l],
                                F[_OTH * LANES + l],
                                F[_OQ * LANES + l],
                                F[_TH * LANES + l],
                                F[_Q * LANES + l],
                            )
                if F[_DONE * LANES + l] != 0.0:
                    _lane_finish(F, L, l, out, flags, P)
                    if FREE:
                        out[O_THETA, L[_ROW * LANES + l]] = F[_BTH * LANES + l]
                    if nxt < hi:
                        _lane_load(F, L, l, nxt, P, I, G, FREE)
                        if FREE and DP:
                            _lane_free_rates(
                                F, l, g, hk, hcd0, tb, tcl, tcd, gbuf, nbuf, gust_table, rngs, gst
                            )
                        if GENERAL:
                            _lane_gusts_load(
                                F,
                                L,
                                l,
                                nxt,
                                lo,
                                I,
                                gust_table,
                                U,
                                Fv,
                                cg,
                                colof,
                                rngs,
                                gst,
                                gbuf,
                                nbuf,
                            )
                        if TURB:
                            _lane_cols_load(F, L, l, nxt, lo, I, gust_table, ncol, colof)
                        nxt = _lane_next(I, nxt + 1, hi, t_max, FREE)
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
    _lanes.__name__ = _lanes.__qualname__ = name
    return njit(cache=True, error_model="numpy")(_lanes)


#: rows [lo, hi) when every row is mode 0 without turbulence
_lanes_plain = _lanes_variant(False, False)
#: rows [lo, hi) when every row is mode 0, turbulent or not
_lanes_turb = _lanes_variant(True, False)
#: rows [lo, hi) with modes 0/1 and turbulence per lane
_lanes_general = _lanes_variant(False, True)
#: calm rows [lo, hi) of Hoerner's model with the attitude free, on adaptive steps
_lanes_free = _lanes_variant(False, False, True, True)
#: the same on RK4's fixed steps (pitch_method rk4)
_lanes_free_rk4 = _lanes_variant(False, False, True, False)


@njit(cache=True, parallel=True, error_model="numpy")
def fill_params(P, V, m, L, D, alpha, pitch, cl, cd, consts, hoerner):
    """Fill the parameter columns P (NP, n) from per-trajectory inputs, in one parallel pass.

    Parameters
    ----------
    P : float64 array, shape (NP, n)
        Written (see the module docstring for the rows).
    V, m, L, D : float64 arrays, shape (n,)
        Airspeed (m/s), store mass (kg), length (m), diameter (m).
    alpha, pitch : float64 arrays, shape (n,)
        Store angle of attack or attitude (rad); aircraft pitch attitude (rad).
    cl, cd : float64 arrays, shape (n,) (or any length when ``hoerner``)
        Constant lift and drag coefficients (1; zero when the kernel computes them in flight).
    consts : float64 array, shape (12, 1) or (12, n)
        rho (kg/m^3), tail half-thickness (m), leading edge x_A, z_A, trailing edge x_A, z_A
        (m), release offset x, z (m), release velocity x, z (m/s, relative to the aircraft),
        Hoerner k and C_D0 + dC_D0 (1); one column for all trajectories, or one each.
    hoerner : bool
        Compute the constant coefficients from alpha with Hoerner's model (:func:`_hoerner`)
        instead of taking cl, cd.
    """
    stride = 1 if consts.shape[1] > 1 else 0  # column of trajectory i: i * stride
    for i in prange(P.shape[1]):
        j = i * stride
        rho = consts[0, j]
        half_t = consts[1, j]
        lex = consts[2, j]
        lez = consts[3, j]
        tex = consts[4, j]
        tez = consts[5, j]
        R = 0.5 * math.hypot(L[i], D[i])
        c = math.cos(pitch[i])
        s = math.sin(pitch[i])
        P[P_V, i] = V[i]
        P[P_KK, i] = rho * (L[i] * D[i]) / (2.0 * m[i])
        if hoerner:
            P[P_CL, i], P[P_CD, i] = _hoerner(
                math.sin(alpha[i]), math.cos(alpha[i]), consts[10, j], consts[11, j]
            )
        else:
            P[P_CL, i] = cl[i]
            P[P_CD, i] = cd[i]
        P[P_THETA, i] = alpha[i]
        P[P_REACH, i] = R + half_t
        P[P_R, i] = R
        P[P_AX, i] = c * lex - s * lez
        P[P_AZ, i] = s * lex + c * lez
        P[P_BX, i] = c * tex - s * tez
        P[P_BZ, i] = s * tex + c * tez
        P[P_COS_A, i] = c
        P[P_SIN_A, i] = s
        P[P_XLIM, i] = tex - R - 1.0
        P[P_X0, i] = consts[6, j]
        P[P_Z0, i] = consts[7, j]
        P[P_VX0, i] = V[i] + consts[8, j]
        P[P_VZ0, i] = consts[9, j]


#: trajectories per parallel work item (many small items: costs vary with airspeed and alpha;
#: one column block of the lane kernel)
_CHUNK = COLS

# Drivers. Each is one parallel loop over column blocks (or rows) that calls one kernel
# variant directly: numba links a callee's IR into its caller and optimises and generates the
# machine code of the whole again, so every level of njit calls between a driver and a variant,
# and every variant a driver can reach, is compiled once more. The choice of variant per block
# is made in Python (run_batch), and each driver compiles only what its blocks need.


@njit(cache=True, inline="always", error_model="numpy")
def _block(starts, c, hi):
    """Column block c of a driver: its rows [b, e) and the lane count nl (0 when empty).

    The lane count reaches the lane loops as a value LLVM cannot fold to the constant LANES:
    with a constant trip count of 8 it unrolls them fully and leaves scalar code; with a
    run-time one its loop vectoriser emits packed (AVX) arithmetic across lanes.
    """
    b = starts[c]
    e = min(hi, b + COLS)
    return b, e, LANES if e > b else 0


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_plain(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The plain lane variant on the column blocks [starts[c], min(hi, starts[c] + COLS))."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_plain(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_turb(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi, gave_up):
    """The turbulent lane variant on column blocks (see :func:`_drive_plain`).

    ``gave_up[c]`` (int64) is set to the step at which block c's turbulent path gave up, or 0:
    such a block must be run again on the general path.
    """
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        gave_up[c] = _lanes_turb(
            P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, _SLACK
        )


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_general(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The general lane variant on column blocks (see :func:`_drive_plain`)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_general(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_free(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The free-attitude lane variant on column blocks (see :func:`_drive_plain`)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_free(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_free_rk4(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The free-attitude lane variant on RK4's fixed steps on column blocks (pitch_method rk4)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_free_rk4(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


#: rows per parallel work item of the reference-kernel drivers
_ROW_CHUNK = 32


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_columns(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, rows, Z, need):
    """:func:`run_column` on the listed rows (int64), 32 rows per work item, one workspace each.

    ``Z`` (``float64[n, K, 3]``): with n > 0, row i's gust innovations (:func:`run_steered`),
    ``need[i]`` receives its number of gust grid points and :data:`FLAG_SHORT` is set where that
    exceeds K; with n = 0 (``Z`` of shape (0, 0, 3)) the rows draw from their seeded streams and
    ``need`` is not touched.
    """
    n = rows.size
    steered = Z.shape[0] > 0
    K = Z.shape[1]
    for c in prange((n + _ROW_CHUNK - 1) // _ROW_CHUNK):
        ws = workspace()
        rec = np.zeros((0, 8))
        nbuf = ws[1]
        for j in range(c * _ROW_CHUNK, min(n, (c + 1) * _ROW_CHUNK)):
            i = rows[j]
            wsi = ws
            if steered:
                wsi = (ws[0], ws[1], ws[2], ws[3], ws[4], ws[5], ws[6], ws[7], ws[8], Z[i])
            nbuf[0] = 0
            fl = run_column(P, I, i, G, tb, tcl, tcd, gust_table, seed_words, out, rec, wsi)
            if steered:
                need[i] = nbuf[0] if I[I_LEVEL, i] >= 0 else 0
                if need[i] > K:
                    fl |= FLAG_SHORT
            flags[i] = fl


#: the empty innovations and counts of :func:`_drive_columns` on the seeded streams
_NO_Z = np.zeros((0, 0, 3))
_NO_NEED = np.zeros(0, np.int64)


def _blocks(I, G, lo, hi):
    """The routing of rows [lo, hi) (see :func:`run_batch`).

    Returns the rows no lane takes (:func:`_lane_eligible`: tabulated modes, free-attitude
    rows with turbulence or a C_m table, or no step to take), and the starts (int64) of the
    column blocks of COLS rows from lo that hold a lane row, for the plain, turbulent, general
    and free variants: general where a lane row of the block has the Hoerner mode with the
    attitude held, else turbulent where a lane row has turbulence, else plain; free where a
    block holds a calm free Hoerner row. A block without lane rows goes to no variant.
    """
    mode = I[I_MODE, lo:hi]
    steps = 0.0 < G[G_TMAX] - 1e-12
    lane = (mode <= MODE_HOERNER) & steps
    free = (mode == MODE_FREE_HOERNER) & (I[I_LEVEL, lo:hi] < 0) & steps
    if G[G_CM_N] > 0:
        free[:] = False
    off = np.flatnonzero(~lane & ~free).astype(np.int64) + lo
    starts = np.arange(lo, hi, COLS, dtype=np.int64)
    nb = starts.size
    pad = np.zeros(nb * COLS - (hi - lo), bool)

    def any_in_block(rows):
        return np.concatenate((rows, pad)).reshape(nb, COLS).any(axis=1)

    used = any_in_block(lane)
    general = any_in_block(lane & (mode == MODE_HOERNER))
    turb = any_in_block(lane & (I[I_LEVEL, lo:hi] >= 0))
    plain = used & ~general & ~turb
    return (
        off,
        starts[plain],
        starts[used & ~general & turb],
        starts[used & general],
        starts[any_in_block(free)],
    )


def run_batch(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo=0, hi=None):
    """Integrate the independent trajectories ``lo:hi`` (default: all) in parallel.

    ``P`` (NP, n), ``I`` (NI, n): one column per trajectory (see the module docstring and
    :func:`run_one`). Column blocks of ``COLS`` rows go to a lane variant (plain, turbulent,
    general or free: :func:`_blocks`), dynamically scheduled one block at a time (costs vary a lot with
    airspeed and alpha); a turbulent block whose path gives up is run again on the general
    path, and the rows no lane takes on :func:`run_column`. Per trajectory the arithmetic is
    exactly run_one's and the random stream depends only on its own column, so the results are
    bit-identical to run_one's, whatever the thread count, the chunking or the order of the
    columns. ``out`` (NOUT, n) and ``flags`` (n,) are written in place.
    """
    if hi is None:
        hi = P.shape[1]
    if hi <= lo:
        return
    args = (P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags)
    off, plain, turb, general, free = _blocks(I, G, lo, hi)
    with numba.parallel_chunksize(1):
        if off.size:
            _drive_columns(*args, off, _NO_Z, _NO_NEED)
        if free.size and G[G_PITCH_TOL] > 0.0:
            _drive_free(*args, free, hi)
        elif free.size:
            _drive_free_rk4(*args, free, hi)
        if plain.size:
            _drive_plain(*args, plain, hi)
        if turb.size:
            gave_up = np.zeros(turb.size, np.int64)
            _drive_turb(*args, turb, hi, gave_up)
            # (the rare bound overrun sends the block to the general path: same results)
            general = np.sort(np.concatenate((general, turb[gave_up != 0])))
        if general.size:
            _drive_general(*args, general, hi)


def run_chunk(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo, hi):
    """Rows [lo, hi) as :func:`run_batch` runs them, on one thread."""
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        run_batch(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo, hi)
    finally:
        numba.set_num_threads(old)


def calm_batch(I, G):
    """Whether :func:`run_batch_calm` may run the batch: mode 0, no turbulence, t_max > 0."""
    return bool(np.all(I[I_MODE] == 0) and np.all(I[I_LEVEL] < 0) and G[G_TMAX] - 1e-12 > 0.0)


def run_batch_calm(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo=0, hi=None):
    """:func:`run_batch` for a batch where :func:`calm_batch` holds (bit-identical results).

    Every block of such a batch takes the plain lane variant; this entry skips the routing, and
    a calm study's cold start compiles that variant alone.
    """
    if hi is None:
        hi = P.shape[1]
    if hi <= lo:
        return
    with numba.parallel_chunksize(1):
        _drive_plain(
            P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags,
            np.arange(lo, hi, COLS, dtype=np.int64), hi,
        )  # fmt: skip


@njit(cache=True, error_model="numpy")
def run_serial(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags):
    """The reference batch: run_one column by column (one thread). For tests and benchmarks."""
    ws = workspace()
    rec = np.zeros((0, 8))
    for i in range(P.shape[1]):
        flags[i] = run_column(P, I, i, G, tb, tcl, tcd, gust_table, seed_words, out, rec, ws)


def run_steered(P, I, G, tb, tcl, tcd, gust_table, seed_words, Z, out, flags, need):
    """Integrate every column of P with its gust innovations given (run_one, in parallel).

    ``Z`` (``float64[n, K, 3]``, C order): row i holds the standard-normal innovations
    ``(z_u, z_w1, z_w2)`` of trajectory i's gust grid points 0 .. K - 1, which the seeded run
    draws from the trajectory's stream (:func:`draw_innovations` returns exactly those). Rows
    without turbulence ignore it. ``out`` (NOUT, n) and ``flags`` (n,) as for
    :func:`run_batch`; ``need[i]`` receives the number of grid points trajectory i generated
    (0 without turbulence); where it exceeds K the flag :data:`FLAG_SHORT` is set (the points
    beyond K took zero innovations, so the result is not the one asked for).
    """
    rows = np.arange(P.shape[1], dtype=np.int64)
    with numba.parallel_chunksize(1):
        _drive_columns(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, rows, Z, need)


@njit(cache=True, error_model="numpy")
def draw_innovations(I, gust_table, seed_words, Z):
    """The gust innovations the seeded run draws: trajectory i's stream into ``Z[i]``.

    ``Z`` (``float64[n, K, 3]``) receives, for every turbulent column i of I (gust row >= 0,
    level with nonzero intensities), the first 3 K deviates of its stream keyed as run_one
    keys it (spawn key ``I[2:6, i]``), in the generator's order; other rows get zeros.
    """
    spawn = np.zeros(4, np.uint32)
    pool = np.zeros(4, np.uint64)
    rng = np.zeros(4, np.uint64)
    for i in range(Z.shape[0]):
        level = I[I_LEVEL, i]
        if level < 0 or gust_table[level, P_ZERO] != 0.0:
            for k in range(Z.shape[1]):
                Z[i, k, 0] = 0.0
                Z[i, k, 1] = 0.0
                Z[i, k, 2] = 0.0
            continue
        for q in range(4):
            spawn[q] = np.uint32(I[2 + q, i])
        init_stream_into(seed_words, spawn, pool, rng)
        draw_uw_innovations(rng, Z[i])
