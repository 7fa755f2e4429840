"""Loading and validating a study configuration.

The JSON Schema (draft 2020-12) in ``stochsep/data/config.schema.yaml`` is the single source of
truth for keys, types, ranges and defaults; ``workflow/schemas/config.schema.yaml`` is the same
file, used by Snakemake's ``validate`` before any job runs.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import re
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import yaml

from stochsep.errors import ConfigError

__all__ = ["config_sha256", "get_key", "is_validated", "load_config", "schema", "set_key"]

#: The turbulence levels, in the order of their stream-key codes (theory §5.4).
LEVELS = ("none", "weak", "moderate", "strong")

#: Marker key of a validated configuration. Its value is :func:`config_sha256` of the content
#: that was validated, so the marker survives ``dict(cfg)``, ``copy.deepcopy`` and a round trip
#: through YAML or Snakemake's ``params``, but not a change: :func:`load_config` skips the
#: validation only where the content still hashes to the marker, and a configuration edited
#: after loading (``cfg["aero"]["model"] = ...``, :func:`set_key`) is validated again.
_LOADED = "_stochsep_validated"


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """Return the configuration JSON Schema as a dictionary."""
    text = resources.files("stochsep").joinpath("data/config.schema.yaml").read_text()
    return yaml.safe_load(text)


def _fill_defaults(instance: dict[str, Any], sch: Mapping[str, Any]) -> None:
    """Fill ``default`` values of ``sch``'s properties into ``instance``, recursively."""
    for key, sub in sch.get("properties", {}).items():
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        kind = sub.get("type")
        is_object = kind == "object" or (isinstance(kind, list) and "object" in kind)
        if isinstance(instance.get(key), dict) and is_object:
            _fill_defaults(instance[key], sub)
    extra = sch.get("additionalProperties")
    if isinstance(extra, Mapping) and extra.get("type") == "object":
        for key, value in instance.items():
            if key not in sch.get("properties", {}) and isinstance(value, dict):
                _fill_defaults(value, extra)


def _dotted(path: Any) -> str:
    parts: list[str] = []
    for p in path:
        if isinstance(p, int):
            parts.append(f"[{p}]")
        else:
            parts.append(("." if parts else "") + str(p))
    return "".join(parts) or "<top level>"


def _allowed(err: jsonschema.ValidationError) -> str:
    """Describe in words what ``err``'s schema allows."""
    s = err.schema if isinstance(err.schema, Mapping) else {}
    v = err.validator
    if v == "enum":
        return "one of " + ", ".join(repr(x) for x in s["enum"])
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "type"):
        lo = s.get("minimum", s.get("exclusiveMinimum"))
        hi = s.get("maximum", s.get("exclusiveMaximum"))
        lo_b = "[" if "minimum" in s else "("
        hi_b = "]" if "maximum" in s else ")"
        kind = s.get("type", "value")
        kind = " or ".join(kind) if isinstance(kind, list) else kind
        if lo is None and hi is None:
            return f"{'an' if kind[0] in 'aeiou' else 'a'} {kind}"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        art = "an" if kind[0] in "aeiou" else "a"
        return f"{art} {kind} in {lo_b}{lo_s}, {hi_s}{hi_b}"
    if v == "additionalProperties":
        return "only the keys " + ", ".join(sorted(s.get("properties", {})))
    if v in ("minItems", "maxItems"):
        return f"a list of {s.get('minItems', 0)} to {s.get('maxItems', 'any')} items"
    if v == "pattern":
        return f"a string matching {s['pattern']}"
    if v in ("minLength", "maxLength"):
        if "minLength" not in s:
            return f"a string of at most {s['maxLength']} characters"
        return f"a string of {s['minLength']} to {s.get('maxLength', 'any')} characters"
    if v == "required":
        return "the keys " + ", ".join(s.get("required", []))
    return err.message


