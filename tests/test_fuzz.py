"""Property-based fuzzing of the public boundary: ``load_config``, ``evaluate`` and the CLI.

Whatever configuration or samples Dataset comes in, the only errors are ConfigError and
InputError, and each names a field that was made bad (or one tied to it, such as the other
end of the tail chord); the CLI answers any of them with exit status 2, one line on standard
error and no output file. Successful evaluations return finite outputs for every row.

Each property runs ``FAST`` examples by default (a few hundred, under a minute warm) and
``SLOW`` more in the ``slow`` tier (``-m slow`` or STOCHSEP_SLOW=1); STOCHSEP_FUZZ_EXAMPLES
overrides both.
"""

from __future__ import annotations

import contextlib
import copy
import io
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import stochsep
from stochsep import ConfigError, InputError
from stochsep.cli import main
from stochsep.config import _LOADED, is_validated, schema
from stochsep.engine import REQUIRED

_OVERRIDE = os.environ.get("STOCHSEP_FUZZ_EXAMPLES")
FAST = int(_OVERRIDE or 200)
SLOW = int(_OVERRIDE or 5000)


def _budget(n: int) -> settings:
    return settings(
        max_examples=n,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        derandomize=False,
    )


@pytest.fixture(scope="module", autouse=True)
def _warm(warm_kernels):
    """The first example must not pay the kernels' compile."""
    return warm_kernels


# ------------------------------------------------------------------ configs
def _leaves(node: dict[str, Any], prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    out = []
    for key, sub in node.get("properties", {}).items():
        path = (*prefix, key)
        out.append(path)
        if "properties" in sub:
            out += _leaves(sub, path)
    return out


LEAVES = _leaves(schema()) + [("stores", "I", k) for k in ("mass", "length", "diameter")]
DEFAULTS = {k: v for k, v in stochsep.load_config().items() if k != _LOADED}
#: a failure in one of these keys may be reported at another key of the same group
COUPLED = [
    {"aircraft.tail.leading_edge", "aircraft.tail.trailing_edge", "aircraft.tail.height"},
    {"aero.model", "aero.table", "aero.hold"},
    {"turbulence.altitude", "turbulence.spacing", "turbulence.paper_literal", "integration.dt"},
    {"integration.t_max", "integration.dt"},
    {"release_limit.airspeed", "release_limit.step"},
    {"temperature.isa_offset", "temperature.step"},
    {"envelope.airspeed", "fields.airspeed_bin"},
    {"envelope.alpha", "fields.alpha_bin"},
]

odd_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 0, -1, 0.0, 2**64, 1e-300]),
    st.text(max_size=4),
    st.lists(st.floats(allow_nan=True), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


def _set(cfg: dict[str, Any], path: tuple[str, ...], value: Any) -> None:
    node = cfg
    for part in path[:-1]:
        if not isinstance(node.get(part), dict):
            node[part] = {}
        node = node[part]
    node[path[-1]] = value


@st.composite
def configs(draw) -> tuple[Any, list[str]]:
    """A config with 1-3 mutations, and the dotted keys they touched."""
    cfg: Any = copy.deepcopy(DEFAULTS) if draw(st.booleans()) else {}
    touched: list[str] = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "value", "unknown", "missing", "nest"]))
        path = draw(st.sampled_from(LEAVES))
        if kind == "value":
            _set(cfg, path, draw(odd_values))
        elif kind == "unknown":
            parent = path[: draw(st.integers(0, len(path) - 1))]
            key = draw(st.one_of(st.text(min_size=1, max_size=4), st.integers(0, 9)))
            node = cfg
            for part in parent:
                node = node.setdefault(part, {}) if isinstance(node, dict) else {}
            if isinstance(node, dict):
                node[key] = draw(odd_values)
            path = (*parent, str(key))
        elif kind == "missing":
            node = cfg
            for part in path[:-1]:
                node = node.get(part, {}) if isinstance(node, dict) else {}
            if isinstance(node, dict):
                node.pop(path[-1], None)
        else:  # odd nesting: a section inside itself, or a list of sections
            section = path[:1]
            inner = copy.deepcopy(DEFAULTS.get(section[0], {}))
            _set(cfg, section, draw(st.sampled_from([[inner], {section[0]: inner}, inner])))
            path = section
        touched.append(".".join(path))
    if draw(st.integers(0, 19)) == 0:  # not a mapping at all
        return draw(st.sampled_from([[1, 2], 3, 2.5, [DEFAULTS]])), ["<top level>"]
    return cfg, touched


def _norm(key: str) -> str:
    return re.sub(r"\[\d+\]", "", key)


def _related(touched: str, named: str) -> bool:
    t, n = _norm(touched), _norm(named)
    if t == n or t.startswith(n + ".") or n.startswith(t + ".") or n in ("", "<top level>"):
        return True
    return any(
        any(t == g or t.startswith(g + ".") for g in group) and n in group for group in COUPLED
    )


