"""Figures: trajectories relative to the aircraft, impact-probability maps, Sobol bars."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from stochsep.io import atomic_path  # noqa: E402

__all__ = ["plot_trajectories", "save_figure"]


def save_figure(fig: plt.Figure, path: str | os.PathLike[str]) -> Path:
    """Save ``fig`` atomically in the format given by the path's suffix, then close it."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png", dpi=150, bbox_inches="tight")
    plt.close(fig)
    return path


def _tail_polygon(le: Sequence[float], te: Sequence[float], thickness: float) -> np.ndarray:
    a, b = np.asarray(le, float), np.asarray(te, float)
    e = (b - a) / np.linalg.norm(b - a)
    n = np.array([-e[1], e[0]]) * 0.5 * thickness
    return np.array([a + n, b + n, b - n, a - n])


def plot_trajectories(trajs: Sequence[xr.Dataset], ax: plt.Axes | None = None, *, title: str | None = None) -> plt.Figure:
    """Store paths in aircraft axes (from the door), with the tail chord drawn to scale.

    Parameters
    ----------
    trajs : sequence of xarray.Dataset
        Outputs of :func:`stochsep.trajectory` (same tail geometry).
    ax : matplotlib Axes, optional
        Where to draw; a new figure otherwise.
    title : str, optional
        Axes title.
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 4.5))
    else:
        fig = ax.figure
    first = trajs[0].attrs
    poly = _tail_polygon(first["tail_leading_edge"], first["tail_trailing_edge"], first["tail_thickness"])
    ax.add_patch(Polygon(poly, closed=True, color="0.3", label="horizontal tail (chord, thickness)"))
    ax.plot([0], [0], "ks", ms=6, label="door (release point)")
    for tr in trajs:
        a = tr.attrs
        hit = bool(a["impact"])
        label = (f"V={a['airspeed']:.0f} m/s, α={a['alpha']:.0f}°, {a['turbulence']}: "
                 f"{'IMPACT' if hit else 'clear'} ({a['min_clearance']:+.2f} m)")
        (line,) = ax.plot(tr["x_aircraft"], tr["z_aircraft"], "-", lw=1.5, label=label)
        ax.add_patch(Circle((a["x_closest"], a["z_closest"]), a["store_radius"], fill=False,
                            ec=line.get_color(), ls="--", lw=1.0))
        ax.plot([a["x_closest"]], [a["z_closest"]], "x", color=line.get_color())
    ax.set_xlabel("x, aircraft axes from the door (m, forward +)")
    ax.set_ylabel("z, aircraft axes from the door (m, up +)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    if title:
        ax.set_title(title)
    return fig
