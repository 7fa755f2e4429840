"""The schema's bounds, probed from the schema itself: every leaf key at and past its bounds.

The probes are not written by hand: :func:`schema_leaves` walks ``config.schema.yaml`` and
yields every leaf key (a list's items and a mapping of names included, through a
representative entry), and :func:`probes` turns each leaf's ``minimum``, ``maximum``,
``exclusiveMinimum``/``exclusiveMaximum``, ``minItems``/``maxItems``, ``minLength``/
``maxLength``, ``enum``, ``pattern`` and ``type`` into values at the bound (accepted) and just
past it (refused), NaN and infinity, and values of the wrong type. Each is set into a copy of
the key's section of the defaults and given to :func:`stochsep.load_config`: an accepted value
loads, a refused one raises a ConfigError that names the key and what is allowed (past a
numeric bound: the bound itself).

A key whose bound the schema cannot reach alone (the tail's leading edge at x = -100 m needs a
trailing edge aft of it) is listed in :data:`COUPLED_BOUNDS` with the rule that refuses it; a
leaf without a bound on one side is listed in :data:`UNBOUNDED` with the reason, so a new key
without bounds fails :func:`test_every_unbounded_leaf_is_decided` until someone decides.
A hypothesis test then draws values inside and outside each leaf's range.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import stochsep
from stochsep import ConfigError
from stochsep.config import _LOADED, schema

#: the optional lists and mappings that default to null, given (a variant, stores of the
#: stages, the calibration's and the aircraft models' grids), so that their keys have an entry
#: to probe
EXTRAS: dict[str, Any] = {
    "variants": {"v": {"stores": ["I"], "levels": ["none"]}},
    "release_limit": {"stores": ["I"]},
    "free_pitch": {"stores": ["I"]},
    "calibrate": {"grid": {"airspeed": 61, "alpha": 181}},
    "aircraft_models": {"grid": {"airspeed": 61, "alpha": 181}},
}
#: the defaults of every key, with the extras
BASE = {k: v for k, v in stochsep.load_config(EXTRAS).items() if k != _LOADED}

#: the entry through which a mapping of names (``additionalProperties``) is probed
REPRESENTATIVE = {"stores": "I", "variants": "v", "sensitivity.designs": "relative"}

#: [low, high] pairs: the low end is probed at the lower bounds, the high end at the upper
RANGES = {
    "envelope.airspeed",
    "envelope.alpha",
    "release_limit.airspeed",
    "temperature.isa_offset",
    "calibrate.bracket",
}

#: which bounds of a range's end to probe (a mark of this walk, not a schema keyword)
SIDE = "x-probed-bounds"

Path = tuple[Any, ...]


def dotted(path: Path) -> str:
    """``('release_limit', 'targets', 0)`` -> ``release_limit.targets[0]``, as ConfigError says."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else ("." if out else "") + str(p)
    return out


def _types(sub: dict[str, Any]) -> set[str]:
    kind = sub.get("type", [])
    return {kind} if isinstance(kind, str) else set(kind)


def schema_leaves(node: dict[str, Any], path: Path = ()) -> Iterator[tuple[Path, dict[str, Any]]]:
    """Every leaf of the schema as (instance path, subschema), lists and name maps included.

    An object with ``properties`` is walked; a mapping of names is walked through its
    :data:`REPRESENTATIVE` entry; a list is a leaf (its length) and its items are leaves too
    (at index 0), walked further where they are objects.
    """
    props = node.get("properties", {})
    for key, sub in props.items():
        p = (*path, key)
        if "properties" in sub:
            yield from schema_leaves(sub, p)
            if _types(sub) - {"object"}:  # e.g. calibrate.grid: an object or null
                yield p, {"type": sorted(_types(sub)), "properties": sub["properties"]}
        elif isinstance(sub.get("additionalProperties"), dict) and dotted(p) in REPRESENTATIVE:
            named = ("type", "minProperties", "additionalProperties")
            yield p, {k: v for k, v in sub.items() if k in named}
            if "propertyNames" in sub:
                yield (*p, "<name>"), {"type": "string", **sub["propertyNames"]}
            yield from schema_leaves(sub["additionalProperties"], (*p, REPRESENTATIVE[dotted(p)]))
        else:
            yield p, sub
            items = sub.get("items")
            if isinstance(items, dict) and "properties" in items:
                yield from schema_leaves(items, (*p, 0))
            elif isinstance(items, dict) and items and dotted(p) in RANGES:
                # the low end is probed at the lower bounds, the high end at the upper
                yield (*p, 0), {**items, SIDE: ("minimum", "exclusiveMinimum")}
                yield (*p, 1), {**items, SIDE: ("maximum", "exclusiveMaximum")}
            elif isinstance(items, dict) and items:
                yield (*p, 0), items


