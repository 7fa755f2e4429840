"""Pitching dynamics (``aero.hold: free``, theory §4.2) against closed forms and a second method."""

from __future__ import annotations

import math

import numpy as np
import pytest

import stochsep
from stochsep.core import kernel, layout
from stochsep.engine import spheroid_added_mass
from stochsep.errors import ConfigError, InputError
from stochsep.free_pitch import free_pitch_study, release_limit_from_curve
from stochsep.reference import reference_free_clearances
from tests.conftest import PAPER_STORES, make_samples, random_paper_samples


def _free_config(**moment):
    base = stochsep.load_config()
    aero = {**base["aero"], "hold": "free", "moment": {**base["aero"]["moment"], **moment}}
    return stochsep.load_config({**base, "aero": aero})


# ---------------------------------------------------------------- added masses
def _lamb_by_quadrature(fineness):
    """k1, k2 from Lamb's integrals (Hydrodynamics, §114), by scipy quadrature.

    For the spheroid of semi-axes a (the axis of symmetry) and b = c: ``alpha0 = a b^2 int_0^inf
    dl / ((a^2 + l)^(3/2) (b^2 + l))``, ``beta0 = a b^2 int_0^inf dl / ((a^2 + l)^(1/2) (b^2 +
    l)^2)``, and k = c0 / (2 - c0) for each.
    """
    from scipy.integrate import quad

    a, b = fineness, 1.0
    a0 = a * b * b * quad(lambda x: 1 / ((a * a + x) ** 1.5 * (b * b + x)), 0, np.inf)[0]
    b0 = a * b * b * quad(lambda x: 1 / ((a * a + x) ** 0.5 * (b * b + x) ** 2), 0, np.inf)[0]
    return a0 / (2 - a0), b0 / (2 - b0)


@pytest.mark.parametrize("fineness", [0.05, 0.3, 0.7, 0.999, 1.001, 1.5, 2.25, 3.9, 10.0])
def test_spheroid_added_masses_are_lambs_integrals(fineness):
    k1, k2 = spheroid_added_mass(fineness)
    q1, q2 = _lamb_by_quadrature(fineness)
    assert float(k1) == pytest.approx(q1, rel=1e-7)
    assert float(k2) == pytest.approx(q2, rel=1e-7)


def test_spheroid_added_masses_match_the_tabulated_values():
    # the sphere, and the 3:1 prolate spheroid of the usual three-digit tables (Lamb §373):
    # k1 = 0.122, k2 = 0.803
    k1, k2 = spheroid_added_mass(np.array([1.0, 3.0]))
    np.testing.assert_allclose(k1, [0.5, 0.122], atol=1e-3)
    np.testing.assert_allclose(k2, [0.5, 0.803], atol=1e-3)


def test_oblate_spheroid_tends_to_the_sphere_and_the_disk():
    k1, k2 = spheroid_added_mass(np.array([0.999, 1.001, 1e-4]))
    np.testing.assert_allclose(k1[:2], 0.5, atol=1e-3)
    np.testing.assert_allclose(k2[:2], 0.5, atol=1e-3)
    # a thin disk moving edgewise carries no added mass; broadside, k1 Vol -> 8 a^3 / 3 of a
    # disk of radius a, with Vol = 4/3 pi a^2 (a r): k1 -> 2 / (pi r)
    assert k2[2] < 1e-3
    assert k1[2] * math.pi * 1e-4 / 2.0 == pytest.approx(1.0, rel=1e-3)


