"""The aircraft's flow field in the trajectory kernel, against a second method (theory §4.4).

The kernel's trajectories with the horseshoe vortex on agree with scipy's DOP853 integrating
the same equations (:func:`stochsep.reference.reference_trajectory` with the flow as a given
function of the position) within the 2 mm of the free-stream test; a surveyed table of zeros
gives the free stream's outputs bit for bit; a row with a flow field runs on the reference
kernel, whatever else it has.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import stochsep
from stochsep.core import layout
from stochsep.core.flow import flow_uw
from stochsep.flowfield import FlowTable, with_flow, write_flow_table
from stochsep.reference import reference_trajectory, release_inputs
from stochsep.trim import aircraft_cl, level_flight
from tests.conftest import PAPER_STORES, make_samples, random_paper_samples

RHO = 1.189


def _config(model="horseshoe", **aircraft):
    cfg = stochsep.load_config()
    ac = {**cfg["aircraft"], "flow_field": {"model": model, "table": None}, **aircraft}
    return stochsep.load_config({**cfg, "aircraft": ac})


def _cases(n, seed=11):
    rng = np.random.default_rng(seed)
    names = rng.choice(list(PAPER_STORES), n)
    mld = np.array([PAPER_STORES[s] for s in names])
    return mld, rng.uniform(50, 80, n), rng.uniform(0, 90, n)


def _flow_of(cfg, V):
    """The kernel's flow field at airspeed V as the reference solver's callable."""
    trim = level_flight(np.array([V]), cfg, RHO)
    cla = float(aircraft_cl(trim, cfg)[0])
    pitch = float(trim.pitch[0])
    G = with_flow(np.zeros(layout.NG), cfg)
    one = np.ones(1)
    c, s = math.cos(pitch) * one, math.sin(pitch) * one

    def flow(xa, za):
        u, w = flow_uw(np.array([xa]), np.array([za]), V * one, cla * one, c, s, G)
        return float(u[0]), float(w[0])

    return flow, pitch


def test_horseshoe_trajectories_agree_with_dop853():
    n = 60
    mld, V, A = _cases(n)
    cfg = _config()
    ours = stochsep.evaluate(make_samples(mld[:, 0], mld[:, 1], mld[:, 2], V, A), cfg)
    calm = stochsep.evaluate(make_samples(mld[:, 0], mld[:, 1], mld[:, 2], V, A))
    ref = np.empty(n)
    for i in range(n):
        kw = release_inputs(
            cfg, mass=mld[i, 0], length=mld[i, 1], diameter=mld[i, 2], airspeed=V[i],
            alpha_deg=A[i],
        )  # fmt: skip
        ref[i] = reference_trajectory(
            **kw,
            flow=_flow_of(cfg, V[i])[0],
        ).min_clearance
    diff = np.abs(ours["min_clearance"].values - ref)
    assert diff.max() <= 2e-3, diff.max()
    # the downwash does move the stores (a kernel that dropped it would miss DOP853 by this)
    shift = ours["min_clearance"].values - calm["min_clearance"].values
    assert np.median(np.abs(shift)) > 0.05


def test_a_table_of_zeros_is_the_free_stream_bit_for_bit(tmp_path):
    ds = random_paper_samples(300, 5, ("none", "strong"))
    zeros = FlowTable(
        x=np.array([-30.0, 5.0]),
        z=np.array([-10.0, 5.0]),
        cl=np.array([0.0]),
        u_over_v=np.zeros((1, 2, 2)),
        w_over_v=np.zeros((1, 2, 2)),
    )
    path = write_flow_table(zeros, tmp_path / "zeros.nc")
    cfg = _config("table", flow_field={"model": "table", "table": str(path)})
    with_table = stochsep.evaluate(ds, cfg)
    plain = stochsep.evaluate(ds)
    for k in ("min_clearance", "t_closest", "x_closest", "z_closest", "t_end", "impact"):
        np.testing.assert_array_equal(with_table[k].values, plain[k].values, err_msg=k)


@pytest.mark.parametrize("hold", ["angle_of_attack", "pitch_attitude"])
def test_flow_rows_differ_from_free_stream_rows_on_every_mode(hold):
    """Held angle and held attitude, calm and turbulent: the flow field reaches every row."""
    ds = random_paper_samples(80, 9, ("none", "strong"))
    base = stochsep.load_config()
    aero = {**base["aero"], "hold": hold}
    cfg = _config()
    cfg = stochsep.load_config({**cfg, "aero": aero})
    plain = stochsep.load_config({**base, "aero": aero})
    a = stochsep.evaluate(ds, cfg)["min_clearance"].values
    b = stochsep.evaluate(ds, plain)["min_clearance"].values
    assert np.all(a != b)


@pytest.mark.parametrize(
    ("levels", "hold", "runs"),
    [
        (("none",), "angle_of_attack", "plain_flow"),
        (("none", "none", "strong"), "angle_of_attack", "turb_flow"),
        (("none", "strong"), "pitch_attitude", "columns"),
    ],
)
def test_the_flow_lanes_equal_the_reference_kernel_bit_for_bit(levels, hold, runs):
    """The plain and turbulent lanes compiled with the flow field against run_one, bit for bit."""
    from stochsep.core import kernel, routing
    from stochsep.engine import _build, _kernel_inputs

    ds = random_paper_samples(3 * kernel.COLS + 5, 21, levels)
    cfg = _config()
    cfg = stochsep.load_config({**cfg, "aero": {**cfg["aero"], "hold": hold}})
    args = list(_kernel_inputs(_build(ds, cfg)))
    ints, G = args[1], args[2]
    n = ints.shape[1]
    blocks = routing.route(ints, G, 0, n)
    assert blocks[runs].size > 0
    ref = np.zeros((kernel.NOUT, n))
    ref_flags = np.zeros(n, np.int64)
    kernel.run_serial(*args, ref, ref_flags)
    out = np.full((kernel.NOUT, n), np.nan)
    flags = np.full(n, -1, np.int64)
    kernel.run_batch(*args, out, flags)
    np.testing.assert_array_equal(out.view(np.uint64), ref.view(np.uint64))
    np.testing.assert_array_equal(flags, ref_flags)


def test_trajectory_records_the_flow_at_the_store_and_draws_it():
    """u_f, w_f of a record are stochsep.aircraft_flow at its points, turned into earth axes."""
    from matplotlib.quiver import Quiver

    from stochsep.plots import plot_release

    cfg = _config()
    one = {"mass": 41.5, "length": 1.17, "diameter": 0.3, "airspeed": 61.0, "alpha": 35.0}
    tr = stochsep.trajectory(cfg, **one)
    u, w = stochsep.aircraft_flow(cfg, tr["x_aircraft"].values, tr["z_aircraft"].values, 61.0)
    a = math.radians(tr.attrs["pitch_attitude_deg"])
    np.testing.assert_allclose(tr["u_f"], math.cos(a) * u - math.sin(a) * w, rtol=1e-12)
    np.testing.assert_allclose(tr["w_f"], math.sin(a) * u + math.cos(a) * w, rtol=1e-12)
    assert np.all(tr["w_f"].values < -1.0)  # (the downwash: the store is behind the wing)
    np.testing.assert_array_equal(tr["u_g"].values, 0.0)  # (calm: the gust is not the flow)
    assert tr.attrs["flow_field"] == "horseshoe"
    fig = plot_release(tr)
    arrows = [c for c in fig.axes[0].collections if isinstance(c, Quiver)]
    assert len(arrows) == 1
    assert "u_f" not in stochsep.trajectory(None, **one)


def test_free_attitude_with_the_horseshoe_agrees_with_dop853():
    """The attitude free in the wing's downwash (reference kernel, adaptive steps) vs DOP853."""
    from stochsep.reference import free_releases_inputs, reference_free_trajectory

    n = 20
    rng = np.random.default_rng(4)
    mld, V, A = _cases(n, seed=13)
    base = _config()
    cfg = stochsep.load_config({**base, "aero": {**base["aero"], "hold": "free"}})
    ds = make_samples(
        mld[:, 0], mld[:, 1], mld[:, 2], V, A,
        **{"aero.moment.munk_factor": rng.uniform(0, 1, n), "release.pitch_rate": rng.uniform(-60, 60, n)},
    )  # fmt: skip
    ours = stochsep.evaluate(ds, cfg)["min_clearance"].values
    calm = stochsep.evaluate(ds, stochsep.load_config({**cfg, "aircraft": base["aircraft"] | {"flow_field": {"model": "none"}}}))["min_clearance"].values  # fmt: skip
    ref = np.array(
        [
            reference_free_trajectory(**kw, flow=_flow_of(cfg, kw["airspeed"])[0]).min_clearance
            for kw in free_releases_inputs(cfg, ds)
        ]
    )
    diff = np.abs(ours - ref)
    assert diff.max() <= 2e-3, diff.max()
    assert np.median(np.abs(ours - calm)) > 0.05  # (the field does act on these releases)
