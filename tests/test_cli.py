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


def test_trajectory_prints_the_aircraft_trim_and_whether_it_can_fly(tmp_path, capsys):
    # 45 t at 75 m/s, the config's density 1.189 kg/m^3: C_L = m g / (rho V^2 S / 2)
    cl = 45000.0 * 9.80665 / (0.5 * 1.189 * 75.0**2 * 162.1)  # 0.814
    store = ["--mass", "41.5", "--length", "1.17", "--diameter", "0.3", "--alpha", "55"]
    main(["trajectory", *store, "--airspeed", "75"])
    out = capsys.readouterr().out
    assert f"trim_cl={cl:.3f} flyable=True" in out
    # 70 t at 50 m/s cannot fly (C_L > cl_max = 2.0), and is computed all the same
    cfg = tmp_path / "heavy.yaml"
    cfg.write_text("aircraft:\n  mass: 70000.0\n")
    main(["trajectory", "--config", str(cfg), *store, "--airspeed", "50"])
    out = capsys.readouterr().out
    assert "flyable=False" in out and "min_clearance=" in out