# ---------------------------------------------------------------- kernel-level closed forms
def _uncoupled(theta0, q0, *, km, dl, munk, cmq, hcd0, V=70.0, L=0.9, dt=0.01, t_max=3.0, tol=0.0):
    """One free-attitude trajectory with the translation switched off (no drag, lift, gravity).

    The store then moves with the air at (V, 0) and alpha = theta, so the attitude obeys
    theta'' = km V^2 (-hcd0 dl sin theta + munk sin 2 theta + cmq theta' L / (2 V)).
    ``tol`` > 0: the adaptive Dormand-Prince step at that tolerance (dt its first step), else
    RK4 at the fixed step dt. Returns the record (t, ..., theta, q).
    """
    p = np.zeros(layout.NP_FREE)
    p[layout.P_V] = V
    p[layout.P_KK] = 0.0
    p[layout.P_THETA] = theta0
    p[layout.P_REACH] = p[layout.P_R] = 0.5
    p[layout.P_AX : layout.P_AZ + 1] = (-1000.0, -1000.0)
    p[layout.P_BX : layout.P_BZ + 1] = (-1001.0, -1000.0)
    p[layout.P_COS_A] = 1.0
    p[layout.P_XLIM] = -1e9
    p[layout.P_VX0] = V
    p[layout.P_KM], p[layout.P_DL], p[layout.P_MUNK] = km, dl, munk
    p[layout.P_CMQ], p[layout.P_CS], p[layout.P_LH], p[layout.P_Q0] = cmq, 0.0, L / 2, q0
    ip = np.zeros(layout.NI, np.int64)
    ip[layout.I_MODE] = layout.MODE_FREE_HOERNER
    ip[layout.I_LEVEL] = -1
    G = np.zeros(layout.NG)
    G[layout.G_DT], G[layout.G_TMAX], G[layout.G_PITCH_DT] = 0.2, t_max, dt
    G[layout.G_HK], G[layout.G_HCD0] = 0.0, hcd0  # no crossflow: C_N = hcd0 sin alpha
    G[layout.G_PITCH_TOL] = tol
    rec = np.full((round(t_max / dt) + 2, layout.NREC), np.nan)
    out = np.zeros(layout.NOUT)
    tb, tcl, tcd = np.zeros(2), np.zeros((4, 1)), np.zeros((4, 1))
    gust = np.zeros((1, 33))
    kernel.run_one(
        p, ip, G, tb, tcl, tcd, gust, np.zeros(1, np.uint32), out, rec, kernel.workspace()
    )
    return rec[: int(out[layout.O_STEPS]) + 1]


def test_small_oscillation_has_the_analytic_frequency_and_damping():
    km, dl, hcd0, cmq, V, L = 0.06, 0.2, 0.26, -0.2, 70.0, 0.9
    theta0 = 1e-3
    rec = _uncoupled(theta0, 0.0, km=km, dl=dl, munk=0.0, cmq=cmq, hcd0=hcd0, V=V, L=L, t_max=4.0)
    w0 = math.sqrt(km * V * V * hcd0 * dl)
    zeta = -km * V * cmq * (L / 2) / (2.0 * w0)
    wd = w0 * math.sqrt(1.0 - zeta * zeta)
    t = rec[:, layout.R_T]
    exact = theta0 * np.exp(-zeta * w0 * t) * (np.cos(wd * t) + zeta * w0 / wd * np.sin(wd * t))
    assert 0.03 < zeta < 0.1 and t[-1] > 2.0 * (2 * math.pi / wd)  # lightly damped, 2+ periods
    # (the sine's curvature at 1e-3 rad is 2e-7 relative; RK4 at w0 h = 0.04 far below)
    np.testing.assert_allclose(rec[:, layout.R_THETA], exact, rtol=0, atol=2e-6 * theta0)
    # the frequency and damping ratio read back from the record's upward zero crossings
    th = rec[:, layout.R_THETA]
    j = np.flatnonzero((th[:-1] < 0) & (th[1:] >= 0))
    tc = t[j] - th[j] * (t[j + 1] - t[j]) / (th[j + 1] - th[j])
    assert (2 * math.pi / np.diff(tc)).mean() == pytest.approx(wd, rel=1e-4)


