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


def _hatched(ax):
    """The (x0, x1, y0, y1) extents of an axes' hatched patches."""
    out = []
    for p in ax.patches:
        if p.get_hatch():
            box = p.get_extents().transformed(ax.transData.inverted())
            out.append((box.x0, box.x1, box.y0, box.y1))
    return out


def test_the_temperature_figure_hatches_the_offsets_not_wholly_flyable():
    import numpy as np
    import xarray as xr

    from stochsep.plots import plot_temperature

    dT = np.array([-20.0, -10.0, 0.0, 10.0])
    ds = xr.Dataset(
        {
            "impact_probability": (("store", "isa_offset"), [[0.2, 0.21, 0.22, 0.25]]),
            "discretisation_error": (("store", "isa_offset"), [[0.01] * 4]),
            "change_per_10K": ("store", [0.01]),
            "air_density": ("isa_offset", [1.31, 1.27, 1.225, 1.18]),
            "flyable_fraction": ("isa_offset", [1.0, 1.0, 0.75, 0.5]),
        },
        coords={"store": ["II"], "isa_offset": dT},
    )
    ax = plot_temperature(ds).axes[0]
    boxes = sorted(_hatched(ax))
    assert [(round(b[0], 6), round(b[1], 6)) for b in boxes] == [(-5.0, 5.0), (5.0, 15.0)]
    assert "part of the envelope not flyable" in ax.get_legend_handles_labels()[1]
    ds["flyable_fraction"][:] = 1.0
    assert _hatched(plot_temperature(ds).axes[0]) == []


def _field():
    import numpy as np
    import xarray as xr

    ve = np.array([50.0, 60.0, 70.0, 80.0])
    ae = np.array([0.0, 45.0, 90.0])
    shape = (1, 1, 3, 2)
    frac = np.ones(shape)
    frac[0, 0, 0, :] = 0.4  # the slowest airspeed bin, both alpha bins
    frac[0, 0, 1, 1] = 0.9
    dims = ("store", "turbulence", "airspeed", "alpha")
    return xr.Dataset(
        {
            "impact_probability": (dims, np.full(shape, 0.1)),
            "flyable_fraction": (dims, frac),
            "n_trials": (dims, np.full(shape, 10)),
            "n_impacts": (dims, np.full(shape, 1)),
            "airspeed_bnds": (("airspeed", "nv"), np.c_[ve[:-1], ve[1:]]),
            "alpha_bnds": (("alpha", "nv"), np.c_[ae[:-1], ae[1:]]),
        },
        coords={"store": ["II"], "turbulence": ["none"]},
        attrs={"run": "envelope", "aero_model": "hoerner"},
    )


def test_the_impact_field_hatches_the_bins_with_unflyable_trajectories():
    from stochsep.plots import plot_impact_field

    ax = plot_impact_field(_field()).axes[0]
    boxes = sorted((round(b[0], 6), round(b[2], 6)) for b in _hatched(ax))
    assert boxes == [(50.0, 0.0), (50.0, 45.0), (60.0, 45.0)]


def test_the_field_figure_titles_its_panels_with_table_2s_envelope_probability(
    tmp_path, monkeypatch
):
    import stochsep.plots as plots
    from stochsep.io import write_netcdf
    from stochsep.pipeline import step_field_figure

    field = tmp_path / "field.nc"
    write_netcdf(_field(), field)
    table = tmp_path / "impact_probability.csv"
    table.write_text(
        "store,turbulence,aero_model,run,impact_percent\n"
        "II,none,hoerner,envelope,12.3456\n"
        "II,none,cfd-paper,cfd-paper,99.0\n"
    )
    titles = []
    monkeypatch.setattr(
        plots, "save_figure", lambda fig, path: titles.append(fig.axes[0].get_title())
    )
    step_field_figure(str(field), [str(tmp_path / "f.png")], "t", table=str(table))
    assert titles == ["store II, none: 12.35 % (paper 26.09 %)"]
    titles.clear()
    step_field_figure(str(field), [str(tmp_path / "f.png")], "t")  # without the table: the share
    assert titles == ["store II, none: 10.00 % of trajectories (paper 26.09 %)"]
