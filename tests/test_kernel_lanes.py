"""The lane kernel (run_batch) against the reference kernel (run_one), bit for bit.

run_batch advances several trajectories in lockstep and refills lanes as trajectories end; per
trajectory it must perform exactly run_one's floating-point operations, so every output and
flag must be *equal* (not close) to a plain loop of run_one, for any thread count, chunking or
row order.
"""

from __future__ import annotations

import math
from pathlib import Path

import numba
import numpy as np
import pytest

import stochsep
from stochsep.core import kernel, layout, routing
from stochsep.core.rng import init_stream, init_stream_into, seed_words
from stochsep.engine import _build, _kernel_inputs
from tests.conftest import random_paper_samples

N = 3000


def _samples(n: int, seed: int, levels: tuple[str, ...]):
    return random_paper_samples(n, seed, levels)


def _config(hold: str, model: str = "hoerner", plunge: bool = False):
    cfg = dict(stochsep.load_config())
    cfg["aero"] = dict(cfg["aero"], hold=hold, model=model)
    if plunge:
        cfg["aircraft"] = dict(cfg["aircraft"], gust_response="plunge")
    if model == "tabulated":
        cfg["aero"]["table"] = str(Path(__file__).parent / "data" / "aero_table.csv")
    cfg["seed"] = 2024
    return cfg


def _arrays(levels, hold, seed=5, n=N, model="hoerner", plunge=False):
    a = _build(_samples(n, seed, levels), _config(hold, model, plunge))
    return list(_kernel_inputs(a))


def _reference(args):
    n = args[0].shape[1]
    out = np.zeros((kernel.NOUT, n))
    flags = np.zeros(n, np.int64)
    kernel.run_serial(*args, out, flags)
    return out, flags


def _batch(args, threads=None):
    n = args[0].shape[1]
    out = np.full((kernel.NOUT, n), np.nan)
    flags = np.full(n, -1, np.int64)
    old = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        kernel.run_batch(*args, out, flags)
    finally:
        numba.set_num_threads(old)
    return out, flags


def _assert_bit_identical(a, b):
    out_a, fl_a = a
    out_b, fl_b = b
    # bitwise: compare the raw 64-bit patterns (also distinguishes -0.0 and NaN payloads)
    np.testing.assert_array_equal(out_a.view(np.uint64), out_b.view(np.uint64))
    np.testing.assert_array_equal(fl_a, fl_b)


CASES = [
    (("none",), "angle_of_attack"),
    (("none",), "pitch_attitude"),
    (("weak", "strong"), "angle_of_attack"),
    (("weak", "strong"), "pitch_attitude"),
    (("none", "weak", "moderate", "strong"), "angle_of_attack"),
    (("none", "strong"), "pitch_attitude"),
]


@pytest.mark.parametrize("levels,hold", CASES)
def test_lanes_equal_run_one_bitwise(levels, hold):
    args = _arrays(levels, hold)
    ref = _reference(args)
    assert np.all(np.isfinite(ref[0]))
    assert 0 < (ref[1] & kernel.FLAG_IMPACT).astype(bool).mean() < 1  # both outcomes occur
    if hold == "pitch_attitude":
        assert np.all(args[1][0] == 1)
    for threads in (1, 2):
        _assert_bit_identical(_batch(args, threads), ref)


@pytest.mark.parametrize("levels,hold", [CASES[4], CASES[5]])
def test_the_plunge_s_lanes_equal_run_one_bitwise(levels, hold):
    """The aircraft's plunge (theory §4.5): the turbulent lanes carry it, bit for bit.

    With the attitude held the turbulent rows run on the reference kernel, the calm ones on the
    general lanes: the batch is run_one's either way.
    """
    args = _arrays(levels, hold, seed=8, n=1500, plunge=True)
    ref = _reference(args)
    turbulent = args[1][layout.I_LEVEL] >= 0
    assert np.all(ref[0][layout.O_VZA0][turbulent] != 0.0)
    assert np.all(ref[0][layout.O_DZA][~turbulent] == 0.0)
    r = routing.route(args[1].copy(), args[2], 0, args[0].shape[1])
    assert (r["turb"].size > 0) == (hold == "angle_of_attack")
    for threads in (1, 2):
        _assert_bit_identical(_batch(args, threads), ref)


