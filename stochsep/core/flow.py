"""The aircraft's flow field at the store (theory §4.4): one horseshoe vortex, or a table.

The wing's steady perturbation velocity (u, w) in aircraft axes (x_A forward, z_A up, m/s) at a
point (x_A, z_A) of the door's lateral station, from the model and block that
:func:`stochsep.flowfield.flow_block` packs into the globals ``G`` (:mod:`stochsep.core.layout`:
``G_FLOW``, ``G_FLOW_AT`` and the ``FB_*`` rows). :func:`_flow_at` is the one function every
path calls; :func:`flow_uw` its vectorised form for :func:`stochsep.aircraft_flow`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from stochsep.core.layout import (
    FB_GAMMA,
    FB_HALF,
    FB_NCL,
    FB_NX,
    FB_NZ,
    FB_RC2,
    FB_XW,
    FB_YD,
    FB_ZW,
    FLOW_HORSESHOE,
    FLOW_TABLE,
    G_FLOW,
    G_FLOW_AT,
    NFB_TABLE_HEAD,
)

_INV_4PI = 1.0 / (4.0 * math.pi)


@njit(cache=True, inline="always", error_model="numpy")
def _horseshoe(xa, za, gam, ca, sa, G, at):
    """A horseshoe vortex's velocity (u, w) (m/s, aircraft axes) at (xa, za) of the door's station.

    The filament of circulation ``gam`` (m^2/s) runs from far aft along the free stream, direction
    d = (-cos alpha_A, 0, sin alpha_A) in aircraft axes (``ca``, ``sa``), to the starboard tip
    (x_w, +b'/2, z_w), along the bound vortex to the port tip, and back aft: lift up, downwash
    between the tips behind the wing. Biot-Savart per straight segment with a core r_c
    (theory §4.4): the bound segment in closed form over its common x and z, each trailing leg as
    the limit of a long segment, ``+- gam / (4 pi) (r1 x d) (1 + d . r1 / |r1|) / (|r1 x d|^2 +
    r_c^2)`` with r1 from its tip to the point (+ for the starboard leg, which ends at its tip).
    The geometry is the block ``G[at + FB_*]``.
    """
    X = xa - G[at + FB_XW]
    Z = za - G[at + FB_ZW]
    h = G[at + FB_HALF]
    rc2 = G[at + FB_RC2]
    y1 = G[at + FB_YD] - h  # (from the starboard tip)
    y2 = G[at + FB_YD] + h  # (from the port tip)
    xz2 = X * X + Z * Z
    n1 = math.sqrt(xz2 + y1 * y1)
    n2 = math.sqrt(xz2 + y2 * y2)
    # the bound vortex, starboard tip to port tip: (Z, -X) (y1 / |r1| - y2 / |r2|) / (X^2 + Z^2 + rc^2)
    b = (y1 / n1 - y2 / n2) / (xz2 + rc2)
    u = Z * b
    w = -X * b
    # the trailing legs: (r1 x d) has x, z components y (sa, ca); |r1 x d|^2 = y^2 + (Z ca + X sa)^2
    e = Z * ca + X * sa
    dr = Z * sa - X * ca  # (d . r1)
    t1 = y1 * (1.0 + dr / n1) / (y1 * y1 + e * e + rc2)
    t2 = y2 * (1.0 + dr / n2) / (y2 * y2 + e * e + rc2)
    tl = t1 - t2
    k = gam * _INV_4PI
    return k * (u + tl * sa), k * (w + tl * ca)


@njit(cache=True, inline="always", error_model="numpy")
def _bracket(grid, off, n, x):
    """Cell i and fraction f of x in the ascending grid ``G[off:off + n]`` (clamped to its ends)."""
    if x <= grid[off]:
        return 0, 0.0
    if x >= grid[off + n - 1]:
        return n - 2, 1.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if grid[off + mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[off + lo]) / (grid[off + lo + 1] - grid[off + lo])


@njit(cache=True, inline="always", error_model="numpy")
def _table(xa, za, cla, G, at):
    """(u, w)/V of a surveyed table at (xa, za): bilinear in (x_A, z_A), linear in C_L,A.

    Zero outside the (x_A, z_A) box; C_L,A clamped to the tabulated range (one flight condition:
    no C_L axis). The block is ``G[at:]`` (:mod:`stochsep.core.layout`, ``FB_NX`` ...).
    """
    nx = int(G[at + FB_NX])
    nz = int(G[at + FB_NZ])
    ncl = int(G[at + FB_NCL])
    ox = at + NFB_TABLE_HEAD
    oz = ox + nx
    oc = oz + nz
    ou = oc + ncl
    ow = ou + ncl * nx * nz
    if xa < G[ox] or xa > G[ox + nx - 1] or za < G[oz] or za > G[oz + nz - 1]:
        return 0.0, 0.0
    i, fx = _bracket(G, ox, nx, xa)
    j, fz = _bracket(G, oz, nz, za)
    c = 0
    fc = 0.0
    if ncl > 1:
        c, fc = _bracket(G, oc, ncl, cla)
    u = 0.0
    w = 0.0
    for m in range(2 if ncl > 1 else 1):
        wc = fc if m == 1 else 1.0 - fc
        base = (c + m) * nx * nz
        k00 = base + i * nz + j
        k10 = k00 + nz
        uu = (1.0 - fx) * ((1.0 - fz) * G[ou + k00] + fz * G[ou + k00 + 1]) + fx * (
            (1.0 - fz) * G[ou + k10] + fz * G[ou + k10 + 1]
        )
        ww = (1.0 - fx) * ((1.0 - fz) * G[ow + k00] + fz * G[ow + k00 + 1]) + fx * (
            (1.0 - fz) * G[ow + k10] + fz * G[ow + k10 + 1]
        )
        u += wc * uu
        w += wc * ww
    return u, w


@njit(cache=True, inline="always", error_model="numpy")
def _flow_at(xa, za, V, cla, ca, sa, G):
    """The aircraft's flow (u, w) (m/s, aircraft axes) at the door-relative (xa, za) (m).

    ``V`` the airspeed (m/s), ``cla`` the aircraft's lift coefficient, ``ca``, ``sa`` the cos
    and sin of its attitude alpha_A; the model and block from ``G`` (zero for FLOW_NONE).
    """
    model = int(G[G_FLOW])
    at = int(G[G_FLOW_AT])
    if model == FLOW_HORSESHOE:
        return _horseshoe(xa, za, V * cla * G[at + FB_GAMMA], ca, sa, G, at)
    if model == FLOW_TABLE:
        u, w = _table(xa, za, cla, G, at)
        return V * u, V * w
    return 0.0, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _flow_earth(px, pz, fl):
    """The flow (m/s, earth axes) at the door-relative earth position (px, pz) (m).

    ``fl`` = (V, cla, ca, sa, G) (:func:`_flow_at`): the point turned into aircraft axes,
    x_A = ca px + sa pz, z_A = -sa px + ca pz, and the velocity back into earth axes.
    """
    V, cla, ca, sa, G = fl
    u, w = _flow_at(ca * px + sa * pz, ca * pz - sa * px, V, cla, ca, sa, G)
    return ca * u - sa * w, sa * u + ca * w


@njit(cache=True, error_model="numpy")
def flow_uw(xa, za, V, cla, ca, sa, G):
    """:func:`_flow_at` over arrays: (u, w) (m/s, aircraft axes), float64 (n,) each.

    ``xa``, ``za``, ``V``, ``cla``, ``ca``, ``sa``: float64 (n,) (point, airspeed, lift
    coefficient, attitude's cos and sin); ``G`` the globals with the flow block.
    """
    n = xa.shape[0]
    u = np.empty(n)
    w = np.empty(n)
    for i in range(n):
        u[i], w[i] = _flow_at(xa[i], za[i], V[i], cla[i], ca[i], sa[i], G)
    return u, w