def _named_keys(msg: str) -> list[str]:
    return re.findall(r"config key '([^']*)'", msg)


def check_config(cfg: Any, touched: list[str]) -> None:
    try:
        out = stochsep.load_config(cfg)
    except ConfigError as exc:
        msg = str(exc)
        if msg.startswith("config:"):  # top level: not a mapping, or unknown top-level keys
            return
        named = _named_keys(msg)
        assert named, msg
        assert any(_related(t, n) for t in touched for n in named), (touched, msg)
        return
    assert is_validated(out)
    assert stochsep.load_config(out) == out


@_budget(FAST)
@given(configs())
def test_load_config_raises_only_config_errors_naming_the_key(case):
    check_config(*case)


@pytest.mark.slow
@_budget(SLOW)
@given(configs())
def test_load_config_fuzz_slow(case):
    check_config(*case)


def test_what_the_fuzzing_found_is_refused():
    with pytest.raises(ConfigError, match=r"'integration\.dt': nan is not allowed"):
        stochsep.load_config({"integration": {"dt": math.nan}})
    with pytest.raises(ConfigError, match=r"'calibrate\.bracket\[1\]': inf is not allowed"):
        stochsep.load_config({"calibrate": {"bracket": [0.1, math.inf]}})
    with pytest.raises(ConfigError, match=r"'fields\.airspeed_bin': inf"):
        stochsep.load_config({"fields": {"airspeed_bin": math.inf}})
    with pytest.raises(ConfigError, match=r"'integration\.dt': 1e-09 s gives 5e\+09 steps"):
        stochsep.load_config({"integration": {"dt": 1e-9, "t_max": 5.0}})  # used to run for hours
    with pytest.raises(ConfigError, match=r"config key 'stores': key 1 .* not a string"):
        stochsep.load_config({"stores": {1: {"mass": 1.0, "length": 1.0, "diameter": 0.1}}})


# ------------------------------------------------------------------ samples
GOOD = {
    "mass": (1.0, 100.0),
    "length": (0.3, 2.0),
    "diameter": (0.1, 0.5),
    "airspeed": (40.0, 90.0),
    "alpha": (-89.0, 89.0),
}
BAD_KINDS = ["missing", "nan", "inf", "-inf", "huge", "tiny", "negative", "zero", "str", "bool"]
BAD_KINDS += ["complex", "2d", "otherdim", "object", "int"]


def _column(draw, name: str, n: int, kind: str) -> tuple[Any, bool]:
    """A variable's data of the given kind (None: leave it out), and whether it is bad."""
    lo, hi = GOOD[name]
    good = np.asarray(draw(st.lists(st.floats(lo, hi), min_size=n, max_size=n)), float)
    if kind == "good":
        return ("sample", good), False
    if kind == "int":  # integers are numbers too: fine where in range
        return ("sample", np.clip(np.round(good), 1, None).astype(np.int64)), False
    if kind == "missing":
        return None, True
    if kind in ("2d", "otherdim"):
        dims = ("sample", "extra") if kind == "2d" else ("extra",)
        shape = (n, 2) if kind == "2d" else (3,)
        return (dims, np.ones(shape)), True
    bad = good.astype(object) if kind == "object" else good.copy()
    if n == 0:
        return ("sample", bad), True
    at = draw(st.integers(0, n - 1))
    value = {
        "nan": math.nan,
        "inf": math.inf,
        "-inf": -math.inf,
        "huge": 1e300,
        "tiny": 1e-300,
        "negative": -abs(good[at]) - 1.0,
        "zero": 0.0,
        "object": "x",
    }.get(kind)
    if kind == "str":
        return ("sample", np.array(["a"] * n)), True
    if kind == "bool":
        return ("sample", np.ones(n, bool)), True
    if kind == "complex":
        return ("sample", good + 1j), True
    bad[at] = value
    return ("sample", bad), True


