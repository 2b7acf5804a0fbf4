"""The rules of the studies' rows: history, speed, angle, shape."""

import numpy as np

from tetrisdrag.analysis.claims.history import HISTORY, HistoryThresholds
from tetrisdrag.analysis.claims.speed import SPEED
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import row as claim_row
from tetrisdrag.analysis.results import AnalysisResults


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
    r = SPEED.row(AnalysisResults.from_dict(
        {"speed": {"caps": [1, -1], "speed": [1.0, 0.0], "at_D": [10.0], "H0": 200,
                   "sizes": {}}}), "speed")
    assert r.verdict == "comparison: n/a (no capped and uncapped runs)"
    assert "p >= 0.05" in SPEED.rule(AnalysisConfig()) and "cap 4 above cap 2" in SPEED.rule(
        AnalysisConfig())


def test_history_without_a_measured_ratio_is_inconclusive(row):
    nan = float("nan")
    assert row("history", history_study=starts([[nan, nan], [nan, nan]])).verdict == \
        "inconclusive"
