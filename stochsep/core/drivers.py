"""The drivers: the parameter columns, and the parallel loops that route rows to the kernels.

:func:`fill_params` fills the parameter columns from the engine's inputs. :func:`run_batch`
routes column blocks to the lane variants (:func:`_blocks`) and the rows no lane takes to the
reference kernel (:func:`_drive_columns`); :func:`run_steered` runs every row on the
reference kernel with given gust innovations, :func:`draw_innovations` draws the seeded ones.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange

from stochsep.core import routing
from stochsep.core.air import (
    _NO_Z,
)
from stochsep.core.aircraft import _aircraft_deviate
from stochsep.core.gusts import (
    P_ZERO,
    draw_uw_innovations,
)
from stochsep.core.lane_steps import (
    _SLACK,
    LANES,
)
from stochsep.core.lanes import (
    _lanes_free,
    _lanes_free_rk4,
    _lanes_general,
    _lanes_plain,
    _lanes_plain_flow,
    _lanes_turb,
    _lanes_turb_flow,
)
from stochsep.core.layout import (
    C_HALF_T,
    C_HCD0,
    C_HK,
    C_LE_X,
    C_LE_Z,
    C_RHO,
    C_TE_X,
    C_TE_Z,
    C_VX0,
    C_VZ0,
    C_X0,
    C_Z0,
    FLAG_SHORT,
    G_PITCH_TOL,
    I_LEVEL,
    I_ROUTE,
    I_SPAWN,
    N_SPAWN,
    P_AX,
    P_AZ,
    P_BX,
    P_BZ,
    P_CD,
    P_CL,
    P_CLA,
    P_COS_A,
    P_KK,
    P_R,
    P_REACH,
    P_SIN_A,
    P_THETA,
    P_V,
    P_VX0,
    P_VZ0,
    P_X0,
    P_XLIM,
    P_Z0,
    ROUTE_FLOW,
    ROUTE_LANES,
)
from stochsep.core.physics import (
    _hoerner,
)
from stochsep.core.reference import run_column, workspace
from stochsep.core.rng import COLS, init_stream_into


@njit(cache=True, parallel=True, error_model="numpy")
def fill_params(P, V, m, L, D, alpha, pitch, cla, cl, cd, consts, hoerner):
    """Fill the parameter columns P (NP, n) from per-trajectory inputs, in one parallel pass.

    Parameters
    ----------
    P : float64 array, shape (NP, n)
        Written (the rows ``P_*`` of :mod:`stochsep.core.layout`).
    V, m, L, D : float64 arrays, shape (n,)
        Airspeed (m/s), store mass (kg), length (m), diameter (m).
    alpha, pitch : float64 arrays, shape (n,)
        Store angle of attack or attitude (rad); aircraft pitch attitude (rad).
    cla : float64 array, shape (n,)
        The aircraft's lift coefficient C_L,A (1), which scales its flow field.
    cl, cd : float64 arrays, shape (n,) (or any length when ``hoerner``)
        Constant lift and drag coefficients (1; zero when the kernel computes them in flight).
    consts : float64 array, shape (NC, 1) or (NC, n)
        The rows ``C_*`` of :mod:`stochsep.core.layout`: rho (kg/m^3), tail half-thickness
        (m), leading and trailing edge x_A, z_A (m), release offset x, z (m), release velocity
        x, z (m/s, relative to the aircraft), Hoerner k and C_D0 + dC_D0 (1); one column for
        all trajectories, or one each.
    hoerner : bool
        Compute the constant coefficients from alpha with Hoerner's model (:func:`_hoerner`)
        instead of taking cl, cd.
    """
    stride = 1 if consts.shape[1] > 1 else 0  # column of trajectory i: i * stride
    for i in prange(P.shape[1]):
        j = i * stride
        rho = consts[C_RHO, j]
        half_t = consts[C_HALF_T, j]
        lex = consts[C_LE_X, j]
        lez = consts[C_LE_Z, j]
        tex = consts[C_TE_X, j]
        tez = consts[C_TE_Z, j]
        R = 0.5 * math.hypot(L[i], D[i])
        c = math.cos(pitch[i])
        s = math.sin(pitch[i])
        P[P_V, i] = V[i]
        P[P_KK, i] = rho * (L[i] * D[i]) / (2.0 * m[i])
        if hoerner:
            P[P_CL, i], P[P_CD, i] = _hoerner(
                math.sin(alpha[i]), math.cos(alpha[i]), consts[C_HK, j], consts[C_HCD0, j]
            )
        else:
            P[P_CL, i] = cl[i]
            P[P_CD, i] = cd[i]
        P[P_THETA, i] = alpha[i]
        P[P_REACH, i] = R + half_t
        P[P_R, i] = R
        P[P_AX, i] = c * lex - s * lez
        P[P_AZ, i] = s * lex + c * lez
        P[P_BX, i] = c * tex - s * tez
        P[P_BZ, i] = s * tex + c * tez
        P[P_COS_A, i] = c
        P[P_SIN_A, i] = s
        P[P_XLIM, i] = tex - R - 1.0
        P[P_X0, i] = consts[C_X0, j]
        P[P_Z0, i] = consts[C_Z0, j]
        P[P_VX0, i] = V[i] + consts[C_VX0, j]
        P[P_VZ0, i] = consts[C_VZ0, j]
        P[P_CLA, i] = cla[i]


#: trajectories per parallel work item (many small items: costs vary with airspeed and alpha;
#: one column block of the lane kernel)
_CHUNK = COLS

# Drivers. Each is one parallel loop over column blocks (or rows) that calls one kernel
# variant directly: numba links a callee's IR into its caller and optimises and generates the
# machine code of the whole again, so every level of njit calls between a driver and a variant,
# and every variant a driver can reach, is compiled once more. The choice of variant per block
# is made in Python (run_batch), and each driver compiles only what its blocks need.


@njit(cache=True, inline="always", error_model="numpy")
def _block(starts, c, hi):
    """Column block c of a driver: its rows [b, e) and the lane count nl (0 when empty).

    The lane count reaches the lane loops as a value LLVM cannot fold to the constant LANES:
    with a constant trip count of 8 it unrolls them fully and leaves scalar code; with a
    run-time one its loop vectoriser emits packed (AVX) arithmetic across lanes.
    """
    b = starts[c]
    e = min(hi, b + COLS)
    return b, e, LANES if e > b else 0


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_plain(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The plain lane variant on the column blocks [starts[c], min(hi, starts[c] + COLS))."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_plain(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_plain_flow(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The plain lane variant with the aircraft's flow field (see :func:`_drive_plain`)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_plain_flow(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_turb(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, blocks, gave_up):
    """The turbulent lane variant on column blocks (see :func:`_drive_plain`).

    ``blocks`` = (starts, hi); ``gave_up[c]`` (int64) is set to the step at which block c's
    turbulent path gave up, or 0: such a block must be run again on the general path. (An
    array written in a prange loop must be an argument of its own: written through a tuple
    argument, numba 0.68 drops the writes.)
    """
    starts, hi = blocks
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        gave_up[c] = _lanes_turb(
            P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, _SLACK
        )


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_turb_flow(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, blocks, gave_up):
    """The turbulent lane variant with the aircraft's flow field (see :func:`_drive_turb`).

    A block that gives up (``gave_up[c]`` != 0) must be run again on the reference kernel.
    """
    starts, hi = blocks
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        gave_up[c] = _lanes_turb_flow(
            P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, _SLACK
        )


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_general(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The general lane variant on column blocks (see :func:`_drive_plain`)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_general(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_free(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The free-attitude lane variant on column blocks (see :func:`_drive_plain`)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_free(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_free_rk4(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, starts, hi):
    """The free-attitude lane variant on RK4's fixed steps on column blocks (pitch_method rk4)."""
    for c in prange(starts.size):
        b, e, nl = _block(starts, c, hi)
        _lanes_free_rk4(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, b, e, nl, 0.0)


