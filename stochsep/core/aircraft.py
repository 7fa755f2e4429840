"""The aircraft's motion: where the door (and with it the tail) is at time t.

The kernel integrates the store's position relative to the door, so the door's path enters
every path through :func:`_door` alone: the earth x of a stage (its gusts) and the rate of the
door-relative position, ``p' = v - v_door``. The tail is fixed relative to the door (the
aircraft's attitude is constant), so the clearance check and the end test need nothing more.
Today the aircraft flies straight and level at its airspeed: the door is at (V t, 0).
"""

from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def _door(t, V):
    """The door's earth position (m) and velocity (m/s) at t (s): (V t, 0) and (V, 0).

    Returns x, z, vx, vz.
    """
    return V * t, 0.0, V, 0.0
