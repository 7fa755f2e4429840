"""A tabulated pitching moment (``aero.moment.table``) against the model it tabulates and DOP853."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from scipy.interpolate import PchipInterpolator

import stochsep
from stochsep.aero import load_moment_table
from stochsep.engine import spheroid_added_mass
from stochsep.errors import ConfigError, InputError
from stochsep.reference import reference_free_clearances
from tests.conftest import PAPER_STORES, make_samples, random_paper_samples

K, CD0 = 1.1, 0.26  # the default Hoerner k and cd0 + delta_cd0


def _write(path, alpha_deg, cm):
    path.write_text(
        "# a pitching-moment table\nalpha_deg, cm\n"
        + "".join(f"{float(a)!r}, {float(c)!r}\n" for a, c in zip(alpha_deg, cm, strict=True))
    )
    return path


def _config(**moment):
    base = stochsep.load_config()
    aero = {**base["aero"], "hold": "free", "moment": {**base["aero"]["moment"], **moment}}
    return stochsep.load_config({**base, "aero": aero, "free_pitch": {"enabled": False}})


def _model_cm(alpha, munk, d):
    """The static C_m of theory §4.2, with Hoerner's coefficients, written out again."""
    sa, ca = np.sin(alpha), np.cos(alpha)
    cl = K * sa * np.abs(sa) * ca
    cd = K * np.abs(sa) ** 3 + CD0
    return -(cl * ca + cd * sa) * d + munk * np.sin(2 * alpha)


def test_a_table_of_the_models_moment_reproduces_the_model(tmp_path):
    # store II, Munk factor 0.3, CG 5 cm forward: the model's C_m tabulated every degree
    m, L, D = PAPER_STORES["II"]
    k1, k2 = spheroid_added_mass(L / D)
    munk = 0.3 * float(k2 - k1) * (math.pi * D * D * L / 4) / (L * D * L)
    a = np.arange(-180.0, 181.0, 1.0)
    table = _write(tmp_path / "cm.csv", a, _model_cm(np.radians(a), munk, 0.05 / L))
    rng = np.random.default_rng(3)
    n = 60
    ds = make_samples(m, L, D, rng.uniform(50, 80, n), rng.uniform(0, 90, n))
    ds["release.pitch_rate"] = ("sample", rng.uniform(-40, 40, n))
    model = stochsep.evaluate(ds, _config(munk_factor=0.3, cg_offset=0.05))
    tab = stochsep.evaluate(ds, _config(table=str(table), cg_offset=0.05))
    diff = np.abs(tab["min_clearance"].values - model["min_clearance"].values)
    assert diff.max() < 1e-3, diff.max()
    assert np.abs(tab["theta_closest"].values - model["theta_closest"].values).max() < 0.05
    # and the moment matters: without it the attitude would stay at alpha
    assert np.abs(tab["theta_closest"].values - ds["alpha"].values).max() > 10.0


def test_a_moment_table_agrees_with_solve_ivp_dop853(tmp_path):
    # a coarse table (every 15 degree; the interpolant itself is the moment) that holds the
    # store near 45 degree, where the lift peaks: some releases rise into the tail
    a = np.arange(-180.0, 181.0, 15.0)
    cm = -0.2 * np.sin(np.radians(2 * (a - 45.0))) - 0.05 * np.sin(np.radians(a))
    table = _write(tmp_path / "cm.csv", a, cm)
    interp = PchipInterpolator(np.radians(a), cm)
    n = 40
    rng = np.random.default_rng(11)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    V, A, rate = rng.uniform(50, 80, n), rng.uniform(0, 90, n), rng.uniform(-60, 60, n)
    cfg = _config(table=str(table))
    ds = make_samples(mld[:, 0], mld[:, 1], mld[:, 2], V, A, **{"release.pitch_rate": rate})
    ours = stochsep.evaluate(ds, cfg)["min_clearance"].values
    ref = reference_free_clearances(cfg, ds, cm_table=interp)
    assert np.abs(ours - ref).max() <= 2e-3, np.abs(ours - ref).max()
    assert 0.0 < (ref <= 0).mean() < 1.0  # both outcomes exercised