LEAVES = list(schema_leaves(schema()))
LEAF_KEYS = {dotted(p) for p, _ in LEAVES}


def _below(x: float, integer: bool) -> float:
    return x - 1 if integer else math.nextafter(x, -math.inf)


def _above(x: float, integer: bool) -> float:
    return x + 1 if integer else math.nextafter(x, math.inf)


def probes(sub: dict[str, Any]) -> list[tuple[str, Any, bool]]:
    """(label, value, accepted) for one leaf: its bounds, past them, and other types."""
    kinds = _types(sub)
    out: list[tuple[str, Any, bool]] = []
    numeric = kinds & {"number", "integer"}
    integer = "integer" in kinds and "number" not in kinds
    if numeric:
        for bound, inside, outside in (
            ("minimum", lambda m: m, lambda m: _below(m, integer)),
            ("maximum", lambda m: m, lambda m: _above(m, integer)),
            ("exclusiveMinimum", lambda m: _above(m, integer), lambda m: m),
            ("exclusiveMaximum", lambda m: _below(m, integer), lambda m: m),
        ):
            if bound in sub and bound in sub.get(SIDE, (bound,)):
                out.append((f"at {bound}", inside(sub[bound]), True))
                out.append((f"past {bound}", outside(sub[bound]), False))
        out += [("nan", math.nan, False), ("inf", math.inf, False)]
        out += [("a string", "1", False), ("a boolean", True, False)]
        if integer:
            out.append(("a fraction", 2.5, False))
    if "string" in kinds:
        out.append(("a number", 1, False))
        if "maxLength" in sub:
            out.append(("at maxLength", "a" * sub["maxLength"], True))
            out.append(("past maxLength", "a" * (sub["maxLength"] + 1), False))
        if "pattern" in sub:
            out += [("a trailing newline", "a\n", False), ("a space", "a b", False)]
            out.append(("empty", "", False))
    if "boolean" in kinds:
        out += [("a number", 1, False), ("a string", "yes", False)]
    if "array" in kinds:
        out.append(("a scalar", 1.0, False))
        if "minItems" in sub:
            out.append(
                ("past minItems", [], False) if sub["minItems"] == 1 else ("short", [1.0], False)
            )
        if sub.get("maxItems") == 2:
            out.append(("past maxItems", [1.0, 2.0, 3.0], False))
    if "object" in kinds:
        out.append(("a list", [], False))
        if sub.get("minProperties"):
            out.append(("past minProperties", {}, False))
    if "enum" in sub:
        out.append(("not a member", "not-a-member", False))
        out.append(("a number", 1, False))
    if "null" not in kinds and kinds:
        out.append(("null", None, False))
    return out


#: leaf keys whose bound value is refused by a rule across keys (the value at the bound needs a
#: partner no config can have, or one the base config lacks): key -> (label, refusing message)
COUPLED_BOUNDS: dict[tuple[str, str], str] = {
    # the trailing edge must lie aft of the leading edge (x smaller): no room at -100 / +100
    ("aircraft.tail.leading_edge[0]", "at minimum"): r"'aircraft\.tail\.trailing_edge': x = ",
    ("aircraft.tail.trailing_edge[0]", "at maximum"): r"'aircraft\.tail\.trailing_edge': x = ",
    # 45 to 400 m/s at the default step of 1 m/s: more than 128 airspeeds
    ("release_limit.airspeed[1]", "at maximum"): r"'release_limit\.step': .* airspeeds",
    # a step of 5e-324 s is too many steps (MAX_STEPS)
    ("integration.dt", "at exclusiveMinimum"): r"'integration\.dt': .* steps over",
    # histogram: lower < upper, and a whole number (at most 10000) of widths
    ("statistics.histogram.lower", "at maximum"): r"'statistics\.histogram'",
    ("statistics.histogram.upper", "at minimum"): r"'statistics\.histogram'",
    ("statistics.histogram.width", "at exclusiveMinimum"): r"'statistics\.histogram'",
    ("statistics.histogram.width", "at maximum"): r"'statistics\.histogram'",
    # a bin or step of 5e-324: too many bins (10000 at most) or points (128, 121)
    ("fields.airspeed_bin", "at exclusiveMinimum"): r"'fields\.airspeed_bin': .* bins",
    ("fields.alpha_bin", "at exclusiveMinimum"): r"'fields\.alpha_bin': .* bins",
    ("release_limit.step", "at exclusiveMinimum"): r"'release_limit\.step': .* airspeeds",
    ("temperature.step", "at exclusiveMinimum"): r"'temperature\.isa_offset': .* offsets",
}

