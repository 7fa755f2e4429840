"""The physics of a stage: aerodynamic coefficients, force and moment, and the right-hand sides.

Earth (air-mass) frame, x forward, z up, SI units. The translation (theory §4.1):
``a = kk |w| (-C_D w + C_L J w) - (0, g)`` with the relative wind ``w = v - u_g`` and
``J w = (-w_z, w_x)``; Hoerner's coefficients (theory §3.1) in normal-force form
(:func:`_crossflow`) or a table (theory §3.2, :func:`_table_coefficients`); the pitch
acceleration of a free attitude (theory §4.2, :func:`_pitch_rhs`, :func:`_free_rhs`). Each
is an inlined function that every path calls: :func:`_rhs` for an attitude or angle of attack
held, :func:`_free_rhs` for a free attitude.
"""

from __future__ import annotations

import math

from numba import njit

from stochsep.core.layout import (
    FLAG_CM_TABLE,
    FLAG_TABLE,
    MODE_HOERNER,
)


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

    theory §4.1 with Eq. 4's C_L = k sin(alpha)|sin(alpha)| cos(alpha) and C_D = k|sin(alpha)|^3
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
def _rhs(vx, vz, ug, wg, coef, att, cmode, env, tab):
    """The translation's right-hand side: earth-frame acceleration (m/s^2) of the store.

    theory §4.1: a = kk |w| (-C_D w + C_L w_perp) - g e_z with the relative wind w = v - u_g
    (v = (vx, vz), u_g = (ug, wg), m/s). The records (tuples): ``coef`` = (kk, cl, cd), the
    row's rho S / (2 m) (1/m) and constant coefficients; ``att`` = (held, st, ct); ``env`` =
    (g, hk, hcd0), gravity (m/s^2), Hoerner's k and C_D0 + dC_D0; ``tab`` = (tb, tcl, tcd), the
    aerodynamic table (breaks and PCHIP pieces of C_L, C_D). With ``held`` the coefficients
    follow the attitude (st, ct: sin, cos of theta; the angle of attack is theta - gamma_w):
    ``cmode`` MODE_HOERNER, Hoerner's crossflow model, otherwise the table; without it they are
    the row's constants ``cl``, ``cd`` (the angle of attack held).
    Every kernel variant's translation calls this one function, or, for a free attitude,
    :func:`_free_rhs`; Hoerner's model with the attitude held takes its acceleration from
    :func:`_crossflow`, as the free attitude does, so that ``free`` without a moment reduces
    to ``pitch_attitude`` exactly.

    Returns
    -------
    ax, az : float
        Acceleration (m/s^2).
    sa, ca : float
        sin and cos of the angle of attack with a table (0, 1 when not ``held``, with
        Hoerner's model, or |w| = 0: no caller reads them there).
    cl, cd : float
        The coefficients used (0, 0 with Hoerner's model and the attitude held, whose
        acceleration :func:`_crossflow` computes without them).
    wn : float
        |w| (m/s).
    flag : int
        FLAG_TABLE when the angle of attack left the table (clamped), else 0.
    """
    kk, cl, cd = coef
    held, st, ct = att
    g, hk, hcd0 = env
    wx = vx - ug
    wz = vz - wg
    wn = math.sqrt(wx * wx + wz * wz)
    flag = 0
    sa = 0.0
    ca = 1.0
    if held and wn > 0.0:
        if cmode == MODE_HOERNER:
            # (the normal-force form needs no angle: sa, ca, cl, cd are returned as 0, 1, 0, 0)
            a_x, a_z, _S, _C = _crossflow(wx, wz, wn, st, ct, kk, hk, hcd0)
            return a_x, a_z - g, sa, ca, 0.0, 0.0, wn, flag
        cg = wx / wn
        sg = wz / wn
        sa = st * cg - ct * sg  # sin(theta - gamma)
        ca = ct * cg + st * sg  # cos(theta - gamma)
        cl, cd, flag = _table_coefficients(sa, ca, tab[0], tab[1], tab[2])
    f = kk * wn
    return f * (-cd * wx - cl * wz), f * (-cd * wz + cl * wx) - g, sa, ca, cl, cd, wn, flag


@njit(cache=True, inline="always", error_model="numpy")
def _pitch_rhs(sa, ca, cl, cd, wn, q, co, cmtab):
    """Pitch acceleration q' (rad/s^2) of a free attitude, from :func:`_rhs`'s outputs, and a flag.

    The form of the tabulated aerodynamics (:func:`_free_rhs`; Hoerner's model has its own).

    theory §4.2: ``q' = km |w| (|w| C_m + C_mq q lh)`` with ``C_m = -C_N dl + munk sin 2
    alpha`` (C_N = C_L cos alpha + C_D sin alpha, the normal-force coefficient), plus with
    ``cmt`` the tabulated C_m(alpha) (breaks ``cmb``, pieces ``cmc``; the engine then sets
    dl = munk = 0), and ``C_mq = cmq0 - cs |sin alpha|``; 0 when |w| = 0. The coefficients are
    the row's P_KM, P_DL, P_MUNK, P_CMQ, P_CS and P_LH (:mod:`stochsep.core.layout`). The flag
    is FLAG_CM_TABLE when alpha left the C_m table (clamped to its range), else 0. The records:
    ``co`` = (km, dl, munk, cmq0, cs, lh), ``cmtab`` = (cmt, cmb, cmc).
    """
    km, dl, munk, cmq0, cs, lh = co
    cmt, cmb, cmc = cmtab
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
def _free_rhs(vx, vz, ug, wg, rot, kk, cmode, env, tab, co, cmtab):
    """The right-hand side of a free attitude: acceleration (m/s^2), q' (rad/s^2) and a flag.

    Hoerner's model (``cmode`` MODE_HOERNER) in normal-force form (:func:`_crossflow`): q' =
    km (-dl S (k|S| + cd0 |w|) + 2 munk S C + (cmq0 |w| - cs |S|) q lh), which is
    :func:`_pitch_rhs` with C_N |w|^2 = S (k|S| + cd0 |w|), |w|^2 sin 2 alpha = 2 S C and
    |w| |sin alpha| = |S|, plus km |w|^2 C_m(alpha) with a C_m table (``cmt``). The tabulated
    aerodynamics go through :func:`_rhs` and :func:`_pitch_rhs`. The flag is :func:`_rhs`'s
    and :func:`_pitch_rhs`'s. The records: ``rot`` = (q, st, ct), the pitch rate (rad/s) and the
    sine and cosine of theta; ``env``, ``tab`` as :func:`_rhs`; ``co``, ``cmtab`` as
    :func:`_pitch_rhs`.
    """
    q, st, ct = rot
    g, hk, hcd0 = env
    km, dl, munk, cmq0, cs, lh = co
    cmt, cmb, cmc = cmtab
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
        vx, vz, ug, wg, (kk, 0.0, 0.0), (True, st, ct), cmode, env, tab
    )
    qd, fm = _pitch_rhs(sa, ca, cl, cd, wn, q, co, cmtab)
    return a_x, a_z, qd, f | fm
