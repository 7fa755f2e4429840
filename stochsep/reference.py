"""An independent, slow reference solver (scipy ``solve_ivp``) for tests and benchmarks.

It shares no code with the compiled kernel: the equations of MODEL.md §5 and the clearance of
§7 are written out again here, integrated by an adaptive scipy method, and the closest approach
is found on the solver's dense output. Turbulence is not modelled here (no gusts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar


@dataclass(frozen=True)
class ReferenceResult:
    """Outputs of one reference trajectory (units as in :func:`stochsep.evaluate`)."""

    impact: bool
    min_clearance: float
    t_closest: float
    t_end: float
    nfev: int


def _point_segment(px: np.ndarray, pz: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    e = b - a
    u = np.clip(((px - a[0]) * e[0] + (pz - a[1]) * e[1]) / float(e @ e), 0.0, 1.0)
    return np.hypot(px - a[0] - u * e[0], pz - a[1] - u * e[1])


def reference_trajectory(
    *,
    mass: float,
    length: float,
    diameter: float,
    airspeed: float,
    alpha_deg: float,
    cl: float,
    cd: float,
    rho: float,
    pitch: float,
    leading_edge: tuple[float, float],
    trailing_edge: tuple[float, float],
    thickness: float,
    t_max: float = 5.0,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-10,
    g: float = 9.80665,
) -> ReferenceResult:
    """Integrate one store release with scipy and return its closest approach to the tail.

    Parameters
    ----------
    mass, length, diameter : float
        Store mass (kg), length (m) and diameter (m).
    airspeed : float
        Aircraft true airspeed (m/s).
    alpha_deg : float
        Store angle of attack (degree), held constant (only for the record: ``cl``, ``cd``).
    cl, cd : float
        Lift and drag coefficients at that angle (1), planform area.
    rho : float
        Air density (kg/m^3).
    pitch : float
        Aircraft pitch attitude (rad).
    leading_edge, trailing_edge : (float, float)
        Tail chord ends, aircraft axes from the door (m).
    thickness : float
        Tail thickness (m).
    t_max : float
        Latest end time (s).
    method, rtol, atol : str, float, float
        ``solve_ivp`` settings.

    Returns
    -------
    ReferenceResult
    """
    V = airspeed
    k = rho * length * diameter / (2.0 * mass)
    R = 0.5 * math.hypot(length, diameter)
    c, s = math.cos(pitch), math.sin(pitch)
    rot = np.array([[c, -s], [s, c]])
    a = rot @ np.asarray(leading_edge, float)
    b = rot @ np.asarray(trailing_edge, float)
    x_lim = trailing_edge[0] - R - 1.0

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        vx, vz = y[2], y[3]
        wn = math.hypot(vx, vz)
        return [vx - V, vz, k * wn * (-cd * vx - cl * vz), k * wn * (-cd * vz + cl * vx) - g]

    def aft(_t: float, y: np.ndarray) -> float:
        return c * y[0] + s * y[1] - x_lim

    aft.terminal = True  # type: ignore[attr-defined]
    aft.direction = -1  # type: ignore[attr-defined]
    sol = solve_ivp(
        rhs,
        (0.0, t_max),
        [0.0, 0.0, V, 0.0],
        method=method,
        rtol=rtol,
        atol=atol,
        events=aft,
        dense_output=True,
    )
    t_end = float(sol.t[-1])

    def dist(t: float) -> float:
        y = sol.sol(t)
        return float(_point_segment(y[0], y[1], a, b))

    ts = np.linspace(0.0, t_end, max(200, int(t_end / 0.002)))
    y = sol.sol(ts)
    ds = _point_segment(y[0], y[1], a, b)
    j = int(np.argmin(ds))
    best, tbest = ds[j], ts[j]
    lo, hi = ts[max(j - 1, 0)], ts[min(j + 1, ts.size - 1)]
    if hi > lo:
        r = minimize_scalar(dist, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        if r.fun < best:
            best, tbest = float(r.fun), float(r.x)
    clearance = best - R - 0.5 * thickness
    return ReferenceResult(clearance <= 0.0, float(clearance), float(tbest), t_end, int(sol.nfev))
