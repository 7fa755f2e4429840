"""The aircraft in the same gusts: its plunge (``aircraft.gust_response``; theory §4.5).

With ``plunge`` the whole aircraft (door and tail) moves vertically by d(t), its attitude
unchanged, with quasi-steady wing lift on the vertical gust at the wing's quarter chord::

    tau dd' + dd = w_g(x_W(t)),   tau = 2 m_A / (rho S_W V C_L,alpha),
    x_W(t) = V t + x_w cos a_A - z_w sin a_A

The wing flies at V through the frozen field, so in space the lag is a first-order filter of
length ``lag = V tau = 2 m_A / (rho S_W C_L,alpha)`` (m), independent of the airspeed. The
compiled kernel solves it on the gust grid (:mod:`stochsep.core.aircraft`); this module gives
it its per-row numbers:

* :func:`lag_length` the filter's length, :func:`wing_x0` the wing's earth x at release;
* :func:`stationary_start` the joint stationary distribution of the Dryden w filter's state s
  and the plunge rate dd, from the Lyapunov equation of the three-state system (the aircraft has
  flown through this turbulence for a long time): its covariance blocks
  ``P_sy = (I - lag A_w)^-1 P_ss C^T`` and ``P_yy = C P_sy``, so that
  ``dd = K^T s + sigma_c z_a`` with ``K = P_ss^-1 P_sy`` and
  ``sigma_c² = P_yy - P_sy^T K``;
* :func:`plunge_rows` the kernel rows ``P_LAG .. P_XW0`` of a batch.

``plunge`` with ``aircraft.pitch_attitude`` set is allowed: the attitude is then held where
the key puts it (as an autopilot holding pitch would), the plunge moves the aircraft without
turning it, and tau still uses the lift slope C_L,alpha, the lift's response to the gust's
change of the angle of attack.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from stochsep.core import layout
from stochsep.errors import ConfigError
from stochsep.turbulence import LEVELS, _second_order_block, dryden_parameters

__all__ = [
    "GUST_RESPONSES",
    "lag_length",
    "plunge_on",
    "plunge_rate_variance",
    "plunge_rows",
    "stationary_start",
    "wing_x0",
]

#: the values of ``aircraft.gust_response``
GUST_RESPONSES = ("none", "plunge")


def plunge_on(cfg: Mapping[str, Any]) -> bool:
    """Whether the configuration's aircraft plunges in the gusts."""
    return (cfg["aircraft"].get("gust_response") or "none") == "plunge"


def lag_length(
    cfg: Mapping[str, Any], rho: Any, rows: Mapping[str, np.ndarray] | None = None
) -> np.ndarray:
    """The plunge lag's length V tau = 2 m_A / (rho S_W C_L,alpha) (m), per row.

    Parameters
    ----------
    cfg : Mapping
        A loaded configuration (``aircraft.mass``, ``wing_area``, ``cl_alpha``).
    rho : float or ndarray, shape (n,)
        Air density (kg/m^3).
    rows : Mapping, optional
        Per-row values of ``aircraft.*`` keys (dotted names).
    """
    ac = cfg["aircraft"]
    rows = rows or {}

    def key(name: str) -> Any:
        return rows.get(f"aircraft.{name}", ac[name])

    return np.asarray(
        2.0 * key("mass") / (np.asarray(rho, float) * key("wing_area") * key("cl_alpha")),
        dtype=float,
    )


def wing_x0(cfg: Mapping[str, Any], pitch: np.ndarray) -> np.ndarray:
    """The wing quarter chord's earth x at release (m from the door): x_w cos a - z_w sin a.

    Raises
    ------
    ConfigError
        Where it is behind the door (< 0 m): the gust field starts at the door, so the wing's
        past would be outside it; names ``aircraft.wing.quarter_chord``.
    """
    xw, zw = (float(c) for c in cfg["aircraft"]["wing"]["quarter_chord"])
    x0 = xw * np.cos(pitch) - zw * np.sin(pitch)
    if np.any(x0 < 0.0):
        raise ConfigError(
            f"config key 'aircraft.wing.quarter_chord': [{xw:g}, {zw:g}] m puts the wing "
            f"{-float(np.min(x0)):.3g} m behind the door at the aircraft's attitude; allowed "
            "with aircraft.gust_response 'plunge': a quarter chord ahead of the door "
            "(x_w cos a_A - z_w sin a_A >= 0)"
        )
    return np.asarray(x0, dtype=float)


