"""Report builders: pure functions from result Datasets to Markdown (no file I/O, no Snakemake).

Every sentence that states a finding (a ranking, a dominance, a tie, a significance) is derived
from the numbers passed in, so a builder fed made-up indices says what those indices say.

Conventions of :func:`sensitivity_summary`
------------------------------------------
* An index's interval is ``ST ± ST_conf`` (``ST_conf`` is the half-width of SALib's bootstrap
  interval, at the Dataset's ``conf_level``, 95 % by default).
* The leader *leads clearly* when its interval lies wholly above the runner-up's; otherwise it
  leads, but its interval overlaps the runner-up's. Two parameters *tie* when their intervals
  overlap. Non-overlap of two intervals is a conservative test of a difference.
* Interactions are measured by ``ΣST − 1`` (zero for an additive model, positive with
  interactions). Its half-width combines the ``ST_conf`` in quadrature, which treats the
  bootstrap errors of the indices as independent (they share resamples, so this is an
  approximation). Interactions are *significant* when the interval excludes zero from above.
* The polynomial-chaos (PCE) ranking *agrees* when its order equals SALib's, or differs only
  between parameters that SALib's intervals cannot separate.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from stochsep import paper

__all__ = [
    "POOR_LOO",
    "IndexFinding",
    "aircraft_models_section",
    "calm_cell_sentences",
    "curvature_section",
    "flyable_envelope_sentences",
    "index_finding",
    "model_pairs",
    "ranking_text",
    "release_limit_sentences",
    "sensitivity_summary",
    "study_summary",
    "table2_section",
    "turbulence_effect_sentences",
]

#: A PCE leave-one-out error above this is reported as a poor surrogate whose ranking carries
#: little weight (relative error: 0.1 = the surrogate misses 10 % of the output variance).
POOR_LOO = 0.1

#: The store parameters for which the model's physical explanation below holds.
STORE_PARAMETERS = ("mass", "length", "diameter")


@dataclass(frozen=True)
class IndexFinding:
    """What the total-order indices of one design × output say.

    Attributes
    ----------
    order : tuple of str
        Parameters by decreasing ST.
    st, conf : dict
        ST and its interval half-width per parameter.
    leads_clearly : bool
        The leader's interval lies wholly above the runner-up's.
    overlaps_leader : tuple of str
        Parameters whose interval overlaps the leader's.
    ties : tuple of tuple of str
        Runs of consecutive parameters in ``order`` (leader excluded) whose intervals overlap.
    interactions, interactions_conf : float
        ``ΣST − 1`` and its half-width (quadrature).
    pce_order : tuple of str or None
        Parameters by decreasing PCE ST, when a PCE estimate is given.
    pce_agrees : bool or None
        The PCE order equals ``order`` up to swaps of parameters whose intervals overlap.
    loo_error : float
        The PCE leave-one-out error (NaN when unknown).
    """

    order: tuple[str, ...]
    st: dict[str, float]
    conf: dict[str, float]
    leads_clearly: bool
    overlaps_leader: tuple[str, ...]
    ties: tuple[tuple[str, ...], ...]
    interactions: float
    interactions_conf: float
    pce_order: tuple[str, ...] | None = None
    pce_agrees: bool | None = None
    loo_error: float = math.nan

    @property
    def leader(self) -> str:
        """The parameter with the largest ST."""
        return self.order[0]

    @property
    def interactions_significant(self) -> bool:
        """ΣST − 1 significantly above zero (its interval lies wholly above zero)."""
        return self.interactions - self.interactions_conf > 0

    @property
    def interactions_negative(self) -> bool:
        """ΣST − 1 significantly below zero: impossible for exact indices (estimator error)."""
        return self.interactions + self.interactions_conf < 0

    def overlap(self, a: str, b: str) -> bool:
        """Whether the ST intervals of parameters ``a`` and ``b`` overlap."""
        return _overlap(self.st[a], self.conf[a], self.st[b], self.conf[b])


def _overlap(x: float, cx: float, y: float, cy: float) -> bool:
    return abs(x - y) <= cx + cy


def _ordered(values: Mapping[str, float]) -> tuple[str, ...]:
    # stable: equal values keep the parameter order of the Dataset
    return tuple(sorted(values, key=lambda q: -values[q]))


def _agrees(order: Sequence[str], other: Sequence[str], finding_overlap: Any) -> bool:
    """``other`` equals ``order`` up to swaps of parameters whose intervals overlap."""
    pos = {q: i for i, q in enumerate(other)}
    for i, a in enumerate(order):
        for b in order[i + 1 :]:
            if pos[a] > pos[b] and not finding_overlap(a, b):
                return False
    return True


def index_finding(
    st: Mapping[str, float],
    conf: Mapping[str, float],
    pce_st: Mapping[str, float] | None = None,
    loo_error: float = math.nan,
) -> IndexFinding:
    """Rank, dominance, ties, interactions and PCE agreement from total-order indices.

    Parameters
    ----------
    st, conf : mapping
        Parameter -> ST and the half-width of its interval (finite values).
    pce_st : mapping, optional
        Parameter -> ST of the polynomial-chaos surrogate.
    loo_error : float
        Leave-one-out error of that surrogate.
    """
    st = {q: float(v) for q, v in st.items()}
    conf = {q: float(conf[q]) for q in st}
    order = _ordered(st)
    lead = order[0]
    if len(order) > 1:
        second = order[1]
        clearly = st[lead] - conf[lead] > st[second] + conf[second]
    else:
        clearly = True
    overl = tuple(q for q in order[1:] if _overlap(st[lead], conf[lead], st[q], conf[q]))
    ties: list[tuple[str, ...]] = []
    run: list[str] = []
    for a, b in itertools.pairwise(order[1:]):
        if _overlap(st[a], conf[a], st[b], conf[b]):
            run = run or [a]
            run.append(b)
        elif run:
            ties.append(tuple(run))
            run = []
    if run:
        ties.append(tuple(run))
    inter = sum(st.values()) - 1.0
    inter_conf = math.sqrt(sum(c * c for c in conf.values()))
    p_order = None
    p_agree = None
    if pce_st is not None and all(math.isfinite(float(pce_st[q])) for q in st):
        p_order = _ordered({q: float(pce_st[q]) for q in st})
        p_agree = _agrees(order, p_order, lambda a, b: _overlap(st[a], conf[a], st[b], conf[b]))
    return IndexFinding(
        order=order,
        st=st,
        conf=conf,
        leads_clearly=clearly,
        overlaps_leader=overl,
        ties=tuple(ties),
        interactions=inter,
        interactions_conf=inter_conf,
        pce_order=p_order,
        pce_agrees=p_agree,
        loo_error=float(loo_error),
    )


def ranking_text(f: IndexFinding, *, with_ties: bool = True) -> str:
    """``a > b ≈ c``: decreasing ST, ``≈`` between neighbours whose intervals overlap."""
    out = f.order[0]
    for a, b in zip(f.order, f.order[1:], strict=False):
        out += (" ≈ " if with_ties and f.overlap(a, b) else " > ") + b
    return out


def _and(names: Sequence[str]) -> str:
    names = list(names)
    if len(names) <= 1:
        return "".join(names)
    return ", ".join(names[:-1]) + " and " + names[-1]


def _fmt(x: float, c: float) -> str:
    return f"{x:.3f} ± {c:.3f}"


def finding_sentences(f: IndexFinding) -> list[str]:
    """The findings of one design × output, each sentence computed from ``f``."""
    lead = f.leader
    out = []
    if len(f.order) == 1:
        out.append(f"{lead} is the only parameter (ST {_fmt(f.st[lead], f.conf[lead])}).")
    elif f.leads_clearly:
        second = f.order[1]
        out.append(
            f"{lead} leads clearly (ST {_fmt(f.st[lead], f.conf[lead])}; next {second} "
            f"{_fmt(f.st[second], f.conf[second])}, the intervals are separated)."
        )
    else:
        over = f.overlaps_leader
        whose = _and([f"{q}'s" for q in over])
        out.append(
            f"{lead} leads, but its interval overlaps {whose} "
            f"(ST {_fmt(f.st[lead], f.conf[lead])} against "
            + ", ".join(f"{q} {_fmt(f.st[q], f.conf[q])}" for q in over)
            + "): the data do not separate them."
        )
    for run in f.ties:
        out.append(f"{_and(run)} tie (their intervals overlap).")
    inter = f"ΣST − 1 = {_fmt(f.interactions, f.interactions_conf)}"
    if f.interactions_significant:
        out.append(f"{inter}: the interactions are significant (the interval excludes 0).")
    elif f.interactions_negative:
        out.append(
            f"{inter} lies below 0, which exact indices cannot: the estimates are unreliable at "
            "this sample size."
        )
    else:
        out.append(f"{inter}: no significant interactions (the interval includes 0).")
    if f.pce_order is not None:
        poor = math.isfinite(f.loo_error) and f.loo_error > POOR_LOO
        if list(f.pce_order) == list(f.order):
            s = "The polynomial chaos gives the same ranking"
        elif f.pce_agrees:
            s = (
                f"The polynomial chaos ranks {' > '.join(f.pce_order)}, which differs only where "
                "SALib's intervals overlap"
            )
        else:
            s = f"The polynomial chaos disagrees: it ranks {' > '.join(f.pce_order)}"
        if poor:
            s += f" (but its LOO error {f.loo_error:.2g} > {POOR_LOO:g}: a poor surrogate)"
        out.append(s + ".")
    return out


def _spans(designs: Mapping[str, Mapping[str, Any]], relative: Collection[str]) -> list[str]:
    from stochsep.sensitivity import parse_distribution

    spans = []
    for d, params in designs.items():
        if d in relative:
            continue
        parts = []
        for q, spec in params.items():
            dist = parse_distribution(spec, key=f"sensitivity.designs.{d}.parameters.{q}")
            lo, hi = float(dist.inv(0.025)), float(dist.inv(0.975))  # central 95 % range
            if q in STORE_PARAMETERS and hi + lo > 0:
                parts.append(f"{q} ±{100 * (hi - lo) / (hi + lo):.0f} %")
            else:  # a config key (an offset, a velocity component): its range as such
                parts.append(f"{q} {lo:.4g} to {hi:.4g}")
        spans.append(f"{d}: central 95 % of " + ", ".join(parts) + " around the mid-range")
    return spans


def _with_design(ds: xr.Dataset) -> xr.Dataset:
    if "design" not in ds.dims:
        ds = ds.expand_dims(design=[str(ds.attrs.get("design_name", "design"))])
    return ds


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def sensitivity_summary(
    sobol: xr.Dataset,
    pce: xr.Dataset | None,
    designs: Mapping[str, Mapping[str, Any]] | None = None,
    *,
    relative_designs: Collection[str] | None = None,
) -> str:
    """Markdown section on the sensitivity study: table, findings per case, leaders, and why.

    Parameters
    ----------
    sobol : xarray.Dataset
        SALib indices with dims (``design``, ``output``, ``parameter``) (``design`` optional):
        ``ST``, ``ST_conf`` (interval half-widths); attribute ``conf_level`` if known.
    pce : xarray.Dataset or None
        Polynomial-chaos indices on the same dims: ``ST`` and ``loo_error`` (``output``).
    designs : mapping, optional
        Design -> {parameter: distribution spec} (``sensitivity_model.expand_designs``); adds
        each parameter's relative span for the non-relative designs.
    relative_designs : collection of str, optional
        Designs that vary each parameter by the same relative spread around one store's
        nominal values (default: the design names starting with ``relative``).

    Returns
    -------
    str
        Markdown ending in a newline. Parameter names are taken from the Datasets.
    """
    sobol = _with_design(sobol)
    pce = _with_design(pce) if pce is not None else None
    params = [str(q) for q in sobol["parameter"].values]
    design_names = [str(d) for d in sobol["design"].values]
    relative = (
        set(relative_designs)
        if relative_designs is not None
        else {d for d in design_names if d.startswith("relative")}
    )
    conf_level = float(sobol.attrs.get("conf_level", 0.95))
    lines = [
        "## Sensitivity to " + _and(params),
        "",
        f"Total-order Sobol' indices ST (SALib, Saltelli design, bootstrap {100 * conf_level:g} % "
        "interval as ±half-width) and the polynomial-chaos estimate of the same indices "
        "(chaospy regression, LOO error). In a ranking, `≈` joins neighbours whose intervals "
        "overlap.",
        "",
        "| design | output | "
        + " | ".join(f"ST {q}" for q in params)
        + " | ranking (SALib) | ranking (PCE) | PCE LOO |",
        "|---|---|" + "---|" * len(params) + "---|---|---|",
    ]
    findings: dict[tuple[str, str], IndexFinding] = {}
    notes: list[str] = []
    # designs vary different parameters (the file holds their union; NaN where not varied)
    present = {
        d: [q for q in params if bool(np.isfinite(sobol["ST"].sel(design=d, parameter=q)).any())]
        for d in design_names
    }
    for d in design_names:
        for o in (str(x) for x in sobol["output"].values):
            s = sobol.sel(design=d, output=o)
            st = {q: float(s["ST"].sel(parameter=q)) for q in present[d]}
            ci = {q: float(s["ST_conf"].sel(parameter=q)) for q in present[d]}
            p_st: dict[str, float] | None = None
            loo = math.nan
            if pce is not None and d in pce["design"].values and o in pce["output"].values:
                p = pce.sel(design=d, output=o)
                p_st = {q: float(p["ST"].sel(parameter=q)) for q in present[d]}
                loo = float(p["loo_error"]) if "loo_error" in p else math.nan
            cells = " | ".join(_fmt(st[q], ci[q]) if q in st else "–" for q in params)
            if _flyability_output(o) and not any(math.isfinite(x) for x in st.values()):
                continue  # not analysed: every row of the design flies everywhere
            if not _finite(*st.values(), *ci.values()):
                lines.append(f"| {d} | {o} | {cells} | n/a | n/a | {loo:.2e} |")
                notes.append(f"**{d}, {o}**: no finite indices (a constant output?).")
                continue
            f = index_finding(st, ci, p_st, loo)
            findings[(d, o)] = f
            prank = " > ".join(f.pce_order) if f.pce_order is not None else "–"
            lines.append(f"| {d} | {o} | {cells} | {ranking_text(f)} | {prank} | {loo:.2e} |")
    lines.append("")
    for (d, o), f in findings.items():
        lines.append(f"- **{d}, {o}**: " + " ".join(finding_sentences(f)))
    for n in notes:
        lines.append(f"- {n}")
    if findings:
        lines += ["", _leaders_paragraph(findings)]
    flyable = flyable_envelope_sentences(findings)
    if flyable:
        lines += ["", " ".join(flyable)]
    why = _explanation(
        findings, relative, sorted({q for d in relative if d in present for q in present[d]})
    )
    if why:
        lines += ["", why]
    spans = _spans(designs or {}, relative)
    if spans:
        lines += [
            "",
            "A population design ranks by how widely each parameter varies as much as by its "
            "effect: " + "; ".join(spans) + ".",
        ]
    return "\n".join(lines) + "\n"


#: the suffix of a sensitivity output integrated over every airspeed, flyable or not
ALL_AIRSPEEDS = "_all_airspeeds"


def _flyability_output(name: str) -> bool:
    """An output analysed only where a design's rows cannot all fly everywhere."""
    return name == "flyable_fraction" or name.endswith(ALL_AIRSPEEDS)


