"""The ``stochsep`` command itself: its version, from the installed distribution."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
from pathlib import Path

import pytest

from stochsep.cli import main


def test_version_option_prints_the_distribution_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"stochsep {importlib.metadata.version('stochsep')}"


def test_installed_command_prints_its_version():
    exe = Path(sys.executable).with_name("stochsep")
    if not exe.exists():
        pytest.skip(f"no console script beside {sys.executable}")
    proc = subprocess.run([str(exe), "--version"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == f"stochsep {importlib.metadata.version('stochsep')}"


@pytest.mark.parametrize(
    ("config", "key"),
    [
        ('study: "paper\\n"\n', "'study'"),
        ("study: ..\n", "'study'"),
        (f"study: {'a' * 300}\n", "'study'"),
        ("release_limit: {targets: [1.5]}\n", "'release_limit.targets[0]'"),
        ("envelope: {grid: {airspeed: 1, alpha: 1}}\n", "'envelope.grid.airspeed'"),
        ("envelope: {airspeed: [80.0, 50.0]}\n", "'envelope.airspeed'"),
        ("calibrate: {store: IV}\n", "'calibrate.store'"),
        ("integration: {dt: .nan}\n", "'integration.dt'"),
    ],
)
def test_a_bad_config_writes_nothing(tmp_path, capsys, config, key):
    """Refused before the samples are read: exit 2, one line naming the key, no file."""
    from stochsep.io import write_netcdf
    from tests.conftest import make_samples

    src, conf = tmp_path / "in" / "s.nc", tmp_path / "in" / "c.yaml"
    src.parent.mkdir()
    write_netcdf(make_samples(33.0, 0.9, 0.3, 60.0, [10.0, 40.0]), src)
    conf.write_text(config)
    out = tmp_path / "out"
    out.mkdir()
    assert main(["evaluate", str(src), "--config", str(conf), "-o", str(out / "o.nc")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"stochsep: error: config key {key}"), err
    assert list(out.iterdir()) == []
    assert sorted(p.name for p in src.parent.iterdir()) == ["c.yaml", "s.nc"]
