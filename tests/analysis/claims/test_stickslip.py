"""The stick-slip claim's rule."""

from tetrisdrag.analysis.claims.stickslip import STICKSLIP, StickSlipThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import row as claim_row


def test_slip_rule(result, row):
    res, _ = result
    st = dict(res.to_dict()["stickslip"])
    st.update(n_events=100, n_events_tested=100, coincide_void_collapse=70,
              fraction_coincide=0.7, base_rate_void_collapse=0.3, p_value=1e-10)
    r = row("stickslip", stickslip=st)
    assert r.verdict == "supported" and r.numbers["coincide"] == 70
    lo, hi = r.numbers["fraction_ci"]
    assert lo < 0.7 < hi
    st.update(coincide_void_collapse=30, fraction_coincide=0.3, p_value=0.5)
    assert row("stickslip", stickslip=st).verdict == "not supported"
    st.update(n_events=5, n_events_tested=5, coincide_void_collapse=2, fraction_coincide=0.4)
    assert row("stickslip", stickslip=st).verdict == "inconclusive"


def test_the_rule_is_rendered_from_the_quantile_and_the_thresholds():
    rule = STICKSLIP.rule(AnalysisConfig())
    assert "above the 90 % quantile" in rule and ">= 20 slips" in rule
    rule = STICKSLIP.with_thresholds(StickSlipThresholds(min_slips=50)).rule(AnalysisConfig(
        slip_quantile=0.75))
    assert "above the 75 % quantile" in rule and ">= 50 slips" in rule


def test_the_thresholds_decide(result, row):
    """Fewer slips than min_slips: inconclusive, with the same numbers."""
    from tetrisdrag.analysis.report import AnalysisResults
    res, _ = result
    d = res.to_dict()
    d["stickslip"] = dict(d["stickslip"], n_events=30, n_events_tested=30,
                          coincide_void_collapse=25, fraction_coincide=25 / 30, p_value=1e-6)
    r = AnalysisResults.from_dict(d)
    default, strict = (claim_row(c, r) for c in (STICKSLIP,
                                          STICKSLIP.with_thresholds(StickSlipThresholds(40))))
    assert default.verdict == "supported" and strict.verdict == "inconclusive"