@pytest.mark.parametrize(
    "levels,hold", [(("none",), "angle_of_attack"), (("none", "strong"), "pitch_attitude")]
)
def test_lanes_independent_of_order_and_splits(levels, hold):
    args = _arrays(levels, hold, seed=11)
    ref = _batch(args, 2)
    n = args[0].shape[1]
    perm = np.random.default_rng(3).permutation(n)
    shuffled = [np.ascontiguousarray(x[:, perm]) if i < 2 else x for i, x in enumerate(args)]
    out, fl = _batch(shuffled, 2)
    inv = np.argsort(perm)
    _assert_bit_identical((out[:, inv], fl[inv]), ref)
    # sorted by airspeed (very uneven costs), reversed, and odd-sized pieces
    order = np.argsort(args[0][0])[::-1]
    sorted_args = [np.ascontiguousarray(x[:, order]) if i < 2 else x for i, x in enumerate(args)]
    out, fl = _batch(sorted_args, 1)
    _assert_bit_identical((out[:, np.argsort(order)], fl[np.argsort(order)]), ref)
    pieces_out, pieces_fl = [], []
    for lo, hi in [(0, 1), (1, 8), (8, 9 + kernel._CHUNK), (9 + kernel._CHUNK, 1000), (1000, n)]:
        part = [np.ascontiguousarray(x[:, lo:hi]) if i < 2 else x for i, x in enumerate(args)]
        o, f = _batch(part, 2)
        pieces_out.append(o)
        pieces_fl.append(f)
    _assert_bit_identical((np.hstack(pieces_out), np.concatenate(pieces_fl)), ref)


def _run_chunk(*args):
    """Rows [lo, hi) as :func:`run_batch` runs them, on one thread (args: run_batch's)."""
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        kernel.run_batch(*args)
    finally:
        numba.set_num_threads(old)


def test_run_chunk_arbitrary_ranges_and_lane_counts():
    args = _arrays(("none", "weak"), "angle_of_attack", seed=17, n=500)
    ref = _reference(args)
    out = np.full((kernel.NOUT, 500), np.nan)
    fl = np.full(500, -1, np.int64)
    for lo, hi in [(0, 3), (3, 3), (3, 4), (4, 11), (11, 500)]:
        _run_chunk(*args, out, fl, lo, hi)
    _assert_bit_identical((out, fl), ref)


def _turb_blocks(args, out, fl, slack):
    """The turbulent lane variant over all rows, block by block.

    Returns the largest step count at which a block gave up (0: none did).
    """
    n = args[0].shape[1]
    kernel._blocks(args[1], args[2], 0, n)  # (the routing writes the rows' routes)
    return max(
        kernel._lanes_turb(*args, out, fl, b, min(n, b + kernel.COLS), kernel.LANES, slack)
        for b in range(0, n, kernel.COLS)
    )


