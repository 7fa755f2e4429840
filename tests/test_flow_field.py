"""The aircraft's flow field at the store (theory §4.4): the horseshoe, the table, the config.

Truth, written here independently of stochsep.core.flow: the Biot-Savart law integrated
numerically (scipy's quad) along each straight filament of the horseshoe in three dimensions,
with the core as the closed form defines it (each segment's velocity times h^2 / (h^2 + r_c^2),
h the point's distance from the segment's line); the far-wake limit of two semi-infinite
vortices, w/V -> -S_W C_L,A / (pi b'^2); the level-flight trim by hand; the bilinear
interpolation error bound (h^2 / 8) max|f''| per axis, from finite differences; and synthetic
tables linear in (x, z) within a cell and in C_L, which the interpolation must reproduce exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

import stochsep
from stochsep import flowfield
from stochsep.core import layout
from stochsep.core.flow import flow_uw
from stochsep.errors import ConfigError
from tests.conftest import G0, RHO, S_W

#: the default wing (aircraft.wing, aircraft.door_station) and aircraft
SPAN, XW, ZW, YD, RC = 40.41, 9.0, 3.0, 2.1, 0.5
MASS, CL0, CLA = 45000.0, 0.84, 5.16
VSPAN = math.pi * SPAN / 4.0  # b'
KEY = "aircraft.flow_field.table"

#: points around the door and along the tail chord (m from the door, aircraft axes)
POINTS = [
    (0.0, 0.0),
    (1.0, 0.5),
    (-1.0, -1.0),
    (0.5, -2.0),
    (-2.0, 1.0),
    (2.0, -0.5),
    (-10.0, -0.8),
    (-11.0, -0.8),
    (-12.0, -0.8),
    (-13.5, -0.8),
    (-10.0, -2.0),
    (-12.0, 0.5),
]


def _cfg(model="horseshoe", **aircraft):
    """The default config at the paper's density, with the flow field model and aircraft keys."""
    ac = {"flow_field": {"model": model}, **aircraft}
    return stochsep.load_config({"atmosphere": {"density": RHO}, "aircraft": ac})


def _trim(v, pitch_deg=None):
    """C_L,A and alpha_A (rad) of level flight by hand, or at a fixed attitude."""
    if pitch_deg is not None:
        a = math.radians(pitch_deg)
        return CL0 + CLA * a, a
    cl = MASS * G0 / (0.5 * RHO * v * v * S_W)
    return cl, (cl - CL0) / CLA


# ------------------------------------------------------------------ the independent truth
def _segment(P, A, dl, s1, gamma, rc):
    """Biot-Savart of the filament q(s) = A + s dl, s in [0, s1] (s1 may be inf), at P.

    Returns (u_x, u_z) in aircraft axes: Gamma / (4 pi) int dl x (P - q) / |P - q|^3 ds,
    times h^2 / (h^2 + rc^2) with h the distance of P from the filament's line.
    """
    P, A, dl = (np.asarray(v, float) for v in (P, A, dl))

    def integrand(s, k):
        r = P - (A + s * dl)
        return np.cross(dl, r)[k] / np.dot(r, r) ** 1.5

    out = []
    for k in (0, 2):
        val, _ = quad(integrand, 0.0, s1, args=(k,), epsabs=1e-14, epsrel=1e-12, limit=400)
        out.append(val)
    h2 = np.dot(np.cross(dl, P - A), np.cross(dl, P - A)) / np.dot(dl, dl)
    core = h2 / (h2 + rc * rc)
    return gamma / (4.0 * math.pi) * np.array(out) * core


