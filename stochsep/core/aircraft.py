"""The aircraft's motion: where the door (and with it the tail) is at time t.

The kernel integrates the store's position relative to the door, so the door's path enters
every path through :func:`_door` (straight and level; the lanes' records of it at a step's
stage times and ends, :func:`_door_rk` and :func:`_door_ends`) or :func:`_door_at` (the
reference kernel, which also runs the aircraft's plunge; the turbulent lanes run the same cell
formulas on their column block, :mod:`stochsep.core.lane_turb`): the earth x of a stage (its gusts)
and the rate of the door-relative position, ``p' = v - v_door``. The tail is fixed relative to
the door (the aircraft's attitude is constant), so the clearance check and the end test need
nothing more. Without the plunge the aircraft flies straight and level at its airspeed: the
door is at (V t, 0).

The plunge (``aircraft.gust_response: plunge``, theory §4.5): the whole aircraft moves
vertically by d(t), its attitude unchanged, with quasi-steady lift on the vertical gust at the
wing's quarter chord, which flies at earth x ``xi = xi0 + V t``::

    tau dd' + dd = w_g(xi),      i.e.   d(dd)/d(xi) = (w_g(xi) - dd) / lag,   lag = V tau

a first-order filter in space of the same frozen field the store flies through. On the gust
grid the field is the kernel's linear interpolant, on which this filter is solved exactly,
cell by cell (:func:`_plunge_fill`, :func:`_plunge_point`): the rate dd and its integral
D = (1/V) int dd dxi at the grid points go into a ring buffer beside the gusts', and
d(t) = D(xi(t)) - D(xi0).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import _GUST_MASK, _gust_fill_one
from stochsep.core.layout import A_STREAM_WORD, GUST_AHEAD, N_SPAWN
from stochsep.core.rng import COLS, init_stream_into, next_normal


@njit(cache=True, inline="always", error_model="numpy")
def _door(t, V):
    """The door's earth position (m) and velocity (m/s) at t (s): (V t, 0) and (V, 0).

    Returns x, z, vx, vz.
    """
    return V * t, 0.0, V, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _door_rk(t, h, V):
    """:func:`_door`'s velocity at an RK4 step's stage times: (vx, vz(t), vz(t + h/2), vz(t + h)).

    The lanes' record of a straight and level door (m/s); with the plunge the turbulent lanes
    take the vertical ones from :func:`stochsep.core.lane_turb._lanes_door`.
    """
    vx = _door(t, V)[2]
    return vx, _door(t, V)[3], _door(t + 0.5 * h, V)[3], _door(t + h, V)[3]


@njit(cache=True, inline="always", error_model="numpy")
def _door_ends(t, h, V):
    """:func:`_door` at a step's ends: (vx, vz(t), vz(t + h), z(t + h)) (m/s, m/s, m/s, m)."""
    _x, z1, vx, vz1 = _door(t + h, V)
    return vx, _door(t, V)[3], vz1, z1


@njit(cache=True, error_model="numpy")
def _plunge_fill(ab, na, kmax, wb, cell):
    """The plunge's grid points ``na[0] .. kmax`` into its ring buffer ``ab`` (out of line).

    ``ab`` (``float64[GUST_BUF, 2]``): column 0 the plunge rate dd (m/s) when the wing is at
    grid point k, column 1 its integral D (m); ``wb`` the gust ring buffer (column 1 w_g, m/s);
    ``cell`` (:func:`_plunge_cell_of`); each point from the one before by :func:`_plunge_point`.
    """
    wts = _lag_weights(1.0, cell[1])
    for k in range(na[0], kmax + 1):
        i0 = (k - 1) & _GUST_MASK
        i1 = k & _GUST_MASK
        ab[i1, 0], ab[i1, 1] = _plunge_point(
            (ab[i0, 0], ab[i0, 1]), wb[i0, 1], wb[i1, 1], wts, cell[2]
        )
    if kmax + 1 > na[0]:
        na[0] = kmax + 1


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_cell_of(dxg, lag, V):
    """The plunge's record of a grid cell: (1 / dxg, r, dxg / V), r = dxg / lag its length in lags.

    ``dxg`` the grid step (m), ``lag`` = V tau (m), ``V`` the airspeed (m/s).
    """
    return 1.0 / dxg, dxg / lag, dxg / V