def test_turbulent_path_overrun_falls_back_to_the_general_path():
    """The turbulent lane path gives up on a stage outside its gust points or window.

    The turbulent lane path generates each step's gust points up to a bound on the step's
    advance and reads them from an 8-point window; a stage outside either makes it give up
    (returning the step it reached), and run_batch then runs the rows on the general path.
    """
    args = _arrays(("weak", "strong"), "angle_of_attack", seed=31, n=300)
    ref = _reference(args)
    n = 300
    out = np.full((kernel.NOUT, n), np.nan)
    fl = np.full(n, -1, np.int64)
    assert _turb_blocks(args, out, fl, -1e3) > 0
    assert _turb_blocks(args, out, fl, kernel._SLACK) == 0
    _assert_bit_identical((out, fl), ref)
    # a gust grid too fine for the window (one step spans > 6 cells of 0.5 m): every chunk
    # falls back, with the same results as run_one
    cfg = _config("angle_of_attack")
    cfg["turbulence"] = dict(cfg["turbulence"], spacing=0.5)
    fine = list(_kernel_inputs(_build(_samples(n, 31, ("weak", "strong")), cfg)))
    out = np.full((kernel.NOUT, n), np.nan)
    assert _turb_blocks(fine, out, fl, kernel._SLACK) > 0
    _assert_bit_identical(_batch(fine, 2), _reference(fine))
    # with the aircraft's plunge the general path has no plunge: those rows go to run_one
    cfg["aircraft"] = dict(cfg["aircraft"], gust_response="plunge")
    fine = list(_kernel_inputs(_build(_samples(n, 31, ("none", "strong")), cfg)))
    assert _turb_blocks(fine, np.full((kernel.NOUT, n), np.nan), fl, kernel._SLACK) > 0
    _assert_bit_identical(_batch(fine, 2), _reference(fine))


@pytest.mark.parametrize(
    ("method", "pitch_dt", "tol"),
    [("rk4", 0.02, 1e-6), ("rk4", 0.1, 1e-6), ("rk45", 0.02, 1e-6), ("rk45", 0.02, 1e-3)],
)
def test_free_attitude_lanes_equal_run_one_bitwise(method, pitch_dt, tol):
    # calm free Hoerner rows run on the free lane variant, turbulent ones on run_one: every
    # output (theta at the closest approach too) equal to run_one's, for 1 and 2 threads and
    # in pieces; initial pitch rates of +-60 degree/s and the full Munk couple, so that stores
    # tumble and some strike (at 0.1 s RK4 steps, and rk45's at the loose 1e-3, turn the
    # attitude by more than kernel._TURN_MAX, where both kernels take its cos and sin from libm
    # again; rk45's steps are rejected and retried, each lane on its own)
    n = 1500
    ds = _samples(n, 37, ("none", "none", "strong"))
    ds["pitch_rate"] = ("sample", np.random.default_rng(37).uniform(-60.0, 60.0, n))
    cfg = _config("free")
    cfg["aero"]["moment"] = dict(cfg["aero"]["moment"], munk_factor=1.0, cg_offset=0.05)
    cfg["integration"] = dict(
        cfg["integration"], pitch_dt=pitch_dt, pitch_method=method, pitch_tol=tol
    )
    args = list(_kernel_inputs(_build(ds, cfg)))
    assert args[2][kernel.G_PITCH_TOL] == (tol if method == "rk45" else 0.0)
    off, _plain, _turb, _general, free = kernel._blocks(args[1], args[2], 0, n)
    assert free.size > 0 and 0 < off.size < n
    ref = _reference(args)
    assert np.all(np.isfinite(ref[0]))
    assert 0 < (ref[1] & kernel.FLAG_IMPACT).astype(bool).mean() < 1
    theta0 = args[0][kernel.P_THETA]
    assert np.abs(ref[0][kernel.O_THETA] - theta0).max() > 1.0  # the attitude moves
    for threads in (1, 2):
        _assert_bit_identical(_batch(args, threads), ref)
    pieces = []
    for lo, hi in [(0, 7), (7, 300), (300, n)]:
        part = [np.ascontiguousarray(x[:, lo:hi]) if i < 2 else x for i, x in enumerate(args)]
        pieces.append(_batch(part, 2))
    out = np.hstack([o for o, _f in pieces])
    _assert_bit_identical((out, np.concatenate([f for _o, f in pieces])), ref)


