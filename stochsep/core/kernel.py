"""Compiled trajectory kernel: a point-mass store in the vertical plane, batched over stores.

Everything here works on raw float arrays in SI units (m, s, kg, rad) and knows nothing of
files or configuration; :mod:`stochsep.engine` builds the arrays once at the boundary.

Model (MODEL.md §5, §7). Earth (air-mass) frame E, x forward, z up. The door moves at
``(V t, 0)``; the kernel integrates the store's position *relative to the door*
``p = r - (V t, 0)`` and its earth-frame velocity ``v``::

    w   = v - u_g(x_E)                       relative wind, x_E = p_x + V t
    a   = (rho S / 2m) |w| (-C_D w + C_L J w) - (0, g),     J w = (-w_z, w_x)
    p'  = v - (V, 0),   v' = a

Fixed-step classical RK4. Between steps the relative path is the cubic Hermite interpolant of
(p, p') at the two ends (fourth-order accurate, like the integrator), and the distance to the
tail chord (a fixed segment in the door-relative frame, because the aircraft flies straight at
constant attitude) is minimised over it whenever the distance has an interior minimum in the
step (its derivative changes sign from negative to positive). That is a continuous check: a
store that crosses the tail between two steps is caught.

Per-trajectory parameter rows ``P[i, :]`` (float64), by column index:

====  ==========  ====================================================================
  0   V           aircraft true airspeed (m/s)
  1   kk          rho S / (2 m) (1/m)
  2   cl          lift coefficient (hold = angle of attack) (1)
  3   cd          drag coefficient (hold = angle of attack) (1)
  4   theta       store pitch attitude (hold = pitch attitude) (rad)
  5   reach       R + tail thickness / 2: contact distance from the chord (m)
  6   R           store bounding radius (m)
  7   ax, 8 az    tail leading edge, door-relative earth axes (m)
  9   bx, 10 bz   tail trailing edge, door-relative earth axes (m)
 11   cos_a       cos(alpha_A), aircraft pitch attitude
 12   sin_a       sin(alpha_A)
 13   x_lim       aft limit in aircraft axes: trailing-edge x_A - R - 1 m (m)
 14   x0, 15 z0   initial door-relative position (m)
 16   vx0, 17 vz0 initial earth-frame velocity (m/s)
====  ==========  ====================================================================

Integer rows ``I[i, :]``: 0 aero mode (0 constant coefficients, 1 Hoerner with the attitude
held, 2 tabulated with the attitude held), 1 turbulence level row in ``gust_table``
(-1 none), 2..5 the four 32-bit spawn-key words of the trajectory's random stream.

Globals ``G``: 0 dt (s), 1 t_max (s), 2 g (m/s^2), 3 Hoerner k, 4 cd0 + delta_cd0.

Outputs ``out[i, :]``: 0 min distance to the chord minus reach = min clearance (m),
1 t_closest (s), 2 x_closest, 3 z_closest (aircraft axes, m), 4 t_end (s), 5 steps taken.
``flags[i]``: bit 0 impact, bit 1 angle of attack left the aerodynamic table.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from stochsep.core.gusts import gust_next, gust_start
from stochsep.core.rng import init_stream

NP = 18
NI = 6
NOUT = 6
FLAG_IMPACT = 1
FLAG_TABLE = 2
#: gust ring-buffer length (grid points); points are generated lazily as the store advances
_GUST_BUF = 1024
_GUST_MASK = _GUST_BUF - 1


@njit(cache=True, inline="always")
def _seg_dist(px, pz, ax, az, bx, bz):
    """Distance from point p to segment ab, and the unit normal from the segment to p."""
    ex = bx - ax
    ez = bz - az
    ee = ex * ex + ez * ez
    u = ((px - ax) * ex + (pz - az) * ez) / ee
    if u < 0.0:
        u = 0.0
    elif u > 1.0:
        u = 1.0
    dx = px - (ax + u * ex)
    dz = pz - (az + u * ez)
    d = math.sqrt(dx * dx + dz * dz)
    if d > 0.0:
        return d, dx / d, dz / d
    return 0.0, 0.0, 0.0


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def _accel(vx, vz, ug, wg, kk, cl, cd, mode, theta, g, hk, hcd0, tb, tcl, tcd):
    """Earth-frame acceleration (m/s^2) and a table-range flag."""
    wx = vx - ug
    wz = vz - wg
    wn = math.sqrt(wx * wx + wz * wz)
    flag = 0
    if mode != 0 and wn > 0.0:
        cg = wx / wn
        sg = wz / wn
        st = math.sin(theta)
        ct = math.cos(theta)
        sa = st * cg - ct * sg  # sin(theta - gamma)
        ca = ct * cg + st * sg  # cos(theta - gamma)
        if mode == 1:
            cn = hk * sa * abs(sa)
            cl = cn * ca
            cd = hk * abs(sa) ** 3 + hcd0
        else:
            a = math.atan2(sa, ca)
            if a < tb[0]:
                a = tb[0]
                flag = FLAG_TABLE
            elif a > tb[tb.shape[0] - 1]:
                a = tb[tb.shape[0] - 1]
                flag = FLAG_TABLE
            cl = _pchip_eval(a, tb, tcl)
            cd = _pchip_eval(a, tb, tcd)
    f = kk * wn
    return f * (-cd * wx - cl * wz), f * (-cd * wz + cl * wx) - g, flag


@njit(cache=True, inline="always")
def _gust_at(xe, dxg, buf, nbuf, gp, rng, gstate, tmp):
    """Gust (u_g, w_g) at earth x by linear interpolation, generating grid points lazily.

    ``buf`` (shape (_GUST_BUF, 2)) is a ring buffer holding grid point k at row
    ``k & _GUST_MASK``; ``nbuf[0]`` counts the points generated so far. The store's earth x
    only grows, and one step spans far fewer than _GUST_BUF points (checked by the engine).
    """
    if xe < 0.0:
        xe = 0.0
    s = xe / dxg
    k = int(s)
    while nbuf[0] <= k + 1:
        gust_next(gp, rng, gstate, tmp)
        j = nbuf[0] & _GUST_MASK
        buf[j, 0] = tmp[0]
        buf[j, 1] = tmp[1]
        nbuf[0] += 1
    f = s - k
    i0 = k & _GUST_MASK
    i1 = (k + 1) & _GUST_MASK
    return (
        buf[i0, 0] + f * (buf[i1, 0] - buf[i0, 0]),
        buf[i0, 1] + f * (buf[i1, 1] - buf[i0, 1]),
    )


@njit(cache=True, inline="always")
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


@njit(cache=True)
def run_one(p, ip, G, tb, tcl, tcd, gust_table, seed_words, out, rec, ws):
    """Integrate one trajectory.

    Parameters
    ----------
    p : float64 array, shape (NP,)
        Parameter row (see module docstring).
    ip : int64 array, shape (NI,)
        Integer row.
    G : float64 array, shape (5,)
        Globals.
    tb, tcl, tcd : float64 arrays, shapes (m,), (4, m-1), (4, m-1)
        Aerodynamic table as piecewise cubics over alpha (rad); unused unless mode 2.
    gust_table : float64 array, shape (n_levels, n_gust_params)
        Gust-model parameter vectors (see :func:`stochsep.turbulence.gust_parameters`).
    seed_words : uint32 array
        The study seed as 32-bit words (the stream's SeedSequence entropy).
    out : float64 array, shape (NOUT,)
        Written: min clearance, t_closest, x_closest, z_closest, t_end, steps.
    rec : float64 array, shape (n_rec, 8)
        When n_rec > 0, row j receives the state after j steps: t, door-relative x, z,
        earth-frame vx, vz, u_g, w_g at the store, clearance; recording stops at n_rec rows.
    ws : Workspace
        Scratch arrays from :func:`workspace`, reused across trajectories (no allocation in
        the loop).

    Returns
    -------
    int
        Flags: bit 0 impact, bit 1 the angle of attack left the aerodynamic table.
    """
    V = p[0]
    kk = p[1]
    cl = p[2]
    cd = p[3]
    theta = p[4]
    reach = p[5]
    ax = p[7]
    az = p[8]
    bx = p[9]
    bz = p[10]
    ca = p[11]
    sa = p[12]
    x_lim = p[13]
    mode = ip[0]
    level = ip[1]
    dt = G[0]
    t_max = G[1]
    g = G[2]
    hk = G[3]
    hcd0 = G[4]
    flags = 0

    turbulent = level >= 0
    buf, nbuf, gstate, tmp, rng, spawn = ws
    gp = gust_table[max(level, 0)]
    dxg = gp[0]
    if turbulent:
        for j in range(4):
            spawn[j] = np.uint32(ip[2 + j])
        st = init_stream(seed_words, spawn)
        for j in range(4):
            rng[j] = st[j]
        gust_start(gp, rng, gstate, tmp)
        buf[0, 0] = tmp[0]
        buf[0, 1] = tmp[1]
        nbuf[0] = 1

    t = 0.0
    px = p[14]
    pz = p[15]
    vx = p[16]
    vz = p[17]
    ug = 0.0
    wg = 0.0
    if turbulent:
        ug, wg = _gust_at(px, dxg, buf, nbuf, gp, rng, gstate, tmp)
    d0, n0x, n0z = _seg_dist(px, pz, ax, az, bx, bz)
    best = d0
    tbest = 0.0
    bpx = px
    bpz = pz
    nrec = rec.shape[0]
    if nrec > 0:
        rec[0, 0] = t
        rec[0, 1] = px
        rec[0, 2] = pz
        rec[0, 3] = vx
        rec[0, 4] = vz
        rec[0, 5] = ug
        rec[0, 6] = wg
        rec[0, 7] = d0 - reach
    steps = 0
    while t < t_max - 1e-12:
        h = dt
        if t + h > t_max:
            h = t_max - t
        # --- classical RK4 on (p, v); gusts sampled at the stage's earth x ---
        if turbulent:
            ug, wg = _gust_at(px + V * t, dxg, buf, nbuf, gp, rng, gstate, tmp)
        a1x, a1z, f1 = _accel(vx, vz, ug, wg, kk, cl, cd, mode, theta, g, hk, hcd0, tb, tcl, tcd)
        k1px = vx - V
        k1pz = vz
        v2x = vx + 0.5 * h * a1x
        v2z = vz + 0.5 * h * a1z
        if turbulent:
            ug, wg = _gust_at(
                px + 0.5 * h * k1px + V * (t + 0.5 * h), dxg, buf, nbuf, gp, rng, gstate, tmp
            )
        a2x, a2z, f2 = _accel(v2x, v2z, ug, wg, kk, cl, cd, mode, theta, g, hk, hcd0, tb, tcl, tcd)
        k2px = v2x - V
        k2pz = v2z
        v3x = vx + 0.5 * h * a2x
        v3z = vz + 0.5 * h * a2z
        if turbulent:
            ug, wg = _gust_at(
                px + 0.5 * h * k2px + V * (t + 0.5 * h), dxg, buf, nbuf, gp, rng, gstate, tmp
            )
        a3x, a3z, f3 = _accel(v3x, v3z, ug, wg, kk, cl, cd, mode, theta, g, hk, hcd0, tb, tcl, tcd)
        k3px = v3x - V
        k3pz = v3z
        v4x = vx + h * a3x
        v4z = vz + h * a3z
        if turbulent:
            ug, wg = _gust_at(px + h * k3px + V * (t + h), dxg, buf, nbuf, gp, rng, gstate, tmp)
        a4x, a4z, f4 = _accel(v4x, v4z, ug, wg, kk, cl, cd, mode, theta, g, hk, hcd0, tb, tcl, tcd)
        k4px = v4x - V
        k4pz = v4z
        flags |= f1 | f2 | f3 | f4
        h6 = h / 6.0
        p1x = px + h6 * (k1px + 2.0 * k2px + 2.0 * k3px + k4px)
        p1z = pz + h6 * (k1pz + 2.0 * k2pz + 2.0 * k3pz + k4pz)
        v1x = vx + h6 * (a1x + 2.0 * a2x + 2.0 * a3x + a4x)
        v1z = vz + h6 * (a1z + 2.0 * a2z + 2.0 * a3z + a4z)
        q0x = vx - V
        q0z = vz
        q1x = v1x - V
        q1z = v1z
        # --- continuous clearance check over the step ---
        d1, n1x, n1z = _seg_dist(p1x, p1z, ax, az, bx, bz)
        if d1 < best:
            best = d1
            tbest = t + h
            bpx = p1x
            bpz = p1z
        if n0x * q0x + n0z * q0z < 0.0 and n1x * q1x + n1z * q1z > 0.0:
            # the distance has an interior minimum: bisect on the sign of its derivative
            lo = 0.0
            hi = 1.0
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                x, z, dx, dz = _hermite(mid, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
                dm, nmx, nmz = _seg_dist(x, z, ax, az, bx, bz)
                if dm == 0.0:
                    lo = mid
                    hi = mid
                    break
                if nmx * dx + nmz * dz < 0.0:
                    lo = mid
                else:
                    hi = mid
            sm = 0.5 * (lo + hi)
            x, z, dx, dz = _hermite(sm, h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z)
            dm, nmx, nmz = _seg_dist(x, z, ax, az, bx, bz)
            if dm < best:
                best = dm
                tbest = t + sm * h
                bpx = x
                bpz = z
        t += h
        steps += 1
        px = p1x
        pz = p1z
        vx = v1x
        vz = v1z
        n0x = n1x
        n0z = n1z
        if nrec > 0 and steps < nrec:
            rec[steps, 0] = t
            rec[steps, 1] = px
            rec[steps, 2] = pz
            rec[steps, 3] = vx
            rec[steps, 4] = vz
            if turbulent:
                ug, wg = _gust_at(px + V * t, dxg, buf, nbuf, gp, rng, gstate, tmp)
            rec[steps, 5] = ug if turbulent else 0.0
            rec[steps, 6] = wg if turbulent else 0.0
            rec[steps, 7] = d1 - reach
        # --- termination: aft of the trailing edge by more than R + 1 m ---
        if ca * px + sa * pz < x_lim:
            break
    out[0] = best - reach
    out[1] = tbest
    out[2] = ca * bpx + sa * bpz
    out[3] = -sa * bpx + ca * bpz
    out[4] = t
    out[5] = steps
    if best <= reach:
        flags |= FLAG_IMPACT
    return flags


@njit(cache=True)
def workspace():
    """Scratch arrays for :func:`run_one`: gust ring buffer, counters, gust and RNG state."""
    return (
        np.empty((_GUST_BUF, 2)),
        np.zeros(1, np.int64),
        np.zeros(8),
        np.zeros(3),
        np.zeros(4, np.uint64),
        np.zeros(4, np.uint32),
    )


_CHUNK = 64


@njit(cache=True, parallel=True)
def run_batch(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags):
    """Integrate ``P.shape[0]`` independent trajectories in parallel (see :func:`run_one`).

    Each trajectory's arithmetic and random stream depend only on its own rows, so results
    are bit-identical whatever the thread count, the chunking or the order of the rows.
    """
    n = P.shape[0]
    nchunk = (n + _CHUNK - 1) // _CHUNK
    for c in prange(nchunk):
        rec = np.zeros((0, 8))
        ws = workspace()
        for i in range(c * _CHUNK, min(n, (c + 1) * _CHUNK)):
            flags[i] = run_one(P[i], I[i], G, tb, tcl, tcd, gust_table, seed_words, out[i], rec, ws)
