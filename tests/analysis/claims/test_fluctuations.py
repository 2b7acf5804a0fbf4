"""The fluctuations claim's rule."""

from tetrisdrag.analysis.claims.fluctuations import FluctuationsClaim
from tetrisdrag.analysis.config import AnalysisConfig


def test_fluctuation_rule(result, row):
    res, _ = result
    fl = dict(res.to_dict()["fluctuations"])
    fl.update(acf=[0.7] + [0.0] * 19, band=[0.01] * 20, uncorrelated=False, p_value=1e-20,
              lags_outside=20)
    assert row("fluctuations", fluctuations=fl).verdict == "not supported"
    fl.update(acf=[0.005] * 20, uncorrelated=True, p_value=0.6, lags_outside=0)
    r = row("fluctuations", fluctuations=fl)
    assert r.verdict == "supported"
    assert r.numbers["acf_lag1"] == 0.005 and r.numbers["lags_outside"] == 0


def test_the_rule_names_the_lags_analysed():
    assert "lags 1-20 " in FluctuationsClaim().rule(AnalysisConfig())
    assert "lags 1-7 " in FluctuationsClaim().rule(AnalysisConfig(max_lag=7))
