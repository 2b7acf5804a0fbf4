"""The rules of the studies' rows: collapse (H0 = c D), history, speed, angle, shape."""

import numpy as np

from tetrisdrag.analysis.claims.collapse import COLLAPSE, CollapseThresholds
from tetrisdrag.analysis.claims.history import HISTORY, HistoryThresholds
from tetrisdrag.analysis.claims.speed import SPEED
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import row as claim_row


def similar(spread, step_last, eff_spread=None, half=0.01):
    n = len(spread)
    out = {"H0_over_D": 50, "sizes": [2, 4, 8], "z_D": [5.0, 10.0, 20.0][:n],
           "spread": spread, "spread_ci": [[s - half for s in spread], [s + half for s in spread]],
           "step": [[0.3, d] for d in step_last],
           "step_ci": [[[0.2, d - half] for d in step_last], [[0.4, d + half] for d in step_last]],
           "deviation": [[0.3, 0.1, 0.0]] * n, "effective": None}
    if eff_spread is not None:
        out["effective"] = {"d0": 1.5, "spread": eff_spread,
                            "spread_ci": [[s - half for s in eff_spread],
                                          [s + half for s in eff_spread]]}
    return out


def test_collapse_rule(row):
    assert row("collapse", similar=similar([0.05, 0.04], [0.02, 0.01])).verdict == "supported"
    r = row("collapse", similar=similar([0.2, 0.15], [0.05, 0.03]))
    assert r.verdict == "partly supported (D = 4 and 8 agree)"
    r = row("collapse", similar=similar([0.2, 0.15], [0.3, 0.2], eff_spread=[0.05, 0.04]))
    assert r.verdict == "partly supported (with D + d0, d0 = 1.50)"
    r = row("collapse", similar=similar([0.2, 0.15], [0.3, 0.2]))
    assert r.verdict == "not supported"
    assert r.numbers["spread"] == [0.2, 0.15] and r.numbers["H0_over_D"] == 50
    assert "quality" in r.numbers["fixed_H0"]


def test_collapse_rule_text_follows_its_threshold(with_sections):
    res = with_sections(similar=similar([0.2, 0.15], [0.3, 0.2]))
    loose = COLLAPSE.with_thresholds(CollapseThresholds(spread=0.25))
    assert claim_row(loose, res).verdict == "supported"
    assert "below 0.25" in loose.rule(AnalysisConfig())
    assert "z/D = 5, 10" in COLLAPSE.rule(AnalysisConfig(similar_z_D=(5.0, 10.0)))


def starts(ratios, half=0.02):
    """One size, three starts: ``ratios`` is (n_at, 2), the deepest pair last."""
    r = np.array(ratios, float)
    return {"at_D": [10.0, 20.0], "scaling": {}, "variables": {
        v: {"4": {"H0": [200, 420, 800], "z0_D": [47.0, 100.0, 196.0], "ratio": r.tolist(),
                  "ratio_ci": [(r - half).tolist(), (r + half).tolist()],
                  "slope": [0.0, 0.0], "mismatch": [0.1, 0.1], "value": [[1, 1, 1]] * 2,
                  "value_ci": [[[1, 1, 1]] * 2] * 2}}
        for v in ("z", "travelled")}}


def test_history_rule(row):
    assert row("history", history_study=starts([[1.0, 1.01], [0.99, 1.0]])).verdict == \
        "supported"
    assert row("history", history_study=starts([[1.3, 1.01], [0.8, 1.0]])).verdict == \
        "partly supported"
    r = row("history", history_study=starts([[1.0, 0.8], [1.0, 1.0]]))
    assert r.verdict == "not supported"
    assert r.numbers["sizes"]["4"]["ratio"][0] == [1.0, 0.8]
    assert set(r.numbers["sizes"]["4"]["mismatch"]) == {"z", "travelled"}


def test_history_tolerance_reads_in_rule_and_verdict(with_sections):
    res = with_sections(history_study=starts([[1.0, 0.9], [1.0, 1.0]]))
    assert claim_row(HISTORY, res).verdict == "not supported"
    loose = HISTORY.with_thresholds(HistoryThresholds(tolerance=0.15))
    assert claim_row(loose, res).verdict == "supported" and "1 +- 0.15" in loose.rule(AnalysisConfig())


def test_speed_is_a_comparison():
    r = SPEED.row({"config": {}, "speed": {"caps": [1, -1], "speed": [1.0, 0.0], "at_D": [10.0],
                                           "H0": 200, "sizes": {}}}, "speed")
    assert r.verdict == "comparison: n/a (no capped and uncapped runs)"
    assert "p >= 0.05" in SPEED.rule(AnalysisConfig()) and "cap 4 above cap 2" in SPEED.rule(
        AnalysisConfig())
