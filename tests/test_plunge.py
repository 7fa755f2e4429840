"""The aircraft's plunge in the same gusts (``aircraft.gust_response: plunge``; theory §4.5).

Against independent truth: the lag's closed-form response to a uniform step gust; the variance
of the plunge rate at release over 2 x 10^4 strong-turbulence releases against the spectral
integral of the lag over the Dryden spectrum (by quadrature); scipy's DOP853 integrating the
store and the aircraft's two extra states on a gust field rebuilt here from the innovations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

import stochsep
from stochsep.core import layout
from stochsep.engine import innovations
from stochsep.errors import ConfigError, InputError
from stochsep.plunge import lag_length, stationary_start, wing_x0
from stochsep.reference import reference_trajectory, release_inputs
from stochsep.trim import level_flight
from stochsep.turbulence import dryden_parameters, gust_parameters
from tests.conftest import PAPER_STORES, make_samples, random_paper_samples

RHO = 1.189


def _config(response="plunge", **over):
    base = stochsep.load_config()
    cfg = {**base, "aircraft": {**base["aircraft"], "gust_response": response}}
    for k, v in over.items():
        cfg[k] = {**base[k], **v}
    return stochsep.load_config(cfg)


def _door_curve(w, dd0, ts, V, lag, xi0, dxg=5.0):
    """The kernel's door (d, dd) at times ts over a given w grid (the ring buffer filled)."""
    from stochsep.core.aircraft import _door_at, _plunge_cell_of

    n = layout.GUST_BUF
    bufs = np.zeros((1, n, 2))
    bufs[0, : w.size, 1] = w
    nbuf = np.array([n], np.int64)
    ab = np.zeros((n, 2))
    ab[0, 0] = dd0
    na = np.ones(1, np.int64)
    gs = (dxg, 0, bufs, nbuf, np.zeros((1, 33)), np.zeros((1, 4), np.uint64),
          np.zeros((1, 8)), np.zeros((0, 3)))  # fmt: skip
    cell = _plunge_cell_of(dxg, lag, V)
    ac0 = (True, cell, xi0, 0.0, ab, na)
    d0 = _door_at(0.0, V, ac0, gs)[1]
    ac = (True, cell, xi0, d0, ab, na)
    out = np.array([_door_at(float(t), V, ac, gs) for t in ts])
    return out[:, 1], out[:, 3]


def test_a_uniform_step_gust_gives_the_lag_s_closed_form():
    """d(t) = w0 [t - tau (1 - exp(-t / tau))] for a gust w0 that starts at the release."""
    V, lag, w0 = 60.0, 90.5, 1.7
    tau = lag / V
    ts = np.linspace(0.0, 3.0, 31)
    d, dd = _door_curve(np.full(300, w0), 0.0, ts, V, lag, 0.0)
    np.testing.assert_allclose(d, w0 * (ts - tau * (1.0 - np.exp(-ts / tau))), rtol=1e-12)
    np.testing.assert_allclose(dd, w0 * (1.0 - np.exp(-ts / tau)), rtol=1e-12)
    # the wing ahead of the door (xi0 > 0) and already at the gust's rate: it stays there
    d, dd = _door_curve(np.full(300, w0), w0, ts, V, lag, 8.93)
    np.testing.assert_allclose(dd, w0, rtol=1e-12)
    np.testing.assert_allclose(d, w0 * ts, rtol=1e-12, atol=1e-14)


def test_the_lag_on_a_ramp_is_exact_between_grid_points():
    """A gust linear in x (the kernel's interpolant on every cell) against the closed form."""
    V, lag, b = 55.0, 120.0, 0.01  # (w = b x, m/s)
    x = 5.0 * np.arange(400)
    ts = np.linspace(0.0, 4.0, 17) + 0.0123
    d, dd = _door_curve(b * x, 0.0, ts, V, lag, 0.0)
    # dd' = (b V t - dd) / tau, dd(0) = 0: dd = b V (t - tau (1 - e^(-t/tau)))
    tau = lag / V
    e = np.exp(-ts / tau)
    np.testing.assert_allclose(dd, b * V * (ts - tau * (1.0 - e)), rtol=1e-11)
    exact_d = b * V * (0.5 * ts**2 - tau * ts + tau**2 * (1.0 - e))
    np.testing.assert_allclose(d, exact_d, rtol=1e-10, atol=1e-13)