CASES = [
    pytest.param(path, label, value, ok, id=f"{dotted(path)}-{label}")
    for path, sub in LEAVES
    for label, value, ok in probes(sub)
]


def _with(path: Path, value: Any) -> dict[str, Any]:
    """The extras and ``path``'s section of :data:`BASE`, with the value at ``path`` replaced.

    The rest is left to the defaults (so that validation checks less twice). At a name
    (``<name>``), an entry named by the value is added.
    """
    cfg = copy.deepcopy({**EXTRAS, path[0]: BASE[path[0]]})
    node: Any = cfg
    for part in path[:-1]:
        node = node[part]
    if path[-1] == "<name>":  # one more entry, a copy of the first, under the name
        node[value] = copy.deepcopy(next(iter(node.values())))
    else:
        node[path[-1]] = value
    return cfg


def _key_named(msg: str, path: Path) -> bool:
    key = dotted(path[:-1] if path[-1] == "<name>" else path)
    return any(f"config key '{k}'" in msg for k in (key, re.sub(r"\[\d+\]$", "", key)))


def check_probe(path: Path, label: str, value: Any, ok: bool) -> None:
    cfg = _with(path, value)
    coupled = COUPLED_BOUNDS.get((dotted(path), label))
    if ok and coupled is None:
        try:
            stochsep.load_config(cfg)
        except ConfigError as exc:  # pragma: no cover - the failure message
            pytest.fail(f"{dotted(path)} = {value!r} ({label}) was refused: {exc}")
        return
    with pytest.raises(ConfigError) as exc:
        stochsep.load_config(cfg)
    msg = str(exc.value)
    if coupled is not None:
        assert re.search(coupled, msg), msg
        return
    assert _key_named(msg, path), f"{dotted(path)} = {value!r} ({label}): {msg}"
    assert "expected" in msg or "allowed" in msg, msg
    bound = label.removeprefix("past ")
    if label.startswith("past ") and bound in (
        "minimum",
        "maximum",
        "exclusiveMinimum",
        "exclusiveMaximum",
    ):
        sub = dict(LEAVES)[path]
        assert f"{sub[bound]:g}" in msg, f"the bound {sub[bound]:g} is not in: {msg}"


@pytest.mark.parametrize(("path", "label", "value", "ok"), CASES)
def test_every_leaf_at_and_past_its_bounds(path, label, value, ok):
    check_probe(path, label, value, ok)


def test_the_walk_reaches_every_kind_of_leaf():
    for key in (
        "study",
        "release_limit.targets[0]",
        "envelope.grid.airspeed",
        "stores.I.mass",
        "stores.<name>",
        "sensitivity.designs.<name>",
        "variants.v.stores",
        "sensitivity.designs.relative.spread",
        "figures.examples[0].airspeed",
        "calibrate.grid.airspeed",
    ):
        assert key in LEAF_KEYS, key
    assert len(CASES) > 500


