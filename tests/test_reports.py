"""Report builders say what the numbers say: made-up indices in, matching sentences out."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from stochsep import paper
from stochsep.reports import index_finding, ranking_text, sensitivity_summary

PARAMS = ("mass", "length", "diameter")


def _sobol(st, conf, *, designs=("relative-II",), outputs=("impact_probability",), params=PARAMS):
    """Made-up SALib and PCE Datasets: the same ST everywhere, PCE = SALib unless overridden."""
    shape = (len(designs), len(outputs), len(params))
    st_a = np.broadcast_to(np.asarray(st, float), shape).copy()
    conf_a = np.broadcast_to(np.asarray(conf, float), shape).copy()
    dims = ("design", "output", "parameter")
    coords = {"design": list(designs), "output": list(outputs), "parameter": list(params)}
    sobol = xr.Dataset(
        {
            "S1": (dims, 0.8 * st_a),
            "S1_conf": (dims, conf_a),
            "ST": (dims, st_a),
            "ST_conf": (dims, conf_a),
        },
        coords=coords,
        attrs={"conf_level": 0.95},
    )
    pce = xr.Dataset(
        {
            "S1": (dims, 0.8 * st_a),
            "ST": (dims, st_a.copy()),
            "loo_error": (("design", "output"), np.full(shape[:2], 1e-3)),
        },
        coords=coords,
    )
    return sobol, pce


def test_mass_dominating_is_reported_as_mass_not_length():
    sobol, pce = _sobol([0.70, 0.20, 0.10], [0.03, 0.03, 0.03])
    text = sensitivity_summary(sobol, pce)
    assert "mass leads clearly" in text
    assert "length leads" not in text
    # the physical explanation of length leading is absent when length does not lead
    assert "bounding radius" not in text
    assert "Unlike the paper, which found length the most influential" in text
    # table row: ST per parameter with interval and the ranking
    assert "| relative-II | impact_probability | 0.700 ± 0.030 | 0.200 ± 0.030 |" in text
    assert "| mass > length > diameter | mass > length > diameter |" in text


def test_length_leading_with_mass_and_diameter_tied_prints_the_explanation():
    sobol, pce = _sobol([0.30, 0.80, 0.32], [0.04, 0.04, 0.04])
    text = sensitivity_summary(sobol, pce)
    assert "length leads clearly" in text
    assert "diameter and mass tie" in text
    assert "length > diameter ≈ mass" in text
    assert "bounding radius" in text and "mass and diameter tie behind it" in text
    assert "As the paper found, length is the most influential parameter everywhere." in text


def test_a_leader_whose_interval_overlaps_the_runner_up_is_not_called_clear():
    sobol, pce = _sobol([0.45, 0.40, 0.05], [0.04, 0.04, 0.01])
    text = sensitivity_summary(sobol, pce)
    assert "mass leads, but its interval overlaps length's" in text
    assert "leads clearly" not in text
    assert "mass ≈ length > diameter" in text


def test_interactions_significant_or_not():
    # ΣST − 1 = 0.30 ± sqrt(3) * 0.03 = 0.30 ± 0.052: significant
    f = index_finding(dict(zip(PARAMS, [0.5, 0.5, 0.3], strict=True)), dict.fromkeys(PARAMS, 0.03))
    assert f.interactions == pytest.approx(0.30)
    assert f.interactions_conf == pytest.approx(0.03 * np.sqrt(3))
    assert f.interactions_significant
    # ΣST − 1 = 0.05 ± 0.052: not significant
    sobol, pce = _sobol([0.6, 0.3, 0.15], [0.03, 0.03, 0.03])
    text = sensitivity_summary(sobol, pce)
    assert "ΣST − 1 = 0.050 ± 0.052: no significant interactions" in text
    sobol, pce = _sobol([0.6, 0.5, 0.2], [0.03, 0.03, 0.03])
    text = sensitivity_summary(sobol, pce)
    assert "ΣST − 1 = 0.300 ± 0.052: the interactions are significant" in text
    # a sum significantly below 1 is flagged as estimator error, not as "no interactions"
    sobol, pce = _sobol([0.5, 0.2, 0.1], [0.03, 0.03, 0.03])
    assert "lies below 0" in sensitivity_summary(sobol, pce)


def test_arbitrary_parameter_names_and_pce_disagreement():
    params = ("aircraft.mass", "aircraft.cl0")
    sobol, pce = _sobol([0.2, 0.85], [0.02, 0.02], params=params)
    pce["ST"].loc[{"parameter": "aircraft.mass"}] = 0.9  # PCE says the opposite
    text = sensitivity_summary(sobol, pce)
    assert "## Sensitivity to aircraft.mass and aircraft.cl0" in text
    assert "| ST aircraft.mass | ST aircraft.cl0 |" in text
    assert "aircraft.cl0 leads clearly" in text
    assert "The polynomial chaos disagrees: it ranks aircraft.mass > aircraft.cl0" in text
    # no store-parameter physics, no paper comparison for parameters the paper did not vary
    assert "bounding radius" not in text and "paper" not in text


def test_pce_differing_only_inside_a_tie_agrees():
    sobol, pce = _sobol([0.30, 0.80, 0.32], [0.04, 0.04, 0.04])
    pce["ST"].loc[{"parameter": "mass"}] = 0.33  # swaps mass and diameter: within the tie
    f = index_finding(
        dict(zip(PARAMS, [0.30, 0.80, 0.32], strict=True)),
        dict.fromkeys(PARAMS, 0.04),
        dict(zip(PARAMS, [0.33, 0.80, 0.32], strict=True)),
    )
    assert f.pce_agrees and f.pce_order == ("length", "mass", "diameter")
    assert "differs only where SALib's intervals overlap" in sensitivity_summary(sobol, pce)


def test_leader_per_design_is_named():
    sobol, pce = _sobol([0.3, 0.8, 0.3], [0.02, 0.02, 0.02], designs=("relative-I", "population"))
    sobol["ST"].loc[{"design": "population"}] = [0.9, 0.2, 0.1]
    pce["ST"].loc[{"design": "population"}] = [0.9, 0.2, 0.1]
    text = sensitivity_summary(sobol, pce)
    assert "length in 1 of 2 (relative-I / impact_probability)" in text
    assert "mass in 1 of 2 (population / impact_probability)" in text
    assert "here it leads in 1 of 2 cases" in text
    # length leads in every relative design: the explanation is printed
    assert "bounding radius" in text


def test_population_spans_from_the_designs():
    sobol, pce = _sobol([0.3, 0.8, 0.3], [0.02, 0.02, 0.02], designs=("population",))
    designs = {
        "population": {
            "mass": {"distribution": "uniform", "lower": 33.0, "upper": 57.0},
            "length": {"distribution": "uniform", "lower": 0.90, "upper": 1.17},
            "diameter": {"distribution": "uniform", "lower": 0.30, "upper": 0.40},
        }
    }
    text = sensitivity_summary(sobol, pce, designs)
    assert "population: central 95 % of mass ±25 %" in text
    # no relative design: the relative-design explanation is not printed
    assert "bounding radius" not in text


def test_ranking_text_marks_overlapping_neighbours():
    f = index_finding({"a": 0.5, "b": 0.45, "c": 0.1}, {"a": 0.03, "b": 0.03, "c": 0.03})
    assert ranking_text(f) == "a ≈ b > c"
    assert f.overlaps_leader == ("b",) and not f.leads_clearly


def test_constant_output_gives_no_finding():
    sobol, pce = _sobol([0.3, 0.8, 0.3], [0.02, 0.02, 0.02], outputs=("impact_probability", "c"))
    sobol["ST"].loc[{"output": "c"}] = np.nan
    text = sensitivity_summary(sobol, pce)
    assert "**relative-II, c**: no finite indices" in text
    assert "length leads clearly" in text


def _table2(effects):
    """Made-up Table 2 rows: store I calm at 20 %, one turbulent level per effect (points)."""
    import pandas as pd

    rows = [
        {
            "store": "I",
            "turbulence": "none",
            "impact_percent": 20.0,
            "mc_se_percent": 0.0,
            "discretisation_percent": 0.1,
            "effect_points": float("nan"),
            "effect_se_points": float("nan"),
            "effect_significant": False,
            "paper_percent": 19.43,
            "difference_points": 0.57,
            "quadrature": "trapezoid on the 3 x 3 grid",
        }
    ]
    for lv, (e, se) in zip(("weak", "moderate", "strong"), effects, strict=False):
        rows.append(
            {
                "store": "I",
                "turbulence": lv,
                "impact_percent": 20.0 + e,
                "mc_se_percent": se,
                "discretisation_percent": 0.1,
                "effect_points": e,
                "effect_se_points": se,
                "effect_significant": abs(e) > 1.96 * se,
                "paper_percent": float("nan"),
                "difference_points": float("nan"),
                "quadrature": "trapezoid on the 3 x 3 grid",
            }
        )
    return pd.DataFrame(rows)


def test_table2_findings_follow_the_numbers():
    from stochsep.reports import table2_section

    up = "\n".join(table2_section(_table2([(3.0, 0.1), (0.05, 0.1), (-2.0, 0.1)])))
    assert "2 of the 3 turbulence effects are distinguishable" in up
    assert "raises the risk for I/weak" in up and "lowers it for I/strong" in up
    lo, hi = paper.turbulence_effect_range()
    assert f"the paper's range from {lo:+.1f} to {hi:+.1f}" in up  # 3.0 is not smaller
    small = "\n".join(table2_section(_table2([(0.2, 0.05)])))
    assert "1 of the 1 turbulence effects" in small and "all smaller than the paper's" in small


def test_curvature_prediction_is_computed_and_compared():
    import pandas as pd

    from stochsep.reports import curvature_section

    effect = pd.DataFrame([{"store": "I", "turbulence": "weak", "std_change_m": 0.5}])
    text = "\n".join(curvature_section(effect, _table2([(-0.9, 0.1)]), {"I": -0.08}))
    # ½ σ² P'' = 0.5 * 0.25 * -0.08 = -0.01, i.e. -1.00 points, beside the measured -0.90
    assert "| I | weak | 0.500 | -0.080 | -1.00 | -0.90 ± 0.10 |" in text
    assert "in 1 of 1 cases" in text
    wrong = "\n".join(curvature_section(effect, _table2([(+0.9, 0.1)]), {"I": -0.08}))
    assert "in 0 of 1 cases" in wrong
