"""Tests of stochsep.aero, each against an independent truth (closed forms, scipy, symmetry)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy.interpolate import CubicSpline, PchipInterpolator

from stochsep.aero import (
    AeroTable,
    body_drag_coefficient,
    cfd_paper_coefficients,
    hoerner_coefficients,
    load_table,
    pchip_pieces,
    sectional_drag_coefficient,
)
from stochsep.errors import ConfigError, InputError

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).resolve().parent / "data"
K, CD0, DCD0 = 1.1, 0.02, 0.24


# ------------------------------------------------------------------------------------------
# Hoerner
# ------------------------------------------------------------------------------------------


def test_hoerner_at_zero_and_ninety() -> None:
    cl, cd = hoerner_coefficients(0.0)
    assert cl == 0.0 and cd == pytest.approx(CD0 + DCD0, abs=1e-15)  # 0.26
    cl, cd = hoerner_coefficients(math.pi / 2)
    assert cl == pytest.approx(0.0, abs=1e-15)
    assert cd == pytest.approx(K + CD0 + DCD0, rel=1e-15)  # 1.36


def test_hoerner_lift_peak() -> None:
    """d/dα (sin²α cos α) = 0 ⇔ tan²α = 2: peak at atan √2 = 54.7356°, C_L = k (2/3)/√3."""
    alpha_peak = math.atan(math.sqrt(2.0))
    assert math.degrees(alpha_peak) == pytest.approx(54.7356, abs=5e-5)
    peak = K * (2.0 / 3.0) / math.sqrt(3.0)
    cl, _ = hoerner_coefficients(alpha_peak)
    assert cl == pytest.approx(peak, rel=1e-14)
    grid = np.linspace(0.0, math.pi / 2, 200001)
    cl_grid, _ = hoerner_coefficients(grid)
    assert np.max(cl_grid) <= peak * (1 + 1e-14)
    assert grid[np.argmax(cl_grid)] == pytest.approx(alpha_peak, abs=2 * (grid[1] - grid[0]))


def test_hoerner_symmetry_for_negative_alpha() -> None:
    """C_L is odd in α and C_D even, for any α (also beyond ±90°)."""
    alpha = np.linspace(-2 * math.pi, 2 * math.pi, 721)
    cl_p, cd_p = hoerner_coefficients(alpha)
    cl_m, cd_m = hoerner_coefficients(-alpha)
    np.testing.assert_allclose(cl_m, -cl_p, rtol=0, atol=1e-15)
    np.testing.assert_allclose(cd_m, cd_p, rtol=0, atol=1e-15)
    assert np.all(cd_p >= CD0 + DCD0 - 1e-15)


def test_hoerner_is_a_normal_force_decomposition() -> None:
    """On [0, 90°]: C_L = C_N cos α and C_D − C_D0 − ΔC_D0 = C_N sin α with C_N = k sin²α."""
    alpha = np.linspace(0.0, math.pi / 2, 91)
    cn = K * np.sin(alpha) ** 2
    cl, cd = hoerner_coefficients(alpha)
    np.testing.assert_allclose(cl, cn * np.cos(alpha), rtol=0, atol=1e-15)
    np.testing.assert_allclose(cd - CD0 - DCD0, cn * np.sin(alpha), rtol=0, atol=1e-15)


def test_hoerner_parameters_and_nan() -> None:
    _cl, cd = hoerner_coefficients(math.pi / 2, k=1.2, cd0=0.0, delta_cd0=0.0)
    assert cd == pytest.approx(1.2)
    with pytest.raises(InputError, match=r"alpha at index \(1,\) is nan"):
        hoerner_coefficients([0.1, np.nan])


def test_cfd_paper_coefficients() -> None:
    cl, cd = cfd_paper_coefficients(np.linspace(-1, 1, 5))
    np.testing.assert_array_equal(cl, 0.0)
    np.testing.assert_array_equal(cd, 1.2)
    assert cfd_paper_coefficients(0.3) == (0.0, 1.2)


# ------------------------------------------------------------------------------------------
# Tables
# ------------------------------------------------------------------------------------------


def _hoerner_table(step_deg: float, lo: float = 0.0, hi: float = 90.0) -> AeroTable:
    alpha_deg = np.arange(lo, hi + step_deg / 2, step_deg)
    cl, cd = hoerner_coefficients(np.deg2rad(alpha_deg))
    return AeroTable(alpha_deg=alpha_deg, cl=cl, cd=cd)


def _hoerner_slopes(alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact dC_L/dα and dC_D/dα on [0, π/2] (rad⁻¹)."""
    s, c = np.sin(alpha), np.cos(alpha)
    return K * (2 * s * c**2 - s**3), 3 * K * s**2 * c


