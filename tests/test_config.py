"""A configuration is validated once per process, and again once it was edited."""

from __future__ import annotations

import copy

import jsonschema
import pytest
import yaml

import stochsep
from stochsep import ConfigError
from stochsep.config import _LOADED, config_sha256, is_validated, set_key


@pytest.fixture
def validations(monkeypatch) -> list[int]:
    """Counts the schema validators stochsep.config builds (one per full validation)."""
    calls: list[int] = []
    real = jsonschema.Draft202012Validator

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(jsonschema, "Draft202012Validator", counting)
    return calls


def test_loaded_config_is_not_validated_again(validations):
    cfg = stochsep.load_config({"aircraft": {"mass": 40000}})
    assert len(validations) == 1 and is_validated(cfg)
    for again in (cfg, dict(cfg), copy.deepcopy(cfg), yaml.safe_load(yaml.safe_dump(cfg))):
        out = stochsep.load_config(again)
        assert out == cfg and out is not again
    assert len(validations) == 1


def test_reloaded_config_is_a_copy(validations):
    cfg = stochsep.load_config()
    out = stochsep.load_config(cfg)
    out["aero"]["k"] = 0.5
    assert cfg["aero"]["k"] != 0.5 and is_validated(cfg) and not is_validated(out)


def test_edited_config_is_validated_again(validations):
    cfg = stochsep.load_config()
    edited = copy.deepcopy(cfg)
    edited["aero"]["model"] = "cfd-paper"  # as the pipeline's cfd-paper variant does
    assert not is_validated(edited)
    out = stochsep.load_config(edited)
    assert len(validations) == 2 and out["aero"]["model"] == "cfd-paper" and is_validated(out)
    assert stochsep.load_config(set_key(cfg, "aircraft.mass", 41000.0))["aircraft"]["mass"] == 41000
    assert len(validations) == 3


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("aircraft.mass", -1.0),
        ("aero.model", "panel"),
        ("integration.dt", "x"),
        ("integration.pitch_method", "euler"),
        ("integration.pitch_tol", 0.0),
        ("integration.pitch_tol", 1e-13),
        ("integration.pitch_tol", 0.02),
    ],
)
def test_edited_config_with_a_bad_value_is_refused(key, value):
    cfg = stochsep.load_config()
    with pytest.raises(ConfigError, match=f"'{key}'"):
        stochsep.load_config(set_key(cfg, key, value))
    shallow = dict(cfg)
    shallow[key.split(".")[0]] = set_key(cfg, key, value)[key.split(".")[0]]
    with pytest.raises(ConfigError, match=f"'{key}'"):
        stochsep.load_config(shallow)


def test_a_stale_or_forged_marker_does_not_skip_validation(validations):
    with pytest.raises(ConfigError, match=r"'aircraft\.mass'"):
        stochsep.load_config({"aircraft": {"mass": -1}, _LOADED: True})
    bad = {"aircraft": {"mass": -1}}
    with pytest.raises(ConfigError, match=r"'aircraft\.mass'"):
        stochsep.load_config({**bad, _LOADED: config_sha256(stochsep.load_config())})
    assert len(validations) == 3


def test_marker_is_not_part_of_the_config_hash():
    cfg = stochsep.load_config()
    clean = {k: v for k, v in cfg.items() if k != _LOADED}
    assert config_sha256(cfg) == config_sha256(clean) == cfg[_LOADED]