def _raise_first(errors: list[jsonschema.ValidationError]) -> None:
    err = min(errors, key=lambda e: (len(e.path), _dotted(e.path)))
    key = _dotted(err.path)
    if err.validator == "additionalProperties":
        known = set(err.schema.get("properties", {}))
        unknown = sorted(set(err.instance) - known, key=repr)  # keys may be of mixed types
        where = f"config key '{key}'" if err.path else "config"
        raise ConfigError(
            f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; allowed: {_allowed(err)}"
        )
    if err.validator == "required":
        raise ConfigError(f"config key '{key}': {err.message}")
    shown = repr(err.instance)
    if isinstance(err.instance, str) and len(shown) > 80:  # a 300-character name, say
        shown = f"{shown[:60]}... ({len(err.instance)} characters)"
    raise ConfigError(f"config key '{key}': {shown} is not allowed; expected {_allowed(err)}")


#: most RK4 steps one trajectory may take (integration.t_max / integration.dt): a step of
#: 1e-9 s would otherwise run a batch for hours (and size trajectory()'s record at 40 GB)
MAX_STEPS = 1_000_000


def _semantic_checks(cfg: dict[str, Any], base: Path | None) -> None:
    integ = cfg["integration"]
    if integ["t_max"] / integ["dt"] > MAX_STEPS:
        raise ConfigError(
            f"config key 'integration.dt': {integ['dt']!r} s gives "
            f"{integ['t_max'] / integ['dt']:.3g} steps over integration.t_max = "
            f"{integ['t_max']!r} s; allowed: >= t_max / {MAX_STEPS:g} = "
            f"{integ['t_max'] / MAX_STEPS:.3g} s"
        )
    if cfg["aero"]["hold"] == "free":
        if integ["t_max"] / integ["pitch_dt"] > MAX_STEPS:
            raise ConfigError(
                f"config key 'integration.pitch_dt': {integ['pitch_dt']!r} s gives "
                f"{integ['t_max'] / integ['pitch_dt']:.3g} steps over integration.t_max; "
                f"allowed: >= t_max / {MAX_STEPS:g} = {integ['t_max'] / MAX_STEPS:.3g} s"
            )
        if cfg["aero"]["model"] == "cfd-paper":
            raise ConfigError(
                "config key 'aero.hold': 'free' needs coefficients at every angle of attack; "
                "allowed with aero.model 'hoerner' or 'tabulated', not 'cfd-paper'"
            )
    tail = cfg["aircraft"]["tail"]
    if tail.get("height") is not None:
        tail["leading_edge"] = [tail["leading_edge"][0], float(tail["height"])]
        tail["trailing_edge"] = [tail["trailing_edge"][0], float(tail["height"])]
    if tail["leading_edge"] == tail["trailing_edge"]:
        raise ConfigError(
            "config key 'aircraft.tail.trailing_edge': equals aircraft.tail.leading_edge "
            f"{tail['leading_edge']!r}; the tail chord must have a positive length"
        )
    if tail["trailing_edge"][0] >= tail["leading_edge"][0]:
        raise ConfigError(
            f"config key 'aircraft.tail.trailing_edge': x = {tail['trailing_edge'][0]!r} m must lie "
            f"aft of (be less than) the leading edge x = {tail['leading_edge'][0]!r} m"
        )
    h = cfg["statistics"]["histogram"]
    nbins = (h["upper"] - h["lower"]) / h["width"]  # inf for a width of 5e-324
    if h["upper"] <= h["lower"] or not nbins <= 10000 or abs(nbins - round(nbins)) > 1e-6:
        raise ConfigError(
            "config key 'statistics.histogram': upper - lower must be a positive whole number "
            f"(at most 10000) of widths; got lower {h['lower']!r}, upper {h['upper']!r}, "
            f"width {h['width']!r} m"
        )
    _check_ranges(cfg)
    _check_stages(cfg)
    _check_variants(cfg)
    for i, ex in enumerate(cfg["figures"]["examples"]):
        if ex["store"] not in cfg["stores"]:
            raise ConfigError(
                f"config key 'figures.examples[{i}].store': {ex['store']!r} is not one of the "
                f"stores {list(cfg['stores'])}"
            )
    _check_flow_field(cfg["aircraft"], base)
    aero = cfg["aero"]
    if aero["model"] == "tabulated":
        if not aero.get("table"):
            raise ConfigError(
                "config key 'aero.table': null is not allowed with aero.model 'tabulated'; "
                "expected the path of a CSV or NetCDF table of cl, cd over alpha (deg)"
            )
        aero["table"] = _resolved_path("aero.table", aero["table"], base)
    if aero["moment"].get("table"):
        aero["moment"]["table"] = _resolved_path("aero.moment.table", aero["moment"]["table"], base)
        if cfg["free_pitch"]["enabled"]:
            raise ConfigError(
                "config key 'free_pitch.enabled': true, but the free_pitch stage sweeps "
                "aero.moment.munk_factor, which aero.moment.table replaces; allowed: false when "
                "aero.moment.table is set (the study itself runs the table with aero.hold: free)"
            )