def test_zero_damping_conserves_the_pitch_energy():
    km, munk, V = 0.06, 0.3, 70.0
    swing = km * V * V * munk  # the range of the potential term below
    drift = {}
    for dt in (0.01, 0.005):
        rec = _uncoupled(
            math.radians(60.0), 0.0, km=km, dl=0.0, munk=munk, cmq=0.0, hcd0=0.26, V=V, dt=dt
        )
        th, q = rec[:, layout.R_THETA], rec[:, layout.R_Q]
        # theta'' = km V^2 munk sin 2 theta:  E = q^2 / 2 + km V^2 munk cos(2 theta) / 2
        energy = 0.5 * q * q + 0.5 * km * V * V * munk * np.cos(2.0 * th)
        assert th.max() > math.radians(115.0)  # it swings through broadside (90 degree) and back
        drift[dt] = np.abs(energy - energy[0]).max() / swing
    # RK4 is not symplectic: the energy drifts at its truncation order, and no faster
    assert drift[0.01] < 1e-5
    assert drift[0.01] / drift[0.005] > 16.0


def test_the_adaptive_step_follows_the_analytic_oscillation_to_its_tolerance():
    # the small oscillation above on rk45's Dormand-Prince steps: at tolerance 1e-9 (1e-6 of
    # theta0) it stays within 3e-6 theta0 of the analytic solution at every step, in fewer
    # steps than RK4 takes at 0.01 s; ten times the tolerance, ten times the step count's
    # error at most and fewer steps
    km, dl, hcd0, cmq, V, L = 0.06, 0.2, 0.26, -0.2, 70.0, 0.9
    theta0 = 1e-3
    w0 = math.sqrt(km * V * V * hcd0 * dl)
    zeta = -km * V * cmq * (L / 2) / (2.0 * w0)
    wd = w0 * math.sqrt(1.0 - zeta * zeta)
    err, steps = {}, {}
    for tol in (1e-9, 1e-8):
        rec = _uncoupled(
            theta0, 0.0, km=km, dl=dl, munk=0.0, cmq=cmq, hcd0=hcd0, V=V, L=L, t_max=4.0, tol=tol
        )
        t = rec[:, layout.R_T]
        exact = theta0 * np.exp(-zeta * w0 * t) * (np.cos(wd * t) + zeta * w0 / wd * np.sin(wd * t))
        assert t[-1] == pytest.approx(4.0, abs=1e-12)
        err[tol] = np.abs(rec[:, layout.R_THETA] - exact).max()
        steps[tol] = t.size - 1
    assert err[1e-9] < 3e-6 * theta0
    assert err[1e-9] < err[1e-8] < 30.0 * err[1e-9]
    assert steps[1e-8] < steps[1e-9] < 400  # (RK4 at 0.01 s: 400 steps)
    assert np.all(np.diff(t) <= 0.2 + 1e-12)  # (no step longer than integration.dt)


def test_the_adaptive_step_conserves_the_pitch_energy_to_its_tolerance():
    km, munk, V = 0.06, 0.3, 70.0
    swing = km * V * V * munk
    drift = {}
    for tol in (1e-7, 1e-9):
        rec = _uncoupled(
            math.radians(60.0), 0.0, km=km, dl=0.0, munk=munk, cmq=0.0, hcd0=0.26, V=V, tol=tol
        )
        th, q = rec[:, layout.R_THETA], rec[:, layout.R_Q]
        energy = 0.5 * q * q + 0.5 * km * V * V * munk * np.cos(2.0 * th)
        assert th.max() > math.radians(115.0)
        drift[tol] = np.abs(energy - energy[0]).max() / swing
    assert drift[1e-9] < 1e-7
    assert drift[1e-7] / drift[1e-9] > 10.0  # (tolerance 100 times: fifth order, about 40)


