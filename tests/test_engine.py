"""The trajectory engine against closed forms, a second method and its error contract."""

from __future__ import annotations

import math

import numpy as np
import pytest

import stochsep
from stochsep.aero import hoerner_coefficients
from stochsep.core import kernel, layout
from stochsep.engine import aircraft_pitch
from stochsep.reference import reference_trajectory
from tests.conftest import PAPER_STORES, envelope_grid, make_samples

G = 9.80665


def run_kernel(
    *,
    V=0.0,
    kk=0.01,
    cl=0.0,
    cd=1.0,
    v0=(0.0, 0.0),
    p0=(0.0, 0.0),
    g=G,
    dt=0.01,
    t_max=3.0,
    le=(-1000.0, -1000.0),
    te=(-1001.0, -1000.0),
    reach=0.5,
    x_lim=-1e9,
):
    """One kernel trajectory with hand-made parameters; returns (outputs, record, flags)."""
    p = np.zeros(kernel.NP)
    p[0], p[1], p[2], p[3] = V, kk, cl, cd
    p[5], p[6] = reach, reach
    p[7:9], p[9:11] = le, te
    p[11], p[12], p[13] = 1.0, 0.0, x_lim
    p[14:16], p[16:18] = p0, v0
    ip = np.zeros(kernel.NI, dtype=np.int64)
    ip[1] = -1
    Gv = np.zeros(layout.NG)
    Gv[:5] = dt, t_max, g, 1.1, 0.26
    n = math.ceil(t_max / dt) + 2
    rec = np.full((n, 8), np.nan)
    out = np.zeros(kernel.NOUT)
    flags = kernel.run_one(
        p,
        ip,
        Gv,
        np.zeros(2),
        np.zeros((4, 1)),
        np.zeros((4, 1)),
        np.zeros((1, 33)),
        np.zeros(1, np.uint32),
        out,
        rec,
        kernel.workspace(),
    )
    m = int(out[5]) + 1
    return out, rec[:m], flags


