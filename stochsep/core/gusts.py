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
the whole level-``none`` step. Numba's on-disk cache does not track callees in other modules;
the cache directory is keyed by a hash of this package's sources (:mod:`stochsep.core`), so an
edit here never runs stale kernels.
"""

from __future__ import annotations

from numba import njit

from stochsep.core.rng import COLS, next_normal, normal_step, xoshiro_step, zig_fast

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
    "draw_uw_innovations",
    "gust_col_extend",
    "gust_cols_fill",
    "gust_cols_params",
    "gust_fill_uw",
    "gust_fill_uw_given",
    "gust_next_uw",
    "gust_next_v",
    "gust_start_uw",
    "gust_start_uw_given",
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
    """The next three deviates ``(z_u, z_w1, z_w2)`` of the u/w generator's stream.

    The xoshiro state is in locals. Returns ``(z0, z1, z2, s0, s1, s2, s3)``.
    """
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
    return _uw_start(params, gstate, z_u, z_w1, z_w2)


@njit(cache=True, inline="always")
def _uw_start(params, gstate, z_u, z_w1, z_w2):
    """The stationary initial u/w state from the deviates ``(z_u, z_w1, z_w2)``; ``(u_g, w_g)``."""
    u = params[P_SIGMA_U] * z_u
    gstate[0] = u
    return u, _second_order_start(params, P_W, gstate, 1, z_w1, z_w2)


@njit(cache=True, inline="always")
def gust_start_uw_given(params, Z, gstate):
    """:func:`gust_start_uw` with the deviates given: grid point 0 takes ``Z[0]``.

    Parameters
    ----------
    params : numpy.ndarray
        ``float64[N_PARAMS]``.
    Z : numpy.ndarray
        ``float64[K, 3]`` standard-normal innovations ``(z_u, z_w1, z_w2)`` of grid points
        0 .. K - 1, K >= 1 (the deviates the seeded stream would draw, in its order).
    gstate : numpy.ndarray
        ``float64[>= 3]``, as for :func:`gust_start_uw`.
    """
    if params[P_ZERO] != 0.0:
        gstate[0] = 0.0
        gstate[1] = 0.0
        gstate[2] = 0.0
        return 0.0, 0.0
    return _uw_start(params, gstate, Z[0, 0], Z[0, 1], Z[0, 2])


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
def _uw_step(coef, u, w1, w2, z_u, z_w1, z_w2):
    """One grid step of u (AR(1)) and of the w filter state.

    ``coef`` = (phi, bu, p0, p1, p2, p3, q0, q2, q3), the level's step parameters. The
    operations of :func:`gust_next_uw` (and :func:`_so_step`) in their order. Returns the new
    (u_g, w state 1, w state 2).
    """
    phi, bu, p0, p1, p2, p3, q0, q2, q3 = coef
    n1 = p0 * w1 + p1 * w2 + q0 * z_w1
    n2 = p2 * w1 + p3 * w2 + q2 * z_w1 + q3 * z_w2
    return phi * u + bu * z_u, n1, n2


@njit(cache=True, inline="always")
def gust_fill_uw(table, row, rngs, gstates, bufs, l, k0, k1, mask):
    """:func:`gust_next_uw` for grid points k0 + 1 .. k1 in a row, of generator l.

    The points are written to ``bufs[l, k & mask]``.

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
        u, w1, w2 = _uw_step((phi, bu, p0, p1, p2, p3, q0, q2, q3), u, w1, w2, z_u, z_w1, z_w2)
        bufs[l, k & mask, 0] = u
        bufs[l, k & mask, 1] = c0 * w1 + c1 * w2
    gstates[l, 0] = u
    gstates[l, 1] = w1
    gstates[l, 2] = w2
    rngs[l, 0] = s0
    rngs[l, 1] = s1
    rngs[l, 2] = s2
    rngs[l, 3] = s3