def test_the_plunge_rate_at_release_has_the_spectral_variance():
    """Var dd(0) over 2 x 10^4 strong releases against int |H(V Omega)|^2 Phi_w dOmega (3 sigma)."""
    n = 20_000
    cfg = _config()
    rng = np.random.default_rng(3)
    m, L, D = PAPER_STORES["II"]
    ds = make_samples(m, L, D, 60.0, rng.uniform(0, 90, n), turbulence="strong", store="II")
    vz0 = stochsep.evaluate(ds, cfg)["aircraft_vz0"].values
    p = dryden_parameters(cfg["turbulence"]["altitude"], "strong")
    Lw, sw = p["L_w"], p["sigma_w"]
    tau = float(lag_length(cfg, RHO)) / 60.0  # (2 m_A / (rho S_W V C_L,alpha), s)

    def integrand(om):  # the one-sided Dryden w spectrum over the lag's gain at omega = V Omega
        phi = sw**2 * (2 * Lw / math.pi) * (1 + 12 * (Lw * om) ** 2) / (1 + 4 * (Lw * om) ** 2) ** 2
        return phi / (1.0 + (60.0 * om * tau) ** 2)

    var = quad(integrand, 0.0, np.inf, limit=400)[0]
    got = float(np.mean(vz0**2))  # (zero mean by construction)
    assert abs(got - var) <= 3.0 * var * math.sqrt(2.0 / n), (got, var)
    assert abs(float(np.mean(vz0))) <= 3.0 * math.sqrt(var / n)
    # the aircraft does move as much as theory says: a kernel without the plunge gives 0
    assert 2.0 < var < 3.5


def _field(Z, params):
    """The frozen (u_g, w_g) grid from the innovations, rebuilt here from the generator's law."""
    K = Z.shape[0]
    u = np.zeros(K)
    s = np.zeros((K, 2))
    phi_u, sig_u, b_u = params[1], params[2], params[3]
    Phi = params[4:8].reshape(2, 2)
    Lq = params[8:12].reshape(2, 2)
    Ls = params[12:16].reshape(2, 2)
    C = params[16:18]
    u[0] = sig_u * Z[0, 0]
    s[0] = Ls @ Z[0, 1:3]
    for k in range(1, K):
        u[k] = phi_u * u[k - 1] + b_u * Z[k, 0]
        s[k] = Phi @ s[k - 1] + Lq @ Z[k, 1:3]
    return u, s @ C, s[0]


@pytest.mark.parametrize("flow", ["none", "horseshoe"])
def test_plunge_trajectories_agree_with_dop853(flow):
    """The kernel against scipy's DOP853 with the store, the door's d and dd as states.

    With the wing's downwash too (``horseshoe``: both of the aircraft's effects at once). At
    dt = 0.05 s: on a gust grid of 5 m the field's interpolant has a kink every 0.06-0.1 s, and
    RK4 at the default 0.2 s steps over them misses DOP853 by up to 1 cm in turbulence with or
    without the plunge (on these 12: 9.6 mm without it, 11.0 mm with it; at 0.1 s 1.6 and
    1.5 mm, 2.4 mm with the downwash too; at 0.05 s 0.85 and 0.88 mm).
    """
    from tests.test_flow_kernel import _flow_of

    n = 12 if flow == "none" else 6
    cfg = _config(integration={"dt": 0.05})
    cfg = stochsep.load_config(
        {**cfg, "aircraft": {**cfg["aircraft"], "flow_field": {"model": flow, "table": None}}}
    )
    mld, V, A, ds, Z, ours = _strong_releases(cfg, n, 17)
    seeded = stochsep.evaluate(ds, cfg)
    for k in ("min_clearance", "aircraft_vz0", "aircraft_dz_closest"):
        np.testing.assert_array_equal(ours[k].values, seeded[k].values, err_msg=k)
    moved = 0
    for i in range(n):
        pitch = float(level_flight(np.array([V[i]]), cfg, RHO).pitch[0])
        gust, (tau, xi0, vd0) = _dop853_plunge(cfg, Z, i, V[i], pitch)
        assert abs(vd0 - ours["aircraft_vz0"].values[i]) <= 1e-7
        kw = release_inputs(
            cfg, mass=mld[i, 0], length=mld[i, 1], diameter=mld[i, 2], airspeed=V[i],
            alpha_deg=A[i],
        )  # fmt: skip
        ref = reference_trajectory(
            **kw, gust=gust, plunge=(tau, xi0, vd0),
            flow=None if flow == "none" else _flow_of(cfg, V[i])[0],
        )  # fmt: skip
        diff = abs(ours["min_clearance"].values[i] - ref.min_clearance)
        assert diff <= 2e-3, (i, diff)
        moved += abs(ours["aircraft_dz_closest"].values[i]) > 0.05
    assert moved >= n // 2  # (the door does move: a kernel that dropped d would miss DOP853)