def _check_flow_field(aircraft: dict[str, Any], base: Path | None) -> None:
    """The flow field's table exists (model table); the door lies inboard of the vortex tip.

    With the horseshoe (theory §4.4) the trailing vortices stand at y_A = +-b'/2 = +-pi b / 8:
    a door station at or beyond the tip would put the store outboard of the tip vortex, in its
    upwash, which the single horseshoe does not model. Within the core of the tip the
    regularised law stays finite, so only ``door_station >= pi b / 8`` is refused.
    """
    ff = aircraft["flow_field"]
    if ff["model"] == "table":
        if not ff.get("table"):
            raise ConfigError(
                "config key 'aircraft.flow_field.table': null is not allowed with "
                "aircraft.flow_field.model 'table'; expected the path of a CSV or NetCDF table "
                "of u_over_v, w_over_v over x, z (m)"
            )
        ff["table"] = _resolved_path("aircraft.flow_field.table", ff["table"], base)
    if ff["model"] == "horseshoe":
        tip = math.pi * aircraft["wing"]["span"] / 8.0
        if aircraft["door_station"] >= tip:
            raise ConfigError(
                f"config key 'aircraft.door_station': {aircraft['door_station']!r} m is not "
                f"allowed with the horseshoe of aircraft.wing.span {aircraft['wing']['span']!r} "
                f"m; allowed: [0, {tip:.6g}) m, inboard of the vortex tip pi b / 8"
            )


#: most bins of an impact field along one axis (fields.airspeed_bin, fields.alpha_bin)
MAX_FIELD_BINS = 10_000


def axis_size(lo: float, hi: float, step: float) -> int:
    """Points of the axis lo, lo + step, ... up to hi (0 unless lo < hi)."""
    if not lo < hi:
        return 0
    n = (hi - lo) / step + 1e-9  # inf for a step of 5e-324: saturate rather than overflow
    return math.floor(n) + 1 if n < 2**62 else 2**62


def _check_ranges(cfg: dict[str, Any]) -> None:
    """A [low, high] pair must rise, and a step or bin must give a sane number of points."""
    env, f = cfg["envelope"], cfg["fields"]
    for key, unit, bin_key in (("airspeed", "m/s", "airspeed_bin"), ("alpha", "deg", "alpha_bin")):
        lo, hi = env[key]
        if not lo < hi:
            raise ConfigError(
                f"config key 'envelope.{key}': [{lo!r}, {hi!r}] {unit} is not allowed; expected "
                "two numbers, the first below the second"
            )
        bins = (hi - lo) / f[bin_key]
        if not bins <= MAX_FIELD_BINS:
            raise ConfigError(
                f"config key 'fields.{bin_key}': {f[bin_key]!r} {unit} gives {bins:.3g} bins "
                f"over envelope.{key}; allowed: >= {(hi - lo) / MAX_FIELD_BINS:.3g} {unit} "
                f"(at most {MAX_FIELD_BINS} bins)"
            )
    rl = cfg["release_limit"]
    (lo, hi), step = rl["airspeed"], rl["step"]
    if not lo < hi:
        raise ConfigError(
            f"config key 'release_limit.airspeed': [{lo!r}, {hi!r}] m/s is not allowed; "
            "expected two numbers, the first below the second"
        )
    n = axis_size(lo, hi, step)
    if not 2 <= n <= 128:
        raise ConfigError(
            f"config key 'release_limit.step': {step!r} m/s gives {n} airspeeds over "
            f"[{lo!r}, {hi!r}] m/s; allowed: 2 to 128 airspeeds (each keys 2**25 random streams)"
        )
    tp = cfg["temperature"]
    (lo, hi), step = tp["isa_offset"], tp["step"]
    n = axis_size(lo, hi, step)
    if not 3 <= n <= 121:
        raise ConfigError(
            f"config key 'temperature.isa_offset': [{lo!r}, {hi!r}] K by temperature.step "
            f"{step!r} K gives {n} offsets; allowed: 3 to 121 offsets, the first below the last"
        )


