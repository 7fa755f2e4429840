"""The seed paper's published figures (Silva & de Oliveira Neto, 2002), for side-by-side reports."""

from __future__ import annotations

#: Table 1: store mass (kg), length (m), diameter (m).
TABLE1: dict[str, dict[str, float]] = {
    "I": {"mass": 33.0, "length": 0.90, "diameter": 0.30},
    "II": {"mass": 41.5, "length": 1.17, "diameter": 0.30},
    "III": {"mass": 57.0, "length": 1.00, "diameter": 0.40},
}

#: Table 2: impact probability (%) by store and turbulence level (moderate not tabulated).
TABLE2: dict[str, dict[str, float]] = {
    "I": {"none": 19.43, "weak": 21.52, "strong": 22.07},
    "II": {"none": 26.09, "weak": 27.17, "strong": 27.41},
    "III": {"none": 11.28, "weak": 13.32, "strong": 13.67},
}

#: Figure 5: store II, strong turbulence, CFD-based aerodynamic model (%).
FIGURE5_STORE = "II"
FIGURE5_LEVEL = "strong"
FIGURE5_PERCENT = 3.80
FIGURE5: dict[str, str | float] = {
    "store": FIGURE5_STORE,
    "level": FIGURE5_LEVEL,
    "impact_percent": FIGURE5_PERCENT,
}

#: Figure 3 remark: no risk below about 110 KTAS.
FIGURE3_NO_RISK_BELOW_KTAS = 110.0

#: §4.1: the store parameter the paper found most influential on the impact probability.
MOST_INFLUENTIAL_PARAMETER = "length"

#: Trajectories the paper ran in all.
N_TRAJECTORIES = 368_000

KNOT = 1852.0 / 3600.0  # m/s per knot


def paper_percent(store: str, level: str) -> float | None:
    """Table 2 value (%) for a store and level, or None where the paper gives none."""
    return TABLE2.get(store, {}).get(level)


def reference_percent(store: str, level: str, aero_model: str = "hoerner") -> float | None:
    """The paper's figure for a Table 2 cell.

    Figure 5's for the ``cfd-paper`` model (its one case), Table 2's for every other model; None
    where the paper gives none.
    """
    if aero_model == "cfd-paper":
        return FIGURE5_PERCENT if (store, level) == (FIGURE5_STORE, FIGURE5_LEVEL) else None
    return paper_percent(store, level)


def turbulence_effect_range() -> tuple[float, float]:
    """Smallest and largest Table 2 turbulence effect (turbulent − calm, points) of the paper."""
    effects = [v - row["none"] for row in TABLE2.values() for lv, v in row.items() if lv != "none"]
    return min(effects), max(effects)