def flyable_envelope_sentences(findings: Mapping[tuple[str, str], IndexFinding]) -> list[str]:
    """What the flyable envelope changes in each design's ranking (theory §2.3), computed.

    For every design with an output over the flyable envelope (``impact_probability``,
    ``mean_clearance``) and the same output over every airspeed (``*_all_airspeeds``):
    whether the leader over every airspeed still leads, and which total indices moved by
    more than their two intervals together; and what decides ``flyable_fraction``.

    Parameters
    ----------
    findings : mapping
        (design, output) -> :class:`IndexFinding`.

    Returns
    -------
    list of str
        One sentence per comparison; empty when no design has both outputs.
    """
    out: list[str] = []
    for (d, o), new in findings.items():
        old = findings.get((d, o + ALL_AIRSPEEDS))
        if old is None:
            continue
        was = old.leader
        head = f"**{d}, {o} over the flyable envelope** against every airspeed:"
        if new.leader == was:
            lead = (
                f"{was} still leads (ST {_fmt(new.st[was], new.conf[was])}, against "
                f"{_fmt(old.st[was], old.conf[was])} over every airspeed)"
            )
        else:
            rank = new.order.index(was) + 1
            tie = " (its interval overlaps the leader's)" if new.overlap(was, new.leader) else ""
            lead = (
                f"{was}, which led over every airspeed (ST {_fmt(old.st[was], old.conf[was])}), "
                f"no longer leads: it ranks {rank} of {len(new.order)} with "
                f"{_fmt(new.st[was], new.conf[was])}{tie}, and {new.leader} leads with "
                f"{_fmt(new.st[new.leader], new.conf[new.leader])} "
                f"({_fmt(old.st[new.leader], old.conf[new.leader])} before)"
            )
        moved = sorted(
            (
                q
                for q in new.st
                if q in old.st and abs(new.st[q] - old.st[q]) > new.conf[q] + old.conf[q]
            ),
            key=lambda q: -abs(new.st[q] - old.st[q]),
        )
        if moved:
            what = "the total indices that moved beyond their intervals: " + ", ".join(
                f"{q} {old.st[q]:.3f} → {new.st[q]:.3f}" for q in moved
            )
        else:
            what = "no total index moved beyond its intervals"
        out.append(f"{head} {lead}; {what}.")
    for (d, o), f in findings.items():
        if o == "flyable_fraction":
            out.append(
                f"**{d}**: whether the aircraft can fly at an airspeed of the envelope "
                f"(flyable_fraction) is decided by {ranking_text(f)} "
                f"(ST of {f.leader} {_fmt(f.st[f.leader], f.conf[f.leader])})."
            )
    return out