def _strong_releases(cfg, n, seed):
    """Random strong-turbulence releases (n) of the paper's stores, steered by their innovations.

    Returns the stores' (m, L, D) rows, the airspeeds, the angles, the samples, the innovations
    and the kernel's outputs on them.
    """
    rng = np.random.default_rng(seed)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    V = rng.uniform(50, 80, n)
    A = rng.uniform(0, 90, n)
    ds = make_samples(mld[:, 0], mld[:, 1], mld[:, 2], V, A, turbulence="strong", store=names)
    Z = innovations(ds, cfg).values
    return mld, V, A, ds, Z, stochsep.evaluate(ds, cfg, innovations=Z)


def _dop853_plunge(cfg, Z, i, V, pitch):
    """The gust callable and the plunge (tau, xi0, dd(0)) of row i, rebuilt from its innovations."""
    turb = cfg["turbulence"]
    dx = float(turb["spacing"])
    params = gust_parameters(turb["altitude"], "strong", dx)
    p = dryden_parameters(turb["altitude"], "strong")
    lag = float(lag_length(cfg, RHO))
    u, w, s0 = _field(Z[i], params)
    xg = dx * np.arange(u.size)

    def gust(x):
        return float(np.interp(x, xg, u)), float(np.interp(x, xg, w))

    xi0 = float(wing_x0(cfg, np.array([pitch]))[0])
    k1, k2, sc = stationary_start(np.array([lag]), p["L_w"], p["sigma_w"])
    dd = float(k1[0] * s0[0] + k2[0] * s0[1] + sc[0] * Z[i, 0, 3])
    tau = lag / V
    pre = solve_ivp(
        lambda t, y: [(gust(V * t)[1] - y[0]) / tau], (0.0, xi0 / V), [dd],
        method="DOP853", rtol=1e-12, atol=1e-12,
    )  # fmt: skip
    return gust, (tau, xi0, float(pre.y[0, -1]))


def test_free_attitude_plunge_trajectories_agree_with_dop853():
    """The attitude free (rk45) in strong turbulence with the plunge, against DOP853."""
    from stochsep.reference import free_releases_inputs, reference_free_trajectory

    n = 8
    base = _config()
    cfg = stochsep.load_config({**base, "aero": {**base["aero"], "hold": "free"}})
    _mld, V, _A, ds, Z, ours = _strong_releases(cfg, n, 23)
    for i, kw in enumerate(free_releases_inputs(cfg, ds)):
        gust, pl = _dop853_plunge(cfg, Z, i, V[i], kw["pitch"])
        assert abs(pl[2] - ours["aircraft_vz0"].values[i]) <= 1e-7
        ref = reference_free_trajectory(**kw, gust=gust, plunge=pl)
        diff = abs(ours["min_clearance"].values[i] - ref.min_clearance)
        assert diff <= 2e-3, (i, diff)
    # (0.53 mm at most here; a reference without the plunge misses by a median 0.36 m)
    assert np.median(np.abs(ours["aircraft_dz_closest"].values)) > 0.05


