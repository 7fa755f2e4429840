"""Figures are written without touching matplotlib's selected backend."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent(
    """
    import sys
    import matplotlib
    before = matplotlib.get_backend()
    import stochsep.plots as plots
    assert matplotlib.get_backend() == before, (before, matplotlib.get_backend())
    import xarray as xr
    t = [0.0, 0.1, 0.2]
    tr = xr.Dataset({"x_aircraft": ("time", [0.0, -0.5, -1.5]),
                     "z_aircraft": ("time", [0.0, -0.2, -0.6])}, coords={"time": t})
    tr.attrs.update(impact=0, min_clearance=0.4, x_closest=-1.5, z_closest=-0.6,
                    store_radius=0.45, airspeed=60.0, alpha=40.0, turbulence="none",
                    tail_leading_edge=[-4.0, -0.9], tail_trailing_edge=[-6.0, -0.9],
                    tail_thickness=0.2)
    out = plots.save_figure(plots.plot_trajectories([tr], title="t"), sys.argv[1])
    assert matplotlib.get_backend() == before, (before, matplotlib.get_backend())
    assert "matplotlib.pyplot" not in sys.modules
    print(before)
    """
)


def test_import_and_save_leave_the_backend_alone(tmp_path):
    png = tmp_path / "fig.png"
    env = {**os.environ, "MPLBACKEND": "svg"}
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(png)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "svg"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*.part"))