def _horseshoe_truth(x, z, v, cl, alpha, y=YD, rc=RC, xw=XW, zw=ZW, span=SPAN):
    """(u, w) (m/s, aircraft axes) of the horseshoe at (x, y, z), by quadrature."""
    half = math.pi * span / 8.0
    gamma = v * S_W * cl / (2.0 * 2.0 * half)  # V S_W C_L / (2 b')
    d = np.array([-math.cos(alpha), 0.0, math.sin(alpha)])  # the free stream, aircraft axes
    P = np.array([x, y, z])
    star = np.array([xw, half, zw])
    port = np.array([xw, -half, zw])
    # from far aft to the starboard tip: q = star + s d, run backwards (dl = -d from s = inf)
    legs = -_segment(P, star, d, np.inf, gamma, rc)
    legs += _segment(P, star, port - star, 1.0, gamma, rc)  # the bound vortex
    legs += _segment(P, port, d, np.inf, gamma, rc)  # port tip to far aft
    return legs


@pytest.mark.parametrize("v", [50.0, 60.0, 80.0])
def test_the_horseshoe_is_the_biot_savart_law_at_the_door_and_the_tail(v):
    cfg = _cfg()
    cl, alpha = _trim(v)
    x, z = np.array(POINTS).T
    u, w = stochsep.aircraft_flow(cfg, x, z, v)
    truth = np.array([_horseshoe_truth(xi, zi, v, cl, alpha) for xi, zi in POINTS])
    np.testing.assert_allclose(u, truth[:, 0], rtol=1e-7, atol=1e-9 * v)
    np.testing.assert_allclose(w, truth[:, 1], rtol=1e-7, atol=1e-9 * v)
    assert np.all(np.abs(w) > 1.0)  # the comparison is of the field, not of zeros


def test_the_horseshoe_without_a_core_and_at_a_fixed_attitude():
    cfg = _cfg(wing={"core_radius": 1e-6, "quarter_chord": [7.5, 2.0], "span": 30.0})
    x, z = np.array(POINTS).T
    v = np.array([52.0, 77.0]).repeat(6)
    u, w = stochsep.aircraft_flow(cfg, x, z, v)
    for i, (xi, zi) in enumerate(POINTS):
        cl, alpha = _trim(v[i])
        t = _horseshoe_truth(xi, zi, v[i], cl, alpha, rc=0.0, xw=7.5, zw=2.0, span=30.0)
        np.testing.assert_allclose([u[i], w[i]], t, rtol=1e-7, atol=1e-9 * v[i])
    # aircraft.pitch_attitude: alpha_A fixed and C_L,A = cl0 + cl_alpha alpha_A
    cfg = _cfg(pitch_attitude=3.0)
    u, w = stochsep.aircraft_flow(cfg, x, z, 65.0)
    cl, alpha = _trim(65.0, pitch_deg=3.0)
    truth = np.array([_horseshoe_truth(xi, zi, 65.0, cl, alpha) for xi, zi in POINTS])
    np.testing.assert_allclose(np.c_[u, w], truth, rtol=1e-7, atol=1e-9 * 65.0)


def test_the_globals_block_of_the_horseshoe():
    block = flowfield.flow_block(_cfg())
    assert block.shape == (layout.NFB_HORSESHOE,)
    assert block[layout.FB_XW] == XW and block[layout.FB_ZW] == ZW
    assert block[layout.FB_YD] == YD
    assert block[layout.FB_HALF] == pytest.approx(math.pi * SPAN / 8.0, rel=1e-15)
    assert block[layout.FB_RC2] == pytest.approx(RC**2, rel=1e-15)
    assert block[layout.FB_GAMMA] == pytest.approx(S_W / (2.0 * VSPAN), rel=1e-15)
    # appended after the head and a C_m table's entries, which stay as they were
    head = np.arange(layout.NG + 5, dtype=float)
    G = flowfield.with_flow(head, _cfg())
    assert G[layout.G_FLOW] == layout.FLOW_HORSESHOE
    assert G[layout.G_FLOW_AT] == head.size
    np.testing.assert_array_equal(G[head.size :], block)
    keep = [i for i in range(head.size) if i not in (layout.G_FLOW, layout.G_FLOW_AT)]
    np.testing.assert_array_equal(G[keep], head[keep])


