"""The fluctuations claim's two tests, on synthetic runs of known answer."""

import numpy as np
import pytest

from tetrisdrag.analysis.claims.fluctuations import FLUCTUATIONS, FluctuationsThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.runs import Run
from tetrisdrag.analysis.sections.studies import step_changes

CFG = AnalysisConfig(n_boot=100)
D = 4


def trend(z, D):
    return 0.5 * z**2


def ar1(phi, sigma=20.0, integrated=False):
    """AR(1) noise of coefficient ``phi``, or its running sum (changes that are AR(1))."""
    def noise(n, rng=np.random.default_rng(1)):
        e = rng.normal(0.0, sigma, n)
        for k in range(1, n):
            e[k] += phi * e[k - 1]
        return np.cumsum(e) if integrated else e
    return noise


def _runs(make_runs, H0, noise, seed, n_runs):
    kw = {} if noise is None else {"noise": noise}
    return [Run.from_dataset(ds) for ds in make_runs((D,), n_runs, trend, seed=seed, H0=H0, **kw)]


def _decide(make_runs, noise, longer=True, claim=FLUCTUATIONS):
    short = _runs(make_runs, 160, noise, 0, 40)
    long = {D: _runs(make_runs, 480, noise, 1, 20)} if longer else {}
    sec = step_changes(short, CFG, long)
    return claim.decide(claim.thresholds, sec, {}, CFG)


@pytest.mark.parametrize("noise, longer, verdict", [
    (None, True, "supported"),                       # Poisson noise: white
    (ar1(0.6, integrated=True), True, "not supported"),   # correlated changes, long memory
    (ar1(0.5, sigma=60.0), True, "partly supported"),     # correlated changes, short memory
    (None, False, "inconclusive"),                   # one run length: memory untested
])
def test_fluctuation_rule_on_synthetic_runs(make_runs, noise, longer, verdict):
    d = _decide(make_runs, noise, longer)
    assert d.verdict.value.startswith(verdict), d.measured
    assert d.numbers["portmanteau"]["dof"] == CFG.dff_max_lag - 1
    assert len(d.numbers["dFF_acf"]) == CFG.dff_max_lag


def test_white_noise_has_a_short_settled_time(make_runs):
    m = _decide(make_runs, None).numbers["memory"][str(D)]
    assert all(m["converged"]) and all(t < 2 for t in m["tau"])
    assert m["ratio_ci"][0] <= 1 <= m["ratio_ci"][1] and m["H0"] == [160, 480]


def test_rule_and_decision_share_the_negligible_effect(make_runs):
    loose = FLUCTUATIONS.with_thresholds(FluctuationsThresholds(negligible=0.9))
    assert _decide(make_runs, ar1(0.5, sigma=60.0), claim=loose).numbers["changes"] == "holds"
    text = loose.rule(AnalysisConfig(dff_max_lag=7, floor_D=3.0))
    assert "lags 2-7" in text and "h_s - 5 D" in text and "at most 0.9" in text
    assert "M >= 5 tau" in text and "+-0.1" not in text


def test_the_analysis_compares_the_taller_fill_height(result):
    """The small real ensemble has D = 2 at H0 = 40 and 56: both lengths are measured."""
    res, _ = result
    mem = res.to_dict()["step_changes"]["memory"]
    assert mem["2"]["H0"] == [40, 56] and len(mem["2"]["tau"]) == 2
    assert mem["4"]["H0"] == [40]
