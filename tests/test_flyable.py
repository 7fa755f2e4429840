"""The flyable envelope (theory §2.3): every envelope integral over the flyable airspeeds.

Truth: the stall speed by hand (V_stall = sqrt(2 m g / (ρ S C_L,max))), trapezoids on made-up
fields written out by hand, and the old revision's numbers for the default study (every point
of its envelope is flyable at 45 t, so nothing may move there).
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import stochsep
from stochsep.calibration import envelope_grid_samples
from stochsep.engine import evaluate
from stochsep.errors import ConfigError
from stochsep.fields import impact_field_from_statistics
from stochsep.quadrature import envelope_estimates, flyable_mean, masked_trapezoid_weights
from stochsep.reports import flyable_envelope_sentences, index_finding
from stochsep.sensitivity_model import analysed_outputs, envelope_metrics, flyable_fraction
from tests.conftest import CONFIG, G0, RHO, S_W
from tests.conftest import store_row as _row


def test_a_design_whose_every_row_is_unflyable_is_a_config_error():
    outputs = xr.Dataset(
        {
            "impact_probability": ("sample", np.full(4, np.nan)),
            "mean_clearance": ("sample", np.full(4, np.nan)),
            "flyable_fraction": ("sample", np.zeros(4)),
        },
        coords={"sample": np.arange(4)},
    )
    with pytest.raises(ConfigError, match=r"sensitivity\.designs\.heavy.*no row"):
        analysed_outputs(outputs, "heavy")


def test_an_unflyable_design_end_to_end_says_so():
    cfg = stochsep.load_config(
        {
            "atmosphere": {"density": RHO},
            "sensitivity": {"grid": {"airspeed": 3, "alpha": 3}},
        }
    )
    ds = _row([50.0, 50.0], **{"aircraft.mass": [150000.0, 200000.0]}).drop_vars("airspeed")
    ds = ds.drop_vars("alpha")
    out = envelope_metrics(ds, cfg)
    assert np.isnan(out["impact_probability"].values).all()
    assert np.array_equal(out["flyable_fraction"].values, [0.0, 0.0])
    assert np.isfinite(out["impact_probability_all_airspeeds"].values).all()
    with pytest.raises(ConfigError, match=r"sensitivity\.designs\.operational"):
        analysed_outputs(out, "operational")


# ------------------------------------------------------------------ integrals
def test_flyable_mean_is_the_trapezoid_over_the_flyable_points_only():
    x = np.array([50.0, 55.0, 60.0, 65.0, 70.0])
    y = np.array([[1.0, 2.0, 3.0, 4.0, 6.0]] * 4)
    fly = np.array(
        [
            [0, 0, 1, 1, 1],
            [1, 1, 1, 1, 1],
            [0, 0, 0, 0, 1],
            [0, 0, 0, 0, 0],
        ],
        dtype=bool,
    )
    got = flyable_mean(y, x, fly)
    # by hand: (5 (3 + 4) / 2 + 5 (4 + 6) / 2) / (70 - 60); all five nodes over 20 m/s;
    # one flyable node: its value; none: NaN
    assert got[0] == pytest.approx((5 * 3.5 + 5 * 5.0) / 10.0, rel=1e-15)
    assert got[1] == pytest.approx(5 * (1.5 + 2.5 + 3.5 + 5.0) / 20.0, rel=1e-15)
    assert got[2] == 6.0
    assert np.isnan(got[3])
    # a row flyable everywhere is exactly the trapezoid over all points
    assert got[1] == np.trapezoid(y[1], x) / 20.0
    w = masked_trapezoid_weights(x, fly[0])
    assert np.array_equal(w, [0.0, 0.0, 0.25, 0.5, 0.25])


def test_flyable_fraction_is_the_share_of_airspeeds_above_the_stall_speed():
    # 70 t at rho 1.189: V_stall = sqrt(2 m g / (rho S C_Lmax)) = 59.68 m/s
    v_stall = math.sqrt(2 * 70000.0 * G0 / (RHO * S_W * 2.0))
    cl80 = 70000.0 * G0 / (0.5 * RHO * 80.0**2 * S_W)
    got = flyable_fraction(np.array([cl80]), np.array(2.0), 50.0, 80.0)
    assert got[0] == pytest.approx((80.0 - v_stall) / 30.0, rel=1e-12)
    assert got[0] == pytest.approx(0.6773, abs=1e-4)
    # 45 t: everything flyable; 200 t: nothing
    cl = np.array([45000.0, 200000.0]) * G0 / (0.5 * RHO * 80.0**2 * S_W)
    assert list(flyable_fraction(cl, np.array(2.0), 50.0, 80.0)) == [1.0, 0.0]


def _made_up_statistics(n_flyable_nodes: int | None) -> xr.Dataset:
    """5 airspeeds x 3 alphas, one store, calm; the first airspeeds unflyable."""
    nv, na = 5, 3
    env = np.arange(nv * na)
    iv = env // na
    k = np.array([3, 1, 0, 2, 4, 6, 1, 1, 1, 0, 5, 2, 4, 4, 3])
    n = np.full(env.size, 8)
    ds = xr.Dataset(
        {
            "store": ("point", np.full(env.size, "X")),
            "turbulence": ("point", np.full(env.size, "none")),
            "envelope_point": ("point", env),
            "airspeed": ("point", 50.0 + 5.0 * iv),
            "alpha": ("point", 45.0 * (env % na)),
            "n_trials": ("point", n),
            "n_impacts": ("point", k),
        },
        coords={"point": env},
        attrs={"design": "grid", "grid_airspeed": nv, "grid_alpha": na},
    )
    if n_flyable_nodes is not None:
        fly = iv >= nv - n_flyable_nodes
        ds["n_flyable"] = ("point", np.where(fly, n, 0))
        ds["n_flyable_impacts"] = ("point", np.where(fly, k, 0))
    return ds


def test_envelope_estimate_over_partly_unflyable_points_equals_the_hand_trapezoid():
    st = _made_up_statistics(3)  # airspeeds 60, 65, 70 fly
    e = envelope_estimates(st).iloc[0]
    p = np.array([3, 1, 0, 2, 4, 6, 1, 1, 1, 0, 5, 2, 4, 4, 3]).reshape(5, 3) / 8.0
    # trapezoid over the flyable airspeeds (1/4, 1/2, 1/4) x over alpha (1/4, 1/2, 1/4)
    wv, wa = np.array([0.25, 0.5, 0.25]), np.array([0.25, 0.5, 0.25])
    by_hand = float(wv @ p[2:] @ wa)
    assert e["probability"] == pytest.approx(by_hand, rel=1e-14)
    # the whole grid's trapezoid weight on the flyable points: airspeeds (1/2, 1, 1, 1, 1/2) / 4
    # of which 60, 65, 70 fly: (1 + 1 + 1/2) / 4
    assert e["flyable_fraction"] == pytest.approx(0.625, rel=1e-15)
    assert "flyable airspeeds only" in e["quadrature"]
    none = envelope_estimates(_made_up_statistics(0)).iloc[0]
    assert np.isnan(none["probability"])
    assert none["flyable_fraction"] == 0.0


def test_every_point_flyable_gives_the_whole_envelope_trapezoid():
    old = envelope_estimates(_made_up_statistics(None))  # statistics without n_flyable
    new = envelope_estimates(_made_up_statistics(5))
    assert (old["flyable_fraction"] == 1.0).all()
    pd.testing.assert_frame_equal(old, new, check_exact=True)
    # by hand: airspeeds (1/2, 1, 1, 1, 1/2) / 4 x alphas (1/4, 1/2, 1/4), no renormalisation
    p = np.array([3, 1, 0, 2, 4, 6, 1, 1, 1, 0, 5, 2, 4, 4, 3]).reshape(5, 3) / 8.0
    wv, wa = np.array([0.5, 1, 1, 1, 0.5]) / 4.0, np.array([0.25, 0.5, 0.25])
    assert new["probability"].iloc[0] == pytest.approx(float(wv @ p @ wa), rel=1e-15)
    assert new["quadrature"].iloc[0] == "trapezoid on the 5 x 3 grid"


def test_field_bins_without_a_flyable_point_are_nan_with_their_fraction():
    cfg = stochsep.load_config(
        {"fields": {"airspeed_bin": 10.0, "alpha_bin": 90.0}, "envelope": {"airspeed": [50, 80]}}
    )
    st = _made_up_statistics(3)
    f = impact_field_from_statistics(st, cfg).sel(store="X", turbulence="none")
    # bins [50, 60): airspeeds 50, 55 (unflyable); [60, 70): 60, 65; [70, 80]: 70
    assert np.isnan(f["impact_probability"].values[0]).all()
    assert np.array_equal(f["flyable_fraction"].values[:, 0], [0.0, 1.0, 1.0])
    k = np.array([3, 1, 0, 2, 4, 6, 1, 1, 1, 0, 5, 2, 4, 4, 3]).reshape(5, 3)
    assert float(f["impact_probability"].values[1, 0]) == k[2:4].sum() / 48.0
    assert int(f["n_trials"].values[0, 0]) == 48  # the trajectories are still counted
    assert int(f["n_flyable"].values[0, 0]) == 0


# ------------------------------------------------------------------ the default study
#: the default study's calm Table 2 analogue (61 x 181 trapezoid) computed by the revision
#: before the flyable envelope (8ef3649): every point flies at 45 t, so nothing may move
OLD_CALM_PERCENT = {"I": 19.425925925925931, "II": 24.19907407407408, "III": 10.300925925925929}
OLD_CALM_IMPACTS = {"I": 2127, "II": 2645, "III": 1147}


def test_default_study_paper_case_table_is_bit_identical_to_the_old_revision():
    from stochsep.fields import impact_table_from_statistics
    from stochsep.sampling import design_points
    from stochsep.study import evaluate_range, point_statistics

    cfg = stochsep.load_config(CONFIG)
    d = design_points(cfg, stores=["I", "II", "III"], levels=["none"])
    stats, _ = evaluate_range(d, cfg, 0, int(d.attrs["n_trajectories"]))
    st = point_statistics(d, stats)
    assert np.array_equal(st["n_flyable"].values, st["n_trials"].values)  # all flyable
    t = impact_table_from_statistics(st).set_index("store")
    for s, pct in OLD_CALM_PERCENT.items():
        assert t.loc[s, "impact_percent"] == pct  # exactly: the same floating-point sum
        assert t.loc[s, "n_impacts"] == OLD_CALM_IMPACTS[s]
        assert t.loc[s, "flyable_percent"] == 100.0


def test_default_study_sensitivity_outputs_equal_the_all_airspeed_integrals():
    c = copy.deepcopy(dict(stochsep.load_config(CONFIG)))
    c["sensitivity"]["grid"] = {"airspeed": 7, "alpha": 7}
    cfg = stochsep.load_config(c)
    ds = _row([60.0, 60.0, 60.0]).drop_vars(["airspeed", "alpha"])
    ds["mass"] = ("sample", np.array([37.0, 41.5, 46.0]))
    out = envelope_metrics(ds, cfg)
    assert np.array_equal(out["flyable_fraction"].values, np.ones(3))
    for k in ("impact_probability", "mean_clearance"):
        assert np.array_equal(out[k].values, out[f"{k}_all_airspeeds"].values)
    # and the Sobol' stage then analyses the two outputs it always did
    assert list(analysed_outputs(out, "relative-II").data_vars) == [
        "impact_probability",
        "mean_clearance",
    ]


# ------------------------------------------------------------------ the computed sentence
def _finding(st):
    return index_finding(st, {q: 0.02 for q in st})


def test_the_flyable_sentence_says_whether_the_old_leader_still_leads():
    old = _finding({"aircraft.mass": 0.35, "ejection": 0.30, "length": 0.10})
    same = _finding({"aircraft.mass": 0.40, "ejection": 0.31, "length": 0.10})
    moved = _finding({"aircraft.mass": 0.20, "ejection": 0.45, "length": 0.11})
    text = flyable_envelope_sentences(
        {("op", "impact_probability"): same, ("op", "impact_probability_all_airspeeds"): old}
    )
    assert len(text) == 1
    assert "aircraft.mass still leads (ST 0.400 ± 0.020, against 0.350 ± 0.020" in text[0]
    assert "aircraft.mass 0.350 → 0.400" in text[0]  # 0.05 > 0.02 + 0.02
    assert "ejection" not in text[0].split("moved")[1]  # 0.01 < 0.04
    text = flyable_envelope_sentences(
        {("op", "impact_probability"): moved, ("op", "impact_probability_all_airspeeds"): old}
    )
    assert "aircraft.mass, which led over every airspeed (ST 0.350 ± 0.020), no longer" in text[0]
    assert "ranks 2 of 3" in text[0] and "ejection leads with 0.450 ± 0.020" in text[0]
    assert "ejection 0.300 → 0.450, aircraft.mass 0.350 → 0.200" in text[0]
    fly = _finding({"aircraft.mass": 0.9, "isa": 0.1})
    text = flyable_envelope_sentences({("op", "flyable_fraction"): fly})
    assert text == [
        "**op**: whether the aircraft can fly at an airspeed of the envelope (flyable_fraction) "
        "is decided by aircraft.mass > isa (ST of aircraft.mass 0.900 ± 0.020)."
    ]


def test_temperature_scan_integrates_over_the_flyable_airspeeds_only():
    # 60 t: V_stall = 51.8 m/s at -30 K and 57.2 m/s at +30 K (ISA, sea level)
    cfg = stochsep.load_config(
        {
            "aircraft": {"mass": 60000.0},
            "envelope": {"grid": {"airspeed": 7, "alpha": 9}},
            "temperature": {"isa_offset": [-30.0, 30.0], "step": 30.0},
        }
    )
    from stochsep.temperature import temperature_scan

    ds = temperature_scan(cfg, threads=2)
    assert ds.sizes["isa_offset"] == 3
    v = np.linspace(50.0, 80.0, 7)
    a = np.linspace(0.0, 90.0, 9)
    for j, dT in enumerate(ds["isa_offset"].values):
        c = dict(cfg)
        c["atmosphere"] = dict(cfg["atmosphere"], density=None, isa_offset=float(dT))
        c = stochsep.load_config(c)
        ev = evaluate(envelope_grid_samples(c, "II", "none", 7, 9), c)
        hit = ev["impact"].values.reshape(7, 9).astype(float)
        fly = ev["flyable"].values.reshape(7, 9)[:, 0].astype(bool)
        assert 0 < fly.sum() < 7  # 50 m/s never flies at 60 t
        along_alpha = np.trapezoid(hit, a, axis=1) / 90.0
        vs = v[fly]
        by_hand = np.trapezoid(along_alpha[fly], vs) / (vs[-1] - vs[0])
        got = float(ds["impact_probability"].sel(store="II").values[j])
        assert by_hand > 0.0  # (so that the all-airspeed trapezoid would differ)
        assert abs(got - np.trapezoid(along_alpha, v) / 30.0) > 1e-3
        assert got == pytest.approx(by_hand, rel=1e-12, abs=1e-15)
        # the share of the whole grid's trapezoid weight on the flyable airspeeds
        wv = np.array([0.5, 1, 1, 1, 1, 1, 0.5]) / 6.0
        assert float(ds["flyable_fraction"].values[j]) == pytest.approx(wv[fly].sum(), rel=1e-12)


def test_the_summary_compares_the_flyable_and_all_airspeed_indices_where_computed():
    from stochsep.reports import sensitivity_summary

    outputs = [
        "impact_probability",
        "mean_clearance",
        "flyable_fraction",
        "impact_probability_all_airspeeds",
        "mean_clearance_all_airspeeds",
    ]
    params = ["aircraft.mass", "release.velocity.1", "length"]
    st = np.array(
        [
            # relative-II: every row flies everywhere, the flyability outputs not analysed
            [[0.1, 0.2, 0.7], [0.1, 0.3, 0.6], [np.nan] * 3, [np.nan] * 3, [np.nan] * 3],
            # operational
            [
                [0.47, 0.35, 0.12],
                [0.40, 0.27, 0.10],
                [0.94, 0.0, 0.0],
                [0.345, 0.371, 0.137],
                [0.30, 0.29, 0.12],
            ],
        ]
    )
    conf = np.where(np.isfinite(st), 0.03, np.nan)
    sobol = xr.Dataset(
        {
            "ST": (("design", "output", "parameter"), st),
            "ST_conf": (("design", "output", "parameter"), conf),
        },
        coords={"design": ["relative-II", "operational"], "output": outputs, "parameter": params},
    )
    text = sensitivity_summary(sobol, None)
    assert "| relative-II | flyable_fraction" not in text
    assert "relative-II, impact_probability_all_airspeeds" not in text
    assert "| operational | flyable_fraction |" in text
    assert (
        "**operational, impact_probability over the flyable envelope** against every airspeed: "
        "release.velocity.1, which led over every airspeed (ST 0.371 ± 0.030), no longer leads: "
        "it ranks 2 of 3 with 0.350 ± 0.030, and aircraft.mass leads with 0.470 ± 0.030 "
        "(0.345 ± 0.030 before); the total indices that moved beyond their intervals: "
        "aircraft.mass 0.345 → 0.470." in text
    )