@njit(cache=True, error_model="numpy")
def gust_fill_uw_given(table, row, Z, gstates, bufs, l, k0, k1, mask):
    """:func:`gust_fill_uw` with the deviates given: grid point k takes ``Z[k]``.

    The arithmetic is :func:`gust_fill_uw`'s (bit for bit, so that the deviates the seeded
    stream draws reproduce its points). Grid points k >= K = ``Z.shape[0]`` take zero
    innovations; the caller detects them from its point count and refuses the result.

    Parameters
    ----------
    table, row, gstates, bufs, l, k0, k1, mask
        As for :func:`gust_fill_uw`.
    Z : numpy.ndarray
        ``float64[K, 3]`` innovations ``(z_u, z_w1, z_w2)`` per grid point.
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
    n = Z.shape[0]
    for k in range(k0 + 1, k1 + 1):
        z_u = 0.0
        z_w1 = 0.0
        z_w2 = 0.0
        if k < n:
            z_u = Z[k, 0]
            z_w1 = Z[k, 1]
            z_w2 = Z[k, 2]
        u, w1, w2 = _uw_step((phi, bu, p0, p1, p2, p3, q0, q2, q3), u, w1, w2, z_u, z_w1, z_w2)
        bufs[l, k & mask, 0] = u
        bufs[l, k & mask, 1] = c0 * w1 + c1 * w2
    gstates[l, 0] = u
    gstates[l, 1] = w1
    gstates[l, 2] = w2


@njit(cache=True)
def draw_uw_innovations(rng, Z):
    """Fill ``Z`` (``float64[K, 3]``) with the next 3 K deviates of the u/w stream, in its order.

    These are exactly the deviates that :func:`gust_start_uw` and :func:`gust_fill_uw` draw
    for grid points 0 .. K - 1 from the same state ``rng`` (``uint64[4]``, advanced).
    """
    for k in range(Z.shape[0]):
        z_u, z_w1, z_w2 = _three_deviates(rng)
        Z[k, 0] = z_u
        Z[k, 1] = z_w1
        Z[k, 2] = z_w2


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


# ---------------------------------------------------------------------------------------------
# Column blocks: the u/w generator of up to COLS streams at once, SIMD across the streams.
#
# Flat blocks with rows COLS apart (see stochsep.core.rng.COLS), column j = one stream:
#   U  (uint64, >= 11 rows): 0-3 the xoshiro state (from stochsep.core.rng.streams_into_cols),
#       4-7 scratch (the state before a grid point's draws), 8-10 scratch (its three outputs);
#   Fv (float64, >= 22 rows): the parameter rows below, the gust state, 19-21 scratch;
#   cg (float64): grid point k of column j has u_g at 2 (k COLS + j), w_g right after it.
# The draws and arithmetic per column are gust_start_uw's and gust_fill_uw's, bit for bit.

#: Fv rows: phi_u, b_u, Phi_w (4), Lq_w[0], Lq_w[2], Lq_w[3], C_w (2), sigma_u, Ls_w[0],
#: Ls_w[2], Ls_w[3], live (1.0: the column draws; 0.0: level none or no turbulence, gusts 0)
GC_PHI, GC_BU, GC_P, GC_Q0, GC_Q2, GC_Q3, GC_C, GC_SU, GC_S0, GC_S2, GC_S3, GC_LIVE = (
    0,
    1,
    2,
    6,
    7,
    8,
    9,
    11,
    12,
    13,
    14,
    15,
)
#: Fv rows of the gust state after the last grid point: u_g, and the w filter state (2)
GC_U, GC_W1, GC_W2 = 16, 17, 18
_GC_Z = 19
#: rows of U and Fv that a column block needs
GC_NU = 11
GC_NF = 23


@njit(cache=True, error_model="numpy")
def gust_cols_params(table, rows, cols, n, Fv):
    """Parameter rows of a column block: column ``c`` gets ``table[rows[cols[c]]]``.

    ``rows[...] < 0``: no turbulence, the column's gusts are 0 and it draws nothing.

    Parameters
    ----------
    table : numpy.ndarray
        ``float64[n_rows, N_PARAMS]`` from :func:`stochsep.turbulence.gust_parameters`.
    rows : numpy.ndarray
        ``int64[:]``, parameter rows (-1: none).
    cols, n : numpy.ndarray, int
        Column c (< n <= COLS) takes parameter row ``rows[cols[c]]``.
    Fv : numpy.ndarray
        ``float64[>= GC_NF * COLS]``; rows ``GC_PHI`` .. ``GC_LIVE`` are written.
    """
    for j in range(n):
        i = cols[j]
        r = max(rows[i], 0)
        Fv[GC_PHI * COLS + j] = table[r, P_PHI_U]
        Fv[GC_BU * COLS + j] = table[r, P_BU]
        for q in range(4):
            Fv[(GC_P + q) * COLS + j] = table[r, P_W + B_PHI + q]
        Fv[GC_Q0 * COLS + j] = table[r, P_W + B_LQ]
        Fv[GC_Q2 * COLS + j] = table[r, P_W + B_LQ + 2]
        Fv[GC_Q3 * COLS + j] = table[r, P_W + B_LQ + 3]
        Fv[GC_C * COLS + j] = table[r, P_W + B_C]
        Fv[(GC_C + 1) * COLS + j] = table[r, P_W + B_C + 1]
        Fv[GC_SU * COLS + j] = table[r, P_SIGMA_U]
        Fv[GC_S0 * COLS + j] = table[r, P_W + B_LS]
        Fv[GC_S2 * COLS + j] = table[r, P_W + B_LS + 2]
        Fv[GC_S3 * COLS + j] = table[r, P_W + B_LS + 3]
        live = rows[i] >= 0 and table[r, P_ZERO] == 0.0
        Fv[GC_LIVE * COLS + j] = 1.0 if live else 0.0


@njit(cache=True)
def _three_full(s0, s1, s2, s3):
    """:func:`_three_local` out of line, scalar arguments only (a cheap call)."""
    return _three_local(s0, s1, s2, s3)


@njit(cache=True, inline="always")
def _col_commit(Fv, gk, j, u, n1, n2):
    """Store grid point (u, C_w . (n1, n2)) of column j and its gust state (0 when not live)."""
    live = Fv[GC_LIVE * COLS + j] != 0.0
    u = u if live else 0.0
    n1 = n1 if live else 0.0
    n2 = n2 if live else 0.0
    Fv[GC_U * COLS + j] = u
    Fv[GC_W1 * COLS + j] = n1
    Fv[GC_W2 * COLS + j] = n2
    w = Fv[GC_C * COLS + j] * n1 + Fv[(GC_C + 1) * COLS + j] * n2  # (unconditional loads:
    gk[2 * j] = u  # a load under a condition is control flow the loop vectoriser cannot select)
    gk[2 * j + 1] = w if live else 0.0


@njit(cache=True, error_model="numpy")
def _cols_point(Fv, U, gk, n, first):
    """Grid point of columns 0..n-1 into gk (cg's two rows of the point).

    The start (gust_start_uw) when ``first``, else one step (gust_fill_uw). Four passes: the
    xoshiro outputs (SIMD; the old state kept in rows 4-7), the ziggurat's fast path (SIMD, its
    table look-ups as gathers), a redo of the rare columns with a rejected fast draw (scalar:
    their three deviates from the old state with the full ziggurat), the filter (SIMD). A column
    that is not live advances its stream too (harmless: it never draws a deviate that counts).
    """
    for j in range(n):
        s0 = U[j]
        s1 = U[COLS + j]
        s2 = U[2 * COLS + j]
        s3 = U[3 * COLS + j]
        U[4 * COLS + j] = s0
        U[5 * COLS + j] = s1
        U[6 * COLS + j] = s2
        U[7 * COLS + j] = s3
        o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
        U[8 * COLS + j] = o
        o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
        U[9 * COLS + j] = o
        o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
        U[10 * COLS + j] = o
        U[j] = s0
        U[COLS + j] = s1
        U[2 * COLS + j] = s2
        U[3 * COLS + j] = s3
    for j in range(n):
        zu, ok1 = zig_fast(U[8 * COLS + j])
        z1, ok2 = zig_fast(U[9 * COLS + j])
        z2, ok3 = zig_fast(U[10 * COLS + j])
        Fv[_GC_Z * COLS + j] = zu
        Fv[(_GC_Z + 1) * COLS + j] = z1
        Fv[(_GC_Z + 2) * COLS + j] = z2
        Fv[(_GC_Z + 3) * COLS + j] = 0.0 if ok1 & ok2 & ok3 else 1.0
    for j in range(n):
        if Fv[(_GC_Z + 3) * COLS + j] != 0.0:
            zu, z1, z2, U[j], U[COLS + j], U[2 * COLS + j], U[3 * COLS + j] = _three_full(
                U[4 * COLS + j], U[5 * COLS + j], U[6 * COLS + j], U[7 * COLS + j]
            )
            Fv[_GC_Z * COLS + j] = zu
            Fv[(_GC_Z + 1) * COLS + j] = z1
            Fv[(_GC_Z + 2) * COLS + j] = z2
    if first:
        for j in range(n):
            z1 = Fv[(_GC_Z + 1) * COLS + j]
            u = Fv[GC_SU * COLS + j] * Fv[_GC_Z * COLS + j]
            n1 = Fv[GC_S0 * COLS + j] * z1
            n2 = Fv[GC_S2 * COLS + j] * z1 + Fv[GC_S3 * COLS + j] * Fv[(_GC_Z + 2) * COLS + j]
            _col_commit(Fv, gk, j, u, n1, n2)
    else:
        for j in range(n):
            z1 = Fv[(_GC_Z + 1) * COLS + j]
            w1 = Fv[GC_W1 * COLS + j]
            w2 = Fv[GC_W2 * COLS + j]
            u = (
                Fv[GC_PHI * COLS + j] * Fv[GC_U * COLS + j]
                + Fv[GC_BU * COLS + j] * Fv[_GC_Z * COLS + j]
            )
            n1 = (
                Fv[GC_P * COLS + j] * w1
                + Fv[(GC_P + 1) * COLS + j] * w2
                + Fv[GC_Q0 * COLS + j] * z1
            )
            n2 = (
                Fv[(GC_P + 2) * COLS + j] * w1
                + Fv[(GC_P + 3) * COLS + j] * w2
                + Fv[GC_Q2 * COLS + j] * z1
                + Fv[GC_Q3 * COLS + j] * Fv[(_GC_Z + 2) * COLS + j]
            )
            _col_commit(Fv, gk, j, u, n1, n2)


@njit(cache=True, error_model="numpy")
def gust_cols_fill(Fv, U, cg, kcol, n, k0, k1):
    """Grid points ``k0 .. min(k1, kcol[c]) - 1`` of each column ``c < n`` of a column block.

    SIMD across the columns (about 6 ns a point, against 8.6-17 ns stream by stream).

    Point 0 is the stream's start (:func:`gust_start_uw`), every later one a step
    (:func:`gust_fill_uw`); each column continues from its state in U and Fv, so that calls
    for consecutive ranges give the points of one call. Bit-identical to those functions on
    the column's stream (U rows 0-3, e.g. from :func:`stochsep.core.rng.streams_into_cols`)
    with the column's parameters (:func:`gust_cols_params`).

    Parameters
    ----------
    Fv, U : numpy.ndarray
        The block's float and uint64 rows (see the section comment above).
    cg : numpy.ndarray
        ``float64[>= 2 * k1 * COLS]``; receives the points (u_g at ``2 (k COLS + j)``, w_g at
        the next index, m/s).
    kcol : numpy.ndarray
        ``int64[>= n]``, non-increasing: the points column c is to have (the columns that
        need more come first, so that each point is one loop over the columns that need it).
    n, k0, k1 : int
        Columns (``<= COLS``) and the range of grid points.
    """
    m = n
    for k in range(k0, k1):
        while m > 0 and kcol[m - 1] <= k:
            m -= 1
        if m == 0:
            break
        _cols_point(Fv, U, cg[2 * k * COLS : (2 * k + 2) * COLS], m, k == 0)


@njit(cache=True, error_model="numpy")
def gust_col_extend(Fv, U, cg, j, k0, k1):
    """Grid points ``k0 .. k1 - 1`` (``k0 >= 1``) of column j alone, scalar.

    The same draws and arithmetic as :func:`gust_cols_fill` (and :func:`gust_fill_uw`),
    continuing its state.
    """
    if Fv[GC_LIVE * COLS + j] == 0.0:
        for k in range(k0, k1):
            cg[2 * (k * COLS + j)] = 0.0
            cg[2 * (k * COLS + j) + 1] = 0.0
        return
    phi = Fv[GC_PHI * COLS + j]
    bu = Fv[GC_BU * COLS + j]
    p0 = Fv[GC_P * COLS + j]
    p1 = Fv[(GC_P + 1) * COLS + j]
    p2 = Fv[(GC_P + 2) * COLS + j]
    p3 = Fv[(GC_P + 3) * COLS + j]
    q0 = Fv[GC_Q0 * COLS + j]
    q2 = Fv[GC_Q2 * COLS + j]
    q3 = Fv[GC_Q3 * COLS + j]
    c0 = Fv[GC_C * COLS + j]
    c1 = Fv[(GC_C + 1) * COLS + j]
    u = Fv[GC_U * COLS + j]
    w1 = Fv[GC_W1 * COLS + j]
    w2 = Fv[GC_W2 * COLS + j]
    s0 = U[j]
    s1 = U[COLS + j]
    s2 = U[2 * COLS + j]
    s3 = U[3 * COLS + j]
    for k in range(k0, k1):
        z_u, z_w1, z_w2, s0, s1, s2, s3 = _three_local(s0, s1, s2, s3)
        u, w1, w2 = _uw_step((phi, bu, p0, p1, p2, p3, q0, q2, q3), u, w1, w2, z_u, z_w1, z_w2)
        cg[2 * (k * COLS + j)] = u
        cg[2 * (k * COLS + j) + 1] = c0 * w1 + c1 * w2
    Fv[GC_U * COLS + j] = u
    Fv[GC_W1 * COLS + j] = w1
    Fv[GC_W2 * COLS + j] = w2
    U[j] = s0
    U[COLS + j] = s1
    U[2 * COLS + j] = s2
    U[3 * COLS + j] = s3
