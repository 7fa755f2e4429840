"""The aircraft's flow field at the store (theory §4.4): one horseshoe vortex, or a table.

The wing's steady perturbation velocity (u, w) in aircraft axes (x_A forward, z_A up, m/s) at a
point (x_A, z_A) of the door's lateral station, from the model and block that
:func:`stochsep.flowfield.flow_block` packs into the globals ``G`` (:mod:`stochsep.core.layout`:
``G_FLOW``, ``G_FLOW_AT`` and the ``FB_*`` rows). :func:`_flow_earth` is the one function every
path calls (through :func:`stochsep.core.air._with_flow`); :func:`flow_uw` is it over arrays,
for :func:`stochsep.aircraft_flow`.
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
def _horseshoe(xa, za, gam, ca, sa, hs):
    """A horseshoe vortex's velocity (u, w) (m/s, aircraft axes) at (xa, za) of the door's station.

    The filament of circulation ``gam`` (m^2/s) runs from far aft along the free stream, direction
    d = (-cos alpha_A, 0, sin alpha_A) in aircraft axes (``ca``, ``sa``), to the starboard tip
    (x_w, +b'/2, z_w), along the bound vortex to the port tip, and back aft: lift up, downwash
    between the tips behind the wing. Biot-Savart per straight segment with a core r_c
    (theory §4.4): the bound segment in closed form over its common x and z,
    ``(Z, -X) (y1 / |r1| - y2 / |r2|) / (X^2 + Z^2 + r_c^2)``, each trailing leg as the limit of a
    long segment, ``+- (r1 x d) (1 + d . r1 / |r1|) / (|r1 x d|^2 + r_c^2)`` with r1 from its tip
    to the point (+ for the starboard leg, which ends at its tip; r1 x d has the x, z components
    y (sa, ca) and |r1 x d|^2 = y^2 + (Z ca + X sa)^2), all times gam / (4 pi). The five
    quotients are taken over one common denominator: one division, two square roots.
    ``hs`` = (x_w, z_w, y_door, b'/2, r_c^2) (:func:`_horseshoe_of`).
    """
    xw, zw, yd, h, rc2 = hs
    X = xa - xw
    Z = za - zw
    y1 = yd - h  # (from the starboard tip)
    y2 = yd + h  # (from the port tip)
    xz2 = X * X + Z * Z
    # (|r1|, |r2|; kept off 0, so that the tips themselves give the core's finite value)
    n1 = max(math.sqrt(xz2 + y1 * y1), 1e-100)
    n2 = max(math.sqrt(xz2 + y2 * y2), 1e-100)
    e = Z * ca + X * sa
    e2 = e * e + rc2
    dr = Z * sa - X * ca  # (d . r1)
    db = xz2 + rc2  # (the bound vortex's denominator)
    d1 = y1 * y1 + e2  # (the legs')
    d2 = y2 * y2 + e2
    k = gam * _INV_4PI / (n1 * n2 * (db * (d1 * d2)))
    b = (y1 * n2 - y2 * n1) * (d1 * d2)
    tl = (y1 * (n1 + dr) * n2 * d2 - y2 * (n2 + dr) * n1 * d1) * db
    return k * (Z * b + tl * sa), k * (tl * ca - X * b)


@njit(cache=True, inline="always", error_model="numpy")
def _horseshoe_of(G):
    """The horseshoe's geometry ``hs`` (:func:`_horseshoe`) and S_W / (2 b') (m) from the globals.

    Read once per trajectory or lane block, so that no stage loads it (any, not read, for a
    flow field of another model).
    """
    at = int(G[G_FLOW_AT])
    hs = (G[at + FB_XW], G[at + FB_ZW], G[at + FB_YD], G[at + FB_HALF], G[at + FB_RC2])
    return hs, G[at + FB_GAMMA]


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
def _flow_record(G, row):
    """The globals' flow model (FLOW_*) and a row's record of it (:func:`_flow_model`'s ``fl``).

    ``row`` = (V, cla, ca, sa): the row's airspeed (m/s), the aircraft's lift coefficient and
    the cos and sin of its attitude.
    """
    hs, gf = _horseshoe_of(G)
    return int(G[G_FLOW]), (row[0], row[1], row[2], row[3], hs, gf, G)


@njit(cache=True, inline="always", error_model="numpy")
def _flow_model(xa, za, model, fl):
    """The aircraft's flow (u, w) (m/s, aircraft axes) at the door-relative (xa, za) (m).

    ``model``: FLOW_NONE, FLOW_HORSESHOE or FLOW_TABLE (a constant of a lane variant, so that
    it compiles one model; the reference kernel's a run-time value); ``fl`` = (V, cla, ca, sa,
    hs, gf, G): the airspeed (m/s), the aircraft's lift coefficient, the cos and sin of its
    attitude alpha_A, the horseshoe's geometry and S_W / (2 b') (:func:`_horseshoe_of`) and the
    globals (the table's block).
    """
    V, cla, ca, sa, hs, gf, G = fl
    if model == FLOW_HORSESHOE:
        return _horseshoe(xa, za, V * cla * gf, ca, sa, hs)
    if model == FLOW_TABLE:
        u, w = _table(xa, za, cla, G, int(G[G_FLOW_AT]))
        return V * u, V * w
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def _flow_earth(px, pz, model, fl):
    """The flow (m/s, earth axes) at the door-relative earth position (px, pz) (m).

    :func:`_flow_model` at the point turned into aircraft axes, x_A = ca px + sa pz, z_A = -sa
    px + ca pz, its velocity turned back into earth axes. Out of line: numba's inliner copies a
    callee's whole body into every call site before the branches of a variant's constants are
    pruned; inlined, this body at every stage of every variant made the plain lanes' compile
    2.7 times as long (37.8 s against 14.0 s at 9d0309a, cold, one thread). The price: the
    horseshoe's lanes call it at every stage and do not vectorise (0.38 of the calm rate).
    """
    ca = fl[2]
    sa = fl[3]
    u, w = _flow_model(ca * px + sa * pz, ca * pz - sa * px, model, fl)
    return ca * u - sa * w, sa * u + ca * w


@njit(cache=True, error_model="numpy")
def flow_uw(xa, za, V, cla, ca, sa, G):
    """:func:`_flow_model` over arrays: (u, w) (m/s, aircraft axes), float64 (n,) each.

    ``xa``, ``za``, ``V``, ``cla``, ``ca``, ``sa``: float64 (n,) (point, airspeed, lift
    coefficient, attitude's cos and sin); ``G`` the globals with the flow block.
    """
    n = xa.shape[0]
    for a in (za, V, cla, ca, sa):
        if a.shape[0] != n:
            raise ValueError("flow_uw: the arrays differ in length")
    u = np.empty(n)
    w = np.empty(n)
    model = int(G[G_FLOW])
    hs, gf = _horseshoe_of(G)
    for i in range(n):
        u[i], w[i] = _flow_model(xa[i], za[i], model, (V[i], cla[i], ca[i], sa[i], hs, gf, G))
    return u, w
