"""A study's evaluation runs and what each keeps, from the configuration alone.

Light on imports on purpose: the workflow reads these when it parses, once per job.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Mapping, Sequence
from typing import Any

from stochsep.config import VARIANT_SECTIONS, load_config
from stochsep.errors import ConfigError

__all__ = [
    "MAIN_RUN",
    "PHYSICS",
    "RULE_SECTIONS",
    "config_from_params",
    "field_name",
    "records_plan",
    "rule_keys",
    "rule_params",
    "run_config",
    "run_selection",
    "run_trajectories",
    "runs",
]

#: Name of a study's main evaluation run; the other runs are its declared ``variants``.
MAIN_RUN = "envelope"


def runs(config: Mapping[str, Any]) -> list[str]:
    """The evaluation runs of a study: the main run, then each declared variant."""
    cfg = load_config(config)
    return [MAIN_RUN, *cfg["variants"]]


def _merged(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(dict(base))
    for k, v in override.items():
        out[k] = _merged(out[k], v) if isinstance(v, Mapping) else copy.deepcopy(v)
    return out


def run_config(config: Mapping[str, Any], run: str) -> dict[str, Any]:
    """The configuration of one run: the study's, with a variant's overrides applied.

    Raises
    ------
    ConfigError
        An unknown run, or an override that makes the configuration invalid (the message
        names the variant).
    """
    cfg = load_config(config)
    if run == MAIN_RUN:
        return cfg
    if run not in cfg["variants"]:
        raise ConfigError(
            f"run {run!r}: not {MAIN_RUN!r} nor one of the variants {list(cfg['variants'])}"
        )
    var = cfg["variants"][run]
    merged = dict(cfg)
    for section in VARIANT_SECTIONS:
        if section in var:
            merged[section] = _merged(cfg[section], var[section])
    try:
        return load_config(merged)
    except ConfigError as exc:
        raise ConfigError(f"config key 'variants.{run}': {exc}") from None


def run_selection(config: Mapping[str, Any], run: str) -> tuple[list[str], list[str]]:
    """The stores and turbulence levels a run evaluates."""
    cfg = load_config(config)
    var = {} if run == MAIN_RUN else cfg["variants"][run]
    return list(var.get("stores", cfg["stores"])), list(
        var.get("levels", cfg["envelope"]["levels"])
    )


def field_name(run: str) -> str:
    """File stem of a run's impact field: ``impact_field`` or ``impact_field-<variant>``."""
    return "impact_field" if run == MAIN_RUN else f"impact_field-{run}"


def run_trajectories(config: Mapping[str, Any], run: str) -> int:
    """Trajectories of a run: its design points times their realisations.

    Equal to :func:`stochsep.sampling.n_trajectories` of the run's design (tested), computed
    from the configuration alone.
    """
    cfg = load_config(config)
    env = cfg["envelope"]
    stores, levels = run_selection(cfg, run)
    if env["design"] == "grid":
        points = env["grid"]["airspeed"] * env["grid"]["alpha"]
    else:
        points = env["n_points"]
    per_store = sum(1 if lv == "none" else env["realizations"] for lv in levels)
    return len(stores) * points * per_store


def records_plan(records: Mapping[str, Any], n: int) -> tuple[str, int]:
    """What an evaluate job keeps per trajectory: ``('all'|'every'|'none', k)``.

    ``records.mode: auto`` keeps every trajectory up to ``records.max_trajectories`` in the
    run and none beyond; ``every`` keeps realisations 0, k, 2k, ... of every point.
    """
    mode = records["mode"]
    if mode == "auto":
        return ("all", 1) if n <= records["max_trajectories"] else ("none", 0)
    if mode == "every":
        return "every", int(records["every"])
    return mode, 1 if mode == "all" else 0


# ---------------------------------------------------------------- the config each rule reads
#: What every trajectory depends on.
PHYSICS = (
    "study",
    "seed",
    "aircraft",
    "atmosphere",
    "aero",
    "release",
    "integration",
    "turbulence",
)