# ------------------------------------------------------------------ limits and signs
@pytest.mark.parametrize("v", [50.0, 70.0])
def test_far_aft_on_the_plane_of_symmetry_the_downwash_is_two_line_vortices(v):
    cl, alpha = _trim(v)
    s = np.array([3000.0, 10000.0])  # along the free stream from the quarter chord
    x = XW - s * math.cos(alpha)
    z = ZW + s * math.sin(alpha)
    limit = S_W * cl / (math.pi * VSPAN**2)  # |w| / V
    for rc, factor in ((1e-6, 1.0), (RC, (VSPAN / 2) ** 2 / ((VSPAN / 2) ** 2 + RC**2))):
        cfg = _cfg(door_station=0.0, wing={"core_radius": rc})
        u, w = stochsep.aircraft_flow(cfg, x, z, v)
        # normal to the free stream (sin, cos) alpha_A in aircraft axes: straight down on earth
        np.testing.assert_allclose(w / v, -limit * factor * math.cos(alpha), rtol=1e-3)
        np.testing.assert_allclose(u / v, -limit * factor * math.sin(alpha), rtol=1e-3)
        earth_w = math.sin(alpha) * u + math.cos(alpha) * w
        np.testing.assert_allclose(earth_w / v, -limit * factor, rtol=1e-3)
    # the single horseshoe's far wake is 8 / pi^2 = 0.81 of the elliptic wing's 2 C_L / (pi AR)
    assert limit / (2 * cl / (math.pi * SPAN**2 / S_W)) == pytest.approx(8 / math.pi**2)


def test_downwash_behind_the_wing_between_the_tips_upwash_ahead():
    cfg = _cfg()
    X, Z = np.meshgrid(np.linspace(-40.0, XW - 0.5, 40), np.linspace(-6.0, 6.0, 13))
    for v in (50.0, 80.0):
        _, w = stochsep.aircraft_flow(cfg, X, Z, v)
        assert np.all(w < 0.0)
        X2, Z2 = np.meshgrid(np.linspace(XW + 3.0, XW + 40.0, 20), np.linspace(ZW - 2, ZW + 2, 5))
        _, w = stochsep.aircraft_flow(cfg, X2, Z2, v)
        assert np.all(w > 0.0)
    # outboard of the tip vortex the trailing legs give upwash behind the wing
    G = flowfield.with_flow(np.zeros(layout.NG), cfg)
    G[G[layout.G_FLOW_AT].astype(int) + layout.FB_YD] = 1.3 * math.pi * SPAN / 8.0
    cl, alpha = _trim(60.0)
    x = np.linspace(-40.0, -5.0, 8)
    one = np.ones_like(x)
    _, w = flow_uw(x, 0 * x, 60 * one, cl * one, math.cos(alpha) * one, math.sin(alpha) * one, G)
    assert np.all(w > 0.0)


def test_the_core_keeps_the_flow_finite_on_a_filament():
    cfg = _cfg(door_station=0.0)
    # on the bound vortex itself (x_w, 0, z_w): zero from it by symmetry, finite from the legs
    u, w = stochsep.aircraft_flow(cfg, XW, ZW, 60.0)
    assert np.isfinite(u) and np.isfinite(w) and abs(w) < 60.0
    G = flowfield.with_flow(np.zeros(layout.NG), cfg)
    at = int(G[layout.G_FLOW_AT])
    G[at + layout.FB_YD] = G[at + layout.FB_HALF]  # on the starboard tip's leg
    cl, alpha = _trim(60.0)
    s = np.array([1e-3, 1.0, 10.0])
    x, z = XW - s * math.cos(alpha), ZW + s * math.sin(alpha)
    one = np.ones_like(s)
    u, w = flow_uw(x, z, 60 * one, cl * one, math.cos(alpha) * one, math.sin(alpha) * one, G)
    assert np.all(np.isfinite(u)) and np.all(np.isfinite(w))
    assert np.all(np.hypot(u, w) < 60.0)