# ---------------------------------------------------------------- reduction and second method
def test_free_without_moment_is_pitch_attitude_bit_for_bit():
    # on RK4's fixed steps (pitch_method rk4), at the held attitude's step: the same steps
    ds = random_paper_samples(300, 5, levels=("none", "strong"))
    free = _free_config(munk_factor=0.0, cg_offset=0.0, pitch_damping=0.0)
    free = stochsep.load_config(
        {**free, "integration": {**free["integration"], "pitch_method": "rk4"}}
    )
    base = stochsep.load_config()
    held = stochsep.load_config(
        {
            **base,
            "aero": {**base["aero"], "hold": "pitch_attitude"},
            "integration": {**base["integration"], "dt": free["integration"]["pitch_dt"]},
        }
    )
    a = stochsep.evaluate(ds, free)
    b = stochsep.evaluate(ds, held)
    for name in ("min_clearance", "t_closest", "x_closest", "z_closest", "t_end"):
        np.testing.assert_array_equal(
            a[name].values.view(np.uint64), b[name].values.view(np.uint64)
        )
    np.testing.assert_array_equal(a["impact"].values, b["impact"].values)
    np.testing.assert_allclose(a["theta_closest"].values, ds["alpha"].values, rtol=0, atol=1e-12)
    assert "theta_closest" not in b


def test_free_pitch_agrees_with_solve_ivp_dop853():
    n = 120
    rng = np.random.default_rng(17)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    V = rng.uniform(50, 80, n)
    A = rng.uniform(0, 90, n)
    f_m = rng.uniform(0, 1, n)
    cg = rng.uniform(-0.1, 0.1, n)
    rate = rng.uniform(-60, 60, n)
    cfg = _free_config()
    ds = make_samples(
        mld[:, 0],
        mld[:, 1],
        mld[:, 2],
        V,
        A,
        **{"aero.moment.munk_factor": f_m, "aero.moment.cg_offset": cg, "release.pitch_rate": rate},
    )
    ours = stochsep.evaluate(ds, cfg)
    ref = reference_free_clearances(cfg, ds)
    diff = np.abs(ours["min_clearance"].values - ref)
    assert diff.max() <= 2e-3, diff.max()
    decided = np.abs(ref) > 2e-3
    np.testing.assert_array_equal(ours["impact"].values[decided], (ref <= 0)[decided])
    assert 0.02 < (ref <= 0).mean() < 0.6  # both outcomes exercised