@functools.lru_cache(maxsize=64)
def _w_filter(length_scale: float, sigma: float, spacing: float) -> dict[str, Any]:
    """The Dryden w filter's matrices (:func:`stochsep.turbulence._second_order_block`), cached.

    Every evaluate call with the plunge needs them per level; the release limits' subset
    simulation makes many small calls. The arrays are shared: read them, never write.
    """
    return _second_order_block(float(length_scale), float(sigma), float(spacing))


def stationary_start(
    lag: np.ndarray, length_scale: float, sigma: float, spacing: float = 1.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The plunge rate's stationary start given the w filter's state: (K1, K2, sigma_c).

    Parameters
    ----------
    lag : ndarray, shape (n,)
        The lag's length V tau (m), > 0.
    length_scale, sigma : float
        The Dryden L_w (m) and sigma_w (m/s) of the level.
    spacing : float
        The gust grid step (m; the continuous covariance does not depend on it).

    Returns
    -------
    K1, K2 : ndarray, shape (n,)
        ``E[dd | s] = K1 s1 + K2 s2`` (1).
    sigma_c : ndarray, shape (n,)
        The conditional standard deviation of dd (m/s).
    """
    blk = _w_filter(length_scale, sigma, spacing)
    A, C, Pss = blk["A"], blk["C"], blk["P"]
    lag = np.asarray(lag, dtype=float)
    # (I - lag A)^-1 for the lower-triangular A = [[-a, 0], [a, -a]], a = 1 / (2 L_w), per row
    a = -A[0, 0]
    d = 1.0 + lag * a
    r = Pss @ C  # P_ss C^T (2,)
    y1 = r[0] / d
    y2 = (r[1] + lag * a * y1) / d
    psy = np.stack([y1, y2])  # (2, n)
    pyy = C[0] * y1 + C[1] * y2
    K = np.linalg.solve(Pss, psy) if sigma > 0.0 else np.zeros_like(psy)
    var = np.maximum(pyy - (psy * K).sum(axis=0), 0.0)
    return K[0], K[1], np.sqrt(var)


def plunge_rate_variance(lag: Any, length_scale: float, sigma: float) -> np.ndarray:
    """Var dd (m²/s²) of the stationary plunge rate: ``C P_sy`` of :func:`stationary_start`."""
    blk = _w_filter(length_scale, sigma, 1.0)
    A, C, Pss = blk["A"], blk["C"], blk["P"]
    lag = np.asarray(lag, dtype=float)
    a = -A[0, 0]
    d = 1.0 + lag * a
    r = Pss @ C
    y1 = r[0] / d
    y2 = (r[1] + lag * a * y1) / d
    return np.asarray(C[0] * y1 + C[1] * y2, dtype=float)


def plunge_rows(
    P: np.ndarray,
    cfg: Mapping[str, Any],
    rho: Any,
    rows: Mapping[str, np.ndarray],
    pitch: np.ndarray,
    codes: np.ndarray,
) -> None:
    """Fill the plunge rows ``P_LAG .. P_XW0`` of the kernel's columns P (in place).

    Zeros without ``aircraft.gust_response: plunge`` (the kernel reads none of them then).
    ``codes`` are the rows' turbulence level codes (:data:`stochsep.turbulence.LEVELS`).
    """
    n = P.shape[1]
    P[layout.P_LAG : layout.P_XW0 + 1] = 0.0
    if not plunge_on(cfg):
        return
    turb = cfg["turbulence"]
    lag = np.broadcast_to(lag_length(cfg, rho, rows), (n,))
    P[layout.P_LAG] = lag
    P[layout.P_XW0] = np.broadcast_to(wing_x0(cfg, np.asarray(pitch, float)), (n,))
    for code in np.unique(codes):
        if code == 0:
            continue
        sel = codes == code
        p = dryden_parameters(
            turb["altitude"], LEVELS[int(code)], paper_literal=turb["paper_literal"]
        )
        k1, k2, sc = stationary_start(lag[sel], p["L_w"], p["sigma_w"])
        P[layout.P_PK1, sel] = k1
        P[layout.P_PK2, sel] = k2
        P[layout.P_PL3, sel] = sc
    if not math.isfinite(float(np.sum(P[layout.P_LAG]))):
        raise ConfigError("aircraft.gust_response 'plunge': the lag length is not finite")
