"""The study under each aircraft model: its layout, its numbers by a second method, its verdicts.

The study runs once, on the tiny study (``tests/data/tiny_config.yaml``: a 7 × 19 grid, two
realisations, levels none and strong, release limits of store II on 55-60 m/s). The verdict
tests feed :func:`stochsep.reports.aircraft_models_section` datasets made up by hand.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import stochsep
from stochsep.aircraft_models import (
    MODELS,
    aircraft_models_study,
    model_config,
    models_settings,
)
from stochsep.config import set_key

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "data" / "tiny_config.yaml"


def _tiny(**section):
    cfg = stochsep.load_config(TINY)
    cfg["aircraft_models"] = {**cfg["aircraft_models"], "enabled": True, **section}
    return stochsep.load_config(cfg)


@pytest.fixture(scope="module")
def study():
    """The tiny study under the four models (a cold numba cache: about 1 min more)."""
    cfg = _tiny()
    return cfg, aircraft_models_study(cfg)


# ---------------------------------------------------------------- layout
def _documented_layout() -> dict[str, tuple[tuple[str, ...], str]]:
    """Variable -> (dims, unit) from the table of theory §10.10."""
    text = (REPO / "docs" / "theory" / "10-data-contracts.md").read_text()
    section = text.split("## 10.10 aircraft_models", 1)[1]
    out: dict[str, tuple[tuple[str, ...], str]] = {}
    prev: tuple[str, ...] = ()
    for line in section.splitlines():
        m = re.match(r"^\| (`[^|]+`) \| ([^|]+) \| ([^|]+) \|", line)
        if not m:
            continue
        names = re.findall(r"`([^`]+)`", m.group(1))
        dims_text, unit = m.group(2).strip(), m.group(3).strip()
        for name in names:
            if dims_text == "own":
                dims: tuple[str, ...] = (name,)
            elif dims_text == "scalar":
                dims = ()
            elif dims_text == "same":
                dims = prev
            else:
                dims = tuple(re.findall(r"`([^`]+)`", dims_text))
            out[name] = (dims, unit)
        prev = dims
    return out


def test_the_dataset_has_the_documented_layout(study, tmp_path):
    from stochsep.io import open_dataset, write_netcdf

    _, ds = study
    doc = _documented_layout()
    assert len(doc) > 25  # the table was found
    names = set(ds.variables)
    assert names == set(doc), (sorted(names - set(doc)), sorted(set(doc) - names))
    for name, (dims, unit) in doc.items():
        assert ds[name].dims == dims, name
        if unit != "–":
            assert ds[name].attrs["units"] == unit, name
        assert "long_name" in ds[name].attrs, name
    assert list(ds["model"].values) == ["paper", "downwash", "plunge", "downwash+plunge"]
    # the plunge changes nothing in calm air, where every model is calibrated: the same heights
    h = ds["tail_height"]
    assert float(h.sel(model="plunge")) == float(h.sel(model="paper"))
    assert float(h.sel(model="downwash+plunge")) == float(h.sel(model="downwash"))
    assert list(ds["turbulence"].values) == ["none", "strong"]
    assert list(ds["release_store"].values) == ["II"]
    for key in ("Conventions", "config_sha256", "design_note", "grid", "calibration_target"):
        assert key in ds.attrs
    assert ds.attrs["main_design"] == 1 and ds.attrs["grid"] == "7 x 19"
    back = open_dataset(write_netcdf(ds, tmp_path / "am.nc"))
    xr.testing.assert_identical(back.drop_attrs(), ds.drop_attrs())


# ---------------------------------------------------------------- the numbers, a second time
def _grid_estimates(samples: xr.Dataset, ev: xr.Dataset, cfg) -> dict:
    """Every (store, level)'s trapezoid estimate and s.e. from per-trajectory strikes, by hand."""
    env = cfg["envelope"]
    nv, na = env["grid"]["airspeed"], env["grid"]["alpha"]
    (v0, v1), (a0, a1) = env["airspeed"], env["alpha"]

    def axis(n):
        w = np.ones(n)
        w[0] = w[-1] = 0.5
        return w / w.sum()

    iv = np.rint((samples["airspeed"].values - v0) / (v1 - v0) * (nv - 1)).astype(int)
    ia = np.rint((samples["alpha"].values - a0) / (a1 - a0) * (na - 1)).astype(int)
    w = axis(nv)[iv] * axis(na)[ia]
    hit = ev["impact"].values.astype(float)
    out = {}
    for st in dict.fromkeys(samples["store"].values):
        for lv in dict.fromkeys(samples["turbulence"].values):
            m = (samples["store"].values == st) & (samples["turbulence"].values == lv)
            key = iv[m] * na + ia[m]
            pts = np.unique(key)
            mean = np.array([hit[m][key == k].mean() for k in pts])
            var = np.array(
                [hit[m][key == k].var(ddof=1) if (key == k).sum() > 1 else 0.0 for k in pts]
            )
            n = np.array([(key == k).sum() for k in pts])
            wp = np.array([w[m][key == k][0] for k in pts])
            out[(str(st), str(lv))] = (
                float(np.sum(wp * mean)),
                float(np.sqrt(np.sum(wp**2 * var / n))),
            )
    return out