# ------------------------------------------------------------------ leaves without a bound
#: every leaf without a bound on one side (or a string without a pattern), and why it stays so
UNBOUNDED: dict[str, str] = {
    "aero.table": "a path: checked to exist when aero.model is tabulated",
    "aero.moment.table": "a path: checked to exist when set",
    "fields.airspeed_bin": "a bin wider than the envelope is one bin; too narrow: MAX_FIELD_BINS",
    "fields.alpha_bin": "as fields.airspeed_bin",
    "variants.v.stores[0]": "a store name: checked against stores",
    "variants.v.aircraft": "overrides: their keys checked here, their values by run_config "
    "(common.smk, before any job) against the same schema",
    "variants.v.atmosphere": "as variants.v.aircraft",
    "variants.v.aero": "as variants.v.aircraft",
    "variants.v.release": "as variants.v.aircraft",
    "variants.v.integration": "as variants.v.aircraft",
    "variants.v.turbulence": "as variants.v.aircraft",
    "cfd_paper.store": "a store name; one the study lacks means no Figure 5 run (documented)",
    "release_limit.step": "too large or too small: 2 to 128 airspeeds (_check_ranges)",
    "release_limit.stores": "null or a list; an empty list is no stores (checked by the rule)",
    "release_limit.stores[0]": "a store name: checked against stores when the stage is enabled",
    "release_limit.alpha": "a distribution spec, parsed by parse_distribution",
    "release_limit.cl_max": "a large cl_max marks every airspeed flyable: a user's choice",
    "release_limit.subset.n_per_level": "a sample size: its cost is the bound, not its meaning",
    "release_limit.subset.max_levels": "a cap on the levels: a cap never reached does nothing",
    "free_pitch.stores[0]": "a store name: checked against stores when the stage is enabled",
    "temperature.step": "too large or too small: 3 to 121 offsets (_check_ranges)",
    "calibrate.key": "a dotted key: checked to name a numeric key when calibrate is enabled",
    "calibrate.store": "a store name: checked against stores when calibrate is enabled",
    "aircraft_models.models[0]": "a model name: checked at load against the models this version "
    "runs (stochsep.aircraft_models.MODELS) and those it names as not yet implemented",
    "calibrate.bracket[0]": "in the units of calibrate.key, whatever they are; must rise",
    "calibrate.bracket[1]": "as calibrate.bracket[0]",
    "calibrate.tolerance": "key units; one wider than the bracket ends the bisection at once",
    "calibrate.agreement": "key units; a large one only flags less",
    "figures.examples": "an empty list draws no examples",
    "figures.examples[0].store": "a store name: checked against stores",
    "sensitivity.n_base": "a sample size (its cost is the bound); a power of two when enabled",
    "sensitivity.n_resamples": "a bootstrap size: its cost is the bound",
    "sensitivity.pce_samples": "a design size: its cost is the bound",
    "sensitivity.designs.relative.stores[0]": "a store name: checked by expand_designs",
    "sensitivity.designs.relative.parameters": "distribution specs, parsed by expand_designs",
    "sensitivity.designs.relative.overrides": "as variants.v.aircraft (expand_designs)",
}


def _missing_bounds(sub: dict[str, Any]) -> list[str]:
    kinds, keys = _types(sub), set(sub)
    out = []
    if kinds & {"number", "integer"}:
        if not keys & {"minimum", "exclusiveMinimum"}:
            out.append("lower")
        if not keys & {"maximum", "exclusiveMaximum"}:
            out.append("upper")
    if "string" in kinds and not keys & {"pattern", "enum", "maxLength"}:
        out.append("pattern")
    if "array" in kinds and "minItems" not in keys:
        out.append("minItems")
    if "object" in kinds and not keys & {"properties", "minProperties", "additionalProperties"}:
        out.append("properties")
    return out


def test_every_unbounded_leaf_is_decided():
    open_leaves = {dotted(p) for p, sub in LEAVES if _missing_bounds(sub)}
    assert open_leaves - set(UNBOUNDED) == set(), "decide each: bound it, or say why not"
    assert set(UNBOUNDED) - open_leaves == set(), "bounded since: drop them from UNBOUNDED"


# ------------------------------------------------------------------ hypothesis
def _inside(sub: dict[str, Any]) -> st.SearchStrategy[Any] | None:
    """Values inside a numeric leaf's range, or None for other leaves."""
    kinds = _types(sub)
    lo = sub.get("minimum", sub.get("exclusiveMinimum"))
    hi = sub.get("maximum", sub.get("exclusiveMaximum"))
    if "integer" in kinds and "number" not in kinds:
        return st.integers(
            None if lo is None else lo + ("exclusiveMinimum" in sub),
            None if hi is None else hi - ("exclusiveMaximum" in sub),
        )
    if "number" in kinds:
        return st.floats(
            lo,
            hi,
            exclude_min="exclusiveMinimum" in sub,
            exclude_max="exclusiveMaximum" in sub,
            allow_nan=False,
            allow_infinity=False,
        )
    return None


