"""The aircraft's level-flight trim and its flyable envelope (theory §2.2, §2.3).

One equation for every stage that needs the trim: the engine (one trim per trajectory, with
the per-row ``aircraft.*`` and density values), the release-limit stage (an airspeed axis) and
the envelope integrals (which keep only the flyable airspeeds).

* Level flight, lift = weight (theory §2.2): ``C_L = m_A g / (½ ρ V² S_W)`` and, on the linear
  lift curve, ``α_A = (C_L − C_L0) / C_Lα``, or the fixed ``aircraft.pitch_attitude``.
* The flyable envelope (theory §2.3): the airspeeds at which ``C_L <= C_L,max / k²``, with
  ``C_L,max = aircraft.cl_max`` and ``k = aircraft.stall_margin`` the operators' factor on the
  stall speed (``V >= k V_stall`` ⇔ ``C_L <= C_L,max / k²``, since C_L ∝ 1 / V² at a given
  weight). A trajectory is computed whether its aircraft can fly or not; it is only marked.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from stochsep.atmosphere import G0

__all__ = ["FLYABLE_KEYS", "Trim", "cl_limit", "level_flight"]

#: The per-row config keys that move the flyable limit (beside those of the trim itself).
FLYABLE_KEYS = ("aircraft.cl_max", "aircraft.stall_margin")


@dataclass(frozen=True)
class Trim:
    """The level-flight trim of n rows (each an airspeed and an aircraft).

    Attributes
    ----------
    cl : ndarray, shape (n,)
        Trim lift coefficient ``m_A g / (½ ρ V² S_W)`` (1).
    pitch : ndarray, shape (n,)
        Aircraft pitch attitude α_A (rad): the trim, or ``aircraft.pitch_attitude``.
    limit : ndarray, shape (n,) or ()
        The largest flyable trim lift coefficient ``cl_max / stall_margin²`` (1).
    flyable : ndarray of bool, shape (n,)
        ``cl <= limit``.
    """

    cl: np.ndarray
    pitch: np.ndarray
    limit: np.ndarray
    flyable: np.ndarray


def cl_limit(cl_max: Any, stall_margin: Any = 1.0) -> np.ndarray:
    """The largest flyable trim lift coefficient, ``cl_max / stall_margin²`` (1).

    Flying at ``k`` times the stall speed ``V_stall`` (where ``C_L = cl_max``) is flying at
    ``C_L = cl_max / k²``. ``stall_margin = 1`` returns ``cl_max`` itself (no rounding).
    """
    cl_max = np.asarray(cl_max, dtype=float)
    k = np.asarray(stall_margin, dtype=float)
    if k.ndim == 0 and float(k) == 1.0:
        return cl_max
    return np.asarray(cl_max / k**2, dtype=float)


def level_flight(
    airspeed: np.ndarray,
    cfg: Mapping[str, Any],
    rho: Any,
    rows: Mapping[str, np.ndarray] | None = None,
) -> Trim:
    """The level-flight trim and flyability of each row (theory §2.2, §2.3).

    Parameters
    ----------
    airspeed : ndarray, shape (n,)
        True airspeed V (m/s).
    cfg : Mapping
        A loaded configuration (uses the ``aircraft`` section).
    rho : float or ndarray, shape (n,)
        Air density (kg/m^3).
    rows : Mapping, optional
        Per-row values of ``aircraft.*`` keys (dotted names, arrays of shape (n,)); the
        config's value for a key not given.

    Returns
    -------
    Trim
        ``cl`` (1), ``pitch`` (rad), ``limit`` (1) and ``flyable`` per row.
    """
    v = np.asarray(airspeed, dtype=float)
    ac = cfg["aircraft"]
    rows = rows or {}

    def key(name: str) -> Any:
        return rows.get(f"aircraft.{name}", ac[name])

    # (an airspeed so small or so large that V^2 under- or overflows gives C_L = inf or 0: the
    # row is then marked unflyable or computed as it stands, without a floating-point warning)
    with np.errstate(divide="ignore", over="ignore", under="ignore"):
        cl = np.asarray(key("mass") * G0 / (0.5 * rho * v**2 * key("wing_area")), dtype=float)
    if ac.get("pitch_attitude") is not None:
        pitch = np.full_like(v, math.radians(ac["pitch_attitude"]))
    else:
        pitch = np.asarray((cl - key("cl0")) / key("cl_alpha"), dtype=float)
    limit = cl_limit(key("cl_max"), key("stall_margin"))
    return Trim(cl=cl, pitch=pitch, limit=limit, flyable=np.asarray(cl <= limit))


def aircraft_cl(
    trim: Trim, cfg: Mapping[str, Any], rows: Mapping[str, np.ndarray] | None = None
) -> np.ndarray:
    """The aircraft's lift coefficient C_L,A (1) at its attitude, which scales its flow field.

    In level flight the trim's ``cl`` (m g / (q S_W)); with ``aircraft.pitch_attitude`` set,
    the lift at that attitude, C_L0 + C_L,alpha alpha_A (theory §4.4), whatever the weight.

    Parameters
    ----------
    trim : Trim
        :func:`level_flight`'s result, shape (n,).
    cfg : Mapping
        A loaded configuration.
    rows : Mapping, optional
        Per-row values of ``aircraft.*`` keys, as :func:`level_flight`'s.
    """
    ac = cfg["aircraft"]
    if ac.get("pitch_attitude") is None:
        return np.asarray(trim.cl, dtype=float)
    rows = rows or {}
    cl0 = rows.get("aircraft.cl0", ac["cl0"])
    cla = rows.get("aircraft.cl_alpha", ac["cl_alpha"])
    return np.asarray(cl0 + cla * trim.pitch, dtype=float) * np.ones_like(trim.cl)