def _at_height(cfg, model, height):
    return stochsep.load_config(set_key(model_config(cfg, model), "aircraft.tail.height", height))


def test_the_paper_model_is_the_main_runs_table_by_a_second_method(study):
    from stochsep.sampling import envelope_design

    cfg, ds = study
    h = float(ds["tail_height"].sel(model="paper"))
    mcfg = _at_height(cfg, "paper", h)
    assert mcfg["aircraft"]["flow_field"]["model"] == "none"
    samples = envelope_design(mcfg)
    ev = stochsep.evaluate(samples, mcfg)
    assert ev["flyable"].values.all()
    est = _grid_estimates(samples, ev, mcfg)
    c = ds.sel(model="paper")
    for (st, lv), (p, se) in est.items():
        assert float(c["impact_probability"].sel(store=st, turbulence=lv)) == pytest.approx(
            p, abs=1e-12
        )
        if lv != "none":
            calm = est[(st, "none")][0]
            eff = c.sel(store=st, turbulence=lv)
            assert float(eff["turbulence_effect"]) == pytest.approx(p - calm, abs=1e-12)
            assert float(eff["turbulence_effect_se"]) == pytest.approx(se, rel=1e-9)
            assert float(eff["mc_se"]) == pytest.approx(se, rel=1e-9)
    # the calibration case at the fitted height gives the calibrated probability
    cal = (cfg["calibrate"]["store"], cfg["calibrate"]["level"])
    assert float(c["calibrated_probability"]) == pytest.approx(est[cal][0], abs=1e-12)
    assert abs(est[cal][0] - cfg["calibrate"]["target"]) < 0.02


def test_the_release_limits_are_the_release_stage_at_the_models_height(study):
    from stochsep.release import release_study

    cfg, ds = study
    for model in ds["model"].values:
        mcfg = _at_height(cfg, str(model), float(ds["tail_height"].sel(model=model)))
        mcfg["release_limit"] = {**mcfg["release_limit"], "targets": [0.01]}
        mcfg["release_limit"]["levels"] = ["none", "strong"]
        rel = release_study(stochsep.load_config(mcfg))
        got = ds.sel(model=model)
        for lv in ("none", "strong"):
            r = rel.sel(store="II", turbulence=lv)
            g = got.sel(release_store="II", release_turbulence=lv)
            np.testing.assert_array_equal(g["release_ci_upper"].values, r["ci_upper"].values)
            lim = float(r["release_limit"].sel(target=0.01))
            np.testing.assert_equal(float(g["release_limit"]), lim)
            # the interval's upper end by hand: the first airspeed above the limit proven above
            v, lo = r["airspeed"].values, r["ci_lower"].values
            above = [x for x, y in zip(v, lo, strict=True) if y > 0.01 and not x <= lim]
            assert float(g["release_limit_upper"]) == (above[0] if above else math.inf)