def _leaders_paragraph(findings: Mapping[tuple[str, str], IndexFinding]) -> str:
    by_leader: dict[str, list[str]] = {}
    for (d, o), f in findings.items():
        by_leader.setdefault(f.leader, []).append(f"{d} / {o}")
    n = len(findings)
    parts = [
        f"{q} in {len(cases)} of {n} ({', '.join(cases)})"
        for q, cases in sorted(by_leader.items(), key=lambda kv: -len(kv[1]))
    ]
    text = "Largest total index by design × output: " + "; ".join(parts) + "."
    ref = paper.MOST_INFLUENTIAL_PARAMETER
    params = set(next(iter(findings.values())).order)
    if ref in params:
        n_ref = len(by_leader.get(ref, []))
        n_clear = sum(1 for f in findings.values() if f.leader == ref and f.leads_clearly)
        if n_ref == n:
            text += f" As the paper found, {ref} is the most influential parameter everywhere"
            text += "." if n_clear == n else f", clearly so in {n_clear} of {n} cases."
        elif n_ref == 0:
            text += f" Unlike the paper, which found {ref} the most influential, it leads nowhere."
        else:
            text += (
                f" The paper found {ref} the most influential; here it leads in {n_ref} of {n} "
                "cases."
            )
    return text


def _explanation(
    findings: Mapping[tuple[str, str], IndexFinding],
    relative: Collection[str],
    params: Sequence[str],
) -> str:
    """The physical reason for length leading, printed only where the numbers show it."""
    if set(params) != set(STORE_PARAMETERS):
        return ""
    rel = {k: f for k, f in findings.items() if k[0] in relative}
    if not rel or any(f.leader != "length" for f in rel.values()):
        return ""
    text = (
        "Why length leads in the relative designs (each parameter varied by the same relative "
        "spread): mass, length and diameter enter the aerodynamics only through the ratio "
        "S/m = L·D/m (the acceleration scale ρS/2m), so at equal relative spread they act "
        "alike there; length alone also sets the bounding radius R = ½√(L² + D²) that must "
        "clear the tail (L > D, so R grows almost one for one with L while D barely moves it)."
    )
    tied = [
        f for f in rel.values() if ("mass", "diameter") in f.ties or ("diameter", "mass") in f.ties
    ]
    if len(tied) == len(rel):
        text += " Accordingly mass and diameter tie behind it in every relative case."
    elif tied:
        text += f" Mass and diameter tie behind it in {len(tied)} of {len(rel)} relative cases."
    return text


# ---------------------------------------------------------------- the study summary
def _pm(x: float) -> str:
    return "—" if not _finite(x) else f"{x:+.2f}"


def table2_section(table: Any) -> list[str]:
    """Markdown lines: Table 2 with each cell's error named, and the turbulence effects.

    ``table`` is the main run's rows of :func:`stochsep.fields.impact_table_from_statistics`
    (a pandas DataFrame).
    """
    lines = [
        "## Impact probability (%), ours beside the paper's Table 2",
        "",
        "Each envelope probability is an integral over the release envelope "
        f"({table['quadrature'].iloc[0]}). Calm cells are deterministic: their error is the "
        "discretisation estimate (difference to the grid of every other point). Turbulent cells "
        "carry the Monte Carlo standard error (s.e.); the turbulence effect is the turbulent − calm "
        "difference on the same points, with its paired standard error (* where its 95 % interval "
        "excludes zero).",
        "",
        "| store | turbulence | ours | error | paper | ours − paper | turbulence effect (points) |",
        "|---|---|---|---|---|---|---|",
    ]
    for _, r in table.iterrows():
        calm = r["mc_se_percent"] == 0
        disc = r["discretisation_percent"]
        grid = f"± {disc:.2f}" if _finite(disc) else "n/a: the grid cannot be halved"
        if calm:
            err = f"± {disc:.2f} discretisation" if _finite(disc) else f"discretisation {grid}"
        else:
            err = f"± {r['mc_se_percent']:.2f} s.e. (grid {grid})"
        eff = "—"
        if _finite(r["effect_points"]):
            star = " *" if bool(r["effect_significant"]) else ""
            eff = f"{r['effect_points']:+.2f} ± {r['effect_se_points']:.2f}{star}"
        pp = "—" if not _finite(r["paper_percent"]) else f"{r['paper_percent']:.2f}"
        lines.append(
            f"| {r['store']} | {r['turbulence']} | {r['impact_percent']:.2f} | {err} | {pp} | "
            f"{_pm(r['difference_points'])} | {eff} |"
        )
    eff = table[np.isfinite(table["effect_points"].astype(float))]
    if len(eff):
        sig = eff[eff["effect_significant"].astype(bool)]
        up = sig[sig["effect_points"] > 0]
        down = sig[sig["effect_points"] < 0]
        parts = [
            f"{len(sig)} of the {len(eff)} turbulence effects are distinguishable from zero at 95 %"
        ]
        if len(up):
            parts.append(
                "turbulence raises the risk for "
                + _and([f"{r['store']}/{r['turbulence']}" for _, r in up.iterrows()])
            )
        if len(down):
            parts.append(
                ("lowers it for " if len(up) else "turbulence lowers the risk for ")
                + _and([f"{r['store']}/{r['turbulence']}" for _, r in down.iterrows()])
            )
        rng = (float(eff["effect_points"].min()), float(eff["effect_points"].max()))
        lo, hi = paper.turbulence_effect_range()
        size = max(abs(rng[0]), abs(rng[1]))
        lines += [
            "",
            "; ".join(parts)
            + f". The effects range from {rng[0]:+.2f} to {rng[1]:+.2f} points"
            + (
                f", all smaller than the paper's {lo:+.1f} to {hi:+.1f}."
                if size < lo
                else f"; the paper's range from {lo:+.1f} to {hi:+.1f}."
            ),
        ]
    return lines


