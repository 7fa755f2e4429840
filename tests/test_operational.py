"""Sensitivity designs with config-key parameters (the operational design).

Truth: envelope_metrics of samples that carry a config key per row equals envelope_metrics
of each row under the config that sets that value.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import stochsep
from stochsep.config import set_key
from stochsep.errors import ConfigError
from stochsep.sensitivity_model import design_config, envelope_metrics, expand_designs

STORE = {
    "mass": {"distribution": "uniform", "lower": 37.0, "upper": 46.0},
    "length": {"distribution": "uniform", "lower": 1.05, "upper": 1.29},
    "diameter": {"distribution": "uniform", "lower": 0.27, "upper": 0.33},
}


def _cfg(params, overrides=None):
    design = {"kind": "population", "parameters": {**STORE, **params}}
    if overrides is not None:
        design["overrides"] = overrides
    return stochsep.load_config(
        {"sensitivity": {"grid": {"airspeed": 4, "alpha": 7}, "designs": {"op": design}}}
    )


def test_config_key_parameters_are_applied_per_sample():
    cfg = _cfg(
        {
            "aircraft.mass": {"distribution": "uniform", "lower": 35e3, "upper": 70e3},
            "atmosphere.isa_offset": {"distribution": "uniform", "lower": -20.0, "upper": 30.0},
        },
        {"atmosphere": {"density": None}},
    )
    assert list(expand_designs(cfg)["op"]) == [
        "mass",
        "length",
        "diameter",
        "aircraft.mass",
        "atmosphere.isa_offset",
    ]
    c = design_config(cfg, "op")
    assert c["atmosphere"]["density"] is None
    ds = xr.Dataset(
        {
            "mass": ("sample", [40.0, 44.0, 38.0]),
            "length": ("sample", [1.1, 1.2, 1.25]),
            "diameter": ("sample", [0.3, 0.28, 0.32]),
            "aircraft.mass": ("sample", [36e3, 52e3, 69e3]),
            "atmosphere.isa_offset": ("sample", [-15.0, 5.0, 25.0]),
        },
        coords={"sample": [0, 1, 2]},
    )
    got = envelope_metrics(ds, c, threads=2)
    for i in range(3):
        row = ds.isel(sample=[i])
        ci = set_key(
            set_key(c, "aircraft.mass", float(row["aircraft.mass"][0])),
            "atmosphere.isa_offset",
            float(row["atmosphere.isa_offset"][0]),
        )
        ref = envelope_metrics(
            row.drop_vars(["aircraft.mass", "atmosphere.isa_offset"]), ci, threads=2
        )
        for name in ("impact_probability", "mean_clearance"):
            assert got[name].values[i] == ref[name].values[0], (i, name)


def test_an_isa_parameter_with_a_fixed_density_is_refused():
    with pytest.raises(
        ConfigError,
        match=r"parameters.atmosphere.isa_offset': varies the ISA.*overrides.atmosphere.density: null",
    ):
        expand_designs(
            _cfg(
                {"atmosphere.isa_offset": {"distribution": "uniform", "lower": -5.0, "upper": 5.0}}
            )
        )


def test_unknown_parameters_and_override_sections_are_refused():
    with pytest.raises(ConfigError, match=r"parameters\.turbulence\.altitude': not a parameter"):
        expand_designs(
            _cfg(
                {"turbulence.altitude": {"distribution": "uniform", "lower": 50.0, "upper": 300.0}}
            )
        )
    with pytest.raises(ConfigError, match="overrides': unknown section 'envelope'"):
        _cfg({}, {"envelope": {"realizations": 3}})


def test_the_default_study_has_the_operational_design():
    d = expand_designs(stochsep.load_config("config/config.yaml"))["operational"]
    assert {
        "aircraft.mass",
        "atmosphere.isa_offset",
        "release.velocity.0",
        "release.velocity.1",
        "aircraft.tail.height",
    } <= set(d)
    assert (
        design_config(stochsep.load_config("config/config.yaml"), "operational")["atmosphere"][
            "density"
        ]
        is None
    )


def test_rule_params_carry_dotted_parameter_names_through():
    from stochsep.runs import config_from_params, rule_params

    cfg = stochsep.load_config("config/config.yaml")
    params = rule_params(cfg, "sensitivity_sample")
    assert any(".parameters.[aircraft.mass].lower=35000.0" in p for p in params)
    back = config_from_params(params)
    assert back["sensitivity"]["designs"] == cfg["sensitivity"]["designs"]
    assert "aircraft.mass" in back["sensitivity"]["designs"]["operational"]["parameters"]


def test_a_distribution_leaving_the_keys_range_is_refused():
    bad = {"aircraft.mass": {"distribution": "normal", "mean": 45e3, "std": 1e4}}
    with pytest.raises(
        ConfigError,
        match=r"parameters.aircraft.mass': the distribution's support \[-37200, 127200\] leaves the key's allowed range \[1e-09, inf\] kg",
    ):
        expand_designs(_cfg(bad))
    with pytest.raises(ConfigError, match="not a parameter of the envelope model"):
        expand_designs(
            _cfg({"aero.model": {"distribution": "uniform", "lower": 0.0, "upper": 1.0}})
        )


def test_sobol_over_config_keys_agrees_with_a_brute_force_first_order_estimate():
    """S1 = Var(E[Y | X_i]) / Var(Y) by a double loop, Y the envelope mean clearance."""
    from stochsep.sensitivity import sobol_analyze, sobol_design

    spec = {
        "aircraft.mass": {"distribution": "uniform", "lower": 35e3, "upper": 70e3},
        "release.velocity.1": {"distribution": "uniform", "lower": -2.0, "upper": 0.0},
    }
    cfg = stochsep.load_config(
        {
            "sensitivity": {"grid": {"airspeed": 3, "alpha": 5}},
            "envelope": {"airspeed": [55.0, 75.0]},
        }
    )
    store = {"mass": 41.5, "length": 1.17, "diameter": 0.30}

    def model(x: dict) -> np.ndarray:
        n = len(next(iter(x.values())))
        ds = xr.Dataset(
            {q: ("sample", np.full(n, v)) for q, v in store.items()}
            | {q: ("sample", np.asarray(v, float)) for q, v in x.items()},
            coords={"sample": np.arange(n)},
        )
        return envelope_metrics(ds, cfg, threads=2)["mean_clearance"].values

    design = sobol_design({**spec}, n_base=512, seed=3)
    y = model({q: design[q].values for q in spec})
    out = xr.Dataset({"mean_clearance": ("sample", y)}, coords={"sample": design["sample"]})
    s1 = sobol_analyze(design, out, seed=4, n_resamples=200)["S1"].sel(output="mean_clearance")
    rng = np.random.default_rng(9)
    outer, inner = 100, 20
    lows = {q: (v["lower"], v["upper"]) for q, v in spec.items()}
    for q in spec:
        other = next(k for k in spec if k != q)
        xi = np.repeat(rng.uniform(*lows[q], outer), inner)
        xo = rng.uniform(*lows[other], outer * inner)
        y2 = model({q: xi, other: xo}).reshape(outer, inner)
        # Var(E[Y|X_i]): the variance of the inner means less their own sampling variance
        within = y2.var(axis=1, ddof=1).mean() / inner
        brute = (y2.mean(axis=1).var(ddof=1) - within) / y2.var(ddof=1)
        assert abs(float(s1.sel(parameter=q)) - brute) < 0.08, (
            q,
            float(s1.sel(parameter=q)),
            brute,
        )


def test_a_design_may_name_airspeed_and_alpha():
    from stochsep.engine import evaluate
    from stochsep.sensitivity_model import fraction_below_zero

    v_spec = {"airspeed": {"distribution": "uniform", "lower": 50.0, "upper": 80.0}}
    a_spec = {"alpha": {"distribution": "uniform", "lower": 0.0, "upper": 90.0}}
    cfg = _cfg({**v_spec})
    assert "airspeed" in expand_designs(cfg)["op"]
    store = {"mass": [41.5, 44.0], "length": [1.17, 1.2], "diameter": [0.3, 0.31]}
    ds = xr.Dataset(
        {q: ("sample", v) for q, v in store.items()} | {"airspeed": ("sample", [62.0, 71.0])},
        coords={"sample": [0, 1]},
    )
    got = envelope_metrics(ds, cfg, threads=2)
    a = np.linspace(0.0, 90.0, 7)  # the sensitivity grid's alpha axis (_cfg: 7 points)
    for i in range(2):
        grid = xr.Dataset(
            {q: ("sample", np.full(7, store[q][i])) for q in store}
            | {"airspeed": ("sample", np.full(7, ds["airspeed"].values[i])), "alpha": ("sample", a)}
        )
        c = evaluate(grid, cfg)["min_clearance"].values
        assert got["mean_clearance"].values[i] == pytest.approx(
            np.trapezoid(c, a) / 90.0, rel=1e-12
        )
        assert got["impact_probability"].values[i] == pytest.approx(
            fraction_below_zero(c[None, :], a)[0], abs=1e-12
        )
    # both named: one trajectory per sample, its indicator and clearance
    both = _cfg({**v_spec, **a_spec})
    one = ds.assign(alpha=("sample", [35.0, 80.0]))
    got = envelope_metrics(one, both, threads=2)
    ref = evaluate(one, both)
    np.testing.assert_array_equal(got["mean_clearance"].values, ref["min_clearance"].values)
    np.testing.assert_array_equal(
        got["impact_probability"].values, ref["impact"].values.astype(float)
    )
    with pytest.raises(
        ConfigError,
        match=r"parameters.alpha': the distribution's support \[0, 120\] leaves the key's allowed range \[-90, 90\] degree",
    ):
        expand_designs(_cfg({"alpha": {"distribution": "uniform", "lower": 0.0, "upper": 120.0}}))