# ---------------------------------------------------------------- closed forms
def test_vertical_drop_from_rest_matches_tanh_law():
    kk, cd = 0.004, 1.2
    vt = math.sqrt(G / (kk * cd))  # terminal speed of  z'' = -g + kk cd z'^2
    _, rec, _ = run_kernel(kk=kk, cd=cd, dt=0.01, t_max=4.0)
    t = rec[:, 0]
    v_exact = -vt * np.tanh(G * t / vt)
    z_exact = -(vt**2 / G) * np.log(np.cosh(G * t / vt))
    np.testing.assert_allclose(rec[:, 4], v_exact, rtol=0, atol=1e-9)
    np.testing.assert_allclose(rec[:, 2], z_exact, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(rec[:, 1], 0.0)  # no lift, no sideways drift


def test_terminal_velocity_reached():
    kk, cd = 0.01, 1.36
    vt = math.sqrt(G / (kk * cd))
    _, rec, _ = run_kernel(kk=kk, cd=cd, dt=0.02, t_max=40.0)  # tanh(14.6) = 1 - 4e-13
    assert rec[-1, 4] == pytest.approx(-vt, rel=1e-10)


def test_horizontal_deceleration_without_gravity():
    kk, cd, u0 = 0.005, 0.9, 70.0
    k = kk * cd
    _, rec, _ = run_kernel(kk=kk, cd=cd, v0=(u0, 0.0), g=0.0, dt=0.01, t_max=3.0)
    t = rec[:, 0]
    np.testing.assert_allclose(rec[:, 3], u0 / (1 + k * u0 * t), rtol=1e-10)
    np.testing.assert_allclose(rec[:, 1], np.log1p(k * u0 * t) / k, rtol=1e-10)
    np.testing.assert_array_equal(rec[:, 2], 0.0)


def test_alpha_zero_gives_no_lift():
    cl, cd = hoerner_coefficients(0.0)
    assert cl == 0.0
    # Without gravity a store at alpha = 0 keeps z = 0 exactly (no lift to move it).
    kk = 1.189 * 0.27 / (2 * 33.0)
    _, rec, _ = run_kernel(V=60.0, kk=kk, cl=cl, cd=cd, v0=(60.0, 0.0), g=0.0, t_max=2.0)
    np.testing.assert_array_equal(rec[:, 2], 0.0)
    # With gravity, it never rises above the release height, unlike at alpha = 55 degree.
    tr0 = stochsep.trajectory(mass=33, length=0.9, diameter=0.3, airspeed=80, alpha=0.0)
    tr55 = stochsep.trajectory(mass=33, length=0.9, diameter=0.3, airspeed=80, alpha=55.0)
    assert float(tr0.z.max()) == 0.0 and float(tr0.vz.max()) <= 0.0
    assert float(tr55.z.max()) > 0.1


def test_rk4_is_fourth_order():
    kk, cd = 0.004, 1.2
    vt = math.sqrt(G / (kk * cd))
    errs = []
    for dt in (0.2, 0.1, 0.05):
        _, rec, _ = run_kernel(kk=kk, cd=cd, dt=dt, t_max=4.0)
        assert rec[-1, 0] == pytest.approx(4.0)
        errs.append(abs(rec[-1, 2] + (vt**2 / G) * math.log(math.cosh(G * 4.0 / vt))))
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    assert all(12.0 < r < 20.0 for r in ratios), ratios


# ---------------------------------------------------------------- continuous clearance
def test_store_crossing_the_tail_between_two_steps_is_caught():
    # Force-free straight line relative to the door: p(t) = (-100 t, -7.5 t); it crosses the
    # chord z = -0.85 at t = 0.11333 s, x = -11.333 m, inside a single 0.2 s step.
    le, te = (-10.0, -0.85), (-13.5, -0.85)
    out, rec, flags = run_kernel(
        V=100.0, kk=0.0, v0=(0.0, -7.5), g=0.0, dt=0.2, t_max=0.4, le=le, te=te, reach=0.05
    )
    assert np.all(rec[:, 7] > 0.5)  # every step end is well clear: an end-point check misses it
    assert flags & kernel.FLAG_IMPACT
    assert out[0] == pytest.approx(-0.05, abs=1e-9)  # distance 0 minus reach
    assert out[1] == pytest.approx(0.85 / 7.5, abs=1e-9)
    assert out[2] == pytest.approx(-100 * 0.85 / 7.5, abs=1e-6)


def test_closest_approach_inside_a_step_matches_geometry():
    # Straight line passing below the trailing edge corner: p(t) = (-100 t, -1.5 + 0 t);
    # closest distance to the chord is 0.65 m (vertical, under the chord) - a plateau; use a
    # slanted path instead: p(t) = (-100 t, -1.0 - 5 t) passes the trailing edge at distance
    # |(n . (TE - p0))| with n normal to the path direction.
    le, te = (-10.0, -0.85), (-13.5, -0.85)
    out, _, flags = run_kernel(
        V=100.0,
        kk=0.0,
        v0=(0.0, 5.0),
        p0=(0.0, -2.0),
        g=0.0,
        dt=0.2,
        t_max=0.4,
        le=le,
        te=te,
        reach=0.0,
    )
    d = np.array([-100.0, 5.0]) / math.hypot(100.0, 5.0)
    n = np.array([-d[1], d[0]])
    # distance from each chord end to the line; the segment's minimum is at one end or zero
    dists = [abs(n @ (np.array(e) - np.array([0.0, -2.0]))) for e in (le, te)]
    cross = (n @ (np.array(le) - [0, -2.0])) * (n @ (np.array(te) - [0, -2.0])) < 0
    expected = 0.0 if cross else min(dists)
    assert out[0] == pytest.approx(expected, abs=1e-9)
    assert bool(flags & kernel.FLAG_IMPACT) == (expected <= 0.0)


# ---------------------------------------------------------------- second method
def _reference_cases(n, seed=7):
    rng = np.random.default_rng(seed)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    V = rng.uniform(50, 80, n)
    A = rng.uniform(0, 90, n)
    return mld, V, A


def test_engine_agrees_with_solve_ivp_dop853():
    n = 500
    mld, V, A = _reference_cases(n)
    cfg = stochsep.load_config()
    ours = stochsep.evaluate(make_samples(mld[:, 0], mld[:, 1], mld[:, 2], V, A), cfg)
    pitch = aircraft_pitch(V, cfg, 1.189)
    ref_c = np.empty(n)
    for i in range(n):
        cl, cd = hoerner_coefficients(math.radians(A[i]))
        r = reference_trajectory(
            mass=mld[i, 0],
            length=mld[i, 1],
            diameter=mld[i, 2],
            airspeed=V[i],
            alpha_deg=A[i],
            cl=cl,
            cd=cd,
            rho=1.189,
            pitch=pitch[i],
            leading_edge=(-10.0, -0.85),
            trailing_edge=(-13.5, -0.85),
            thickness=0.4,
        )
        ref_c[i] = r.min_clearance
    diff = np.abs(ours["min_clearance"].values - ref_c)
    assert diff.max() <= 2e-3, diff.max()
    decided = np.abs(ref_c) > 1e-3
    np.testing.assert_array_equal(ours["impact"].values[decided], (ref_c <= 0)[decided])
    assert 0.05 < (ref_c <= 0).mean() < 0.5  # the sample does exercise both outcomes


# ---------------------------------------------------------------- first result
def test_paper_stores_without_turbulence_match_model_scan():
    # theory §6.3: a 31 x 91 scan of this model gave about I 19.5 %, II 24.2 %, III 11.0 %.
    got = {
        s: 100 * float(stochsep.evaluate(envelope_grid(s))["impact"].mean()) for s in PAPER_STORES
    }
    assert got["I"] == pytest.approx(19.5, abs=0.5)
    assert got["II"] == pytest.approx(24.2, abs=0.5)
    assert got["III"] == pytest.approx(11.0, abs=0.5)


def test_outputs_keep_sample_order_and_units():
    ds = envelope_grid("II", 5, 7)
    ds = ds.assign_coords(sample=np.arange(ds.sizes["sample"])[::-1] + 100)
    out = stochsep.evaluate(ds)
    np.testing.assert_array_equal(out["sample"].values, ds["sample"].values)
    for name, units in {
        "min_clearance": "m",
        "t_closest": "s",
        "x_closest": "m",
        "z_closest": "m",
        "t_end": "s",
    }.items():
        assert out[name].attrs["units"] == units and out[name].attrs["long_name"]
    assert out["impact"].dtype == bool
    # reversing the rows reverses the outputs and nothing else
    back = stochsep.evaluate(ds.isel(sample=slice(None, None, -1)))
    np.testing.assert_array_equal(back["min_clearance"].values[::-1], out["min_clearance"].values)


def test_trajectory_matches_evaluate():
    tr = stochsep.trajectory(mass=41.5, length=1.17, diameter=0.3, airspeed=72.0, alpha=50.0)
    ev = stochsep.evaluate(make_samples(41.5, 1.17, 0.3, [72.0], [50.0]))
    assert tr.attrs["min_clearance"] == ev["min_clearance"].item()
    assert bool(tr.attrs["impact"]) == bool(ev["impact"].item())
    assert tr["clearance"].min() >= ev["min_clearance"].item()  # step ends never below the min
    assert tr["time"].attrs["units"] == "s"