def curvature_section(effect: Any, table: Any, curvature: Mapping[str, float]) -> list[str]:
    """Markdown lines: the curvature prediction ΔP ≈ ½ σ_c² P''(h) beside the measured effect.

    ``effect`` is :func:`stochsep.fields.turbulence_effect_from_statistics` (σ_c is its
    ``std_change_m``), ``table`` the main run's Table 2 rows and ``curvature`` P''(h) (m-2)
    per store at the calibrated tail height.
    """
    rows = []
    for _, r in effect.iterrows():
        if r["store"] not in curvature:
            continue
        t = table[(table["store"] == r["store"]) & (table["turbulence"] == r["turbulence"])]
        if t.empty:
            continue
        t = t.iloc[0]
        pred = 50.0 * r["std_change_m"] ** 2 * curvature[r["store"]]  # points
        rows.append(
            (r["store"], r["turbulence"], r["std_change_m"], curvature[r["store"]], pred, t)
        )
    if not rows:
        return []
    lines = [
        "",
        "### Why turbulence moves the probability so little: the curvature argument",
        "",
        "For zero-mean gusts that shift a trajectory's clearance by δ (spread σ_c), the envelope "
        "probability becomes E[P(h − δ)] ≈ P(h) + ½ σ_c² P''(h), where P(h) is the calm envelope "
        "probability as a function of the tail height: to first order the gusts cancel, and "
        "what is left is set by the curvature of P at the calibrated height (five-point "
        "stencil of the calibration).",
        "",
        "| store | turbulence | σ_c (m) | P'' (m⁻²) | predicted ΔP (points) | measured ΔP (points) |",
        "|---|---|---|---|---|---|",
    ]
    agree = 0
    for store, lv, sig, d2, pred, t in rows:
        meas, se = float(t["effect_points"]), float(t["effect_se_points"])
        same_sign = (pred > 0) == (meas > 0) or abs(meas) <= 2 * se
        agree += int(same_sign)
        lines.append(
            f"| {store} | {lv} | {sig:.3f} | {d2:+.3f} | {pred:+.2f} | {meas:+.2f} ± {se:.2f} |"
        )
    lines += [
        "",
        f"The prediction has the measured sign (or the measurement is within two standard "
        f"errors of zero) in {agree} of {len(rows)} cases. The prediction is second order in "
        "σ_c and uses one height shift for the whole envelope, so it gives the sign and the "
        "scale, not the exact value.",
    ]
    return lines


def study_summary(
    table: Any,
    calibration: Mapping[str, Any] | None,
    *,
    effect: Any = None,
    sensitivity: str | None = None,
    release: Any = None,
    temperature: Any = None,
    free_pitch: Any = None,
    aircraft_models: Any = None,
    main_run: str = "envelope",
    n_paper: int = paper.N_TRAJECTORIES,
) -> str:
    """``summary.md`` of a study, every finding computed from the numbers passed in.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's ``tables/impact_probability.csv`` (all runs).
    calibration : Mapping or None
        The calibration JSON (None: the study ran no calibration).
    effect : pandas.DataFrame, optional
        :func:`stochsep.fields.turbulence_effect_from_statistics` of the main run.
    sensitivity : str, optional
        The sensitivity section (Markdown).
    release : xarray.Dataset, optional
        The release-limit stage's result (:func:`release_section`).
    temperature : xarray.Dataset, optional
        The temperature scan (:func:`temperature_section`).
    free_pitch : xarray.Dataset, optional
        The free-attitude envelope (:func:`free_pitch_section`).
    aircraft_models : xarray.Dataset, optional
        The study under each aircraft model (:func:`aircraft_models_section`).
    """
    main = table[table["run"] == main_run]
    var = table[table["run"] != main_run]
    lines = [
        "# stochsep study summary",
        "",
        f"Trajectories evaluated in the envelope study: {int(main['n_trials'].sum())} "
        f"(the paper ran {n_paper}); variants: "
        + (
            ", ".join(f"{r} {int(g['n_trials'].sum())}" for r, g in var.groupby("run", sort=False))
            or "none"
        )
        + ".",
        "",
        *table2_section(main),
    ]
    if not var.empty:
        lines += [
            "",
            "## Variants (the config's `variants`; `cfd-paper` is the paper's Figure 5)",
            "",
        ]
    for _, r in var.iterrows():
        pp = "" if not _finite(r["paper_percent"]) else f" (paper {r['paper_percent']:.2f} %)"
        err = (
            f"± {r['discretisation_percent']:.2f} discretisation"
            if r["mc_se_percent"] == 0
            else f"± {r['mc_se_percent']:.2f} s.e."
        )
        lines.append(
            f"- {r['run']} (aero model `{r['aero_model']}`), store {r['store']}, "
            f"{r['turbulence']}: {r['impact_percent']:.2f} % {err}{pp}"
        )
    cal: Mapping[str, Any] = calibration or {}
    if cal:
        lines += _calibration_lines(cal, main)
    if effect is not None and len(effect):
        lines += [
            "",
            "## What turbulence does to each trajectory",
            "",
            "Against the calm trajectory at the same airspeed and α_B: the change of the "
            "minimum clearance, and the shares of trajectories that turbulence turns into "
            "impacts and out of impacts.",
            "",
            "| store | turbulence | mean Δclearance (m) | std Δclearance (m) | clear → impact (%) | impact → clear (%) | net (points) |",
            "|---|---|---|---|---|---|---|",
        ]
        for _, r in effect.iterrows():
            lines.append(
                f"| {r['store']} | {r['turbulence']} | {r['mean_change_m']:+.3f} | "
                f"{r['std_change_m']:.3f} | {r['to_impact_percent']:.2f} | "
                f"{r['to_clear_percent']:.2f} | {r['net_points']:+.2f} |"
            )
        both = effect[(effect["to_impact_percent"] > 0) & (effect["to_clear_percent"] > 0)]
        if len(both):
            ratio = (both["to_clear_percent"] / both["to_impact_percent"]).to_numpy()
            lines += [
                "",
                f"Gusts push trajectories both ways: per cell, {float(np.min(ratio)):.2f}–"
                f"{float(np.max(ratio)):.2f} trajectories turn clear for each one that turns "
                "into an impact, so the net change is a small difference of two larger flows.",
            ]
        if "curvature" in cal:
            lines += curvature_section(effect, main, cal["curvature"])
    if release is not None:
        lines += release_section(release)
    if temperature is not None:
        lines += temperature_section(temperature, main)
    if free_pitch is not None:
        lines += free_pitch_section(free_pitch)
    if aircraft_models is not None:
        lines += aircraft_models_section(aircraft_models)
    if sensitivity:
        lines += ["", sensitivity.strip()]
    return "\n".join(lines) + "\n"


def _speed(v: float, top: float = math.inf) -> str:
    """A release limit (m/s) for the text: none, at least the grid's top, or its value."""
    if not np.isfinite(v):
        return "none on the grid"
    return f"≥ {v:.0f} m/s" if v >= top else f"{v:.0f} m/s"


def _pitch_integrator(attrs: Any) -> str:
    """The free attitude's integrator, as a free-pitch study's attributes record it."""
    if attrs.get("pitch_method", "rk4") == "rk45":
        return (
            f"adaptive Dormand-Prince 5(4) steps at tolerance {float(attrs['pitch_tol']):g}"
            f" (first step {float(attrs['pitch_dt_s']):g} s)"
        )
    return f"RK4 step {float(attrs['pitch_dt_s']):g} s"