#: The config (dotted prefixes) each rule reads: its params carry exactly these leaves, so an
#: edit reruns only the rules that read the edited key. ``run.stores`` and ``run.levels`` are a
#: run's selection (the study's, or a variant's).
RULE_SECTIONS: dict[str, tuple[str, ...]] = {
    "sample": ("study", "seed", "envelope", "stores", "run"),
    "evaluate": (*PHYSICS, "statistics", "records"),
    "impact_field": ("study", "seed", "envelope.airspeed", "envelope.alpha", "fields"),
    "tables": ("study", "seed", "fields.confidence", "fields.interval"),
    "example_trajectories": (*PHYSICS, "stores", "figures.examples"),
    "calibrate": (
        *PHYSICS,
        "stores",
        "envelope.airspeed",
        "envelope.alpha",
        "envelope.grid",
        "calibrate",
    ),
    "sensitivity_sample": (
        "study",
        "seed",
        "stores",
        "sensitivity.designs",
        "sensitivity.n_base",
        "sensitivity.pce_order",
        "sensitivity.pce_samples",
    ),
    "sensitivity_evaluate": (
        *PHYSICS,
        "envelope.airspeed",
        "envelope.alpha",
        "sensitivity.grid",
        "sensitivity.level",
        "sensitivity.designs",
    ),
    "sobol": ("study", "seed", "stores", "sensitivity.designs", "sensitivity.n_resamples"),
    "pce": ("study", "seed", "stores", "sensitivity.designs", "sensitivity.pce_order"),
    "sensitivity_summary": ("study", "seed", "stores", "sensitivity.designs"),
    "sensitivity_indicator": (
        *PHYSICS,
        "stores",
        "envelope.airspeed",
        "envelope.alpha",
        "sensitivity.designs",
        "sensitivity.level",
        "sensitivity.n_base",
        "sensitivity.n_resamples",
    ),
    "release_limit": (*PHYSICS, "stores", "envelope.alpha", "release_limit"),
    "temperature": (
        *PHYSICS,
        "stores",
        "envelope.airspeed",
        "envelope.alpha",
        "envelope.grid",
        "temperature",
    ),
    "free_pitch": (*PHYSICS, "stores", "envelope.airspeed", "envelope.alpha", "free_pitch"),
    "aircraft_models": (
        *PHYSICS,
        "stores",
        "envelope",
        "fields.confidence",
        "fields.interval",
        "statistics",
        "calibrate.target",
        "calibrate.store",
        "calibrate.level",
        "calibrate.bracket",
        "calibrate.tolerance",
        "calibrate.grid",
        "release_limit",
        "aircraft_models",
    ),
}


def _leaves(node: Any, prefix: str) -> list[tuple[str, Any]]:
    """(dotted path, value) of every leaf; a key with a dot in it is bracketed: ``[a.b]``."""
    if isinstance(node, Mapping) and node:
        out: list[tuple[str, Any]] = []
        for k in sorted(node):
            part = f"[{k}]" if "." in str(k) else str(k)
            out += _leaves(node[k], f"{prefix}.{part}")
        return out
    return [(prefix, node)]


def _path_parts(key: str) -> list[str]:
    """The parts of a :func:`_leaves` path: split at dots outside brackets, brackets removed."""
    return [p[1:-1] if p.startswith("[") else p for p in re.findall(r"\[[^\]]*\]|[^.]+", key)]


def _node(cfg: Mapping[str, Any], dotted: str) -> Any:
    node: Any = cfg
    for part in dotted.split("."):
        node = node[part]
    return node


def _run_view(config: Mapping[str, Any], run: str) -> dict[str, Any]:
    cfg = dict(run_config(config, run))
    stores, levels = run_selection(config, run)
    cfg["run"] = {"stores": stores, "levels": levels}
    return cfg


def rule_keys(config: Mapping[str, Any], rule: str, run: str = MAIN_RUN) -> list[str]:
    """The dotted config keys (leaves) that ``rule`` reads, for one run."""
    view = _run_view(config, run)
    return [k for prefix in RULE_SECTIONS[rule] for k, _ in _leaves(_node(view, prefix), prefix)]


def rule_params(config: Mapping[str, Any], rule: str, run: str = MAIN_RUN) -> list[str]:
    """A rule's params: one ``'dotted.key=<json>'`` string per config leaf it reads.

    Snakemake compares params one by one, so its rerun reason names the edited keys.
    """
    view = _run_view(config, run)
    return [
        f"{k}={json.dumps(v, sort_keys=True)}"
        for prefix in RULE_SECTIONS[rule]
        for k, v in _leaves(_node(view, prefix), prefix)
    ]


def config_from_params(params: Sequence[str]) -> dict[str, Any]:
    """The configuration a rule received (:func:`rule_params`), validated.

    Keys it did not receive take their defaults, and ``run`` (the run's selection) is kept
    beside them.
    """
    raw: dict[str, Any] = {}
    for item in params:
        key, _, text = str(item).partition("=")
        node = raw
        parts = _path_parts(key)
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = json.loads(text)
    run = raw.pop("run", None)
    # the default examples name the paper's stores: a rule that does not read the figures
    # gets none, so that the cross-check of examples against stores holds for any study
    raw.setdefault("figures", {}).setdefault("examples", [])
    # likewise the default calibration names store I: a rule that does not read it gets none
    raw.setdefault("calibrate", {}).setdefault("enabled", False)
    cfg = load_config(raw)
    if run is not None:
        cfg["run"] = run
    return cfg
