"""The aircraft's motion: where the door (and with it the tail) is at time t.

The kernel integrates the store's position relative to the door, so the door's path enters
every path through :func:`_door` (the lanes: straight and level) or :func:`_door_at` (the
reference kernel, which also runs the aircraft's plunge): the earth x of a stage (its gusts)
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
from stochsep.core.layout import A_STREAM_WORD, GUST_AHEAD, I_SPAWN, N_SPAWN
from stochsep.core.rng import init_stream_into, next_normal


@njit(cache=True, inline="always", error_model="numpy")
def _door(t, V):
    """The door's earth position (m) and velocity (m/s) at t (s): (V t, 0) and (V, 0).

    Returns x, z, vx, vz.
    """
    return V * t, 0.0, V, 0.0


@njit(cache=True, error_model="numpy")
def _plunge_fill(ab, na, kmax, wb, dxg, lag, V):
    """The plunge's grid points ``na[0] .. kmax`` into its ring buffer ``ab`` (out of line).

    ``ab`` (``float64[GUST_BUF, 2]``): column 0 the plunge rate dd (m/s) when the wing is at
    grid point k, column 1 its integral D (m); ``wb`` the gust ring buffer (column 1 w_g, m/s);
    ``dxg`` the grid step (m), ``lag`` = V tau (m), ``V`` the airspeed (m/s). Over a cell the
    linear gust a + b s drives the lag exactly: with om = 1 - exp(-dxg / lag),
    ``dd1 = dd0 + (a - dd0) om + b (dxg - lag om)`` and
    ``V (D1 - D0) = dd0 lag om + a (dxg - lag om) + b (dxg²/2 - lag dxg + lag² om)``.
    """
    om = -math.expm1(-dxg / lag)
    g2 = dxg - lag * om
    g3 = 0.5 * dxg * dxg - lag * dxg + lag * lag * om
    for k in range(na[0], kmax + 1):
        i0 = (k - 1) & _GUST_MASK
        i1 = k & _GUST_MASK
        a = wb[i0, 1]
        b = (wb[i1, 1] - a) / dxg
        y = ab[i0, 0]
        ab[i1, 0] = y + (a - y) * om + b * g2
        ab[i1, 1] = ab[i0, 1] + (y * lag * om + a * g2 + b * g3) / V
    if kmax + 1 > na[0]:
        na[0] = kmax + 1


@njit(cache=True, inline="always", error_model="numpy")
def _plunge_cell(ab, wb, k, s, dxg, lag, V):
    """The plunge rate dd (m/s) and its integral D (m) a distance s (m) into grid cell k."""
    i0 = k & _GUST_MASK
    a = wb[i0, 1]
    b = (wb[(k + 1) & _GUST_MASK, 1] - a) / dxg
    y = ab[i0, 0]
    om = -math.expm1(-s / lag)
    g2 = s - lag * om
    dd = y + (a - y) * om + b * g2
    dD = (y * lag * om + a * g2 + b * (0.5 * s * s - lag * s + lag * lag * om)) / V
    return dd, ab[i0, 1] + dD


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
def _aircraft_deviate(ip, seed_words, spawn_a, pool, rng):
    """The stationary start's deviate z_a from the aircraft's own stream (out of line).

    Keyed by the trajectory's spawn key words then :data:`~stochsep.core.layout.A_STREAM_WORD`
    (``spawn_a``, ``uint32[N_SPAWN + 1]``), so the gusts' stream, and with it the field, is the
    one a run without the plunge draws.
    """
    for q in range(N_SPAWN):
        spawn_a[q] = np.uint32(ip[I_SPAWN + q])
    spawn_a[N_SPAWN] = np.uint32(A_STREAM_WORD)
    init_stream_into(seed_words, spawn_a, pool, rng)
    return next_normal(rng)