def free_pitch_section(ds: Any) -> list[str]:
    """The summary's section on the pitching dynamics, every sentence computed from ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.free_pitch.free_pitch_study`'s result.

    Returns
    -------
    list of str
        Markdown lines: the envelope impact probability of every store with the attitude free
        (per Munk factor, at zero initial pitch rate) beside the held angle, the release limits
        at the first target, and per store whether holding the angle is conservative over all
        the cases (Munk factor x pitch rate), and where it is not.
    """
    stores = [str(s) for s in ds["store"].values]
    munk = [float(f) for f in ds["munk_factor"].values]
    rates = [float(q) for q in ds["pitch_rate"].values]
    q0 = min(rates, key=abs)
    target = float(ds["target"].values[0])
    top = float(ds["airspeed"].values[-1])
    lines = [
        "",
        "## Pitching dynamics (the paper's further work: the store's attitude free)",
        "",
        'The paper holds α_B constant as a worst case and adds that "there were indications '
        'that [the moment] is very important". Here each store pitches under its aerodynamic '
        "moment (`aero.hold: free`: the normal force about the CG, the fraction `munk_factor` "
        "of the potential-flow Munk couple, crossflow pitch damping), starting at the sample's "
        f"α_B, over the {ds.attrs['grid']} envelope grid, turbulence {ds.attrs['turbulence']}, "
        f"CG offset {float(ds.attrs['cg_offset_m']):g} m, {_pitch_integrator(ds.attrs)}.",
        "",
        f"Envelope impact probability (%, trapezoid rule) at initial pitch rate {q0:g}°/s, and "
        f"the release limit at P ≤ {target:g} (m/s):",
        "",
        "| store | α_B held | "
        + " | ".join(f"free, Munk {f:g}" for f in munk)
        + f" | limit held | limits free (Munk {munk[0]:g} … {munk[-1]:g}) |",
        "|---|---|" + "---|" * len(munk) + "---|---|",
    ]
    for st in stores:
        c = ds.sel(store=st)
        free = [
            100.0 * float(c["impact_probability"].sel(munk_factor=f, pitch_rate=q0)) for f in munk
        ]
        lims = [
            float(c["release_limit"].sel(munk_factor=f, pitch_rate=q0, target=target)) for f in munk
        ]
        lines.append(
            f"| {st} | {100.0 * float(c['impact_probability_held']):.2f} | "
            + " | ".join(f"{x:.2f}" for x in free)
            + f" | {_speed(float(c['release_limit_held'].sel(target=target)), top)} | "
            + ", ".join(_speed(v, top) for v in lims)
            + " |"
        )
    lines.append("")
    n_cases = len(munk) * len(rates)
    for st in stores:
        c = ds.sel(store=st)
        bad = c["conservative"].values == 0
        held_p = 100.0 * float(c["impact_probability_held"])
        held_v = float(c["release_limit_held"].sel(target=target))
        if not bad.any():
            p_max = 100.0 * float(c["impact_probability"].max())
            lines.append(
                f"- Store {st}: holding α_B **is conservative** in all {n_cases} cases (Munk "
                f"factor {munk[0]:g}–{munk[-1]:g}, pitch rate {rates[0]:g} to {rates[-1]:g}°/s): "
                f"the free attitude gives at most {p_max:.2f} % against {held_p:.2f} % held, and "
                "no lower release limit."
            )
            continue
        p = 100.0 * c["impact_probability"].values
        lim = c["release_limit"].sel(target=target).values
        parts = []
        worse_p = p > held_p + 1e-9
        if worse_p.any():
            w = np.unravel_index(int(np.argmax(np.where(worse_p, p, -np.inf))), p.shape)
            parts.append(
                f"the envelope probability rises in {int(worse_p.sum())}, to up to {p[w]:.2f} % "
                f"(Munk factor {munk[w[0]]:g}, {rates[w[1]]:g}°/s) against {held_p:.2f} % held"
            )
        lo = airspeed_floor = float(ds["airspeed"].values[0]) - 1.0
        low = np.nan_to_num(lim, nan=lo)
        worse_v = low < (held_v if np.isfinite(held_v) else airspeed_floor)
        if worse_v.any():
            w = np.unravel_index(int(np.argmin(np.where(worse_v, low, np.inf))), low.shape)
            parts.append(
                f"the release limit at P ≤ {target:g} falls in {int(worse_v.sum())}, to "
                f"{_speed(float(lim[w]), top)} (Munk factor {munk[w[0]]:g}, {rates[w[1]]:g}°/s) "
                f"against {_speed(held_v, top)} held"
            )
        lines.append(
            f"- Store {st}: holding α_B is **not conservative** in {int(bad.sum())} of {n_cases} "
            "cases: " + "; ".join(parts) + "."
        )
    spread = 100.0 * (
        ds["impact_probability"].max("munk_factor") - ds["impact_probability"].min("munk_factor")
    )
    lines += [
        "",
        "How much the unmeasured Munk factor decides: over 0–1 it moves the envelope probability "
        "by up to "
        + ", ".join(f"{float(spread.sel(store=st).max()):.2f} ({st})" for st in stores)
        + " percentage points at one pitch rate.",
    ]
    return lines


def temperature_section(ds: Any, table: Any = None) -> list[str]:
    """The summary's section on the paper's temperature claim, computed from the scan.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.temperature.temperature_scan`'s result.
    table : pandas.DataFrame, optional
        The main run's Table 2 rows: their turbulence effects put the temperature effect in
        proportion.

    Returns
    -------
    list of str
        Markdown lines: the change per 10 K of every store with its error, whether it exceeds
        the grid's own error (the test of "alters significantly the results"), and the span
        of the scan.
    """
    dT = ds["isa_offset"].values
    rho = ds["air_density"].values
    stores = [str(s) for s in ds["store"].values]
    lines = [
        "",
        '## Temperature (the paper: "nonstandard temperature conditions alter significantly the results")',
        "",
        f"Calm envelope impact probability against the ISA offset {dT[0]:+g} to {dT[-1]:+g} K "
        f"(ISA density {rho[0]:.3f} to {rho[-1]:.3f} kg/m³ at {ds.attrs['altitude_m']:g} m), "
        f"aircraft mass {ds.attrs['aircraft_mass_kg']:g} kg, on the {ds.attrs['grid']} envelope "
        "grid (trapezoid rule):",
        "",
        "| store | " + " | ".join(f"{d:+g} K" for d in dT) + " | change per 10 K (points) |",
        "|---|" + "---|" * (len(dT) + 1),
    ]
    for st in stores:
        c = ds.sel(store=st)
        p = 100.0 * c["impact_probability"].values
        lines.append(
            f"| {st} | "
            + " | ".join(f"{x:.2f}" for x in p)
            + f" | {float(c['change_per_10K']):+.2f} ± {float(c['change_per_10K_se']):.2f} |"
        )
    sig = [s for s in stores if int(ds["significant"].sel(store=s))]
    err = float(np.nanmax(ds["max_discretisation_points"].values))
    change = {s: float(ds["change_per_10K"].sel(store=s)) for s in stores}
    lo, hi = min(change.values()), max(change.values())
    verdict = (
        "In this model temperature **does** alter the results significantly"
        if sig
        else "In this model temperature does **not** alter the results significantly"
    )
    lines += [
        "",
        f"{verdict}: a 10 K warmer day changes the envelope impact probability by "
        + ", ".join(f"{change[s]:+.2f} ({s})" for s in stores)
        + f" points (least-squares slope), against a grid discretisation error of at most "
        f"{err:.2f} points"
        + (
            f"; the change exceeds {float(ds.attrs['significance_factor']):g} times that error for "
            + _and([f"store {s}" for s in sig])
            if sig
            else f"; no store's change exceeds {float(ds.attrs['significance_factor']):g} times that error"
        )
        + ".",
    ]
    if table is not None and len(table) and "effect_points" in table:
        eff = table["effect_points"].dropna().abs()
        if len(eff):
            span = dT[-1] - dT[0]
            a, b = sorted((abs(lo), abs(hi)))
            lines.append(
                f"For scale: over the scan's {span:g} K the change is {a * span / 10:.1f} to "
                f"{b * span / 10:.1f} points; the turbulence effects of Table 2 are "
                f"{eff.min():.2f} to {eff.max():.2f} points in size."
            )
    return lines


_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def _target_label(t: float) -> str:
    """10⁻³ for 1e-3; other numbers as ``%g``."""
    e = math.log10(t)
    return "10" + str(round(e)).translate(_SUPERSCRIPT) if abs(e - round(e)) < 1e-9 else f"{t:g}"