def _check_stages(cfg: dict[str, Any]) -> None:
    """What an enabled stage would refuse when its job runs, refused before anything runs."""
    stores = list(cfg["stores"])
    for section in ("release_limit", "free_pitch"):
        if cfg[section]["enabled"]:
            for i, s in enumerate(cfg[section]["stores"] or []):
                if s not in stores:
                    raise ConfigError(
                        f"config key '{section}.stores[{i}]': {s!r} is not one of the stores "
                        f"{stores}"
                    )
    cal = cfg["calibrate"]
    if cal["enabled"]:
        if cal["store"] not in stores:
            raise ConfigError(
                f"config key 'calibrate.store': {cal['store']!r} is not one of the stores {stores}"
            )
        lo, hi = cal["bracket"]
        if not lo < hi:
            raise ConfigError(
                f"config key 'calibrate.bracket': [{lo!r}, {hi!r}] is not allowed; expected two "
                "numbers, the first below the second"
            )
        try:
            value = get_key(cfg, cal["key"])
        except ConfigError:
            value = "<none>"
        numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not (numeric or (value is None and cal["key"] == "aircraft.tail.height")):
            raise ConfigError(
                f"config key 'calibrate.key': {cal['key']!r} is not allowed; expected the dotted "
                "name of a numeric config key (such as aircraft.tail.height)"
            )
    from stochsep.aircraft_models import check_section  # light; it imports this module

    check_section(cfg)
    sens = cfg["sensitivity"]
    for name, design in sens["designs"].items() if sens["enabled"] else ():
        for i, s in enumerate(design.get("stores", stores) if design["kind"] == "relative" else []):
            if not re.fullmatch(r"[A-Za-z0-9_-]+", s):
                raise ConfigError(
                    f"config key 'sensitivity.designs.{name}.stores[{i}]': {s!r} is not allowed "
                    f"in a relative design; expected a store name of [A-Za-z0-9_-] (the design "
                    f"{name}-{s} is a file name and the workflow's design wildcard)"
                )
    n = sens["n_base"]
    if sens["enabled"] and n & (n - 1):
        raise ConfigError(
            f"config key 'sensitivity.n_base': {n!r} is not allowed; expected a power of two "
            f"(Sobol' points), e.g. {1 << (n.bit_length() - 1)} or {1 << n.bit_length()}"
        )


def _resolved_path(key: str, value: str, base: Path | None) -> str:
    """The absolute path of a table file named by config ``key``, tried from ``base`` too.

    Raises
    ------
    ConfigError
        If the file does not exist; the message names ``key``.
    """
    path = Path(value)
    if not path.is_absolute() and base is not None and not path.exists():
        if (base / path).exists():
            path = base / path
    if not path.exists():
        raise ConfigError(f"config key {key!r}: file {str(value)!r} does not exist")
    return str(path.resolve())


#: Config sections that a variant may override (everything a trajectory depends on).
VARIANT_SECTIONS = ("aircraft", "atmosphere", "aero", "release", "integration", "turbulence")