#: rows per parallel work item of the reference-kernel drivers
_ROW_CHUNK = 32


@njit(cache=True, parallel=True, error_model="numpy")
def _drive_columns(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, rows, Z, need):
    """:func:`run_column` on the listed rows (int64), 32 rows per work item, one workspace each.

    ``Z`` (``float64[n, K, 3]``): with n > 0, row i's gust innovations (:func:`run_steered`),
    ``need[i]`` receives its number of gust grid points and :data:`FLAG_SHORT` is set where that
    exceeds K; with n = 0 (``Z`` of shape (0, 0, 3)) the rows draw from their seeded streams and
    ``need`` is not touched.
    """
    n = rows.size
    steered = Z.shape[0] > 0
    K = Z.shape[1]
    for c in prange((n + _ROW_CHUNK - 1) // _ROW_CHUNK):
        ws = workspace()
        rec = np.zeros((0, 8))
        nbuf = ws[1]
        for j in range(c * _ROW_CHUNK, min(n, (c + 1) * _ROW_CHUNK)):
            i = rows[j]
            wsi = ws
            if steered:
                wsi = (ws[0], ws[1], ws[2], ws[3], ws[4], ws[5], ws[6], ws[7], ws[8], ws[9], Z[i])
            nbuf[0] = 0
            fl = run_column(P, I, i, G, tb, tcl, tcd, gust_table, seed_words, out, rec, wsi)
            if steered:
                need[i] = nbuf[0] if I[I_LEVEL, i] >= 0 else 0
                if need[i] > K:
                    fl |= FLAG_SHORT
            flags[i] = fl


#: the empty counts of :func:`_drive_columns` on the seeded streams
_NO_NEED = np.zeros(0, np.int64)


def _blocks(I, G, lo, hi):
    """The routing of rows [lo, hi) (:func:`stochsep.core.routing.route`; see :func:`run_batch`).

    Writes each row's route into ``I[I_ROUTE, lo:hi]`` and returns the rows for the reference
    kernel (tabulated modes, free-attitude rows with turbulence or a C_m table, no step to take)
    and the starts (int64) of the column blocks of COLS rows from lo for the plain, turbulent,
    general and free variants (those of the plain variant with the aircraft's flow field are
    :func:`stochsep.core.routing.route`'s ``"plain_flow"``).
    """
    r = routing.route(I, G, lo, hi)
    return r["columns"], r["plain"], r["turb"], r["general"], r["free"]


def run_batch(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo=0, hi=None):
    """Integrate the independent trajectories ``lo:hi`` (default: all) in parallel.

    ``P`` (NP, n), ``I`` (NI, n): one column per trajectory (see the module docstring and
    :func:`run_one`). Column blocks of ``COLS`` rows go to a lane variant (plain, turbulent,
    general or free: :func:`_blocks`), dynamically scheduled one block at a time (costs vary a lot with
    airspeed and alpha); a turbulent block whose path gives up is run again on the general
    path, and the rows no lane takes on :func:`run_column`. Per trajectory the arithmetic is
    exactly run_one's and the random stream depends only on its own column, so the results are
    bit-identical to run_one's, whatever the thread count, the chunking or the order of the
    columns. ``out`` (NOUT, n) and ``flags`` (n,) are written in place.
    """
    if hi is None:
        hi = P.shape[1]
    if hi <= lo:
        return
    args = (P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags)
    r = routing.route(I, G, lo, hi)
    off, plain, turb, general, free = r["columns"], r["plain"], r["turb"], r["general"], r["free"]
    with numba.parallel_chunksize(1):
        if r["plain_flow"].size:
            _drive_plain_flow(*args, r["plain_flow"], hi)
        if r["turb_flow"].size:
            gave_up = np.zeros(r["turb_flow"].size, np.int64)
            _drive_turb_flow(*args, (r["turb_flow"], hi), gave_up)
            # (the rare bound overrun: the block's rows to the reference kernel, before it runs)
            off = np.sort(np.concatenate((
                off, routing.demote(I, G, r["turb_flow"][gave_up != 0], hi, None, ROUTE_FLOW)
            )))  # fmt: skip
        if off.size:
            _drive_columns(*args, off, _NO_Z, _NO_NEED)
        if free.size and G[G_PITCH_TOL] > 0.0:
            _drive_free(*args, free, hi)
        elif free.size:
            _drive_free_rk4(*args, free, hi)
        if plain.size:
            _drive_plain(*args, plain, hi)
        if turb.size:
            gave_up = np.zeros(turb.size, np.int64)
            _drive_turb(*args, (turb, hi), gave_up)
            # (the rare bound overrun sends the block to the general path, its plunge rows to
            # the reference kernel: same results)
            back = turb[gave_up != 0]
            demoted = routing.demote(I, G, back, hi, "general")
            if demoted.size:
                _drive_columns(*args, demoted, _NO_Z, _NO_NEED)
            general = np.sort(np.concatenate((general, back)))
        if general.size:
            _drive_general(*args, general, hi)


def calm_batch(I, G):
    """Whether :func:`run_batch_calm` may run the batch (:func:`stochsep.core.routing.calm`).

    It may when no row has a feature: mode 0, no turbulence, a step to take.
    """
    return routing.calm(I, G)


def run_batch_calm(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, lo=0, hi=None):
    """:func:`run_batch` for a batch where :func:`calm_batch` holds (bit-identical results).

    Every block of such a batch takes the plain lane variant; this entry skips the routing, and
    a calm study's cold start compiles that variant alone.
    """
    if hi is None:
        hi = P.shape[1]
    if hi <= lo:
        return
    I[I_ROUTE, lo:hi] = ROUTE_LANES  # (every row's route, as routing.route writes it)
    with numba.parallel_chunksize(1):
        _drive_plain(
            P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags,
            np.arange(lo, hi, COLS, dtype=np.int64), hi,
        )  # fmt: skip


@njit(cache=True, error_model="numpy")
def run_serial(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags):
    """The reference batch: run_one column by column (one thread). For tests and benchmarks."""
    ws = workspace()
    rec = np.zeros((0, 8))
    for i in range(P.shape[1]):
        flags[i] = run_column(P, I, i, G, tb, tcl, tcd, gust_table, seed_words, out, rec, ws)


def run_steered(P, I, G, tb, tcl, tcd, gust_table, seed_words, Z, out, flags, need):
    """Integrate every column of P with its gust innovations given (run_one, in parallel).

    ``Z`` (``float64[n, K, 3]``, C order): row i holds the standard-normal innovations
    ``(z_u, z_w1, z_w2)`` of trajectory i's gust grid points 0 .. K - 1, which the seeded run
    draws from the trajectory's stream (:func:`draw_innovations` returns exactly those). Rows
    without turbulence ignore it. ``out`` (NOUT, n) and ``flags`` (n,) as for
    :func:`run_batch`; ``need[i]`` receives the number of grid points trajectory i generated
    (0 without turbulence); where it exceeds K the flag :data:`FLAG_SHORT` is set (the points
    beyond K took zero innovations, so the result is not the one asked for).
    """
    rows = np.arange(P.shape[1], dtype=np.int64)
    with numba.parallel_chunksize(1):
        _drive_columns(P, I, G, tb, tcl, tcd, gust_table, seed_words, out, flags, rows, Z, need)


@njit(cache=True, error_model="numpy")
def draw_innovations(I, gust_table, seed_words, Z):
    """The gust innovations the seeded run draws: trajectory i's stream into ``Z[i]``.

    ``Z`` (``float64[n, K, 3]``) receives, for every turbulent column i of I (gust row >= 0,
    level with nonzero intensities), the first 3 K deviates of its stream keyed as run_one
    keys it (spawn key ``I[I_SPAWN:, i]``), in the generator's order; other rows get zeros.
    With a fourth component (``float64[n, K, 4]``, the aircraft's plunge) ``Z[i, 0, 3]``
    receives the deviate z_a of its stationary start from the aircraft's stream, as run_one
    draws it (:func:`stochsep.core.aircraft._aircraft_deviate`), and ``Z[i, k, 3]`` is 0 for k > 0.
    """
    spawn = np.zeros(4, np.uint32)
    pool = np.zeros(4, np.uint64)
    rng = np.zeros(4, np.uint64)
    spawn_a = np.zeros(N_SPAWN + 1, np.uint32)
    for i in range(Z.shape[0]):
        level = I[I_LEVEL, i]
        for k in range(Z.shape[1]):
            for c in range(Z.shape[2]):
                Z[i, k, c] = 0.0
        if level < 0 or gust_table[level, P_ZERO] != 0.0:
            continue
        for q in range(N_SPAWN):
            spawn[q] = np.uint32(I[I_SPAWN + q, i])
        init_stream_into(seed_words, spawn, pool, rng)
        draw_uw_innovations(rng, Z[i])
        if Z.shape[2] > 3 and Z.shape[1] > 0:
            for q in range(N_SPAWN):
                spawn_a[q] = np.uint32(I[I_SPAWN + q, i])
            Z[i, 0, 3] = _aircraft_deviate(seed_words, spawn_a, pool, rng)
