"""Figures: trajectories relative to the aircraft, impact-probability maps, Sobol bars.

Importing this module leaves matplotlib's backend alone (a notebook keeps its own): figures
are :class:`matplotlib.figure.Figure` objects on an Agg canvas, made without :mod:`pyplot`,
so writing one needs no display and registers nothing with pyplot.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon, Rectangle

from stochsep.io import atomic_path

__all__ = [
    "plot_aircraft_models",
    "plot_attitude",
    "plot_free_pitch",
    "plot_release",
    "plot_trajectories",
    "save_figure",
]


def _figure(**kwargs: Any) -> Figure:
    """A new figure on its own non-interactive (Agg) canvas, outside pyplot's figure manager."""
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Save ``fig`` atomically in the format given by the path's suffix, then close it.

    The format's own non-interactive canvas writes the file, whatever backend is selected;
    a figure made through pyplot is closed there too.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png", dpi=150, bbox_inches="tight")
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:  # only if someone imported it: never select a backend here
        pyplot.close(fig)
    return path


def _tail_polygon(le: Sequence[float], te: Sequence[float], thickness: float) -> np.ndarray:
    a, b = np.asarray(le, float), np.asarray(te, float)
    e = (b - a) / np.linalg.norm(b - a)
    n = np.array([-e[1], e[0]]) * 0.5 * thickness
    return np.array([a + n, b + n, b - n, a - n])


