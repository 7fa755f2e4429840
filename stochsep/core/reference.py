"""The reference kernel: one trajectory, every mode, scalar (:func:`run_one`).

Model (theory §4.1, §6). Earth (air-mass) frame E, x forward, z up. The door moves at
``(V t, 0)``; the kernel integrates the store's position *relative to the door*
``p = r - (V t, 0)`` and its earth-frame velocity ``v``::

    w   = v - u_g(x_E)                       relative wind, x_E = p_x + V t
    a   = (rho S / 2m) |w| (-C_D w + C_L J w) - (0, g),     J w = (-w_z, w_x)
    p'  = v - (V, 0),   v' = a

Fixed-step classical RK4; a free attitude (theory §4.2) by default on adaptive
Dormand-Prince 5(4) steps instead (theory §4.3; G_PITCH_TOL > 0, a rejected step retried from
the same state). Between steps the relative path is the cubic Hermite interpolant of (p, p')
at the two ends (fourth-order accurate, like the integrator), and the distance to the tail
chord (a fixed segment in the door-relative frame, because the aircraft flies straight at
constant attitude) is minimised over it whenever the distance has an interior minimum in the
step (theory §6.2, :mod:`stochsep.core.clearance`): a store that crosses the tail between two
steps is caught. The trajectory ends aft of the trailing edge or at t_max (theory §6.3).

The lane variants (:mod:`stochsep.core.lanes`) perform, per trajectory, exactly this
kernel's floating-point operations in the same order; it runs the rows no lane takes
(tabulated modes, a free attitude in turbulence or with a C_m table, steered innovations) and
:func:`stochsep.trajectory`'s records.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import (
    GUST_BUF,
    _air_at,
    _start_gusts,
    _start_gusts_given,
)
from stochsep.core.aircraft import _aircraft_deviate, _door, _door_at, _plunge_cell_of
from stochsep.core.clearance import (
    _hermite1,
    _refine,
    _seg_d2,
)
from stochsep.core.flow import _flow_record
from stochsep.core.integrators import (
    _DP_A,
    _DP_C,
    _DP_E,
    _H_MIN,
    _TURN_MAX,
    _dp_err,
    _dp_next,
    _dp_stage,
    _rk4_acc,
    _stage,
    _stage_x,
    _turn,
)
from stochsep.core.layout import (
    FLAG_IMPACT,
    FLOW_NONE,
    G_CM_N,
    G_DT,
    G_G,
    G_HCD0,
    G_HK,
    G_PITCH_DT,
    G_PITCH_TOL,
    G_PLUNGE,
    G_TMAX,
    I_LEVEL,
    I_MODE,
    I_SPAWN,
    MODE_FREE_HOERNER,
    N_SPAWN,
    NG,
    NI,
    NOUT,
    NP_FREE,
    NREC,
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
    P_LAG,
    P_LH,
    P_MUNK,
    P_PK1,
    P_PK2,
    P_PL3,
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
    R_CLEARANCE,
    R_DZ,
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
from stochsep.core.physics import (
    _free_rhs,
    _rhs,
)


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
    co = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if free:
        dt = G[G_PITCH_DT]
        q = p[P_Q0]
        co = (p[P_KM], p[P_DL], p[P_MUNK], p[P_CMQ], p[P_CS], p[P_LH])
    th = theta

    turbulent = level >= 0
    bufs, nbuf, gst, pool, rngs, spawn, _p, _i, _o, aws, Z = ws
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
    gs = (dxg, row, bufs, nbuf, gust_table, rngs, gst, Z)  # (the gust source)
    plunge = turbulent and G[G_PLUNGE] != 0.0
    ac, vd = _plunge_start(p, ip, seed_words, plunge, gst[0], Z, aws, gs, pool)
    vd0 = vd
    vz += vd  # (the store leaves the door with the aircraft's vertical velocity)
    flow, fl = _flow_record(G, (V, p[P_CLA], ca, sa))  # (stochsep.core.air._with_flow's)
    ug, wg = _air_at(px, pz, px + _door(0.0, V)[0], turbulent, gs, FLOW_NONE, fl)
    tail = (ax, az, ex, ez, iee)  # (the chord: clearance.py's record)
    d0, n0x, n0z = _seg_d2(px, pz, tail)
    best = d0  # squared distances until the end
    tbest = 0.0
    bpx = px
    bpz = pz
    bth = th
    bdz = 0.0
    nrec = rec.shape[0]
    if nrec > 0:
        _record(rec, 0, (t, px, pz, vx, vz, ug, wg, math.sqrt(d0) - reach, th, q, 0.0))
    # the tabulated C_m(alpha) of a free attitude, from G's tail (layout.G_CM_N)
    cmt, cmb, cmc = _cm_table(G, free, tb, tcl)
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
    ae = (V, kk, g, hk, hcd0)
    phys = ((tb, tcl, tcd), co, (cmt, cmb, cmc))
    if dp:
        _v, _w, _q, _c, _s, a1x, a1z, qd1, f = _dp_stage(
            (px, pz, vx, vz, q, c0, s0, 0.0), (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            ae, cmode, phys[0], phys[1], phys[2], turbulent, gs, flow, fl,
        )  # fmt: skip
        flags |= f
    air = (turbulent, gs, flow, fl, ac)
    dz1 = 0.0
    while t < t_max - 1e-12:
        h = hdp if dp else dt
        if t + h > t_max:
            h = t_max - t
        qa = q  # (the pitch rate at the step's start: theta's path over the step)
        if dp:
            p1x, p1z, v1x, v1z, th1, q1, c1, s1, dth, k7, num, den, f, door1 = _run_one_dp_step(
                (px, pz, vx, vz, th, q, c0, s0), (a1x, a1z, qd1), (t, h, tol, vd), ae, cmode,
                phys, air, (K, inc),
            )  # fmt: skip
            ok = not (num > den) or h <= _H_MIN  # (the step is taken)
            hdp = _dp_next(h, num, den, rejected or not ok, hmax)
            if not ok:
                rejected = True
                continue
            rejected = False
            flags |= f
            a1x, a1z, qd1 = k7
            c0 = c1
            s0 = s1
            if abs(dth) > _TURN_MAX:
                c0 = math.cos(th1)
                s0 = math.sin(th1)
            q = q1
        else:
            p1x, p1z, v1x, v1z, th1, q, c0, s0, f, door1 = _run_one_rk4_step(
                (px, pz, vx, vz, th, q, c0, s0), (t, h, vd), ae, (mode, cmode, free),
                (cl, cd, sth, cth), phys, air,
            )  # fmt: skip
            flags |= f
        dz1, vdz1 = door1  # (the door's plunge and its rate at the step's end)
        q0x = vx - V
        q0z = vz - vd
        q1x = v1x - V
        q1z = v1z - vdz1
        vd = vdz1
        # --- continuous clearance check over the step ---
        d1, n1x, n1z = _seg_d2(p1x, p1z, tail)
        if d1 < best:
            best = d1
            tbest = t + h
            bpx = p1x
            bpz = p1z
            bth = th1
            bdz = dz1
        if n0x * q0x + n0z * q0z < 0.0 and n1x * q1x + n1z * q1z > 0.0:
            # the distance has an interior minimum: safeguarded Newton on its derivative
            dm, sm, x, z = _refine((h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z), tail)
            if dm < best:
                best = dm
                tbest = t + sm * h
                bpx = x
                bpz = z
                bth = _hermite1(sm, h, th, qa, th1, q)  # (cubic in the step, as the path)
                if plunge:
                    bdz = _door_at(tbest, V, ac, gs)[1]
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
            ug, wg = _air_at(px, pz, px + _door(t, V)[0], turbulent, gs, FLOW_NONE, fl)
            _record(rec, steps, (t, px, pz, vx, vz, ug, wg, math.sqrt(d1) - reach, th, q, dz1))
        # --- termination: aft of the trailing edge by more than R + 1 m ---
        if ca * px + sa * pz < x_lim:
            break
    return flags | _write_out(
        out, (best, reach, tbest, bpx, bpz, bth, bdz), (ca, sa), (t, steps, vd0)
    )


@njit(cache=True, inline="always", error_model="numpy")
def _cm_table(G, free, tb, tcl):
    """The tabulated C_m(alpha) of a free attitude from G's tail (layout.G_CM_N): (on, breaks, pieces).

    Without one, ``tb`` and ``tcl`` stand in (never read).
    """
    ncm = int(G[G_CM_N]) if free else 0
    if ncm > 0:
        return True, G[NG : NG + ncm], G[NG + ncm : NG + ncm + 4 * (ncm - 1)].reshape((4, ncm - 1))
    return False, tb, tcl


@njit(cache=True, inline="always", error_model="numpy")
def _write_out(out, best, axes, end):
    """Write :func:`run_one`'s outputs; return the impact flag.

    ``best`` = (squared distance, reach, t, x, z, theta, plunge d) of the closest approach
    (door-relative earth axes), ``axes`` = (cos, sin) of the aircraft's attitude, ``end`` =
    (t_end, steps, the aircraft's plunge rate at release).
    """
    d2, reach, tbest, bpx, bpz, bth, bdz = best
    ca, sa = axes
    t, steps, vd0 = end
    dist = math.sqrt(d2)
    out[O_CLEARANCE] = dist - reach
    out[O_T] = tbest
    out[O_X] = ca * bpx + sa * bpz
    out[O_Z] = -sa * bpx + ca * bpz
    out[O_T_END] = t
    out[O_STEPS] = steps
    out[O_THETA] = bth
    out[O_VZA0] = vd0
    out[O_DZA] = bdz
    return FLAG_IMPACT if dist <= reach else 0


@njit(cache=True, inline="always", error_model="numpy")
def _record(rec, j, row):
    """Row j of a trajectory's record: ``row`` in the columns ``R_*``.

    ``row`` = (t, x, z, vx, vz, u_g, w_g, clearance, theta, q, d); theta and q only in a
    record of NREC columns or more, the door's plunge d in one of NREC_DOOR.
    """
    rec[j, R_T] = row[0]
    rec[j, R_X] = row[1]
    rec[j, R_Z] = row[2]
    rec[j, R_VX] = row[3]
    rec[j, R_VZ] = row[4]
    rec[j, R_UG] = row[5]
    rec[j, R_WG] = row[6]
    rec[j, R_CLEARANCE] = row[7]
    if rec.shape[1] >= NREC:
        rec[j, R_THETA] = row[8]
        rec[j, R_Q] = row[9]
    if rec.shape[1] > R_DZ:
        rec[j, R_DZ] = row[10]


@njit(cache=True, inline="always", error_model="numpy")
def _run_one_rk4_step(y, tt, ae, modes, coefs, phys, air):
    """One classical RK4 step of :func:`run_one` on (p, v), and (theta, q) when free.

    Stage s starts from the step's state advanced by ch = 0, h/2, h/2, h along the previous
    stage's rates, with the air at its point (:func:`stochsep.core.air._air_at`); the sums
    accumulate k1 + 2 k2 + 2 k3 + k4 as :func:`_rk4_sum` does. A free attitude's stages take
    the cos and sin of their theta by turning those of the step's start (:func:`_turn`), and
    the step's end turns them on by the step's change of theta (from libm after a turn of more
    than _TURN_MAX): no libm call in the lanes' step loop (:func:`_lane_free_step`).

    ``y`` = (px, pz, vx, vz, theta, q, c0, s0) at the step's start, ``tt`` = (t, h, the door's
    vertical velocity at t), ``ae`` =
    (V, kk, g, hk, hcd0), ``modes`` = (mode, cmode, free), ``coefs`` = (cl, cd, sth, cth) (the
    row's constant coefficients and held attitude), ``phys`` = (tab, co, cmtab), ``air`` =
    (gusty, gs, flow, fl, ac) (:func:`_air_at`; ``ac`` the aircraft's motion,
    :func:`stochsep.core.aircraft._door_at`, evaluated once at t + h/2 for stages 2 and 3 and
    once at t + h). Returns the end state p1x, p1z, v1x, v1z, theta1, q1, the cos and sin of
    theta1, the stages' flags and the door's (d, d') at t + h.
    """
    px, pz, vx, vz, th, q, c0, s0 = y
    t, h, vdz = tt
    V, kk, g, hk, hcd0 = ae
    mode, cmode, free = modes
    cl, cd, sth, cth = coefs
    gusty, gs, flow, fl, ac = air
    flags = 0
    a_x = a_z = kx = kz = qs = qd = 0.0
    skx = skz = sax = saz = sq = sqd = 0.0
    cs = c0
    ss = s0
    # the door's vertical velocity at the stages' times t, t + h/2 (twice) and t + h (it does
    # not depend on the store's state), and its plunge at t + h
    vd0 = vdz
    vdm = vd1 = dz1 = 0.0
    if ac[0]:
        vdm = _door_at(t + 0.5 * h, V, ac, gs)[3]
        _xd, dz1, _vx, vd1 = _door_at(t + h, V, ac, gs)
    for s in range(4):
        ch = h if s == 3 else 0.5 * h
        if s == 0:
            vsx = vx
            vsz = vz
            pxs = px
            pzs = pz
            xs = px + _door(t, V)[0]
            qs = q
        else:
            vsx = _stage(vx, ch, a_x)
            vsz = _stage(vz, ch, a_z)
            pxs = _stage(px, ch, kx)
            pzs = _stage(pz, ch, kz)
            xs = _stage_x(px, t, V, ch, kx)
            cs, ss = _turn(c0, s0, ch * qs)  # (theta + ch q of the previous stage)
            qs = _stage(q, ch, qd)
        ug, wg = _air_at(pxs, pzs, xs, gusty, gs, flow, fl)
        if free:
            a_x, a_z, qd, f = _free_rhs(
                vsx, vsz, ug, wg, (qs, ss, cs), kk, cmode, (g, hk, hcd0), phys[0], phys[1],
                phys[2],
            )  # fmt: skip
        else:
            a_x, a_z, _sa, _ca, _cl, _cd, _wn, f = _rhs(
                vsx, vsz, ug, wg, (kk, cl, cd), (mode != 0, sth, cth), mode, (g, hk, hcd0),
                phys[0],
            )  # fmt: skip
        flags |= f
        vdz = vd0 if s == 0 else (vd1 if s == 3 else vdm)  # (the door's velocity (V, d'))
        kx = vsx - V
        kz = vsz - vdz
        skx = _rk4_acc(skx, s, kx)
        skz = _rk4_acc(skz, s, kz)
        sax = _rk4_acc(sax, s, a_x)
        saz = _rk4_acc(saz, s, a_z)
        sq = _rk4_acc(sq, s, qs)
        sqd = _rk4_acc(sqd, s, qd)
    h6 = h / 6.0
    th1 = th
    if free:
        dth = h6 * sq
        th1 = th + dth
        c0, s0 = _turn(c0, s0, dth)
        if abs(dth) > _TURN_MAX:
            c0 = math.cos(th1)
            s0 = math.sin(th1)
        q = q + h6 * sqd
    end = (px + h6 * skx, pz + h6 * skz, vx + h6 * sax, vz + h6 * saz)
    return end[0], end[1], end[2], end[3], th1, q, c0, s0, flags, (dz1, vd1)


@njit(cache=True, inline="always", error_model="numpy")
def _run_one_dp_step(y, k1, tt, ae, cmode, phys, air, scratch):
    """One Dormand-Prince 5(4) step of :func:`run_one`: :func:`_free_dp_step` as a stage loop.

    One inlined stage (:func:`_dp_stage`, a seventh of the code to compile), each sum in its
    order and without its zero terms: the same arithmetic as the lanes' step. ``y`` = (px, pz,
    vx, vz, theta, q, c0, s0) at the step's start, ``k1`` = (a1x, a1z, qd1) its rates (first
    same as last), ``tt`` = (t, h, tol), ``ae`` = (V, kk, g, hk, hcd0), ``phys`` = (tab, co,
    cmtab), ``air`` = (gusty, gs, flow, fl) as :func:`_dp_stage`'s, ``scratch`` = (K, inc): the
    stages' rates (6, 7) and a stage's increments (6,); with ``ac`` in ``air``, the door's
    velocity at each stage's time (:func:`stochsep.core.aircraft._door_at`). Returns the end state p1x, p1z, v1x, v1z, theta1, q1,
    its cos and sin, the change of theta, the end's rates (a7x, a7z, qd7), the error as num,
    den (:func:`_dp_err`), the stages' flags and the door's (d, d') at t + h.
    """
    px, pz, vx, vz, th, q, c0, s0 = y
    a1x, a1z, qd1 = k1
    t, h, tol, vdz = tt
    V = ae[0]
    gusty, gs, flow, fl, ac = air
    K, inc = scratch
    K[0, 0] = vx - V
    K[1, 0] = vz - vdz
    K[2, 0] = a1x
    K[3, 0] = a1z
    K[4, 0] = q
    K[5, 0] = qd1
    y0 = (px, pz, vx, vz, q, c0, s0, t)
    dz1 = 0.0
    p1x = p1z = v1x = v1z = th1 = q1 = dth = 0.0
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
            y0, (_DP_C[i] * h, inc[0], inc[1], inc[2], inc[3], inc[5], inc[4]),
            ae, cmode, phys[0], phys[1], phys[2], gusty, gs, flow, fl,
        )  # fmt: skip
        f |= fs
        if i < 6:  # (stage 7's time is stage 6's, t + h)
            _xd, dz1, _vx, vdz = _door_at(t + _DP_C[i] * h, V, ac, gs)
        K[0, i] = vsx - V
        K[1, i] = vsz - vdz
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
    return p1x, p1z, v1x, v1z, th1, q1, c1, s1, dth, (a7x, a7z, qd7), num, den, f, (dz1, vdz)


@njit(cache=True, error_model="numpy")
def workspace():
    """Scratch arrays for :func:`run_one` and :func:`run_column`.

    For :func:`run_one`: gust ring buffer, counter, gust state, RNG pool, RNG state and spawn
    key; one parameter, integer and output column for :func:`run_column`; the aircraft's
    plunge ring buffer, its count, its stream's spawn key and state (:func:`_plunge_start`);
    and the (empty) gust innovations, which select the seeded stream.
    """
    return (
        np.empty((1, GUST_BUF, 2)),
        np.zeros(1, np.int64),
        np.zeros((1, 8)),
        np.zeros(4, np.uint64),
        np.zeros((1, 4), np.uint64),
        np.zeros(4, np.uint32),
        np.zeros(NP_FREE),
        np.zeros(NI, np.int64),
        np.zeros(NOUT),
        (np.zeros((GUST_BUF, 2)), np.zeros(1, np.int64), np.zeros(N_SPAWN + 1, np.uint32),
         np.zeros(4, np.uint64)),
        np.zeros((0, 3)),
    )  # fmt: skip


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


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_start(p, ip, seed_words, plunge, gst, Z, aws, gs, pool):
    """The aircraft's motion record ``ac`` of :func:`stochsep.core.aircraft._door_at`, and dd(0).

    With the plunge (theory §4.5) the rate at grid point 0 comes from the joint stationary
    distribution of the w filter's state s (``gst[1:3]``, just drawn) and the lag:
    ``dd = P_PK1 s1 + P_PK2 s2 + P_PL3 z_a``, z_a from the aircraft's stream
    (:func:`stochsep.core.aircraft._aircraft_deviate`) or, steered, ``Z[0, 3]``; the lag then
    runs along the field to the wing's x at release, where d = 0. Without it: (False, ...), 0.
    """
    ab, na, spawn_a, rng_a = aws
    if not plunge:
        return (False, (1.0, 1.0, 1.0), 0.0, 0.0, ab, na), 0.0
    if Z.shape[0] > 0:
        za = Z[0, 3]
    else:
        for q in range(N_SPAWN):
            spawn_a[q] = np.uint32(ip[I_SPAWN + q])
        za = _aircraft_deviate(seed_words, spawn_a, pool, rng_a)
    ab[0, 0] = p[P_PK1] * gst[1] + p[P_PK2] * gst[2] + p[P_PL3] * za
    ab[0, 1] = 0.0
    na[0] = 1
    cell = _plunge_cell_of(gs[0], p[P_LAG], p[P_V])
    ac0 = (True, cell, p[P_XW0], 0.0, ab, na)
    _x, d0, _vx, vd = _door_at(0.0, p[P_V], ac0, gs)
    return (True, cell, p[P_XW0], d0, ab, na), vd
