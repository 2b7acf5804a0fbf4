"""The stick-slip claim's rule."""

from tetrisdrag.analysis.claims.stickslip import STICKSLIP, StickSlipThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import row as claim_row


def _section(res, n=100, runs=10, p=1e-3, ci=(0.2, 0.5)):
    st = dict(res.to_dict()["stickslip"])
    st.update(n_events=n, n_events_tested=n, coincide_void_collapse=70, fraction_coincide=0.7,
              base_rate_void_collapse=0.3, p_value=1e-10,
              run_level={"p_value": p, "excess": 0.4, "excess_ci": list(ci),
                         "n_runs_with_slips": runs, "n_surrogates": 999, "chance": 0.3})
    return st


def test_slip_rule(result, row):
    res, _ = result
    r = row("stickslip", stickslip=_section(res))
    assert r.verdict == "supported" and r.numbers["coincide"] == 70
    assert r.numbers["excess_ci"] == [0.2, 0.5] and r.numbers["p_value_runs"] == 1e-3
    assert "run-level p = 0.001" in r.measured and "bootstrap over runs" in r.interval
    # the pooled binomial p is reported, never decides
    assert row("stickslip", stickslip=_section(res, p=0.4, ci=(-0.1, 0.2))).verdict == \
        "not supported"
    assert row("stickslip", stickslip=_section(res, p=0.4, ci=(0.05, 0.2))).verdict == \
        "inconclusive"
    assert row("stickslip", stickslip=_section(res, n=5)).verdict == "inconclusive"
    assert row("stickslip", stickslip=_section(res, runs=2)).verdict == "inconclusive"


def test_the_rule_is_rendered_from_the_quantile_and_the_thresholds():
    rule = STICKSLIP.rule(AnalysisConfig())
    assert "above the 90 % quantile" in rule and ">= 20 slips in >= 5 runs" in rule
    assert "999 surrogates" in rule and "95 % percentile bootstrap" in rule
    rule = STICKSLIP.with_thresholds(StickSlipThresholds(min_slips=50)).rule(AnalysisConfig(
        slip_quantile=0.75))
    assert "above the 75 % quantile" in rule and ">= 50 slips" in rule


def test_the_thresholds_decide(result):
    """Fewer slips than min_slips: inconclusive, with the same numbers."""
    from tetrisdrag.analysis.report import AnalysisResults
    res, _ = result
    d = res.to_dict()
    d["stickslip"] = _section(res, n=30)
    r = AnalysisResults.from_dict(d)
    default, strict = (claim_row(c, r) for c in (STICKSLIP,
                                          STICKSLIP.with_thresholds(StickSlipThresholds(40))))
    assert default.verdict == "supported" and strict.verdict == "inconclusive"