def plot_trajectories(
    trajs: Sequence[xr.Dataset], ax: Axes | None = None, *, title: str | None = None
) -> Figure:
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
        fig = _figure(figsize=(8, 4.5))
        ax = fig.add_subplot()
    else:
        fig = ax.get_figure()  # type: ignore[assignment]
    first = trajs[0].attrs
    poly = _tail_polygon(
        first["tail_leading_edge"], first["tail_trailing_edge"], first["tail_thickness"]
    )
    ax.add_patch(
        Polygon(poly, closed=True, color="0.3", label="horizontal tail (chord, thickness)")
    )
    ax.plot([0], [0], "ks", ms=6, label="door (release point)")
    for tr in trajs:
        a = tr.attrs
        hit = bool(a["impact"])
        label = (
            f"V={a['airspeed']:.0f} m/s, α={a['alpha']:.0f}°, {a['turbulence']}: "
            f"{'IMPACT' if hit else 'clear'} ({a['min_clearance']:+.2f} m)"
        )
        (line,) = ax.plot(tr["x_aircraft"], tr["z_aircraft"], "-", lw=1.5, label=label)
        ax.add_patch(
            Circle(
                (a["x_closest"], a["z_closest"]),
                a["store_radius"],
                fill=False,
                ec=line.get_color(),
                ls="--",
                lw=1.0,
            )
        )
        ax.plot([a["x_closest"]], [a["z_closest"]], "x", color=line.get_color())
        if "u_f" in tr:
            _flow_arrows(ax, tr)
        if "aircraft_dz" in tr:
            _moving_tail(ax, tr, poly, line.get_color())
    ax.set_xlabel("x, aircraft axes from the door (m, forward +)")
    ax.set_ylabel("z, aircraft axes from the door (m, up +)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    if title:
        ax.set_title(title)
    return fig


def _moving_tail(ax: Axes, tr: xr.Dataset, poly: np.ndarray, color: Any) -> None:
    """The aircraft's plunge (``aircraft_dz``): the path and the tail against the undisturbed aircraft.

    The solid path is relative to the door, which moves; dotted, the same path relative to
    where the door would be without the plunge (each point moved by the door's d(t), earth z,
    turned into aircraft axes), and the tail outlined where the plunge has carried it at the
    closest approach.
    """
    a = float(tr.attrs["pitch_attitude_deg"]) * np.pi / 180.0
    c, s = np.cos(a), np.sin(a)
    d = tr["aircraft_dz"].values
    ax.plot(
        tr["x_aircraft"].values + s * d,
        tr["z_aircraft"].values + c * d,
        ":",
        color=color,
        lw=1.2,
        label="the same path against the undisturbed aircraft",
    )
    dc = float(tr.attrs["aircraft_dz_closest"])
    ax.add_patch(
        Polygon(
            poly + np.array([s * dc, c * dc]),
            closed=True,
            fill=False,
            ec=color,
            ls="--",
            lw=1.0,
            label=f"tail at the closest approach (the aircraft's plunge {dc:+.2f} m)",
        )
    )


def _flow_arrows(ax: Axes, tr: xr.Dataset, n: int = 12) -> None:
    """Arrows of the aircraft's flow field (``u_f``, ``w_f``) at n points along a path.

    In aircraft axes, as the path; their scale is printed in the legend (m/s per m).
    """
    k = np.unique(np.linspace(0, tr.sizes["time"] - 1, n).astype(int))
    a = float(tr.attrs["pitch_attitude_deg"]) * np.pi / 180.0
    c, s = np.cos(a), np.sin(a)
    uf, wf = tr["u_f"].values[k], tr["w_f"].values[k]
    ua, wa = c * uf + s * wf, -s * uf + c * wf  # (earth axes into aircraft axes)
    scale = 4.0  # m/s per m of the drawing
    ax.quiver(
        tr["x_aircraft"].values[k],
        tr["z_aircraft"].values[k],
        ua / scale,
        wa / scale,
        angles="xy",
        scale_units="xy",
        scale=1.0,
        color="tab:blue",
        width=0.003,
        label=f"aircraft's flow at the store ({tr.attrs.get('flow_field', '')}; 1 m = {scale:g} m/s)",
    )


def plot_attitude(
    trajs: Sequence[xr.Dataset], ax: Axes | None = None, *, title: str | None = None
) -> Figure:
    """The store's attitude theta(t) (``aero.hold: free`` trajectories), closest approach marked.

    Parameters
    ----------
    trajs : sequence of xarray.Dataset
        Outputs of :func:`stochsep.trajectory` with a ``theta`` variable (degree).
    ax : matplotlib Axes, optional
        Where to draw; a new figure otherwise.
    title : str, optional
        Axes title.
    """
    if ax is None:
        fig = _figure(figsize=(8, 3))
        ax = fig.add_subplot()
    else:
        fig = ax.get_figure()  # type: ignore[assignment]
    for tr in trajs:
        a = tr.attrs
        t = tr["time"].values
        (line,) = ax.plot(t, tr["theta"], "-", lw=1.5, label=f"V={a['airspeed']:.0f} m/s")
        ax.plot(
            [a["t_closest"]],
            [np.interp(a["t_closest"], t, tr["theta"].values)],
            "x",
            color=line.get_color(),
            label="closest approach",
        )
    ax.axhline(90.0, color="0.6", lw=0.8, ls=":", label="broadside (90°)")
    ax.set_xlabel("time after release (s)")
    ax.set_ylabel("attitude θ (degree, nose up +)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if title:
        ax.set_title(title)
    return fig


def plot_release(tr: xr.Dataset, *, title: str | None = None) -> Figure:
    """One release: its path relative to the aircraft, and theta(t) below when it has one."""
    if "theta" not in tr:
        return plot_trajectories([tr], title=title)
    fig = _figure(figsize=(8, 7.5))
    top, bottom = fig.subplots(2, 1, height_ratios=[3, 2])
    plot_trajectories([tr], ax=top, title=title)
    plot_attitude([tr], ax=bottom)
    return fig


def plot_impact_field(
    field: xr.Dataset,
    *,
    stores: Sequence[str] | None = None,
    levels: Sequence[str] | None = None,
    suptitle: str | None = None,
    paper: dict[tuple[str, str], float] | None = None,
    totals: dict[tuple[str, str], float] | None = None,
) -> Figure:
    """Figure 3 analogue: impact probability (%) over airspeed (m/s and KTAS) x alpha.

    One panel per store (rows) and turbulence level (columns); each bin is annotated with its
    percentage where non-zero. ``totals`` maps (store, level) to our envelope impact probability
    (%, the integral of Table 2: theory §7.1), shown in the panel title; without it the title
    gives the share of the field's (flyable) trajectories that strike, which weights the grid's
    edge points as fully as its inner ones and so differs from the integral. ``paper`` maps
    (store, level) to the paper's total (%), shown beside ours. Bins with trajectories whose
    aircraft cannot fly (``flyable_fraction`` < 1, theory §2.3) are hatched, as in
    :func:`plot_release_limit`; the probabilities are over the flyable trajectories only.
    """
    from stochsep.paper import KNOT

    stores = list(field["store"].values) if stores is None else list(stores)
    levels = list(field["turbulence"].values) if levels is None else list(levels)
    nr, nc = len(stores), len(levels)
    fig = _figure(figsize=(3.6 * nc + 1.2, 3.0 * nr + 0.6), layout="constrained")
    axes = fig.subplots(nr, nc, squeeze=False, sharex=True, sharey=True)
    ve = np.append(field["airspeed_bnds"].values[:, 0], field["airspeed_bnds"].values[-1, 1])
    ae = np.append(field["alpha_bnds"].values[:, 0], field["alpha_bnds"].values[-1, 1])
    mesh = None
    for i, s in enumerate(stores):
        for j, lv in enumerate(levels):
            ax = axes[i, j]
            f = field.sel(store=s, turbulence=lv)
            p = 100.0 * f["impact_probability"].values
            mesh = ax.pcolormesh(ve, ae, p.T, cmap="magma_r", vmin=0, vmax=100, shading="flat")
            for a in range(p.shape[0]):
                for b in range(p.shape[1]):
                    if np.isfinite(p[a, b]) and p[a, b] > 0:
                        ax.text(
                            0.5 * (ve[a] + ve[a + 1]),
                            0.5 * (ae[b] + ae[b + 1]),
                            f"{p[a, b]:.0f}",
                            ha="center",
                            va="center",
                            fontsize=5,
                            color="white" if p[a, b] > 50 else "black",
                        )
            if "flyable_fraction" in f:
                unfit = ~(f["flyable_fraction"].values >= 1.0) & (f["n_trials"].values > 0)
                for a, b in zip(*np.nonzero(unfit), strict=True):
                    ax.add_patch(
                        Rectangle(
                            (ve[a], ae[b]),
                            ve[a + 1] - ve[a],
                            ae[b + 1] - ae[b],
                            facecolor="none",
                            hatch="//",
                            edgecolor="0.6",
                            linewidth=0,
                        )
                    )
            k, n = (
                ("n_flyable_impacts", "n_flyable")
                if "n_flyable" in f
                else ("n_impacts", "n_trials")
            )
            if totals is not None and (s, lv) in totals:
                ttl = f"store {s}, {lv}: {totals[(s, lv)]:.2f} %"
            else:
                tot = 100.0 * float(f[k].sum()) / max(float(f[n].sum()), 1.0)
                ttl = f"store {s}, {lv}: {tot:.2f} % of trajectories"
            if paper and (s, lv) in paper:
                ttl += f" (paper {paper[(s, lv)]:.2f} %)"
            ax.set_title(ttl, fontsize=9)
            if i == nr - 1:
                ax.set_xlabel("true airspeed (m/s)")
            if j == 0:
                ax.set_ylabel("store angle of attack α_B (deg)")
            if i == 0:
                sec = ax.secondary_xaxis("top", functions=(lambda v: v / KNOT, lambda k: k * KNOT))
                sec.set_xlabel("KTAS", fontsize=8)
                sec.tick_params(labelsize=7)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, shrink=0.8, label="impact probability (%)")
    if suptitle:
        fig.suptitle(suptitle)
    return fig


#: line colours of the turbulence levels in the release-limit figure
_LEVEL_COLOURS = {"none": "0.15", "weak": "tab:blue", "moderate": "tab:orange", "strong": "tab:red"}


def plot_release_limit(ds: xr.Dataset, *, floor: float = 1e-9) -> Figure:
    """P(tail strike) against airspeed on a log scale, with its band, targets and limits.

    One panel per store, a line per turbulence level (its confidence band shaded; cells
    without an impact drawn at their upper bound, dotted), the targets as grey dashed lines,
    each limit marked on its target line, the airspeeds the aircraft cannot fly shaded.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.release.release_study`'s result.
    floor : float, optional
        Lowest probability drawn (1); smaller values and lower bounds of 0 sit on it.
    """
    from stochsep.paper import KNOT

    stores = list(ds["store"].values)
    v = ds["airspeed"].values
    fig = _figure(figsize=(4.2 * len(stores) + 0.8, 4.0), layout="constrained")
    axes = fig.subplots(1, len(stores), squeeze=False, sharey=True)[0]
    flyable = ds["flyable"].values.astype(bool)
    for ax, st in zip(axes, stores, strict=True):
        if not flyable.all():
            edge = v[~flyable].max() + 0.5 * (v[1] - v[0])
            ax.axvspan(v[0], edge, facecolor="none", hatch="//", edgecolor="0.8", zorder=0)
        for lv in ds["turbulence"].values:
            c = ds.sel(store=st, turbulence=lv)
            col = _LEVEL_COLOURS.get(str(lv), None)
            p = c["impact_probability"].values
            lo = np.maximum(c["ci_lower"].values, floor)
            hi = np.maximum(c["ci_upper"].values, floor)
            seen_any = p > 0
            ax.fill_between(v, lo, hi, where=seen_any, color=col, alpha=0.18, linewidth=0)
            seen = np.where(p > 0, p, np.nan)
            ax.plot(v, seen, "-", color=col, label=str(lv), linewidth=1.4)
            ax.plot(v, np.where(p > 0, np.nan, hi), ":", color=col, linewidth=1.0)
            for q, t in enumerate(ds["target"].values):
                lim = float(c["release_limit"].values[q])
                if np.isfinite(lim):
                    ax.plot([lim], [t], marker="v", color=col, markersize=6, zorder=5)
        for t in ds["target"].values:
            ax.axhline(t, color="0.5", linestyle="--", linewidth=0.8)
            ax.text(v[-1], t, f" {t:g}", va="center", ha="left", fontsize=7, color="0.4")
        ax.set_yscale("log")
        ax.set_ylim(floor, 1.0)
        ax.set_xlim(v[0], v[-1])
        ax.set_title(f"store {st}", fontsize=10)
        ax.set_xlabel("true airspeed (m/s)")
        sec = ax.secondary_xaxis("top", functions=(lambda x: x / KNOT, lambda k: k * KNOT))
        sec.set_xlabel("KTAS", fontsize=8)
        sec.tick_params(labelsize=7)
    axes[0].set_ylabel(f"P(tail strike), {100 * ds.attrs['confidence']:g} % band")
    axes[-1].legend(title="turbulence", fontsize=8, title_fontsize=8, loc="lower right")
    fig.suptitle(
        "Release limit: ▼ highest airspeed with the upper bound below the target "
        "(dotted: no impact found, its upper bound; hatched: not flyable)",
        fontsize=9,
    )
    return fig


def plot_temperature(ds: xr.Dataset) -> Figure:
    """Calm envelope impact probability (%) against the ISA offset (K), a line per store.

    Offsets at which the aircraft cannot fly the whole envelope (``flyable_fraction`` < 1,
    theory §2.3: the probability is then over the flyable airspeeds only) are hatched, as in
    :func:`plot_release_limit`, and the legend says so.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.temperature.temperature_scan`'s result.
    """
    fig = _figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.subplots()
    dT = ds["isa_offset"].values
    if "flyable_fraction" in ds:
        frac = np.asarray(ds["flyable_fraction"].values, dtype=float)
        half = 0.5 * (dT[1] - dT[0]) if dT.size > 1 else 0.5
        for j, k in enumerate(np.flatnonzero(~(frac >= 1.0))):
            ax.axvspan(
                dT[k] - half,
                dT[k] + half,
                facecolor="none",
                hatch="//",
                edgecolor="0.8",
                zorder=0,
                label=None if j else "part of the envelope not flyable",
            )
    for st in ds["store"].values:
        c = ds.sel(store=st)
        p = 100.0 * c["impact_probability"].values
        e = 100.0 * np.nan_to_num(c["discretisation_error"].values)
        (line,) = ax.plot(
            dT,
            p,
            "o-",
            markersize=3,
            label=f"store {st}: {float(c['change_per_10K']):+.2f} points / 10 K",
        )
        ax.fill_between(dT, p - e, p + e, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("ISA temperature offset (K)")
    ax.set_ylabel("envelope impact probability, no turbulence (%)")
    rho = np.asarray(ds["air_density"].values, dtype=float)

    def to_rho(x: Any) -> Any:
        return np.interp(np.asarray(x, dtype=float), dT, rho)

    def to_offset(r: Any) -> Any:
        return np.interp(np.asarray(r, dtype=float), rho[::-1], dT[::-1])

    sec = ax.secondary_xaxis("top", functions=(to_rho, to_offset))
    sec.set_xlabel("ISA air density (kg/m³)", fontsize=8)
    sec.tick_params(labelsize=7)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def plot_free_pitch(ds: xr.Dataset) -> Figure:
    """P(impact | airspeed) (%) with the attitude free, per Munk factor, beside the held angle.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.free_pitch.free_pitch_study`'s result; the lines are at the pitch rate
        closest to zero.
    """
    stores = list(ds["store"].values)
    fig = _figure(figsize=(4.0 * len(stores), 3.8), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(stores), sharey=True))
    q0 = float(ds["pitch_rate"].values[np.argmin(np.abs(ds["pitch_rate"].values))])
    V = ds["airspeed"].values
    cmap = matplotlib.colormaps["viridis"]
    munk = ds["munk_factor"].values
    for ax, st in zip(axes, stores, strict=True):
        c = ds.sel(store=st)
        for j, f in enumerate(munk):
            p = 100.0 * c["p_airspeed"].sel(munk_factor=f, pitch_rate=q0).values
            color = cmap(j / max(len(munk) - 1, 1))
            ax.plot(V, p, "-", color=color, lw=1.3, label=f"free, Munk factor {f:g}")
        ax.plot(V, 100.0 * c["p_airspeed_held"].values, "k-", lw=2.0, label="angle of attack held")
        ax.set_title(f"store {st} ({ds.attrs['turbulence']})")
        ax.set_xlabel("airspeed (m/s)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(f"P(impact | airspeed), α_B uniform (%); q₀ = {q0:g}°/s")
    axes[0].legend(fontsize=7, loc="upper left")
    return fig


def plot_indicator(ds: xr.Dataset) -> Figure:
    """KS distance (impacting vs clear) and total Sobol' index of the indicator, per design.

    Parameters
    ----------
    ds : xarray.Dataset
        ``sensitivity/indicator.nc`` (:func:`stochsep.indicator.indicator_measures`).
    """
    designs = [str(d) for d in ds["design"].values]
    params = [str(q) for q in ds["parameter"].values]
    fig = _figure(
        figsize=(max(6.0, 0.9 * len(params) + 2.0), 2.4 * len(designs) + 0.6), layout="constrained"
    )
    axes = fig.subplots(len(designs), 1, squeeze=False, sharex=True)[:, 0]
    x = np.arange(len(params))
    for ax, d in zip(axes, designs, strict=True):
        c = ds.sel(design=d)
        ks = np.nan_to_num(c["ks_statistic"].values)
        st = np.nan_to_num(c["ST_indicator"].values)
        err = np.nan_to_num(c["ST_indicator_conf"].values) if "ST_indicator_conf" in c else None
        ax.bar(x - 0.2, ks, 0.4, label="KS distance (impact vs clear)")
        ax.bar(x + 0.2, st, 0.4, yerr=err, capsize=2, label="ST of the impact indicator")
        ax.set_title(f"design {d}", fontsize=9)
        ax.set_ylim(0, 1)
        ax.grid(axis="y", alpha=0.3)
    axes[-1].set_xticks(x, params, rotation=30, ha="right", fontsize=8)
    axes[0].legend(fontsize=7, loc="upper right")
    return fig


def plot_calibration(iterations: xr.Dataset, *, key: str, target: float) -> Figure:
    """Bisection iterates of a calibration: impact probability against the fitted key."""
    fig = _figure(figsize=(6, 4))
    ax = fig.add_subplot()
    x = iterations["value"].values
    y = 100.0 * iterations["impact_probability"].values
    ax.plot(x, y, "o", label="bisection iterates")
    for i, (a, b) in enumerate(zip(x, y, strict=True)):
        ax.annotate(str(i), (a, b), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.axhline(100.0 * target, color="k", ls="--", lw=1, label=f"target {100 * target:.2f} %")
    ax.set_xlabel(f"{key} ({iterations['value'].attrs.get('units', '')})")
    ax.set_ylabel("impact probability (%)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


def plot_sobol(sobol: xr.Dataset, *, title: str | None = None) -> Figure:
    """Bar chart of first-order (S1) and total (ST) Sobol' indices with their intervals.

    One panel per (design, output); ``sobol`` has dims (``design``, ``output``, ``parameter``)
    or (``output``, ``parameter``).
    """
    if "design" not in sobol.dims:
        sobol = sobol.expand_dims(design=[sobol.attrs.get("design_name", "design")])
    designs = list(sobol["design"].values)
    outputs = list(sobol["output"].values)
    params = list(sobol["parameter"].values)
    fig = _figure(
        figsize=(3.2 * len(designs) + 0.5, 2.8 * len(outputs) + 0.5), layout="constrained"
    )
    axes = fig.subplots(len(outputs), len(designs), squeeze=False, sharey=True)
    x = np.arange(len(params))
    for j, d in enumerate(designs):
        for i, o in enumerate(outputs):
            ax = axes[i, j]
            s = sobol.sel(design=d, output=o)
            ax.bar(
                x - 0.18,
                s["S1"].values,
                0.36,
                yerr=s["S1_conf"].values,
                capsize=3,
                label="S1 (first order)",
            )
            ax.bar(
                x + 0.18,
                s["ST"].values,
                0.36,
                yerr=s["ST_conf"].values,
                capsize=3,
                label="ST (total)",
            )
            ax.set_xticks(x, params)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_title(f"{d}: {o}", fontsize=9)
            ax.grid(True, axis="y", alpha=0.3)
            if j == 0:
                ax.set_ylabel("Sobol' index")
    axes[0, 0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return fig


def plot_aircraft_models(ds: xr.Dataset) -> Figure:
    """Table 2, the turbulence effects and the release limits under each aircraft model.

    Left: every Table 2 cell (store × turbulence level) per model with its interval
    (``ci_lower`` to ``ci_upper``: the discretisation estimate of a calm cell, the Monte Carlo
    interval of a turbulent one), the paper's value as a black bar. Middle: every turbulence
    effect (turbulent − calm on the same points) per model with its paired interval (± z s.e.
    at the dataset's ``confidence``), the paper's (its Table 2 differences) as black bars.
    Right: the release limits at the dataset's target per store and level, per model, each
    with its interval from ``release_limit`` up to ``release_limit_upper`` (an open end drawn
    to the axis' edge, ▲; a limit below the axis ▼).

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.aircraft_models.aircraft_models_study`'s result.
    """
    from statistics import NormalDist

    from stochsep.paper import FIGURE3_NO_RISK_BELOW_KTAS, KNOT

    z = NormalDist().inv_cdf(0.5 + float(ds.attrs.get("confidence", 0.95)) / 2)
    models = [str(m) for m in ds["model"].values]
    colours = [f"C{i}" for i in range(len(models))]
    width = 0.7 / max(len(models), 1)
    fig = _figure(figsize=(15.0, 4.4), layout="constrained")
    ax_p, ax_e, ax_v = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.4, 1.1, 0.9]})

    def value(var: str, m: str | None, s: str, lv: str) -> float:
        sel = {"store": s, "turbulence": lv} | ({"model": m} if m is not None else {})
        return 100.0 * float(ds[var].sel(sel))

    def offset(i: int) -> float:
        return (i - (len(models) - 1) / 2) * width

    cells = [(str(s), str(lv)) for s in ds["store"].values for lv in ds["turbulence"].values]
    turb = [(s, lv) for s, lv in cells if lv != "none"]
    for ax, keys in ((ax_p, cells), (ax_e, turb)):
        x = np.arange(len(keys), dtype=float)
        for i, (m, col) in enumerate(zip(models, colours, strict=True)):
            if ax is ax_p:
                y = np.array([value("impact_probability", m, s, lv) for s, lv in keys])
                lo = y - np.array([value("ci_lower", m, s, lv) for s, lv in keys])
                hi = np.array([value("ci_upper", m, s, lv) for s, lv in keys]) - y
            else:
                y = np.array([value("turbulence_effect", m, s, lv) for s, lv in keys])
                lo = hi = z * np.array([value("turbulence_effect_se", m, s, lv) for s, lv in keys])
            ax.errorbar(
                x + offset(i), y, yerr=[lo, hi], fmt="o", color=col, markersize=4, capsize=2,
                label=m,
            )  # fmt: skip
        if ax is ax_p:
            ref = [value("paper_probability", None, s, lv) for s, lv in keys]
        else:
            ref = [
                value("paper_probability", None, s, lv)
                - value("paper_probability", None, s, "none")
                if "none" in ds["turbulence"].values
                else np.nan
                for s, lv in keys
            ]
        ax.plot(x, ref, "_", color="k", markersize=16, markeredgewidth=2, label="paper (Table 2)")
        ax.set_xticks(x, [f"{s}\n{lv}" for s, lv in keys], fontsize=7)
        ax.legend(fontsize=7, loc="best")
    ax_e.axhline(0.0, color="0.6", linewidth=0.8)
    ax_p.set_ylabel("envelope impact probability (%)")
    ax_p.set_title(
        f"Table 2, each model recalibrated on store {ds.attrs['calibration_store']} "
        f"({ds.attrs['calibration_level']})",
        fontsize=9,
    )
    ax_e.set_ylabel("turbulence effect (points)")
    ax_e.set_title(
        f"turbulent − calm on the same points, paired {100 * float(ds.attrs.get('confidence', 0.95)):g} % "
        "interval",
        fontsize=9,
    )
    v = ds["airspeed"].values
    v0, v1 = float(v[0]), float(v[-1])
    groups = [
        (str(s), str(lv))
        for s in ds["release_store"].values
        for lv in ds["release_turbulence"].values
    ]
    xg = np.arange(len(groups), dtype=float)
    for i, (m, col) in enumerate(zip(models, colours, strict=True)):
        for k, (s, lv) in enumerate(groups):
            sel = {"model": m, "release_store": s, "release_turbulence": lv}
            lim = float(ds["release_limit"].sel(sel))
            up = float(ds["release_limit_upper"].sel(sel))
            a = lim if np.isfinite(lim) else v0
            b = up if np.isfinite(up) else v1
            xk = xg[k] + offset(i)
            ax_v.plot([xk, xk], [a, b], "-", color=col, linewidth=3, alpha=0.5)
            marker = "o" if np.isfinite(lim) else "v"
            ax_v.plot([xk], [a], marker, color=col, markersize=5, label=m if k == 0 else None)
            if not np.isfinite(up):
                ax_v.plot([xk], [b], "^", color=col, markersize=5)
    v_paper = FIGURE3_NO_RISK_BELOW_KTAS * KNOT
    ax_v.axhline(v_paper, color="0.5", linestyle=":", linewidth=1.0)
    ax_v.text(
        xg[0] - 0.45, v_paper, " paper: no risk below ~110 KTAS (calm)", fontsize=6,
        ha="left", va="bottom", color="0.4",
    )  # fmt: skip
    ax_v.set_xticks(xg, [f"{s}\n{lv}" for s, lv in groups], fontsize=7)
    ax_v.set_ylim(v0 - 1.0, v1 + 1.0)
    ax_v.set_ylabel("release limit (m/s)")
    ax_v.set_title(
        f"release limit at P ≤ {float(ds['target']):g} (●), bar: its interval",
        fontsize=8,
    )
    ax_v.legend(fontsize=7, loc="lower right")
    fig.suptitle("The study under each aircraft model, each recalibrated", fontsize=10)
    return fig