def test_table_reproduces_hoerner_within_interpolation_bound() -> None:
    """PCHIP of a 1° Hoerner table stays within a derived bound at off-grid points.

    On each interval PCHIP is the cubic Hermite interpolant with slopes d_i. Let H be the
    Hermite interpolant with the exact slopes f'_i. Then |H − f| ≤ h⁴ max|f⁗| / 384, and
    p − H = h [φ(s) (d_i − f'_i) + ψ(s) (d_{i+1} − f'_{i+1})] with |φ| + |ψ| = s(1 − s) ≤ 1/4,
    so |p − f| ≤ h⁴ M4 / 384 + (h/4) max|d_i − f'_i|. Here C_L = k (cos α − cos 3α)/4 and
    C_D − const = k (3 sin α − sin 3α)/4, so M4 ≤ 82k/4 and 84k/4.
    """
    table = _hoerner_table(1.0)
    h = math.radians(1.0)
    knots = np.deg2rad(table.alpha_deg)
    dcl_exact, dcd_exact = _hoerner_slopes(knots)
    cl_pieces = PchipInterpolator(knots, table.cl).derivative()(knots)
    cd_pieces = PchipInterpolator(knots, table.cd).derivative()(knots)
    bound_cl = h**4 * (82 * K / 4) / 384 + h / 4 * np.max(np.abs(cl_pieces - dcl_exact))
    bound_cd = h**4 * (84 * K / 4) / 384 + h / 4 * np.max(np.abs(cd_pieces - dcd_exact))
    # The bound is meaningful: far below the coefficients' scale.
    assert bound_cl < 1e-4 and bound_cd < 1e-4

    rng = np.random.default_rng(20240611)
    off_grid = np.concatenate(
        [np.deg2rad(np.arange(0.5, 90.0, 1.0)), rng.uniform(0.0, math.pi / 2, 2000)]
    )
    cl, cd = table.coefficients(off_grid)
    cl_true, cd_true = hoerner_coefficients(off_grid)
    assert np.max(np.abs(cl - cl_true)) <= bound_cl
    assert np.max(np.abs(cd - cd_true)) <= bound_cd
    # And exact at the knots.
    cl_k, cd_k = table.coefficients(knots)
    np.testing.assert_allclose(cl_k, table.cl, rtol=0, atol=1e-15)
    np.testing.assert_allclose(cd_k, table.cd, rtol=0, atol=1e-15)


def test_pchip_does_not_overshoot_a_step() -> None:
    """A monotone step table interpolates monotonically within its data range.

    A natural cubic spline through the same data overshoots (checked, so the test can fail).
    """
    alpha_deg = np.arange(0.0, 91.0, 10.0)
    step = np.where(alpha_deg < 45.0, 0.0, 1.0)
    table = AeroTable(alpha_deg=alpha_deg, cl=step, cd=0.5 + step)
    x = np.deg2rad(np.linspace(0.0, 90.0, 9001))
    cl, cd = table.coefficients(x)
    assert np.all(np.diff(cl) >= 0.0)
    assert cl.min() == 0.0 and cl.max() == 1.0
    assert np.all(cl[x <= math.radians(40.0)] == 0.0)
    assert np.all(cl[x >= math.radians(50.0)] == 1.0)
    np.testing.assert_allclose(cd, 0.5 + cl, rtol=0, atol=1e-15)
    spline = CubicSpline(np.deg2rad(alpha_deg), step, bc_type="natural")(x)
    assert spline.max() > 1.01 and spline.min() < -0.01


