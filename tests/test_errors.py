"""Every ConfigError and InputError path, through the API and the CLI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import stochsep
from stochsep import ConfigError, InputError
from stochsep.cli import main
from stochsep.io import write_netcdf
from tests.conftest import make_samples

BAD_CONFIGS = [
    ({"aircraft": {"mass": -1}}, "aircraft.mass"),
    ({"aircraft": {"wing_area": 0}}, "aircraft.wing_area"),
    ({"aircraft": {"cl_alpha": "x"}}, "aircraft.cl_alpha"),
    ({"aircraft": {"pitch_attitude": 45}}, "aircraft.pitch_attitude"),
    ({"aircraft": {"tail": {"leading_edge": [1.0]}}}, "aircraft.tail.leading_edge"),
    ({"aircraft": {"tail": {"trailing_edge": [-5.0, -0.85]}}}, "aircraft.tail.trailing_edge"),
    ({"aircraft": {"tail": {"thickness": -0.1}}}, "aircraft.tail.thickness"),
    ({"atmosphere": {"density": 0}}, "atmosphere.density"),
    ({"atmosphere": {"altitude": 20000}}, "atmosphere.altitude"),
    ({"atmosphere": {"isa_offset": 99}}, "atmosphere.isa_offset"),
    ({"aero": {"model": "panel"}}, "aero.model"),
    ({"aero": {"k": -1}}, "aero.k"),
    ({"aero": {"cd0": -0.1}}, "aero.cd0"),
    ({"aero": {"delta_cd0": "a"}}, "aero.delta_cd0"),
    ({"aero": {"hold": "roll"}}, "aero.hold"),
    ({"aero": {"model": "tabulated"}}, "aero.table"),
    ({"aero": {"model": "tabulated", "table": "/nonexistent.csv"}}, "aero.table"),
    ({"integration": {"dt": 0}}, "integration.dt"),
    ({"integration": {"t_max": -1}}, "integration.t_max"),
    ({"seed": -1}, "seed"),
    ({"seed": 1.5}, "seed"),
    ({"aircraft": {"bogus": 1}}, "aircraft"),
    ({"turbulence": {"level": "severe"}}, "turbulence.level"),
]


@pytest.mark.parametrize(("cfg", "key"), BAD_CONFIGS)
def test_config_errors_name_the_key(cfg, key):
    with pytest.raises(ConfigError) as exc:
        stochsep.load_config(cfg)
    assert f"'{key}'" in str(exc.value)


def test_config_error_states_value_and_range():
    with pytest.raises(
        ConfigError, match=r"'aircraft\.mass': -5 is not allowed; expected a number in \(0, "
    ):
        stochsep.load_config({"aircraft": {"mass": -5}})
    with pytest.raises(ConfigError, match="one of 'hoerner', 'tabulated', 'cfd-paper'"):
        stochsep.load_config({"aero": {"model": "x"}})


def test_unreadable_config_file(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("aircraft: [unclosed\n")
    with pytest.raises(ConfigError, match="not readable YAML"):
        stochsep.load_config(p)
    with pytest.raises(ConfigError, match="does not exist"):
        stochsep.load_config(tmp_path / "missing.yaml")


def test_loaded_config_reloads_unchanged(tmp_path):
    cfg = stochsep.load_config({"aircraft": {"mass": 40000}})
    assert stochsep.load_config(cfg) == cfg
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump({"aircraft": {"mass": 40000}}))
    assert stochsep.load_config(p) == cfg


GOOD = {"mass": 33.0, "length": 0.9, "diameter": 0.3, "airspeed": 60.0, "alpha": 40.0}
BAD_INPUTS = [
    ("mass", 0.0),
    ("mass", -1.0),
    ("length", 0.0),
    ("diameter", -0.3),
    ("airspeed", 0.0),
    ("airspeed", -50.0),
    ("alpha", 90.5),
    ("alpha", -91.0),
    ("mass", np.nan),
    ("alpha", np.inf),
    ("airspeed", -np.inf),
]


@pytest.mark.parametrize(("name", "value"), BAD_INPUTS)
def test_input_errors_name_variable_and_first_bad_index(name, value):
    vals = {k: np.full(6, v) for k, v in GOOD.items()}
    vals[name][3] = value
    vals[name][5] = value
    with pytest.raises(InputError) as exc:
        stochsep.evaluate(make_samples(**vals))
    msg = str(exc.value)
    assert f"'{name}'" in msg and "sample index 3" in msg


def test_missing_variable_and_bad_turbulence_level():
    ds = make_samples(**GOOD).drop_vars("diameter")
    with pytest.raises(InputError, match="'diameter': missing"):
        stochsep.evaluate(ds)
    ds = make_samples(**{k: [v, v] for k, v in GOOD.items()}, turbulence=["none", "gale"])
    with pytest.raises(InputError, match="'turbulence': 'gale' at sample index 1"):
        stochsep.evaluate(ds)


def _six(index):
    return make_samples(**{k: np.full(6, v) for k, v in GOOD.items()}).assign_coords(sample=index)


def test_repeated_sample_index_names_index_and_positions():
    # two rows with one index would share one random stream: refused, not run
    with pytest.raises(
        InputError, match=r"'sample': index 7 is repeated \(first at positions 1 and 4\)"
    ):
        stochsep.evaluate(_six([3, 7, 9, 2, 7, 9]))
    # the first position that repeats decides, whatever the sort order of the indices
    with pytest.raises(InputError, match=r"index 9 is repeated \(first at positions 0 and 2\)"):
        stochsep.evaluate(_six([9, 5, 9, 5, 1, 0]))
    # unsorted unique indices are fine and kept in their order
    out = stochsep.evaluate(_six([5, 0, 4, 1, 3, 2]))
    assert list(out["sample"].values) == [5, 0, 4, 1, 3, 2]


@pytest.mark.parametrize(
    "index",
    [np.arange(6, dtype=float), np.array(list("abcdef")), np.array([1, 0, 1, 0, 1, 0], bool)],
    ids=["float", "str", "bool"],
)
def test_non_integer_sample_index(index):
    with pytest.raises(InputError, match="'sample': must be integer sample indices"):
        stochsep.evaluate(_six(index))


@pytest.mark.parametrize("index", [[0, 1, 2, 3, 4, -1], [0, 1, 2**32, 3, 4, 5]])
def test_sample_index_outside_32_bits(index):
    with pytest.raises(InputError, match=r"'sample': .* is outside \[0, 2\*\*32\)"):
        stochsep.evaluate(_six(np.array(index, dtype=np.int64)))


def test_empty_samples_are_refused():
    empty = make_samples(**GOOD).isel(sample=slice(0, 0))
    assert empty.sizes["sample"] == 0
    with pytest.raises(InputError, match="samples: no rows"):
        stochsep.evaluate(empty)


@pytest.mark.parametrize(
    "values",
    [np.ones(6, bool), np.full(6, 33.0 + 1j), np.array(["33.0"] * 6)],
    ids=["bool", "complex", "str"],
)
def test_non_real_sample_dtypes_are_refused(values):
    # these used to be cast to float: True as 1 kg, 33+1j as 33 kg (a warning), "33.0" parsed
    ds = make_samples(**{k: np.full(6, v) for k, v in GOOD.items()})
    ds["mass"] = ("sample", values)
    with pytest.raises(InputError, match=f"'mass': dtype {values.dtype} is not numeric"):
        stochsep.evaluate(ds)


@pytest.mark.parametrize("source", [[1, 2], 3, 2.5])
def test_config_source_of_another_type(source):
    with pytest.raises(ConfigError, match="config: expected a YAML file path, a mapping"):
        stochsep.load_config(source)


def test_gust_grid_coarser_than_dryden_scale():
    # low band: L_w = h / 2, so at 30 m the shortest scale is 15 m and 1/15 of it is 1 m
    cfg = {"turbulence": {"altitude": 30.0, "spacing": 1.5}}
    ds = make_samples(**{k: [v, v] for k, v in GOOD.items()}, turbulence=["none", "strong"])
    with pytest.raises(ConfigError, match=r"'turbulence.spacing': 1.5 m .* allowed: <= 1 m"):
        stochsep.evaluate(ds, cfg)
    stochsep.evaluate(ds, {"turbulence": {"altitude": 30.0, "spacing": 1.0}})  # at the limit
    # calm samples need no gust grid
    stochsep.evaluate(make_samples(**GOOD), cfg)


def test_alpha_outside_aero_table(tmp_path):
    table = tmp_path / "t.csv"
    table.write_text("alpha_deg,cl,cd\n0,0,0.3\n30,0.2,0.5\n")
    cfg = {"aero": {"model": "tabulated", "table": str(table)}}
    with pytest.raises(InputError, match=r"'alpha'.*sample index 1"):
        stochsep.evaluate(make_samples(33, 0.9, 0.3, 60, [10.0, 45.0]), cfg)


# ---------------------------------------------------------------- CLI
#: a CLI call's limit: enough for a cold numba compile (~80 s, more on a busy machine) should a
#: test that runs the kernel not have warmed the cache first (``warm_kernels``)
CLI_TIMEOUT = 360


def _cli(*args: str) -> tuple[int, str]:
    proc = subprocess.run(
        [sys.executable, "-m", "stochsep.cli", *args],
        capture_output=True,
        text=True,
        timeout=CLI_TIMEOUT,
    )
    return proc.returncode, proc.stderr


def test_cli_evaluate_roundtrip(tmp_path):
    src = tmp_path / "s.nc"
    write_netcdf(make_samples(**{k: [v, v] for k, v in GOOD.items()}), src)
    out = tmp_path / "o.nc"
    assert main(["evaluate", str(src), "-o", str(out)]) == 0
    ev = stochsep.io.open_dataset(out)
    assert set(ev.data_vars) >= {
        "impact",
        "min_clearance",
        "t_closest",
        "x_closest",
        "z_closest",
        "t_end",
    }


@pytest.mark.parametrize(
    ("setup", "field"),
    [
        ("not_netcdf", "samples file"),
        ("missing_file", "samples file"),
        ("bad_value", "'alpha'"),
        ("bad_config", "'aircraft.mass'"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line_and_no_output(tmp_path, setup, field):
    src = tmp_path / "s.nc"
    cfg = tmp_path / "c.yaml"
    cfg.write_text("aircraft: {mass: 45000}\n")
    if setup == "not_netcdf":
        src.write_text("mass,length\n1,2\n")
    elif setup == "bad_value":
        write_netcdf(make_samples(**{**GOOD, "alpha": [10.0, 120.0]}), src)
    elif setup == "bad_config":
        write_netcdf(make_samples(**{k: [v] for k, v in GOOD.items()}), src)
        cfg.write_text("aircraft: {mass: -3}\n")
    out = tmp_path / "out" / "o.nc"
    code, err = _cli("evaluate", str(src), "--config", str(cfg), "-o", str(out))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in err
    assert not out.exists()
    assert not out.parent.exists() or not any(out.parent.iterdir())


STORE_ARGS = (
    "trajectory",
    "--mass",
    "33",
    "--length",
    "0.9",
    "--diameter",
    "0.3",
    "--airspeed",
    "70",
)


def test_cli_trajectory_plot_and_errors(tmp_path, warm_kernels):
    png = tmp_path / "p.png"
    nc = tmp_path / "t.nc"
    code, err = _cli(
        *STORE_ARGS,
        "--alpha",
        "55",
        "--plot",
        str(png),
        "-o",
        str(nc),
    )
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and nc.exists()
    bad = tmp_path / "bad.png"
    code, err = _cli(
        *STORE_ARGS,
        "--alpha",
        "95",
        "--plot",
        str(bad),
    )
    assert code == 2 and "'alpha'" in err and len(err.strip().splitlines()) == 1
    assert not bad.exists()
    code, err = _cli("trajectory", "--mass", "abc")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert not list(Path(tmp_path).glob(".*.part"))


def _leaf_keys(node, prefix=""):
    for k, v in node.get("properties", {}).items():
        if v.get("type") == "object" and "properties" in v:
            yield from _leaf_keys(v, f"{prefix}{k}.")
        else:
            yield prefix + k


def test_every_config_key_is_documented():
    from stochsep.config import schema

    doc = (Path(__file__).resolve().parents[1] / "config" / "README.md").read_text()
    missing = [k for k in _leaf_keys(schema()) if f"`{k}" not in doc]
    assert not missing, missing