def test_the_attitude_turn_equals_libm():
    # a free stage's cos and sin of theta0 + d by the Taylor rotation, against math.cos/sin
    rng = np.random.default_rng(41)
    for d in np.concatenate((rng.uniform(-0.5, 0.5, 2000), [0.5, -0.5, 1e-3, 0.0])):
        th = rng.uniform(-10.0, 10.0)
        c, s = kernel._turn(math.cos(th), math.sin(th), d)
        tol = 3e-10 if abs(d) > 0.2 else 3e-14
        assert abs(c - math.cos(th + d)) <= tol and abs(s - math.sin(th + d)) <= tol
    c0, s0 = math.cos(0.7), math.sin(0.7)
    assert kernel._turn(c0, s0, 0.0) == (c0, s0)  # no pitch rate: no turn, exactly


def test_the_normal_force_form_equals_hoerners_lift_and_drag():
    # the kernel's Hoerner force and pitch acceleration of a moving attitude in normal-force
    # form (no division) against the lift/drag form: numpy's C_L, C_D (stochsep.aero) with
    # kk |w| (-C_D w + C_L w_perp), and theory §4.2's q' = km |w| (|w| C_m + C_mq q L/2) with
    # C_m = -C_N dl + munk sin 2 alpha and C_mq = cmq0 - cs |sin alpha|, at random states
    # (every quadrant of alpha)
    rng = np.random.default_rng(43)
    k, cd0 = 1.1, 0.26
    g = 9.80665
    for _ in range(2000):
        wx, wz = rng.uniform(-90.0, 90.0, 2)
        th = rng.uniform(-2.0 * math.pi, 2.0 * math.pi)
        kk, km, dl, munk = rng.uniform(0.001, 0.05), rng.uniform(0.01, 0.5), *rng.uniform(-0.1, 0.1, 1), rng.uniform(0.0, 0.8)  # fmt: skip
        cmq0, cs, lh, q = rng.uniform(-2.0, 0.0), rng.uniform(0.0, 1.0), rng.uniform(0.5, 1.5), rng.uniform(-10.0, 10.0)  # fmt: skip
        st, ct = math.sin(th), math.cos(th)
        ax, az, qd, flag = kernel._free_rhs(
            wx, wz, 0.0, 0.0, (q, st, ct), kk, kernel.MODE_HOERNER, (g, k, cd0),
            (np.zeros(2), np.zeros((4, 1)), np.zeros((4, 1))),
            (km, dl, munk, cmq0, cs, lh), (False, np.zeros(2), np.zeros((4, 1))),
        )  # fmt: skip
        wn = math.hypot(wx, wz)
        al = th - math.atan2(wz, wx)
        cl, cd = stochsep.aero.hoerner_coefficients(al, k=k, cd0=cd0, delta_cd0=0.0)
        ex = kk * wn * (-cd * wx - cl * wz)
        ez = kk * wn * (-cd * wz + cl * wx) - g
        sa, ca = math.sin(al), math.cos(al)
        cm = -(cl * ca + cd * sa) * dl + munk * math.sin(2.0 * al)
        eq = km * wn * (wn * cm + (cmq0 - cs * abs(sa)) * q * lh)
        scale = kk * (k + cd0) * wn * wn + g
        assert abs(ax - ex) <= 1e-13 * scale and abs(az - ez) <= 1e-13 * scale
        assert abs(qd - eq) <= 1e-12 * (km * wn * (wn * (k + cd0 + 1.0) + 2.0 * abs(q) * lh))
        assert flag == 0
    # no wind: gravity alone, no pitch acceleration
    assert kernel._free_rhs(
        0.0, 0.0, 0.0, 0.0, (3.0, 0.5, 0.8), 0.01, kernel.MODE_HOERNER, (g, k, cd0),
        (np.zeros(2), np.zeros((4, 1)), np.zeros((4, 1))),
        (0.1, 0.05, 0.5, -1.0, 0.5, 1.0), (False, np.zeros(2), np.zeros((4, 1))),
    )[:3] == (0.0, -g, 0.0)  # fmt: skip