def release_section(ds: Any) -> list[str]:
    """The summary's release-limit section, computed from the stage's dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.release.release_study`'s result (``release_limit`` over store,
        turbulence, target; ``flyable``, ``impact_probability``, ``method`` over the axis).

    Returns
    -------
    list of str
        Markdown lines: a table of the limits in m/s and KTAS, the paper's Figure 3 remark
        beside them, and a sentence for every store, level and target without a safe
        airspeed in the flyable envelope.
    """
    conf = 100 * float(ds.attrs["confidence"])
    targets = [float(t) for t in ds["target"].values]
    v = ds["airspeed"].values
    v_fly = float(ds.attrs["lowest_flyable_airspeed"])
    knot = float(v[0] / ds["airspeed_knots"].values[0])
    n_subset = int((ds["method"].values == 1).sum())
    lines = [
        "",
        "## Release airspeed limit",
        "",
        f"The highest airspeed of the axis {v[0]:g}–{v[-1]:g} m/s at which the {conf:g} % upper "
        "confidence bound of P(tail strike) stays below the target, there and at every lower "
        f"airspeed; α_B is {ds.attrs['alpha_distribution']} deg. {int(ds['n_calls'].sum()):,} "
        f"trajectories; {n_subset} of {ds['method'].size} cells by subset simulation, the others "
        "by streamed Monte Carlo. Below "
        f"{v_fly:g} m/s ({v_fly / knot:.0f} KTAS) the level-flight trim needs a lift "
        f"coefficient above {ds['flyable'].attrs['cl_max']:g}: the aircraft cannot fly there.",
        "",
        "| store | turbulence | " + " | ".join(f"P ≤ {_target_label(t)}" for t in targets) + " |",
        "|---|---|" + "---|" * len(targets),
    ]
    unsafe: list[str] = []
    for st in ds["store"].values:
        for lv in ds["turbulence"].values:
            cells = []
            for q, t in enumerate(targets):
                lim = float(ds["release_limit"].sel(store=st, turbulence=lv).values[q])
                if not math.isfinite(lim):
                    cells.append("none")
                    unsafe.append(
                        f"store {st}, {lv} turbulence, P ≤ {_target_label(t)}: none on the axis"
                    )
                else:
                    cells.append(f"{lim:g} m/s ({lim / knot:.0f} KTAS)")
                    if lim < v_fly:
                        unsafe.append(
                            f"store {st}, {lv} turbulence, P ≤ {_target_label(t)}: the limit, "
                            f"{lim:g} m/s, is below the lowest flyable airspeed {v_fly:g} m/s"
                        )
            lines.append(f"| {st} | {lv} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"The paper (Figure 3) finds no risk below about {paper.FIGURE3_NO_RISK_BELOW_KTAS:g} "
        f"KTAS ({paper.FIGURE3_NO_RISK_BELOW_KTAS * knot:.1f} m/s) without turbulence.",
    ]
    if "none" in ds["turbulence"].values:
        calm = ds["release_limit"].sel(turbulence="none")
        lo, hi = float(calm.min()), float(calm.max())
        if math.isfinite(lo):
            lines[-1] += (
                f" Here the calm limits span {lo:g}–{hi:g} m/s "
                f"({lo / knot:.0f}–{hi / knot:.0f} KTAS) over the stores and targets."
            )
    if unsafe:
        lines += ["", "**No safe release airspeed in the flyable envelope** for:", ""]
        lines += [f"- {u}" for u in unsafe]
    else:
        lines += ["", "Every store and level has a safe release airspeed in the flyable envelope."]
    return lines


def _calibration_lines(cal: Mapping[str, Any], main: Any) -> list[str]:
    """Markdown lines of the calibration: fitted value, branch, residuals."""
    lines: list[str] = []
    lines += [
        "",
        "## Calibration",
        "",
        f"- `{cal['key']}` fitted to {cal['fitted_value']:.4f} {cal['units']} so that store "
        f"{cal['store']} ({cal['level']}) gives {100 * cal['fitted_probability']:.2f} % "
        f"(target {100 * cal['target']:.2f} %, grid {cal['grid']}, trapezoid rule); the config has "
        f"{cal['configured_value']:.4f} {cal['units']} (difference {cal['difference']:+.4f}, "
        f"{'within' if cal['agrees_with_config'] else 'OUTSIDE'} the {cal['agreement_tolerance']} tolerance).",
    ]
    if "branch" in cal:
        lo, hi = cal["bracket"]
        lines.append(
            f"- Branch: P is {cal['branch']} in {cal['key']} over the whole bracket "
            f"[{lo:g}, {hi:g}] (scanned before bisecting), so the root inside it is unique; "
            "P is not monotone over all heights, and other roots may lie outside the bracket."
        )
    res = [
        f"{r['store']}/{r['turbulence']} {r['difference_points']:+.2f}"
        for _, r in main.iterrows()
        if _finite(r["difference_points"])
        and not (r["store"] == cal["store"] and r["turbulence"] == cal["level"])
    ]
    lines.append(
        "- Residuals of the other Table 2 cells (ours − paper, points): " + ", ".join(res) + "."
    )
    return lines


# ---------------------------------------------------------------- the aircraft models
#: The aircraft's effects whose questions the section asks, in its words.
AIRCRAFT_EFFECTS = {
    "downwash": "the wing's downwash",
    "plunge": "the aircraft's plunge in the same turbulence",
}


def model_pairs(ds: Any, effect: str) -> list[tuple[str, str]]:
    """The pairs (without, with) of models that differ by ``effect`` alone.

    ``ds`` is :func:`stochsep.aircraft_models.aircraft_models_study`'s result; a model's
    effects are its ``effect_on`` flags. An effect the dataset does not know (not run) has no
    pair.
    """
    if effect not in [str(e) for e in ds["effect"].values]:
        return []
    on = {
        str(m): {str(e) for e in ds["effect"].values if int(ds["effect_on"].sel(model=m, effect=e))}
        for m in ds["model"].values
    }
    return [(a, b) for a in on for b in on if effect not in on[a] and on[b] == on[a] | {effect}]


def _not_run(ds: Any, effect: str, question: str) -> str:
    models = ", ".join(f"`{m}`" for m in ds["model"].values)
    return (
        f"**{AIRCRAFT_EFFECTS.get(effect, effect).capitalize()}**: not yet run. No two models of "
        f"this study differ by it alone (models: {models}), so {question} is not answered here."
    )


def _cell(ds: Any, var: str, model: str, store: str, level: str) -> float:
    return float(ds[var].sel(model=model, store=store, turbulence=level))


def calm_cell_sentences(ds: Any, effect: str = "downwash") -> list[str]:
    """Whether ``effect`` brings the calm Table 2 cells nearer the paper's, computed.

    For every pair of models that differ by ``effect`` alone and every store but the
    calibration's (whose calm cell each model is fitted to): the cell without and with the
    effect beside the paper's, *nearer* when its distance to the paper shrinks, and whether
    the change exceeds the two cells' discretisation estimates together.

    Returns
    -------
    list of str
        Markdown bullets; one sentence saying the effect was not run where no pair exists.
    """
    pairs = model_pairs(ds, effect)
    if not pairs:
        return [
            "- "
            + _not_run(ds, effect, "whether it brings the calm cells nearer the paper's Table 2")
        ]
    cal = str(ds.attrs.get("calibration_store", ""))
    out = []
    for a, b in pairs:
        nearer: list[str] = []
        further: list[str] = []
        same: list[str] = []
        for st in (str(s) for s in ds["store"].values):
            pp = float(ds["paper_probability"].sel(store=st, turbulence="none"))
            if st == cal or not math.isfinite(pp):
                continue
            x, y = (100 * _cell(ds, "impact_probability", m, st, "none") for m in (a, b))
            dx, dy = (100 * _cell(ds, "discretisation", m, st, "none") for m in (a, b))
            p = 100 * pp
            off_x, off_y = round(abs(x - p), 2), round(abs(y - p), 2)  # as printed
            verdict = (
                "nearer" if off_y < off_x else "further from" if off_y > off_x else "no nearer"
            )
            {"nearer": nearer, "further from": further}.get(verdict, same).append(st)
            beyond = abs(y - x) > dx + dy
            out.append(
                f"- {AIRCRAFT_EFFECTS.get(effect, effect).capitalize()} (`{a}` → `{b}`) moves "
                f"store {st}'s calm cell from {x:.2f} % to {y:.2f} % (paper {p:.2f} %): "
                f"**{verdict}** the paper ({off_x:.2f} → {off_y:.2f} points off), a change of "
                f"{y - x:+.2f} points, {'more' if beyond else 'less'} than the two "
                f"discretisation estimates together (± {dx:.2f}, ± {dy:.2f})."
            )
        n = len(nearer) + len(further) + len(same)
        if n:
            out.append(
                f"- So `{b}` brings {len(nearer)} of the {n} calm cells that are not fitted "
                "nearer the paper"
                + (f" ({_and([f'store {s}' for s in nearer])})" if nearer else "")
                + (f" and moves {_and([f'store {s}' for s in further])} further" if further else "")
                + (f", leaving {_and([f'store {s}' for s in same])} as far" if same else "")
                + f"; store {cal}'s is the calibration's in both models."
            )
    return out