@njit(cache=True, inline="always", error_model="numpy")
def _wing_pos(xw, idx):
    """The wing's grid cell k and fraction f at earth x ``xw`` (m; < 0 clamps to 0).

    By the product with ``idx`` = 1 / dxg (1/m), not :func:`~stochsep.core.air._gust_pos`'s
    quotient: the wing's cell is looked up twice a step on every lane.
    """
    s = max(xw, 0.0) * idx
    k = int(s)
    return k, s - k


#: the lag's weights (:func:`_lag_weights`) are power series up to x = X_POLY, libm beyond
X_POLY = 0.125


#: the coefficients 1 / (n + k)! of psi_k (k = 1, 2, 3), the highest n (9) first
_PSI_C = tuple(tuple(1.0 / math.factorial(n + k) for n in range(9, -1, -1)) for k in (1, 2, 3))


@njit(cache=True, inline="always", error_model="numpy")
def _alt_series(x, c):
    """sum_n c_n (-x)^n by Horner's rule, ``c`` the ten coefficients highest first.

    Each coefficient taken by a constant index (folded: no loop, so that a lane loop around it
    vectorises).
    """
    p = c[0]
    p = c[1] - x * p
    p = c[2] - x * p
    p = c[3] - x * p
    p = c[4] - x * p
    p = c[5] - x * p
    p = c[6] - x * p
    p = c[7] - x * p
    p = c[8] - x * p
    return c[9] - x * p


@njit(cache=True, inline="always", error_model="numpy")
def _psi_series(x):
    """psi_k(x) = sum_n (-x)^n / (n + k)!, k = 1, 2, 3, for 0 <= x <= X_POLY (to n = 9, Horner).

    psi_1 = (1 - e^-x) / x, psi_2 = (x - 1 + e^-x) / x^2, psi_3 = (x^2/2 - x + 1 - e^-x) / x^3,
    without their cancellation; the truncation is below 3e-17 of each at X_POLY. No libm call,
    so that the lanes' loop over them vectorises.
    """
    return _alt_series(x, _PSI_C[0]), _alt_series(x, _PSI_C[1]), _alt_series(x, _PSI_C[2])


@njit(cache=True, inline="always", error_model="numpy")
def _psi_libm(x):
    """psi_1, psi_2, psi_3 of :func:`_psi_series` from expm1, for x > X_POLY."""
    e = math.expm1(-x)
    return -e / x, (x + e) / (x * x), (0.5 * x * x - x - e) / (x * x * x)


@njit(cache=True, inline="always", error_model="numpy")
def _weights_of(f, r, psi):
    """:func:`_lag_weights` from psi = (psi_1, psi_2, psi_3) at x = f r."""
    p1, p2, p3 = psi
    x = f * r
    return x * p1, f * p1, f * x * p2, f * f * f * r * p3


@njit(cache=True, inline="always", error_model="numpy")
def _lag_weights(f, r):
    """The exact lag's weights over a fraction f of a grid cell r lags long (x = f r).

    (om, a, g2, g3) = (1 - e^-x, om / r, f x psi_2(x), f^3 r psi_3(x)) (:func:`_psi_series`,
    or :func:`_psi_libm` for x > X_POLY), for :func:`_plunge_point`.
    """
    x = f * r
    return _weights_of(f, r, _psi_series(x) if x <= X_POLY else _psi_libm(x))


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_point(yD, w0, w1, wts, dxv):
    """The plunge (dd, D) a fraction f of a grid cell on from (dd, D) at its start.

    ``yD`` = (dd, D) at the cell's start (m/s, m); ``w0``, ``w1`` the vertical gust (m/s) at
    the cell's ends; ``wts`` = (om, a, g2, g3), :func:`_lag_weights` of f; ``dxv`` = dxg / V
    (s). Over the cell the linear gust w0 + (w1 - w0) s / dxg drives the lag exactly:
    ``dd = dd0 + (w0 - dd0) om + (w1 - w0) g2`` and
    ``D = D0 + (dxg / V) (dd0 a + w0 g2 + (w1 - w0) g3)``. The one formula of the ring buffer
    (:func:`_plunge_fill`, f = 1), the lanes' column block (:func:`_plunge_cols`) and the door
    inside a cell (:func:`_door_at`, :func:`stochsep.core.lane_turb._lanes_door`).
    """
    y, D = yD
    om, a, g2, g3 = wts
    dw = w1 - w0
    return y + (w0 - y) * om + dw * g2, D + dxv * (y * a + w0 * g2 + dw * g3)


