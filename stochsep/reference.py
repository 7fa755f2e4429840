"""An independent, slow reference solver (scipy ``solve_ivp``) for tests and benchmarks.

It shares no code with the compiled kernel: the equations of theory §4.1 and the clearance of
theory §6.2 are written out again here, integrated by an adaptive scipy method, and the closest
approach is found on the solver's dense output. The gusts and the aircraft's flow field (theory
§4.4) enter as given functions of the position; the aircraft's plunge (theory §4.5) as two more
states, the door's height change and rate, driven by the given gust at the wing.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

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
    flow: Callable[[float, float], tuple[float, float]] | None = None,
    gust: Callable[[float], tuple[float, float]] | None = None,
    plunge: tuple[float, float, float] | None = None,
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
    flow : callable, optional
        The aircraft's flow field (theory §4.4): ``flow(x_A, z_A)`` gives its velocity (u, w)
        (m/s, aircraft axes) at a point (m from the door, aircraft axes); the store's relative
        wind is then taken against it. None: the free stream.
    gust : callable, optional
        The frozen gust field: ``gust(x_E)`` gives (u_g, w_g) (m/s) at earth x (m; the door is
        at x = V t). None: calm air.
    plunge : (float, float, float), optional
        The aircraft's plunge (theory §4.5): (tau (s), the wing's earth x at release (m), the
        plunge rate at release (m/s)); with it the door moves by d(t), tau d'' + d' =
        w_g(x_wing), and the store leaves it with the aircraft's vertical velocity. Needs
        ``gust``.

    Returns
    -------
    ReferenceResult
    """
    V = airspeed
    k = rho * length * diameter / (2.0 * mass)
    R = 0.5 * math.hypot(length, diameter)
    air = None if flow is None else _earth_air(flow, pitch)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        ux = uz = 0.0
        if air is not None:
            ux, uz = air(y[0], y[1])
        if gust is not None:
            ug, wg = gust(y[0] + V * t)
            ux, uz = ux + ug, uz + wg
        if air is None and gust is None:
            return _translation(y[2], y[3], V, k, cl, cd, g)
        d = _translation(y[2] - ux, y[3] - uz, V, k, cl, cd, g)
        if plunge is None:
            return [y[2] - V, y[3], d[2], d[3]]
        tau, xw0, _vd0 = plunge
        _u, ww = gust(xw0 + V * t)  # type: ignore[misc]
        return [y[2] - V, y[3] - y[5], d[2], d[3], y[5], (ww - y[5]) / tau]

    y0 = [0.0, 0.0, V, 0.0]
    if plunge is not None:
        y0 = [0.0, 0.0, V, plunge[2], 0.0, plunge[2]]
    return _closest(
        rhs,
        y0,
        R,
        thickness,
        pitch,
        leading_edge,
        trailing_edge,
        t_max,
        method,
        rtol,
        atol,
    )


def release_inputs(
    cfg: Mapping[str, Any],
    *,
    mass: float,
    length: float,
    diameter: float,
    airspeed: float,
    alpha_deg: float,
) -> dict[str, Any]:
    """The keyword arguments of :func:`reference_trajectory` for one held-angle release of a config.

    Hoerner's coefficients at the angle of attack (``aero.k``, ``cd0``, ``delta_cd0``), the
    density (``atmosphere.density``, a number), the aircraft's level-flight attitude
    (:func:`stochsep.engine.aircraft_pitch`) and the tail from ``cfg``; the flow, the gusts
    and the plunge are the caller's to add.
    """
    from stochsep.aero import hoerner_coefficients

    aero = cfg["aero"]
    cl, cd = hoerner_coefficients(
        math.radians(alpha_deg), k=aero["k"], cd0=aero["cd0"], delta_cd0=aero["delta_cd0"]
    )
    return dict(
        mass=mass,
        length=length,
        diameter=diameter,
        airspeed=airspeed,
        alpha_deg=alpha_deg,
        cl=float(cl),
        cd=float(cd),
        **_aircraft_inputs(cfg, airspeed),
    )


def _aircraft_inputs(cfg: Mapping[str, Any], airspeed: float) -> dict[str, Any]:
    """The density, the aircraft's level-flight attitude and the tail of a config (reference kwargs)."""
    from stochsep.engine import aircraft_pitch

    rho = float(cfg["atmosphere"]["density"])
    tail = cfg["aircraft"]["tail"]
    return dict(
        rho=rho,
        pitch=float(aircraft_pitch(np.asarray([airspeed]), cfg, rho)[0]),
        leading_edge=tuple(tail["leading_edge"]),
        trailing_edge=tuple(tail["trailing_edge"]),
        thickness=float(tail["thickness"]),
    )