def test_the_core_keeps_the_flow_finite_at_a_tip():
    cfg = _cfg(door_station=0.0)
    G = flowfield.with_flow(np.zeros(layout.NG), cfg)
    at = int(G[layout.G_FLOW_AT])
    G[at + layout.FB_YD] = G[at + layout.FB_HALF]  # the door's station through the tip
    cl, alpha = _trim(60.0)
    one = np.ones(1)
    u, w = flow_uw(
        XW * one, ZW * one, 60 * one, cl * one, math.cos(alpha) * one, math.sin(alpha) * one, G
    )
    assert np.isfinite(u[0]) and np.isfinite(w[0])


def test_magnitude_at_the_tail_leading_edge():
    # the estimate: about 4 m/s down at 60 m/s, 4.5 at 50 m/s
    _, w = stochsep.aircraft_flow(_cfg(), -10.0, -0.8, np.array([60.0, 50.0]))
    assert w[0] == pytest.approx(-4.0, abs=0.5)
    assert w[1] == pytest.approx(-4.5, abs=0.5)


# ------------------------------------------------------------------ the table
def _table_config(path):
    return _cfg(model="table", flow_field={"model": "table", "table": str(path)})


def _grid(step):
    return np.arange(-20.0, 2.0 + 1e-9, step), np.arange(-6.0, 2.0 + 1e-9, step)


def test_a_table_sampled_from_the_horseshoe_reproduces_it_within_the_interpolation_error(
    tmp_path,
):
    v = 60.0
    cl, _ = _trim(v)
    hs = _cfg()
    # a third of the way into the cells of the coarse grid along one axis, on its grid lines along
    # the other: two thirds into the fine grid's cells, the same f (1 - f) in the interpolation
    # error of both, so that its ratio is the steps' squared. (Along both at once, the errors
    # of x and z would nearly cancel: f_xx ~ -f_zz in a flow so nearly plane as this one.)
    xc, zc = _grid(0.5)
    ax = [a.ravel() for a in np.meshgrid(xc[:-1] + 0.5 / 3, zc, indexing="ij")]
    az = [a.ravel() for a in np.meshgrid(xc, zc[:-1] + 0.5 / 3, indexing="ij")]
    xp, zp = np.r_[ax[0], az[0]], np.r_[ax[1], az[1]]
    u_h, w_h = stochsep.aircraft_flow(hs, xp, zp, v)
    errors = {}
    for step in (0.5, 0.25):
        x, z = _grid(step)
        table = flowfield.sample_horseshoe_table(hs, x, z, [cl])  # one flight condition
        path = flowfield.write_flow_table(table, tmp_path / f"t{step}.nc")
        u_t, w_t = stochsep.aircraft_flow(_table_config(path), xp, zp, v)
        errors[step] = max(np.abs(u_t - u_h).max(), np.abs(w_t - w_h).max())
        # the bound of bilinear interpolation, (h^2 / 8)(max|f_xx| + max|f_zz|), with the second
        # derivatives by finite differences of the horseshoe on a grid of a quarter of the step
        xf, zf = np.arange(-20.0, 2.0 + 1e-9, step / 4), np.arange(-6.0, 2.0 + 1e-9, step / 4)
        XF, ZF = np.meshgrid(xf, zf, indexing="ij")
        bound = 0.0
        for f in stochsep.aircraft_flow(hs, XF, ZF, v):
            fxx = np.abs(np.diff(f, 2, axis=0)).max() / (step / 4) ** 2
            fzz = np.abs(np.diff(f, 2, axis=1)).max() / (step / 4) ** 2
            bound = max(bound, step**2 / 8 * (fxx + fzz))
        assert errors[step] <= 1.1 * bound, (step, errors[step], bound)
    # second order: halving the step divides the error by about 4
    assert 3.6 < errors[0.5] / errors[0.25] < 4.4, errors
    assert errors[0.5] < 0.01  # m/s, of a downwash of 4 to 6 m/s
    print("ERR", errors)
    # zero outside the box, on every side
    out_x = np.array([-20.01, 2.01, -10.0, -10.0, 30.0])
    out_z = np.array([0.0, 0.0, -6.01, 2.01, 30.0])
    u_o, w_o = stochsep.aircraft_flow(_table_config(tmp_path / "t0.5.nc"), out_x, out_z, v)
    assert np.all(u_o == 0.0) and np.all(w_o == 0.0)
    # on the box's edges the table's own values
    u_e, w_e = stochsep.aircraft_flow(_table_config(tmp_path / "t0.5.nc"), -20.0, 2.0, v)
    t = flowfield.load_flow_table(tmp_path / "t0.5.nc")
    assert float(w_e) == pytest.approx(v * t.w_over_v[0, 0, -1], rel=1e-14)
    assert float(u_e) == pytest.approx(v * t.u_over_v[0, 0, -1], rel=1e-14)