@st.composite
def samples(draw) -> tuple[xr.Dataset, set[str]]:
    """A samples Dataset with 0-6 rows and the fields that were made bad (or unusual)."""
    n = draw(st.integers(0, 6))
    touched: set[str] = set()
    data = {}
    spoilt = draw(st.lists(st.sampled_from(REQUIRED), max_size=2, unique=True))
    for name in REQUIRED:
        col, bad = _column(
            draw, name, n, draw(st.sampled_from(BAD_KINDS)) if name in spoilt else "good"
        )
        if col is not None:
            data[name] = col
        if bad:
            touched.add(name)
    if draw(st.booleans()):
        levels = st.sampled_from(["none", "weak", "moderate", "strong"])
        odd = st.sampled_from(["", "gale", "NONE", "3"])
        names = draw(st.lists(st.one_of(levels, odd) if draw(st.booleans()) else levels))
        names = (names * n)[:n] if names else ["none"] * n
        data["turbulence"] = ("sample", np.array(names, dtype=str).reshape(n))
        touched.add("turbulence")
    if draw(st.booleans()):
        data["store"] = ("sample", np.array([f"s{i % 2}" for i in range(n)], dtype=str))
    coord = draw(st.sampled_from(["none", "range", "shuffled", "repeat", "float", "neg", "big"]))
    coords: dict[str, Any] = {}
    if coord == "range":
        coords["sample"] = np.arange(n) + draw(st.integers(0, 2**31))
    elif coord == "shuffled":
        coords["sample"] = np.array(draw(st.permutations(list(range(n)))), dtype=np.int64)
    elif coord == "repeat":
        coords["sample"] = np.zeros(n, np.int64)
    elif coord == "float":
        coords["sample"] = np.arange(n, dtype=float)
    elif coord == "neg":
        coords["sample"] = -1 - np.arange(n)
    elif coord == "big":
        coords["sample"] = np.arange(n, dtype=np.uint64) + np.uint64(2**32)
    if coord in ("repeat", "float", "neg", "big"):
        touched.add("sample")
    if n == 0:
        touched.add("<no rows>")
    try:
        ds = xr.Dataset(data, coords=coords)
    except (ValueError, TypeError):  # xarray itself refuses (conflicting sizes)
        ds = xr.Dataset({k: v for k, v in data.items() if v[0] == "sample"}, coords=coords)
    return ds, touched


#: an error in a field may be reported at another field it feeds
FEEDS = {"airspeed": {"turbulence.spacing"}, "turbulence": {"turbulence.spacing"}}


def _names_a_touched_field(msg: str, touched: set[str]) -> bool:
    if msg.startswith("samples: no "):  # no rows, no dimension 'sample'
        return True
    for field in touched:
        if f"'{field}'" in msg or any(f"'{f}'" in msg for f in FEEDS.get(field, ())):
            return True
    return False


def check_evaluate(ds: xr.Dataset, touched: set[str]) -> None:
    try:
        out = stochsep.evaluate(ds)
    except (InputError, ConfigError) as exc:
        assert touched, f"a good Dataset was refused: {exc}"
        assert _names_a_touched_field(str(exc), touched), (sorted(touched), str(exc))
        return
    n = ds.sizes["sample"]
    assert n > 0 and out.sizes["sample"] == n
    bad = [k for k in ("min_clearance", "t_end") if not np.isfinite(out[k].values).all()]
    assert not bad, (bad, ds)
    if "sample" in ds.coords:
        np.testing.assert_array_equal(out["sample"].values, ds["sample"].values)


@_budget(FAST)
@given(samples())
def test_evaluate_raises_only_input_errors_naming_the_variable(case):
    check_evaluate(*case)


@pytest.mark.slow
@_budget(SLOW)
@given(samples())
def test_evaluate_fuzz_slow(case):
    check_evaluate(*case)


# ------------------------------------------------------------------ CLI
def _writable(ds: xr.Dataset) -> bool:
    return all(v.dtype.kind in "fiuU" for v in ds.variables.values())


def check_cli(ds: xr.Dataset, touched: set[str], cfg: Any, cfg_touched: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        src, conf, out = Path(tmp, "s.nc"), Path(tmp, "c.yaml"), Path(tmp, "out", "o.nc")
        ds.to_netcdf(src)
        try:
            conf.write_text(yaml.safe_dump(cfg))
        except yaml.YAMLError:
            conf.write_text(repr(cfg))
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["evaluate", str(src), "--config", str(conf), "-o", str(out)])
        msg = err.getvalue()
        if code == 0:
            assert out.exists() and not msg
            return
        assert code == 2, (code, msg)
        lines = msg.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("stochsep: error: "), msg
        assert not out.exists()
        assert not out.parent.exists() or not any(out.parent.iterdir())
        text = lines[0].removeprefix("stochsep: error: ")
        named = _named_keys(text)
        assert (
            _names_a_touched_field(text, touched)
            or (cfg_touched and text.startswith(("config:", "config file")))
            or any(_related(t, n) for t in cfg_touched for n in named)
        ), (sorted(touched), cfg_touched, text)


cli_cases = st.tuples(samples().filter(lambda c: _writable(c[0])), configs())


@_budget(FAST)
@given(cli_cases, st.booleans())
def test_cli_evaluate_exits_2_and_leaves_no_output(case, good_config):
    (ds, touched), (cfg, cfg_touched) = case
    if good_config:
        cfg, cfg_touched = {"aircraft": {"mass": 44000.0}}, []
    check_cli(ds, touched, cfg, cfg_touched)


@pytest.mark.slow
@_budget(SLOW)
@given(cli_cases, st.booleans())
def test_cli_fuzz_slow(case, good_config):
    (ds, touched), (cfg, cfg_touched) = case
    if good_config:
        cfg, cfg_touched = {"aircraft": {"mass": 44000.0}}, []
    check_cli(ds, touched, cfg, cfg_touched)