def test_tabulated_rows_fall_back_to_run_one():
    args = _arrays(("none", "weak"), "pitch_attitude", seed=23, n=400, model="tabulated")
    assert np.all(args[1][0] == 2)
    _assert_bit_identical(_batch(args, 2), _reference(args))


def test_zero_t_max_takes_no_step():
    args = _arrays(("none", "weak"), "angle_of_attack", seed=29, n=50)
    args[2] = args[2].copy()
    args[2][1] = 0.0
    out, fl = _batch(args, 2)
    _assert_bit_identical((out, fl), _reference(args))
    assert np.all(out[5] == 0) and np.all(out[4] == 0.0)


def test_engine_uses_the_lane_kernel_results():
    ds = _samples(400, 31, ("none", "strong"))
    cfg = _config("angle_of_attack")
    res = stochsep.evaluate(ds, cfg, threads=2)
    ref = _reference(_kernel_inputs(_build(ds, cfg)))
    np.testing.assert_array_equal(res["min_clearance"].values, ref[0][0])
    np.testing.assert_array_equal(res["t_end"].values, ref[0][4])
    np.testing.assert_array_equal(res["impact"].values, (ref[1] & kernel.FLAG_IMPACT) != 0)
    # and a trajectory() record reproduces its sample of evaluate
    i = 7
    tr = stochsep.trajectory(
        cfg,
        mass=float(ds.mass[i]),
        length=float(ds.length[i]),
        diameter=float(ds.diameter[i]),
        airspeed=float(ds.airspeed[i]),
        alpha=float(ds.alpha[i]),
        turbulence=str(ds.turbulence.values[i]),
        seed=cfg["seed"],
        sample=i,
        store=str(ds.store.values[i]),
    )
    assert tr.attrs["min_clearance"] == res["min_clearance"].values[i]


@numba.njit
def _init_into(entropy, spawn):
    pool = np.zeros(4, np.uint64)
    state = np.zeros(4, np.uint64)
    init_stream_into(entropy, spawn, pool, state)
    return state


@pytest.mark.parametrize("entropy", [0, 1, 2024, 2**32 + 17, 2**64 - 1, 2**127 + 3])
@pytest.mark.parametrize("spawn", [(), (0,), (7, 1), (1, 2, 3), (5, 0, 2**31, 11), (1, 2, 3, 4, 5)])
def test_init_stream_into_equals_init_stream(entropy, spawn):
    w = seed_words(entropy)
    s = np.array(spawn, dtype=np.uint32)
    np.testing.assert_array_equal(_init_into(w, s), init_stream(w, s))


@pytest.mark.parametrize("h", [0.05, 0.2])
def test_refinement_agrees_with_bisection(h):
    """The Newton root search finds the bisection's minimum (to its 2^-40 resolution)."""
    rng = np.random.default_rng(8)
    ax, az, bx, bz = -10.0, -0.85, -13.5, -0.85
    ex, ez = bx - ax, bz - az
    iee = 1.0 / (ex * ex + ez * ez)
    n_done = 0
    for _ in range(3000):
        p0 = np.array([rng.uniform(-14.5, -9.0), rng.uniform(-2.5, 0.8)])
        q0 = np.array([rng.uniform(-40.0, -5.0), rng.uniform(-15.0, 15.0)])
        q1 = q0 + rng.normal(0, 3.0, 2)
        p1 = p0 + h * 0.5 * (q0 + q1) + rng.normal(0, 0.01, 2)
        tail = (ax, az, ex, ez, iee)
        d0, n0x, n0z = kernel._seg_d2(p0[0], p0[1], tail)
        d1, n1x, n1z = kernel._seg_d2(p1[0], p1[1], tail)
        if not (n0x * q0[0] + n0z * q0[1] < 0.0 and n1x * q1[0] + n1z * q1[1] > 0.0):
            continue
        path = (h, p0[0], p0[1], q0[0], q0[1], p1[0], p1[1], q1[0], q1[1])
        d_nw, s_nw, *_ = kernel._refine(path, tail)
        d_bi, s_bi, *_ = kernel._refine_sequential(path, tail)
        assert np.sqrt(d_nw) == pytest.approx(np.sqrt(d_bi), abs=1e-10)
        assert d_nw <= min(d0, d1) + 1e-15
        if d_bi > 1e-12:  # a unique smooth minimum: same place
            assert s_nw == pytest.approx(s_bi, abs=1e-6)
        n_done += 1
    assert n_done > 100