def test_the_change_between_models_is_paired_over_the_shared_gusts(study):
    from stochsep.sampling import envelope_design

    cfg, ds = study
    samples = envelope_design(cfg)
    hits = {}
    for model in ("paper", "downwash"):
        mcfg = _at_height(cfg, model, float(ds["tail_height"].sel(model=model)))
        hits[model] = stochsep.evaluate(samples, mcfg)["impact"].values.astype(float)
    est = _grid_estimates(
        samples, xr.Dataset({"impact": ("sample", hits["downwash"] - hits["paper"])}), cfg
    )
    for st in ds["store"].values:
        d = ds.sel(store=st, turbulence="strong")
        dp = d["effect_change"].sel(model="downwash", base_model="paper")
        eff = d["turbulence_effect"]
        assert float(dp) == pytest.approx(
            float(eff.sel(model="downwash") - eff.sel(model="paper")), abs=1e-15
        )
        se = float(d["effect_change_se"].sel(model="downwash", base_model="paper"))
        assert se == pytest.approx(est[(str(st), "strong")][1], rel=1e-9)
        back = d.sel(model="paper", base_model="downwash")
        assert float(back["effect_change"]) == pytest.approx(-float(dp), abs=1e-15)
        assert float(back["effect_change_se"]) == se
        assert float(d["effect_change_se"].sel(model="paper", base_model="paper")) == 0.0
    assert np.isnan(ds["effect_change_se"].sel(turbulence="none")).all()


def test_the_downwash_model_sets_the_flow_field_alone():
    cfg = stochsep.load_config({"aircraft": {"flow_field": {"model": "horseshoe"}}})
    paper_cfg = model_config(cfg, "paper")
    down = model_config(cfg, "downwash")
    assert paper_cfg["aircraft"]["flow_field"]["model"] == "none"  # the study's is overridden
    assert down["aircraft"]["flow_field"]["model"] == "horseshoe"
    same = {k: v for k, v in down["aircraft"].items() if k != "flow_field"}
    assert same == {k: v for k, v in paper_cfg["aircraft"].items() if k != "flow_field"}
    assert set(MODELS) == {"paper", "downwash", "plunge", "downwash+plunge"}
    plunge = model_config(cfg, "plunge")
    both = model_config(cfg, "downwash+plunge")
    assert plunge["aircraft"]["gust_response"] == "plunge" == both["aircraft"]["gust_response"]
    assert paper_cfg["aircraft"]["gust_response"] == "none" == down["aircraft"]["gust_response"]
    assert plunge["aircraft"]["flow_field"]["model"] == "none"
    assert both["aircraft"]["flow_field"]["model"] == "horseshoe"


def test_the_relative_motion_is_the_clearance_change_by_a_second_method(study):
    """clearance_change_sd against the trajectories evaluated here and matched by their inputs."""
    import pandas as pd

    from stochsep.sampling import envelope_design

    cfg, ds = study
    samples = envelope_design(cfg)
    for model in ("paper", "plunge"):
        mcfg = _at_height(cfg, model, float(ds["tail_height"].sel(model=model)))
        ev = stochsep.evaluate(samples, mcfg)
        df = pd.DataFrame(
            {
                "store": samples["store"].values.astype(str),
                "level": samples["turbulence"].values.astype(str),
                "v": samples["airspeed"].values,
                "a": samples["alpha"].values,
                "c": ev["min_clearance"].values,
                "fly": ev["flyable"].values.astype(bool),
            }
        )
        df = df[df["fly"]]
        calm = df[df["level"] == "none"].set_index(["store", "v", "a"])["c"]
        for st in ds["store"].values:
            turb = df[(df["store"] == str(st)) & (df["level"] == "strong")]
            keys = [(str(st), v, a) for v, a in zip(turb["v"], turb["a"], strict=True)]
            d = turb["c"].values - calm.loc[keys].values
            got = float(ds["clearance_change_sd"].sel(model=model, store=st, turbulence="strong"))
            assert got == pytest.approx(float(np.std(d, ddof=1)), rel=1e-12)
            assert 0.05 < got < 5.0
        assert np.isnan(ds["clearance_change_sd"].sel(model=model, turbulence="none")).all()
    # the plunge moves the tail with the gusts: the spread differs from the paper model's
    a, b = (
        ds["clearance_change_sd"].sel(model=m, turbulence="strong") for m in ("paper", "plunge")
    )
    assert np.all(a.values != b.values)


