"""Dryden gusts inside the engine: reproducible streams, the none level, physics checks."""

from __future__ import annotations

import numba
import numpy as np
import xarray as xr

import stochsep
from stochsep.core import kernel, layout
from stochsep.turbulence import frozen_gusts
from tests.conftest import random_paper_samples

OUT = ("impact", "min_clearance", "t_closest", "x_closest", "z_closest", "t_end")


def _samples(n=600, level="strong", seed=3):
    return random_paper_samples(n, seed, (level,))


def _same(a: xr.Dataset, b: xr.Dataset) -> None:
    for k in OUT:
        np.testing.assert_array_equal(a[k].values, b[k].values, err_msg=k)


def test_results_do_not_depend_on_split_order_or_threads():
    ds = _samples()
    whole = stochsep.evaluate(ds, threads=2)
    # in pieces
    parts = [
        stochsep.evaluate(ds.isel(sample=slice(lo, lo + 77)), threads=1) for lo in range(0, 600, 77)
    ]
    _same(
        whole,
        xr.concat(
            parts, dim="sample", data_vars="all", coords="different", compat="equals", join="outer"
        ),
    )
    # shuffled
    perm = np.random.default_rng(0).permutation(600)
    shuffled = stochsep.evaluate(ds.isel(sample=perm), threads=2).sortby("sample")
    _same(whole, shuffled)
    # one thread
    _same(whole, stochsep.evaluate(ds, threads=1))
    # and the gusts do matter: another seed changes some results
    other = stochsep.evaluate(ds, {"seed": 99})
    assert not np.array_equal(other["min_clearance"].values, whole["min_clearance"].values)


def test_level_none_is_bit_identical_to_no_turbulence():
    ds = _samples(level="none")
    plain = stochsep.evaluate(ds.drop_vars("turbulence"))
    _same(plain, stochsep.evaluate(ds))
    # a mixed batch: the none rows are unaffected by their turbulent neighbours
    mixed = ds.copy()
    mixed["turbulence"] = ("sample", np.where(np.arange(600) % 2 == 0, "none", "strong"))
    m = stochsep.evaluate(mixed)
    for k in OUT:
        np.testing.assert_array_equal(m[k].values[::2], plain[k].values[::2])


def test_stream_is_keyed_by_seed_study_store_level_and_index():
    ds = _samples(n=50)
    base = stochsep.evaluate(ds)["min_clearance"].values
    renumbered = stochsep.evaluate(ds.assign_coords(sample=ds["sample"].values + 1000))[
        "min_clearance"
    ].values
    other_study = stochsep.evaluate(ds, {"study": "other"})["min_clearance"].values
    assert not np.array_equal(base, renumbered)
    assert not np.array_equal(base, other_study)


