"""Clearance: the distance to the tail chord and its minimum inside a step (theory §6.2).

The tail chord is a segment in the door-relative frame (the aircraft flies straight at
constant attitude). Between two steps the store's relative path is the cubic Hermite
interpolant of (p, p') at the step's ends (:func:`_hermite`); where the distance has an
interior minimum in the step (its slope changes sign from negative to positive) it is found
by a safeguarded Newton iteration (:func:`_refine`). Every path (the reference kernel and the
lane variants) calls these functions.

Two records travel together through them: ``tail`` = (ax, az, ex, ez, iee), the chord as the
segment a + [0, 1] e in the door-relative frame (m) with ``iee = 1 / |e|^2`` (1/m^2); and
``path`` = (h, p0x, p0z, q0x, q0z, p1x, p1z, q1x, q1z), a step of h seconds with the position
(m) and rate (m/s) at its ends.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def _seg_d2(px, pz, tail):
    """Squared distance from point p to the tail chord a + [0, 1] e, and a vector from it to p.

    The vector is the (unnormalised) one from the segment's nearest point to p (zero when the
    distance is zero).

    ``iee`` is 1 / |e|^2. Only the sign of the vector's dot products is used (the direction in
    which the distance changes), so it needs no normalisation, and minima of the squared distance
    are minima of the distance: the hot loop needs no sqrt and no division here.
    """
    ax, az, ex, ez, iee = tail
    u = ((px - ax) * ex + (pz - az) * ez) * iee
    if u < 0.0:
        u = 0.0
    elif u > 1.0:
        u = 1.0
    dx = px - (ax + u * ex)
    dz = pz - (az + u * ez)
    d2 = dx * dx + dz * dz
    if d2 > 0.0:
        return d2, dx, dz
    return 0.0, 0.0, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _hermite(s, path):
    """Cubic Hermite position and its s-derivative at s in [0, 1] over the step ``path``."""
    h, p0x, p0z, q0x, q0z, p1x, p1z, q1x, q1z = path
    s2 = s * s
    s3 = s2 * s
    h00 = 2.0 * s3 - 3.0 * s2 + 1.0
    h10 = (s3 - 2.0 * s2 + s) * h
    h01 = -2.0 * s3 + 3.0 * s2
    h11 = (s3 - s2) * h
    d00 = 6.0 * s2 - 6.0 * s
    d10 = (3.0 * s2 - 4.0 * s + 1.0) * h
    d11 = (3.0 * s2 - 2.0 * s) * h
    x = h00 * p0x + h10 * q0x + h01 * p1x + h11 * q1x
    z = h00 * p0z + h10 * q0z + h01 * p1z + h11 * q1z
    dx = d00 * p0x + d10 * q0x - d00 * p1x + d11 * q1x
    dz = d00 * p0z + d10 * q0z - d00 * p1z + d11 * q1z
    return x, z, dx, dz


@njit(cache=True, inline="always", error_model="numpy")
def _hermite1(s, h, y0, d0, y1, d1):
    """Cubic Hermite of a scalar at s in [0, 1] from its values and rates at a step's ends.

    In the form y0 + (3 s^2 - 2 s^3)(y1 - y0) + ..., which is y0 exactly when the scalar does
    not move (y1 = y0, no rates): an attitude held stays its value.
    """
    s2 = s * s
    s3 = s2 * s
    return y0 + (
        (3.0 * s2 - 2.0 * s3) * (y1 - y0) + (s3 - 2.0 * s2 + s) * h * d0 + (s3 - s2) * h * d1
    )


@njit(cache=True, inline="always", error_model="numpy")
def _slope(s, path, tail):
    """Squared distance at s on the Hermite path and the sign-carrying slope of the distance."""
    x, z, dx, dz = _hermite(s, path)
    dm, nmx, nmz = _seg_d2(x, z, tail)
    return dm, nmx * dx + nmz * dz


@njit(cache=True, inline="always", error_model="numpy")
def _slope2(s, path, tail):
    """:func:`_slope` and the slope's s-derivative, for Newton's method.

    With ``n = p(s) - c(s)`` (c: nearest point of the chord) the slope is ``g = n . p'``; its
    derivative is ``g' = |p'_n|^2 + n . p''``, where ``p'_n`` is p' itself when the nearest point
    is an end point and the component of p' normal to the chord when it is interior.
    """
    h, px, pz, q0x, q0z, p1x, p1z, q1x, q1z = path
    ax, az, ex, ez, iee = tail
    x, z, dx, dz = _hermite(s, path)
    a00 = 12.0 * s - 6.0
    a10 = (6.0 * s - 4.0) * h
    a11 = (6.0 * s - 2.0) * h
    ddx = a00 * px + a10 * q0x - a00 * p1x + a11 * q1x
    ddz = a00 * pz + a10 * q0z - a00 * p1z + a11 * q1z
    u = ((x - ax) * ex + (z - az) * ez) * iee
    pp = dx * dx + dz * dz
    if u <= 0.0:
        nx = x - ax
        nz = z - az
    elif u >= 1.0:
        nx = x - (ax + ex)
        nz = z - (az + ez)
    else:
        nx = x - (ax + u * ex)
        nz = z - (az + u * ez)
        pe = dx * ex + dz * ez
        pp = pp - pe * pe * iee
    return nx * nx + nz * nz, nx * dx + nz * dz, pp + nx * ddx + nz * ddz


@njit(cache=True, error_model="numpy")
def _refine(path, tail):
    """Interior distance minimum over a step: the root of the distance's slope on [0, 1].

    The slope ``g(s) = (p(s) - c(s)) . p'(s)`` (c: nearest point of the chord, p: the Hermite
    path) is half the derivative of the squared distance: continuous, negative at s = 0 and
    positive at s = 1 when this is called, with a simple root at the minimum, including a path
    that crosses the chord (the distance is 0 there). The root is bracketed and found by
    Newton's method on g (analytic g', quadratic convergence: about 3-4 evaluations), started
    from the secant point of the bracket and kept inside it: a Newton point that leaves the
    bracket, or a non-positive g', falls back to the bisection point. It stops when the bracket
    is below 1e-13 (in s), the distance is exactly 0, or a Newton correction is below 1e-8 (its
    point is then taken: with quadratic convergence it lies within about 1e-15 of the root).
    Returns (squared distance, s in [0, 1], x, z) at the minimiser.
    """
    lo = 0.0
    hi = 1.0
    _dlo, glo, _ = _slope2(0.0, path, tail)
    _dhi, ghi, _ = _slope2(1.0, path, tail)
    sm = 0.5
    if glo < 0.0 and ghi > 0.0:
        sm = (lo * ghi - hi * glo) / (ghi - glo)
        for _ in range(100):
            dm, gm, gp = _slope2(sm, path, tail)
            if dm == 0.0 or gm == 0.0:
                break
            if gm < 0.0:
                lo = sm
            else:
                hi = sm
            if hi - lo <= 1e-13:
                break
            sn = sm - gm / gp if gp > 0.0 else 2.0
            if not (lo < sn < hi):
                sn = 0.5 * (lo + hi)
            elif abs(sn - sm) <= 1e-8:
                sm = sn  # quadratic convergence: this point is within ~1e-15 of the root
                break
            sm = sn
    x, z, _dx, _dz = _hermite(sm, path)
    dm, _nmx, _nmz = _seg_d2(x, z, tail)
    return dm, sm, x, z


@njit(cache=True, error_model="numpy")
def _refine_sequential(path, tail):
    """Bisection (40 halvings of [0, 1]) for the same minimum as :func:`_refine`; for tests."""
    lo = 0.0
    hi = 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        dm, gm = _slope(mid, path, tail)
        if dm == 0.0:
            lo = mid
            hi = mid
            break
        if gm < 0.0:
            lo = mid
        else:
            hi = mid
    sm = 0.5 * (lo + hi)
    x, z, _dx, _dz = _hermite(sm, path)
    dm, _nmx, _nmz = _seg_d2(x, z, tail)
    return dm, sm, x, z