@njit(cache=True, error_model="numpy")
def _plunge_cols(cp, cg, j, k0, k1, cell):
    """The plunge's grid points ``k0 .. k1 - 1`` (``k0 >= 1``) of column j, from point k0 - 1.

    ``cp``, ``cg``: the plunge's and the gusts' column blocks (:mod:`stochsep.core.lane_turb`);
    ``cell`` (:func:`_plunge_cell_of`).
    """
    wts = _lag_weights(1.0, cell[1])
    for k in range(k0, k1):
        q0 = 2 * ((k - 1) * COLS + j)
        q1 = 2 * (k * COLS + j)
        cp[q1], cp[q1 + 1] = _plunge_point(
            (cp[q0], cp[q0 + 1]), cg[q0 + 1], cg[q1 + 1], wts, cell[2]
        )


@njit(cache=True, inline="always", error_model="numpy")
def _door_at(t, V, ac, gs):
    """:func:`_door` with the aircraft's plunge: (V t, d(t)) and (V, dd(t)).

    ``ac`` = (plunge, cell, xi0, D0, ab, na): whether the aircraft plunges, its grid cell's
    record (:func:`_plunge_cell_of`), the wing's earth x at release (m), D at release (m), the
    plunge's ring buffer and count; ``gs`` the gust source of
    :func:`stochsep.core.air._air_at` (its ring buffer is extended to the wing's cell when the
    wing is ahead of every point generated). Returns x, z, vx, vz.
    """
    if not ac[0]:  # (before the record's arrays are touched: the paths without the plunge)
        return _door(t, V)
    _plunge, cell, xi0, d0, ab, na = ac
    _dxg, row, bufs, nbuf, gust_table, rngs, gst, Z = gs
    k, f = _wing_pos(xi0 + V * t, cell[0])
    if na[0] <= k + 1:
        if nbuf[0] <= k + 1:
            _gust_fill_one(bufs, nbuf, k + 1 + GUST_AHEAD, gust_table, row, rngs, gst, Z)
        _plunge_fill(ab, na, nbuf[0] - 1, bufs[0], cell)
    i0 = k & _GUST_MASK
    wb = bufs[0]
    dd, D = _plunge_point(
        (ab[i0, 0], ab[i0, 1]), wb[i0, 1], wb[(k + 1) & _GUST_MASK, 1], _lag_weights(f, cell[1]),
        cell[2],
    )  # fmt: skip
    return V * t, D - d0, V, dd


@njit(cache=True, error_model="numpy")
def _aircraft_deviate(seed_words, spawn_a, pool, rng):
    """The stationary start's deviate z_a from the aircraft's own stream (out of line).

    Keyed by the trajectory's spawn key words, which the caller writes into
    ``spawn_a[:N_SPAWN]`` (``uint32[N_SPAWN + 1]``), then
    :data:`~stochsep.core.layout.A_STREAM_WORD`, so the gusts' stream, and with it the field,
    is the one a run without the plunge draws.
    """
    spawn_a[N_SPAWN] = np.uint32(A_STREAM_WORD)
    init_stream_into(seed_words, spawn_a, pool, rng)
    return next_normal(rng)