def test_settings_take_the_main_runs_design_unless_told():
    s = models_settings(_tiny())
    assert s.grid == {"airspeed": 7, "alpha": 19} and s.realizations == 2 and s.main_design
    assert s.budget == 8192 and s.levels == ("none", "strong") and s.target == 0.01
    c = models_settings(_tiny(grid={"airspeed": 5, "alpha": 7}, release={"budget": 16384}))
    assert not c.main_design and c.grid == {"airspeed": 5, "alpha": 7} and c.budget == 16384


# ---------------------------------------------------------------- bad configs
@pytest.mark.parametrize(
    ("section", "pattern"),
    [
        (
            {"models": ["wake"]},
            r"'aircraft_models\.models\[0\]': 'wake' is not allowed; expected one of 'paper', "
            r"'downwash', 'plunge', 'downwash\+plunge'",
        ),
        ({"models": ["paper", "paper"]}, r"'aircraft_models\.models'"),
        ({"models": []}, r"'aircraft_models\.models'"),
        ({"release": {"levels": ["calm"]}}, r"'aircraft_models\.release\.levels\[0\]'"),
        ({"release": {"target": 1.5}}, r"'aircraft_models\.release\.target'"),
        ({"realizations": 0}, r"'aircraft_models\.realizations'"),
        ({"grid": {"airspeed": 7}}, r"'aircraft_models\.grid'"),
    ],
)
def test_a_bad_section_is_refused_naming_the_key(section, pattern):
    with pytest.raises(stochsep.ConfigError, match=pattern):
        stochsep.load_config({"aircraft_models": section})


def test_an_unknown_model_is_refused_even_when_the_stage_is_off():
    with pytest.raises(stochsep.ConfigError, match=r"aircraft_models\.models\[0\]"):
        stochsep.load_config({"aircraft_models": {"enabled": False, "models": ["wake"]}})


def test_the_calibration_store_must_be_a_store_when_enabled():
    stores = {"stores": {"bundle": {"mass": 90.0, "length": 1.4, "diameter": 0.6}}}
    off = {"calibrate": {"enabled": False}, "figures": {"examples": []}, "variants": {}}
    stochsep.load_config({**stores, **off})  # the section is off by default
    with pytest.raises(stochsep.ConfigError, match=r"'calibrate\.store': 'I' is not one of"):
        stochsep.load_config({**stores, **off, "aircraft_models": {"enabled": True}})


def test_the_rule_reads_its_sections_and_not_the_calibration_switch():
    from stochsep.runs import config_from_params, rule_params

    cfg = stochsep.load_config(REPO / "config" / "config.yaml")
    assert cfg["aircraft_models"]["enabled"]  # the default study runs it
    part = config_from_params(rule_params(cfg, "aircraft_models"))
    assert part["aircraft_models"] == cfg["aircraft_models"]
    assert part["calibrate"]["enabled"] is False
    for key in ("target", "store", "level", "bracket", "tolerance", "grid"):
        assert part["calibrate"][key] == cfg["calibrate"][key]
    assert part["envelope"] == cfg["envelope"] and part["release_limit"] == cfg["release_limit"]