def _z(ds: Any) -> float:
    from statistics import NormalDist

    return NormalDist().inv_cdf(0.5 + float(ds.attrs.get("confidence", 0.95)) / 2)


def turbulence_effect_sentences(ds: Any, effect: str) -> list[str]:
    """Whether ``effect`` shrinks or grows the turbulence effect, and changes its sign, computed.

    For every pair of models that differ by ``effect`` alone and every turbulent cell: the
    change of the turbulence effect between them against its paired standard error
    (``effect_change_se``). A cell's effect *grows* (*shrinks*) where the change's interval
    (at the dataset's ``confidence``) excludes 0 and the effect's size rises (falls); it
    *changes sign* where both effects are distinguishable from zero and their signs differ.
    Where one of the two is not distinguishable from zero, its sign there is open.

    Returns
    -------
    list of str
        Markdown bullets; one saying the effect was not run where no pair exists.
    """
    pairs = model_pairs(ds, effect)
    name = AIRCRAFT_EFFECTS.get(effect, effect).capitalize()
    if not pairs:
        return [
            "- "
            + _not_run(
                ds,
                effect,
                "whether it shrinks or grows the turbulence effect, or changes its sign anywhere,",
            )
        ]
    z = _z(ds)
    out = []
    for a, b in pairs:
        grows: list[str] = []
        shrinks: list[str] = []
        same: list[str] = []
        flips: list[str] = []
        open_: list[str] = []
        reversed_: list[str] = []
        for st in (str(s) for s in ds["store"].values):
            for lv in (str(x) for x in ds["turbulence"].values if x != "none"):
                ea, eb = (_cell(ds, "turbulence_effect", m, st, lv) for m in (a, b))
                if not _finite(ea, eb):
                    continue
                d = float(ds["effect_change"].sel(model=b, base_model=a, store=st, turbulence=lv))
                se = float(
                    ds["effect_change_se"].sel(model=b, base_model=a, store=st, turbulence=lv)
                )
                label = f"{st}/{lv} ({100 * ea:+.2f} → {100 * eb:+.2f})"
                sa, sb = (
                    bool(int(ds["effect_significant"].sel(model=m, store=st, turbulence=lv)))
                    for m in (a, b)
                )
                flipped = sa and sb and (ea > 0) != (eb > 0)
                if flipped:
                    flips.append(f"{st}/{lv}")
                elif not (sa and sb):
                    open_.append(f"{st}/{lv}")
                if abs(d) <= z * se:
                    same.append(label)
                elif flipped:
                    reversed_.append(label)
                elif abs(eb) > abs(ea):
                    grows.append(label)
                else:
                    shrinks.append(label)
        n = len(grows) + len(shrinks) + len(reversed_) + len(same)
        parts = [
            f"grows it in {len(grows)} of the {n} turbulent cells"
            + (f" ({', '.join(grows)})" if grows else "")
        ]
        parts.append(
            f"shrinks it in {len(shrinks)}" + (f" ({', '.join(shrinks)})" if shrinks else "")
        )
        if reversed_:
            parts.append(f"reverses it in {len(reversed_)} ({', '.join(reversed_)})")
        parts.append(
            f"changes it by no more than its paired {100 * float(ds.attrs.get('confidence', 0.95)):g} % "
            f"interval in {len(same)}"
        )
        sign = (
            f"It **changes the sign** of the turbulence effect in {_and(flips)}, where both "
            "effects are distinguishable from zero."
            if flips
            else "It changes the sign of the turbulence effect **nowhere** where both effects "
            "are distinguishable from zero"
            + (
                f"; in {_and(open_)} one of them is not, so the sign there is open."
                if open_
                else "."
            )
        )
        out.append(
            f"- {name} (`{a}` → `{b}`), turbulence effect in points: "
            + "; ".join(parts)
            + ". "
            + sign
        )
    return out


def _limit_text(lim: float, up: float, v0: float, v1: float) -> str:
    lo = f"{lim:g}" if math.isfinite(lim) else f"< {v0:g}"
    hi = f"{up:g}" if math.isfinite(up) else f"> {v1:g}"
    head = f"{lim:g} m/s" if math.isfinite(lim) else "none on the axis"
    return f"{head} ({lo}–{hi})"


def _limit_bounds(lim: float, up: float) -> tuple[float, float]:
    return (lim if math.isfinite(lim) else -math.inf), up


def release_limit_sentences(ds: Any, effect: str) -> list[str]:
    """Whether ``effect`` moves a release limit by more than its interval, computed.

    For every pair of models that differ by ``effect`` alone, every store and level of the
    limits: the limit without and with the effect, each with its interval [``release_limit``,
    ``release_limit_upper``]; the effect moves a limit *by more than its interval* where the
    two intervals do not overlap.

    Returns
    -------
    list of str
        Markdown bullets; one saying the effect was not run where no pair exists.
    """
    pairs = model_pairs(ds, effect)
    name = AIRCRAFT_EFFECTS.get(effect, effect).capitalize()
    if not pairs:
        return [
            "- "
            + _not_run(ds, effect, "whether it moves a release limit by more than its interval")
        ]
    v = ds["airspeed"].values
    v0, v1 = float(v[0]), float(v[-1])
    out = []
    for a, b in pairs:
        moved: list[str] = []
        within: list[str] = []
        for st in (str(s) for s in ds["release_store"].values):
            for lv in (str(x) for x in ds["release_turbulence"].values):
                sel = {"release_store": st, "release_turbulence": lv}
                la, lb = (float(ds["release_limit"].sel(model=m, **sel)) for m in (a, b))
                ua, ub = (float(ds["release_limit_upper"].sel(model=m, **sel)) for m in (a, b))
                (xa, ya), (xb, yb) = _limit_bounds(la, ua), _limit_bounds(lb, ub)
                shift = f"{lb - la:+g} m/s" if _finite(la, lb) else "a shift off the axis"
                text = (
                    f"store {st} {lv} {_limit_text(la, ua, v0, v1)} → "
                    f"{_limit_text(lb, ub, v0, v1)}, {shift}"
                )
                (moved if xa > yb or xb > ya else within).append(text)
        n = len(moved) + len(within)
        out.append(
            f"- {name} (`{a}` → `{b}`) moves {len(moved)} of the {n} release limits at "
            f"P ≤ {_target_label(float(ds['target']))} by more than their intervals (the two "
            "intervals do not overlap)"
            + (": " + "; ".join(moved) if moved else "")
            + (f". Within their intervals: {'; '.join(within)}." if within else ".")
        )
    return out


