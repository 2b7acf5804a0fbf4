"""The fluctuations claim's rule, on the paper's quantity dF/F."""

from tetrisdrag.analysis.claims.fluctuations import FLUCTUATIONS, FluctuationsThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import row as claim_row


def section(acf, half_width=0.01):
    return {"lags": list(range(1, len(acf) + 1)), "acf": acf,
            "ci": [[a - half_width for a in acf], [a + half_width for a in acf]],
            "band": [0.01] * len(acf), "n_runs": 40, "reference": [-0.5] + [0.0] * 9,
            "detrended": {"acf": acf}, "decomposition": {
                "4": {"slow_fraction": 0.7, "xi_steps": 50.0, "xi_z_D": 25.0,
                      "noise_excess_max": 0.05, "residual_acf": [0.68]}}}


def test_fluctuation_rule(row):
    white = [-0.48] + [0.01] * 9
    r = row("fluctuations", step_changes=section(white))
    assert r.verdict == "supported"
    assert r.numbers["dFF_acf"] == white and len(r.numbers["dFF_acf"]) >= 5
    assert r.numbers["decomposition"]["4"]["xi_steps"] == 50.0
    memory = [-0.3, 0.3] + [0.2] * 8
    assert row("fluctuations", step_changes=section(memory)).verdict == "not supported"
    persistent = [0.4] + [0.0] * 9
    assert row("fluctuations", step_changes=section(persistent)).verdict == "not supported"
    # a lag at 0.12 whose interval reaches into the band: neither
    edge = [-0.4, 0.12] + [0.0] * 8
    assert row("fluctuations", step_changes=section(edge, 0.05)).verdict == "inconclusive"


def test_rule_and_decision_share_the_tolerance(with_sections):
    acf = [-0.4, 0.15] + [0.0] * 8
    res = with_sections(step_changes=section(acf, 0.01))
    wide = FLUCTUATIONS.with_thresholds(FluctuationsThresholds(tolerance=0.2))
    assert claim_row(wide, res).verdict == "supported" and "<= 0.2 at lags 2-10" in wide.rule(
        AnalysisConfig())
    assert claim_row(FLUCTUATIONS, res).verdict == "not supported"


def test_the_rule_names_the_lags_and_window():
    text = FLUCTUATIONS.rule(AnalysisConfig(dff_max_lag=7, floor_D=3.0))
    assert "lags 1-7," in text and "h_s - 5 D" in text and "-1/2 at lag 1" in text