# ---------------------------------------------------------------- the verdicts, made up
def made_up(
    *,
    models=("paper", "downwash"),
    effects=("downwash",),
    on=None,
    calm=None,
    effect=None,
    effect_se=0.0005,
    change_se=0.0004,
    limits=None,
) -> xr.Dataset:
    """A made-up study of stores I-III, levels none and strong, one release level (none).

    ``calm``: model -> {store: calm P}; ``effect``: model -> {store: turbulence effect};
    ``limits``: model -> (release_limit, release_limit_upper) of store I, m/s.
    """
    on = on or {"paper": (), "downwash": ("downwash",)}
    stores, levels = ["I", "II", "III"], ["none", "strong"]
    calm = calm or {m: {"I": 0.1943, "II": 0.24, "III": 0.10} for m in models}
    effect = effect or {m: {"I": -0.004, "II": -0.005, "III": 0.008} for m in models}
    limits = limits or {m: (61.0, 62.0) for m in models}
    nm = len(models)
    p = np.zeros((nm, 3, 2))
    e = np.full((nm, 3, 2), np.nan)
    for i, m in enumerate(models):
        for j, st in enumerate(stores):
            p[i, j, 0] = calm[m][st]
            e[i, j, 1] = effect[m][st]
            p[i, j, 1] = calm[m][st] + effect[m][st]
    se = np.where(np.isnan(e), np.nan, effect_se)
    sig = (np.abs(np.nan_to_num(e)) > 1.96 * effect_se).astype(np.int8)
    change = e[:, None] - e[None, :]
    pair_se = np.where(np.isnan(change), np.nan, change_se)
    for i in range(nm):
        pair_se[i, i] = np.where(np.isnan(change[i, i]), np.nan, 0.0)
    paper_p = np.array([[0.1943, 0.2207], [0.2609, 0.2741], [0.1128, 0.1367]])
    dims = ("model", "store", "turbulence")
    rdims = ("model", "release_store", "release_turbulence")
    lim = np.array([[[limits[m][0]]] for m in models])
    up = np.array([[[limits[m][1]]] for m in models])
    flags = np.array([[int(x in on[m]) for x in effects] for m in models], dtype=np.int8)
    return xr.Dataset(
        {
            "effect_on": (("model", "effect"), flags),
            "model_keys": ("model", [f"keys of {m}" for m in models]),
            "tail_height": ("model", np.linspace(-0.8, -1.5, nm)),
            "calibrated_probability": ("model", np.full(nm, 0.1943)),
            "impact_probability": (dims, p),
            "ci_lower": (dims, p - 0.001),
            "ci_upper": (dims, p + 0.001),
            "mc_se": (dims, np.where(np.isnan(e), 0.0, effect_se)),
            "discretisation": (dims, np.full((nm, 3, 2), 0.001)),
            "turbulence_effect": (dims, e),
            "turbulence_effect_se": (dims, se),
            "effect_significant": (dims, sig),
            "paper_probability": (("store", "turbulence"), paper_p),
            "effect_change": (("model", "base_model", "store", "turbulence"), change),
            "effect_change_se": (("model", "base_model", "store", "turbulence"), pair_se),
            "release_limit": (rdims, lim),
            "release_limit_upper": (rdims, up),
        },
        coords={
            "model": list(models),
            "base_model": list(models),
            "store": stores,
            "turbulence": levels,
            "effect": list(effects),
            "release_store": ["I"],
            "release_turbulence": ["none"],
            "airspeed": np.arange(45.0, 81.0),
            "target": 0.01,
        },
        attrs={
            "confidence": 0.95,
            "calibration_store": "I",
            "calibration_level": "none",
            "calibration_target": 0.1943,
            "calibration_key": "aircraft.tail.height",
            "design_note": "made up",
            "release_confidence": 0.95,
            "release_budget": 8192,
        },
    )


def _section(ds) -> str:
    from stochsep.reports import aircraft_models_section

    return "\n".join(aircraft_models_section(ds))