def _check_variants(cfg: dict[str, Any]) -> None:
    """Fill the default variant (the Figure 5 run) and check each variant's selection."""
    if cfg.get("variants") is None and cfg["cfd_paper"]["store"] not in cfg["stores"]:
        cfg["variants"] = {}  # a study of other stores: no Figure 5 run unless declared
    if cfg.get("variants") is None:
        cp = cfg["cfd_paper"]
        cfg["variants"] = {
            "cfd-paper": {
                "aero": {"model": "cfd-paper"},
                "stores": [cp["store"]],
                "levels": [cp["level"]],
            }
        }
    for name, var in cfg["variants"].items():
        key = f"variants.{name}"
        if name == "envelope":
            raise ConfigError(f"config key '{key}': 'envelope' is the name of the main run")
        for s in var.get("stores", []):
            if s not in cfg["stores"]:
                raise ConfigError(
                    f"config key '{key}.stores': {s!r} is not one of {list(cfg['stores'])}"
                )
        for section in VARIANT_SECTIONS:
            _check_override(var.get(section, {}), cfg[section], f"{key}.{section}")
    for name, design in cfg["sensitivity"]["designs"].items():
        key = f"sensitivity.designs.{name}.overrides"
        for section, override in (design.get("overrides") or {}).items():
            if section not in VARIANT_SECTIONS:
                raise ConfigError(
                    f"config key '{key}': unknown section {section!r}; allowed: "
                    f"{', '.join(VARIANT_SECTIONS)}"
                )
            _check_override(override, cfg[section], f"{key}.{section}")


def _check_override(override: Mapping[str, Any], base: Mapping[str, Any], key: str) -> None:
    for k, v in override.items():
        if k not in base:
            raise ConfigError(
                f"config key '{key}': unknown key {k!r}; allowed: {', '.join(sorted(base))}"
            )
        if isinstance(v, Mapping):
            if not isinstance(base[k], Mapping):
                raise ConfigError(f"config key '{key}.{k}': expected a value, not a mapping")
            _check_override(v, base[k], f"{key}.{k}")