def test_pchip_pieces_evaluated_by_hand() -> None:
    table = load_table(DATA / "aero_table.csv")
    breaks, cl_coef, cd_coef = pchip_pieces(table)
    n = table.alpha_deg.size
    assert breaks.shape == (n,) and cl_coef.shape == (4, n - 1) and cd_coef.shape == (4, n - 1)
    np.testing.assert_allclose(breaks, np.deg2rad(table.alpha_deg), rtol=1e-15)

    x = np.concatenate([np.random.default_rng(7).uniform(-math.pi, math.pi, 1000), breaks])
    i = np.clip(np.searchsorted(breaks, x, side="right") - 1, 0, n - 2)
    dx = x - breaks[i]
    by_hand_cl = sum(cl_coef[m, i] * dx ** (3 - m) for m in range(4))
    by_hand_cd = sum(cd_coef[m, i] * dx ** (3 - m) for m in range(4))
    ref_cl = PchipInterpolator(np.deg2rad(table.alpha_deg), table.cl)(x)
    ref_cd = PchipInterpolator(np.deg2rad(table.alpha_deg), table.cd)(x)
    np.testing.assert_allclose(by_hand_cl, ref_cl, rtol=0, atol=1e-13)
    np.testing.assert_allclose(by_hand_cd, ref_cd, rtol=0, atol=1e-13)
    cl, cd = table.coefficients(x)
    np.testing.assert_allclose(cl, by_hand_cl, rtol=0, atol=1e-13)
    np.testing.assert_allclose(cd, by_hand_cd, rtol=0, atol=1e-13)


