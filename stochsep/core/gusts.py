"""Incremental Dryden gust generation on a grid in x, for the trajectory kernel (numba).

The gust field is frozen in the air mass (Taylor): it is a function of the E-frame position x
(m), sampled at grid points ``x_k = k Δx``, ``k = 0, 1, 2, ...``. Two generators share the
parameter vector below:

* the engine's in-plane generator :func:`gust_start_uw` / :func:`gust_next_uw`, which returns
  ``(u_g, w_g)`` (m/s) and never draws the lateral component; the lateral component of the same
  field comes from its own stream with :func:`gust_start_v` / :func:`gust_next_v` (as
  :func:`stochsep.turbulence.frozen_gusts` does);

The kernel calls the ``start`` function once per trajectory and the ``next`` function each time it
passes the next grid point.

Parameter vector
----------------
``params`` is the flat ``float64`` vector built by :func:`stochsep.turbulence.gust_parameters`
(length :data:`N_PARAMS` = 33); 2x2 matrices are stored row-major::

    [0]       spacing Δx (m)
    [1]       φ_u = exp(-Δx/L_u)
    [2]       σ_u (m/s)
    [3]       b_u = σ_u sqrt(1 - φ_u²) (m/s), the AR(1) innovation std
    [4:8]     Φ_w    (2x2)  exact state transition over Δx, expm(A_w Δx)
    [8:12]    Lq_w   (2x2 lower)  Cholesky factor of the discrete process-noise covariance
    [12:16]   Ls_w   (2x2 lower)  Cholesky factor of the stationary state covariance
    [16:18]   C_w    (2)    output row, w_g = C_w · s_w
    [18:22]   Φ_v    (2x2)
    [22:26]   Lq_v   (2x2 lower)
    [26:30]   Ls_v   (2x2 lower)
    [30:32]   C_v    (2)
    [32]      zero flag: 1.0 when every σ is 0 (level ``none``), else 0.0

Gust state
----------
``gstate`` (``float64``, length >= :data:`N_GSTATE` = 5): ``[0]`` u_g, ``[1:3]`` w shaping-filter
state, ``[3:5]`` v shaping-filter state (the v generator; the u/w generator leaves them alone).

Draw order (fixed)
------------------
Normal deviates come from :func:`stochsep.core.rng.normal_step` (a ziggurat: one uint64 output
per deviate, except in its rare rejection branch).

u/w generator (the engine's): every grid point (the start and each step) takes the next three
deviates of its stream, ``(z_u, z_w1, z_w2)``, in that order.

v generator (its own stream): the next two deviates per grid point, ``(z_v1, z_v2)``.

In both generators u uses ``z_u``, w uses ``(z_w1, z_w2)``, v uses ``(z_v1, z_v2)``. At the start
``s = Ls · z``, ``u = σ_u z_u``; at a step ``s ← Φ s + Lq · z``, ``u ← φ_u u + b_u z_u``. When the
zero flag is set (level ``none``) nothing is drawn, the state is set to 0 and the outputs are
exactly 0.0.

Performance
-----------
All ``gust_*`` functions are declared ``inline="always"`` so that numba inlines
them into the caller's IR: a non-inlined call costs ~15 ns of array reference counting, more than
the whole level-``none`` step. Numba's on-disk cache does not track callees in other modules:
after editing this module or :mod:`stochsep.core.rng`, delete the stale ``*.nbi``/``*.nbc`` files
of the calling kernels (``__pycache__``).
"""

from __future__ import annotations

from numba import njit

from stochsep.core.rng import next_normal, normal_step

__all__ = [
    "N_GSTATE",
    "N_PARAMS",
    "P_BU",
    "P_PHI_U",
    "P_SIGMA_U",
    "P_SPACING",
    "P_V",
    "P_W",
    "P_ZERO",
    "gust_fill_uw",
    "gust_next_uw",
    "gust_next_v",
    "gust_start_uw",
    "gust_start_v",
]

