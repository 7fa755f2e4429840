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