def _linear_table(cl):
    """(u, w)/V bilinear in (x, z) and linear in cl: what the interpolation must reproduce."""
    x = np.array([-20.0, -12.0, -9.5, 0.0, 2.0])
    z = np.array([-6.0, -1.0, 2.0])
    C, X, Z = np.meshgrid(cl, x, z, indexing="ij")
    u = 0.01 + 0.002 * X - 0.003 * Z + 0.0005 * X * Z + C * (0.02 - 0.001 * X + 0.0002 * X * Z)
    w = -0.05 + 0.001 * X + 0.004 * Z - 0.0003 * X * Z + C * (-0.03 + 0.002 * Z - 0.0001 * X * Z)
    return flowfield.FlowTable(x=x, z=z, cl=np.asarray(cl, float), u_over_v=u, w_over_v=w)


def _linear_truth(x, z, cl):
    u = 0.01 + 0.002 * x - 0.003 * z + 0.0005 * x * z + cl * (0.02 - 0.001 * x + 0.0002 * x * z)
    w = -0.05 + 0.001 * x + 0.004 * z - 0.0003 * x * z + cl * (-0.03 + 0.002 * z - 0.0001 * x * z)
    return u, w


def test_the_cl_axis_is_linear_between_flight_conditions_and_clamped_at_the_ends(tmp_path):
    cls = np.array([0.8, 1.1, 1.7])
    table = _linear_table(cls)
    rng = np.random.default_rng(3)
    x, z = rng.uniform(-20.0, 2.0, 50), rng.uniform(-6.0, 2.0, 50)
    # within the cells of each grid line, the table is exact; the trim C_L sweeps the axis
    v = np.linspace(50.0, 80.0, 50)  # C_L,A from 1.83 (clamped to 1.7) to 0.72 (to 0.8)
    cl, _ = _trim(v)
    for path in (tmp_path / "lin.nc", tmp_path / "lin.csv"):
        flowfield.write_flow_table(table, path, digits=17)
        u, w = stochsep.aircraft_flow(_table_config(path), x, z, v)
        tu, tw = _linear_truth(x, z, np.clip(cl, cls[0], cls[-1]))
        np.testing.assert_allclose(u, v * tu, rtol=1e-12, atol=1e-11)
        np.testing.assert_allclose(w, v * tw, rtol=1e-12, atol=1e-11)
    assert cl.max() > cls[-1] and cl.min() < cls[0]  # both clamps were exercised
    # the kernel's block, directly: C_L of 1.25, between the tabulated 1.1 and 1.7
    G = flowfield.with_flow(np.zeros(layout.NG), _table_config(tmp_path / "lin.nc"), table)
    one = np.ones_like(x)
    u, w = flow_uw(x, z, 1.0 * one, 1.25 * one, one, 0 * one, G)
    np.testing.assert_allclose(np.c_[u, w], np.c_[_linear_truth(x, z, 1.25)], rtol=1e-12)