def test_engine_gusts_are_the_streams_frozen_field():
    """The gust a trajectory records at earth x is its stream's frozen field, interpolated."""
    from stochsep.core.gusts import gust_next_uw, gust_start_uw
    from stochsep.core.rng import init_stream, seed_words
    from stochsep.engine import stream_key
    from stochsep.turbulence import gust_parameters

    cfg = stochsep.load_config({"study": "s", "turbulence": {"altitude": 150.0, "spacing": 2.0}})
    tr = stochsep.trajectory(
        cfg,
        mass=41.5,
        length=1.17,
        diameter=0.3,
        airspeed=70.0,
        alpha=55.0,
        turbulence="strong",
        seed=5,
        sample=3,
        store="II",
    )
    xe = tr["x"].values + 70.0 * tr["time"].values  # earth-frame x of the store (m)
    gp = gust_parameters(150.0, "strong", 2.0)
    rng = init_stream(seed_words(5), np.array(stream_key("s", "II", "strong", 3), dtype=np.uint32))
    state = np.zeros(8)
    n = int(xe.max() / 2.0) + 3
    grid = np.empty((n, 2))
    grid[0] = gust_start_uw(gp, rng, state)
    for k in range(1, n):
        grid[k] = gust_next_uw(gp, rng, state)
    x = 2.0 * np.arange(n)
    np.testing.assert_allclose(tr["u_g"].values, np.interp(xe, x, grid[:, 0]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(tr["w_g"].values, np.interp(xe, x, grid[:, 1]), rtol=0, atol=1e-12)
    assert np.std(tr["w_g"].values) > 0.05


def _constant_gust_params(sigma_u: float, sigma_w: float) -> np.ndarray:
    """A gust model whose field is one random constant (infinite correlation, no innovation).

    Starting from the stationary draw u = sigma_u z, w = C Ls z, every grid step keeps the
    state: phi_u = 1, b_u = 0, Phi_w = I, Lq_w = 0. The constant is read off the record.
    """
    from stochsep.core.gusts import (
        B_C,
        B_LQ,
        B_LS,
        B_PHI,
        P_BU,
        P_PHI_U,
        P_SIGMA_U,
        P_SPACING,
        P_W,
        P_ZERO,
    )

    gp = np.zeros(33)
    gp[P_SPACING] = 2.0
    gp[P_PHI_U], gp[P_SIGMA_U], gp[P_BU] = 1.0, sigma_u, 0.0
    gp[P_W + B_PHI : P_W + B_PHI + 4] = [1.0, 0.0, 0.0, 1.0]
    gp[P_W + B_LQ : P_W + B_LQ + 4] = 0.0
    gp[P_W + B_LS : P_W + B_LS + 4] = [sigma_w, 0.0, 0.0, 0.0]
    gp[P_W + B_C : P_W + B_C + 2] = [1.0, 0.0]
    gp[P_ZERO] = 0.0
    return gp


def _kernel_run(V, gust=None, *, cl=0.4, cd=0.8, kk=0.005, dt=0.02, t_max=2.0, seed=11):
    p = np.zeros(kernel.NP)
    p[0], p[1], p[2], p[3] = V, kk, cl, cd
    p[5] = p[6] = 0.5
    p[7:9], p[9:11] = (-10.0, -0.85), (-13.5, -0.85)
    p[11], p[12], p[13] = 1.0, 0.0, -1e9
    p[16] = V
    ip = np.zeros(kernel.NI, dtype=np.int64)
    ip[1] = -1 if gust is None else 0
    ip[2:6] = [1, 2, 3, 4]
    table = np.zeros((1, 33)) if gust is None else gust[None, :]
    n = int(t_max / dt) + 2
    rec = np.full((n, 8), np.nan)
    out = np.zeros(kernel.NOUT)
    G = np.zeros(layout.NG)
    G[:5] = dt, t_max, 9.80665, 1.1, 0.26
    kernel.run_one(
        p,
        ip,
        G,
        np.zeros(2),
        np.zeros((4, 1)),
        np.zeros((4, 1)),
        table,
        np.array([seed], np.uint32),
        out,
        rec,
        kernel.workspace(),
    )
    return rec[: int(out[5]) + 1]


def test_constant_gust_equals_no_gust_run_in_the_wind_frame():
    # A constant horizontal gust U: in the frame moving with the air the aircraft flies at
    # V - U and the store starts at V - U; the door-relative motion must be the same.
    V = 65.0
    gust = _kernel_run(V, _constant_gust_params(20.0, 0.0))
    U = gust[0, 5]
    assert abs(U) > 0.1 and np.all(gust[:, 5] == U) and np.all(gust[:, 6] == 0.0)
    calm = _kernel_run(V - U)
    np.testing.assert_allclose(gust[:, 1:3], calm[:, 1:3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(gust[:, 3] - U, calm[:, 3], rtol=0, atol=1e-9)


def test_constant_vertical_gust_matches_an_independent_integration():
    from scipy.integrate import solve_ivp

    V, cl, cd, kk = 65.0, 0.4, 0.8, 0.005
    rec = _kernel_run(V, _constant_gust_params(0.0, 20.0), cl=cl, cd=cd, kk=kk)
    W = rec[0, 6]
    assert abs(W) > 0.1 and np.all(rec[:, 6] == W) and np.all(rec[:, 5] == 0.0)

    def rhs(_t, y):
        wx, wz = y[2], y[3] - W
        wn = np.hypot(wx, wz)
        return [
            y[2] - V,
            y[3],
            kk * wn * (-cd * wx - cl * wz),
            kk * wn * (-cd * wz + cl * wx) - 9.80665,
        ]

    sol = solve_ivp(
        rhs,
        (0, rec[-1, 0]),
        [0, 0, V, 0],
        method="DOP853",
        rtol=1e-11,
        atol=1e-11,
        t_eval=rec[:, 0],
    )
    np.testing.assert_allclose(rec[:, 1], sol.y[0], atol=1e-6)
    np.testing.assert_allclose(rec[:, 2], sol.y[1], atol=1e-6)


def test_frozen_gusts_smoke():
    g = frozen_gusts(150.0, "strong", length=200.0, spacing=2.0, realizations=3, seed=1)
    assert g["w_g"].dims == ("realization", "x") and g.sizes["x"] == 101
    assert numba.get_num_threads() >= 1
