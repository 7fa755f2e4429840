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
cell by cell (:func:`_plunge_fill`, :func:`_plunge_cell`): the rate dd and its integral
D = (1/V) int dd dxi at the grid points go into a ring buffer beside the gusts', and
d(t) = D(xi(t)) - D(xi0).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.air import _GUST_MASK, _gust_fill_one, _gust_pos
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
def _plunge_fill(ab, na, kmax, wb, dxg, lag, V):
    """The plunge's grid points ``na[0] .. kmax`` into its ring buffer ``ab`` (out of line).

    ``ab`` (``float64[GUST_BUF, 2]``): column 0 the plunge rate dd (m/s) when the wing is at
    grid point k, column 1 its integral D (m); ``wb`` the gust ring buffer (column 1 w_g, m/s);
    ``dxg`` the grid step (m), ``lag`` = V tau (m), ``V`` the airspeed (m/s); each point from
    the one before by :func:`_plunge_point`.
    """
    om, g2, g3 = _plunge_consts(dxg, lag)
    for k in range(na[0], kmax + 1):
        i0 = (k - 1) & _GUST_MASK
        i1 = k & _GUST_MASK
        ab[i1, 0], ab[i1, 1] = _plunge_point(
            (ab[i0, 0], ab[i0, 1]), wb[i0, 1], wb[i1, 1], (dxg, lag, V), (om, g2, g3)
        )
    if kmax + 1 > na[0]:
        na[0] = kmax + 1


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_consts(dxg, lag):
    """A grid cell's constants of the exact lag: om = 1 - exp(-dxg / lag), g2 and g3.

    ``g2 = dxg - lag om`` and ``g3 = dxg^2/2 - lag dxg + lag^2 om`` (m, m^2), for
    :func:`_plunge_point`; ``dxg`` the grid step and ``lag`` = V tau (m).
    """
    om = -math.expm1(-dxg / lag)
    return om, dxg - lag * om, 0.5 * dxg * dxg - lag * dxg + lag * lag * om


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_point(yD, w0, w1, cell, cs):
    """The plunge (dd, D) at a grid point from the point before it: one cell of the exact lag.

    ``yD`` = (dd, D) at the point before (m/s, m); ``w0``, ``w1`` the vertical gust (m/s) at
    the cell's ends; ``cell`` = (dxg, lag, V) (m, m, m/s); ``cs`` = (om, g2, g3) of
    :func:`_plunge_consts` for the cell's whole length. Over the cell the linear gust
    a + b s drives the lag exactly: ``dd1 = dd0 + (a - dd0) om + b g2`` and
    ``V (D1 - D0) = dd0 lag om + a g2 + b g3``. The one formula of the ring buffer
    (:func:`_plunge_fill`), the lanes' column block and, a part of a cell long,
    :func:`_plunge_cell`.
    """
    y, D = yD
    dxg, lag, V = cell
    om, g2, g3 = cs
    b = (w1 - w0) / dxg
    return y + (w0 - y) * om + b * g2, D + (y * lag * om + w0 * g2 + b * g3) / V


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_cell(ab, wb, k, s, dxg, lag, V):
    """The plunge rate dd (m/s) and its integral D (m) a distance s (m) into grid cell k."""
    i0 = k & _GUST_MASK
    return _plunge_in_cell((ab[i0, 0], ab[i0, 1]), wb[i0, 1], wb[(k + 1) & _GUST_MASK, 1], s,
                           (dxg, lag, V))  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_in_cell(yD, w0, w1, s, cell):
    """(dd, D) a distance s (m) into a grid cell from (dd, D) at its start (:func:`_plunge_point`)."""
    dxg, lag, V = cell
    om = -math.expm1(-s / lag)
    g2 = s - lag * om
    y, D = yD
    b = (w1 - w0) / dxg
    dd = y + (w0 - y) * om + b * g2
    dD = (y * lag * om + w0 * g2 + b * (0.5 * s * s - lag * s + lag * lag * om)) / V
    return dd, D + dD


@njit(cache=True, error_model="numpy")
def _plunge_cols(cp, cg, j, k0, k1, cell):
    """The plunge's grid points ``k0 .. k1 - 1`` (``k0 >= 1``) of column j, from point k0 - 1.

    ``cp``, ``cg``: the plunge's and the gusts' column blocks (:mod:`stochsep.core.lane_plunge`);
    ``cell`` = (dxg, lag, V): the grid step (m), the lag V tau (m) and the airspeed (m/s).
    """
    cs = _plunge_consts(cell[0], cell[1])
    for k in range(k0, k1):
        q0 = 2 * ((k - 1) * COLS + j)
        q1 = 2 * (k * COLS + j)
        cp[q1], cp[q1 + 1] = _plunge_point((cp[q0], cp[q0 + 1]), cg[q0 + 1], cg[q1 + 1], cell, cs)


@njit(cache=True, inline="always", error_model="numpy")
def _door_at(t, V, ac, gs):
    """:func:`_door` with the aircraft's plunge: (V t, d(t)) and (V, dd(t)).

    ``ac`` = (plunge, lag, xi0, D0, ab, na): whether the aircraft plunges, its lag V tau (m),
    the wing's earth x at release (m), D at release (m), the plunge's ring buffer and count;
    ``gs`` the gust source of :func:`stochsep.core.air._air_at` (its ring buffer is extended
    to the wing's cell when the wing is ahead of every point generated). Returns x, z, vx, vz.
    """
    if not ac[0]:  # (before the record's arrays are touched: the paths without the plunge)
        return _door(t, V)
    _plunge, lag, xi0, d0, ab, na = ac
    dxg, row, bufs, nbuf, gust_table, rngs, gst, Z = gs
    k, f = _gust_pos(xi0 + V * t, dxg)
    if na[0] <= k + 1:
        if nbuf[0] <= k + 1:
            _gust_fill_one(bufs, nbuf, k + 1 + GUST_AHEAD, gust_table, row, rngs, gst, Z)
        _plunge_fill(ab, na, nbuf[0] - 1, bufs[0], dxg, lag, V)
    dd, D = _plunge_cell(ab, bufs[0], k, f * dxg, dxg, lag, V)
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