def relative_motion_lines(ds: Any) -> list[str]:
    """The store's motion relative to the tail per model: a table and its ratios, computed.

    ``clearance_change_sd`` (the spread of the clearance change that turbulence makes, per
    store and turbulent level) of every model beside the paper model's, and for every pair of
    models that differ by the plunge alone the range of its ratio over the cells. Empty when
    the dataset has no such variable.
    """
    if "clearance_change_sd" not in ds:
        return []
    models = [str(m) for m in ds["model"].values]
    lines = [
        "",
        "The store's motion relative to the tail: the standard deviation (m) of the clearance "
        "change turbulence makes, every turbulent trajectory against the calm one of its "
        "envelope point.",
        "",
        "| store | turbulence | " + " | ".join(models) + " |",
        "|---|---|" + "---|" * len(models),
    ]
    for st in (str(x) for x in ds["store"].values):
        for lv in (str(x) for x in ds["turbulence"].values if x != "none"):
            vals = [_cell(ds, "clearance_change_sd", m, st, lv) for m in models]
            lines.append(f"| {st} | {lv} | " + " | ".join(f"{v:.3f}" for v in vals) + " |")
    for a, b in model_pairs(ds, "plunge"):
        r = [
            _cell(ds, "clearance_change_sd", b, st, lv)
            / _cell(ds, "clearance_change_sd", a, st, lv)
            for st in (str(x) for x in ds["store"].values)
            for lv in (str(x) for x in ds["turbulence"].values if x != "none")
        ]
        r = [x for x in r if math.isfinite(x)]
        if r:
            lines += [
                "",
                f"With the aircraft's plunge (`{a}` → `{b}`) that spread is {min(r):.2f}–"
                f"{max(r):.2f} times the model's without it over the {len(r)} turbulent cells: "
                + (
                    "the tail moving in the same gusts takes out part of the store's motion "
                    "relative to it."
                    if max(r) < 1.0
                    else "the plunge adds to the store's motion relative to the tail."
                    if min(r) > 1.0
                    else "smaller in some cells, larger in others."
                ),
            ]
    return lines


def aircraft_models_section(ds: Any) -> list[str]:
    """The summary's section on the aircraft models, every sentence computed from ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`stochsep.aircraft_models.aircraft_models_study`'s result.

    Returns
    -------
    list of str
        Markdown lines: the models and their recalibrated tail heights; Table 2 per model
        beside the paper's with the turbulence effects; the release limits with their
        intervals; and the answers to the three questions (:func:`calm_cell_sentences`,
        :func:`turbulence_effect_sentences`, :func:`release_limit_sentences`), each saying
        "not yet run" for an effect no pair of models isolates.
    """
    models = [str(m) for m in ds["model"].values]
    conf = 100 * float(ds.attrs.get("confidence", 0.95))
    cal_st, cal_lv = ds.attrs["calibration_store"], ds.attrs["calibration_level"]
    target = 100 * float(ds.attrs["calibration_target"])
    lines = [
        "",
        "## The aircraft's own effects: the study under each aircraft model",
        "",
        "Each model switches on some of the aircraft's effects beyond the paper ("
        + "; ".join(f"`{m}`: {ds['model_keys'].sel(model=m).item()}" for m in models)
        + f"). Each is recalibrated: `{ds.attrs['calibration_key']}` is fitted again (the "
        f"`calibrate` rule's scan and bisection) so that store {cal_st} ({cal_lv}) gives the "
        f"paper's {target:.2f} %, because the paper's lost Figure 2 (the aircraft's geometry) "
        f"is what the calibration stands for. Envelope: {ds.attrs['design_note']}. Every model "
        "runs the same random streams (the same gusts), so a change between two models carries "
        "the paired standard error of their per-trajectory differences.",
        "",
        f"| model | tail height (m) | store {cal_st}, {cal_lv} (%) |",
        "|---|---|---|",
    ]
    for m in models:
        lines.append(
            f"| {m} | {float(ds['tail_height'].sel(model=m)):+.3f} | "
            f"{100 * float(ds['calibrated_probability'].sel(model=m)):.2f} |"
        )
    lines += [
        "",
        "Impact probability (%) beside the paper's Table 2: a calm cell ± its discretisation "
        "estimate, a turbulent one ± its Monte Carlo s.e.; then the turbulence effect (points, "
        "turbulent − calm on the same points) ± its paired s.e. (* where its "
        f"{conf:g} % interval excludes 0).",
        "",
        "| store | turbulence | paper's Table 2 | " + " | ".join(models) + " |",
        "|---|---|---|" + "---|" * len(models),
    ]
    for st in (str(s) for s in ds["store"].values):
        for lv in (str(x) for x in ds["turbulence"].values):
            pp = float(ds["paper_probability"].sel(store=st, turbulence=lv))
            cells = []
            for m in models:
                p = 100 * _cell(ds, "impact_probability", m, st, lv)
                if lv == "none":
                    cells.append(f"{p:.2f} ± {100 * _cell(ds, 'discretisation', m, st, lv):.2f}")
                    continue
                e = 100 * _cell(ds, "turbulence_effect", m, st, lv)
                se = 100 * _cell(ds, "turbulence_effect_se", m, st, lv)
                star = (
                    " *"
                    if int(ds["effect_significant"].sel(model=m, store=st, turbulence=lv))
                    else ""
                )
                cells.append(
                    f"{p:.2f} ± {100 * _cell(ds, 'mc_se', m, st, lv):.2f}; effect "
                    f"{e:+.2f} ± {se:.2f}{star}"
                )
            lines.append(
                f"| {st} | {lv} | {'—' if not math.isfinite(pp) else f'{100 * pp:.2f}'} | "
                + " | ".join(cells)
                + " |"
            )
    lines += relative_motion_lines(ds)
    v = ds["airspeed"].values
    v0, v1 = float(v[0]), float(v[-1])
    rconf = 100 * float(ds.attrs["release_confidence"])
    lines += [
        "",
        f"Release limits at P ≤ {_target_label(float(ds['target']))} (m/s; the release-limit "
        f"stage's estimators, budget {int(ds.attrs['release_budget']):,} trajectories per "
        f"airspeed): the highest airspeed of the axis {v0:g}–{v1:g} m/s whose {rconf:g} % "
        "upper bound, and every lower airspeed's, stays below the target; in brackets its "
        "interval, up to the first airspeed above it whose lower bound exceeds the target. The "
        f"paper (Figure 3) finds no risk below about {paper.FIGURE3_NO_RISK_BELOW_KTAS:g} KTAS "
        f"({paper.FIGURE3_NO_RISK_BELOW_KTAS * paper.KNOT:.1f} m/s) without turbulence."
        + (
            f" The aircraft cannot fly below {float(ds.attrs['lowest_flyable_airspeed']):g} m/s "
            "(its level-flight trim), so a limit below that has no safe release airspeed."
            if "lowest_flyable_airspeed" in ds.attrs
            else ""
        ),
        "",
        "| store | turbulence | " + " | ".join(models) + " |",
        "|---|---|" + "---|" * len(models),
    ]
    for st in (str(s) for s in ds["release_store"].values):
        for lv in (str(x) for x in ds["release_turbulence"].values):
            sel = {"release_store": st, "release_turbulence": lv}
            lines.append(
                f"| {st} | {lv} | "
                + " | ".join(
                    _limit_text(
                        float(ds["release_limit"].sel(model=m, **sel)),
                        float(ds["release_limit_upper"].sel(model=m, **sel)),
                        v0,
                        v1,
                    )
                    for m in models
                )
                + " |"
            )
    lines += [
        "",
        "**Does the aircraft's plunge shrink or grow the turbulence effect, and does it change "
        "its sign anywhere?** (and what the downwash does to it)",
        "",
        *turbulence_effect_sentences(ds, "plunge"),
        *turbulence_effect_sentences(ds, "downwash"),
        "",
        f"**Does downwash bring the calm cells of the stores other than {cal_st} nearer the "
        "paper?**",
        "",
        *calm_cell_sentences(ds, "downwash"),
        "",
        "**Does either move a release limit by more than its interval?**",
        "",
        *release_limit_sentences(ds, "downwash"),
        *release_limit_sentences(ds, "plunge"),
    ]
    return lines