def _outside(sub: dict[str, Any]) -> st.SearchStrategy[Any] | None:
    """Values past a numeric leaf's bounds, or None where it has none."""
    kinds = _types(sub)
    integer = "integer" in kinds and "number" not in kinds
    sides = []
    lo = sub.get("minimum", sub.get("exclusiveMinimum"))
    hi = sub.get("maximum", sub.get("exclusiveMaximum"))
    side = sub.get(SIDE, ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"))
    if lo is not None and set(side) & {"minimum", "exclusiveMinimum"}:
        top = lo - 1 if integer and "minimum" in sub else lo
        ex = "minimum" in sub
        sides.append(st.integers(max_value=top) if integer else st.floats(None, lo, exclude_max=ex))
    if hi is not None and set(side) & {"maximum", "exclusiveMaximum"}:
        bottom = hi + 1 if integer and "maximum" in sub else hi
        ex = "maximum" in sub
        sides.append(
            st.integers(min_value=bottom) if integer else st.floats(hi, None, exclude_min=ex)
        )
    sides = [s.filter(math.isfinite) if not integer else s for s in sides]
    return st.one_of(sides) if sides else None


NUMERIC = [(p, sub) for p, sub in LEAVES if _inside(sub) is not None]
BOUNDED = [(p, sub) for p, sub in NUMERIC if _outside(sub) is not None]

#: inside its own range, a value may still break a rule across keys: (key, message)
CROSS_KEY = {
    "integration.dt": r"'integration\.dt': .* steps over",
    "aircraft.tail.leading_edge[0]": r"'aircraft\.tail\.trailing_edge': x = ",
    "aircraft.tail.trailing_edge[0]": r"'aircraft\.tail\.trailing_edge': x = ",
    "statistics.histogram.lower": r"'statistics\.histogram'",
    "statistics.histogram.upper": r"'statistics\.histogram'",
    "statistics.histogram.width": r"'statistics\.histogram'",
    "fields.airspeed_bin": r"'fields\.airspeed_bin': .* bins",
    "fields.alpha_bin": r"'fields\.alpha_bin': .* bins",
    "release_limit.step": r"'release_limit\.step': .* airspeeds",
    "temperature.step": r"'temperature\.isa_offset': .* offsets",
    "envelope.airspeed[0]": r"'envelope\.airspeed': .* the first below the second",
    "envelope.airspeed[1]": r"'envelope\.airspeed': .* the first below the second",
    "envelope.alpha[0]": r"'envelope\.alpha': .* the first below the second",
    "envelope.alpha[1]": r"'envelope\.alpha': .* the first below the second",
    "release_limit.airspeed[0]": r"'release_limit\.(airspeed|step)'",
    "release_limit.airspeed[1]": r"'release_limit\.(airspeed|step)'",
    "temperature.isa_offset[0]": r"'temperature\.isa_offset'",
    "temperature.isa_offset[1]": r"'temperature\.isa_offset'",
    "calibrate.bracket[0]": r"'calibrate\.bracket'",
    "calibrate.bracket[1]": r"'calibrate\.bracket'",
    "sensitivity.n_base": r"'sensitivity\.n_base': .* power of two",
    "fields.confidence": r"$^",  # nothing else depends on it
}

FAST = settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@st.composite
def leaf_values(draw) -> tuple[Path, Any, bool]:
    """A numeric leaf and a value inside (True) or past (False) its range."""
    if draw(st.booleans()):
        path, sub = draw(st.sampled_from(BOUNDED))
        return path, draw(_outside(sub)), False
    path, sub = draw(st.sampled_from(NUMERIC))
    return path, draw(_inside(sub)), True


@FAST
@given(leaf_values())
def test_values_inside_load_and_values_outside_are_refused(case):
    path, value, inside = case
    key = dotted(path)
    try:
        stochsep.load_config(_with(path, value))
    except ConfigError as exc:
        msg = str(exc)
        if inside:
            assert key in CROSS_KEY and re.search(CROSS_KEY[key], msg), f"{key} = {value!r}: {msg}"
        else:
            assert _key_named(msg, path), f"{key} = {value!r}: {msg}"
        return
    assert inside, f"{key} = {value!r} is past its bounds, and was accepted"


# ------------------------------------------------------------------ what it found
@pytest.mark.parametrize(
    ("cfg", "message"),
    [
        ({"study": "paper\n"}, r"'study': 'paper\\n' is not allowed; expected a string matching"),
        ({"study": "a" * 300}, r"'study': 'a+\.\.\. \(300 characters\).* at most 64 characters"),
        ({"study": ".."}, r"'study': '\.\.' is not allowed"),
        ({"stores": {"I\n": {"mass": 1, "length": 1, "diameter": 1}}}, r"'stores': 'I\\n'"),
        ({"variants": {"v\n": {}}}, r"'variants': 'v\\n'"),
        ({"release_limit": {"targets": [0]}}, r"'release_limit\.targets\[0\]': 0 .* in \(0, 1\)"),
        ({"release_limit": {"targets": [0.1, 1.5]}}, r"'release_limit\.targets\[1\]': 1\.5"),
        ({"release_limit": {"subset": {"p0": 0.7}}}, r"'release_limit\.subset\.p0': 0\.7 .*0\.5\]"),
        (
            {"envelope": {"grid": {"airspeed": 1, "alpha": 1}}},
            r"'envelope\.grid\.airspeed': 1 .*\[2,",
        ),
        ({"envelope": {"airspeed": [80.0, 50.0]}}, r"'envelope\.airspeed': \[80\.0, 50\.0\] m/s"),
        ({"envelope": {"alpha": [30.0, 30.0]}}, r"'envelope\.alpha': \[30\.0, 30\.0\] deg"),
        ({"fields": {"alpha_bin": 1e-300}}, r"'fields\.alpha_bin': 1e-300 deg gives 9e\+301 bins"),
        ({"statistics": {"histogram": {"width": 5e-324}}}, r"'statistics\.histogram': upper"),
        ({"release_limit": {"airspeed": [80.0, 45.0]}}, r"'release_limit\.airspeed': \[80\.0"),
        ({"release_limit": {"step": 0.01}}, r"'release_limit\.step': 0\.01 m/s gives 3501"),
        ({"release_limit": {"airspeed": [45.0, 500.0]}}, r"'release_limit\.airspeed\[1\]': 500"),
        ({"release_limit": {"stores": ["IV"]}}, r"'release_limit\.stores\[0\]': 'IV' is not"),
        ({"free_pitch": {"stores": ["IV"]}}, r"'free_pitch\.stores\[0\]': 'IV' is not"),
        (
            {"temperature": {"isa_offset": [30.0, -30.0]}},
            r"'temperature\.isa_offset': .* 0 offsets",
        ),
        ({"temperature": {"step": 0.1}}, r"'temperature\.isa_offset': .* 601 offsets"),
        ({"calibrate": {"store": "IV"}}, r"'calibrate\.store': 'IV' is not one of the stores"),
        ({"calibrate": {"bracket": [0.5, -2.0]}}, r"'calibrate\.bracket': \[0\.5, -2\.0\]"),
        ({"calibrate": {"key": "aircraft.tail"}}, r"'calibrate\.key': 'aircraft\.tail' is not"),
        ({"calibrate": {"key": "aero.model"}}, r"'calibrate\.key': 'aero\.model' is not"),
        ({"calibrate": {"key": "aircraft.span"}}, r"'calibrate\.key': 'aircraft\.span' is not"),
        ({"calibrate": {"grid": {"airspeed": 10**6, "alpha": 3}}}, r"'calibrate\.grid\.airspeed'"),
        ({"sensitivity": {"n_base": 1000}}, r"'sensitivity\.n_base': 1000 .* e\.g\. 512 or 1024"),
        ({"sensitivity": {"grid": {"airspeed": 10**6}}}, r"'sensitivity\.grid\.airspeed'"),
        ({"sensitivity": {"designs": {"a/../b": {"kind": "relative"}}}}, r"'sensitivity\.designs'"),
        (
            {
                "stores": {"Mk.82": {"mass": 230.0, "length": 2.2, "diameter": 0.27}},
                "figures": {"examples": []},
                "calibrate": {"enabled": False},
                "sensitivity": {"designs": {"r": {"kind": "relative"}}},
            },
            r"'sensitivity\.designs\.r\.stores\[0\]': 'Mk\.82' is not allowed in a relative",
        ),
        ({"figures": {"examples": [{"store": "I", "airspeed": 1e4, "alpha": 0}]}}, r"airspeed'"),
    ],
)
def test_what_the_schema_fuzz_found_is_refused(cfg, message):
    with pytest.raises(ConfigError, match=message):
        stochsep.load_config(cfg)


def test_a_whole_float_at_an_integer_key_loads_as_an_integer():
    # JSON Schema calls 61.0 an integer; numpy.linspace(num=61.0) raised a TypeError
    cfg = stochsep.load_config({"envelope": {"grid": {"airspeed": 61.0}}, "seed": 3.0})
    assert type(cfg["envelope"]["grid"]["airspeed"]) is int and type(cfg["seed"]) is int
    assert (
        stochsep.load_config({"sensitivity": {"n_base": 1024.0}})["sensitivity"]["n_base"] == 1024
    )


def test_stages_switched_off_are_not_checked():
    stochsep.load_config({"calibrate": {"enabled": False, "store": "IV", "key": "x"}})
    stochsep.load_config({"sensitivity": {"enabled": False, "n_base": 1000}})
    stochsep.load_config({"release_limit": {"enabled": False, "stores": ["IV"]}})