def test_trajectory_records_the_attitude():
    cfg = _free_config(munk_factor=1.0)
    tr = stochsep.trajectory(cfg, mass=33.0, length=0.9, diameter=0.3, airspeed=70.0, alpha=10.0)
    assert tr["theta"].attrs["units"] == "degree" and tr["q"].attrs["units"] == "degree s-1"
    assert tr["theta"].values[0] == pytest.approx(10.0)
    # the Munk couple turns the bag broadside: it passes 45 degree within half a second
    assert tr["theta"].values[tr["time"].values <= 0.5].max() > 45.0
    held = stochsep.trajectory(mass=33.0, length=0.9, diameter=0.3, airspeed=70.0, alpha=10.0)
    assert "theta" not in held


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("moment", "key"),
    [
        ({"munk_factor": 1.5}, "aero.moment.munk_factor"),
        ({"munk_factor": -0.1}, "aero.moment.munk_factor"),
        ({"inertia": -1.0}, "aero.moment.inertia"),
        ({"pitch_damping": 0.5}, "aero.moment.pitch_damping"),
    ],
)
def test_bad_moment_keys_name_the_key(moment, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        _free_config(**moment)


def test_free_pitch_refuses_the_cfd_paper_model_and_a_cg_outside_the_store():
    base = stochsep.load_config()
    with pytest.raises(ConfigError, match=r"aero\.hold"):
        stochsep.load_config(
            {**base, "aero": {**base["aero"], "hold": "free", "model": "cfd-paper"}}
        )
    ds = make_samples(33.0, 0.9, 0.3, 60.0, 30.0)
    with pytest.raises(InputError, match=r"aero\.moment\.cg_offset"):
        stochsep.evaluate(ds, _free_config(cg_offset=0.45))
    ds["aero.moment.munk_factor"] = ("sample", np.array([0.5]))
    with pytest.raises(InputError, match=r"aero\.moment\.munk_factor.*free"):
        stochsep.evaluate(ds)


# ---------------------------------------------------------------- the free_pitch stage
def test_release_limit_from_a_curve():
    V = np.array([50.0, 55.0, 60.0, 65.0])
    assert release_limit_from_curve(V, np.array([0.0, 0.005, 0.02, 0.0]), 0.01) == 55.0
    assert release_limit_from_curve(V, np.zeros(4), 0.01) == 65.0
    assert math.isnan(release_limit_from_curve(V, np.array([0.5, 0.0, 0.0, 0.0]), 0.01))


def _tiny_stage(**section):
    base = stochsep.load_config()
    sec = {
        "stores": ["II"],
        "munk_factor": [0.0, 1.0],
        "pitch_rate": [0.0],
        "grid": {"airspeed": 7, "alpha": 10},
        "targets": [0.01, 0.2],
        **section,
    }
    return stochsep.load_config({**base, "free_pitch": sec})


def test_free_pitch_stage_equals_direct_evaluations():
    from stochsep.calibration import envelope_grid_samples
    from stochsep.quadrature import trapezoid_weights

    cfg = _tiny_stage()
    ds = free_pitch_study(cfg)
    grid = envelope_grid_samples(cfg, "II", "none", 7, 10)
    w = trapezoid_weights(7, 10)
    held = stochsep.evaluate(grid, cfg)["impact"].values.reshape(7, 10)
    assert float(ds["impact_probability_held"].sel(store="II")) == pytest.approx((w * held).sum())
    for f in (0.0, 1.0):
        one = grid.assign({"aero.moment.munk_factor": ("sample", np.full(70, f))})
        hit = stochsep.evaluate(one, _free_config()).impact.values.reshape(7, 10)
        p_v = (w * hit).sum(axis=1) / w.sum(axis=1)
        c = ds.sel(store="II", munk_factor=f, pitch_rate=0.0)
        assert float(c["impact_probability"]) == pytest.approx((w * hit).sum())
        np.testing.assert_allclose(c["p_airspeed"].values, p_v)
        for t in (0.01, 0.2):
            expect = release_limit_from_curve(ds["airspeed"].values, p_v, t)
            got = float(c["release_limit"].sel(target=t))
            assert got == expect or (math.isnan(got) and math.isnan(expect))
    # conservative: the held probability is at least the free one, and its limits no later
    c = ds.sel(store="II")
    lim_ok = (
        np.nan_to_num(c["release_limit"].values, nan=0)
        >= np.nan_to_num(c["release_limit_held"].values, nan=0)[None, None, :]
    ).all(-1)
    ok = (c["impact_probability"].values <= float(c["impact_probability_held"]) + 1e-12) & lim_ok
    np.testing.assert_array_equal(c["conservative"].values, ok.astype(np.int8))
    assert ds["p_airspeed"].attrs["units"] == "1" and ds["release_limit"].attrs["units"] == "m s-1"


def test_free_pitch_summary_is_computed_from_the_numbers():
    from stochsep.reports import free_pitch_section

    ds = free_pitch_study(_tiny_stage())
    text = "\n".join(free_pitch_section(ds))
    held = 100.0 * float(ds["impact_probability_held"].sel(store="II"))
    assert f"| II | {held:.2f} |" in text
    verdict = "is conservative" if int(ds["conservative"].min()) == 1 else "not conservative"
    assert f"holding α_B **{verdict}" in text or f"holding α_B is **{verdict}" in text
    # a forged dataset where the free attitude is worse flips the verdict and names the case
    forged = ds.copy(deep=True)
    forged["impact_probability"][:] = float(ds["impact_probability_held"].max()) + 0.1
    forged["conservative"][:] = 0
    text = "\n".join(free_pitch_section(forged))
    assert "**not conservative** in 2 of 2 cases" in text
    assert f"{100.0 * float(forged['impact_probability'].max()):.2f} %" in text


def test_free_pitch_stage_refuses_an_unknown_store():
    with pytest.raises(ConfigError, match=r"free_pitch\.stores"):
        free_pitch_study(_tiny_stage(stores=["IV"]))


def test_a_free_table_must_span_the_release_angles_and_flight_may_not_leave_it(tmp_path):
    table = tmp_path / "t.csv"
    a = np.arange(0.0, 91.0, 5.0)
    cn = 1.1 * np.sin(np.radians(a)) ** 2
    cl, cd = cn * np.cos(np.radians(a)), cn * np.sin(np.radians(a)) + 0.26
    table.write_text(
        "alpha_deg,cl,cd\n" + "".join(f"{x},{y},{z}\n" for x, y, z in zip(a, cl, cd, strict=True))
    )
    base = stochsep.load_config()
    aero = {**base["aero"], "model": "tabulated", "table": str(table), "hold": "free"}
    cfg = stochsep.load_config({**base, "aero": aero})
    with pytest.raises(ConfigError, match=r"aero\.table"):
        stochsep.evaluate(make_samples(33.0, 0.9, 0.3, 60.0, -10.0), cfg)
    # full Munk couple at 20 degree: the store overshoots broadside, beyond the table's 90
    with pytest.raises(InputError, match=r"sample index 0 .*left the aerodynamic table"):
        stochsep.evaluate(make_samples(33.0, 0.9, 0.3, 75.0, 20.0), cfg)


def test_adaptive_trajectory_records_every_step():
    # rk45 takes more steps than t_max / pitch_dt here (a first step of 0.5 s, a tight
    # tolerance): the record still has one row per step, to the end, as the outputs say
    base = _free_config(munk_factor=1.0)
    cfg = stochsep.load_config(
        {**base, "integration": {**base["integration"], "pitch_dt": 0.5, "pitch_tol": 1e-9}}
    )
    tr = stochsep.trajectory(cfg, mass=33.0, length=0.9, diameter=0.3, airspeed=70.0, alpha=10.0)
    t = tr["time"].values
    assert t.size > 5.0 / 0.5 + 2 and np.all(np.isfinite(tr["theta"].values))
    assert t[-1] == pytest.approx(tr.attrs["t_end"], abs=0.0) and np.all(np.diff(t) > 0)
    loose = stochsep.load_config({**cfg, "integration": {**cfg["integration"], "pitch_tol": 1e-6}})
    ref = stochsep.trajectory(loose, mass=33.0, length=0.9, diameter=0.3, airspeed=70.0, alpha=10.0)
    assert abs(tr.attrs["min_clearance"] - ref.attrs["min_clearance"]) < 5e-4


def test_cli_trajectory_plots_the_attitude(tmp_path):
    import yaml

    from stochsep.cli import main

    cfg = tmp_path / "free.yaml"
    cfg.write_text(yaml.safe_dump({"aero": {"hold": "free", "moment": {"munk_factor": 1.0}}}))
    png = tmp_path / "tr.png"
    args = ["trajectory", "--config", str(cfg), "--mass", "33", "--length", "0.9"]
    args += ["--diameter", "0.3", "--airspeed", "70", "--alpha", "20", "--plot", str(png)]
    assert main(args) == 0
    from matplotlib.image import imread

    img = imread(png)
    assert img.shape[0] > img.shape[1] * 0.8  # two panels, stacked: the path and theta(t)


def test_a_pitch_rate_samples_variable_sets_the_initial_rate():
    cfg = _free_config(munk_factor=0.3)
    ds = make_samples(33.0, 0.9, 0.3, np.array([60.0, 70.0]), 40.0)
    a = stochsep.evaluate(ds.assign(pitch_rate=("sample", np.array([-20.0, 45.0]))), cfg)
    b = stochsep.evaluate(
        ds.assign({"release.pitch_rate": ("sample", np.array([-20.0, 45.0]))}), cfg
    )
    c = stochsep.evaluate(ds, cfg)
    np.testing.assert_array_equal(a["min_clearance"].values, b["min_clearance"].values)
    assert np.all(a["theta_closest"].values != c["theta_closest"].values)
    assert "release.pitch_rate" in a  # reported under its config key
    both = ds.assign(pitch_rate=("sample", [0.0, 0.0]))
    both["release.pitch_rate"] = ("sample", [0.0, 0.0])
    with pytest.raises(InputError, match="pitch_rate"):
        stochsep.evaluate(both, cfg)
