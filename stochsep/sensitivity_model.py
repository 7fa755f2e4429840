"""The sensitivity model: a store (m, L, D) -> two smooth outputs of a whole envelope.

The model behind every sensitivity sample is a whole envelope evaluation: the store (m, L, D)
is released over an inner grid of airspeed x alpha, and two smooth outputs are returned:

* ``impact_probability``: the fraction of the envelope where the clearance is <= 0, with the
  clearance interpolated linearly in alpha between grid nodes (the zero crossings are exact
  for the interpolant) and the trapezoid rule in airspeed. Unlike the raw fraction of
  impacting grid points it varies continuously with m, L and D.
* ``mean_clearance``: the envelope mean of the minimum clearance (m), trapezoid rule.

Both integrals are over the flyable envelope of the sample's aircraft (theory §2.3): the
airspeeds at which its level-flight trim needs a lift coefficient of at most
``aircraft.cl_max / aircraft.stall_margin**2``. The probability is then conditional on a
flyable airspeed; ``flyable_fraction`` says how much of the envelope that is, and the same
integrals over every airspeed are kept beside them (``*_all_airspeeds``). The inputs stay
independent: flyability is part of each sample's output, not a constraint on the sampling.

The designs (:func:`expand_designs`) and their seeds (:func:`design_seed`) live here too; the
pipeline steps are in :mod:`stochsep.sensitivity_steps`, the report builder in
:func:`stochsep.reports.sensitivity_summary`.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from stochsep.config import load_config
from stochsep.engine import ROW_KEYS, ROW_RANGES, evaluate
from stochsep.errors import ConfigError
from stochsep.fields import concat
from stochsep.quadrature import flyable_mean
from stochsep.runs import _merged
from stochsep.sensitivity import parse_distribution
from stochsep.trim import cl_limit

__all__ = [
    "FLYABILITY_OUTPUTS",
    "INDICATOR_FILTER_SAMPLES",
    "OUTPUT_ATTRS",
    "SAMPLE_PARAMETERS",
    "STORE_PARAMETERS",
    "analysed_outputs",
    "design_config",
    "design_seed",
    "envelope_metrics",
    "expand_designs",
    "flyability_varies",
    "flyable_fraction",
    "fraction_below_zero",
    "indicator_of",
    "indicator_parameters",
    "indicator_samples",
]

#: The store's parameters, which every design varies; a population design may add config keys.
STORE_PARAMETERS = ("mass", "length", "diameter")
#: Sample variables a population design may name, with their allowed range and units. A
#: named one replaces that axis of the inner envelope grid by the sample's value (both named:
#: one trajectory per sample, whose indicator and clearance are the outputs).
SAMPLE_PARAMETERS: dict[str, tuple[float, float, str]] = {
    "airspeed": (1e-9, math.inf, "m/s"),
    "alpha": (-90.0, 90.0, "degree"),
}

OUTPUT_ATTRS = {
    "impact_probability": {
        "units": "1",
        "long_name": "envelope impact probability (smooth estimate), conditional on a flyable "
        "airspeed (trapezoid over the row's flyable airspeeds only)",
    },
    "mean_clearance": {
        "units": "m",
        "long_name": "envelope mean of the minimum clearance over the row's flyable airspeeds",
    },
    "flyable_fraction": {
        "units": "1",
        "long_name": "fraction of the envelope's airspeed range at which the row's aircraft can "
        "fly (trim lift coefficient <= aircraft.cl_max / aircraft.stall_margin**2)",
    },
    "impact_probability_all_airspeeds": {
        "units": "1",
        "long_name": "envelope impact probability (smooth estimate) over every airspeed, "
        "flyable or not",
    },
    "mean_clearance_all_airspeeds": {
        "units": "m",
        "long_name": "envelope mean of the minimum clearance over every airspeed, flyable or not",
    },
}
#: the outputs of rows whose aircraft cannot fly everywhere: :func:`flyability_varies`
FLYABILITY_OUTPUTS = (
    "flyable_fraction",
    "impact_probability_all_airspeeds",
    "mean_clearance_all_airspeeds",
)


def expand_designs(config: Mapping[str, Any] | None = None) -> dict[str, dict[str, Any]]:
    """Parameter specifications of every sensitivity design in the config.

    A ``relative`` design with stores [I, II, III] becomes three designs ``relative-I`` ...,
    each with m, L, D uniform within +-spread of that store's nominal values; a
    ``population`` design is taken as given.

    Returns
    -------
    dict
        Design name -> {parameter name: distribution spec}, parameters in the order mass,
        length, diameter.
    """
    cfg = load_config(config)
    out: dict[str, dict[str, Any]] = {}
    for name, d in cfg["sensitivity"]["designs"].items():
        key = f"sensitivity.designs.{name}"
        if d["kind"] == "relative":
            spread = d.get("spread", 0.10)
            for store in d.get("stores", list(cfg["stores"])):
                if store not in cfg["stores"]:
                    raise ConfigError(
                        f"config key '{key}.stores': {store!r} is not one of {list(cfg['stores'])}"
                    )
                st = cfg["stores"][store]
                out[f"{name}-{store}"] = {
                    q: {
                        "distribution": "uniform",
                        "lower": st[q] * (1 - spread),
                        "upper": st[q] * (1 + spread),
                    }
                    for q in ("mass", "length", "diameter")
                }
        else:
            params = d.get("parameters") or {}
            missing = {"mass", "length", "diameter"} - set(params)
            if missing:
                raise ConfigError(f"config key '{key}.parameters': missing {sorted(missing)}")
            extra = [q for q in params if q not in STORE_PARAMETERS]
            for q in extra:
                if q not in ROW_KEYS and q not in SAMPLE_PARAMETERS:
                    raise ConfigError(
                        f"config key '{key}.parameters.{q}': not a parameter of the envelope "
                        f"model; allowed: mass, length, diameter, airspeed, alpha and the "
                        f"config keys {', '.join(ROW_KEYS)}"
                    )
            names = [*STORE_PARAMETERS, *extra]
            for q in names:
                dist = parse_distribution(params[q], key=f"{key}.parameters.{q}")
                if q in ROW_RANGES or q in SAMPLE_PARAMETERS:
                    lo, hi, units = {**ROW_RANGES, **SAMPLE_PARAMETERS}[q]
                    d_lo, d_hi = float(dist.lower[0]), float(dist.upper[0])
                    if d_lo < lo or d_hi > hi:
                        raise ConfigError(
                            f"config key '{key}.parameters.{q}': the distribution's support "
                            f"[{d_lo:g}, {d_hi:g}] leaves the key's allowed range "
                            f"[{lo:g}, {hi:g}] {units}"
                        )
            isa = [q for q in extra if q in ("atmosphere.altitude", "atmosphere.isa_offset")]
            if isa and design_config(cfg, name)["atmosphere"].get("density") is not None:
                raise ConfigError(
                    f"config key '{key}.parameters.{isa[0]}': varies the ISA temperature or "
                    "altitude, but atmosphere.density fixes the density, so it would change "
                    f"nothing; set {key}.overrides.atmosphere.density: null (ISA)"
                )
            out[name] = {q: params[q] for q in names}
    return out


def _base_design(cfg: Mapping[str, Any], design: str) -> str:
    """The configured design an expanded design comes from (``relative-II`` -> ``relative``)."""
    designs = cfg["sensitivity"]["designs"]
    if design in designs:
        return design
    base = design.rsplit("-", 1)[0]
    if base in designs and designs[base]["kind"] == "relative":
        return base
    raise ConfigError(f"sensitivity design {design!r}: not a design of sensitivity.designs")


def design_config(config: Mapping[str, Any], design: str) -> dict[str, Any]:
    """The configuration a design's samples are evaluated with: its ``overrides`` applied.

    Parameters
    ----------
    config : mapping
        The study configuration.
    design : str
        A configured or expanded design name (``population``, ``relative-II``).

    Returns
    -------
    dict
        The loaded configuration, with the design's override sections merged in.
    """
    cfg = load_config(config)
    overrides = cfg["sensitivity"]["designs"][_base_design(cfg, design)].get("overrides") or {}
    if not overrides:
        return cfg
    return load_config(_merged(cfg, overrides))


def fraction_below_zero(c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Fraction of [x0, x_end] where the piecewise-linear interpolant of c is <= 0.

    Parameters
    ----------
    c : ndarray, shape (..., n)
        Values at the nodes ``x``.
    x : ndarray, shape (n,)
        Increasing nodes.

    Returns
    -------
    ndarray, shape (...)
        In [0, 1].
    """
    c0, c1 = c[..., :-1], c[..., 1:]
    h = np.diff(x)
    both = (c0 <= 0) & (c1 <= 0)
    cross = (c0 <= 0) != (c1 <= 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        neg = np.where(c0 <= 0, c0, c1)
        part = np.where(cross, np.abs(neg) / (np.abs(c0) + np.abs(c1)), 0.0)
    length = np.where(both, h, 0.0) + part * h
    return length.sum(axis=-1) / (x[-1] - x[0])


def _trapezoid_mean(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.trapezoid(y, x, axis=-1) / (x[-1] - x[0])


def flyable_fraction(cl_top: np.ndarray, limit: np.ndarray, v0: float, v1: float) -> np.ndarray:
    """Fraction of the airspeed range [v0, v1] at which the aircraft can fly (theory §2.3).

    At a given weight C_L ∝ 1 / V², so the slowest flyable airspeed is
    ``V_min = v1 sqrt(C_L(v1) / limit)`` and the fraction ``(v1 - max(v0, V_min)) / (v1 - v0)``,
    clipped to [0, 1]: exact, and smooth in the inputs (a Sobol' design can rank them).

    Parameters
    ----------
    cl_top : ndarray, shape (n,)
        Trim lift coefficient at ``v1`` (1).
    limit : ndarray, shape (n,) or ()
        The largest flyable trim lift coefficient (1).
    v0, v1 : float
        The airspeed range (m/s), ``v0 < v1``.

    Returns
    -------
    ndarray, shape (n,)
        In [0, 1].
    """
    v_min = v1 * np.sqrt(np.asarray(cl_top, dtype=float) / limit)
    return np.clip((v1 - np.maximum(v0, v_min)) / (v1 - v0), 0.0, 1.0)


def flyability_varies(outputs: xr.Dataset) -> bool:
    """True where some row of a design cannot fly at every envelope airspeed.

    Then its envelope outputs are conditional on a flyable airspeed and differ from those
    over every airspeed: the outputs of :data:`FLYABILITY_OUTPUTS` carry information (else
    ``flyable_fraction`` is 1 and the others equal the conditional outputs exactly).
    """
    if "flyable_fraction" not in outputs:
        return False
    return bool(np.any(np.asarray(outputs["flyable_fraction"].values) < 1.0))


def envelope_metrics(
    samples: xr.Dataset,
    config: Mapping[str, Any] | None = None,
    *,
    threads: int | None = None,
    block: int = 1 << 20,
) -> xr.Dataset:
    """The sensitivity model: one envelope evaluation per (m, L, D) sample.

    Parameters
    ----------
    samples : xarray.Dataset
        Dim ``sample`` with ``mass`` (kg), ``length`` (m), ``diameter`` (m).
    config : mapping, optional
        Uses ``envelope`` (ranges), ``sensitivity.grid`` (inner grid sizes) and
        ``sensitivity.level`` (turbulence level).
    threads : int, optional
        Numba threads.
    block : int, optional
        Trajectories evaluated at once (whole samples; results do not depend on it): memory
        stays bounded whatever the number of samples.

    Returns
    -------
    xarray.Dataset
        Over dim ``sample``: ``impact_probability`` (1) and ``mean_clearance`` (m) over the
        flyable envelope of the sample's aircraft (theory §2.3: the airspeeds at which its
        trim lift coefficient is at most ``aircraft.cl_max / aircraft.stall_margin**2``;
        the trapezoid over those airspeeds only, NaN where there is none), so the
        probability is conditional on a flyable airspeed; ``flyable_fraction`` (1, the
        fraction of ``envelope.airspeed`` that is flyable, :func:`flyable_fraction`); and
        the same two integrals over every airspeed, ``impact_probability_all_airspeeds`` and
        ``mean_clearance_all_airspeeds``. Trajectory j of sample i keys its random stream
        by the index i * G + j (G = grid points), so results do not depend on chunking.
    """
    cfg = load_config(config)
    sg = cfg["sensitivity"]["grid"]
    n = samples.sizes["sample"]
    rows = max(1, block // (sg["airspeed"] * sg["alpha"]))
    parts = [
        _envelope_metrics_block(samples.isel(sample=slice(i, i + rows)), cfg, threads)
        for i in range(0, n, rows)
    ]
    if not parts:  # an empty chunk (more chunks than samples): nothing to evaluate
        idx = np.asarray(samples["sample"].values) if "sample" in samples.coords else np.arange(0)
        parts = [
            xr.Dataset(
                {k: ("sample", np.zeros(0), dict(a)) for k, a in OUTPUT_ATTRS.items()},
                coords={"sample": idx},
            )
        ]
    out = concat(parts, "sample") if len(parts) > 1 else parts[0]
    out.attrs["inner_grid"] = f"{sg['airspeed']} x {sg['alpha']}"
    return out


def _envelope_metrics_block(
    samples: xr.Dataset, cfg: Mapping[str, Any], threads: int | None
) -> xr.Dataset:
    """:func:`envelope_metrics` of a block of samples, evaluated in one engine call."""
    env = cfg["envelope"]
    sg = cfg["sensitivity"]["grid"]
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]
    # an axis that the design names as a parameter is the sample's value, not a grid
    v = np.zeros(1) if "airspeed" in samples else np.linspace(v0, v1, sg["airspeed"])
    a = np.zeros(1) if "alpha" in samples else np.linspace(a0, a1, sg["alpha"])
    V, A = np.meshgrid(v, a, indexing="ij")
    G = V.size
    n = samples.sizes["sample"]
    idx = np.asarray(samples["sample"].values) if "sample" in samples.coords else np.arange(n)
    # the store parameters and the config keys of the design, each repeated over the grid
    names = [q for q in map(str, samples.data_vars) if q in STORE_PARAMETERS or "." in q]

    def axis(name: str, grid: np.ndarray) -> np.ndarray:
        if name in samples:
            return np.repeat(np.asarray(samples[name].values, float), G)
        return np.tile(grid.ravel(), n)

    inner = xr.Dataset(
        {q: ("sample", np.repeat(np.asarray(samples[q].values, float), G)) for q in names}
        | {
            "airspeed": ("sample", axis("airspeed", V)),
            "alpha": ("sample", axis("alpha", A)),
            "turbulence": ("sample", np.full(n * G, cfg["sensitivity"]["level"])),
        },
        coords={"sample": (np.repeat(idx.astype(np.int64), G) * G + np.tile(np.arange(G), n))},
    )
    ev = evaluate(inner, cfg, threads=threads)
    c = ev["min_clearance"].values.reshape(n, v.size, a.size)
    # flyability is the aircraft's at an airspeed: the same at every alpha of a node
    fly = np.asarray(ev["flyable"].values.reshape(n, v.size, a.size) == 1).all(axis=2)
    fly = np.asarray(fly, dtype=bool)
    if a.size > 1:
        frac_alpha, mean_alpha = fraction_below_zero(c, a), _trapezoid_mean(c, a)
    else:  # alpha per sample: the indicator and the clearance themselves
        frac_alpha, mean_alpha = (c[:, :, 0] <= 0.0).astype(float), c[:, :, 0]
    if v.size > 1:
        p_all, mc_all = _trapezoid_mean(frac_alpha, v), _trapezoid_mean(mean_alpha, v)
        p, mc = flyable_mean(frac_alpha, v, fly), flyable_mean(mean_alpha, v, fly)
        cl_top = ev["trim_cl"].values.reshape(n, v.size, a.size)[:, -1, 0]
        ac = cfg["aircraft"]

        def key(name: str) -> np.ndarray:
            q = f"aircraft.{name}"
            return np.asarray(samples[q].values if q in samples else ac[name], dtype=float)

        limit = cl_limit(key("cl_max"), key("stall_margin"))
        f = flyable_fraction(cl_top, limit, float(v[0]), float(v[-1]))
    else:  # airspeed per sample: its trajectories, where the aircraft can fly there
        p_all, mc_all = frac_alpha[:, 0], mean_alpha[:, 0]
        p = np.where(fly[:, 0], p_all, np.nan)
        mc = np.where(fly[:, 0], mc_all, np.nan)
        f = fly[:, 0].astype(float)
    values = {
        "impact_probability": p,
        "mean_clearance": mc,
        "flyable_fraction": f,
        "impact_probability_all_airspeeds": p_all,
        "mean_clearance_all_airspeeds": mc_all,
    }
    out = xr.Dataset(
        {k: ("sample", values[k], dict(attrs)) for k, attrs in OUTPUT_ATTRS.items()},
        coords={"sample": idx},
    )
    return out


def analysed_outputs(outputs: xr.Dataset, design: str) -> xr.Dataset:
    """The outputs of a design that its Sobol' and polynomial-chaos indices are computed for.

    ``impact_probability`` and ``mean_clearance`` always; where some row's aircraft cannot
    fly at every envelope airspeed (:func:`flyability_varies`) also ``flyable_fraction`` and
    the integrals over every airspeed (:data:`FLYABILITY_OUTPUTS`), computed in the same run
    and kept beside them. A flyable-envelope output that is undefined on some rows (their
    aircraft flies at no envelope airspeed) is left out: its indices would be NaN.

    Raises
    ------
    ConfigError
        When no row of the design can fly at any envelope airspeed (every conditional output
        is undefined), naming ``sensitivity.designs.<design>``.
    """
    names = [k for k in ("impact_probability", "mean_clearance") if k in outputs]
    if "flyable_fraction" in outputs:
        f = np.asarray(outputs["flyable_fraction"].values)
        if f.size and not np.any(f > 0):
            base = design.split("-", 1)[0] if design.startswith("relative-") else design
            raise ConfigError(
                f"config key 'sensitivity.designs.{base}': no row of design {design!r} can "
                "fly at any envelope airspeed (its trim lift coefficient exceeds "
                "aircraft.cl_max / aircraft.stall_margin**2 everywhere), so its flyable-"
                "envelope outputs are undefined; allowed: aircraft mass, density, wing area, "
                "cl_max and envelope.airspeed under which the aircraft flies somewhere"
            )
    if flyability_varies(outputs):
        names += [k for k in FLYABILITY_OUTPUTS if k in outputs]
    keep = [k for k in names if bool(np.all(np.isfinite(np.asarray(outputs[k].values))))]
    return outputs[keep]


def design_seed(config: Mapping[str, Any], design: str, kind: str) -> int:
    """A 32-bit seed for one design's sampler, derived from the study seed and names."""
    cfg = load_config(config)
    ss = np.random.SeedSequence(
        int(cfg["seed"]), spawn_key=(zlib.crc32(design.encode()), zlib.crc32(kind.encode()))
    )
    return int(ss.generate_state(1)[0])


#: Independent trajectories per design for Monte Carlo filtering and PAWN.
INDICATOR_FILTER_SAMPLES = 8192


def indicator_parameters(config: Mapping[str, Any], design: str) -> dict[str, Any]:
    """The inputs of one trajectory of a design: its parameters plus airspeed and alpha.

    Airspeed (m/s) and alpha (degree) are uniform over ``envelope.airspeed`` and
    ``envelope.alpha``: the per-trajectory impact indicator varies them too.
    """
    cfg = load_config(config)
    env = cfg["envelope"]
    specs = dict(expand_designs(cfg)[design])
    for q in ("airspeed", "alpha"):
        if q not in specs:  # (unless the design names it)
            lo, hi = (float(x) for x in env[q])
            specs[q] = {"distribution": "uniform", "lower": lo, "upper": hi}
    return specs


def indicator_samples(config: Mapping[str, Any], design: str, *, n: int, seed: int) -> xr.Dataset:
    """``n`` independent trajectories of a design (:func:`indicator_parameters`), seeded.

    Returns
    -------
    xarray.Dataset
        One variable per input on ``sample`` (coordinate ``0 .. n - 1``), in its units.
    """
    specs = indicator_parameters(config, design)
    u = np.random.default_rng(seed).random((n, len(specs)))
    data = {}
    for j, (q, spec) in enumerate(specs.items()):
        dist = parse_distribution(spec, key=f"sensitivity.designs.{design}.parameters.{q}")
        data[q] = ("sample", np.asarray(dist.inv(u[:, j]), dtype=float).reshape(-1))
    return xr.Dataset(data, coords={"sample": np.arange(n)})


def indicator_of(samples: xr.Dataset, cfg: Mapping[str, Any], threads: int | None) -> np.ndarray:
    """The impact indicator (bool, one per sample row) at ``sensitivity.level``."""
    names = [q for q in map(str, samples.data_vars) if q not in ("turbulence", "store")]
    n = samples.sizes["sample"]
    ds = xr.Dataset(
        {q: ("sample", np.asarray(samples[q].values, float)) for q in names}
        | {"turbulence": ("sample", np.full(n, cfg["sensitivity"]["level"]))},
        coords={"sample": np.arange(n)},
    )
    return np.asarray(evaluate(ds, cfg, threads=threads)["impact"].values, dtype=bool)