def test_gust_plan_layout_and_points_hint():
    """The turbulent path's column layout, and _points_hint against a numerical solution.

    Rows with more estimated points first, cols and colof inverse permutations, rows without
    turbulence at _WIN points; and _points_hint, the drag-only estimate, against a numerical
    solution of the same drag-only drift.
    """
    from scipy.integrate import solve_ivp

    args = _arrays(("none", "strong"), "angle_of_attack", seed=41, n=200)
    P, ints, G, gust_table = args[0], args[1], args[2], args[6]
    lo, hi = 40, 40 + kernel.COLS
    cap = kernel._gust_cap(P, ints, gust_table, lo, hi, G[1], kernel._SLACK, False)
    kcol = np.zeros(kernel.COLS, np.int64)
    cols = np.zeros(kernel.COLS, np.int64)
    colof = np.zeros(kernel.COLS, np.int64)
    kernel._gust_plan(P, ints, gust_table, lo, hi, G[1], cap, kcol, cols, colof, False)
    assert np.all(np.diff(kcol) <= 0)
    assert sorted(cols) == list(range(lo, hi))
    np.testing.assert_array_equal(colof[cols - lo], np.arange(kernel.COLS))
    calm = ints[1, cols] < 0
    assert calm.any() and (~calm).any()
    assert np.all(kcol[calm] == kernel._WIN)
    assert np.all(kcol[~calm] > kernel._WIN)
    assert np.all(kcol <= cap - kernel._STEP_AHEAD - kernel._WIN - 1)
    for i in cols[~calm][:12]:
        b, V, d = P[1, i] * P[3, i], P[0, i], P[14, i] - P[13, i]
        dx = gust_table[ints[1, i], 0]

        def drift(_t, y, b=b, V=V, d=d):
            return V * _t - y[0] - d

        drift.terminal = True
        sol = solve_ivp(
            lambda _t, y, b=b: [y[1], -b * y[1] ** 2],
            (0.0, 60.0),
            [0.0, V],
            events=drift,
            rtol=1e-10,
            atol=1e-10,
        )
        x_end = sol.y_events[0][0][0]
        # (int truncation of x_end / dx + 2; the series inversion is good to ~0.1 cell)
        assert -0.15 <= x_end / dx + 2 - kernel._points_hint(P, i, dx, 60.0, -1e300) < 1.15


def test_the_calm_driver_equals_run_one_bit_for_bit():
    args = _arrays(("none",), "angle_of_attack", seed=11)
    assert kernel.calm_batch(args[1], args[2])
    n = args[0].shape[1]
    out = np.full((kernel.NOUT, n), np.nan)
    flags = np.full(n, -1, np.int64)
    kernel.run_batch_calm(*args, out, flags)
    _assert_bit_identical((out, flags), _reference(args))
    # the engine takes it only for calm, mode-0 batches with a step to take
    for levels, hold in ((("none", "weak"), "angle_of_attack"), (("none",), "pitch_attitude")):
        a = _arrays(levels, hold, n=50)
        assert not kernel.calm_batch(a[1], a[2])
    G = args[2].copy()
    G[1] = 0.0
    assert not kernel.calm_batch(args[1], G)