def load_config(source: str | Path | Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Load, validate and complete a study configuration.

    Parameters
    ----------
    source : str, Path, Mapping or None
        Path of a YAML file, a mapping (e.g. Snakemake's ``config``), an already loaded
        configuration, or None for the built-in defaults.

    Returns
    -------
    dict
        A new nested dictionary with every default filled in. Units are SI, angles degrees.
        It carries a marker (the SHA-256 of its content): passed to ``load_config`` again,
        unchanged or as a copy, it is returned (copied) without being validated again; once
        edited, it is validated again in full.

    Raises
    ------
    ConfigError
        If the file cannot be read, or a key is unknown, missing, of the wrong type or out of
        range; the message names the key (dotted path), the bad value and what is allowed.
    """
    base: Path | None = None
    if source is None:
        raw: Any = {}
    elif isinstance(source, Mapping):
        raw = copy.deepcopy(dict(source))
    elif not isinstance(source, (str, os.PathLike)):
        raise ConfigError(
            "config: expected a YAML file path, a mapping of keys or None, "
            f"got {type(source).__name__}"
        )
    else:
        path = Path(source)
        base = path.parent
        try:
            raw = yaml.safe_load(path.read_text())
        except FileNotFoundError:
            raise ConfigError(f"config file {str(path)!r} does not exist") from None
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise ConfigError(f"config file {str(path)!r} is not readable YAML: {first}") from None
        if raw is None:
            raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(
            f"config: expected a mapping of keys at the top level, got {type(raw).__name__}"
        )
    if is_validated(raw):  # validated before, unchanged since: once per process is enough
        return raw
    raw.pop(_LOADED, None)
    _validate(raw, base)
    raw[_LOADED] = config_sha256(raw)
    return raw


def _check_finite(node: Any, path: tuple[Any, ...] = ()) -> None:
    """ConfigError at the first NaN or infinity: JSON Schema's range checks let NaN through."""
    if isinstance(node, Mapping):
        for key, value in node.items():
            _check_finite(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _check_finite(value, (*path, i))
    elif isinstance(node, (float, np.floating)) and not math.isfinite(node):
        raise ConfigError(
            f"config key '{_dotted(path)}': {float(node)!r} is not allowed; expected a finite number"
        )


def _whole_integers(node: Any, sch: Mapping[str, Any]) -> None:
    """Integer keys given as whole floats (``grid: {airspeed: 61.0}``) become ints.

    JSON Schema calls 61.0 an integer, but numpy's ``linspace`` and ``range`` refuse a float.
    """
    if isinstance(node, dict):
        props, extra = sch.get("properties", {}), sch.get("additionalProperties")
        items = [(k, props.get(k, extra)) for k in node]
    elif isinstance(node, list) and isinstance(sch.get("items"), Mapping):
        items = [(i, sch["items"]) for i in range(len(node))]
    else:
        return
    for key, sub in items:
        if not isinstance(sub, Mapping):
            continue
        kind = sub.get("type")
        kinds = {kind} if isinstance(kind, str) else set(kind or ())
        value = node[key]
        if "integer" in kinds and "number" not in kinds and isinstance(value, float):
            node[key] = int(value)
        else:
            _whole_integers(value, sub)


def _check_keys(node: Any, path: tuple[Any, ...] = ()) -> None:
    """ConfigError at the first mapping key that is not a string (YAML allows ``1: ...``)."""
    if isinstance(node, Mapping):
        for key, value in node.items():
            if not isinstance(key, str):
                raise ConfigError(
                    f"config key '{_dotted(path)}': key {key!r} is not a string; "
                    "expected names as strings"
                )
            _check_keys(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            _check_keys(value, (*path, i))


def _validate(raw: dict[str, Any], base: Path | None) -> None:
    """Check ``raw`` against the schema, fill its defaults and run the semantic checks."""
    _check_keys(raw)
    validator = jsonschema.Draft202012Validator(schema())
    errors = list(validator.iter_errors(raw))
    if errors:
        _raise_first(errors)
    _check_finite(raw)
    _fill_defaults(raw, schema())
    _whole_integers(raw, schema())
    errors = list(validator.iter_errors(raw))
    if errors:
        _raise_first(errors)
    _semantic_checks(raw, base)


def is_validated(cfg: Mapping[str, Any]) -> bool:
    """Whether ``cfg`` is a configuration :func:`load_config` returned, unchanged since.

    True when its marker holds the SHA-256 of its current content; a copy (``dict``,
    ``copy.deepcopy``) of a loaded configuration keeps it, any edit loses it.
    """
    marker = cfg.get(_LOADED)
    if not isinstance(marker, str):
        return False
    try:
        return marker == config_sha256(cfg)
    except (TypeError, ValueError):  # content that has no canonical JSON form
        return False


def config_sha256(cfg: Mapping[str, Any]) -> str:
    """SHA-256 of the canonical JSON form of a (loaded) configuration."""
    clean = {k: v for k, v in cfg.items() if k != _LOADED}
    return hashlib.sha256(json.dumps(clean, sort_keys=True, default=str).encode()).hexdigest()


def _child(node: Any, part: str, dotted: str) -> Any:
    """``node[part]``: a mapping's key, or a list's index (``release.velocity.0``)."""
    if isinstance(node, Mapping) and part in node:
        return node[part]
    if isinstance(node, list) and part.isdigit() and int(part) < len(node):
        return node[int(part)]
    raise ConfigError(f"config key '{dotted}': no such key")


def get_key(cfg: Mapping[str, Any], dotted: str) -> Any:
    """Return the value at a dotted key path such as ``'aircraft.tail.thickness'``.

    A numeric part indexes a list: ``'release.velocity.0'`` is the x component.
    """
    node: Any = cfg
    for part in dotted.split("."):
        node = _child(node, part, dotted)
    return node


def set_key(cfg: Mapping[str, Any], dotted: str, value: Any) -> dict[str, Any]:
    """Return a deep copy of ``cfg`` with the value at a dotted key path replaced.

    A numeric part indexes a list, as in :func:`get_key`.
    """
    new = copy.deepcopy(dict(cfg))
    node: Any = new
    parts = dotted.split(".")
    for part in parts[:-1]:
        node = _child(node, part, dotted)
    last = parts[-1]
    if isinstance(node, list) and last.isdigit() and int(last) < len(node):
        node[int(last)] = value
    elif isinstance(node, dict) and (last in node or not isinstance(node, list)):
        node[last] = value
    else:
        raise ConfigError(f"config key '{dotted}': no such key")
    return new
