"""Incremental Dryden gust generation on a grid in x, for the trajectory kernel (numba).

The gust field is frozen in the air mass (Taylor): it is a function of the E-frame position x
(m), sampled at grid points ``x_k = k Δx``, ``k = 0, 1, 2, ...``. The kernel calls
:func:`gust_start` once per trajectory and :func:`gust_next` each time it passes the next grid
point; both write ``out[0] = u_g``, ``out[1] = w_g``, ``out[2] = v_g`` (m/s).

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
state, ``[3:5]`` v shaping-filter state.

Draw order (fixed)
------------------
At every grid point (the start and each step) exactly three normal pairs are drawn with
:func:`stochsep.core.rng.next_normal_pair` (Marsaglia polar: two uint64 outputs per attempt,
six when no attempt is rejected), in this order::

    (z_u, z_w1) = pair 1
    (z_w2, z_v1) = pair 2
    (z_v2, _)    = pair 3   (second deviate discarded)

u uses ``z_u``, w uses ``(z_w1, z_w2)``, v uses ``(z_v1, z_v2)``. At the start
``s = Ls · z``; at a step ``s ← Φ s + Lq · z``, ``u ← φ_u u + b_u z_u``. When the zero flag is
set (level ``none``) nothing is drawn, the state is set to 0 and the outputs are exactly 0.0.

Performance
-----------
:func:`gust_start` and :func:`gust_next` are declared ``inline="always"`` so that numba inlines
them into the caller's IR: a non-inlined call costs ~15 ns of array reference counting, more than
the whole level-``none`` step. Numba's on-disk cache does not track callees in other modules:
after editing this module or :mod:`stochsep.core.rng`, delete the stale ``*.nbi``/``*.nbc`` files
of the calling kernels (``__pycache__``).
"""

from __future__ import annotations

from numba import njit

from stochsep.core.rng import next_normal_pair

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
    "gust_next",
    "gust_start",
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
def _second_order_step(params, off, gstate, i0, z1, z2):
    s1 = gstate[i0]
    s2 = gstate[i0 + 1]
    p = off + B_PHI
    q = off + B_LQ
    n1 = params[p] * s1 + params[p + 1] * s2 + params[q] * z1
    n2 = params[p + 2] * s1 + params[p + 3] * s2 + params[q + 2] * z1 + params[q + 3] * z2
    gstate[i0] = n1
    gstate[i0 + 1] = n2
    c = off + B_C
    return params[c] * n1 + params[c + 1] * n2


@njit(cache=True, inline="always")
def gust_start(params, rng, gstate, out):
    """Draw the stationary initial gust state and write grid point 0.

    Parameters
    ----------
    params : numpy.ndarray
        ``float64[N_PARAMS]`` from :func:`stochsep.turbulence.gust_parameters`.
    rng : numpy.ndarray
        ``uint64[4]`` xoshiro256** state, advanced in place (3 normal pairs, see the draw order).
    gstate : numpy.ndarray
        ``float64[>= 5]``, overwritten with the initial state.
    out : numpy.ndarray
        ``float64[>= 3]``; receives ``u_g, w_g, v_g`` (m/s) at x = 0.
    """
    if params[P_ZERO] != 0.0:
        for i in range(N_GSTATE):
            gstate[i] = 0.0
        out[0] = 0.0
        out[1] = 0.0
        out[2] = 0.0
        return
    z_u, z_w1 = next_normal_pair(rng)
    z_w2, z_v1 = next_normal_pair(rng)
    z_v2, _unused = next_normal_pair(rng)
    u = params[P_SIGMA_U] * z_u
    gstate[0] = u
    out[0] = u
    out[1] = _second_order_start(params, P_W, gstate, 1, z_w1, z_w2)
    out[2] = _second_order_start(params, P_V, gstate, 3, z_v1, z_v2)


@njit(cache=True, inline="always")
def gust_next(params, rng, gstate, out):
    """Advance the gust state by one grid step Δx and write the next point.

    Parameters
    ----------
    params : numpy.ndarray
        ``float64[N_PARAMS]`` from :func:`stochsep.turbulence.gust_parameters`.
    rng : numpy.ndarray
        ``uint64[4]`` xoshiro256** state, advanced in place (3 normal pairs, see the draw order).
    gstate : numpy.ndarray
        ``float64[>= 5]`` state from :func:`gust_start` / the previous call, updated in place.
    out : numpy.ndarray
        ``float64[>= 3]``; receives ``u_g, w_g, v_g`` (m/s) at the next grid point.
    """
    if params[P_ZERO] != 0.0:
        out[0] = 0.0
        out[1] = 0.0
        out[2] = 0.0
        return
    z_u, z_w1 = next_normal_pair(rng)
    z_w2, z_v1 = next_normal_pair(rng)
    z_v2, _unused = next_normal_pair(rng)
    u = params[P_PHI_U] * gstate[0] + params[P_BU] * z_u
    gstate[0] = u
    out[0] = u
    out[1] = _second_order_step(params, P_W, gstate, 1, z_w1, z_w2)
    out[2] = _second_order_step(params, P_V, gstate, 3, z_v1, z_v2)