def test_a_table_without_a_cl_axis_is_one_flight_condition(tmp_path):
    t = _linear_table([1.0])
    table = flowfield.FlowTable(
        x=t.x, z=t.z, cl=[np.nan], u_over_v=t.u_over_v[0], w_over_v=t.w_over_v[0]
    )
    assert not table.has_cl_axis
    block = flowfield.flow_block(_cfg(model="none"), table)  # a none model has no block
    assert block.size == 0
    for path in (tmp_path / "one.csv", tmp_path / "one.nc"):
        flowfield.write_flow_table(table, path, digits=17)
        back = flowfield.load_flow_table(path)
        assert not back.has_cl_axis and back.u_over_v.shape == (1, 5, 3)
        x, z = np.array([-15.0, -3.0, 1.0]), np.array([-5.0, 0.5, 1.9])
        u, w = stochsep.aircraft_flow(_table_config(path), x, z, np.array([50.0, 65.0, 80.0]))
        tu, tw = _linear_truth(x, z, 1.0)
        np.testing.assert_allclose(u, [50, 65, 80] * tu, rtol=1e-12)
        np.testing.assert_allclose(w, [50, 65, 80] * tw, rtol=1e-12)
    header = next(line for line in open(tmp_path / "one.csv") if not line.startswith("#"))
    assert header.strip() == "x_m,z_m,u_over_v,w_over_v"


def test_none_is_zero_and_leaves_the_globals_alone(tmp_path):
    cfg = stochsep.load_config(None)
    assert cfg["aircraft"]["flow_field"] == {"model": "none", "table": None}
    u, w = stochsep.aircraft_flow(cfg, np.array([[-10.0, 0.0]]), np.array([[-0.8], [0.0]]), 60.0)
    assert u.shape == w.shape == (2, 2) and not u.any() and not w.any()
    G = np.arange(float(layout.NG))
    assert flowfield.with_flow(G, cfg) is G
    assert flowfield.flow_block(cfg).size == 0
    assert flowfield.flow_model(cfg) == layout.FLOW_NONE
    # a table of zeros: zeros
    t = _linear_table([1.0, 2.0])
    zero = flowfield.FlowTable(
        x=t.x, z=t.z, cl=t.cl, u_over_v=0 * t.u_over_v, w_over_v=0 * t.w_over_v
    )
    path = flowfield.write_flow_table(zero, tmp_path / "zero.csv")
    u, w = stochsep.aircraft_flow(_table_config(path), [-10.0, 0.0], [-0.8, 1.0], [50.0, 80.0])
    assert not u.any() and not w.any()


def test_the_shipped_example_is_the_default_horseshoe():
    from tests.conftest import CONFIG

    path = CONFIG.parent / "flow_table_example.csv"
    assert path.stat().st_size < 300_000
    table = flowfield.load_flow_table(path)
    assert table.x[0] == -20.0 and table.x[-1] == 2.0 and table.z[0] == -6.0 and table.z[-1] == 2
    v = np.linspace(50.0, 80.0, 7)
    for x, z in ((-10.0, -0.8), (-13.5, -0.8), (0.0, 0.0)):
        _, w_h = stochsep.aircraft_flow(_cfg(), x, z, v)
        _, w_t = stochsep.aircraft_flow(_table_config(path), x, z, v)
        np.testing.assert_allclose(w_t, w_h, atol=0.1)  # m/s: bilinear and linear in C_L


def test_a_config_file_names_its_table_relative_to_its_folder(tmp_path):
    flowfield.write_flow_table(_linear_table([1.0, 2.0]), tmp_path / "survey.csv")
    cfg_path = tmp_path / "study.yaml"
    cfg_path.write_text("aircraft:\n  flow_field: {model: table, table: survey.csv}\n")
    cfg = stochsep.load_config(cfg_path)
    assert cfg["aircraft"]["flow_field"]["table"] == str((tmp_path / "survey.csv").resolve())
    u, _ = stochsep.aircraft_flow(cfg_path, -10.0, 0.0, 60.0)
    assert float(u) != 0.0