def test_a_zero_table_without_damping_is_pitch_attitude_bit_for_bit(tmp_path):
    table = _write(tmp_path / "zero.csv", [-180.0, 0.0, 180.0], [0.0, 0.0, 0.0])
    ds = random_paper_samples(200, 8, levels=("none", "strong"))
    free = _config(table=str(table), pitch_damping=0.0, cg_offset=0.1)
    # on RK4's fixed steps, at the held attitude's step: the same steps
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
    a, b = stochsep.evaluate(ds, free), stochsep.evaluate(ds, held)
    for name in ("min_clearance", "t_closest", "x_closest", "z_closest", "t_end"):
        np.testing.assert_array_equal(
            a[name].values.view(np.uint64), b[name].values.view(np.uint64)
        )


def test_the_table_loader_interpolates_and_names_its_key(tmp_path):
    t = load_moment_table(_write(tmp_path / "cm.csv", [-10.0, 0.0, 10.0], [0.1, 0.0, -0.1]))
    assert t.alpha_range_deg == (-10.0, 10.0)
    assert t.coefficient(math.radians(5.0)) == pytest.approx(-0.05)
    breaks, coef = t.pieces()
    assert breaks.shape == (3,) and coef.shape == (4, 2)
    bad = tmp_path / "bad.csv"
    bad.write_text("alpha_deg, cl\n0, 1\n10, 2\n")
    with pytest.raises(ConfigError, match=r"aero\.moment\.table .*missing \['cm'\]"):
        load_moment_table(bad)
    bad.write_text("alpha_deg, cm\n10, 1\n0, 2\n")
    with pytest.raises(ConfigError, match=r"aero\.moment\.table .*strictly increasing"):
        load_moment_table(bad)
    with pytest.raises(ConfigError, match=r"'aero\.moment\.table': file 'nowhere\.csv'"):
        _config(table="nowhere.csv")


def test_a_relative_table_path_is_found_from_the_config_file(tmp_path):
    _write(tmp_path / "cm.csv", [-180.0, 180.0], [0.0, 0.0])
    path = tmp_path / "study.yaml"
    study = {"aero": {"hold": "free", "moment": {"table": "cm.csv"}}}
    path.write_text(yaml.safe_dump({**study, "free_pitch": {"enabled": False}}))
    cfg = stochsep.load_config(path)
    assert cfg["aero"]["moment"]["table"] == str((tmp_path / "cm.csv").resolve())
    # the free_pitch stage sweeps the Munk factor, which the table replaces
    path.write_text(yaml.safe_dump(study))
    with pytest.raises(ConfigError, match=r"'free_pitch\.enabled'.*aero\.moment\.table"):
        stochsep.load_config(path)


def test_the_table_must_span_the_flight_and_replaces_the_munk_factor(tmp_path):
    # a strongly destabilising moment over [0, 60] degree only
    a = np.arange(0.0, 61.0, 5.0)
    cfg = _config(table=str(_write(tmp_path / "cm.csv", a, 0.5 * np.sin(np.radians(2 * a)))))
    with pytest.raises(ConfigError, match=r"aero\.moment\.table.*\[0, 60\] degree.*\[70, 70\]"):
        stochsep.evaluate(make_samples(33.0, 0.9, 0.3, 60.0, 70.0), cfg)
    with pytest.raises(InputError, match=r"sample index 0 .*left the C_m table"):
        stochsep.evaluate(make_samples(33.0, 0.9, 0.3, 75.0, 40.0), cfg)
    # the message names the sample coordinate, and the position beside it
    ds = make_samples(33.0, 0.9, 0.3, [75.0, 75.0], 40.0).assign_coords(sample=[42, 7])
    with pytest.raises(InputError, match=r"sample index 42 \(position 0\) .*left the C_m"):
        stochsep.evaluate(ds, cfg)
    with pytest.raises(InputError, match=r"aero\.moment\.munk_factor.*no effect"):
        stochsep.evaluate(
            make_samples(33.0, 0.9, 0.3, 75.0, 40.0, **{"aero.moment.munk_factor": 0.2}), cfg
        )