def _write_csv(path: Path, alpha_deg: np.ndarray, cl: np.ndarray, cd: np.ndarray) -> Path:
    lines = ["# comment line", "alpha_deg, cl, cd"]
    lines += [
        f"{float(a)!r}, {float(lift)!r}, {float(d)!r}"
        for a, lift, d in zip(alpha_deg, cl, cd, strict=True)
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


def _write_nc(
    path: Path, alpha_deg: np.ndarray, cl: np.ndarray, cd: np.ndarray, units: str = "degree"
) -> Path:
    ds = xr.Dataset(
        {"cl": ("alpha", cl), "cd": ("alpha", cd)},
        coords={"alpha": ("alpha", alpha_deg, {"units": units})},
    )
    ds.to_netcdf(path)
    return path


@pytest.mark.parametrize("units", ["degree", "deg", "degrees"])
def test_netcdf_and_csv_give_identical_results(tmp_path: Path, units: str) -> None:
    alpha_deg = np.linspace(-30.0, 120.0, 31)
    cl, cd = hoerner_coefficients(np.deg2rad(alpha_deg))
    from_csv = load_table(_write_csv(tmp_path / "t.csv", alpha_deg, cl, cd))
    # A NetCDF file is recognised by content, not by its extension.
    from_nc = load_table(_write_nc(tmp_path / "t.data", alpha_deg, cl, cd, units))
    for name in ("alpha_deg", "cl", "cd"):
        np.testing.assert_array_equal(getattr(from_csv, name), getattr(from_nc, name))
    x = np.deg2rad(np.linspace(-30.0, 120.0, 777))
    for a, b in zip(from_csv.coefficients(x), from_nc.coefficients(x), strict=True):
        np.testing.assert_array_equal(a, b)


def test_example_tables_load() -> None:
    """The shipped example (Hoerner every 5°, 0–90°) matches Hoerner at its knots."""
    table = load_table(REPO / "config" / "aero_table_example.csv")
    np.testing.assert_array_equal(table.alpha_deg, np.arange(0.0, 91.0, 5.0))
    cl, cd = hoerner_coefficients(np.deg2rad(table.alpha_deg))
    np.testing.assert_allclose(table.cl, cl, rtol=0, atol=5e-7)  # 6 decimals
    np.testing.assert_allclose(table.cd, cd, rtol=0, atol=5e-7)
    assert load_table(DATA / "aero_table.csv").alpha_range_deg == (-180.0, 180.0)


def test_out_of_range_alpha_is_an_error() -> None:
    table = _hoerner_table(5.0)
    with pytest.raises(InputError, match=r"alpha .*-5 degree.*\[0, 90\]"):
        table.coefficients(math.radians(-5.0))
    with pytest.raises(InputError, match=r"alpha at index \(1,\)"):
        table.coefficients([0.1, math.radians(91.0)])
    with pytest.raises(InputError, match="alpha"):
        table.coefficients(np.nan)
    # Round-off at the ends is tolerated.
    assert table.coefficients(np.deg2rad(90.0))[1] == pytest.approx(1.36)


def test_invalid_tables(tmp_path: Path) -> None:
    a = np.array([0.0, 10.0, 20.0])
    good = np.array([0.3, 0.4, 0.5])
    cases = {
        "non_monotone.csv": (np.array([0.0, 20.0, 10.0]), good, good, "strictly increasing"),
        "repeated.csv": (np.array([0.0, 10.0, 10.0]), good, good, "strictly increasing"),
        "nan.csv": (a, np.array([0.1, np.nan, 0.2]), good, "cl in row 1 is nan"),
        "negative_cd.csv": (a, good, np.array([0.3, -0.1, 0.3]), "cd must be >= 0"),
        "wide.csv": (np.array([-190.0, 0.0, 10.0]), good, good, r"\[-180, 180\]"),
        "one_row.csv": (a[:1], good[:1], good[:1], "at least 2"),
    }
    for name, (alpha, cl, cd, message) in cases.items():
        path = _write_csv(tmp_path / name, alpha, cl, cd)
        with pytest.raises(ConfigError, match=rf"aero\.table \({path}\).*{message}"):
            load_table(path)


def test_unreadable_files(tmp_path: Path) -> None:
    garbage = tmp_path / "garbage.bin"
    garbage.write_bytes(bytes(np.random.default_rng(1).integers(0, 256, 4096, dtype=np.uint8)))
    text = tmp_path / "words.csv"
    text.write_text("this is,not a\ntable,at all\n")
    word = tmp_path / "word_value.csv"
    word.write_text("alpha_deg,cl,cd\n0,0.1,0.2\n10,abc,0.3\n")
    truncated_nc = tmp_path / "truncated.nc"
    truncated_nc.write_bytes(b"CDF\x01" + b"\x00" * 10)
    for path in (garbage, text, word, truncated_nc, tmp_path / "missing.csv"):
        with pytest.raises(ConfigError, match=rf"aero\.table \({path}\)"):
            load_table(path)


def test_netcdf_units_and_layout_checked(tmp_path: Path) -> None:
    a = np.array([0.0, 10.0])
    with pytest.raises(ConfigError, match=r"aero\.table.*units 'radian'"):
        load_table(_write_nc(tmp_path / "rad.nc", a, a, a, units="radian"))
    ds = xr.Dataset({"cl": ("alpha", a)}, coords={"alpha": ("alpha", a, {"units": "deg"})})
    ds.to_netcdf(tmp_path / "no_cd.nc")
    with pytest.raises(ConfigError, match=r"aero\.table.*no variable 'cd'"):
        load_table(tmp_path / "no_cd.nc")


def test_table_is_frozen() -> None:
    table = _hoerner_table(10.0)
    with pytest.raises(AttributeError):
        table.cl = np.zeros(10)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        table.cl[0] = 1.0


# ------------------------------------------------------------------------------------------
# Eqs. 14-15
# ------------------------------------------------------------------------------------------

Q, R, P_INF = 1500.0, 0.2, 101325.0


def _circle(n: int, endpoint: bool = False) -> np.ndarray:
    return np.linspace(0.0, 2 * math.pi, n + 1 if endpoint else n, endpoint=endpoint)


@pytest.mark.parametrize("endpoint", [False, True])
@pytest.mark.parametrize("p_ref", [0.0, P_INF])
def test_potential_flow_has_no_drag(endpoint: bool, p_ref: float) -> None:
    """d'Alembert: C_p = 1 − 4 sin²β gives C_d = 0, for gauge and absolute pressure."""
    beta = _circle(360, endpoint)
    p = p_ref + Q * (1.0 - 4.0 * np.sin(beta) ** 2)
    assert abs(sectional_drag_coefficient(beta, p, q=Q, radius=R)) < 1e-12


def test_leeward_suction_closed_form() -> None:
    """C_p = c on π/2 < β < 3π/2, 0 elsewhere: C_d = (c/2) ∫_{π/2}^{3π/2} cos β dβ = −c.

    Suction behind (c < 0) is a positive drag. The integrand is continuous with two kinks
    (slope jump |c|), so the trapezoid error is at most 2 · |c| h² / 8, halved by the 1/2.
    """
    c = -0.8
    n = 4096
    beta = _circle(n)
    cp = np.where((beta > math.pi / 2) & (beta < 3 * math.pi / 2), c, 0.0)
    cd = sectional_drag_coefficient(beta, P_INF + Q * cp, q=Q, radius=R)
    h = 2 * math.pi / n
    assert cd > 0
    assert abs(cd - (-c)) <= abs(c) * h**2 / 8 + 1e-12


def test_cylinder_like_distribution_has_positive_drag() -> None:
    """Potential flow up to separation at β_s = 80°, constant base pressure C_pb = −1.2 behind.

    Closed form: C_d = sin β_s − (4/3) sin³β_s − C_pb sin β_s = 0.8931 (positive). The
    integrand jumps by J = |(1 − 4 sin²β_s − C_pb) cos β_s| at ±β_s, each jump costing at
    most J h / 2 in the trapezoid sum, halved by the 1/2.
    """
    beta_s, cpb = math.radians(80.0), -1.2
    n = 20000
    beta = _circle(n)
    front = (beta <= beta_s) | (beta >= 2 * math.pi - beta_s)
    cp = np.where(front, 1.0 - 4.0 * np.sin(beta) ** 2, cpb)
    s = math.sin(beta_s)
    expected = s - 4.0 / 3.0 * s**3 - cpb * s
    jump = abs((1.0 - 4.0 * s**2 - cpb) * math.cos(beta_s))
    h = 2 * math.pi / n
    cd = sectional_drag_coefficient(beta, Q * cp, q=Q, radius=R)
    assert expected == pytest.approx(0.8931, abs=5e-5)
    assert abs(cd - expected) <= jump * h / 2
    # The paper's (Bertin's) form: β from the leeward point, minus sign; same drag.
    cd_lee = sectional_drag_coefficient(
        beta, Q * np.roll(cp, n // 2), q=Q, radius=R, beta_from="leeward"
    )
    assert cd_lee == pytest.approx(cd, abs=1e-12)


def test_sectional_drag_nonuniform_grid_and_errors() -> None:
    beta = np.sort(np.random.default_rng(3).uniform(0, 2 * math.pi, 5000))
    c = -0.5
    cp = np.where(np.cos(beta) < 0, c, 0.0)
    assert sectional_drag_coefficient(beta, Q * cp, q=Q, radius=R) == pytest.approx(-c, abs=1e-5)
    half = np.linspace(0.0, math.pi, 100)
    with pytest.raises(InputError, match="full circle"):
        sectional_drag_coefficient(half, np.ones(100), q=Q, radius=R)
    with pytest.raises(InputError, match="q is 0"):
        sectional_drag_coefficient(_circle(8), np.ones(8), q=0.0, radius=R)
    with pytest.raises(InputError, match=r"p at index \(2,\) is nan"):
        sectional_drag_coefficient(_circle(8), [1, 1, np.nan, 1, 1, 1, 1, 1], q=Q, radius=R)
    with pytest.raises(InputError, match="strictly increasing"):
        sectional_drag_coefficient(_circle(8)[::-1], np.ones(8), q=Q, radius=R)


def test_body_drag_coefficient() -> None:
    x = np.linspace(0.0, 1.0, 11)
    assert body_drag_coefficient(x, np.full(11, 0.13)) == pytest.approx(0.13, rel=1e-15)
    # Trapezoid is exact for a linear C_d(x) = a + b x: a + b/2.
    assert body_drag_coefficient(x, 0.2 + 0.6 * x) == pytest.approx(0.5, rel=1e-14)
    with pytest.raises(InputError, match=r"x spans \[0\.0, 0\.9"):
        body_drag_coefficient(np.linspace(0.0, 0.9, 5), np.ones(5))
    with pytest.raises(InputError, match="strictly increasing"):
        body_drag_coefficient([0.0, 0.5, 0.5, 1.0], np.ones(4))
