"""Fixed-step integrators for the free attitude (``aero.hold: free``): accuracy per evaluation.

Usage::

    .venv/bin/python benchmarks/free_integrators.py [--quick]

It integrates random calm free releases (the paper's three stores, airspeed 50-80 m/s, initial
attitude 0-90 degree, Munk factor 0-1, CG offset +-0.1 m, initial pitch rate +-60 degree/s: the
draws of ``benchmarks/engine.py``'s free-pitch table) to t = 1.2 s, about the flight to the tail,
with three fixed-step explicit Runge-Kutta methods: the classical RK4 of the kernel,
Butcher's sixth-order method of seven stages, and the eighth-order, 12-stage tableau of scipy's
DOP853 (:class:`scipy.integrate.DOP853`) without its error control. Each runs plain, and stopping at the kink: a step over which sin(alpha) changes
sign is shortened (Illinois iterations on the step length) to end just past sin(alpha) = 0,
where Hoerner's |sin alpha| terms (the crossflow drag and the strip-theory pitch damping) have a
kink in the right-hand side.

It prints, per method and step, the mean number of right-hand-side evaluations per release and
the error of the door-relative position (max |dx|, |dz|) at 1.2 s against scipy's adaptive
DOP853 at rtol = atol = 1e-12: the maximum over the releases, the median, and the maximum over
the releases whose angle of attack never crosses sin(alpha) = 0. The equations are
:func:`stochsep.reference.free_equations` (written out apart from the compiled kernel).

It then prints the error of the path between the step ends along the reference paths: the
cubic Hermite through the ends' positions and velocities that the kernel's clearance search
follows, and the quintic Hermite that also takes the ends' accelerations.

Last, the same errors for scipy's adaptive embedded pairs (:func:`scipy.integrate.solve_ivp`
with RK23, RK45 and DOP853 at rtol = atol = tol), with their evaluations per release (mean,
90th percentile, maximum; the count includes rejected steps and the initial step selection)
and the Hermite paths over the steps they took.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from itertools import pairwise
from pathlib import Path

import numpy as np
from scipy.integrate import DOP853, solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from engine import free_release_samples

import stochsep
from stochsep.reference import FreeEquations, free_equations, free_releases_inputs

#: end time of the comparison (s)
T_END = 1.2
#: the classical RK4 tableau (A, b)
RK4 = (
    np.array(
        [[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    ),
    np.array([1.0, 2.0, 2.0, 1.0]) / 6.0,
)
#: Butcher's sixth-order method with seven stages (Butcher 1964)
RK6 = (
    np.array(
        [
            [0, 0, 0, 0, 0, 0, 0],
            [1 / 3, 0, 0, 0, 0, 0, 0],
            [0, 2 / 3, 0, 0, 0, 0, 0],
            [1 / 12, 1 / 3, -1 / 12, 0, 0, 0, 0],
            [-1 / 16, 9 / 8, -3 / 16, -3 / 8, 0, 0, 0],
            [0, 9 / 8, -3 / 8, -3 / 4, 1 / 2, 0, 0],
            [9 / 44, -9 / 11, 63 / 44, 18 / 11, 0, -16 / 11, 0],
        ]
    ),
    np.array([11 / 120, 0, 27 / 40, 27 / 40, -4 / 15, -4 / 15, 11 / 120]),
)
#: DOP853's eighth-order solution: its first 12 stages
DOP8 = (np.asarray(DOP853.A)[:12, :12], np.asarray(DOP853.B))
METHODS = {
    "RK4": (RK4, (0.02, 0.03, 0.04, 0.05, 0.06, 0.08)),
    "Butcher RK6": (RK6, (0.03, 0.04, 0.06, 0.08, 0.1, 0.12, 0.15)),
    "DOP853 tableau": (DOP8, (0.04, 0.06, 0.08, 0.1, 0.12, 0.15, 0.2)),
}
#: scipy's adaptive embedded pairs and their tolerances (rtol = atol, SI units of the state)
ADAPTIVE = {
    "RK23": (1e-5, 1e-6),
    "RK45": (1e-4, 1e-5, 1e-6, 1e-7),
    "DOP853": (1e-4, 1e-5, 1e-6, 1e-7),
}


def erk_step(rhs, y: np.ndarray, h: float, tableau) -> np.ndarray:
    """One explicit Runge-Kutta step of length h (s) from state y (shape (6,))."""
    A, b = tableau
    k = np.zeros((b.size, y.size))
    for i in range(b.size):
        k[i] = rhs(0.0, y + h * (A[i, :i] @ k[:i]))
    return y + h * (b @ k)


def integrate(eq: FreeEquations, h: float, tableau, stop_at_kink: bool) -> tuple[np.ndarray, int]:
    """Fixed steps of h (s) to T_END; returns the final state and the number of evaluations."""
    y = np.asarray(eq.y0, float)
    t, steps = 0.0, 0
    while t < T_END - 1e-12:
        hh = min(h, T_END - t)
        y1 = erk_step(eq.rhs, y, hh, tableau)
        steps += 1
        s0, s1 = math.sin(eq.alpha(y)), math.sin(eq.alpha(y1))
        if stop_at_kink and s0 * s1 < 0.0:
            # Illinois iterations on the step length c for sin(alpha(y(t + c))) = 0; the step
            # then ends at the bracket's far end b, just past the kink
            a, fa, b, fb = 0.0, s0, hh, s1
            for _ in range(4):
                c = b - fb * (b - a) / (fb - fa)
                fc = math.sin(eq.alpha(erk_step(eq.rhs, y, c, tableau)))
                steps += 1
                if fc * fb < 0.0:
                    a, fa = b, fb
                else:
                    fa *= 0.5
                b, fb = c, fc
            if fb * s0 > 0.0:  # b on the near side: land on the far end a
                b = a
            hh = b
            y1 = erk_step(eq.rhs, y, hh, tableau)
            steps += 1
        y, t = y1, t + hh
    return y, steps * tableau[1].size


def hermite_errors(eq: FreeEquations, sol, ends: np.ndarray) -> tuple[float, float]:
    """Max errors (m) of the cubic and the quintic Hermite paths through the step ends.

    The kernel's clearance search (``stochsep.core.kernel._hermite``) follows the cubic between
    the step ends: door-relative position and velocity ``(v_x - V, v_z)`` at both ends. The
    quintic also takes the accelerations at both ends (the right-hand side there). ``sol`` is a
    dense solution of ``eq``; ``ends`` are the step ends (s), increasing, shape (n + 1,).
    """
    s = np.linspace(0.0, 1.0, 41)
    s2, s3, s4, s5 = s**2, s**3, s**4, s**5
    worst = [0.0, 0.0]
    for t0, t1 in pairwise(ends):
        hh = t1 - t0
        y0, y1 = sol(t0), sol(t1)
        f0, f1 = eq.rhs(t0, y0), eq.rhs(t0 + hh, y1)
        Y = sol(t0 + s * hh)
        cubic = (
            (2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * hh, 0.0 * s),
            (-2 * s3 + 3 * s2, (s3 - s2) * hh, 0.0 * s),
        )
        quintic = (
            (
                1 - 10 * s3 + 15 * s4 - 6 * s5,
                (s - 6 * s3 + 8 * s4 - 3 * s5) * hh,
                (0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5) * hh * hh,
            ),
            (
                10 * s3 - 15 * s4 + 6 * s5,
                (-4 * s3 + 7 * s4 - 3 * s5) * hh,
                (0.5 * s3 - s4 + 0.5 * s5) * hh * hh,
            ),
        )
        for c in (0, 1):  # x, z: position, velocity, acceleration at both ends
            e0 = (y0[c], f0[c], f0[c + 2])
            e1 = (y1[c], f1[c], f1[c + 2])
            for i, basis in enumerate((cubic, quintic)):
                p = sum(b * e for b, e in zip(basis[0], e0, strict=True))
                p = p + sum(b * e for b, e in zip(basis[1], e1, strict=True))
                worst[i] = max(worst[i], float(np.abs(p - Y[c]).max()))
    return worst[0], worst[1]


def releases(n: int) -> list[FreeEquations]:
    """Random calm free releases of the default config, n of them (benchmarks/engine.py's draws)."""
    cfg = stochsep.load_config()
    out = []
    for kw in free_releases_inputs(cfg, free_release_samples(n)):
        for key in ("pitch", "leading_edge", "trailing_edge", "thickness"):
            kw.pop(key)
        out.append(free_equations(**kw))
    return out


def main() -> None:
    """Print the accuracy table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="40 releases instead of 200")
    n = 40 if ap.parse_args().quick else 200
    t0 = time.perf_counter()
    eqs = releases(n)
    ref, crosses, sols = [], [], []
    for eq in eqs:
        sol = solve_ivp(
            eq.rhs, (0.0, T_END), eq.y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True
        )
        ref.append(sol.y[:, -1])
        sols.append(sol.sol)
        Y = sol.sol(np.linspace(0.0, T_END, 4001))
        s = np.sin([eq.alpha(Y[:, j]) for j in range(Y.shape[1])])
        crosses.append(bool(np.any(np.sign(s[1:]) != np.sign(s[:-1]))))
    cross = np.array(crosses)
    print(
        f"== free attitude, {n} random calm releases to t = {T_END} s; {cross.sum()} cross sin(alpha) = 0"
    )
    print("   position error (m) against scipy DOP853 (rtol = atol = 1e-12)")
    print(
        f"{'method':>15s} {'stop at kink':>12s} {'step (s)':>8s} {'evaluations':>11s} {'max':>9s} {'median':>9s} {'max, no kink':>12s}"
    )
    for name, (tableau, steps) in METHODS.items():
        for stop in (False, True):
            for h in steps:
                err, nev = [], []
                for eq, r in zip(eqs, ref, strict=True):
                    y, ne = integrate(eq, h, tableau, stop)
                    err.append(max(abs(y[0] - r[0]), abs(y[1] - r[1])))
                    nev.append(ne)
                e = np.array(err)
                smooth = f"{e[~cross].max():12.2e}" if (~cross).any() else f"{'-':>12s}"
                print(
                    f"{name:>15s} {('yes' if stop else 'no'):>12s} {h:8.3f} {np.mean(nev):11.1f} {e.max():9.2e} {np.median(e):9.2e} {smooth}"
                )
    print("== the path between the step ends, on the reference paths")
    print("   max position error (m) at 41 points of every step to t = 1.2 s")
    print(f"{'':>11s} {'all releases':>19s} {'no kink':>19s}")
    print(f"{'step (s)':>11s} {'cubic':>9s} {'quintic':>9s} {'cubic':>9s} {'quintic':>9s}")
    for h in (0.02, 0.05, 0.08, 0.1, 0.12, 0.15, 0.2):
        ends = np.append(np.arange(0.0, T_END - 1e-9, h), T_END)
        e = np.array([hermite_errors(eq, sol, ends) for sol, eq in zip(sols, eqs, strict=True)])
        n = e[~cross] if (~cross).any() else np.full((1, 2), np.nan)
        print(
            f"{h:11.3f} {e[:, 0].max():9.2e} {e[:, 1].max():9.2e}"
            f" {n[:, 0].max():9.2e} {n[:, 1].max():9.2e}"
        )
    print("== adaptive steps: scipy's embedded pairs and step control, rtol = atol = tol")
    print("   evaluations per release; position error (m) at 1.2 s; the path over the steps taken")
    print(
        f"{'method':>7s} {'tol':>6s} {'mean':>6s} {'p90':>5s} {'max':>5s} {'steps':>6s}"
        f" {'max':>9s} {'median':>9s} {'max, no kink':>12s} {'cubic':>9s} {'quintic':>9s}"
    )
    for name, tols in ADAPTIVE.items():
        for tol in tols:
            err, nev, nst, path = [], [], [], []
            for eq, r, sol in zip(eqs, ref, sols, strict=True):
                a = solve_ivp(eq.rhs, (0.0, T_END), eq.y0, method=name, rtol=tol, atol=tol)
                y = a.y[:, -1]
                err.append(max(abs(y[0] - r[0]), abs(y[1] - r[1])))
                nev.append(a.nfev)
                nst.append(a.t.size - 1)
                path.append(hermite_errors(eq, sol, a.t))
            e, pe = np.array(err), np.array(path)
            smooth = f"{e[~cross].max():12.2e}" if (~cross).any() else f"{'-':>12s}"
            print(
                f"{name:>7s} {tol:6.0e} {np.mean(nev):6.1f} {np.percentile(nev, 90):5.0f}"
                f" {max(nev):5d} {np.mean(nst):6.1f} {e.max():9.2e} {np.median(e):9.2e} {smooth}"
                f" {pe[:, 0].max():9.2e} {pe[:, 1].max():9.2e}"
            )
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