def test_calm_rows_and_none_are_today_s_outputs_bit_for_bit():
    ds = random_paper_samples(200, 4, ("none", "strong"))
    a = stochsep.evaluate(ds, _config())
    b = stochsep.evaluate(ds, _config("none"))
    assert "aircraft_vz0" not in b
    calm = ds["turbulence"].values == "none"
    for k in ("min_clearance", "t_closest", "x_closest", "z_closest", "t_end"):
        np.testing.assert_array_equal(a[k].values[calm], b[k].values[calm], err_msg=k)
    assert np.all(a["aircraft_vz0"].values[calm] == 0.0)
    assert np.all(a["aircraft_vz0"].values[~calm] != 0.0)
    assert np.all(a["min_clearance"].values[~calm] != b["min_clearance"].values[~calm])


def test_the_plunge_reaches_the_free_attitude_and_the_held_attitude():
    ds = random_paper_samples(24, 6, ("strong",))
    for aero in ({"hold": "free"}, {"hold": "pitch_attitude"}):
        a = stochsep.evaluate(ds, _config(aero=aero))["min_clearance"].values
        b = stochsep.evaluate(ds, _config("none", aero=aero))["min_clearance"].values
        assert np.all(np.isfinite(a)) and np.all(a != b), aero


def test_the_trajectory_records_the_moving_door():
    cfg = _config()
    tr = stochsep.trajectory(
        cfg, mass=41.5, length=1.17, diameter=0.3, airspeed=60.0, alpha=30.0,
        turbulence="strong", seed=cfg["seed"], sample=3,
    )  # fmt: skip
    dz = tr["aircraft_dz"].values
    assert dz[0] == 0.0 and np.all(np.isfinite(dz))
    vz0 = tr.attrs["aircraft_vz0"]
    # d'(0) is the release's plunge rate: the first step's chord, within |d''| h / 2 with
    # |d''| = |w_g - d'| / tau <= 12 m/s / tau
    t = tr["time"].values
    tau = float(lag_length(cfg, RHO)) / 60.0
    assert abs((dz[1] - dz[0]) / (t[1] - t[0]) - vz0) <= 0.5 * t[1] * 12.0 / tau
    assert tr.attrs["gust_response"] == "plunge"


def test_bad_plunge_input_names_its_key():
    with pytest.raises(ConfigError, match="gust_response"):
        _config("sideways")
    cfg = _config()
    behind = stochsep.load_config(
        {**cfg, "aircraft": {**cfg["aircraft"], "wing": {**cfg["aircraft"]["wing"],
                                                          "quarter_chord": [-5.0, 3.0]}}}
    )  # fmt: skip
    ds = random_paper_samples(4, 1, ("strong",))
    with pytest.raises(ConfigError, match=r"aircraft\.wing\.quarter_chord"):
        stochsep.evaluate(ds, behind)
    Z = innovations(ds, _config("none")).values
    with pytest.raises(InputError, match="z_a"):
        stochsep.evaluate(ds, cfg, innovations=Z)


def test_subset_simulation_steers_the_plunge_and_agrees_with_monte_carlo():
    """The release limit's estimators with the plunge: z_a steered with the gusts (one cell)."""
    import dataclasses

    from stochsep.release import Cell, _cell_config, estimate_cell, release_settings

    cfg = _cell_config(_config())
    s = dataclasses.replace(release_settings(cfg), targets=(1e-3,), budget=40_000, n_per_level=500)
    cell = Cell("II", "strong", 5, 50.0)
    mc = estimate_cell(cfg, dataclasses.replace(s, method="monte-carlo"), cell, threads=2)
    ss = estimate_cell(cfg, dataclasses.replace(s, method="subset"), cell, threads=2)
    assert mc["method"] == 0 and ss["method"] == 1
    assert 5e-3 < mc["probability"] < 5e-2
    assert ss["ci_lower"] <= mc["ci_upper"] and mc["ci_lower"] <= ss["ci_upper"]