# ------------------------------------------------------------------ bad input
def _nc(path, *, x=None, z=None, u_units="1", x_units="m", dims=("cl", "x", "z"), value=None):
    t = _linear_table([1.0, 2.0])
    xs = t.x if x is None else np.asarray(x, float)
    zs = t.z if z is None else np.asarray(z, float)
    u = np.zeros((2, xs.size, zs.size)) if value is None else value
    ds = xr.Dataset(
        {
            "u_over_v": (dims, u, {} if u_units is None else {"units": u_units}),
            "w_over_v": (("cl", "x", "z"), np.zeros((2, xs.size, zs.size)), {"units": "1"}),
        },
        coords={
            "cl": ("cl", [1.0, 2.0]),
            "x": ("x", xs, {} if x_units is None else {"units": x_units}),
            "z": ("z", zs, {"units": "m"}),
        },
    )
    ds.to_netcdf(path)
    return path


def _csv(path, rows, header="x_m,z_m,u_over_v,w_over_v"):
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


FULL = [f"{x},{z},0.01,-0.05" for x in (-1.0, 0.0, 1.0) for z in (-1.0, 1.0)]


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda p: _nc(p / "t.nc", x=[-20.0, -10.0, -12.0, 0.0, 2.0]), r"x\[2\] = -12.0 falls"),
        (lambda p: _nc(p / "t.nc", z=[-6.0, -1.0, -1.0]), r"z\[2\] = -1.0 repeats"),
        (lambda p: _nc(p / "t.nc", x=[0.0], z=[0.0, 1.0]), "at least 2 points"),
        (lambda p: _nc(p / "t.nc", x_units="km"), "x has units 'km'"),
        (lambda p: _nc(p / "t.nc", x_units=None), "x has units None"),
        (lambda p: _nc(p / "t.nc", u_units=None), "u_over_v has units None"),
        (lambda p: _nc(p / "t.nc", u_units="m/s"), "u_over_v has units 'm/s'"),
        (
            lambda p: _nc(p / "t.nc", value=np.full((2, 5, 3), np.nan)),
            "u_over_v at cl.0., x = -20.0 m, z = -6.0 m is nan",
        ),
        (
            lambda p: _nc(p / "t.nc", dims=("cl", "x", "q"), value=np.zeros((2, 5, 3))),
            r"variable u_over_v has dims \('cl', 'x', 'q'\)",
        ),
        (lambda p: _csv(p / "t.csv", FULL[:-1]), r"grid point \(x_m = 1.0, z_m = 1.0\) is missing"),
        (lambda p: _csv(p / "t.csv", [*FULL, FULL[2]]), r"\(x_m = 0.0, z_m = -1.0\) is repeated"),
        (lambda p: _csv(p / "t.csv", [*FULL[:-1], "1.0,1.0,nan,0"]), "u_over_v in row 5"),
        (lambda p: _csv(p / "t.csv", [*FULL[:-1], "1.0,1.0,,0"]), "u_over_v in row 5"),
        (lambda p: _csv(p / "t.csv", [f"0.0,{z},0,0" for z in (1, 2)]), "x_m takes 1 value"),
        (lambda p: _csv(p / "t.csv", FULL, header="x,z,u,w"), r"missing \['x_m'"),
        (
            lambda p: _csv(
                p / "t.csv",
                [f"{c},{r}" for c in (1.0, 2.0) for r in FULL[:-1]],
                header="cl,x_m,z_m,u_over_v,w_over_v",
            ),
            r"\(cl = 1.0, x_m = 1.0, z_m = 1.0\) is missing",
        ),
        (lambda p: p / "absent.csv", "file not found"),
    ],
)
def test_a_bad_table_is_refused_naming_the_key(tmp_path, make, needle):
    path = make(tmp_path)
    with pytest.raises(ConfigError, match=needle) as exc:
        flowfield.load_flow_table(path)
    assert f"config key '{KEY}'" in str(exc.value) and str(path) in str(exc.value)
    assert "allowed" in str(exc.value)
    # an engine of another key (a variant's, say) names that one
    with pytest.raises(ConfigError, match=r"config key 'variants\.v\.aircraft\.flow_field\.table'"):
        flowfield.load_flow_table(path, key="variants.v.aircraft.flow_field.table")