P_SPACING = 0
P_PHI_U = 1
P_SIGMA_U = 2
P_BU = 3
#: Offset of the w block (Φ 4, Lq 4, Ls 4, C 2 = 14 entries).
P_W = 4
#: Offset of the v block (same layout as w).
P_V = 18
#: Offsets inside a 14-entry second-order block.
B_PHI = 0
B_LQ = 4
B_LS = 8
B_C = 12
P_ZERO = 32
N_PARAMS = 33
N_GSTATE = 5


@njit(cache=True, inline="always")
def _second_order_start(params, off, gstate, i0, z1, z2):
    ls = off + B_LS
    s1 = params[ls] * z1
    s2 = params[ls + 2] * z1 + params[ls + 3] * z2
    gstate[i0] = s1
    gstate[i0 + 1] = s2
    c = off + B_C
    return params[c] * s1 + params[c + 1] * s2


@njit(cache=True, inline="always")
def _so_step(params, off, s1, s2, z1, z2):
    """One exact step of a second-order block on state (s1, s2): new state and output."""
    p = off + B_PHI
    q = off + B_LQ
    n1 = params[p] * s1 + params[p + 1] * s2 + params[q] * z1
    n2 = params[p + 2] * s1 + params[p + 3] * s2 + params[q + 2] * z1 + params[q + 3] * z2
    c = off + B_C
    return n1, n2, params[c] * n1 + params[c + 1] * n2


@njit(cache=True, inline="always")
def _second_order_step(params, off, gstate, i0, z1, z2):
    n1, n2, out = _so_step(params, off, gstate[i0], gstate[i0 + 1], z1, z2)
    gstate[i0] = n1
    gstate[i0 + 1] = n2
    return out


@njit(cache=True, inline="always")
def _three_local(s0, s1, s2, s3):
    """The next three deviates ``(z_u, z_w1, z_w2)`` of the u/w generator's stream, with the
    xoshiro state in locals. Returns ``(z0, z1, z2, s0, s1, s2, s3)``."""
    z0, s0, s1, s2, s3 = normal_step(s0, s1, s2, s3)
    z1, s0, s1, s2, s3 = normal_step(s0, s1, s2, s3)
    z2, s0, s1, s2, s3 = normal_step(s0, s1, s2, s3)
    return z0, z1, z2, s0, s1, s2, s3


@njit(cache=True, inline="always")
def _three_deviates(rng):
    """The next three deviates of the u/w generator's stream (see the draw order)."""
    z0, z1, z2, rng[0], rng[1], rng[2], rng[3] = _three_local(rng[0], rng[1], rng[2], rng[3])
    return z0, z1, z2


@njit(cache=True, inline="always")
def gust_start_uw(params, rng, gstate):
    """Draw the stationary initial u/w state; return ``(u_g, w_g)`` (m/s) at x = 0.

    Parameters
    ----------
    params : numpy.ndarray
        ``float64[N_PARAMS]`` from :func:`stochsep.turbulence.gust_parameters`.
    rng : numpy.ndarray
        ``uint64[4]`` xoshiro256** state, advanced in place (three deviates, see the draw order).
    gstate : numpy.ndarray
        ``float64[>= 3]``, ``[0:3]`` overwritten with the u and w state.
    """
    if params[P_ZERO] != 0.0:
        gstate[0] = 0.0
        gstate[1] = 0.0
        gstate[2] = 0.0
        return 0.0, 0.0
    z_u, z_w1, z_w2 = _three_deviates(rng)
    u = params[P_SIGMA_U] * z_u
    gstate[0] = u
    return u, _second_order_start(params, P_W, gstate, 1, z_w1, z_w2)


@njit(cache=True, inline="always")
def gust_next_uw(params, rng, gstate):
    """Advance the u/w state by one grid step Δx; return ``(u_g, w_g)`` (m/s) at the next point.

    Parameters are as for :func:`gust_start_uw` (``gstate`` from it or the previous call).
    """
    if params[P_ZERO] != 0.0:
        return 0.0, 0.0
    z_u, z_w1, z_w2 = _three_deviates(rng)
    u = params[P_PHI_U] * gstate[0] + params[P_BU] * z_u
    gstate[0] = u
    return u, _second_order_step(params, P_W, gstate, 1, z_w1, z_w2)


