"""Dryden atmospheric turbulence: parameters, spectra and exact discrete generation (theory §5).

Conventions
-----------
* Frozen field (Taylor): gusts are functions of the position x (m) in the air mass; spectra are
  over the spatial frequency Ω (rad/m), **one-sided** (defined on Ω >= 0), each integrating to
  σ² over ``[0, ∞)``.
* ``Φ_u(Ω) = σ_u² (2 L_u/π) / (1 + (L_u Ω)²)``
* ``Φ_v(Ω) = σ_v² (2 L_v/π) (1 + 12 (L_v Ω)²) / (1 + 4 (L_v Ω)²)²`` and the same form for w with
  ``L_w, σ_w``: MIL-F-8785C's transverse form with its scale 2L (MIL-HDBK-1797 convention). The
  seed paper's printed ``12(LΩ)²/[1+(LΩ)²]²`` is OCR damage (theory §5.2).

Altitude bands (h above ground, m; h < 3 m is evaluated at h = 3 m)
-------------------------------------------------------------------
* low, ``3 <= h <= 300`` (h = 300 belongs to low): ``L_u = 2 L_v = h/(0.177 + c h)^1.2``,
  ``L_w = h/2``, ``σ_u = σ_v = σ_w/(0.177 + c h)^0.4``, ``σ_w = 0.8/1.6/2.3`` m/s (weak/moderate/
  strong, 0.1·W20 with W20 = 15/30/45 kt, rounded as the paper prints them), ``c = 0.0027``
  1/m, or the paper's printed ``0.00274`` with ``paper_literal=True``.
* medium, ``300 < h < 600``: ``L_u = 2 L_v = 2 L_w = 70 + 0.766 h``; one σ for all components:
  ``0.05 + 0.00225 h`` (weak), ``0.15 + 0.00483 h`` (moderate), ``0.10 + 0.00773 h`` (strong).
* high, ``h >= 600`` (h = 600 belongs to high): ``L_u = 530``, ``L_v = L_w = 265`` m; one σ:
  weak 1.55 (h <= 2800), ``2.32 − 0.000274 h`` (h > 2800); moderate 3.05 (h <= 3376),
  ``3.84 − 0.000234 h`` (h > 3376); strong ``3.04 + 0.00244 h`` (h <= 1400), 6.45
  (1400 < h <= 5800), ``8.40 − 0.000336 h`` (h > 5800). **[choice]** the decreasing pieces are
  clipped at 0 m/s (they would turn negative above ~8.5/16.4/25 km).
* level ``none``: all σ = 0 (length scales still from the band); gusts are exactly 0.0.

Discrete generation
-------------------
u is an exact AR(1) on the grid. v and w use the 2-state realisation of
``H(s) = (1 + √3 Λ s)/(1 + Λ s)²``, ``Λ = 2L`` (s: spatial Laplace variable, 1/m), written as two
cascaded first-order lags::

    A = [[-1/Λ, 0], [1/Λ, -1/Λ]],  B = [1/Λ, 0]ᵀ,  C = [√3, 1 − √3]

(``x1 = W/(1+Λs)``, ``x2 = x1/(1+Λs)``, ``y = √3 x1 + (1−√3) x2``). The white-noise intensity q
is set so that the stationary output variance ``C P Cᵀ`` is exactly σ² (P from the continuous
Lyapunov equation ``A P + P Aᵀ + q B Bᵀ = 0``); ``Φ = expm(A Δx)`` and the discrete noise
covariance ``Q_d = ∫₀^Δx e^{Aτ} q B Bᵀ e^{Aᵀτ} dτ`` come from Van Loan's method (applied on a
sub-step ``Δx/2^n <= Λ/2`` and doubled back, which keeps it accurate for Δx >> Λ). This avoids any
σ/√π scaling ambiguity of continuous white noise.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
import scipy.linalg
import xarray as xr
from numba import njit

from stochsep.config import LEVELS
from stochsep.core.gusts import (
    B_C,
    B_LQ,
    B_LS,
    B_PHI,
    N_GSTATE,
    N_PARAMS,
    P_BU,
    P_PHI_U,
    P_SIGMA_U,
    P_SPACING,
    P_V,
    P_W,
    P_ZERO,
    gust_next_uw,
    gust_next_v,
    gust_start_uw,
    gust_start_v,
)
from stochsep.core.rng import init_stream, seed_words
from stochsep.errors import InputError

__all__ = [
    "C_EXACT",
    "C_PAPER",
    "LEVELS",
    "dryden_parameters",
    "frozen_gusts",
    "gust_parameters",
    "spectrum",
]

#: Turbulence levels, in increasing intensity.
#: Low-altitude coefficient c (1/m): exact metric form of 0.000823 1/ft.
C_EXACT = 0.0027
#: Low-altitude coefficient c (1/m) as printed in the seed paper.
C_PAPER = 0.00274
#: Minimum altitude (m) at which the low-altitude formulas are evaluated.
H_MIN = 3.0
H_LOW_TOP = 300.0
H_HIGH_BOTTOM = 600.0

_SIGMA_W_LOW = {"none": 0.0, "weak": 0.8, "moderate": 1.6, "strong": 2.3}
_MEDIUM = {"weak": (0.05, 0.00225), "moderate": (0.15, 0.00483), "strong": (0.10, 0.00773)}
_COMPONENTS = ("u", "v", "w")


def _check_level(level: Any) -> str:
    if not isinstance(level, str) or level not in LEVELS:
        raise InputError(f"level must be one of {LEVELS}, got {level!r}")
    return level


def _check_altitude(altitude: Any) -> float:
    try:
        h = float(altitude)
    except (TypeError, ValueError):
        raise InputError(f"altitude must be a finite number >= 0 (m), got {altitude!r}") from None
    if not math.isfinite(h) or h < 0.0:
        raise InputError(f"altitude must be a finite number >= 0 (m), got {altitude!r}")
    return h


def _sigma_high(h: float, level: str) -> float:
    if level == "weak":
        s = 1.55 if h <= 2800.0 else 2.32 - 0.000274 * h
    elif level == "moderate":
        s = 3.05 if h <= 3376.0 else 3.84 - 0.000234 * h
    else:  # strong
        if h <= 1400.0:
            s = 3.04 + 0.00244 * h
        elif h <= 5800.0:
            s = 6.45
        else:
            s = 8.40 - 0.000336 * h
    return max(s, 0.0)


def dryden_parameters(
    altitude: float, level: str, *, paper_literal: bool = False
) -> dict[str, float]:
    """Dryden length scales and intensities at an altitude (theory §5.2).

    Parameters
    ----------
    altitude : float
        Height above ground h (m), ``>= 0``; values below 3 m are evaluated at 3 m.
    level : str
        One of :data:`LEVELS`.
    paper_literal : bool, optional
        Use the paper's printed low-altitude coefficient c = 0.00274 1/m instead of 0.0027.

    Returns
    -------
    dict
        ``L_u, L_v, L_w`` (m) and ``sigma_u, sigma_v, sigma_w`` (m/s), Python floats.
        Band edges: h = 300 is in the low band, h = 600 in the high band.

    Raises
    ------
    InputError
        If the altitude is negative or not finite, or the level is unknown.
    """
    h = max(_check_altitude(altitude), H_MIN)
    level = _check_level(level)
    if h <= H_LOW_TOP:
        c = C_PAPER if paper_literal else C_EXACT
        base = 0.177 + c * h
        L_u = h / base**1.2
        L_v = 0.5 * L_u
        L_w = 0.5 * h
        s_w = _SIGMA_W_LOW[level]
        s_u = s_v = s_w / base**0.4
    elif h < H_HIGH_BOTTOM:
        L_u = 70.0 + 0.766 * h
        L_v = L_w = 0.5 * L_u
        if level == "none":
            s_u = s_v = s_w = 0.0
        else:
            a, b = _MEDIUM[level]
            s_u = s_v = s_w = a + b * h
    else:
        L_u = 530.0
        L_v = L_w = 265.0
        s_u = s_v = s_w = 0.0 if level == "none" else _sigma_high(h, level)
    return {
        "L_u": float(L_u),
        "L_v": float(L_v),
        "L_w": float(L_w),
        "sigma_u": float(s_u),
        "sigma_v": float(s_v),
        "sigma_w": float(s_w),
    }


def spectrum(
    component: str,
    omega: Any,
    altitude: float,
    level: str,
    *,
    paper_literal: bool = False,
) -> np.ndarray | float:
    """One-sided Dryden spectrum Φ(Ω) of a gust component over spatial frequency.

    Parameters
    ----------
    component : str
        ``"u"``, ``"v"`` or ``"w"``.
    omega : float or array_like
        Spatial frequency Ω (rad/m), ``>= 0``; any shape.
    altitude, level, paper_literal
        As for :func:`dryden_parameters`.

    Returns
    -------
    numpy.ndarray or float
        Φ (m²/s² per rad/m), same shape as ``omega`` (a float for scalar input);
        ``∫₀^∞ Φ dΩ = σ²``.

    Raises
    ------
    InputError
        Unknown component, negative or non-finite Ω, or invalid altitude/level.
    """
    if component not in _COMPONENTS:
        raise InputError(f"component must be one of {_COMPONENTS}, got {component!r}")
    p = dryden_parameters(altitude, level, paper_literal=paper_literal)
    om = np.asarray(omega, dtype=np.float64)
    if not np.all(np.isfinite(om)) or np.any(om < 0.0):
        bad = om[~(np.isfinite(om) & (om >= 0.0))].ravel()[0]
        raise InputError(f"omega must be finite and >= 0 (rad/m), got {bad!r}")
    L = p[f"L_{component}"]
    s2 = p[f"sigma_{component}"] ** 2
    x = (L * om) ** 2
    if component == "u":
        phi = s2 * (2.0 * L / np.pi) / (1.0 + x)
    else:
        phi = s2 * (2.0 * L / np.pi) * (1.0 + 12.0 * x) / (1.0 + 4.0 * x) ** 2
    if np.ndim(omega) == 0:
        return float(phi)
    return phi


def _psd_cholesky(m: np.ndarray) -> np.ndarray:
    """Lower Cholesky factor of a symmetric positive semi-definite 2x2 matrix.

    ``numpy.linalg.cholesky`` is used when it succeeds; for a singular (or, from round-off,
    marginally indefinite) matrix the explicit LDLᵀ factorisation with negative pivots clipped to
    zero is returned instead (``L D^{1/2}``). The zero matrix gives the zero factor.
    """
    m = 0.5 * (m + m.T)
    if not np.any(m):
        return np.zeros((2, 2))
    try:
        return np.linalg.cholesky(m)
    except np.linalg.LinAlgError:
        d1 = max(m[0, 0], 0.0)
        l11 = math.sqrt(d1)
        l21 = m[1, 0] / l11 if l11 > 0.0 else 0.0
        d2 = max(m[1, 1] - l21 * l21, 0.0)
        return np.array([[l11, 0.0], [l21, math.sqrt(d2)]])


def _second_order_block(length_scale: float, sigma: float, spacing: float) -> dict[str, Any]:
    """Exact discretisation of the v/w Dryden shaping filter (see module docstring)."""
    lam = 2.0 * length_scale
    A = np.array([[-1.0 / lam, 0.0], [1.0 / lam, -1.0 / lam]])
    B = np.array([[1.0 / lam], [0.0]])
    C = np.array([math.sqrt(3.0), 1.0 - math.sqrt(3.0)])
    # unit-intensity stationary covariance: A P + P Aᵀ = -B Bᵀ
    P1 = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
    q = sigma**2 / float(C @ P1 @ C)
    P = q * P1
    # Van Loan: expm([[-A, G], [0, Aᵀ]] h) = [[., F12], [0, F22]], Φ_h = F22ᵀ, Q_h = Φ_h F12.
    # The -A block grows like e^{h/Λ}, and Φ_h F12 then cancels catastrophically, so Van Loan is
    # applied on a sub-step h = Δx / 2^n with h/Λ <= 1/2 and the covariance is doubled back up:
    # Q(2h) = Q(h) + Φ(h) Q(h) Φ(h)ᵀ (exact, from the semigroup property).
    n_half = max(0, math.ceil(math.log2(2.0 * spacing / lam))) if spacing > 0.5 * lam else 0
    h = spacing / 2.0**n_half
    G = q * (B @ B.T)
    M = np.zeros((4, 4))
    M[:2, :2] = -A
    M[:2, 2:] = G
    M[2:, 2:] = A.T
    F = scipy.linalg.expm(M * h)
    Phi_h = F[2:, 2:].T
    Qd = Phi_h @ F[:2, 2:]
    for _ in range(n_half):
        Qd = Qd + Phi_h @ Qd @ Phi_h.T
        Phi_h = Phi_h @ Phi_h
    Qd = 0.5 * (Qd + Qd.T)
    Phi = scipy.linalg.expm(A * spacing)
    return {
        "A": A,
        "B": B,
        "C": C,
        "q": q,
        "P": P,
        "Phi": Phi,
        "Qd": Qd,
        "Lq": _psd_cholesky(Qd),
        "Ls": _psd_cholesky(P),
    }


def _check_spacing(spacing: Any) -> float:
    try:
        dx = float(spacing)
    except (TypeError, ValueError):
        raise InputError(f"spacing must be a finite number > 0 (m), got {spacing!r}") from None
    if not math.isfinite(dx) or dx <= 0.0:
        raise InputError(f"spacing must be a finite number > 0 (m), got {spacing!r}")
    return dx


def gust_parameters(
    altitude: float, level: str, spacing: float, *, paper_literal: bool = False
) -> np.ndarray:
    """Flat parameter vector of the exact discrete gust generator on a grid of step Δx.

    Parameters
    ----------
    altitude : float
        Height above ground (m), ``>= 0``.
    level : str
        One of :data:`LEVELS`.
    spacing : float
        Grid spacing Δx (m), ``> 0``.
    paper_literal : bool, optional
        See :func:`dryden_parameters`.

    Returns
    -------
    numpy.ndarray
        ``float64[33]`` with the layout (2x2 matrices row-major, lower factors have a 0 at
        index +1)::

            [0] Δx   [1] φ_u = exp(-Δx/L_u)   [2] σ_u   [3] σ_u sqrt(1-φ_u²)
            [4:8] Φ_w  [8:12] Lq_w  [12:16] Ls_w  [16:18] C_w
            [18:22] Φ_v  [22:26] Lq_v  [26:30] Ls_v  [30:32] C_v
            [32] 1.0 if all σ are zero (level none) else 0.0

        Φ = expm(AΔx); Lq, Ls: lower Cholesky factors of the discrete noise covariance and of the
        stationary state covariance; C: output row. The same layout is documented in
        :mod:`stochsep.core.gusts`, which consumes it.

    Raises
    ------
    InputError
        Invalid altitude, level or spacing.
    """
    dx = _check_spacing(spacing)
    dryden_parameters(altitude, level, paper_literal=paper_literal)  # (validates: raises here)
    return _gust_parameters(float(altitude), str(level), dx, bool(paper_literal)).copy()


@functools.lru_cache(maxsize=64)
def _gust_parameters(altitude: float, level: str, dx: float, paper_literal: bool) -> np.ndarray:
    """:func:`gust_parameters` for validated arguments, cached.

    Every evaluate call needs the vectors of its levels: four matrix exponentials and Cholesky
    factors each.
    """
    p = dryden_parameters(altitude, level, paper_literal=paper_literal)
    out = np.zeros(N_PARAMS, dtype=np.float64)
    out[P_SPACING] = dx
    out[P_PHI_U] = math.exp(-dx / p["L_u"])
    out[P_SIGMA_U] = p["sigma_u"]
    out[P_BU] = p["sigma_u"] * math.sqrt(-math.expm1(-2.0 * dx / p["L_u"]))
    for off, comp in ((P_W, "w"), (P_V, "v")):
        blk = _second_order_block(p[f"L_{comp}"], p[f"sigma_{comp}"], dx)
        out[off + B_PHI : off + B_PHI + 4] = blk["Phi"].ravel()
        out[off + B_LQ : off + B_LQ + 4] = blk["Lq"].ravel()
        out[off + B_LS : off + B_LS + 4] = blk["Ls"].ravel()
        out[off + B_C : off + B_C + 2] = blk["C"]
    if p["sigma_u"] == 0.0 and p["sigma_v"] == 0.0 and p["sigma_w"] == 0.0:
        out[P_ZERO] = 1.0
    out.flags.writeable = False
    return out


#: Extra spawn-key word of the lateral (v) stream: realisation r's v_g comes from the stream
#: keyed (r, V_STREAM_WORD), its u_g and w_g from the stream keyed (r,).
V_STREAM_WORD = 1


@njit(cache=True)
def _frozen_kernel(params, entropy_words, n_real, n_x, out_u, out_w, out_v):
    gs_uw = np.zeros(N_GSTATE, dtype=np.float64)
    gs_v = np.zeros(N_GSTATE, dtype=np.float64)
    spawn = np.zeros(1, dtype=np.uint32)
    spawn_v = np.zeros(2, dtype=np.uint32)
    spawn_v[1] = V_STREAM_WORD
    for r in range(n_real):
        spawn[0] = np.uint32(r)
        spawn_v[0] = np.uint32(r)
        rng = init_stream(entropy_words, spawn)
        rng_v = init_stream(entropy_words, spawn_v)
        u, w = gust_start_uw(params, rng, gs_uw)
        out_u[r, 0] = u
        out_w[r, 0] = w
        out_v[r, 0] = gust_start_v(params, rng_v, gs_v)
        for k in range(1, n_x):
            u, w = gust_next_uw(params, rng, gs_uw)
            out_u[r, k] = u
            out_w[r, k] = w
            out_v[r, k] = gust_next_v(params, rng_v, gs_v)


def frozen_gusts(
    altitude: float,
    level: str,
    *,
    length: float,
    spacing: float,
    realizations: int,
    seed: int,
    paper_literal: bool = False,
) -> xr.Dataset:
    """Realisations of the frozen Dryden gust field along x, from the engine's own generator.

    Realisation ``r`` takes ``u_g`` and ``w_g`` from the stream ``init_stream(seed_words(seed),
    [r])``, i.e. the xoshiro256** state ``SeedSequence(seed, spawn_key=(r,)).generate_state(4,
    np.uint64)``, with the engine's own generator :func:`stochsep.core.gusts.gust_start_uw` /
    :func:`~stochsep.core.gusts.gust_next_uw` (so these are exactly the gusts the trajectory
    kernel sees on a stream with that key), and ``v_g`` from its own stream keyed
    ``(r, V_STREAM_WORD)`` with :func:`~stochsep.core.gusts.gust_start_v` /
    :func:`~stochsep.core.gusts.gust_next_v` (the engine never draws v). A realisation does not
    depend on how many others are generated.

    Parameters
    ----------
    altitude : float
        Height above ground (m), ``>= 0``.
    level : str
        One of :data:`LEVELS`.
    length : float
        Extent of the grid (m), ``>= 0``; x = 0, Δx, 2Δx, ... <= length.
    spacing : float
        Grid spacing Δx (m), ``> 0``.
    realizations : int
        Number of realisations R, ``1 <= R < 2**32``.
    seed : int
        Study seed, ``>= 0``.
    paper_literal : bool, optional
        See :func:`dryden_parameters`.

    Returns
    -------
    xarray.Dataset
        ``u_g``, ``v_g``, ``w_g`` (m/s), dims ``(realization, x)``, shape ``(R, N)`` with
        ``N = floor(length/Δx) + 1``; coordinates ``realization`` (0..R-1) and ``x`` (m).
        attrs: altitude, level, spacing, paper_literal (0/1), L_u, L_v, L_w (m),
        sigma_u, sigma_v, sigma_w (m/s), seed.

    Raises
    ------
    InputError
        Invalid altitude, level, length, spacing, realizations or seed.
    """
    dx = _check_spacing(spacing)
    try:
        ln = float(length)
    except (TypeError, ValueError):
        raise InputError(f"length must be a finite number >= 0 (m), got {length!r}") from None
    if not math.isfinite(ln) or ln < 0.0:
        raise InputError(f"length must be a finite number >= 0 (m), got {length!r}")
    if (
        isinstance(realizations, bool)
        or not isinstance(realizations, int | np.integer)
        or not 1 <= int(realizations) < 2**32
    ):
        raise InputError(f"realizations must be an integer in [1, 2**32), got {realizations!r}")
    n_real = int(realizations)
    words = seed_words(seed)
    p = dryden_parameters(altitude, level, paper_literal=paper_literal)
    params = gust_parameters(altitude, level, dx, paper_literal=paper_literal)
    n_x = math.floor(ln / dx * (1.0 + 1e-12)) + 1
    u = np.empty((n_real, n_x))
    w = np.empty((n_real, n_x))
    v = np.empty((n_real, n_x))
    _frozen_kernel(params, words, n_real, n_x, u, w, v)
    dims = ("realization", "x")
    names = {"u_g": "longitudinal", "v_g": "lateral", "w_g": "vertical"}
    data = {
        name: (dims, arr, {"units": "m/s", "long_name": f"{names[name]} gust velocity"})
        for name, arr in (("u_g", u), ("v_g", v), ("w_g", w))
    }
    attrs: dict[str, Any] = {
        "altitude": float(altitude),
        "level": level,
        "spacing": dx,
        "paper_literal": int(bool(paper_literal)),
        **p,
        "seed": int(seed),
    }
    return xr.Dataset(
        data,
        coords={
            "realization": ("realization", np.arange(n_real)),
            "x": ("x", np.arange(n_x) * dx, {"units": "m", "long_name": "position along x"}),
        },
        attrs=attrs,
    )