def test_a_bad_table_in_memory_is_refused():
    t = _linear_table([1.0, 2.0])
    with pytest.raises(ConfigError, match=r"u_over_v has shape \(2, 4, 3\)"):
        flowfield.FlowTable(x=t.x, z=t.z, cl=t.cl, u_over_v=t.u_over_v[:, 1:], w_over_v=t.w_over_v)
    with pytest.raises(ConfigError, match=r"cl\[1\] = 1.0 falls below"):
        flowfield.FlowTable(x=t.x, z=t.z, cl=[2.0, 1.0], u_over_v=t.u_over_v, w_over_v=t.w_over_v)
    with pytest.raises(ConfigError, match=r"axis x\[2\] is inf"):
        x = t.x.copy()
        x[2] = np.inf
        flowfield.FlowTable(x=x, z=t.z, cl=t.cl, u_over_v=t.u_over_v, w_over_v=t.w_over_v)


@pytest.mark.parametrize(
    ("aircraft", "needle"),
    [
        (
            {"door_station": 15.9},
            r"'aircraft\.door_station': 15\.9 m .* allowed: \[0, 15\.8\d*\) m",
        ),
        ({"door_station": 2.1, "wing": {"span": 5.0}}, r"'aircraft\.door_station': 2\.1 m"),
        ({"wing": {"core_radius": -0.1}}, r"'aircraft\.wing\.core_radius': -0\.1 .* \[0, 10\]"),
        ({"wing": {"span": 0.0}}, r"'aircraft\.wing\.span': 0\.0 .* \(0, 100\]"),
        ({"wing": {"span": 101.0}}, r"'aircraft\.wing\.span': 101\.0 .* \(0, 100\]"),
        ({"wing": {"quarter_chord": [60.0, 3.0]}}, r"'aircraft\.wing\.quarter_chord\[0\]'.*50"),
        ({"wing": {"quarter_chord": [9.0]}}, r"'aircraft\.wing\.quarter_chord'"),
        ({"door_station": -1.0}, r"'aircraft\.door_station': -1\.0 .* \[0, 50\]"),
        ({"flow_field": {"model": "vortex"}}, r"'aircraft\.flow_field\.model'.*'horseshoe'"),
    ],
)
def test_bad_flow_field_keys_are_refused_naming_the_key(aircraft, needle):
    aircraft = {"flow_field": {"model": "horseshoe"}, **aircraft}
    with pytest.raises(ConfigError, match=needle):
        stochsep.load_config({"aircraft": aircraft})


def test_the_door_station_is_checked_with_the_horseshoe_only():
    # the door station enters only the horseshoe: with none or a table a far door loads
    cfg = stochsep.load_config({"aircraft": {"door_station": 30.0}})
    assert cfg["aircraft"]["door_station"] == 30.0
    # inside the tip's core is allowed: the core keeps the flow finite there
    tip = math.pi * SPAN / 8.0
    u, w = stochsep.aircraft_flow(_cfg(door_station=tip - 0.1), -10.0, -0.8, 60.0)
    assert np.isfinite(u) and np.isfinite(w)


def test_a_table_model_needs_an_existing_table():
    with pytest.raises(ConfigError, match=r"'aircraft\.flow_field\.table': null is not allowed"):
        _cfg(model="table")
    with pytest.raises(ConfigError, match=r"'aircraft\.flow_field\.table': file .* does not exist"):
        _table_config("/nonexistent/flow.csv")


def test_bad_points_and_airspeeds_are_input_errors():
    with pytest.raises(stochsep.InputError, match=r"airspeed at index \(1,\) is 0\.0 m/s"):
        stochsep.aircraft_flow(_cfg(), 0.0, 0.0, [60.0, 0.0])
    with pytest.raises(stochsep.InputError, match="x is nan"):
        stochsep.aircraft_flow(_cfg(), math.nan, 0.0, 60.0)
