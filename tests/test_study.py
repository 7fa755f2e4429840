"""Streamed studies: the implicit samples, the per-point reduction and its exactness."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import xarray as xr

import stochsep
from stochsep.sampling import design_points, envelope_design, n_trajectories, samples_of
from stochsep.study import (
    CLEARANCE_QUANTUM,
    clearance_moments,
    combine_partials,
    histogram_edges,
    record_mask,
    records_plan,
    reduce_block,
    run_config,
    run_selection,
    run_trajectories,
    runs,
)

EDGES = histogram_edges({"histogram": {"lower": -1.0, "upper": 1.0, "width": 0.5}})


def _random_block(rng, n, n_points):
    point = np.sort(rng.integers(0, n_points, n))
    c = rng.normal(0.3, 0.8, n)
    return point, c <= 0, c


def test_reduce_block_against_plain_numpy():
    rng = np.random.default_rng(1)
    point, impact, c = _random_block(rng, 5000, 40)
    st = reduce_block(point, impact, c, EDGES)
    pts = st["point"].values
    for j, p in enumerate(pts):
        m = point == p
        assert st["n_trials"].values[j] == m.sum()
        assert st["n_impacts"].values[j] == impact[m].sum()
        assert st["clearance_min"].values[j] == c[m].min()
        hist = np.histogram(c[m], bins=np.concatenate([[-np.inf], EDGES, [np.inf]]))[0]
        np.testing.assert_array_equal(st["clearance_histogram"].values[j], hist)
    s1, s2 = clearance_moments(st)
    n = st["n_trials"].values
    sums = np.array([c[point == p].sum() for p in pts])
    sq = np.array([(c[point == p] ** 2).sum() for p in pts])
    assert np.all(np.abs(s1 - sums) <= n * CLEARANCE_QUANTUM / 2 + 1e-12)
    assert np.all(np.abs(s2 - sq) <= n * CLEARANCE_QUANTUM / 2 + 1e-12)


@pytest.mark.parametrize("cuts", [[], [1], [17, 2500, 2501], [1, 2, 3, 4999]])
def test_partials_combine_exactly_under_any_split(cuts):
    """Integer fixed-point sums: any chunking, in any order, gives the same statistics."""
    rng = np.random.default_rng(2)
    point, impact, c = _random_block(rng, 5000, 40)
    whole = reduce_block(point, impact, c, EDGES)
    bounds = [0, *cuts, point.size]
    parts = [
        reduce_block(point[a:b], impact[a:b], c[a:b], EDGES) for a, b in itertools.pairwise(bounds)
    ]
    xr.testing.assert_identical(combine_partials(parts[::-1]).drop_attrs(), whole.drop_attrs())


def test_float_sums_would_not_be_split_invariant():
    """Why fixed point: plain float sums of the same numbers depend on the grouping."""
    rng = np.random.default_rng(3)
    c = rng.normal(0.3, 0.8, 10000)
    assert c.sum() != c[:3333].sum() + c[3333:].sum() or c.sum() != c[:7].sum() + c[7:].sum()


def test_implicit_samples_equal_the_materialised_table():
    cfg = stochsep.load_config(
        {
            "study": "s",
            "envelope": {
                "design": "lhs",
                "n_points": 37,
                "realizations": 3,
                "levels": ["none", "weak"],
            },
        }
    )
    d = design_points(cfg)
    full = envelope_design(cfg)
    n = n_trajectories(d)
    assert n == full.sizes["sample"] == 3 * 37 * (1 + 3)
    for lo, hi in [(0, n), (5, 6), (36, 200), (n - 1, n)]:
        xr.testing.assert_identical(
            samples_of(d, lo, hi).drop_attrs(), full.isel(sample=slice(lo, hi)).drop_attrs()
        )
    with pytest.raises(stochsep.InputError, match="outside"):
        samples_of(d, 0, n + 1)


@pytest.mark.parametrize(
    "env",
    [
        {"design": "grid", "grid": {"airspeed": 3, "alpha": 5}, "realizations": 4},
        {"design": "sobol", "n_points": 17, "realizations": 2, "levels": ["weak", "none"]},
    ],
)
def test_run_sizes_from_the_config_equal_the_designs(env):
    cfg = stochsep.load_config(
        {"envelope": env, "variants": {"v": {"stores": ["II"], "levels": ["strong"]}}}
    )
    for run in runs(cfg):
        stores, levels = run_selection(cfg, run)
        d = design_points(cfg, stores=stores, levels=levels)
        assert run_trajectories(cfg, run) == n_trajectories(d) == d.attrs["n_trajectories"]


def test_records_plans():
    rec = {"mode": "auto", "every": 10, "max_trajectories": 100}
    assert records_plan(rec, 100) == ("all", 1)
    assert records_plan(rec, 101) == ("none", 0)
    assert records_plan({**rec, "mode": "every"}, 10**9) == ("every", 10)
    assert records_plan({**rec, "mode": "none"}, 1) == ("none", 0)
    r = np.arange(25)
    np.testing.assert_array_equal(np.flatnonzero(record_mask(r, ("every", 10))), [0, 10, 20])
    assert record_mask(r, ("none", 0)) is None


@pytest.mark.parametrize(
    "bad, key",
    [
        ({"records": {"mode": "some"}}, "records.mode"),
        ({"records": {"every": 0}}, "records.every"),
        ({"records": {"max_trajectories": -1}}, "records.max_trajectories"),
        ({"records": {"sample": 3}}, "records"),
        ({"statistics": {"histogram": {"width": 0}}}, "statistics.histogram.width"),
        ({"statistics": {"histogram": {"lower": 1.0, "upper": 0.0}}}, "statistics.histogram"),
        ({"statistics": {"histogram": {"width": 0.3}}}, "statistics.histogram"),
        ({"variants": {"x": {"stores": ["IV"]}}}, "variants.x.stores"),
        ({"variants": {"x": {"aero": {"modell": "hoerner"}}}}, "variants.x.aero"),
        ({"variants": {"envelope": {}}}, "variants.envelope"),
        ({"scatter": {"evaluate": 0}}, "scatter.evaluate"),
    ],
)
def test_bad_scale_settings_name_the_key(bad, key):
    with pytest.raises(stochsep.ConfigError, match=key.replace(".", r"\.")):
        stochsep.load_config(bad)


def test_variants_are_declared_runs():
    cfg = stochsep.load_config(
        {"variants": {"calm-heavy": {"aircraft": {"mass": 60000.0}, "levels": ["none"]}}}
    )
    assert runs(cfg) == ["envelope", "calm-heavy"]
    assert run_config(cfg, "calm-heavy")["aircraft"]["mass"] == 60000.0
    assert run_config(cfg, "envelope")["aircraft"]["mass"] == 45000.0
    assert run_selection(cfg, "calm-heavy") == (["I", "II", "III"], ["none"])
    # the default: the paper's Figure 5 run, from cfd_paper
    d = stochsep.load_config(None)
    assert runs(d) == ["envelope", "cfd-paper"]
    assert run_config(d, "cfd-paper")["aero"]["model"] == "cfd-paper"
    assert run_selection(d, "cfd-paper") == (["II"], ["strong"])
    with pytest.raises(stochsep.ConfigError, match=r"variants\.bad"):
        run_config(stochsep.load_config({"variants": {"bad": {"aero": {"k": -1}}}}), "bad")


def test_rule_configs_of_a_study_of_other_stores_load():
    """Each rule's partial config loads for a study whose stores are not the paper's."""
    from stochsep.runs import RULE_SECTIONS, config_from_params, rule_params

    cfg = stochsep.load_config(
        {
            "stores": {"bundle": {"mass": 90.0, "length": 1.4, "diameter": 0.6}},
            "figures": {"examples": [{"store": "bundle", "airspeed": 70.0, "alpha": 55.0}]},
            "calibrate": {"enabled": False},
            "sensitivity": {"designs": {"b": {"kind": "relative", "stores": ["bundle"]}}},
        }
    )
    assert runs(cfg) == ["envelope"]
    for rule in RULE_SECTIONS:
        part = config_from_params(rule_params(cfg, rule))
        for key in ("stores", "figures", "sensitivity"):
            if any(s == key or s.startswith(key + ".") for s in RULE_SECTIONS[rule]):
                assert part[key] == cfg[key] or key == "sensitivity", (rule, key)


def test_rule_configs_of_a_study_calibrating_its_own_store_load():
    """A rule that does not read the calibration is not refused for its default store I."""
    from stochsep.runs import RULE_SECTIONS, config_from_params, rule_params

    cfg = stochsep.load_config(
        {
            "stores": {"bundle": {"mass": 90.0, "length": 1.4, "diameter": 0.6}},
            "figures": {"examples": []},
            "calibrate": {"store": "bundle"},
            "sensitivity": {"designs": {"b": {"kind": "relative", "stores": ["bundle"]}}},
        }
    )
    with pytest.raises(stochsep.ConfigError, match=r"'calibrate\.store': 'I' is not one of"):
        stochsep.load_config({**cfg, "calibrate": {"store": "I"}})
    for rule in RULE_SECTIONS:
        part = config_from_params(rule_params(cfg, rule))
        assert part["calibrate"]["enabled"] == (rule == "calibrate"), rule
