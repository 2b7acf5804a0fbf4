"""The lambda claim's rule: the deepest history-free window and lambda_eff at fixed z/z0."""

import numpy as np
import pytest

from tetrisdrag.analysis.claims.lambda_ import LAMBDA, LambdaThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.runs import Run
from tetrisdrag.analysis.results import plain
from tetrisdrag.analysis.sections.exponents import LambdaSection, fixed_start

CFG = AnalysisConfig(n_boot=100)


def _decide(lam, claim=LAMBDA):
    return claim.decide(claim.thresholds, LambdaSection.from_plain(plain(lam)), None, CFG)


def _asymptotic(ci, checked=True, prev_ci=None, window_z_D=(50, 100)):
    prev = None if prev_ci is None else {"lambda": sum(prev_ci) / 2, "ci": list(prev_ci)}
    return {"D": 2, "history_checked": checked, "window_z": [100, 200],
            "window_z_D": list(window_z_D), "lambda": sum(ci) / 2, "ci": list(ci),
            "n_runs": 40, "previous": prev}


@pytest.mark.parametrize("ci, checked, prev, verdict", [
    ((2.05, 2.15), True, None, "supported"),
    ((2.05, 2.15), False, None, "inconclusive"),
    ((1.95, 2.10), True, None, "inconclusive"),
    ((2.30, 2.40), True, None, "not supported"),
    ((1.50, 1.60), True, (1.53, 1.61), "not supported"),   # below 2 and flat
    ((1.50, 1.60), True, (1.20, 1.30), "inconclusive"),    # below 2 but still rising
])
def test_the_window_estimate(ci, checked, prev, verdict):
    assert _decide({"asymptotic": _asymptotic(ci, checked, prev)}).verdict.value == verdict


def test_a_crossover_inside_the_window_makes_it_inconclusive():
    lam = {"asymptotic": _asymptotic((2.05, 2.15)),
           "two_term": {"c1": 60.0, "c2": 1.0, "chi2_red": 1.0}}     # crossover z/D = 60
    d = _decide(lam)
    assert d.verdict.value == "inconclusive" and d.numbers["window"]["crossover_inside"]
    lam["two_term"]["c1"] = 10.0
    assert _decide(lam).verdict.value == "supported"


def test_a_start_dependent_force_still_has_an_exponent():
    """<F>(z) of two fill heights that agree nowhere is reported, not a verdict."""
    lam = {"asymptotic": _asymptotic((2.05, 2.15)), "history_dependent": {"2": {
        "H0": [800, 1600], "fraction_agree": 0.1,
        "windowed": [{"window_z_D": [100, 200], "lambda": 2.0, "ci": [1.9, 2.1]}]}}}
    d = _decide(lam)
    assert d.verdict.value == "supported"
    assert "H0 = 800 and 1600 differ at every depth" in d.measured
    assert d.numbers["history_dependent_sizes"] == [2]


def _starts(make_runs, lam, D=2, fill=(100, 200, 400)):
    """Runs of ``F = z^lam Phi(z / z0)`` from three starts."""
    runs = []
    for i, H0 in enumerate(fill):
        z0 = H0 - 1 - 2 * D          # the mean start depth: h_s is H0 less U(0, 2)

        def mean_F(z, D, z0=z0):
            return 0.3 * np.maximum(z, 0) ** lam * (1 + 2 * (1 - np.clip(z / z0, 0, 1)) ** 3)
        runs += [Run.from_dataset(ds) for ds in make_runs((D,), 12, mean_F, seed=i, H0=H0)]
    return runs


@pytest.mark.parametrize("lam, verdict", [(2.12, "supported"), (2.4, "not supported"),
                                          (2.0, "inconclusive")])
def test_lambda_eff_at_fixed_z_over_z0(make_runs, lam, verdict):
    fs = fixed_start(_starts(make_runs, lam), CFG)
    d = _decide({"fixed_start": {"2": fs}})
    assert d.verdict.value == verdict, d.measured
    for e in d.numbers["fixed_start"]:
        assert e["ci"][0] < lam < e["ci"][1] and e["H0"] == [200, 400]


def test_the_rule_text_follows_its_band():
    other = LAMBDA.with_thresholds(LambdaThresholds(band=(1.9, 2.05)))
    assert _decide({"asymptotic": _asymptotic((1.95, 2.04))}, other).verdict.value == "supported"
    text = other.rule(AnalysisConfig(start_fractions=(0.3,)))
    assert "(1.9, 2.05]" in text and "z/z0 = 0.3" in text and "agree at no depth" not in text