def test_downwash_bringing_a_calm_cell_nearer_or_further_flips_the_sentence():
    base = {"I": 0.1943, "II": 0.24, "III": 0.10}
    nearer = made_up(calm={"paper": base, "downwash": {**base, "II": 0.25}})
    text = _section(nearer)
    assert (
        "moves store II's calm cell from 24.00 % to 25.00 % (paper 26.09 %): **nearer** the "
        "paper (2.09 → 1.09 points off), a change of +1.00 points, more than the two "
        "discretisation estimates together (± 0.10, ± 0.10)."
    ) in text
    assert "store III's calm cell from 10.00 % to 10.00 % (paper 11.28 %): **no nearer**" in text
    assert (
        "brings 1 of the 2 calm cells that are not fitted nearer the paper (store II), leaving "
        "store III as far; store I's is the calibration's in both models."
    ) in text
    further = made_up(calm={"paper": base, "downwash": {**base, "II": 0.2305}})
    text = _section(further)
    assert "from 24.00 % to 23.05 % (paper 26.09 %): **further from** the paper" in text
    assert "brings 0 of the 2 calm cells" in text
    small = made_up(calm={"paper": base, "downwash": {**base, "II": 0.2415}})
    assert "a change of +0.15 points, less than the two discretisation" in _section(small)
    assert "store I's calm cell" not in text  # the calibration's cell is not judged


def test_the_turbulence_effect_verdict_follows_the_numbers():
    e = {"I": -0.004, "II": -0.005, "III": 0.008}
    grows = made_up(effect={"paper": e, "downwash": {**e, "III": 0.012}})
    text = _section(grows)
    assert "grows it in 1 of the 3 turbulent cells (III/strong (+0.80 → +1.20))" in text
    assert "shrinks it in 0;" in text and "interval in 2." in text
    assert "changes the sign of the turbulence effect **nowhere**" in text
    shrinks = made_up(effect={"paper": e, "downwash": {**e, "I": -0.001}})
    assert "shrinks it in 1 (I/strong (-0.40 → -0.10))" in _section(shrinks)
    flips = made_up(effect={"paper": e, "downwash": {**e, "II": 0.005}})
    text = _section(flips)
    assert "It **changes the sign** of the turbulence effect in II/strong" in text
    assert "reverses it in 1 (II/strong (-0.50 → +0.50))" in text
    # a change inside its paired interval is no change, however the point estimates move
    wide = made_up(effect={"paper": e, "downwash": {**e, "III": 0.0085}}, change_se=0.004)
    assert "grows it in 0 of the 3" in _section(wide)
    # an effect not distinguishable from zero leaves its sign open
    faint = made_up(effect={"paper": e, "downwash": {**e, "II": 0.0002}})
    assert "in II/strong one of them is not, so the sign there is open" in _section(faint)


def test_the_plunge_is_reported_not_yet_run_until_a_pair_isolates_it():
    text = _section(made_up())
    assert text.count("**The aircraft's plunge in the same turbulence**: not yet run.") == 2
    assert "whether it shrinks or grows the turbulence effect" in text
    # once the models exist, the same functions answer (here: the plunge shrinks store III's)
    models = ("paper", "downwash", "plunge", "downwash+plunge")
    on = {
        "paper": (),
        "downwash": ("downwash",),
        "plunge": ("plunge",),
        "downwash+plunge": ("downwash", "plunge"),
    }
    e = {"I": -0.004, "II": -0.005, "III": 0.008}
    full = made_up(
        models=models,
        effects=("downwash", "plunge"),
        on=on,
        effect={"paper": e, "downwash": e, "plunge": {**e, "III": 0.004}, "downwash+plunge": e},
    )
    text = _section(full)
    assert "not yet run" not in text
    assert (
        "plunge in the same turbulence (`paper` → `plunge`), turbulence effect in points: " in text
    )
    assert "shrinks it in 1 (III/strong (+0.80 → +0.40))" in text
    assert "(`downwash` → `downwash+plunge`)" in text
    assert "(`plunge` → `downwash+plunge`)" in text  # the downwash, with the plunge on


def test_a_release_limit_moved_beyond_its_interval_is_said_so():
    within = made_up(limits={"paper": (61.0, 62.0), "downwash": (62.0, 63.0)})
    text = _section(within)
    assert "moves 0 of the 1 release limits at P ≤ 10⁻² by more than their intervals" in text
    assert "Within their intervals: store I none 61 m/s (61–62) → 62 m/s (62–63), +1 m/s." in text
    beyond = made_up(limits={"paper": (61.0, 62.0), "downwash": (63.0, 64.0)})
    text = _section(beyond)
    assert (
        "moves 1 of the 1 release limits at P ≤ 10⁻² by more than their intervals (the two "
        "intervals do not overlap): store I none 61 m/s (61–62) → 63 m/s (63–64), +2 m/s."
    ) in text
    low = made_up(limits={"paper": (math.nan, 46.0), "downwash": (50.0, math.inf)})
    text = _section(low)
    assert "none on the axis (< 45–46) → 50 m/s (50–> 80), a shift off the axis" in text
    assert "moves 1 of the 1" in text