@njit(cache=True, inline="always")
def gust_fill_uw(table, row, rngs, gstates, bufs, l, k0, k1, mask):
    """:func:`gust_next_uw` for grid points k0 + 1 .. k1 in a row, of generator l, written to
    ``bufs[l, k & mask]``.

    Generator l's parameters are ``table[row]``, its xoshiro state ``rngs[l]`` and its gust
    state ``gstates[l]``; all are indexed in place (no array views: each view costs two
    atomic reference-count updates, more than a grid point). The same draws and arithmetic as
    k1 - k0 calls of :func:`gust_next_uw` (bit for bit), with the random and filter states in
    locals between the points: about half the time per point.

    Parameters
    ----------
    table : numpy.ndarray
        ``float64[n_rows, N_PARAMS]``, rows from :func:`stochsep.turbulence.gust_parameters`.
    row : int
        Parameter row of generator l.
    rngs : numpy.ndarray
        ``uint64[n, 4]`` xoshiro256** states; row l is advanced.
    gstates : numpy.ndarray
        ``float64[n, >= 5]`` gust states (see :func:`gust_start_uw`); row l is advanced.
    bufs : numpy.ndarray
        ``float64[n, m, 2]`` ring buffers, ``m - 1 = mask``; ``bufs[l, k & mask]`` receives
        ``(u_g, w_g)`` (m/s) of grid point k.
    l, k0, k1, mask : int
        Generator, last grid point generated so far, last grid point to generate, ring mask.
    """
    if table[row, P_ZERO] != 0.0:
        for k in range(k0 + 1, k1 + 1):
            bufs[l, k & mask, 0] = 0.0
            bufs[l, k & mask, 1] = 0.0
        return
    phi = table[row, P_PHI_U]
    bu = table[row, P_BU]
    p0 = table[row, P_W + B_PHI]
    p1 = table[row, P_W + B_PHI + 1]
    p2 = table[row, P_W + B_PHI + 2]
    p3 = table[row, P_W + B_PHI + 3]
    q0 = table[row, P_W + B_LQ]
    q2 = table[row, P_W + B_LQ + 2]
    q3 = table[row, P_W + B_LQ + 3]
    c0 = table[row, P_W + B_C]
    c1 = table[row, P_W + B_C + 1]
    u = gstates[l, 0]
    w1 = gstates[l, 1]
    w2 = gstates[l, 2]
    s0 = rngs[l, 0]
    s1 = rngs[l, 1]
    s2 = rngs[l, 2]
    s3 = rngs[l, 3]
    for k in range(k0 + 1, k1 + 1):
        z_u, z_w1, z_w2, s0, s1, s2, s3 = _three_local(s0, s1, s2, s3)
        u = phi * u + bu * z_u
        # (the operations of _so_step, with the parameters in locals)
        n1 = p0 * w1 + p1 * w2 + q0 * z_w1
        n2 = p2 * w1 + p3 * w2 + q2 * z_w1 + q3 * z_w2
        w1 = n1
        w2 = n2
        bufs[l, k & mask, 0] = u
        bufs[l, k & mask, 1] = c0 * n1 + c1 * n2
    gstates[l, 0] = u
    gstates[l, 1] = w1
    gstates[l, 2] = w2
    rngs[l, 0] = s0
    rngs[l, 1] = s1
    rngs[l, 2] = s2
    rngs[l, 3] = s3


@njit(cache=True, inline="always")
def gust_start_v(params, rng, gstate):
    """Stationary initial state of the lateral component from its own stream; return v_g at x = 0.

    ``gstate[3:5]`` receives the v shaping-filter state; two deviates are drawn.
    """
    if params[P_ZERO] != 0.0:
        gstate[3] = 0.0
        gstate[4] = 0.0
        return 0.0
    z_v1 = next_normal(rng)
    z_v2 = next_normal(rng)
    return _second_order_start(params, P_V, gstate, 3, z_v1, z_v2)


@njit(cache=True, inline="always")
def gust_next_v(params, rng, gstate):
    """Advance the lateral state (``gstate[3:5]``) by Δx; return v_g at the next point."""
    if params[P_ZERO] != 0.0:
        return 0.0
    z_v1 = next_normal(rng)
    z_v2 = next_normal(rng)
    return _second_order_step(params, P_V, gstate, 3, z_v1, z_v2)