def _earth_air(
    flow: Callable[[float, float], tuple[float, float]], pitch: float
) -> Callable[[float, float], tuple[float, float]]:
    """The aircraft's flow as the air's velocity (earth axes) at a door-relative earth position.

    ``flow(x_A, z_A)`` gives it in aircraft axes: the point is turned into them by ``pitch``
    (rad), the velocity turned back (theory §4.4).
    """
    c, s = math.cos(pitch), math.sin(pitch)

    def air(x: float, z: float) -> tuple[float, float]:
        u, w = flow(c * x + s * z, c * z - s * x)
        return c * u - s * w, s * u + c * w

    return air


def _translation(
    vx: float, vz: float, V: float, k: float, cl: float, cd: float, g: float
) -> list[float]:
    """Theory §4.1 in calm air: (p_x', p_z', v_x', v_z') of the door-relative state (SI units).

    ``k`` is rho S / (2 m) (1/m); ``cl``, ``cd`` the coefficients at the current angle of attack.
    """
    wn = math.hypot(vx, vz)
    return [vx - V, vz, k * wn * (-cd * vx - cl * vz), k * wn * (-cd * vz + cl * vx) - g]


def _closest(
    rhs: Any,
    y0: list[float],
    R: float,
    thickness: float,
    pitch: float,
    leading_edge: tuple[float, float],
    trailing_edge: tuple[float, float],
    t_max: float,
    method: str,
    rtol: float,
    atol: float,
) -> ReferenceResult:
    """Integrate ``rhs`` (state x, z, vx, vz, ... door-relative) and find the closest approach."""
    c, s = math.cos(pitch), math.sin(pitch)
    rot = np.array([[c, -s], [s, c]])
    a = rot @ np.asarray(leading_edge, float)
    b = rot @ np.asarray(trailing_edge, float)
    x_lim = trailing_edge[0] - R - 1.0

    def aft(_t: float, y: np.ndarray) -> float:
        return c * y[0] + s * y[1] - x_lim

    aft.terminal = True  # type: ignore[attr-defined]
    aft.direction = -1  # type: ignore[attr-defined]
    sol = solve_ivp(
        rhs,
        (0.0, t_max),
        y0,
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


@dataclass(frozen=True)
class FreeEquations:
    """Theory §4.2 for one calm release with the attitude free, as plain Python callables.

    The state is ``y = (x, z, v_x, v_z, theta, q)``: door-relative position (m), earth-frame
    velocity (m/s), attitude of the store's axis above the horizon (rad) and pitch rate (rad/s).
    """

    #: ``rhs(t, y)``: dy/dt (SI units), as :func:`scipy.integrate.solve_ivp` takes it
    rhs: Callable[[float, np.ndarray], list[float]]
    #: the state at release, shape (6,)
    y0: list[float]
    #: ``alpha(y)``: the angle of attack theta - gamma_w (rad) of a state
    alpha: Callable[[np.ndarray], float]


def free_equations(
    *,
    mass: float,
    length: float,
    diameter: float,
    airspeed: float,
    theta_deg: float,
    rho: float,
    k: float,
    cd0: float,
    added_mass_difference: float,
    munk_factor: float,
    cg_offset: float = 0.0,
    pitch_damping: float | None = None,
    inertia: float | None = None,
    pitch_rate_deg: float = 0.0,
    cm_table: Callable[[float], float] | None = None,
    g: float = 9.80665,
    air: Callable[[float, float], tuple[float, float]] | None = None,
    gust: Callable[[float], tuple[float, float]] | None = None,
    plunge: tuple[float, float, float] | None = None,
) -> FreeEquations:
    """The equations of one release with the store's attitude free (theory §4.2), calm air.

    Written out again from theory §4.2: Hoerner's coefficients at alpha = theta - atan2(vz, vx),
    ``I q' = rho/2 |w|^2 S L (C_m + C_mq q L / (2 |w|))`` with ``C_m = -C_N cg_offset / L +
    munk_factor (k2 - k1) Vol sin(2 alpha) / (S L)``, ``Vol = pi D^2 L / 4``, ``S = L D`` and, by
    default, the strip-theory damping ``C_mq = -k |sin alpha| (1 + 12 (cg_offset / L)^2) / 3``.

    Parameters
    ----------
    mass, length, diameter : float
        Store mass (kg), length (m) and diameter (m).
    airspeed : float
        Aircraft true airspeed (m/s): the store's initial earth-frame velocity (V, 0).
    theta_deg : float
        Initial attitude of the store's axis above the horizon (degree).
    rho : float
        Air density (kg/m^3).
    k, cd0 : float
        Hoerner's crossflow coefficient and the zero-incidence drag with end effects (1).
    added_mass_difference : float
        k2 - k1 of the store's equivalent spheroid (1).
    munk_factor, cg_offset, pitch_damping, inertia, pitch_rate_deg
        As the config keys ``aero.moment.*`` and ``release.pitch_rate`` (1, m, 1 or None,
        kg m^2 or None, degree/s).
    cm_table : callable or None
        A tabulated static moment C_m(alpha) (alpha in rad, wrapped to [-pi, pi]) that replaces
        the Munk couple and the normal-force arm, as ``aero.moment.table``.
    g : float
        Gravity (m/s^2).
    air : callable or None
        The air's velocity (m/s, earth axes) at a door-relative earth position (m),
        ``air(x, z)``: the aircraft's flow field (theory §4.4); the relative wind, the angle
        of attack and the moment are then taken against it. None: calm air.
    gust, plunge : optional
        The frozen gust field ``gust(x_E)`` and the aircraft's plunge (tau, the wing's earth
        x at release, its rate at release), as :func:`reference_trajectory`'s; with the plunge
        the state has two more entries, the door's d and d'.

    Returns
    -------
    FreeEquations
    """
    V = airspeed
    L, D = length, diameter
    S = L * D
    kk = rho * S / (2.0 * mass)
    I_yy = mass * (L * L / 12.0 + D * D / 16.0) if inertia is None else inertia
    km = rho * S * L / (2.0 * I_yy)
    vol = math.pi * D * D * L / 4.0
    munk = munk_factor * added_mass_difference * vol / (S * L)
    d = cg_offset / L

    def alpha(y: np.ndarray) -> float:
        return float(y[4] - math.atan2(y[3], y[2]))

    def rhs(t: float, y: np.ndarray) -> list[float]:
        vx, vz, q = y[2], y[3], y[5]
        if air is not None:
            ux, uz = air(y[0], y[1])
            vx, vz = vx - ux, vz - uz  # (the relative wind)
        if gust is not None:
            ug, wg = gust(y[0] + V * t)
            vx, vz = vx - ug, vz - wg
        wn = math.hypot(vx, vz)
        al = float(y[4] - math.atan2(vz, vx))
        sa, ca = math.sin(al), math.cos(al)
        cl = k * sa * abs(sa) * ca
        cd = k * abs(sa) ** 3 + cd0
        cn = cl * ca + cd * sa
        if cm_table is None:
            cm = -cn * d + munk * math.sin(2.0 * al)
        else:
            cm = float(cm_table(math.atan2(sa, ca)))
        cmq = -k * abs(sa) * (1.0 + 12.0 * d * d) / 3.0 if pitch_damping is None else pitch_damping
        qd = km * wn * wn * (cm + cmq * q * L / (2.0 * wn))
        acc = _translation(vx, vz, V, kk, cl, cd, g)
        if plunge is None:
            return [y[2] - V, y[3], acc[2], acc[3], q, qd]
        tau, xw0, _vd0 = plunge
        _u, ww = gust(xw0 + V * t)  # type: ignore[misc]
        return [y[2] - V, y[3] - y[7], acc[2], acc[3], q, qd, y[7], (ww - y[7]) / tau]

    y0 = [0.0, 0.0, V, 0.0, math.radians(theta_deg), math.radians(pitch_rate_deg)]
    if plunge is not None:
        y0 = [0.0, 0.0, V, plunge[2], y0[4], y0[5], 0.0, plunge[2]]
    return FreeEquations(rhs, y0, alpha)


def reference_free_trajectory(
    *,
    pitch: float,
    leading_edge: tuple[float, float],
    trailing_edge: tuple[float, float],
    thickness: float,
    t_max: float = 5.0,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-10,
    flow: Callable[[float, float], tuple[float, float]] | None = None,
    **release: Any,
) -> ReferenceResult:
    """One release with the store's attitude free (theory §4.2), integrated by scipy.

    Parameters
    ----------
    pitch, leading_edge, trailing_edge, thickness, t_max, method, rtol, atol, flow
        As :func:`reference_trajectory` (``flow`` in aircraft axes, turned by ``pitch``).
    **release
        The keyword arguments of :func:`free_equations` (the store, the release and the
        moment).

    Returns
    -------
    ReferenceResult
    """
    if flow is not None:
        release = {**release, "air": _earth_air(flow, pitch)}
    eq = free_equations(**release)
    R = 0.5 * math.hypot(release["length"], release["diameter"])
    return _closest(
        eq.rhs, eq.y0, R, thickness, pitch, leading_edge, trailing_edge, t_max, method, rtol, atol
    )


def free_release_inputs(
    cfg: Mapping[str, Any],
    *,
    mass: float,
    length: float,
    diameter: float,
    airspeed: float,
    alpha_deg: float,
    munk_factor: float | None = None,
    cg_offset: float | None = None,
    pitch_rate_deg: float | None = None,
    cm_table: Callable[[float], float] | None = None,
) -> dict[str, Any]:
    """The keyword arguments of :func:`reference_free_trajectory` for one release of a config.

    The aircraft's tail, the density (``atmosphere.density``, a number), Hoerner's k and cd0 +
    delta_cd0, the pitch damping and inertia come from ``cfg``; the Munk factor, CG offset and
    initial pitch rate from ``cfg`` unless given. The aircraft's attitude is
    :func:`stochsep.engine.aircraft_pitch` and k2 - k1 Lamb's
    (:func:`stochsep.engine.spheroid_added_mass`), both checked against closed forms on their
    own.
    """
    from stochsep.engine import spheroid_added_mass

    aero = cfg["aero"]
    mom = aero["moment"]
    k1, k2 = spheroid_added_mass(length / diameter)
    return dict(
        mass=mass,
        length=length,
        diameter=diameter,
        airspeed=airspeed,
        theta_deg=alpha_deg,
        **_aircraft_inputs(cfg, airspeed),
        k=float(aero["k"]),
        cd0=float(aero["cd0"] + aero["delta_cd0"]),
        added_mass_difference=float(k2 - k1),
        munk_factor=mom["munk_factor"] if munk_factor is None else munk_factor,
        cg_offset=mom["cg_offset"] if cg_offset is None else cg_offset,
        pitch_damping=mom["pitch_damping"],
        inertia=mom["inertia"],
        pitch_rate_deg=cfg["release"]["pitch_rate"] if pitch_rate_deg is None else pitch_rate_deg,
        cm_table=cm_table,
    )


def reference_free_release(cfg: Mapping[str, Any], **release: Any) -> ReferenceResult:
    """:func:`reference_free_trajectory` for one release of a loaded config (calm air).

    ``release`` holds the keyword arguments of :func:`free_release_inputs` (the store, the
    release and, optionally, the moment's inputs and a C_m table).
    """
    return reference_free_trajectory(**free_release_inputs(cfg, **release))


def free_releases_inputs(
    cfg: Mapping[str, Any], samples: Any, cm_table: Callable[[float], float] | None = None
) -> list[dict[str, Any]]:
    """:func:`free_release_inputs` for every calm release of a samples Dataset, in row order.

    ``samples`` holds ``mass``, ``length``, ``diameter``, ``airspeed``, ``alpha`` and optionally
    the per-sample ``aero.moment.munk_factor``, ``aero.moment.cg_offset`` and
    ``release.pitch_rate`` (as :func:`stochsep.evaluate` takes them).
    """
    n = samples.sizes["sample"]

    def col(name: str) -> np.ndarray | None:
        return samples[name].values if name in samples else None

    f_m, cg, q0 = (
        col(k) for k in ("aero.moment.munk_factor", "aero.moment.cg_offset", "release.pitch_rate")
    )
    m, L, D, V, A = (samples[k].values for k in ("mass", "length", "diameter", "airspeed", "alpha"))
    return [
        free_release_inputs(
            cfg,
            mass=float(m[i]),
            length=float(L[i]),
            diameter=float(D[i]),
            airspeed=float(V[i]),
            alpha_deg=float(A[i]),
            munk_factor=None if f_m is None else float(f_m[i]),
            cg_offset=None if cg is None else float(cg[i]),
            pitch_rate_deg=None if q0 is None else float(q0[i]),
            cm_table=cm_table,
        )
        for i in range(n)
    ]


def reference_free_clearances(
    cfg: Mapping[str, Any], samples: Any, cm_table: Callable[[float], float] | None = None
) -> np.ndarray:
    """Minimum clearance (m) of every calm release of a samples Dataset (:func:`reference_free_release`).

    ``samples`` is as for :func:`free_releases_inputs`. Returns shape (n,).
    """
    return np.array(
        [
            reference_free_trajectory(**kw).min_clearance
            for kw in free_releases_inputs(cfg, samples, cm_table)
        ]
    )