def test_the_summary_carries_the_section():
    import pandas as pd

    from stochsep.reports import study_summary

    table = pd.DataFrame(
        {
            "store": ["I"],
            "turbulence": ["none"],
            "run": ["envelope"],
            "n_trials": [10],
            "impact_percent": [19.4],
            "mc_se_percent": [0.0],
            "discretisation_percent": [0.02],
            "effect_points": [np.nan],
            "effect_se_points": [np.nan],
            "effect_significant": [False],
            "paper_percent": [19.43],
            "difference_points": [-0.03],
            "quadrature": ["trapezoid on the 7 x 19 grid"],
        }
    )
    text = study_summary(table, None, aircraft_models=made_up())
    assert "## The aircraft's own effects: the study under each aircraft model" in text
    assert "| paper | -0.800 | 19.43 |" in text


def test_the_figure_is_written(tmp_path):
    from stochsep.plots import plot_aircraft_models, save_figure

    ds = made_up(limits={"paper": (math.nan, 46.0), "downwash": (50.0, math.inf)})
    for ext in ("png", "svg"):
        path = save_figure(plot_aircraft_models(ds), tmp_path / f"am.{ext}")
        assert path.stat().st_size > 1000


# ---------------------------------------------------------------- the pieces reused
def test_cell_weights_are_the_envelope_estimates_weights():
    from stochsep.quadrature import cell_weights, envelope_estimates
    from stochsep.sampling import design_points

    d = design_points(stochsep.load_config(TINY))
    rng = np.random.default_rng(3)
    n = d["realizations"].values
    k = rng.integers(0, n + 1)
    st = d.assign(n_trials=("point", n), n_impacts=("point", k))
    for fly_from in (None, 60.0):  # every airspeed flyable; only those from 60 m/s
        if fly_from is not None:
            fly = d["airspeed"].values >= fly_from
            st = st.assign(
                n_flyable=("point", np.where(fly, n, 0)),
                n_flyable_impacts=("point", np.where(fly, k, 0)),
            )
        e = envelope_estimates(st).set_index(["store", "turbulence"])
        for (s, lv), row in e.iterrows():
            rows, w = cell_weights(st, s, lv)
            assert w.sum() == pytest.approx(1.0, abs=1e-12)
            assert float(np.sum(w * k[rows] / n[rows])) == pytest.approx(
                row["probability"], abs=1e-14
            )


def test_release_limit_upper_is_the_first_airspeed_proven_above():
    from stochsep.release import release_limit_upper

    v = np.arange(50.0, 56.0)
    lo = np.array([[0.0, 0.0, 0.005, 0.02, 0.03, 0.04], [0.02] * 6, [0.0] * 6])
    up = np.array([[0.005, 0.009, 0.02, 0.05, 0.06, 0.07], [0.05] * 6, [0.005] * 6])
    lim = np.array([51.0, np.nan, 55.0])
    ds = xr.Dataset(
        {
            "ci_lower": (("store", "turbulence", "airspeed"), lo[:, None, :]),
            "ci_upper": (("store", "turbulence", "airspeed"), up[:, None, :]),
            "release_limit": (("store", "turbulence", "target"), lim[:, None, None]),
        },
        coords={"store": ["a", "b", "c"], "turbulence": ["none"], "airspeed": v, "target": [0.01]},
    )
    got = release_limit_upper(ds).sel(turbulence="none", target=0.01).values
    # a: 52 undecided (0.005 < 0.01 < 0.02), 53 proven above; b: below the axis, 50 above;
    # c: safe over the whole axis, none proven above
    np.testing.assert_array_equal(got, [53.0, 50.0, math.inf])
